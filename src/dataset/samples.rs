//! A labels folder as training samples: each label's RGB image, height image where there is one,
//! and grasp (and, where the folder has `failures.json`, each failed grasp's), checked on the way in.

use std::path::{Path, PathBuf};

use super::labels::{
    FAILURES_FILE, LABELS_FILE, Labels, LabelsError, failure_image_name, height_image_name,
    image_name,
};
use crate::geometry::camera::IMAGE_SIZE;
use crate::geometry::grasp::ImageGrasp;

/// One labeled image.
#[derive(Debug, Clone)]
pub struct Sample {
    /// The object (or, for a failure, the failure reason).
    pub object: String,
    pub index: usize,
    pub image: image::RgbImage,
    /// Height above the tote floor, 1 mm a level (`<name>_height.png`); None where the folder has
    /// no height image for it (the homework's folders).
    pub height_mm: Option<image::GrayImage>,
    /// Where the height image is (or would be), for errors.
    pub height_path: PathBuf,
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
    #[error(
        "{path} is missing: a network that sees height needs a height image beside every label and failure (label and collect write them; the homework's folders have none)"
    )]
    MissingHeight { path: PathBuf },
    #[error("{dir}: no labels (labels.json is missing or empty)")]
    Empty { dir: PathBuf },
}

impl Sample {
    /// The frame a network sees.
    pub fn frame(&self) -> crate::learning::model::input::Frame<'_> {
        crate::learning::model::input::Frame {
            rgb: &self.image,
            height_mm: self.height_mm.as_ref(),
        }
    }

    /// RGB with the height in the fourth channel; an error names the missing height image.
    pub fn rgb_height(&self) -> Result<image::RgbaImage, DatasetError> {
        let height = self
            .height_mm
            .as_ref()
            .ok_or_else(|| DatasetError::MissingHeight {
                path: self.height_path.clone(),
            })?;
        crate::learning::model::input::rgb_height_image(&self.image, height).map_err(|message| {
            DatasetError::BadImage {
                path: self.height_path.clone(),
                message,
            }
        })
    }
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
            let rgb_name = name(object, index);
            let height_path = dir.join(height_image_name(&rgb_name));
            let path = dir.join(rgb_name);
            if !path.is_file() {
                return Err(DatasetError::MissingImage {
                    path,
                    object: object.clone(),
                    index,
                });
            }
            // A grey or 16-bit picture under an _rgb.png name is not a camera image of ours.
            use image::ColorType::{Rgb8, Rgba8};
            let image = open_camera_sized(
                &path,
                &[Rgb8, Rgba8],
                "8-bit RGB or RGBA, as the camera writes",
            )?
            .to_rgb8();
            let height_mm = match height_path.is_file() {
                true => Some(load_height(&height_path)?),
                false => None,
            };
            out.push(Sample {
                object: object.clone(),
                index,
                image,
                height_mm,
                height_path,
                grasp: *grasp,
                failed,
            });
        }
    }
    Ok(out)
}

/// A height image: 8-bit grey of the camera's size.
fn load_height(path: &Path) -> Result<image::GrayImage, DatasetError> {
    let what = "8-bit grey (1 mm a level), as a height image is";
    Ok(open_camera_sized(path, &[image::ColorType::L8], what)?.to_luma8())
}

/// The image at `path`, decoded, with one of the `accepted` pixel types (`what` names them) and the
/// camera's size.
fn open_camera_sized(
    path: &Path,
    accepted: &[image::ColorType],
    what: &str,
) -> Result<image::DynamicImage, DatasetError> {
    let decoded = image::open(path).map_err(|e| DatasetError::BadImage {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    if !accepted.contains(&decoded.color()) {
        return Err(DatasetError::BadImage {
            path: path.to_path_buf(),
            message: format!("its pixels are {:?}; expected {what}", decoded.color()),
        });
    }
    if (decoded.width(), decoded.height()) != (IMAGE_SIZE, IMAGE_SIZE) {
        return Err(DatasetError::WrongSize {
            path: path.to_path_buf(),
            width: decoded.width(),
            height: decoded.height(),
            expected: IMAGE_SIZE,
        });
    }
    Ok(decoded)
}
