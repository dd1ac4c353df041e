//! What the window remembers between runs (its size, the panels' widths and view
//! choices), in a small JSON file under the user's config folder.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// The remembered state; every field is optional, so an older or partial file still loads.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WindowState {
    /// Inner size of the window (points).
    pub size: Option<[f32; 2]>,
    pub label_side_width: Option<f32>,
    pub label_fit_camera: Option<bool>,
    pub label_full_size_views: Option<bool>,
    pub label_zoom: Option<f32>,
    pub label_speed: Option<f32>,
    pub overlay_alpha: Option<f32>,
    pub eval_side_width: Option<f32>,
}

/// `$XDG_CONFIG_HOME/pickmap/window.json`, else `$HOME/.config/pickmap/window.json`.
pub fn default_path() -> Option<PathBuf> {
    let config = std::env::var_os("XDG_CONFIG_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
    Some(config.join("pickmap").join("window.json"))
}

impl WindowState {
    /// Reads `path`; a missing file is the default state, a damaged one too, with a note why.
    pub fn load(path: &Path) -> (Self, Option<String>) {
        match std::fs::read_to_string(path) {
            Ok(text) => match serde_json::from_str(&text) {
                Ok(state) => (state, None),
                Err(e) => (
                    Self::default(),
                    Some(format!("{} ignored: {e}", path.display())),
                ),
            },
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => (Self::default(), None),
            Err(e) => (
                Self::default(),
                Some(format!("{} not read: {e}", path.display())),
            ),
        }
    }

    /// Writes the state to `path` atomically.
    pub fn save(&self, path: &Path) -> Result<(), String> {
        let text = serde_json::to_string_pretty(self).map_err(|e| e.to_string())?;
        crate::util::fs::write_atomic(path, text.as_bytes()).map_err(|e| e.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_round_trips_and_a_damaged_file_is_the_default() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("pickmap").join("window.json");
        assert_eq!(WindowState::load(&path), (WindowState::default(), None));
        let state = WindowState {
            size: Some([1920.0, 1080.0]),
            label_side_width: Some(700.0),
            ..Default::default()
        };
        state.save(&path).unwrap();
        assert_eq!(WindowState::load(&path).0, state);
        std::fs::write(&path, "{ not json").unwrap();
        let (loaded, note) = WindowState::load(&path);
        assert_eq!(loaded, WindowState::default());
        assert!(note.unwrap().contains("ignored"));
    }
}
