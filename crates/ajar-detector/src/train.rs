//! Training on one or more COCO datasets of this project's schema (simulated views with every
//! label, real photographs with boxes only, or anything between), each drawn from with its own
//! weight: images read from disk as needed (PNG or JPEG), augmented (horizontal flip that
//! swaps left- and right-hinged, scale 0.8-1.25 with a random crop or pad, or, for a share set
//! by `zoom_out`, scaled down to as little as `zoom_out_smallest` on a padded canvas, so that
//! fronts appear as small as a photo of a whole kitchen shows them; colour gain, bias and
//! saturation), batched on one canvas, AdamW with warm-up and cosine decay, gradient-norm
//! clipping, checkpoints that resume. A run starts from a fresh network (its MobileNetV2 trunk
//! from the published ImageNet weights, where given), from a trained model (`--init`,
//! fine-tuning), or from a checkpoint (`--resume`).
//!
//! A checkpoint is an ordinary weights file (see [`crate::weights`]) whose metadata also holds
//! the step and the loss history, so `--resume` needs nothing else. AdamW's moment estimates
//! are not saved: a resumed run re-estimates them in its first steps.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use burn::grad_clipping::GradientClippingConfig;
use burn::optim::{AdamWConfig, GradientsParams};
use burn::tensor::Device;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use ajar_core::decode_rle;
use ajar_core::{CocoAnnotation, CocoDataset, NOT_A_FRONT};
use ajar_core::{Error, HandleOrientation, Result};
use ajar_image::read_image_rgb8;

use crate::config::{Backbone, DetectorConfig};
use crate::input::{render_input, ColourJitter};
use crate::model::{Detector, LossParts, TrainInstance, TrainSample};
use crate::weights;

/// Images with seeds from here on are for evaluation only.
pub(crate) const EVALUATION_SEEDS_FROM: u64 = 1_000_000;

/// How to train.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainSettings {
    /// Optimiser steps in all (a resumed run continues to this count).
    pub steps: usize,
    /// Images per step.
    pub batch: usize,
    /// Peak learning rate.
    pub learning_rate: f64,
    /// Linear warm-up steps.
    pub warmup: usize,
    /// AdamW weight decay.
    pub weight_decay: f32,
    /// Gradient-norm clip.
    pub clip_norm: f32,
    /// Seed of initialisation, sampling and augmentation.
    pub seed: u64,
    /// Write a checkpoint every this many steps.
    pub checkpoint_every: usize,
    /// ... and at least this often (minutes of wall time), so an interrupted run loses little.
    pub checkpoint_minutes: f64,
    /// Augment (off for the tiny-batch tests).
    pub augment: bool,
    /// Share of augmented images drawn smaller than the input, at a scale of
    /// `zoom_out_smallest`-0.8 of it on a padded canvas, instead of 0.8-1.25 (0: none, as the
    /// runs before this setting). The head camera seldom shows a door narrower than a tenth of
    /// the image; photos of whole kitchens often do (27 of real-dev's 70 doors).
    pub zoom_out: f64,
    /// The smallest scale of a zoomed-out image, relative to the input.
    pub zoom_out_smallest: f32,
    /// Simulated fronts with less of their face in view than this share (hidden by something
    /// in front or cut by the image's edge; `CocoTruth::visible_fraction`) are left out and so
    /// become background, as real labellers leave out fronts more than about half hidden
    /// (`../shared/real-dev`'s rule). 0: every front in view is a front, as runs before this
    /// setting trained. Fronts without the figure (photos, older datasets) are always kept.
    pub min_visible_fraction: f64,
    /// The published MobileNetV2 weights (`pretrained/mobilenetv2/mobilenetv2_1.0_224_imagenet.safetensors`)
    /// a fresh MobileNetV2 network's trunk starts from; `None`: random initialisation.
    pub backbone_weights: Option<PathBuf>,
}

impl Default for TrainSettings {
    fn default() -> Self {
        Self {
            steps: 6000,
            batch: 2,
            learning_rate: 1e-3,
            warmup: 200,
            weight_decay: 1e-4,
            clip_norm: 10.0,
            seed: 0,
            checkpoint_every: 250,
            checkpoint_minutes: 5.0,
            augment: true,
            zoom_out: 0.0,
            zoom_out_smallest: 0.4,
            min_visible_fraction: 0.0,
            backbone_weights: None,
        }
    }
}

/// One logged step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepLog {
    /// 1-based step.
    pub step: usize,
    /// Learning rate used.
    pub learning_rate: f64,
    /// The loss parts.
    pub loss: LossParts,
    /// Seconds of this step.
    pub seconds: f64,
}

