//! The detector's training loss: a batch of annotated images ([`TrainSample`]s) in, the total to
//! back-propagate and its [`LossParts`] out ([`Detector::losses`]).
//!
//! The loss runs in phases: the batch's targets sampled image by image (RPN anchors, then RoIs
//! from the proposals and the hard negatives), the RPN losses, the box head's class, box and
//! orientation losses, and the mask and keypoint losses on a capped number of foreground RoIs.
//! What an image's labels lack trains nothing (see [`TrainInstance`]). Not here: inference
//! ([`crate::model`]), sampling and augmenting the images ([`crate::train`]).

use burn::tensor::activation::{log_sigmoid, log_softmax};
use burn::tensor::{Device, Int, Tensor, TensorData};
use rand::Rng;

use crate::boxes::Box2;
use crate::config::{BOX_POOL, CLASSES, MASK_POOL, MASK_SIDE, ORIENTATIONS};
use crate::input::ViewTransform;
use crate::model::{flatten_rpn, to_vec, Detector, PRE_NMS};
use crate::roi::roi_align_levels;
use crate::targets::{self, keypoint_cell, mask_target, rpn_targets, sample_rois, HEAD_WEIGHTS};

/// Anchors sampled per image for the RPN loss.
const RPN_SAMPLES: usize = 256;

/// One annotated instance of a training image, in network-input pixels. What an image's labels
/// lack is `None`, and the loss uses only what is there: a front of unknown type trains "a
/// front" (the sum of the three types' probabilities) and every type's box; no mask, no mask
/// loss; no handle, no keypoint loss.
#[derive(Debug, Clone)]
pub struct TrainInstance {
    /// Box.
    pub bbox: Box2,
    /// 0 drawer, 1 left-hinged, 2 right-hinged; `None`: a front of unknown type.
    pub class: Option<usize>,
    /// The handle, if annotated.
    pub keypoint: Option<[f32; 2]>,
    /// 0 none, 1 knob, 2 vertical, 3 horizontal; `None`: not labelled.
    pub orientation: Option<usize>,
    /// The instance mask in image pixels (row-major, `mask_size`), read through `view`; `None`
    /// for a box-only label.
    pub mask: Option<std::sync::Arc<Vec<bool>>>,
    /// `(width, height)` of the mask.
    pub mask_size: (usize, usize),
    /// How image pixels land on the canvas.
    pub view: ViewTransform,
}

impl TrainInstance {
    fn covers(&self, x: f32, y: f32) -> bool {
        let Some(mask) = &self.mask else {
            return false;
        };
        let [u, v] = self.view.to_image([x, y]);
        let (w, h) = self.mask_size;
        if !(u >= 0.0 && v >= 0.0 && u < w as f32 && v < h as f32) {
            return false;
        }
        mask[v as usize * w + u as usize]
    }

    /// The classes whose box deltas and orientation logits this instance trains.
    fn trained_classes(&self) -> std::ops::Range<usize> {
        match self.class {
            Some(k) => k..k + 1,
            None => 0..CLASSES,
        }
    }
}

/// Hard-negative boxes (things that look like fronts and are not) sampled as background RoIs
/// per image, beside the proposals.
const NEGATIVE_ROIS: usize = 6;

/// A training image ready for the network.
#[derive(Debug, Clone)]
pub struct TrainSample {
    /// `3 x canvas_h x canvas_w`, normalised.
    pub input: Vec<f32>,
    /// `(canvas_w, canvas_h)`.
    pub canvas: (usize, usize),
    /// Instances.
    pub instances: Vec<TrainInstance>,
    /// Boxes of things that are not fronts (room doors, appliance doors), in input pixels.
    pub negatives: Vec<Box2>,
}

/// The parts of the training loss (each a mean).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LossParts {
    /// RPN objectness (binary cross-entropy).
    pub rpn_class: f32,
    /// RPN box (smooth L1).
    pub rpn_box: f32,
    /// Box head class (cross-entropy over background + 3).
    pub class: f32,
    /// Box head box (smooth L1).
    pub r#box: f32,
    /// Mask (binary cross-entropy per cell).
    pub mask: f32,
    /// Keypoint (cross-entropy over the heatmap's cells).
    pub keypoint: f32,
    /// Orientation (cross-entropy over 4).
    pub orientation: f32,
}

