//! Checkpoint files: safetensors of a model's named parameters, written atomically, read with checks
//! (every tensor present, every shape right, every value finite) so a wrong or truncated file is a clear error.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use candle_core::{Device, Tensor};
use candle_nn::VarMap;

use super::ModelError;
use super::init::ParamSpec;
use super::input::ModelInput;

/// The sidecar of checkpoint `path` (`best.safetensors` -> `best.json`), written by training.
pub fn sidecar_path(path: &Path) -> std::path::PathBuf {
    path.with_extension("json")
}

/// The input a checkpoint's network sees, from the `"input"` field of its sidecar: RGB when there is
/// no sidecar or it names no input (the homework's checkpoints, PyTorch's); an unreadable sidecar is
/// an error.
pub fn recorded_input(path: &Path) -> Result<ModelInput, ModelError> {
    #[derive(serde::Deserialize)]
    struct Recorded {
        #[serde(default)]
        input: ModelInput,
    }
    let sidecar = sidecar_path(path);
    let bytes = match std::fs::read(&sidecar) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(ModelInput::Rgb),
        Err(e) => {
            return Err(ModelError::Checkpoint {
                path: sidecar,
                message: e.to_string(),
            });
        }
    };
    serde_json::from_slice::<Recorded>(&bytes)
        .map(|r| r.input)
        .map_err(|e| ModelError::Checkpoint {
            path: sidecar,
            message: format!("the sidecar is not readable JSON with an optional \"input\" ({e})"),
        })
}

/// Writes every variable of `varmap` to `path` (safetensors), atomically.
pub fn save(varmap: &VarMap, path: &Path) -> Result<(), ModelError> {
    let tensors: HashMap<String, Tensor> = {
        let data = varmap.data().lock().expect("var map lock");
        data.iter()
            .map(|(k, v)| (k.clone(), v.as_tensor().clone()))
            .collect()
    };
    // Atomic: write beside the target, then rename over it.
    let dir = path.parent().unwrap_or(Path::new("."));
    let fail = |message: String| ModelError::Checkpoint {
        path: path.to_path_buf(),
        message,
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(e.to_string()))?;
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    // safetensors replaces its file with an owner-only (0600) one; give it back the permissions a
    // plain new file gets here (0644 under the common umask), like every other output.
    let usual = std::fs::File::create(&tmp)
        .and_then(|f| f.metadata())
        .map(|m| m.permissions())
        .map_err(|e| fail(e.to_string()))?;
    candle_core::safetensors::save(&tensors, &tmp)
        .map_err(|e| fail(e.to_string()))
        .and_then(|()| std::fs::set_permissions(&tmp, usual).map_err(|e| fail(e.to_string())))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e.to_string())
    })
}

/// Reads `path` and checks it holds exactly the tensors of `specs` with their shapes.
pub fn load(
    path: &Path,
    specs: &BTreeMap<String, ParamSpec>,
    device: &Device,
) -> Result<BTreeMap<String, Tensor>, ModelError> {
    check_tensors(path, &read(path, device)?, specs)
}