/// What a finished (or interrupted) run leaves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainLog {
    /// Settings.
    pub settings: TrainSettings,
    /// Every step so far (also across resumes).
    pub steps: Vec<StepLog>,
}

/// One dataset to train on and how often it is drawn from, relative to the others.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainData {
    /// The dataset folder (`annotations.json` in it).
    pub dir: PathBuf,
    /// Relative probability of drawing an image from it (> 0).
    pub weight: f64,
}

/// How a run starts.
#[derive(Debug, Clone, PartialEq)]
pub enum Start<'a> {
    /// A new network of the given config (its trunk from `backbone_weights` where set).
    Fresh,
    /// The weights (and config) of a trained model, with a new log: fine-tuning.
    Init(&'a Path),
    /// A checkpoint: its weights, config and log.
    Resume(&'a Path),
}

/// One annotated image of a dataset, read from disk when a batch needs it.
#[derive(Debug, Clone)]
struct Entry {
    rgb: PathBuf,
    width: usize,
    height: usize,
    annotations: Vec<CocoAnnotation>,
}

/// The training images of a dataset folder; refuses evaluation seeds and empty sets.
fn entries(dir: &Path, dataset: &CocoDataset) -> Result<Vec<Entry>> {
    let source = dir.join("annotations.json").display().to_string();
    let mut by_image: BTreeMap<u64, Vec<CocoAnnotation>> = BTreeMap::new();
    for a in &dataset.annotations {
        by_image.entry(a.image_id).or_default().push(a.clone());
    }
    let mut out = Vec::new();
    for image in &dataset.images {
        if let Some(seed) = image.seed.filter(|&s| s >= EVALUATION_SEEDS_FROM) {
            return Err(Error::invalid(
                &source,
                format!(
                    "image {} has seed {seed}: seeds from {EVALUATION_SEEDS_FROM} are for evaluation, never training",
                    image.id
                ),
            ));
        }
        out.push(Entry {
            rgb: dir.join(&image.file_name),
            width: image.width,
            height: image.height,
            annotations: by_image.remove(&image.id).unwrap_or_default(),
        });
    }
    if out.is_empty() {
        return Err(Error::invalid(source, "has no images to train on"));
    }
    Ok(out)
}

fn orientation_label(o: HandleOrientation) -> usize {
    match o {
        HandleOrientation::Knob => 1,
        HandleOrientation::Vertical => 2,
        HandleOrientation::Horizontal => 3,
    }
}

/// How training images are varied (see [`TrainSettings`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Augmentation {
    /// Share of images scaled down to `zoom_out_smallest`-0.8 instead of 0.8-1.25.
    pub zoom_out: f64,
    /// The smallest zoomed-out scale.
    pub zoom_out_smallest: f32,
}

impl Augmentation {
    /// The scale factor of one image: the draw of the zoom-out share is made only where
    /// there is a share, so runs without one draw the random numbers they always drew.
    fn scale_factor(&self, rng: &mut impl Rng) -> f32 {
        if self.zoom_out > 0.0 && rng.random_bool(self.zoom_out) {
            rng.random_range(self.zoom_out_smallest..ZOOM_OUT_LARGEST)
        } else {
            rng.random_range(0.8..1.25)
        }
    }
}

/// The largest scale of a zoomed-out image (the smallest of the usual range).
const ZOOM_OUT_LARGEST: f32 = 0.8;

