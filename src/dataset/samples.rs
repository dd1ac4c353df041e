//! A labels folder as training samples: each label's RGB image and grasp (and, where the folder has
//! `failures.json`, each failed grasp's), checked on the way in.

use std::path::{Path, PathBuf};

use super::labels::{
    FAILURES_FILE, LABELS_FILE, Labels, LabelsError, failure_image_name, image_name,
};
use crate::camera::IMAGE_SIZE;
use crate::grasp::ImageGrasp;

/// One labeled image.
#[derive(Debug, Clone)]
pub struct Sample {
    /// The object (or, for a failure, the failure reason).
    pub object: String,
    pub index: usize,
    pub image: image::RgbImage,
    pub grasp: ImageGrasp,
    /// A grasp that was tried and failed (a negative), not a label.
    pub failed: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    #[error(transparent)]
    Labels(#[from] LabelsError),
    #[error("{path}: missing image for label {index} of {object}")]
    MissingImage {
        path: PathBuf,
        object: String,
        index: usize,
    },
    #[error("{path}: cannot decode image: {message}")]
    BadImage { path: PathBuf, message: String },
    #[error("{path}: image is {width}x{height}, expected {expected}x{expected}")]
    WrongSize {
        path: PathBuf,
        width: u32,
        height: u32,
        expected: u32,
    },
    #[error("{path}: label {index} of {object} at ({x}, {y}) is outside the {size}x{size} image")]
    LabelOutside {
        path: PathBuf,
        object: String,
        index: usize,
        x: f64,
        y: f64,
        size: u32,
    },
    #[error("{dir}: no labels (labels.json is missing or empty)")]
    Empty { dir: PathBuf },
}

/// Loads every label of `dir` (homework layout) with its image, in object-name then label order.
pub fn load_samples(dir: &Path) -> Result<Vec<Sample>, DatasetError> {
    let out = load_list(dir, LABELS_FILE, image_name, false)?;
    if out.is_empty() {
        return Err(DatasetError::Empty {
            dir: dir.to_path_buf(),
        });
    }
    Ok(out)
}

/// Loads the failed grasps of `dir` (`failures.json`, reason then index order); none when the
/// folder has no such file.
pub fn load_failures(dir: &Path) -> Result<Vec<Sample>, DatasetError> {
    load_list(dir, FAILURES_FILE, failure_image_name, true)
}

fn load_list(
    dir: &Path,
    file: &str,
    name: fn(&str, usize) -> String,
    failed: bool,
) -> Result<Vec<Sample>, DatasetError> {
    let labels = Labels::load_file(dir, file)?;
    let labels_path = dir.join(file);
    let mut out = Vec::new();
    for (object, grasps) in &labels.by_object {
        for (index, grasp) in grasps.iter().enumerate() {
            let size = IMAGE_SIZE as f64;
            if !(0.0..size).contains(&grasp.x) || !(0.0..size).contains(&grasp.y) {
                return Err(DatasetError::LabelOutside {
                    path: labels_path.clone(),
                    object: object.clone(),
                    index,
                    x: grasp.x,
                    y: grasp.y,
                    size: IMAGE_SIZE,
                });
            }
            let path = dir.join(name(object, index));
            if !path.is_file() {
                return Err(DatasetError::MissingImage {
                    path,
                    object: object.clone(),
                    index,
                });
            }
            let decoded = image::open(&path).map_err(|e| DatasetError::BadImage {
                path: path.clone(),
                message: e.to_string(),
            })?;
            // A grey or 16-bit picture under an _rgb.png name is not a camera image of ours.
            use image::ColorType::{Rgb8, Rgba8};
            if !matches!(decoded.color(), Rgb8 | Rgba8) {
                return Err(DatasetError::BadImage {
                    path: path.clone(),
                    message: format!(
                        "its pixels are {:?}; expected 8-bit RGB or RGBA, as the camera writes",
                        decoded.color()
                    ),
                });
            }
            let image = decoded.to_rgb8();
            if image.dimensions() != (IMAGE_SIZE, IMAGE_SIZE) {
                let (width, height) = image.dimensions();
                return Err(DatasetError::WrongSize {
                    path,
                    width,
                    height,
                    expected: IMAGE_SIZE,
                });
            }
            out.push(Sample {
                object: object.clone(),
                index,
                image,
                grasp: *grasp,
                failed,
            });
        }
    }
    Ok(out)
}
