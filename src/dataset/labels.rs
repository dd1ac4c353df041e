//! `labels.json` (`{"YcbHammer": [[x, y, angle_deg], ...], ...}`) and `<Name>_<i>_rgb.png`, written
//! atomically; failed grasps, when recorded, in `failures.json` (same format, keyed by failure reason)
//! and `failed_<reason>_<i>_rgb.png`, which homework loaders never look at.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::geometry::grasp::ImageGrasp;

pub const LABELS_FILE: &str = "labels.json";
/// Failed grasps of a trial-and-error collection (negatives for training).
pub const FAILURES_FILE: &str = "failures.json";

#[derive(Debug, thiserror::Error)]
pub enum LabelsError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "{path} is not a labels file ({message}); expected {{\"Name\": [[x, y, angle_deg], ...]}}"
    )]
    Malformed { path: PathBuf, message: String },
    #[error("{path}: label {index} of {object} is not finite: {value:?}")]
    NotFinite {
        path: PathBuf,
        object: String,
        index: usize,
        value: [f64; 3],
    },
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot write image {path}: {message}")]
    Image { path: PathBuf, message: String },
}

/// A JSON object of label lists whose keys must be unique (serde would keep the last of two
/// equal keys and drop the other's labels without a word).
struct UniqueKeys(BTreeMap<String, Vec<[f64; 3]>>);

impl<'de> serde::Deserialize<'de> for UniqueKeys {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = UniqueKeys;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an object of label lists")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<Self::Value, A::Error> {
                let mut out = BTreeMap::new();
                while let Some((key, value)) = map.next_entry::<String, Vec<[f64; 3]>>()? {
                    if out.contains_key(&key) {
                        return Err(serde::de::Error::custom(format!(
                            "the key \"{key}\" appears twice (one of the two lists would be lost)"
                        )));
                    }
                    out.insert(key, value);
                }
                Ok(UniqueKeys(out))
            }
        }
        deserializer.deserialize_map(Visitor)
    }
}

/// Name of the image of failure `index` of kind `reason` (in [`FAILURES_FILE`]).
pub fn failure_image_name(reason: &str, index: usize) -> String {
    format!("failed_{reason}_{index}_rgb.png")
}

/// Labels per object (or, in [`FAILURES_FILE`], failed grasps per failure reason), in the order
/// they were made.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Labels {
    pub by_object: BTreeMap<String, Vec<ImageGrasp>>,
}

/// Name of the image of label `index` of `object`.
pub fn image_name(object: &str, index: usize) -> String {
    format!("{object}_{index}_rgb.png")
}

/// Name of the height image beside the RGB image `rgb_name` (`X_rgb.png` -> `X_height.png`): 8-bit
/// grey, 1 mm a level above the tote floor ([`crate::geometry::observation::Observation::height_image`]). The
/// homework's folders have none; an RGB-and-height network needs them.
pub fn height_image_name(rgb_name: &str) -> String {
    match rgb_name.strip_suffix("_rgb.png") {
        Some(stem) => format!("{stem}_height.png"),
        None => format!("{rgb_name}.height.png"),
    }
}

/// Writes a camera frame's RGB image as `dir/rgb_name` and its height image beside it (height
/// first: the RGB image is what marks a label as saved), both atomically.
pub fn save_frame_atomic(
    dir: &Path,
    rgb_name: &str,
    observation: &crate::geometry::observation::Observation,
    camera: &crate::geometry::camera::Camera,
) -> Result<(), LabelsError> {
    save_png_atomic(
        &dir.join(height_image_name(rgb_name)),
        &observation.height_image(camera),
    )?;
    save_png_atomic(&dir.join(rgb_name), &observation.rgb_image())
}

impl Labels {
    /// Reads `<dir>/labels.json`; a missing file is an empty label set (a fresh start).
    pub fn load(dir: &Path) -> Result<Self, LabelsError> {
        Self::load_file(dir, LABELS_FILE)
    }

