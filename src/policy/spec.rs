//! A policy as the command line names it: `oracle`, `random`, a shipped model's name, or the path of
//! a checkpoint whose kind is read from its `.json` sidecar.

use std::path::{Path, PathBuf};

use super::{LearnedPolicy, OraclePolicy, Policy, RandomPolicy};
use crate::learning::model::{ModelError, ModelKind, Net, named_model};

#[derive(Debug, thiserror::Error)]
pub enum PolicySpecError {
    #[error(
        "unknown policy '{text}': expected oracle, random, affordance, affordance_improved, \
         action_regression, or the path of a checkpoint (.safetensors with its .json sidecar)"
    )]
    Unknown { text: String },
    #[error("checkpoint {path} does not exist")]
    Missing { path: PathBuf },
    #[error("a checkpoint is for trained models, not the {policy} policy")]
    CheckpointForNonModel { policy: String },
    #[error(
        "checkpoint {path} has no readable sidecar {sidecar} to say its model kind ({message}); \
         training writes one beside each checkpoint (best.safetensors + best.json), or write \
         {{\"model\": \"affordance\"}} (or \"action_regression\") there"
    )]
    Sidecar {
        path: PathBuf,
        sidecar: PathBuf,
        message: String,
    },
    #[error(
        "cannot load the {policy} policy from {path} (train one with `pickmap train --model {kind}`): {source}"
    )]
    Load {
        policy: String,
        kind: &'static str,
        path: PathBuf,
        source: Box<ModelError>,
    },
}

/// A policy to build, once per worker.
#[derive(Debug, Clone, PartialEq)]
pub enum PolicySpec {
    Oracle,
    Random,
    Model {
        /// As given on the command line.
        label: String,
        kind: ModelKind,
        checkpoint: PathBuf,
    },
}

impl PolicySpec {
    /// Parses `text`; shipped models' checkpoints are looked up under `data_dir`
    /// (`<data_dir>/<model>/best.safetensors`).
    pub fn parse(text: &str, data_dir: &Path) -> Result<Self, PolicySpecError> {
        match text {
            "oracle" => return Ok(Self::Oracle),
            "random" => return Ok(Self::Random),
            _ => {}
        }
        if let Ok((kind, folder)) = named_model(text) {
            return Ok(Self::Model {
                label: text.to_string(),
                kind,
                checkpoint: data_dir.join(folder).join("best.safetensors"),
            });
        }
        let path = PathBuf::from(text);
        let looks_like_path = path.extension().is_some_and(|e| e == "safetensors")
            || text.contains(std::path::MAIN_SEPARATOR)
            || path.exists();
        if !looks_like_path {
            return Err(PolicySpecError::Unknown {
                text: text.to_string(),
            });
        }
        if !path.is_file() {
            return Err(PolicySpecError::Missing { path });
        }
        let sidecar = crate::learning::model::checkpoint::sidecar_path(&path);
        let sidecar_err = |message: String| PolicySpecError::Sidecar {
            path: path.clone(),
            sidecar: sidecar.clone(),
            message,
        };
        #[derive(serde::Deserialize)]
        struct Sidecar {
            model: ModelKind,
        }
        let bytes = std::fs::read(&sidecar).map_err(|e| sidecar_err(e.to_string()))?;
        let Sidecar { model } =
            serde_json::from_slice(&bytes).map_err(|e| sidecar_err(e.to_string()))?;
        Ok(Self::Model {
            label: text.to_string(),
            kind: model,
            checkpoint: path,
        })
    }

    /// The same model read from `checkpoint` instead of its default one (e.g. `eval --checkpoint`).
    pub fn with_checkpoint(self, checkpoint: PathBuf) -> Result<Self, PolicySpecError> {
        match self {
            Self::Model { label, kind, .. } => Ok(Self::Model {
                label,
                kind,
                checkpoint,
            }),
            other => Err(PolicySpecError::CheckpointForNonModel {
                policy: other.label().to_string(),
            }),
        }
    }

    /// Where an evaluation of this policy writes by default: its checkpoint's folder, else
    /// `out/<label>`.
    pub fn default_out_dir(&self) -> PathBuf {
        match self.checkpoint() {
            Some(path) => path.parent().map(PathBuf::from).unwrap_or_default(),
            None => PathBuf::from("out").join(self.label()),
        }
    }

    /// The name reports use: the text it was parsed from.
    pub fn label(&self) -> &str {
        match self {
            Self::Oracle => "oracle",
            Self::Random => "random",
            Self::Model { label, .. } => label,
        }
    }

    pub fn checkpoint(&self) -> Option<&Path> {
        match self {
            Self::Model { checkpoint, .. } => Some(checkpoint),
            _ => None,
        }
    }

    /// A fresh policy. `seed` seeds the random baseline (which [`Policy::begin_bin`] reseeds);
    /// `n_past_actions` is the learned policies' failure suppression of the last attempts; they get
    /// [`LearnedPolicy::with_bin_picking_rules`].
    pub fn build(
        &self,
        n_past_actions: usize,
        seed: u64,
    ) -> Result<Box<dyn Policy>, PolicySpecError> {
        Ok(match self {
            Self::Oracle => Box::new(OraclePolicy::bin_picker()),
            Self::Random => Box::new(RandomPolicy::new(seed)),
            Self::Model {
                label,
                kind,
                checkpoint,
            } => {
                let (net, _) =
                    Net::load(*kind, checkpoint, &candle_core::Device::Cpu).map_err(|source| {
                        PolicySpecError::Load {
                            policy: label.clone(),
                            kind: kind.name(),
                            path: checkpoint.clone(),
                            source: Box::new(source),
                        }
                    })?;
                Box::new(
                    LearnedPolicy::new(
                        net,
                        label.clone(),
                        n_past_actions,
                        Some(checkpoint.clone()),
                    )
                    .with_bin_picking_rules(),
                )
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_names_and_checkpoint_paths() {
        let data = Path::new("data");
        assert_eq!(
            PolicySpec::parse("oracle", data).unwrap(),
            PolicySpec::Oracle
        );
        assert_eq!(
            PolicySpec::parse("random", data).unwrap(),
            PolicySpec::Random
        );
        let improved = PolicySpec::parse("affordance_improved", data).unwrap();
        assert_eq!(
            improved.checkpoint(),
            Some(Path::new("data/affordance_improved/best.safetensors"))
        );
        assert_eq!(improved.label(), "affordance_improved");
        assert!(matches!(
            PolicySpec::parse("oracel", data),
            Err(PolicySpecError::Unknown { .. })
        ));
        // A path that does not exist, and one without a sidecar, cannot say their kind.
        let dir = std::env::temp_dir().join(format!("pickmap-spec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ckpt = dir.join("model.safetensors");
        let text = ckpt.to_string_lossy().into_owned();
        assert!(matches!(
            PolicySpec::parse(&text, data),
            Err(PolicySpecError::Missing { .. })
        ));
        std::fs::write(&ckpt, b"weights").unwrap();
        assert!(matches!(
            PolicySpec::parse(&text, data),
            Err(PolicySpecError::Sidecar { .. })
        ));
        std::fs::write(dir.join("model.json"), r#"{"model": "action_regression"}"#).unwrap();
        let spec = PolicySpec::parse(&text, data).unwrap();
        assert!(matches!(
            spec,
            PolicySpec::Model {
                kind: ModelKind::ActionRegression,
                ..
            }
        ));
        assert_eq!(spec.label(), text);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
