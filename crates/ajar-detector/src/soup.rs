//! Weight averaging: one model whose every tensor is the element-wise mean of the same tensor
//! in several models (a "uniform model soup", Wortsman et al., ICML 2022).
//!
//! Models fine-tuned from one parent on different mixes or seeds stay in one basin of the
//! loss, so their mean is itself a good model, and usually steadier than any one of them: the
//! seeds' luck averages out. Models trained apart (from different starts) share no basin, and
//! their mean detects nothing useful; this module cannot tell the two cases apart, so measure
//! the result (`ajar detect-eval`, `ajar eval`) as any other candidate: in round 7 of the
//! shipped model (`models/README.md`) soups beat each member on the detector's figures and
//! still opened fewer simulated fronts than the best member.
//!
//! Every member must have the same config (shape and post-processing alike: set switches with
//! `ajar model set` first), so the soup loads with it. The soup's header keeps, under
//! `ajar_soup`, each member's file name, step and training log; it has no `ajar_train_log`
//! of its own, since it is no point of any one run to resume from (`ajar train --init` starts
//! from it).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use burn::tensor::Device;
use safetensors::tensor::{Dtype, SafeTensors, TensorView};

use ajar_core::{Error, Result};

use crate::config::DetectorConfig;
use crate::weights::{load_bytes, read_header, save};

/// The most models one soup averages.
pub const MAX_SOUP_MEMBERS: usize = 64;

/// Writes to `out` the mean of the models at `members` (at least two, all of one config), and
/// returns that config. Each member is checked as a weights file first (format, shapes,
/// finite values); a config that differs from the first member's is named key by key.
pub fn average_weights(members: &[PathBuf], out: &Path) -> Result<DetectorConfig> {
    if members.len() < 2 || members.len() > MAX_SOUP_MEMBERS {
        return Err(Error::invalid(
            "model average",
            format!(
                "{} models given: a mean needs 2 to {MAX_SOUP_MEMBERS}",
                members.len()
            ),
        ));
    }
    let mut files = Vec::with_capacity(members.len());
    for path in members {
        let source = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        let header = read_header(&bytes, &source)?;
        let config = load_bytes(bytes.clone(), &source, &Device::flex())?.config;
        files.push((source, bytes, header, config));
    }
    let (first_source, _, _, config) = &files[0];
    for (source, _, _, other) in &files[1..] {
        if other != config {
            return Err(Error::invalid(
                source,
                format!(
                    "its config differs from {first_source}'s in {}: only models of one config \
                     average (set the post-processing alike with `ajar model set`)",
                    differing_keys(config, other).join(", ")
                ),
            ));
        }
    }
    let parsed: Vec<SafeTensors<'_>> = files
        .iter()
        .map(|(source, bytes, _, _)| {
            SafeTensors::deserialize(bytes)
                .map_err(|e| Error::invalid(source, format!("not a safetensors file: {e}")))
        })
        .collect::<Result<_>>()?;
    let mut names: Vec<String> = parsed[0].names().into_iter().map(str::to_string).collect();
    names.sort();
    let share = 1.0 / members.len() as f64;
    let mut means: Vec<(String, Vec<usize>, Vec<u8>)> = Vec::with_capacity(names.len());
    for name in &names {
        let mut sum: Vec<f64> = Vec::new();
        let mut shape = Vec::new();
        for (tensors, (source, ..)) in parsed.iter().zip(&files) {
            let tensor = tensors
                .tensor(name)
                .map_err(|_| Error::invalid(source, format!("is missing tensor {name}")))?;
            if tensor.dtype() != Dtype::F32 {
                return Err(Error::invalid(
                    source,
                    format!(
                        "tensor {name} is {:?}; only F32 tensors average",
                        tensor.dtype()
                    ),
                ));
            }
            let values = tensor.data().chunks_exact(4);
            if sum.is_empty() {
                shape = tensor.shape().to_vec();
                sum = vec![0.0; values.len()];
            }
            // Shapes agree: every member loaded with the same config.
            for (s, v) in sum.iter_mut().zip(values) {
                *s += f64::from(f32::from_le_bytes([v[0], v[1], v[2], v[3]]));
            }
        }
        let bytes = sum
            .iter()
            .flat_map(|s| ((s * share) as f32).to_le_bytes())
            .collect();
        means.push((name.clone(), shape, bytes));
    }
    let views: Vec<(String, TensorView<'_>)> = means
        .iter()
        .map(|(name, shape, bytes)| {
            TensorView::new(Dtype::F32, shape.clone(), bytes)
                .map(|v| (name.clone(), v))
                .map_err(|e| Error::invalid(first_source, format!("tensor {name}: {e}")))
        })
        .collect::<Result<_>>()?;
    let first_metadata = &files[0].2.metadata;
    let carried: std::collections::HashMap<String, String> = ["ajar_format", "ajar_config"]
        .iter()
        .filter_map(|k| first_metadata.get(*k).map(|v| (k.to_string(), v.clone())))
        .collect();
    let soup_bytes = safetensors::serialize(views, Some(carried))
        .map_err(|e| Error::invalid(out.display().to_string(), e.to_string()))?;
    drop(parsed);
    let detector = load_bytes(soup_bytes, &out.display().to_string(), &Device::flex())?;
    let record: Vec<serde_json::Value> = files
        .iter()
        .map(|(source, _, header, _)| {
            let log = header
                .metadata
                .get("ajar_train_log")
                .and_then(|t| serde_json::from_str::<serde_json::Value>(t).ok());
            serde_json::json!({
                "file": file_name(source),
                "step": header.metadata.get("ajar_step"),
                "train_log": log,
            })
        })
        .collect();
    let mut metadata = BTreeMap::new();
    metadata.insert(
        "ajar_soup".to_string(),
        serde_json::json!({ "members": record }).to_string(),
    );
    save(&detector, out, &metadata)?;
    Ok(detector.config)
}

/// The last component of a path as given (the soup records names, not this machine's paths).
fn file_name(source: &str) -> String {
    Path::new(source)
        .file_name()
        .map_or_else(|| source.to_string(), |n| n.to_string_lossy().into_owned())
}

/// The config keys whose values differ between `a` and `b`.
fn differing_keys(a: &DetectorConfig, b: &DetectorConfig) -> Vec<String> {
    let (Ok(serde_json::Value::Object(a)), Ok(serde_json::Value::Object(b))) =
        (serde_json::to_value(a), serde_json::to_value(b))
    else {
        return vec!["(unreadable)".into()];
    };
    a.iter()
        .filter(|(k, v)| b.get(*k) != Some(*v))
        .map(|(k, _)| k.clone())
        .collect()
}