    /// Reads `<dir>/<file>` in the labels format; a missing file is an empty set.
    pub fn load_file(dir: &Path, file: &str) -> Result<Self, LabelsError> {
        let path = dir.join(file);
        let text = match std::fs::read_to_string(&path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Self::default()),
            Err(source) => return Err(LabelsError::Read { path, source }),
        };
        if text.starts_with('\u{feff}') {
            return Err(LabelsError::Malformed {
                path,
                message:
                    "it starts with a UTF-8 byte order mark (BOM); save it as UTF-8 without BOM"
                        .into(),
            });
        }
        let raw: UniqueKeys = serde_json::from_str(&text).map_err(|e| LabelsError::Malformed {
            path: path.clone(),
            message: e.to_string(),
        })?;
        let raw = raw.0;
        let mut by_object = BTreeMap::new();
        for (object, list) in raw {
            let mut grasps = Vec::with_capacity(list.len());
            for (index, value) in list.into_iter().enumerate() {
                if !value.iter().all(|v| v.is_finite()) {
                    return Err(LabelsError::NotFinite {
                        path: path.clone(),
                        object: object.clone(),
                        index,
                        value,
                    });
                }
                grasps.push(ImageGrasp::new(value[0], value[1], value[2]));
            }
            by_object.insert(object, grasps);
        }
        Ok(Self { by_object })
    }

    pub fn count(&self, object: &str) -> usize {
        self.by_object.get(object).map_or(0, Vec::len)
    }

    pub fn total(&self) -> usize {
        self.by_object.values().map(Vec::len).sum()
    }

    pub fn to_json(&self) -> String {
        let raw: BTreeMap<&str, Vec<[f64; 3]>> = self
            .by_object
            .iter()
            .map(|(k, v)| {
                (
                    k.as_str(),
                    v.iter().map(|g| [g.x, g.y, g.angle_deg]).collect(),
                )
            })
            .collect();
        serde_json::to_string_pretty(&raw).expect("labels serialise")
    }

    /// Writes `<dir>/labels.json` atomically (temporary file, then rename).
    pub fn save(&self, dir: &Path) -> Result<PathBuf, LabelsError> {
        self.save_file(dir, LABELS_FILE)
    }

    /// Writes `<dir>/<file>` atomically.
    pub fn save_file(&self, dir: &Path, file: &str) -> Result<PathBuf, LabelsError> {
        let path = dir.join(file);
        write_atomic(&path, self.to_json().as_bytes())?;
        Ok(path)
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a crash never
/// leaves a half-written file where user work was.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), LabelsError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|source| LabelsError::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|source| {
        let _ = std::fs::remove_file(&tmp);
        LabelsError::Write {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// Removes the temporary files that an interrupted atomic write left in `dir`: `<name>.tmp-<pid>`
/// of a process that no longer runs, and safetensors' `.tmpXXXXXX` files untouched for a minute.
/// Returns the files removed. Called when a command that writes into `dir` starts again.
pub fn remove_stale_temporaries(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut removed = Vec::new();
    for entry in entries.flatten() {
        let path = entry.path();
        let Some(name) = path.file_name().and_then(|n| n.to_str()) else {
            continue;
        };
        let ours_dead = name
            .rsplit_once(".tmp-")
            .and_then(|(_, pid)| pid.parse::<u32>().ok())
            .is_some_and(|pid| pid != std::process::id() && !process_alive(pid));
        let safetensors_stale = name.len() == 10
            && name.starts_with(".tmp")
            && name[4..].chars().all(|c| c.is_ascii_alphanumeric())
            && entry
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() >= 60);
        if (ours_dead || safetensors_stale)
            && entry.file_type().is_ok_and(|t| t.is_file())
            && std::fs::remove_file(&path).is_ok()
        {
            tracing::info!(file = %path.display(), "removed a temporary file an interrupted run left");
            removed.push(path);
        }
    }
    removed
}

/// Whether process `pid` runs (Linux's /proc; elsewhere assume it does, so nothing is removed).
fn process_alive(pid: u32) -> bool {
    if Path::new("/proc/self").exists() {
        Path::new("/proc").join(pid.to_string()).exists()
    } else {
        true
    }
}

/// Writes an 8-bit image (RGB, or a grey height image) atomically as PNG.
pub fn save_png_atomic<P>(
    path: &Path,
    image: &image::ImageBuffer<P, Vec<u8>>,
) -> Result<(), LabelsError>
where
    P: image::PixelWithColorType<Subpixel = u8>,
{
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|e| LabelsError::Image {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    write_atomic(path, &bytes)
}

/// FNV-1a, 64 bit, of a file's bytes as 16 hex digits: a stable fingerprint of the labels or a
/// checkpoint that made a result (not a security hash). None when the file cannot be read.
pub fn file_hash(path: &Path) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    Some(format!("{h:016x}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_homework_integers() {
        let dir = std::env::temp_dir().join(format!("pickmap-labels-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(
            Labels::load(&dir).unwrap().total(),
            0,
            "missing file is empty"
        );
        let mut labels = Labels::default();
        labels.by_object.insert(
            "YcbHammer".into(),
            vec![
                ImageGrasp::new(32.0, 70.0, 22.5),
                ImageGrasp::new(1.0, 2.0, 157.5),
            ],
        );
        labels.save(&dir).unwrap();
        assert_eq!(Labels::load(&dir).unwrap(), labels);
        // The homework writes integer pixels; they load too.
        std::fs::write(
            dir.join(LABELS_FILE),
            r#"{"YcbPowerDrill": [[10, 20, 45]]}"#,
        )
        .unwrap();
        let l = Labels::load(&dir).unwrap();
        assert_eq!(
            l.by_object["YcbPowerDrill"],
            vec![ImageGrasp::new(10.0, 20.0, 45.0)]
        );
        std::fs::write(dir.join(LABELS_FILE), r#"{"YcbPowerDrill": [[10, 20]]}"#).unwrap();
        let err = Labels::load(&dir).unwrap_err().to_string();
        assert!(err.contains("labels.json"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
