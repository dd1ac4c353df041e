//! candle models: the homework's MiniUNet (affordance), the action-regression baseline, their seeded
//! initialisation, the losses and checkpoint files.

pub mod action_regression;
pub mod checkpoint;
pub mod fast_conv;
pub mod fast_pool;
pub mod fast_upconv;
pub mod init;
pub mod input;
pub mod loss;
pub mod mini_unet;
pub mod op_profile;
pub mod pickle_depth;
pub mod predict;
pub mod winograd;

use std::collections::BTreeMap;
use std::path::Path;

use candle_core::Device;
use candle_nn::VarMap;

use action_regression::ActionRegression;
use init::ParamSpec;
use input::ModelInput;
use mini_unet::MiniUNet;

/// The homework's optimiser: Adam (candle's AdamW with no weight decay) at `learning_rate`.
pub fn adam(
    vars: Vec<candle_core::Var>,
    learning_rate: f64,
) -> candle_core::Result<candle_nn::AdamW> {
    <candle_nn::AdamW as candle_nn::Optimizer>::new(
        vars,
        candle_nn::ParamsAdamW {
            lr: learning_rate,
            weight_decay: 0.0,
            ..Default::default()
        },
    )
}

/// Which network a checkpoint or a training run is about.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, clap::ValueEnum,
)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
pub enum ModelKind {
    /// The MiniUNet affordance map over 8 rotations.
    Affordance,
    /// The (x, y, angle) regression baseline.
    #[value(alias = "action-regression")]
    ActionRegression,
}

impl ModelKind {
    /// The homework's name (also the `data/<name>/` folder).
    pub fn name(self) -> &'static str {
        match self {
            Self::Affordance => "affordance",
            Self::ActionRegression => "action_regression",
        }
    }

    /// The homework's epoch count for this model.
    pub fn default_epochs(self) -> usize {
        match self {
            Self::Affordance => crate::evaluation::protocol::AFFORDANCE_EPOCHS,
            Self::ActionRegression => crate::evaluation::protocol::ACTION_REGRESSION_EPOCHS,
        }
    }

    pub fn param_specs(self) -> BTreeMap<String, ParamSpec> {
        match self {
            Self::Affordance => mini_unet::param_specs(),
            Self::ActionRegression => action_regression::param_specs(),
        }
    }

    /// The parameters of this kind of network seeing `input` (the regression baseline sees RGB only).
    pub fn param_specs_for(self, input: ModelInput) -> BTreeMap<String, ParamSpec> {
        match self {
            Self::Affordance => mini_unet::param_specs_for(input),
            Self::ActionRegression => action_regression::param_specs(),
        }
    }

    /// Whether this kind of network can see `input`.
    pub fn takes(self, input: ModelInput) -> bool {
        self == Self::Affordance || input == ModelInput::Rgb
    }
}

/// The affordance network trained on the clutter labels (`pickmap collect`), kept in its own folder.
pub const IMPROVED_MODEL: &str = "affordance_improved";

/// A model as `eval --model` names it: a kind's name, or [`IMPROVED_MODEL`]. Returns the network kind
/// and the folder under the data folder that holds its checkpoint.
pub fn named_model(name: &str) -> Result<(ModelKind, &'static str), String> {
    if name == IMPROVED_MODEL {
        return Ok((ModelKind::Affordance, IMPROVED_MODEL));
    }
    let kind = <ModelKind as clap::ValueEnum>::from_str(name, false).map_err(|_| {
        format!(
            "unknown model '{name}' (expected {IMPROVED_MODEL}, affordance or action_regression)"
        )
    })?;
    Ok((kind, kind.name()))
}

/// A network of either kind with its parameters.
// A handful of these exist at a time; boxing would only add a pointer chase.
#[allow(clippy::large_enum_variant)]
pub enum Net {
    Affordance(MiniUNet),
    ActionRegression(ActionRegression),
}

impl Net {
    /// Seeded weights (sorted-name ChaCha8 draw) of an RGB network, held in the returned `VarMap`.
    pub fn new_seeded(
        kind: ModelKind,
        seed: u64,
        device: &Device,
    ) -> candle_core::Result<(Self, VarMap)> {
        Self::new_seeded_for(kind, ModelInput::Rgb, seed, device)
    }

    /// [`Net::new_seeded`] for a network that sees `input`.
    pub fn new_seeded_for(
        kind: ModelKind,
        input: ModelInput,
        seed: u64,
        device: &Device,
    ) -> candle_core::Result<(Self, VarMap)> {
        Self::new_seeded_of(kind, input, false, seed, device)
    }

