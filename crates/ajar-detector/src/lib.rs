//! The learned detector of ajar: a Mask R-CNN with the paper's two extra heads, in burn.
//!
//! Given an upright RGB image of any size it returns, per cabinet or drawer front, the
//! articulation type (drawer, left-hinged, right-hinged), a box, an instance mask, the handle
//! keypoint and the handle orientation ([`model::Detector::detect`]); [`detections`] turns those
//! into the [`ajar_perception::Detection`]s that lifting consumes. It also trains
//! ([`train::train`]) on a weighted mix of COCO datasets of ajar's schema (simulated views
//! from `ajar dataset`, labelled photographs from `ajar dataset import`, partly labelled ones
//! too), starting its MobileNetV2 trunk ([`mobilenet`]) from the published ImageNet weights, and
//! reads and writes its weights as safetensors with the config inside ([`weights`]), and
//! averages fine-tuned siblings into one model ([`average_weights`]).
//!
//! Its support code lives here too: box IoU, non-maximum suppression and the CPU RoIAlign
//! ([`boxes`]); reading and checking datasets ([`dataset`]) and importing COCO labels made
//! elsewhere as training data ([`coco_import`]); and the evaluation of detections against
//! annotated images ([`metrics`]: AP50, matched-pair figures, figures at the accept score).
//!
//! The network code holds no backend type: tensors carry their device, and the CPU backend
//! (burn's pure-Rust `flex`, multi-threaded) is the default; another burn backend is a Cargo
//! feature of `burn` away. Not here: lifting to 3-D (`ajar-perception`), simulation, the CLI.

mod boxes;
mod coco_import;
mod config;
mod dataset;
mod detections;
mod input;
mod loss_plot;
mod losses;
pub mod metrics;
mod mirror_tta;
mod mobilenet;
mod model;
mod network;
mod roi;
mod soup;
mod targets;
mod train;
mod weights;

pub use coco_import::{
    import_coco, infer_kinds_from_handles, kind_from_handle, write_dataset, CategoryMap,
    ImportSummary, KindInference,
};
pub use config::{Backbone, DetectorConfig, MAX_ANCHOR_RATIOS, MAX_DEPTH, MAX_ROIS, MAX_WIDTH};
pub use dataset::{
    check_dataset, read_dataset, select_images, split_dataset, FrontFilter, FrontKindFilter,
};
pub use detections::{accept, detect_raw_frame, kind_of, orientation_of};
pub use loss_plot::plot_losses;
pub use mobilenet::{MobileNetV2, MobileNetV2Classifier};
pub use model::{Detector, RawDetection};
pub use network::Network;
pub use roi::roi_align_levels;
pub use soup::{average_weights, MAX_SOUP_MEMBERS};
pub use train::{
    dataset_samples, train, Augmentation, Start, StepLog, TrainData, TrainLog, TrainSettings,
    MAX_BATCH,
};
pub use weights::{
    load as load_weights, load_bytes as load_weights_bytes, load_mobilenet_v2,
    read_header as read_weights_header, save as save_weights, set_accept_score, set_switches,
    Header as WeightsHeader, Switches,
};

/// The shipped model's weights (`models/ajar-detector.safetensors`, see its model card in
/// `models/README.md`), built into the binary so that it is found without configuration.
pub const SHIPPED_WEIGHTS: &[u8] = include_bytes!("../../../models/ajar-detector.safetensors");

/// The shipped model on a CPU device without autodiff (for inference).
pub fn shipped() -> ajar_core::Result<(Detector, burn::tensor::Device)> {
    let device = burn::tensor::Device::flex();
    let detector = weights::load_bytes(
        SHIPPED_WEIGHTS.to_vec(),
        "built-in models/ajar-detector.safetensors",
        &device,
    )?;
    Ok((detector, device))
}

/// A model from a weights file on a CPU device without autodiff.
pub fn from_file(path: &std::path::Path) -> ajar_core::Result<(Detector, burn::tensor::Device)> {
    let device = burn::tensor::Device::flex();
    let detector = weights::load(path, &device)?;
    Ok((detector, device))
}
pub use burn::tensor::Device;
