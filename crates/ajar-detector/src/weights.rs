//! Weights files: safetensors with the detector's config in the header's metadata
//! (`ajar_format` = `ajar-detector-1`, `ajar_config` = the config as JSON), so a file alone
//! rebuilds the network it was saved from. Loading checks the header before trusting it and
//! names the file and the fault: not safetensors, truncated, another format, a config that
//! does not make a network, tensors missing, extra or of the wrong shape.

use std::collections::BTreeMap;
use std::path::Path;

use burn::store::{ModuleSnapshot, SafetensorsStore};
use burn::tensor::Device;

use ajar_core::{Error, Result};

use crate::config::DetectorConfig;
use crate::model::Detector;
use crate::network::Network;

/// The format tag in every file.
pub(crate) const FORMAT: &str = "ajar-detector-1";

/// Writes `detector` to `path` (through a temporary file, so a crash leaves the old file),
/// with `metadata` added to the header.
pub fn save(detector: &Detector, path: &Path, metadata: &BTreeMap<String, String>) -> Result<()> {
    let config = serde_json::to_string(&detector.config)
        .map_err(|e| Error::invalid(path.display().to_string(), e.to_string()))?;
    let mut store = SafetensorsStore::from_bytes(None)
        .metadata("ajar_format", FORMAT)
        .metadata("ajar_config", config);
    for (k, v) in metadata {
        store = store.metadata(k.clone(), v.clone());
    }
    let fault = |e: String| Error::invalid(path.display().to_string(), e);
    detector
        .network
        .save_into(&mut store)
        .map_err(|e| fault(format!("cannot serialise the weights: {e}")))?;
    let bytes = store
        .get_bytes()
        .map_err(|e| fault(format!("cannot serialise the weights: {e}")))?;
    if let Some(name) = first_non_finite(&detector.network) {
        return Err(fault(format!(
            "not written: tensor {name} holds NaN or infinite values (the model diverged); \
             an earlier file there is kept"
        )));
    }
    // Written beside, then renamed: a failure leaves an earlier file exactly as it was.
    ajar_core::write_atomic(path, bytes)
}

/// The header of a safetensors file: tensors by name (dtype, shape, data offsets) and metadata.
#[derive(Debug, Clone)]
pub struct Header {
    /// Metadata strings.
    pub metadata: BTreeMap<String, String>,
    /// Tensor name → shape.
    pub shapes: BTreeMap<String, Vec<usize>>,
}

/// Reads and checks a safetensors header from `bytes`; `source` names the file in errors.
pub fn read_header(bytes: &[u8], source: &str) -> Result<Header> {
    let fault = |what: String| Error::invalid(source, what);
    if bytes.len() < 8 {
        return Err(fault(format!(
            "truncated: {} bytes, shorter than the 8-byte header length",
            bytes.len()
        )));
    }
    let mut len = [0u8; 8];
    len.copy_from_slice(&bytes[..8]);
    let len = u64::from_le_bytes(len) as usize;
    if len > bytes.len() - 8 {
        return Err(fault(format!(
            "not a safetensors file or truncated: the header claims {len} bytes, the file has {}",
            bytes.len() - 8
        )));
    }
    let header: serde_json::Value = serde_json::from_slice(&bytes[8..8 + len])
        .map_err(|e| fault(format!("not a safetensors file: header is not JSON ({e})")))?;
    let object = header
        .as_object()
        .ok_or_else(|| fault("not a safetensors file: header is not a JSON object".into()))?;
    let data_len = bytes.len() - 8 - len;
    let mut metadata = BTreeMap::new();
    let mut shapes = BTreeMap::new();
    for (name, entry) in object {
        if name == "__metadata__" {
            if let Some(m) = entry.as_object() {
                for (k, v) in m {
                    metadata.insert(k.clone(), v.as_str().unwrap_or_default().to_string());
                }
            }
            continue;
        }
        let shape: Vec<usize> = entry["shape"]
            .as_array()
            .map(|s| {
                s.iter()
                    .filter_map(|d| d.as_u64())
                    .map(|d| d as usize)
                    .collect()
            })
            .ok_or_else(|| fault(format!("tensor {name} has no shape")))?;
        let end = entry["data_offsets"][1]
            .as_u64()
            .ok_or_else(|| fault(format!("tensor {name} has no data offsets")))?
            as usize;
        if end > data_len {
            return Err(fault(format!(
                "truncated: tensor {name} ends at byte {end} of the data, which has {data_len}"
            )));
        }
        shapes.insert(name.clone(), shape);
    }
    Ok(Header { metadata, shapes })
}

