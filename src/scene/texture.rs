//! A decoded RGBA8 texture with a process-unique id the renderer caches by.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::{SceneError, SceneResult};

static NEXT_TEXTURE_ID: AtomicU64 = AtomicU64::new(1);

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TextureId(pub u64);

/// RGBA8 pixels, rows top to bottom.
#[derive(Debug)]
pub struct Texture {
    pub id: TextureId,
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Texture {
    pub fn from_rgba(width: u32, height: u32, rgba: Vec<u8>) -> Arc<Self> {
        assert_eq!(
            rgba.len(),
            (width * height * 4) as usize,
            "RGBA buffer size"
        );
        Arc::new(Self {
            id: TextureId(NEXT_TEXTURE_ID.fetch_add(1, Ordering::Relaxed)),
            width,
            height,
            rgba,
        })
    }

    /// Loads a PNG texture.
    pub fn load(path: &Path) -> SceneResult<Arc<Self>> {
        let bytes = std::fs::read(path).map_err(|source| SceneError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let image = image::load_from_memory(&bytes)
            .map_err(|e| SceneError::BadTexture {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?
            .to_rgba8();
        let (width, height) = image.dimensions();
        Ok(Self::from_rgba(width, height, image.into_raw()))
    }
}