/// Every tensor of the safetensors file at `path`, unchecked (see [`check_tensors`]).
pub fn read(path: &Path, device: &Device) -> Result<HashMap<String, Tensor>, ModelError> {
    let bytes = std::fs::read(path).map_err(|e| ModelError::Checkpoint {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    candle_core::safetensors::load_buffer(&bytes, device).map_err(|e| ModelError::Checkpoint {
        path: path.to_path_buf(),
        message: format!("not a readable safetensors file ({e})"),
    })
}

/// Turns the homework PyTorch checkpoint `file` into an affordance checkpoint in `out_dir`
/// (`best.safetensors`, and `best.json` naming the source and its hash). Returns the checkpoint's
/// path and the number of tensors.
pub fn import_torch_into(file: &Path, out_dir: &Path) -> Result<(PathBuf, usize), ModelError> {
    use super::{ModelKind, Net};
    let kind = ModelKind::Affordance;
    let tensors = import_torch(file, &kind.param_specs())?;
    let (_, varmap) = Net::new_seeded(kind, 0, &candle_core::Device::Cpu)?;
    assign(&varmap, &tensors)?;
    let target = out_dir.join("best.safetensors");
    save(&varmap, &target)?;
    let info = serde_json::json!({
        "model": kind,
        "imported_from": file.display().to_string(),
        "source_hash": crate::util::fs::file_hash(file),
        "tensors": tensors.len(),
    });
    let json = serde_json::to_string_pretty(&info).expect("a JSON value serialises");
    crate::util::fs::write_atomic(&sidecar_path(&target), json.as_bytes())?;
    Ok((target, tensors.len()))
}

/// Reads a homework PyTorch checkpoint (`torch.save({"model_state_dict": ...})`, or a bare
/// state_dict) and checks it holds the tensors of `specs`.
pub fn import_torch(
    path: &Path,
    specs: &BTreeMap<String, ParamSpec>,
) -> Result<BTreeMap<String, Tensor>, ModelError> {
    if let Some(height) = super::pickle_depth::tallest_pickle_stack(path)
        && height > super::pickle_depth::MAX_PICKLE_STACK
    {
        return Err(ModelError::Checkpoint {
            path: path.to_path_buf(),
            message: format!(
                "its pickle nests {height} entries deep (at most {}; a state_dict needs a few hundred)",
                super::pickle_depth::MAX_PICKLE_STACK
            ),
        });
    }
    use candle_core::pickle::PthTensors;
    let pth = match PthTensors::new(path, Some("model_state_dict")) {
        Ok(p) if !p.tensor_infos().is_empty() => p,
        _ => PthTensors::new(path, None).map_err(|e| ModelError::Checkpoint {
            path: path.to_path_buf(),
            message: format!("not a readable PyTorch checkpoint ({e})"),
        })?,
    };
    // Only this model's tensors are read; a damaged one is named with its storage record.
    let mut tensors: HashMap<String, Tensor> = HashMap::new();
    for name in specs.keys() {
        let Some(info) = pth.tensor_infos().get(name) else {
            continue;
        };
        match pth.get(name) {
            Ok(Some(tensor)) => {
                tensors.insert(name.clone(), tensor);
            }
            Ok(None) => {}
            Err(e) => {
                return Err(ModelError::Checkpoint {
                    path: path.to_path_buf(),
                    message: format!(
                        "tensor '{name}': its storage record {} cannot be read, damaged or truncated ({e})",
                        info.path
                    ),
                });
            }
        }
    }
    check_tensors(path, &tensors, specs)
}

/// Every tensor of `specs` present in `tensors` with its shape and finite values, converted to f32.
pub fn check_tensors(
    path: &Path,
    tensors: &HashMap<String, Tensor>,
    specs: &BTreeMap<String, ParamSpec>,
) -> Result<BTreeMap<String, Tensor>, ModelError> {
    let mut out = BTreeMap::new();
    for (name, spec) in specs {
        let tensor = tensors.get(name).ok_or_else(|| ModelError::MissingTensor {
            path: path.to_path_buf(),
            name: name.clone(),
        })?;
        if tensor.dims() != spec.shape.as_slice() {
            return Err(ModelError::WrongShape {
                path: path.to_path_buf(),
                name: name.clone(),
                found: tensor.dims().to_vec(),
                expected: spec.shape.clone(),
            });
        }
        let tensor = tensor.to_dtype(candle_core::DType::F32)?;
        let values = tensor.flatten_all()?.to_vec1::<f32>()?;
        let bad = values.iter().filter(|v| !v.is_finite()).count();
        if bad > 0 {
            return Err(ModelError::NotFinite {
                path: path.to_path_buf(),
                name: name.clone(),
                bad,
                total: values.len(),
            });
        }
        out.insert(name.clone(), tensor);
    }
    Ok(out)
}

/// Copies loaded tensors into the variables of `varmap`.
pub fn assign(varmap: &VarMap, tensors: &BTreeMap<String, Tensor>) -> Result<(), ModelError> {
    let data = varmap.data().lock().expect("var map lock");
    for (name, tensor) in tensors {
        if let Some(var) = data.get(name) {
            var.set(tensor)?;
        }
    }
    Ok(())
}