/// Loads a detector from `path` onto `device`.
pub fn load(path: &Path, device: &Device) -> Result<Detector> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    load_bytes(bytes, &path.display().to_string(), device)
}

/// Loads a detector from the bytes of a weights file; `source` names it in errors.
pub fn load_bytes(bytes: Vec<u8>, source: &str, device: &Device) -> Result<Detector> {
    let fault = |what: String| Error::invalid(source, what);
    let header = read_header(&bytes, source)?;
    match header.metadata.get("ajar_format") {
        Some(f) if f == FORMAT => {}
        Some(f) => return Err(fault(format!("is format {f}, this build reads {FORMAT}"))),
        None => {
            return Err(fault(format!(
                "has no ajar_format in its metadata: not an ajar detector ({FORMAT})"
            )))
        }
    }
    let config_text = header
        .metadata
        .get("ajar_config")
        .ok_or_else(|| fault("has no ajar_config in its metadata".into()))?;
    let config = DetectorConfig::parse_stored(config_text, &format!("{source}: ajar_config.json"))?;
    let mut network = Network::new(&config, device);
    // Compare shapes ourselves first: the message can then name the tensor.
    let expected: BTreeMap<String, Vec<usize>> = network
        .collect(None, None, false)
        .into_iter()
        .map(|s| (s.name.clone(), s.shape.to_vec()))
        .collect();
    for (name, shape) in &expected {
        match header.shapes.get(name) {
            None => return Err(fault(format!("is missing tensor {name}"))),
            Some(s) if s != shape => {
                return Err(fault(format!(
                    "tensor {name} is {s:?}, the config's network wants {shape:?}"
                )))
            }
            Some(_) => {}
        }
    }
    if let Some(extra) = header.shapes.keys().find(|k| !expected.contains_key(*k)) {
        return Err(fault(format!(
            "has tensor {extra}, which the config's network does not have"
        )));
    }
    let mut store = SafetensorsStore::from_bytes(Some(bytes));
    let result = network
        .load_from(&mut store)
        .map_err(|e| fault(format!("cannot read the weights: {e}")))?;
    if !result.errors.is_empty() || !result.missing.is_empty() {
        return Err(fault(format!("cannot apply the weights: {result}")));
    }
    if let Some(name) = first_non_finite(&network) {
        return Err(fault(format!(
            "tensor {name} holds NaN or infinite values: a diverged model, refused"
        )));
    }
    Ok(Detector { config, network })
}

/// The first tensor of `network` holding a NaN or an infinity, if any: such a model detects
/// nothing (or everything) without any other sign of being broken.
pub(crate) fn first_non_finite(network: &Network) -> Option<String> {
    network
        .collect(None, None, false)
        .into_iter()
        .find_map(|tensor| {
            let name = tensor.name.clone();
            let data = burn::store::bridge::into_data(tensor).ok()?;
            let bad = data.iter::<f32>().any(|v: f32| !v.is_finite());
            bad.then_some(name)
        })
}

/// Tensors of the published MobileNetV2 trunk (stem and blocks 0-16, weights and biases).
pub(crate) const MOBILENET_TRUNK_TENSORS: usize = 102;

/// Loads the published MobileNetV2 1.0 ImageNet weights (`pretrained/mobilenetv2`, names
/// `stem.*`, `blocks.N.{expand,dw,project}.*`, `head.*`, `classifier.*`) into `module`, whose
/// trunk is at `trunk_prefix` (e.g. `"mobilenet."` in the detector's network) and whose
/// `head` and `classifier`, if it has them, are at the top. Every trunk tensor must be found
/// with its shape; tensors the module does not have (the classifier, for a detector) are left.
/// Returns how many tensors were applied.
pub fn load_mobilenet_v2<M: burn::module::Module>(
    module: &mut M,
    path: &Path,
    trunk_prefix: &str,
) -> Result<usize> {
    let source = path.display().to_string();
    let fault = |what: String| Error::invalid(&source, what);
    // Check the file before handing it over: a wrong path or file then reads as such.
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let header = read_header(&bytes, &source)?;
    for name in ["stem.weight", "blocks.16.project.weight"] {
        if !header.shapes.contains_key(name) {
            return Err(fault(format!(
                "has no tensor {name}: not the published MobileNetV2 weights (pretrained/mobilenetv2)"
            )));
        }
    }
    let mut store = SafetensorsStore::from_bytes(Some(bytes))
        .with_key_remapping(
            r"^stem\.(weight|bias)$",
            format!("{trunk_prefix}stem.conv.$1"),
        )
        .with_key_remapping(
            r"^blocks\.(\d+)\.dw\.(weight|bias)$",
            format!("{trunk_prefix}blocks.$1.dw.conv.$2"),
        )
        .with_key_remapping(
            r"^blocks\.(\d+)\.(expand|project)\.",
            format!("{trunk_prefix}blocks.$1.$2."),
        )
        .with_from_adapter(burn::store::PyTorchToBurnAdapter)
        .allow_partial(true);
    let result = module
        .load_from(&mut store)
        .map_err(|e| fault(format!("cannot read the weights: {e}")))?;
    if !result.errors.is_empty() {
        return Err(fault(format!("cannot apply the weights: {result}")));
    }
    let trunk = result
        .applied
        .iter()
        .filter(|p| p.starts_with(trunk_prefix))
        .count();
    if trunk != MOBILENET_TRUNK_TENSORS {
        return Err(fault(format!(
            "applied {trunk} of the trunk's {MOBILENET_TRUNK_TENSORS} tensors under {trunk_prefix:?}: {result}"
        )));
    }
    Ok(result.applied.len())
}

