//! A camera observation (RGB u8, depth in metres, instance mask) and how it is written to disk.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::geometry::camera::{Camera, CameraError};
use crate::geometry::grasp::{ImageGrasp, WorldGrasp};
use crate::vision::colormap::{mask_color, viridis_image};

/// Metres of height per grey level of [`Observation::height_image`].
pub const HEIGHT_M_PER_LEVEL: f64 = 0.001;

/// One camera frame, row-major, origin at the top-left pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    pub width: u32,
    pub height: u32,
    /// RGB, 3 bytes a pixel.
    pub rgb: Vec<u8>,
    /// Distance along the optical axis (m); the far plane where nothing was drawn.
    pub depth_m: Vec<f32>,
    /// Object index + 1 per pixel; 0 for everything else (ground, totes, robot).
    pub mask: Vec<u32>,
}

#[derive(Debug, thiserror::Error)]
pub enum ObservationError {
    #[error("pixel ({x}, {y}) is outside the {width}x{height} observation")]
    PixelOutside {
        x: i64,
        y: i64,
        width: u32,
        height: u32,
    },
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
}

/// An image grasp that cannot become a world grasp on this observation.
#[derive(Debug, thiserror::Error)]
pub enum GraspPixelError {
    #[error(transparent)]
    Observation(#[from] ObservationError),
    #[error(transparent)]
    Camera(#[from] CameraError),
}

impl Observation {
    /// The world grasp of an image grasp, with the depth this observation has at its (rounded) pixel.
    pub fn world_grasp(
        &self,
        camera: &Camera,
        grasp: &ImageGrasp,
    ) -> Result<WorldGrasp, GraspPixelError> {
        let depth_m = self.depth_at(grasp.x.round() as i64, grasp.y.round() as i64)?;
        Ok(camera.image_grasp_to_world(grasp, depth_m as f64)?)
    }

    fn index(&self, x: i64, y: i64) -> Result<usize, ObservationError> {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return Err(ObservationError::PixelOutside {
                x,
                y,
                width: self.width,
                height: self.height,
            });
        }
        Ok(y as usize * self.width as usize + x as usize)
    }

    pub fn depth_at(&self, x: i64, y: i64) -> Result<f32, ObservationError> {
        Ok(self.depth_m[self.index(x, y)?])
    }

    pub fn mask_at(&self, x: i64, y: i64) -> Result<u32, ObservationError> {
        Ok(self.mask[self.index(x, y)?])
    }

    pub fn rgb_at(&self, x: i64, y: i64) -> Result<[u8; 3], ObservationError> {
        let i = self.index(x, y)? * 3;
        Ok([self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]])
    }

    pub fn rgb_image(&self) -> image::RgbImage {
        image::RgbImage::from_raw(self.width, self.height, self.rgb.clone())
            .expect("rgb has width*height*3 bytes")
    }

    /// Depth colour-mapped with viridis between the nearest and farthest drawn depths (near = dark).
    pub fn depth_image(&self) -> image::RgbImage {
        let drawn = self.depth_m.iter().copied().filter(|d| d.is_finite());
        let (lo, hi) = drawn.fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), d| {
            (lo.min(d), hi.max(d))
        });
        viridis_image(&self.depth_m, self.width, self.height, lo, hi)
    }

    /// The height of each pixel's surface above tote 1's floor as 8-bit grey, 1 mm a level (0 at or
    /// below the floor, 255 at 255 mm and above; the totes' walls reach 188 mm), back-projected
    /// through `camera`: the height channel an RGB-and-height network sees.
    pub fn height_image(&self, camera: &Camera) -> image::GrayImage {
        let floor_m = crate::scene::workcell::TOTE_FLOOR_TOP_M;
        let pixels = (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .map(|(x, y)| {
                let depth_m = self.depth_m[(y * self.width + x) as usize] as f64;
                match camera.pixel_to_world(x as f64, y as f64, depth_m) {
                    Ok(p) if p.z.is_finite() => ((p.z - floor_m) / HEIGHT_M_PER_LEVEL)
                        .round()
                        .clamp(0.0, 255.0) as u8,
                    _ => 0,
                }
            })
            .collect();
        image::GrayImage::from_raw(self.width, self.height, pixels).expect("one value a pixel")
    }

    /// The mask with one colour per object.
    pub fn mask_color_image(&self) -> image::RgbImage {
        let pixels = self.mask.iter().flat_map(|&id| mask_color(id)).collect();
        image::RgbImage::from_raw(self.width, self.height, pixels)
            .expect("mask has width*height entries")
    }

    /// The mask ids as 8-bit grey (ids above 255 saturate), exact for up to 255 objects.
    pub fn mask_id_image(&self) -> image::GrayImage {
        let pixels = self.mask.iter().map(|&id| id.min(255) as u8).collect();
        image::GrayImage::from_raw(self.width, self.height, pixels)
            .expect("mask has width*height entries")
    }

    /// Writes `rgb.png`, `depth.png` (viridis), `depth.npy` (float32 metres, shape [height, width]),
    /// `mask.png` (ids as grey values) and `mask_color.png` into `dir`.
    pub fn save(&self, dir: &Path) -> Result<Vec<PathBuf>, ObservationError> {
        use crate::util::fs::{FsError, create_dir_all, save_png_atomic};
        create_dir_all(dir)?;
        let mut written = Vec::new();
        for (name, saved) in [
            (
                "rgb.png",
                save_png_atomic(&dir.join("rgb.png"), &self.rgb_image()),
            ),
            (
                "depth.png",
                save_png_atomic(&dir.join("depth.png"), &self.depth_image()),
            ),
            (
                "mask.png",
                save_png_atomic(&dir.join("mask.png"), &self.mask_id_image()),
            ),
            (
                "mask_color.png",
                save_png_atomic(&dir.join("mask_color.png"), &self.mask_color_image()),
            ),
        ] {
            saved?;
            written.push(dir.join(name));
        }
        let npy = dir.join("depth.npy");
        write_npy_f32(
            &npy,
            &self.depth_m,
            self.height as usize,
            self.width as usize,
        )
        .map_err(FsError::io(&npy))?;
        written.push(npy);
        Ok(written)
    }
}