/// Reads one image and its instances and lays them on the canvas, augmented or not. With
/// `canvas` given (the batch's, set by its first image) the image is scaled to fit inside it,
/// so images of other sizes and shapes share one batch. Fronts with less than
/// `min_visible_fraction` of their face in view are left out (see [`TrainSettings`]).
fn sample(
    entry: &Entry,
    detector: &Detector,
    augment: Option<Augmentation>,
    min_visible_fraction: f64,
    rng: &mut impl Rng,
    canvas: Option<(usize, usize)>,
) -> Result<TrainSample> {
    let (w, h, rgb) = read_image_rgb8(&entry.rgb)?;
    if (w, h) != (entry.width, entry.height) {
        return Err(Error::invalid(
            entry.rgb.display().to_string(),
            format!(
                "is {w}x{h}, the annotations say {}x{}",
                entry.width, entry.height
            ),
        ));
    }
    let (mut base, own_canvas) = detector.view_for(w, h);
    let canvas = match canvas {
        Some(c) => {
            base.scale = (c.0 as f32 / w as f32).min(c.1 as f32 / h as f32);
            c
        }
        None => own_canvas,
    };
    let mut view = base;
    let mut colour = ColourJitter::default();
    if let Some(augment) = augment {
        view.flip = rng.random_bool(0.5);
        view.scale = base.scale * augment.scale_factor(rng);
        let content = [w as f32 * view.scale, h as f32 * view.scale];
        let room = [canvas.0 as f32 - content[0], canvas.1 as f32 - content[1]];
        for (offset, r) in view.offset.iter_mut().zip(room) {
            *offset = if r.abs() < 1.0 {
                0.0
            } else {
                rng.random_range(r.min(0.0)..r.max(0.0))
            };
        }
        colour = ColourJitter {
            gain: rng.random_range(0.7..1.3),
            bias: rng.random_range(-0.08..0.08),
            saturation: rng.random_range(0.6..1.4),
        };
    }
    let normalisation = detector.config.backbone.input_normalisation();
    let input = render_input(&rgb, (w, h), &view, canvas, colour, normalisation);
    let (cw, ch) = (canvas.0 as f32, canvas.1 as f32);
    let mut instances = Vec::new();
    let mut negatives = Vec::new();
    for a in &entry.annotations {
        let at = format!("{}: annotation {}", entry.rgb.display(), a.id);
        let [x, y, bw, bh] = a.bbox.map(|v| v as f32);
        let full = view.box_to_input([x, y, x + bw, y + bh]);
        let clipped = [
            full[0].clamp(0.0, cw),
            full[1].clamp(0.0, ch),
            full[2].clamp(0.0, cw),
            full[3].clamp(0.0, ch),
        ];
        let area = |b: &[f32; 4]| (b[2] - b[0]).max(0.0) * (b[3] - b[1]).max(0.0);
        // Fronts cut down to slivers by the crop teach nothing reliable.
        if clipped[2] - clipped[0] < 6.0
            || clipped[3] - clipped[1] < 6.0
            || area(&clipped) < 0.3 * area(&full)
        {
            continue;
        }
        if a.category_id == NOT_A_FRONT {
            negatives.push(clipped);
            continue;
        }
        let visible = a.truth.as_ref().and_then(|t| t.visible_fraction);
        if visible.is_some_and(|v| v < min_visible_fraction) {
            continue;
        }
        if !a.is_front() {
            return Err(Error::invalid(
                &at,
                format!("category {} unknown", a.category_id),
            ));
        }
        // 0 drawer, 1 left-hinged, 2 right-hinged; a mirror swaps the hinge sides.
        let class = a
            .kind()
            .and_then(ajar_core::category_id)
            .map(|id| id as usize - 1)
            .map(|c| if view.flip && c > 0 { 3 - c } else { c });
        let keypoint = a
            .handle()
            // Keypoints are pixel indices (centres at integers); the view maps continuous
            // coordinates (pixel i covers [i, i + 1)).
            .map(|[u, v]| view.to_input([u as f32 + 0.5, v as f32 + 0.5]))
            .filter(|k| k[0] >= 0.0 && k[1] >= 0.0 && k[0] < cw && k[1] < ch);
        let mask = match &a.segmentation {
            Some(rle) => Some(Arc::new(decode_rle(rle, &at)?)),
            None => None,
        };
        instances.push(TrainInstance {
            bbox: clipped,
            class,
            keypoint,
            orientation: a.handle_orientation.map(orientation_label),
            mask,
            mask_size: (w, h),
            view,
        });
    }
    Ok(TrainSample {
        input,
        canvas,
        instances,
        negatives,
    })
}

/// The first `n` images of the dataset in `dir` as training samples (un-augmented when
/// `augment` is `None`; `seed` drives the augmentation otherwise), without the fronts that
/// show less than `min_visible_fraction` of their face.
pub fn dataset_samples(
    dir: &Path,
    detector: &Detector,
    n: usize,
    augment: Option<Augmentation>,
    min_visible_fraction: f64,
    seed: u64,
) -> Result<Vec<TrainSample>> {
    let dataset = crate::dataset::read_dataset(dir)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    entries(dir, &dataset)?
        .iter()
        .take(n)
        .map(|e| sample(e, detector, augment, min_visible_fraction, &mut rng, None))
        .collect()
}

/// Learning rate at 1-based `step`: linear warm-up, then cosine decay to a tenth.
pub(crate) fn learning_rate(settings: &TrainSettings, step: usize) -> f64 {
    let peak = settings.learning_rate;
    if step <= settings.warmup {
        return peak * step as f64 / settings.warmup.max(1) as f64;
    }
    let span = settings.steps.saturating_sub(settings.warmup).max(1) as f64;
    let t = ((step - settings.warmup) as f64 / span).min(1.0);
    peak * (0.1 + 0.9 * 0.5 * (1.0 + (std::f64::consts::PI * t).cos()))
}

