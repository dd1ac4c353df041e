//! Object sets in the homework layout: `<dir>/<Name>/model.urdf`, plus the train/test split.

use std::path::{Path, PathBuf};

use super::description::Model;
use super::error::{SceneError, SceneResult};
use super::urdf::load_urdf;

/// The homework's training objects (split.csv "train").
pub const TRAIN_OBJECTS: [&str; 5] = [
    "YcbHammer",
    "YcbMediumClamp",
    "YcbMustardBottle",
    "YcbPowerDrill",
    "YcbTomatoSoupCan",
];
/// The homework's test objects (split.csv "test").
pub const TEST_OBJECTS: [&str; 10] = [
    "YcbBanana",
    "YcbChipsCan",
    "YcbFoamBrick",
    "YcbGelatinBox",
    "YcbMasterChefCan",
    "YcbPear",
    "YcbPottedMeatCan",
    "YcbScissors",
    "YcbStrawberry",
    "YcbTennisBall",
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    Train,
    Test,
}

/// A folder of objects in the homework layout.
#[derive(Debug, Clone)]
pub struct ObjectSet {
    pub dir: PathBuf,
    /// Object names, sorted (the folder names that hold a `model.urdf`).
    pub names: Vec<String>,
    /// (name, split) from `split.csv` when the set has one (in the folder or its parent).
    pub split: Vec<(String, Split)>,
}

/// The asset folder of the checkout this crate was built from (the command line chooses its own:
/// `pickmap::cli::assets_dir`; the library takes whichever folder it is handed).
pub fn built_in_assets_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("assets")
}

impl ObjectSet {
    /// The shipped objects of the asset folder `assets`.
    pub fn shipped_dir(assets: &Path) -> PathBuf {
        assets.join("objects")
    }

    pub fn open(dir: &Path) -> SceneResult<Self> {
        let entries = std::fs::read_dir(dir).map_err(|source| SceneError::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        let mut names = Vec::new();
        let mut without_urdf = Vec::new();
        for entry in entries {
            let entry = entry.map_err(|source| SceneError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
            let Some(name) = entry.file_name().to_str().map(str::to_string) else {
                continue;
            };
            if entry.path().join("model.urdf").is_file() {
                names.push(name);
            } else if entry.path().is_dir() && !name.starts_with('.') {
                without_urdf.push(name);
            }
        }
        names.sort();
        without_urdf.sort();
        if names.is_empty() {
            return Err(SceneError::ObjectSet {
                dir: dir.to_path_buf(),
                message: "no <Name>/model.urdf inside".into(),
            });
        }
        let split_path = [
            dir.join("split.csv"),
            dir.parent()
                .map(|p| p.join("split.csv"))
                .unwrap_or_default(),
        ]
        .into_iter()
        .find(|p| p.is_file());
        let split = match &split_path {
            Some(p) => parse_split(p)?,
            None => Vec::new(),
        };
        // Mask ids follow the folder order: a folder that silently dropped out would shift them.
        if let Some((name, _)) = split.iter().find(|(n, _)| without_urdf.contains(n)) {
            return Err(SceneError::ObjectSet {
                dir: dir.to_path_buf(),
                message: format!(
                    "folder '{name}' is listed in {} but has no model.urdf",
                    split_path.as_deref().unwrap_or(dir).display()
                ),
            });
        }
        for name in &without_urdf {
            tracing::warn!(set = %dir.display(), folder = %name, "folder without model.urdf: not an object of this set");
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            names,
            split,
        })
    }

    pub fn urdf_path(&self, name: &str) -> PathBuf {
        self.dir.join(name).join("model.urdf")
    }

    /// The object in folder `name`, named `name` whatever its URDF's robot is called.
    pub fn load(&self, name: &str) -> SceneResult<Model> {
        if !self.names.iter().any(|n| n == name) {
            return Err(SceneError::ObjectSet {
                dir: self.dir.clone(),
                message: format!("no object '{name}' (has: {})", self.names.join(", ")),
            });
        }
        // The homework's files name every robot "model.urdf": an object is named by its folder.
        let mut model = load_urdf(&self.urdf_path(name))?;
        model.name = name.to_string();
        Ok(model)
    }

    /// The set's folder, then one line per object with its link count and mass.
    pub fn describe(&self) -> SceneResult<String> {
        let mut text = format!(
            "object set {}: {} objects",
            self.dir.display(),
            self.names.len()
        );
        for name in &self.names {
            let model = self.load(name)?;
            text += &format!(
                "\n  {name}: {} links, {:.3} kg",
                model.links.len(),
                model.mass_kg()
            );
        }
        Ok(text)
    }

    /// The objects a command names, each checked against the set (an unknown name is an error that
    /// lists the set's objects); every object of the set when none are named.
    pub fn resolve(&self, requested: &[String]) -> SceneResult<Vec<String>> {
        if requested.is_empty() {
            return Ok(self.names.clone());
        }
        match requested.iter().find(|n| !self.names.contains(n)) {
            Some(name) => Err(SceneError::ObjectSet {
                dir: self.dir.clone(),
                message: format!(
                    "object '{name}' is not in the set (it has: {})",
                    self.names.join(", ")
                ),
            }),
            None => Ok(requested.to_vec()),
        }
    }

    /// As [`Self::resolve`], but the training split when none are named (so test objects stay unseen).
    pub fn resolve_or_training(&self, requested: &[String]) -> SceneResult<Vec<String>> {
        match requested.is_empty() {
            true => self.names_in(Split::Train),
            false => self.resolve(requested),
        }
    }

    /// Names in a split: from `split.csv` if present, else the homework's lists. Every name must be
    /// an object of the set: a split that names a missing object is an error naming it.
    pub fn names_in(&self, split: Split) -> SceneResult<Vec<String>> {
        let names: Vec<String> = if self.split.is_empty() {
            let list: &[&str] = match split {
                Split::Train => &TRAIN_OBJECTS,
                Split::Test => &TEST_OBJECTS,
            };
            list.iter().map(|s| s.to_string()).collect()
        } else {
            self.split
                .iter()
                .filter(|(_, s)| *s == split)
                .map(|(n, _)| n.clone())
                .collect()
        };
        let missing: Vec<&str> = (names.iter())
            .filter(|n| !self.names.contains(n))
            .map(String::as_str)
            .collect();
        if !missing.is_empty() {
            let source = if self.split.is_empty() {
                "the homework's split (the set has no split.csv)"
            } else {
                "its split.csv"
            };
            return Err(SceneError::ObjectSet {
                dir: self.dir.clone(),
                message: format!(
                    "{source} names {}, which the set does not hold (it has: {}); add a split.csv of name,train|test lines",
                    missing.join(", "),
                    self.names.join(", ")
                ),
            });
        }
        Ok(names)
    }
}

/// `split.csv`: one `name,train|test` per line; a header line and blank lines are skipped.
pub fn parse_split(path: &Path) -> SceneResult<Vec<(String, Split)>> {
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let split = match fields.get(1).map(|s| s.to_ascii_lowercase()).as_deref() {
            Some("train") => Split::Train,
            Some("test") => Split::Test,
            _ if i == 0 => continue, // header
            _ => {
                return Err(SceneError::ObjectSet {
                    dir: path.to_path_buf(),
                    message: format!(
                        "line {}: expected 'name,train' or 'name,test', got '{line}'",
                        i + 1
                    ),
                });
            }
        };
        out.push((fields[0].to_string(), split));
    }
    Ok(out)
}
