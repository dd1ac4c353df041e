//! Scene descriptions: URDF and mesh loading into plain data, the workcell, object sets and snapshots.

pub mod chain;
pub mod description;
pub mod error;
pub mod gripper_geometry;
pub mod mesh;
pub mod mesh_export;
pub mod mesh_file;
pub mod object_set;
pub mod placement;
pub mod procedural;
pub mod setup;
pub mod snapshot;
pub mod texture;
pub mod urdf;
pub mod workcell;

pub use description::{Material, Model};
pub use error::{SceneError, SceneResult};
pub use gripper_geometry::GripperGeometry;
pub use object_set::ObjectSet;
pub use snapshot::{DrawItem, SceneSnapshot};
pub use workcell::Workcell;