/// Trains a detector on the datasets in `data` (each drawn from by its weight), writing
/// checkpoints (and the final model) to `out`. `start` says where the weights come from (a
/// checkpoint's config and history win over `config`, as does an `Init` model's config);
/// `on_step` sees every step (for progress bars and logs).
pub fn train(
    data: &[TrainData],
    out: &Path,
    config: DetectorConfig,
    settings: &TrainSettings,
    start: Start<'_>,
    mut on_step: impl FnMut(&StepLog),
) -> Result<TrainLog> {
    if data.is_empty() {
        return Err(Error::invalid("training data", "no dataset given"));
    }
    settings.validate()?;
    check_output(out)?;
    let mut sets = Vec::with_capacity(data.len());
    for d in data {
        if !(d.weight.is_finite() && d.weight > 0.0) {
            return Err(Error::invalid(
                d.dir.display().to_string(),
                format!("weight {} must be positive and finite", d.weight),
            ));
        }
        let dataset = crate::dataset::read_dataset(&d.dir)?;
        ajar_core::validate_dataset(
            &dataset,
            &d.dir.join("annotations.json").display().to_string(),
        )?;
        sets.push((entries(&d.dir, &dataset)?, d.weight));
    }
    let total_weight: f64 = sets.iter().map(|s| s.1).sum();
    let device = Device::flex().autodiff();
    let fresh_log = || TrainLog {
        settings: settings.clone(),
        steps: Vec::new(),
    };
    let (mut detector, mut log) = match start {
        Start::Resume(path) => {
            // One read: the header's log, then the weights from the same bytes.
            let source = path.display().to_string();
            let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
            let header = weights::read_header(&bytes, &source)?;
            let log: TrainLog = header
                .metadata
                .get("ajar_train_log")
                .map(|t| serde_json::from_str(t))
                .transpose()
                .map_err(|e| Error::invalid(&source, e.to_string()))?
                .ok_or_else(|| {
                    Error::invalid(
                        &source,
                        "has no ajar_train_log: not a checkpoint, cannot resume",
                    )
                })?;
            (
                weights::load_bytes(bytes, &source, &device)?,
                TrainLog {
                    settings: settings.clone(),
                    steps: log.steps,
                },
            )
        }
        Start::Init(path) => (weights::load(path, &device)?, fresh_log()),
        Start::Fresh => {
            config.validate("detector config")?;
            device.seed(settings.seed);
            let mut detector = Detector::new(config, &device);
            match (&settings.backbone_weights, detector.network.mobilenet_mut()) {
                (Some(path), Some(trunk)) => {
                    weights::load_mobilenet_v2(trunk, path, "")?;
                }
                (Some(path), None) => {
                    return Err(Error::invalid(
                        path.display().to_string(),
                        format!(
                            "backbone_weights are MobileNetV2's, but the config's backbone is {:?}",
                            detector.config.backbone
                        ),
                    ))
                }
                (None, _) => {}
            }
            (detector, fresh_log())
        }
    };
    if detector.config.backbone == Backbone::MobilenetV2
        && settings.backbone_weights.is_none()
        && start == Start::Fresh
    {
        eprintln!(
            "warning: training a MobileNetV2 detector from random weights (no backbone_weights given)"
        );
    }
    let mut optimizer = AdamWConfig::new()
        .with_weight_decay(settings.weight_decay)
        .with_grad_clipping(Some(GradientClippingConfig::Norm(settings.clip_norm)))
        .init();
    let start = log.steps.len();
    let mut last_saved = std::time::Instant::now();
    for step in start + 1..=settings.steps {
        let began = std::time::Instant::now();
        // Each step draws from its own seed, so a resumed run sees what an unbroken one would.
        let mut rng =
            ChaCha8Rng::seed_from_u64(settings.seed ^ (step as u64).wrapping_mul(0x9E37_79B9));
        let mut batch = Vec::with_capacity(settings.batch);
        for _ in 0..settings.batch {
            let mut pick = rng.random_range(0.0..total_weight);
            let mut set = &sets[0].0;
            for (entries, weight) in &sets {
                set = entries;
                if pick < *weight {
                    break;
                }
                pick -= weight;
            }
            let entry = &set[rng.random_range(0..set.len())];
            let canvas = batch.first().map(|s: &TrainSample| s.canvas);
            batch.push(sample(
                entry,
                &detector,
                settings.augmentation(),
                settings.min_visible_fraction,
                &mut rng,
                canvas,
            )?);
        }
        let (loss, parts) = detector.losses(&batch, &device, &mut rng);
        if !parts.total().is_finite() {
            return Err(Error::invalid(
                out.display().to_string(),
                format!("training diverged at step {step}: loss {parts:?}"),
            ));
        }
        let grads = GradientsParams::from_grads(loss.backward(), &detector.network);
        let lr = learning_rate(settings, step);
        detector.network = optimizer.step(lr, detector.network, grads);
        let entry = StepLog {
            step,
            learning_rate: lr,
            loss: parts,
            seconds: began.elapsed().as_secs_f64(),
        };
        log.steps.push(entry);
        on_step(&entry);
        let due_by_time = last_saved.elapsed().as_secs_f64() >= settings.checkpoint_minutes * 60.0;
        if step % settings.checkpoint_every.max(1) == 0 || step == settings.steps || due_by_time {
            save_checkpoint(&detector, out, &log)?;
            last_saved = std::time::Instant::now();
        }
    }
    if start >= settings.steps {
        save_checkpoint(&detector, out, &log)?;
    }
    Ok(log)
}