impl LossParts {
    /// The sum the optimiser minimises.
    pub fn total(&self) -> f32 {
        self.rpn_class
            + self.rpn_box
            + self.class
            + self.r#box
            + self.mask
            + self.keypoint
            + self.orientation
    }
}

fn smooth_l1(x: Tensor<1>, target: Tensor<1>, beta: f32) -> Tensor<1> {
    let d = (x - target).abs();
    let quad = d.clone().clamp_max(beta);
    quad.clone() * quad.clone() * (0.5 / beta) + (d - quad)
}

fn ints(values: Vec<i64>, device: &Device) -> Tensor<1, Int> {
    let n = values.len();
    Tensor::from_data(TensorData::new(values, [n]), device)
}

fn floats(values: Vec<f32>, device: &Device) -> Tensor<1> {
    let n = values.len();
    Tensor::from_data(TensorData::new(values, [n]), device)
}

fn scalar(t: &Tensor<1>) -> f32 {
    to_vec(t.clone().detach())
        .first()
        .copied()
        .unwrap_or(f32::NAN)
}

/// The RPN's share of the batch's targets, in the flattened RPN outputs of [`flatten_rpn`].
struct RpnSamples {
    /// Indices of the sampled anchors into the logits ...
    index: Vec<i64>,
    /// ... and their labels (1 object, 0 background).
    label: Vec<f32>,
    /// Indices of the positive anchors' box codes into the deltas ...
    box_index: Vec<i64>,
    /// ... and the codes.
    box_target: Vec<f32>,
}

/// The batch's targets, sampled image by image.
struct BatchTargets {
    rpn: RpnSamples,
    /// RoIs for the box head, as (image in the batch, box) ...
    rois: Vec<(usize, Box2)>,
    /// ... and, for each, the instance of its image it trains on (`None`: background).
    roi_truth: Vec<Option<usize>>,
}

/// The box head's targets over the sampled RoIs, and the RoIs the mask and keypoint heads learn
/// from.
struct HeadTargets<'b> {
    /// Indices into the flattened box deltas (`[rois * 4 * CLASSES]`) ...
    box_index: Vec<i64>,
    /// ... and the coded boxes.
    box_target: Vec<f32>,
    /// Indices into the flattened orientation logits, `ORIENTATIONS` per trained class ...
    orientation_index: Vec<i64>,
    /// ... and the label of each.
    orientation_label: Vec<i64>,
    /// Foreground RoIs for the mask and keypoint heads (capped per image) ...
    mask_rois: Vec<(usize, Box2)>,
    /// ... and the instance of each.
    mask_of: Vec<&'b TrainInstance>,
}

/// The batch's images as one `[batch, 3, canvas_h, canvas_w]` input.
fn batch_image(batch: &[TrainSample], device: &Device) -> Tensor<4> {
    let (cw, ch) = batch[0].canvas;
    let mut input = Vec::with_capacity(batch.len() * 3 * cw * ch);
    for s in batch {
        input.extend_from_slice(&s.input);
    }
    Tensor::<4>::from_data(TensorData::new(input, [batch.len(), 3, ch, cw]), device)
}

