//! Typed errors of scene loading; each names the file and the element at fault.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("malformed URDF {path}: {message}")]
    MalformedUrdf { path: PathBuf, message: String },
    #[error(
        "URDF {path}, link '{link}': unknown geometry <{element}> (expected box, cylinder, sphere, capsule or mesh)"
    )]
    UnknownGeometry {
        path: PathBuf,
        link: String,
        element: String,
    },
    #[error("URDF {urdf}, link '{link}': mesh file {mesh} does not exist")]
    MissingMesh {
        urdf: PathBuf,
        link: String,
        mesh: PathBuf,
    },
    #[error("mesh {mesh}: texture {texture} does not exist")]
    MissingTexture { mesh: PathBuf, texture: PathBuf },
    #[error("URDF {urdf}, link '{link}': material '{material}': texture {texture} does not exist")]
    MissingMaterialTexture {
        urdf: PathBuf,
        link: String,
        material: String,
        texture: PathBuf,
    },
    #[error("cannot decode texture {path}: {message}")]
    BadTexture { path: PathBuf, message: String },
    #[error("mesh {path}: {message}")]
    BadMesh { path: PathBuf, message: String },
    #[error("mesh {path}: unsupported format '{extension}' (expected .obj or .stl)")]
    UnsupportedMesh { path: PathBuf, extension: String },
    #[error("URDF {path}, {number}")]
    BadNumber {
        path: PathBuf,
        number: Box<BadNumber>,
    },
    #[error("URDF {path}: {message}")]
    BadStructure { path: PathBuf, message: String },
    #[error("object set {dir}: {message}")]
    ObjectSet { dir: PathBuf, message: String },
}

/// A number in a URDF that does not parse, is not finite or is out of range.
#[derive(Debug, Clone, PartialEq)]
pub struct BadNumber {
    /// `link 'name'`, `joint 'name'`, or `robot` for a top-level material.
    pub owner: String,
    /// The element path inside its owner, e.g. `collision/geometry/box`.
    pub element: String,
    pub attribute: String,
    pub value: String,
    pub expected: String,
}

impl std::fmt::Display for BadNumber {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: <{} {}=\"{}\">: expected {}",
            self.owner, self.element, self.attribute, self.value, self.expected
        )
    }
}

pub type SceneResult<T> = Result<T, SceneError>;
