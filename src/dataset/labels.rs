//! `labels.json` (`{"YcbHammer": [[x, y, angle_deg], ...], ...}`) and `<Name>_<i>_rgb.png`, written
//! atomically; failed grasps, when recorded, in `failures.json` (same format, keyed by failure reason)
//! and `failed_<reason>_<i>_rgb.png`, which homework loaders never look at.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::geometry::grasp::ImageGrasp;
use crate::util::fs::{self, FsError};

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
    #[error(transparent)]
    Fs(#[from] FsError),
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
    fs::save_png_atomic(
        &dir.join(height_image_name(rgb_name)),
        &observation.height_image(camera),
    )?;
    Ok(fs::save_png_atomic(
        &dir.join(rgb_name),
        &observation.rgb_image(),
    )?)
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
        fs::write_atomic(&path, self.to_json().as_bytes())?;
        Ok(path)
    }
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