impl Detector {
    /// The training loss of a batch (all samples on the same canvas); `device` must have
    /// autodiff. Returns the total to back-propagate and its parts.
    pub fn losses(
        &self,
        batch: &[TrainSample],
        device: &Device,
        rng: &mut impl Rng,
    ) -> (Tensor<1>, LossParts) {
        let image = batch_image(batch, device);
        let pyramid = self.network.pyramid(image);
        let anchors = self.anchors_for(&pyramid);
        let (logits, deltas, per_image) = flatten_rpn(self.network.rpn(&pyramid));
        let logits_cpu = to_vec(logits.clone().detach());
        let deltas_cpu = to_vec(deltas.clone().detach());
        let BatchTargets {
            rpn,
            rois,
            roi_truth,
        } = self.sample_targets(batch, &anchors, (&logits_cpu, &deltas_cpu), per_image, rng);
        let (rpn_class, rpn_box) = rpn_losses(logits, deltas, rpn, device);

        // Box head on the sampled RoIs.
        let (levels, strides) = self.pooled_levels(&pyramid);
        let pooled = roi_align_levels(levels, &strides, &rois, BOX_POOL, device);
        let (class_logits, box_deltas, orientation_logits) = self.network.box_head(pooled);
        let n = rois.len();
        let class = class_loss(batch, &rois, &roi_truth, class_logits, device);
        let head = self.head_targets(batch, &rois, &roi_truth);
        let r#box = box_loss(box_deltas, head.box_index, head.box_target, n, device);
        let orientation = orientation_loss(
            orientation_logits,
            head.orientation_index,
            head.orientation_label,
            n,
            device,
        );

        // Mask and keypoint heads on (a capped number of) foreground RoIs.
        let (mask, keypoint) = self.mask_and_keypoint_losses(
            (levels, &strides),
            &head.mask_rois,
            &head.mask_of,
            device,
        );
        let parts = LossParts {
            rpn_class: scalar(&rpn_class),
            rpn_box: scalar(&rpn_box),
            class: scalar(&class),
            r#box: scalar(&r#box),
            mask: scalar(&mask),
            keypoint: scalar(&keypoint),
            orientation: scalar(&orientation),
        };
        let total = rpn_class + rpn_box + class + r#box + mask + keypoint + orientation;
        (total, parts)
    }

    /// RPN targets and proposals, image by image: the anchors the RPN loss samples, then the RoIs
    /// the heads train on (proposals sampled against the truth, and hard negatives).
    fn sample_targets(
        &self,
        batch: &[TrainSample],
        anchors: &[Box2],
        (logits_cpu, deltas_cpu): (&[f32], &[f32]),
        per_image: usize,
        rng: &mut impl Rng,
    ) -> BatchTargets {
        let (cw, ch) = batch[0].canvas;
        let mut rpn_index = Vec::new();
        let mut rpn_label = Vec::new();
        let mut rpn_box_index = Vec::new();
        let mut rpn_box_target = Vec::new();
        let mut rois: Vec<(usize, Box2)> = Vec::new();
        let mut roi_truth: Vec<Option<usize>> = Vec::new();
        for (b, sample) in batch.iter().enumerate() {
            let truth: Vec<Box2> = sample.instances.iter().map(|i| i.bbox).collect();
            let t = rpn_targets(anchors, &truth, RPN_SAMPLES, rng);
            for (a, label) in t.sampled {
                rpn_index.push((b * per_image + a) as i64);
                rpn_label.push(label);
            }
            for (a, code) in t.positives {
                for (j, c) in code.iter().enumerate() {
                    rpn_box_index.push(((b * per_image + a) * 4 + j) as i64);
                    rpn_box_target.push(*c);
                }
            }
            let range = b * per_image..(b + 1) * per_image;
            let proposals = targets::proposals(
                anchors,
                &logits_cpu[range.clone()],
                &deltas_cpu[range.start * 4..range.end * 4],
                (cw as f32, ch as f32),
                PRE_NMS,
                self.config.train_proposals,
            );
            let boxes: Vec<Box2> = proposals.iter().map(|p| p.0).collect();
            for (roi, t) in sample_rois(&boxes, &truth, self.config.rois_per_image, rng) {
                rois.push((b, roi));
                roi_truth.push(t);
            }
            // A hard negative that overlaps a front is left to the ordinary sampling.
            let negatives = sample
                .negatives
                .iter()
                .filter(|n| truth.iter().all(|t| crate::boxes::iou(n, t) < 0.5));
            for &negative in negatives.take(NEGATIVE_ROIS) {
                rois.push((b, negative));
                roi_truth.push(None);
            }
        }
        BatchTargets {
            rpn: RpnSamples {
                index: rpn_index,
                label: rpn_label,
                box_index: rpn_box_index,
                box_target: rpn_box_target,
            },
            rois,
            roi_truth,
        }
    }