impl TrainSettings {
    /// The augmentation these settings ask for (`None` with `augment` off).
    pub fn augmentation(&self) -> Option<Augmentation> {
        self.augment.then_some(Augmentation {
            zoom_out: self.zoom_out,
            zoom_out_smallest: self.zoom_out_smallest,
        })
    }

    /// Checks every number before a step is taken; the error names the setting.
    pub fn validate(&self) -> Result<()> {
        let fault = |what: String| Err(Error::invalid("training settings", what));
        if !(1..=MAX_BATCH).contains(&self.batch) {
            return fault(format!("batch {} is outside 1..={MAX_BATCH}", self.batch));
        }
        if self.steps == 0 {
            return fault("steps must be at least 1".into());
        }
        if !(self.learning_rate.is_finite()
            && self.learning_rate > 0.0
            && self.learning_rate <= 1.0)
        {
            return fault(format!(
                "learning_rate {} must be positive, finite and at most 1",
                self.learning_rate
            ));
        }
        if !(self.weight_decay.is_finite() && self.weight_decay >= 0.0) {
            return fault(format!(
                "weight_decay {} must be finite and not negative",
                self.weight_decay
            ));
        }
        if !(self.clip_norm.is_finite() && self.clip_norm > 0.0) {
            return fault(format!(
                "clip_norm {} must be positive and finite",
                self.clip_norm
            ));
        }
        if !(0.0..=1.0).contains(&self.zoom_out) {
            return fault(format!(
                "zoom_out {} is a share of images: it must be within 0..=1",
                self.zoom_out
            ));
        }
        if !(0.1..ZOOM_OUT_LARGEST).contains(&self.zoom_out_smallest) {
            return fault(format!(
                "zoom_out_smallest {} must be at least 0.1 and below {ZOOM_OUT_LARGEST}",
                self.zoom_out_smallest
            ));
        }
        if !(0.0..=1.0).contains(&self.min_visible_fraction) {
            return fault(format!(
                "min_visible_fraction {} is a share of a front's face: it must be within 0..=1",
                self.min_visible_fraction
            ));
        }
        if !(self.checkpoint_minutes.is_finite() && self.checkpoint_minutes > 0.0) {
            return fault(format!(
                "checkpoint_minutes {} must be positive and finite",
                self.checkpoint_minutes
            ));
        }
        Ok(())
    }
}

/// The most images in one step. Training's peak memory grows by about 115 MB an image of
/// 640x480 (`ajar train --steps 2`, release build: batch 24 peaks near 3 GB, 32 at 3.96 GB, 64 at
/// 7.5 GB), so this keeps a step under 4 GB.
pub const MAX_BATCH: usize = 24;

/// `out` must be a file path whose folder exists (it is created) and that is not a folder
/// itself, checked before the first step rather than at the first checkpoint.
fn check_output(out: &Path) -> Result<()> {
    if out.is_dir() {
        return Err(Error::invalid(
            out.display().to_string(),
            "is a folder; --out names the weights file to write",
        ));
    }
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
    }
    Ok(())
}

fn save_checkpoint(detector: &Detector, out: &Path, log: &TrainLog) -> Result<()> {
    let mut metadata = BTreeMap::new();
    let text = serde_json::to_string(log)
        .map_err(|e| Error::invalid(out.display().to_string(), e.to_string()))?;
    metadata.insert("ajar_train_log".to_string(), text);
    metadata.insert("ajar_step".to_string(), log.steps.len().to_string());
    weights::save(detector, out, &metadata)
}
