//! Every parser of user files, fed a few thousand seeded mutations of valid files (truncated,
//! bytes flipped, slices duplicated or deleted, numbers replaced by NaN, inf, 0, -1 or 1e308, lines
//! repeated, nesting deepened): no panic, no abort, bounded memory, and either a clean load or an
//! error that names the file.

use crate::common;

use std::io::{Read, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use candle_core::Device;
use pickmap::dataset::labels::{FAILURES_FILE, LABELS_FILE, Labels};
use pickmap::learning::model::ModelKind;
use pickmap::learning::model::checkpoint;
use pickmap::policy::PolicySpec;
use pickmap::scene::mesh_file::load_mesh_file;
use pickmap::scene::object_set::parse_split;
use pickmap::scene::urdf::load_urdf;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const NUMBERS: [&str; 10] = [
    "NaN",
    "inf",
    "-inf",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "99999999999999999999",
    "-0",
];

/// One random mutation of `bytes`; `text` adds the text-level ones.
fn mutate(bytes: &[u8], text: bool, rng: &mut ChaCha8Rng) -> Vec<u8> {
    let mut out = bytes.to_vec();
    let len = out.len().max(1);
    let kinds = if text { 8 } else { 4 };
    match rng.random_range(0..kinds) {
        0 => out.truncate(rng.random_range(0..len)),
        1 => {
            for _ in 0..rng.random_range(1..=8) {
                let i = rng.random_range(0..len).min(out.len().saturating_sub(1));
                if let Some(b) = out.get_mut(i) {
                    *b = rng.random();
                }
            }
        }
        2 => {
            let a = rng.random_range(0..len).min(out.len());
            let b = (a + rng.random_range(0..=len / 4 + 1)).min(out.len());
            let slice = out[a..b].to_vec();
            let at = rng.random_range(0..=out.len());
            out.splice(at..at, slice);
        }
        3 => {
            let a = rng.random_range(0..len).min(out.len());
            let b = (a + rng.random_range(0..=len / 4 + 1)).min(out.len());
            out.drain(a..b);
        }
        4 | 5 => {
            // Replace one number with a hostile one.
            let s = String::from_utf8_lossy(&out).into_owned();
            let starts: Vec<usize> = s
                .char_indices()
                .filter(|&(i, c)| {
                    (c.is_ascii_digit() || c == '-')
                        && s[..i]
                            .chars()
                            .last()
                            .is_none_or(|p| !p.is_ascii_alphanumeric() && p != '.')
                })
                .map(|(i, _)| i)
                .collect();
            if !starts.is_empty() {
                let i = starts[rng.random_range(0..starts.len())];
                let end = s[i + 1..]
                    .find(|c: char| !(c.is_ascii_digit() || ".eE-+".contains(c)))
                    .map_or(s.len(), |e| i + 1 + e);
                let replacement = NUMBERS[rng.random_range(0..NUMBERS.len())];
                out = format!("{}{replacement}{}", &s[..i], &s[end..]).into_bytes();
            }
        }
        6 => {
            // Repeat or drop a line.
            let s = String::from_utf8_lossy(&out).into_owned();
            let mut lines: Vec<&str> = s.lines().collect();
            if !lines.is_empty() {
                let i = rng.random_range(0..lines.len());
                if rng.random_bool(0.5) {
                    let line = lines[i];
                    lines.insert(i, line);
                } else {
                    lines.remove(i);
                }
            }
            out = lines.join("\n").into_bytes();
        }
        _ => {
            // Nest deeper: wrap the text in many levels of brackets or elements.
            let depth = rng.random_range(100..60_000);
            let s = String::from_utf8_lossy(&out).into_owned();
            out = if s.trim_start().starts_with('<') || s.contains("<robot") {
                let at = s.find("</link>").unwrap_or(s.len());
                format!(
                    "{}{}{}{}",
                    &s[..at],
                    "<visual>".repeat(depth),
                    "</visual>".repeat(depth),
                    &s[at..]
                )
            } else {
                format!("{}{s}{}", "[".repeat(depth), "]".repeat(depth))
            }
            .into_bytes();
        }
    }
    out
}

/// Runs `load` on `cases` mutations of `base` written to `path`; every outcome must be Ok or an
/// error whose text names `path`'s file, and none may panic.
fn survive<T, E: std::fmt::Display>(
    what: &str,
    base: &[u8],
    text: bool,
    path: &Path,
    cases: usize,
    rng: &mut ChaCha8Rng,
    load: impl Fn(&Path) -> Result<T, E>,
) -> (usize, usize) {
    std::fs::write(path, base).unwrap();
    if let Err(e) = load(path) {
        panic!("{what}: the unmutated file does not load: {e}");
    }
    let name = path.file_name().unwrap().to_string_lossy().into_owned();
    let (mut ok, mut errors) = (0, 0);
    for case in 0..cases {
        let bytes = mutate(base, text, rng);
        std::fs::write(path, &bytes).unwrap();
        match catch_unwind(AssertUnwindSafe(|| load(path))) {
            Err(_) => {
                let kept = path.with_extension(format!("panic-{case}"));
                std::fs::copy(path, &kept).unwrap();
                panic!(
                    "{what}: case {case} panicked (input kept at {})",
                    kept.display()
                );
            }
            Ok(Ok(_)) => ok += 1,
            Ok(Err(e)) => {
                let message = e.to_string();
                assert!(
                    message.contains(&name),
                    "{what}: case {case}: error does not name {name}: {message}"
                );
                errors += 1;
            }
        }
    }
    (ok, errors)
}

/// The PyTorch fixture with its pickle replaced by `pickle` (other entries copied as they are).
fn with_pickle(fixture: &Path, pickle: &[u8], out: &Path) {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fixture).unwrap()).unwrap();
    let mut writer = zip::ZipWriter::new(std::fs::File::create(out).unwrap());
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).unwrap();
        let name = entry.name().unwrap().into_owned();
        if name.ends_with("data.pkl") {
            drop(entry);
            let options = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Stored);
            writer.start_file(name, options).unwrap();
            writer.write_all(pickle).unwrap();
        } else {
            writer.raw_copy_file(entry).unwrap();
        }
    }
    writer.finish().unwrap();
}