    /// Box and orientation targets for every foreground RoI, and the (capped) foreground RoIs
    /// whose instance carries a mask or a keypoint.
    fn head_targets<'b>(
        &self,
        batch: &'b [TrainSample],
        rois: &[(usize, Box2)],
        roi_truth: &[Option<usize>],
    ) -> HeadTargets<'b> {
        let mut box_index = Vec::new();
        let mut box_target = Vec::new();
        let mut orientation_index = Vec::new();
        let mut orientation_label = Vec::new();
        let mut mask_rois = Vec::new();
        let mut mask_of = Vec::new();
        let mut per_image_masks = vec![0usize; batch.len()];
        for (r, (&(b, roi), t)) in rois.iter().zip(roi_truth).enumerate() {
            let Some(t) = *t else { continue };
            let instance = &batch[b].instances[t];
            let code = targets::encode(&roi, &instance.bbox, HEAD_WEIGHTS);
            for k in instance.trained_classes() {
                for (j, c) in code.iter().enumerate() {
                    box_index.push((r * 4 * CLASSES + 4 * k + j) as i64);
                    box_target.push(*c);
                }
                if let Some(label) = instance.orientation {
                    for o in 0..ORIENTATIONS {
                        orientation_index
                            .push((r * ORIENTATIONS * CLASSES + k * ORIENTATIONS + o) as i64);
                    }
                    orientation_label.push(label as i64);
                }
            }
            // The mask and keypoint heads learn from instances that carry either.
            let teaches = instance.mask.is_some() || instance.keypoint.is_some();
            if teaches && per_image_masks[b] < self.config.mask_rois_per_image {
                per_image_masks[b] += 1;
                mask_rois.push((b, roi));
                mask_of.push(instance);
            }
        }
        HeadTargets {
            box_index,
            box_target,
            orientation_index,
            orientation_label,
            mask_rois,
            mask_of,
        }
    }

    /// The mask loss (binary cross-entropy per cell, over RoIs of a known class with a mask) and
    /// the keypoint loss (cross-entropy over the heatmap's cells, over RoIs with the handle
    /// inside), both 0 without such RoIs.
    fn mask_and_keypoint_losses(
        &self,
        (levels, strides): (&[Tensor<4>], &[f32]),
        mask_rois: &[(usize, Box2)],
        mask_of: &[&TrainInstance],
        device: &Device,
    ) -> (Tensor<1>, Tensor<1>) {
        let zero = || Tensor::<1>::zeros([1], device);
        if mask_rois.is_empty() {
            (zero(), zero())
        } else {
            let m = mask_rois.len();
            let cells = MASK_SIDE * MASK_SIDE;
            let pooled = roi_align_levels(levels, strides, mask_rois, MASK_POOL, device);
            let mut rows = Vec::new();
            let mut target = Vec::with_capacity(m * cells);
            let mut kp_rows = Vec::new();
            let mut kp_cells = Vec::new();
            for (i, (&(_, roi), instance)) in mask_rois.iter().zip(mask_of).enumerate() {
                if let (Some(class), Some(_)) = (instance.class, &instance.mask) {
                    rows.push((i * CLASSES + class) as i64);
                    target.extend(mask_target(&roi, MASK_SIDE, |x, y| instance.covers(x, y)));
                }
                if let Some(cell) = instance
                    .keypoint
                    .and_then(|kp| keypoint_cell(&roi, MASK_SIDE, kp))
                {
                    kp_rows.push(i as i64);
                    kp_cells.push(cell as i64);
                }
            }
            let mask = if rows.is_empty() {
                zero()
            } else {
                let with_mask = rows.len();
                let mask_logits = self
                    .network
                    .mask_head(pooled.clone())
                    .reshape([m * CLASSES, cells])
                    .select(0, ints(rows, device))
                    .reshape([with_mask * cells]);
                let y = floats(target, device);
                -(y.clone() * log_sigmoid(mask_logits.clone())
                    + (y.neg() + 1.0) * log_sigmoid(mask_logits.neg()))
                .mean()
            };
            let keypoint = if kp_rows.is_empty() {
                zero()
            } else {
                let k = kp_rows.len();
                let heat = self
                    .network
                    .keypoint_head(pooled)
                    .select(0, ints(kp_rows, device));
                let cells = Tensor::<2, Int>::from_data(TensorData::new(kp_cells, [k, 1]), device);
                -log_softmax(heat, 1).gather(1, cells).mean()
            };
            (mask, keypoint)
        }
    }
}