/// Writes a 2-D little-endian float32 array in NumPy's `.npy` format (version 1.0).
pub fn write_npy_f32(path: &Path, values: &[f32], rows: usize, cols: usize) -> std::io::Result<()> {
    assert_eq!(values.len(), rows * cols, "npy shape");
    let mut header =
        format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    // Magic (6) + version (2) + length (2) + header + '\n' must be a multiple of 64.
    let unpadded = 10 + header.len() + 1;
    header.push_str(&" ".repeat(unpadded.next_multiple_of(64) - unpadded));
    header.push('\n');
    let mut bytes = Vec::with_capacity(10 + header.len() + values.len() * 4);
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for v in values {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    let mut file = std::fs::File::create(path)?;
    file.write_all(&bytes)
}

/// Reads back a file written by [`write_npy_f32`]: (rows, cols, values).
pub fn read_npy_f32(path: &Path) -> std::io::Result<(usize, usize, Vec<f32>)> {
    let bytes = std::fs::read(path)?;
    let bad = |m: &str| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("{}: {m}", path.display()),
        )
    };
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad("not an .npy file"));
    }
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(
        bytes
            .get(10..10 + header_len)
            .ok_or_else(|| bad("truncated header"))?,
    )
    .map_err(|_| bad("header is not text"))?;
    if !header.contains("'<f4'") {
        return Err(bad("not little-endian float32"));
    }
    let shape = header
        .split("'shape': (")
        .nth(1)
        .and_then(|s| s.split(')').next())
        .ok_or_else(|| bad("no shape"))?;
    let dims: Vec<usize> = shape
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let [rows, cols] = dims[..] else {
        return Err(bad("not 2-D"));
    };
    let data = &bytes[10 + header_len..];
    if data.len() != rows * cols * 4 {
        return Err(bad("data length does not match the shape"));
    }
    Ok((
        rows,
        cols,
        data.chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn npy_round_trip_and_header_alignment() {
        let dir = std::env::temp_dir().join(format!("pickmap-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("d.npy");
        let values: Vec<f32> = (0..12).map(|i| i as f32 * 0.25).collect();
        write_npy_f32(&path, &values, 3, 4).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
        assert_eq!((10 + header_len) % 64, 0);
        assert_eq!(read_npy_f32(&path).unwrap(), (3, 4, values));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn height_image_of_a_level_surface_is_its_height_above_the_floor() {
        // The homework camera looks straight down from 0.70711 m: a level surface at z has depth
        // 0.70711 - z at every pixel, and 0.112 m is 100 mm above the 12 mm tote floor.
        let camera = Camera::homework_top_down();
        let eye_m = crate::geometry::camera::HOMEWORK_CAMERA_HEIGHT_M;
        let n = 128 * 128;
        let mut o = Observation {
            width: 128,
            height: 128,
            rgb: vec![0; n * 3],
            depth_m: vec![(eye_m - 0.112) as f32; n],
            mask: vec![0; n],
        };
        o.depth_m[5] = (eye_m - 0.5) as f32; // 488 mm up: saturates
        o.depth_m[6] = eye_m as f32; // the ground, below the floor: 0
        o.depth_m[7] = camera.intrinsics.far_m as f32; // nothing drawn: 0
        let h = o.height_image(&camera);
        assert_eq!(h.dimensions(), (128, 128));
        assert!(
            h.pixels().skip(8).all(|p| p[0] == 100),
            "{:?}",
            &h.as_raw()[..16]
        );
        assert_eq!(&h.as_raw()[5..8], &[255, 0, 0]);
    }

    #[test]
    fn pixel_outside_is_an_error() {
        let o = Observation {
            width: 2,
            height: 2,
            rgb: vec![0; 12],
            depth_m: vec![1.0; 4],
            mask: vec![0; 4],
        };
        assert!(o.depth_at(1, 1).is_ok());
        assert!(matches!(
            o.depth_at(2, 0),
            Err(ObservationError::PixelOutside { .. })
        ));
        assert!(matches!(
            o.mask_at(0, -1),
            Err(ObservationError::PixelOutside { .. })
        ));
    }
}