/// Copies the model at `path` to `out` with its `accept_score` (the score the robot acts on)
/// set to `score`, keeping every tensor and the rest of the metadata (the training log).
/// Choose the score on held-out views (`ajar detect-eval` suggests one), never on the images
/// the model is then reported on.
pub fn set_accept_score(path: &Path, out: &Path, score: f32) -> Result<DetectorConfig> {
    if !(0.0..=1.0).contains(&score) {
        return Err(Error::invalid(
            "accept score",
            format!("{score} is outside [0, 1]"),
        ));
    }
    rewrite_config(path, out, |config| {
        if score <= config.score_threshold {
            return Err(Error::invalid(
                "accept score",
                format!(
                    "{score} is not above the model's score_threshold {}: nothing below that is detected",
                    config.score_threshold
                ),
            ));
        }
        config.accept_score = score;
        Ok(())
    })
}

/// Post-processing switches of a model: each `Some` is set, each `None` kept.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Switches {
    /// The mirror test-time augmentation (config key `flip_test`): off halves the time per
    /// frame, on gives steadier keypoints and scores.
    pub mirror_test: Option<bool>,
    /// Doors re-typed by their handle's side ([`DetectorConfig::hinge_from_handle`]).
    pub hinge_from_handle: Option<bool>,
    /// Proposals the RPN hands the heads after NMS ([`DetectorConfig::test_proposals`]): more
    /// find fronts the RPN ranks low (a cluttered photo, a wall of thirty fronts) at the heads'
    /// cost per proposal.
    pub test_proposals: Option<usize>,
    /// Detections kept per image ([`DetectorConfig::max_detections`]).
    pub max_detections: Option<usize>,
    /// The input's longer side in pixels ([`DetectorConfig::input_long_side`]): a test-time
    /// scale. Larger finds smaller fronts (a far kitchen's wall of doors) at about the square
    /// of the ratio in time; the weights were trained at their own size (scaled 0.8-1.25).
    pub input_long_side: Option<usize>,
}

/// Copies the model at `path` to `out` with `switches` set, keeping every tensor and the
/// training log.
pub fn set_switches(path: &Path, out: &Path, switches: Switches) -> Result<DetectorConfig> {
    rewrite_config(path, out, |config| {
        if let Some(on) = switches.mirror_test {
            config.flip_test = on;
        }
        if let Some(on) = switches.hinge_from_handle {
            config.hinge_from_handle = on;
        }
        if let Some(n) = switches.test_proposals {
            config.test_proposals = n;
        }
        if let Some(n) = switches.max_detections {
            config.max_detections = n;
        }
        if let Some(n) = switches.input_long_side {
            config.input_long_side = n;
        }
        config.validate(&path.display().to_string())
    })
}

/// Copies the model at `path` to `out` with its post-processing changed by `edit`.
fn rewrite_config(
    path: &Path,
    out: &Path,
    edit: impl FnOnce(&mut DetectorConfig) -> Result<()>,
) -> Result<DetectorConfig> {
    let source = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let header = read_header(&bytes, &source)?;
    let mut detector = load_bytes(bytes, &source, &Device::flex())?;
    edit(&mut detector.config)?;
    let mut metadata = header.metadata;
    metadata.remove("ajar_format");
    metadata.remove("ajar_config");
    save(&detector, out, &metadata)?;
    Ok(detector.config)
}
