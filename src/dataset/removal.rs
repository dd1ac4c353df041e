//! Removing one saved label (or recorded failure) from a labels folder: its images move to
//! `removed/`, the later images of the same list are renumbered down, and the JSON is rewritten.

use std::path::{Path, PathBuf};

use super::labels::{
    FAILURES_FILE, LABELS_FILE, Labels, LabelsError, failure_image_name, height_image_name,
    image_name,
};

/// Which list of a labels folder an entry belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum EntryList {
    /// `labels.json`, keyed by object, images `<Object>_<i>_rgb.png`.
    Labels,
    /// `failures.json`, keyed by failure reason, images `failed_<reason>_<i>_rgb.png`.
    Failures,
}

impl EntryList {
    pub fn file(self) -> &'static str {
        match self {
            Self::Labels => LABELS_FILE,
            Self::Failures => FAILURES_FILE,
        }
    }

    /// The RGB image name of entry `index` under `key`.
    pub fn image_name(self, key: &str, index: usize) -> String {
        match self {
            Self::Labels => image_name(key, index),
            Self::Failures => failure_image_name(key, index),
        }
    }
}

/// Where removed images go, inside the labels folder (kept, so a removal can be undone by hand).
pub const REMOVED_DIR: &str = "removed";

#[derive(Debug, thiserror::Error)]
pub enum RemovalError {
    #[error("{file} in {dir} has no entry {index} under \"{key}\" (it has {count})")]
    NoSuchEntry {
        dir: PathBuf,
        file: &'static str,
        key: String,
        index: usize,
        count: usize,
    },
    #[error(transparent)]
    Labels(#[from] LabelsError),
    #[error("cannot move {from} to {to}: {source}")]
    Move {
        from: PathBuf,
        to: PathBuf,
        source: std::io::Error,
    },
}

/// Removes entry `index` under `key` from `list` of the folder `dir` (whose entries `entries` holds,
/// as loaded from it). The entry's RGB and height images move to `<dir>/removed/` under a name that
/// is not taken yet; each later image of the same key is renamed one index down, so the folder stays
/// in the homework's format; then the JSON is rewritten atomically. Returns where the RGB image went.
///
/// The images move before the JSON changes: an interrupted removal leaves every image on disk, and
/// a JSON that lists one entry more than there are images, which loading the folder reports (its
/// last image is missing) instead of pairing grasps with the wrong images.
pub fn remove_entry(
    dir: &Path,
    list: EntryList,
    entries: &mut Labels,
    key: &str,
    index: usize,
) -> Result<PathBuf, RemovalError> {
    let count = entries.count(key);
    if index >= count {
        return Err(RemovalError::NoSuchEntry {
            dir: dir.to_path_buf(),
            file: list.file(),
            key: key.to_string(),
            index,
            count,
        });
    }
    let removed_dir = dir.join(REMOVED_DIR);
    crate::util::fs::create_dir_all(&removed_dir).map_err(LabelsError::from)?;
    let rgb = list.image_name(key, index);
    let stem = rgb.trim_end_matches("_rgb.png").to_string();
    let free = (0..)
        .map(|n| {
            if n == 0 {
                stem.clone()
            } else {
                format!("{stem}.{n}")
            }
        })
        .find(|s| !removed_dir.join(format!("{s}_rgb.png")).exists())
        .expect("some name is free");
    let moved_rgb = removed_dir.join(format!("{free}_rgb.png"));
    move_if_present(&dir.join(&rgb), &moved_rgb)?;
    move_if_present(
        &dir.join(height_image_name(&rgb)),
        &removed_dir.join(format!("{free}_height.png")),
    )?;
    for later in index + 1..count {
        let from = list.image_name(key, later);
        let to = list.image_name(key, later - 1);
        move_if_present(&dir.join(&from), &dir.join(&to))?;
        move_if_present(
            &dir.join(height_image_name(&from)),
            &dir.join(height_image_name(&to)),
        )?;
    }
    // `entries` changes only once the JSON on disk does, so memory never runs ahead of the file.
    let mut after = entries.clone();
    if let Some(v) = after.by_object.get_mut(key) {
        v.remove(index);
        if v.is_empty() {
            after.by_object.remove(key);
        }
    }
    after.save_file(dir, list.file())?;
    *entries = after;
    Ok(moved_rgb)
}

fn move_if_present(from: &Path, to: &Path) -> Result<(), RemovalError> {
    match std::fs::rename(from, to) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(source) => Err(RemovalError::Move {
            from: from.to_path_buf(),
            to: to.to_path_buf(),
            source,
        }),
    }
}