/// The RPN's objectness (binary cross-entropy over the sampled anchors) and box (smooth L1 over
/// the positives, per sampled anchor) losses.
fn rpn_losses(
    logits: Tensor<1>,
    deltas: Tensor<1>,
    rpn: RpnSamples,
    device: &Device,
) -> (Tensor<1>, Tensor<1>) {
    let RpnSamples {
        index: rpn_index,
        label: rpn_label,
        box_index: rpn_box_index,
        box_target: rpn_box_target,
    } = rpn;
    let sampled = rpn_index.len().max(1) as f32;
    let x = logits.select(0, ints(rpn_index, device));
    let y = floats(rpn_label, device);
    let rpn_class =
        -(y.clone() * log_sigmoid(x.clone()) + (y.neg() + 1.0) * log_sigmoid(x.neg())).mean();
    let rpn_box = if rpn_box_index.is_empty() {
        Tensor::<1>::zeros([1], device)
    } else {
        smooth_l1(
            deltas.select(0, ints(rpn_box_index, device)),
            floats(rpn_box_target, device),
            1.0 / 9.0,
        )
        .sum()
            / sampled
    };
    (rpn_class, rpn_box)
}

/// The box head's class loss. Background and known types: -log p(label); a front of unknown
/// type: -log of the three types' probabilities together.
fn class_loss(
    batch: &[TrainSample],
    rois: &[(usize, Box2)],
    roi_truth: &[Option<usize>],
    class_logits: Tensor<2>,
    device: &Device,
) -> Tensor<1> {
    let n = rois.len();
    let class_of = |b: usize, t: Option<usize>| t.map(|t| batch[b].instances[t].class);
    let labels: Vec<i64> = rois
        .iter()
        .zip(roi_truth)
        .map(|((b, _), &t)| match class_of(*b, t) {
            None => 0,
            Some(Some(k)) => k as i64 + 1,
            Some(None) => 0, // masked out below
        })
        .collect();
    let unknown: Vec<f32> = rois
        .iter()
        .zip(roi_truth)
        .map(|((b, _), &t)| f32::from(u8::from(class_of(*b, t) == Some(None))))
        .collect();
    let known: Vec<f32> = unknown.iter().map(|u| 1.0 - u).collect();
    let label_tensor = Tensor::<2, Int>::from_data(TensorData::new(labels, [n, 1]), device);
    let log_p = log_softmax(class_logits, 1);
    let log_front = log_p
        .clone()
        .slice([0..n, 1..CLASSES + 1])
        .exp()
        .sum_dim(1)
        .clamp_min(1e-12)
        .log();
    let column = |v: Vec<f32>| Tensor::<2>::from_data(TensorData::new(v, [n, 1]), device);
    -(log_p.gather(1, label_tensor) * column(known) + log_front * column(unknown)).mean()
}

/// The box head's box loss: smooth L1 over the trained classes' deltas, per RoI.
fn box_loss(
    box_deltas: Tensor<2>,
    box_index: Vec<i64>,
    box_target: Vec<f32>,
    n: usize,
    device: &Device,
) -> Tensor<1> {
    if box_index.is_empty() {
        Tensor::<1>::zeros([1], device)
    } else {
        smooth_l1(
            box_deltas
                .reshape([n * 4 * CLASSES])
                .select(0, ints(box_index, device)),
            floats(box_target, device),
            1.0,
        )
        .sum()
            / n as f32
    }
}

/// The orientation loss: cross-entropy over the four orientations, per labelled pair of a
/// foreground RoI and a class it trains.
fn orientation_loss(
    orientation_logits: Tensor<2>,
    orientation_index: Vec<i64>,
    orientation_label: Vec<i64>,
    n: usize,
    device: &Device,
) -> Tensor<1> {
    let foreground = orientation_label.len();
    if foreground == 0 {
        Tensor::<1>::zeros([1], device)
    } else {
        let o = orientation_logits
            .reshape([n * ORIENTATIONS * CLASSES])
            .select(0, ints(orientation_index, device))
            .reshape([foreground, ORIENTATIONS]);
        let o_label = Tensor::<2, Int>::from_data(
            TensorData::new(orientation_label, [foreground, 1]),
            device,
        );
        -log_softmax(o, 1).gather(1, o_label).mean()
    }
}