fn peak_rss_mb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace()
        .nth(1)?
        .parse::<u64>()
        .ok()
        .map(|kb| kb / 1024)
}

#[test]
fn mutated_user_files_load_or_fail_cleanly() {
    let start = std::time::Instant::now();
    let mut rng = ChaCha8Rng::seed_from_u64(20261217);
    let dir = common::temp_dir("mutations");
    let d = dir.path();
    let mut report = Vec::new();

    // labels.json and failures.json.
    let labels =
        br#"{"YcbHammer": [[30, 40, 0], [35, 40, 22.5]], "YcbMustardBottle": [[60.5, 70, 90]]}"#;
    for file in [LABELS_FILE, FAILURES_FILE] {
        let r = survive(file, labels, true, &d.join(file), 400, &mut rng, |p| {
            Labels::load_file(p.parent().unwrap(), file)
        });
        report.push((file.to_string(), r));
    }

    // split.csv.
    let split = std::fs::read(common::assets().join("split.csv")).unwrap();
    let r = survive(
        "split.csv",
        &split,
        true,
        &d.join("split.csv"),
        300,
        &mut rng,
        parse_split,
    );
    report.push(("split.csv".into(), r));

    // URDF, with a mesh collision next to it.
    let urdf_dir = d.join("object");
    std::fs::create_dir_all(&urdf_dir).unwrap();
    let obj = common::fixture::box_obj([0.0; 3], [0.02, 0.03, 0.04], 0, false);
    std::fs::write(urdf_dir.join("part.obj"), &obj).unwrap();
    let urdf = std::fs::read_to_string(common::assets().join("objects/YcbMustardBottle/model.urdf"))
        .unwrap()
        .replacen("<collision", "<collision><geometry><mesh filename=\"part.obj\" scale=\"1 1 1\"/></geometry></collision><collision", 1);
    let r = survive(
        "URDF",
        urdf.as_bytes(),
        true,
        &urdf_dir.join("model.urdf"),
        600,
        &mut rng,
        load_urdf,
    );
    report.push(("URDF".into(), r));

    // OBJ and STL (ASCII and binary).
    let r = survive(
        "OBJ",
        obj.as_bytes(),
        true,
        &d.join("mesh.obj"),
        400,
        &mut rng,
        |p| load_mesh_file(p, [1.0; 3]),
    );
    report.push(("OBJ".into(), r));
    let ascii_stl = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid t\n";
    let r = survive(
        "ASCII STL",
        ascii_stl,
        true,
        &d.join("ascii.stl"),
        300,
        &mut rng,
        |p| load_mesh_file(p, [1.0; 3]),
    );
    report.push(("ASCII STL".into(), r));
    let mut binary_stl = vec![0u8; 80];
    binary_stl.extend(2u32.to_le_bytes());
    for tri in [
        [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]],
        [[0., 0., 0.], [0., 1., 0.], [0., 0., 1.]],
    ] {
        binary_stl.extend([0f32, 0., 1.].iter().flat_map(|v| v.to_le_bytes()));
        binary_stl.extend(tri.iter().flatten().flat_map(|v| v.to_le_bytes()));
        binary_stl.extend([0u8, 0]);
    }
    let r = survive(
        "binary STL",
        &binary_stl,
        false,
        &d.join("binary.stl"),
        300,
        &mut rng,
        |p| load_mesh_file(p, [1.0; 3]),
    );
    report.push(("binary STL".into(), r));

    // A safetensors checkpoint (the shipped affordance model) and its sidecar.
    let specs = ModelKind::Affordance.param_specs();
    let weights = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("data/affordance/best.safetensors"),
    )
    .unwrap();
    let r = survive(
        "safetensors",
        &weights,
        false,
        &d.join("best.safetensors"),
        120,
        &mut rng,
        |p| checkpoint::load(p, &specs, &Device::Cpu),
    );
    report.push(("safetensors".into(), r));
    let sidecar =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("data/affordance/best.json"))
            .unwrap();
    let checkpoint_path = d.join("best.safetensors");
    std::fs::write(&checkpoint_path, b"weights").unwrap();
    let r = survive(
        "sidecar",
        &sidecar,
        true,
        &d.join("best.json"),
        300,
        &mut rng,
        |_| PolicySpec::parse(&checkpoint_path.display().to_string(), Path::new("data")),
    );
    report.push(("sidecar best.json".into(), r));

    // PyTorch checkpoints: the whole zip, and its pickle alone.
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/torch/mini_unet.ckpt");
    let torch = std::fs::read(&fixture).unwrap();
    let r = survive(
        "PyTorch zip",
        &torch,
        false,
        &d.join("zip.ckpt"),
        100,
        &mut rng,
        |p| checkpoint::import_torch(p, &specs),
    );
    report.push(("PyTorch zip".into(), r));
    let mut pickle = Vec::new();
    {
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&fixture).unwrap()).unwrap();
        let name = zip
            .file_names()
            .filter_map(Result::ok)
            .find(|n| n.ends_with("data.pkl"))
            .unwrap()
            .into_owned();
        zip.by_name(&name)
            .unwrap()
            .read_to_end(&mut pickle)
            .unwrap();
    }
    let pickled = d.join("pickle.ckpt");
    let mut pickle_cases = (0, 0);
    for case in 0..300 {
        let bytes = mutate(&pickle, false, &mut rng);
        with_pickle(&fixture, &bytes, &pickled);
        match catch_unwind(AssertUnwindSafe(|| {
            checkpoint::import_torch(&pickled, &specs)
        })) {
            Err(_) => panic!("PyTorch pickle: case {case} panicked"),
            Ok(Ok(_)) => pickle_cases.0 += 1,
            Ok(Err(e)) => {
                assert!(
                    e.to_string().contains("pickle.ckpt"),
                    "PyTorch pickle: case {case}: {e}"
                );
                pickle_cases.1 += 1;
            }
        }
    }
    report.push(("PyTorch pickle".into(), pickle_cases));

    for (what, (ok, errors)) in &report {
        println!("{what}: {ok} loaded, {errors} clean errors");
        assert!(
            *errors > 0,
            "{what}: no mutation was refused; the mutations do not reach the parser"
        );
    }
    if let Some(peak) = peak_rss_mb() {
        println!("peak RSS {peak} MB");
        assert!(
            peak < 4096,
            "peak RSS {peak} MB: a parser allocated without bound"
        );
    }
    println!("{:.1} s", start.elapsed().as_secs_f64());
    let _: PathBuf = d.to_path_buf();
}
