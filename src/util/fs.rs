//! Files that hold user work: atomic writes, the clean-up of what an interrupted write left, and a
//! stable fingerprint of a file's bytes.

use std::io::Write;
use std::path::{Path, PathBuf};

/// A file operation failed; `path` is the file or folder it was on, `source` why.
#[derive(Debug, thiserror::Error)]
pub enum FsError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot encode the image {path}: {source}")]
    Image {
        path: PathBuf,
        source: image::ImageError,
    },
}

impl FsError {
    /// The io error `source` on `path`.
    pub fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Self + '_ {
        move |source| Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Creates `dir` and its parents.
pub fn create_dir_all(dir: &Path) -> Result<(), FsError> {
    std::fs::create_dir_all(dir).map_err(FsError::io(dir))
}

/// Removes the file `path` if it is there (a report from an earlier run must not pass for this
/// run's if this run fails).
pub fn remove_if_present(path: &Path) -> Result<(), FsError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(FsError::io(path)(e)),
        _ => Ok(()),
    }
}

/// Encodes `image` as PNG and writes it to `path` atomically.
pub fn save_png_atomic<P>(
    path: &Path,
    image: &image::ImageBuffer<P, Vec<u8>>,
) -> Result<(), FsError>
where
    P: image::PixelWithColorType<Subpixel = u8>,
{
    let mut bytes = Vec::new();
    image
        .write_to(
            &mut std::io::Cursor::new(&mut bytes),
            image::ImageFormat::Png,
        )
        .map_err(|source| FsError::Image {
            path: path.to_path_buf(),
            source,
        })?;
    write_atomic(path, &bytes)
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a rename, so a crash never
/// leaves a half-written file where user work was.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FsError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|source| FsError::Io {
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
        FsError::Io {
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

/// FNV-1a, 64 bit, of a file's bytes as 16 hex digits: a stable fingerprint of the labels or a
/// checkpoint that made a result (not a security hash). None when the file cannot be read.
pub fn file_hash(path: &Path) -> Option<String> {
    let bytes = std::fs::read(path).ok()?;
    let h = bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    });
    Some(format!("{h:016x}"))
}