    /// [`Net::new_seeded_for`], the affordance network with its extra level if `deep`
    /// ([`MiniUNet::is_deep`]; the action-regression network has no deep variant).
    pub fn new_seeded_of(
        kind: ModelKind,
        input: ModelInput,
        deep: bool,
        seed: u64,
        device: &Device,
    ) -> candle_core::Result<(Self, VarMap)> {
        if !kind.takes(input) {
            candle_core::bail!("{} sees RGB only, not {input}", kind.name());
        }
        if deep && kind != ModelKind::Affordance {
            candle_core::bail!("{} has no deep variant", kind.name());
        }
        Ok(match kind {
            ModelKind::Affordance => {
                let (m, v) = MiniUNet::new_seeded_of(input, deep, seed, device)?;
                (Self::Affordance(m), v)
            }
            ModelKind::ActionRegression => {
                let (m, v) = ActionRegression::new_seeded(seed, device)?;
                (Self::ActionRegression(m), v)
            }
        })
    }

    /// A network of `kind` with the weights of checkpoint `path` (every tensor and shape checked),
    /// seeing the input its sidecar records ([`checkpoint::recorded_input`]).
    pub fn load(
        kind: ModelKind,
        path: &Path,
        device: &Device,
    ) -> Result<(Self, VarMap), ModelError> {
        let input = checkpoint::recorded_input(path)?;
        let all = checkpoint::read(path, device)?;
        // Only the deep network has the extra level's tensors.
        let deep = kind == ModelKind::Affordance
            && all.contains_key(&format!("{}.weight", mini_unet::DEEP_LAYER));
        let specs = match kind {
            ModelKind::Affordance => mini_unet::param_specs_of(input, deep),
            _ => kind.param_specs_for(input),
        };
        let tensors = checkpoint::check_tensors(path, &all, &specs).map_err(|e| match e {
            // The first layer's width is the input's channel count: say so, not just "wrong shape".
            ModelError::WrongShape {
                path, name, found, ..
            } if name == format!("{}.weight", mini_unet::FIRST_LAYER) && found.len() == 4 => {
                ModelError::WrongInput {
                    path,
                    recorded: input,
                    found_channels: found[1],
                }
            }
            other => other,
        })?;
        let (net, varmap) = Self::new_seeded_of(kind, input, deep, 0, device)?;
        checkpoint::assign(&varmap, &tensors)?;
        Ok((net, varmap))
    }

    /// [`Net::load`], refusing a checkpoint that sees another input than `expected` (e.g. an RGB
    /// checkpoint to start an RGB-and-height training from).
    pub fn load_expecting(
        kind: ModelKind,
        expected: ModelInput,
        path: &Path,
        device: &Device,
    ) -> Result<(Self, VarMap), ModelError> {
        let (net, varmap) = Self::load(kind, path, device)?;
        if net.input() != expected {
            return Err(ModelError::InputMismatch {
                path: path.to_path_buf(),
                found: net.input(),
                expected,
            });
        }
        Ok((net, varmap))
    }

    pub fn kind(&self) -> ModelKind {
        match self {
            Self::Affordance(_) => ModelKind::Affordance,
            Self::ActionRegression(_) => ModelKind::ActionRegression,
        }
    }

    /// What the network sees.
    pub fn input(&self) -> ModelInput {
        match self {
            Self::Affordance(m) => m.input(),
            Self::ActionRegression(_) => ModelInput::Rgb,
        }
    }

    /// Whether this is the deep affordance network ([`MiniUNet::is_deep`]).
    pub fn is_deep(&self) -> bool {
        matches!(self, Self::Affordance(m) if m.is_deep())
    }
}

/// Typed errors of the model code, carrying the file or tensor at fault.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error(transparent)]
    Candle(#[from] candle_core::Error),
    #[error(transparent)]
    Fs(#[from] crate::util::fs::FsError),
    #[error("checkpoint {path}: {message}")]
    Checkpoint {
        path: std::path::PathBuf,
        message: String,
    },
    #[error("checkpoint {path} is missing tensor '{name}' (is it a checkpoint of another model?)")]
    MissingTensor {
        path: std::path::PathBuf,
        name: String,
    },
    #[error(
        "checkpoint {path}: tensor '{name}' has shape {found:?}, this model needs {expected:?}"
    )]
    WrongShape {
        path: std::path::PathBuf,
        name: String,
        found: Vec<usize>,
        expected: Vec<usize>,
    },
    #[error(
        "checkpoint {path}: its first layer takes {found_channels} input channels, but its sidecar records input '{recorded}' ({} channels); the sidecar belongs to another checkpoint or was edited",
        recorded.channels()
    )]
    WrongInput {
        path: std::path::PathBuf,
        recorded: ModelInput,
        found_channels: usize,
    },
    #[error(
        "checkpoint {path} sees input '{found}', and this needs '{expected}' ({} channels)",
        expected.channels()
    )]
    InputMismatch {
        path: std::path::PathBuf,
        found: ModelInput,
        expected: ModelInput,
    },
    #[error(
        "checkpoint {path}: tensor '{name}' has {bad} of {total} values that are NaN or infinite (a diverged or damaged training run)"
    )]
    NotFinite {
        path: std::path::PathBuf,
        name: String,
        bad: usize,
        total: usize,
    },
}
