//! The detector as a system: an upright RGB image in, detections out; and, while training, a
//! batch of annotated images in, losses out.
//!
//! Inference: pyramid → RPN → proposals (NMS 0.7, `test_proposals`) → box head → per-class
//! scores above `score_threshold`, class-specific boxes, class-wise NMS → mask, keypoint and
//! orientation heads on the final boxes → masks pasted back at the image's size.

use burn::tensor::activation::{log_sigmoid, log_softmax, softmax};
use burn::tensor::{Device, Int, Tensor, TensorData};
use rand::Rng;

use ajar_perception::boxes::{nms, Box2};

use crate::config::{DetectorConfig, BOX_POOL, CLASSES, MASK_POOL, MASK_SIDE, ORIENTATIONS};
use crate::input::{canvas_side, fit_scale, render_input, ColourJitter, ViewTransform};
use crate::network::{Network, Pyramid, RpnOutput};
use crate::roi::roi_align_levels;
use crate::targets::{
    self, decode, keypoint_cell, keypoint_from_heatmap, mask_target, rpn_targets, sample_rois,
    HEAD_WEIGHTS,
};

/// Anchors kept per image before the proposal NMS.
const PRE_NMS: usize = 2000;
/// Anchors sampled per image for the RPN loss.
const RPN_SAMPLES: usize = 256;

/// One detection, in the pixels of the image given to [`Detector::detect`].
#[derive(Debug, Clone, PartialEq)]
pub struct RawDetection {
    /// `[x0, y0, x1, y1]`.
    pub bbox: Box2,
    /// 0 drawer, 1 left-hinged, 2 right-hinged.
    pub class: usize,
    /// Class probability.
    pub score: f32,
    /// Row-major mask of the image's size.
    pub mask: Vec<bool>,
    /// Handle keypoint `[u, v]` (pixel indices: the centre of pixel (0, 0) is (0, 0)).
    pub keypoint: [f32; 2],
    /// Probabilities of none, knob, vertical, horizontal.
    pub orientation: [f32; ORIENTATIONS],
}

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

/// The network with its config.
#[derive(Debug)]
pub struct Detector {
    /// Shape and thresholds.
    pub config: DetectorConfig,
    /// Parameters.
    pub network: Network,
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

fn to_vec(t: Tensor<1>) -> Vec<f32> {
    t.into_data()
        .convert::<f32>()
        .try_to_vec::<f32>()
        .unwrap_or_default()
}

fn scalar(t: &Tensor<1>) -> f32 {
    to_vec(t.clone().detach())
        .first()
        .copied()
        .unwrap_or(f32::NAN)
}

/// RPN outputs flattened in anchor order: logits `[batch * anchors]`, deltas
/// `[batch * anchors * 4]`.
fn flatten_rpn(rpn: RpnOutput) -> (Tensor<1>, Tensor<1>, usize) {
    let batch = rpn.objectness[0].dims()[0];
    let mut logits = Vec::new();
    let mut deltas = Vec::new();
    let mut anchors = 0;
    for (o, d) in rpn.objectness.into_iter().zip(rpn.deltas) {
        let [b, a, h, w] = o.dims();
        anchors += h * w * a;
        logits.push(o.permute([0, 2, 3, 1]).reshape([b, h * w * a]));
        deltas.push(
            d.reshape([b, a, 4, h, w])
                .permute([0, 3, 4, 1, 2])
                .reshape([b, h * w * a * 4]),
        );
    }
    let logits = Tensor::cat(logits, 1).reshape([batch * anchors]);
    let deltas = Tensor::cat(deltas, 1).reshape([batch * anchors * 4]);
    (logits, deltas, anchors)
}

impl Detector {
    /// A freshly initialised detector.
    pub fn new(config: DetectorConfig, device: &Device) -> Self {
        let network = Network::new(&config, device);
        Self { config, network }
    }

    fn anchors_for(&self, pyramid: &Pyramid) -> Vec<Box2> {
        let dims: Vec<(usize, usize)> = pyramid
            .levels
            .iter()
            .map(|l| {
                let [_, _, h, w] = l.dims();
                (h, w)
            })
            .collect();
        targets::anchors(
            &dims,
            &self.config.strides(),
            &self.config.anchor_sizes,
            &self.config.anchor_ratios,
        )
    }

    /// The levels RoIs are pooled from (all but P6) and their strides.
    fn pooled_levels<'p>(&self, pyramid: &'p Pyramid) -> (&'p [Tensor<4>], Vec<f32>) {
        let n = pyramid.levels.len() - 1;
        let mut strides = self.config.strides();
        strides.truncate(n);
        (&pyramid.levels[..n], strides)
    }

    /// The view that fits a `width x height` image onto the network's canvas, and the canvas.
    pub fn view_for(&self, width: usize, height: usize) -> (ViewTransform, (usize, usize)) {
        let scale = fit_scale(width, height, self.config.input_long_side);
        let canvas = (
            canvas_side((width as f32 * scale).round() as usize),
            canvas_side((height as f32 * scale).round() as usize),
        );
        let view = ViewTransform {
            scale,
            offset: [0.0, 0.0],
            flip: false,
            image_width: width as f32,
        };
        (view, canvas)
    }

    /// Detects fronts in an upright RGB8 image of `width x height`; with `flip_test` the
    /// mirrored image is detected too and each detection averaged with its mirror twin (see
    /// [`crate::flip_test`]). The network must live on a device without autodiff (see
    /// [`crate::weights::load`]).
    pub fn detect(
        &self,
        rgb: &[u8],
        width: usize,
        height: usize,
        device: &Device,
    ) -> Vec<RawDetection> {
        let plain = self.detect_view(rgb, width, height, device, false);
        if !self.config.flip_test {
            return plain;
        }
        let mirrored = self.detect_view(rgb, width, height, device, true);
        crate::flip_test::merge(plain, mirrored)
    }

    /// One pass of the network over the image, mirrored or not; results in the image's pixels
    /// (a mirrored pass's classes still as the network saw them).
    fn detect_view(
        &self,
        rgb: &[u8],
        width: usize,
        height: usize,
        device: &Device,
        flip: bool,
    ) -> Vec<RawDetection> {
        let (mut view, (cw, ch)) = self.view_for(width, height);
        view.flip = flip;
        let input = render_input(
            rgb,
            (width, height),
            &view,
            (cw, ch),
            ColourJitter::default(),
            self.config.backbone.input_normalisation(),
        );
        let image = Tensor::<4>::from_data(TensorData::new(input, [1, 3, ch, cw]), device);
        let pyramid = self.network.pyramid(image);
        let anchors = self.anchors_for(&pyramid);
        let (logits, deltas, _) = flatten_rpn(self.network.rpn(&pyramid));
        let content = (width as f32 * view.scale, height as f32 * view.scale);
        let proposals = targets::proposals(
            &anchors,
            &to_vec(logits),
            &to_vec(deltas),
            content,
            PRE_NMS,
            self.config.test_proposals,
        );
        if proposals.is_empty() {
            return Vec::new();
        }
        let (levels, strides) = self.pooled_levels(&pyramid);
        let rois: Vec<(usize, Box2)> = proposals.iter().map(|p| (0, p.0)).collect();
        let pooled = roi_align_levels(levels, &strides, &rois, BOX_POOL, device);
        let (class_logits, box_deltas, orientation_logits) = self.network.box_head(pooled);
        let n = rois.len();
        let probs = to_vec(softmax(class_logits, 1).reshape([n * (CLASSES + 1)]));
        let box_deltas = to_vec(box_deltas.reshape([n * 4 * CLASSES]));
        let orientation_logits = to_vec(orientation_logits.reshape([n * ORIENTATIONS * CLASSES]));
        // Candidates per class, then class-wise NMS.
        let mut kept: Vec<(Box2, usize, f32, usize)> = Vec::new();
        for class in 0..CLASSES {
            let mut boxes = Vec::new();
            let mut scores = Vec::new();
            let mut from = Vec::new();
            for (r, roi) in rois.iter().enumerate() {
                let score = probs[r * (CLASSES + 1) + class + 1];
                if score <= self.config.score_threshold {
                    continue;
                }
                let d = &box_deltas[r * 4 * CLASSES + 4 * class..][..4];
                let b = targets::clip(&decode(&roi.1, d, HEAD_WEIGHTS), content.0, content.1);
                if b[2] - b[0] < 1.0 || b[3] - b[1] < 1.0 {
                    continue;
                }
                boxes.push(b);
                scores.push(score);
                from.push(r);
            }
            for i in nms(&boxes, &scores, self.config.detection_nms) {
                kept.push((boxes[i], class, scores[i], from[i]));
            }
        }
        kept.sort_by(|a, b| b.2.total_cmp(&a.2));
        let boxes: Vec<Box2> = kept.iter().map(|k| k.0).collect();
        let scores: Vec<f32> = kept.iter().map(|k| k.2).collect();
        let mut kept: Vec<_> = nms(&boxes, &scores, self.config.agnostic_nms)
            .into_iter()
            .map(|i| kept[i])
            .collect();
        kept.truncate(self.config.max_detections);
        if kept.is_empty() {
            return Vec::new();
        }
        let final_rois: Vec<(usize, Box2)> = kept.iter().map(|k| (0, k.0)).collect();
        let pooled = roi_align_levels(levels, &strides, &final_rois, MASK_POOL, device);
        let m = final_rois.len();
        let cells = MASK_SIDE * MASK_SIDE;
        let masks = to_vec(
            self.network
                .mask_head(pooled.clone())
                .reshape([m * CLASSES * cells]),
        );
        let heatmaps = to_vec(self.network.keypoint_head(pooled).reshape([m * cells]));
        kept.iter()
            .enumerate()
            .map(|(i, &(b, class, score, from))| {
                let logits = &orientation_logits
                    [from * ORIENTATIONS * CLASSES + class * ORIENTATIONS..][..ORIENTATIONS];
                let top = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
                let e: Vec<f32> = logits.iter().map(|l| (l - top).exp()).collect();
                let sum: f32 = e.iter().sum();
                let mut orientation = [0.0; ORIENTATIONS];
                for (o, v) in orientation.iter_mut().zip(&e) {
                    *o = v / sum;
                }
                let mask_logits = &masks[(i * CLASSES + class) * cells..][..cells];
                // Back from continuous coordinates to pixel indices (centres at integers).
                let [u, v] = view.to_image(keypoint_from_heatmap(
                    &b,
                    MASK_SIDE,
                    &heatmaps[i * cells..][..cells],
                ));
                let keypoint = [u - 0.5, v - 0.5];
                RawDetection {
                    bbox: view.box_to_image(b),
                    class,
                    score,
                    mask: paste_mask(mask_logits, &b, &view, width, height),
                    keypoint,
                    orientation,
                }
            })
            .collect()
    }

    /// The training loss of a batch (all samples on the same canvas); `device` must have
    /// autodiff. Returns the total to back-propagate and its parts.
    pub fn losses(
        &self,
        batch: &[TrainSample],
        device: &Device,
        rng: &mut impl Rng,
    ) -> (Tensor<1>, LossParts) {
        let (cw, ch) = batch[0].canvas;
        let mut input = Vec::with_capacity(batch.len() * 3 * cw * ch);
        for s in batch {
            input.extend_from_slice(&s.input);
        }
        let image =
            Tensor::<4>::from_data(TensorData::new(input, [batch.len(), 3, ch, cw]), device);
        let pyramid = self.network.pyramid(image);
        let anchors = self.anchors_for(&pyramid);
        let (logits, deltas, per_image) = flatten_rpn(self.network.rpn(&pyramid));
        let logits_cpu = to_vec(logits.clone().detach());
        let deltas_cpu = to_vec(deltas.clone().detach());

        // RPN targets and proposals, image by image.
        let mut rpn_index = Vec::new();
        let mut rpn_label = Vec::new();
        let mut rpn_box_index = Vec::new();
        let mut rpn_box_target = Vec::new();
        let mut rois: Vec<(usize, Box2)> = Vec::new();
        let mut roi_truth: Vec<Option<usize>> = Vec::new();
        for (b, sample) in batch.iter().enumerate() {
            let truth: Vec<Box2> = sample.instances.iter().map(|i| i.bbox).collect();
            let t = rpn_targets(&anchors, &truth, RPN_SAMPLES, rng);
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
                &anchors,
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
            let negatives = sample.negatives.iter().filter(|n| {
                truth
                    .iter()
                    .all(|t| ajar_perception::boxes::iou(n, t) < 0.5)
            });
            for &negative in negatives.take(NEGATIVE_ROIS) {
                rois.push((b, negative));
                roi_truth.push(None);
            }
        }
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

        // Box head on the sampled RoIs.
        let (levels, strides) = self.pooled_levels(&pyramid);
        let pooled = roi_align_levels(levels, &strides, &rois, BOX_POOL, device);
        let (class_logits, box_deltas, orientation_logits) = self.network.box_head(pooled);
        let n = rois.len();
        // Background and known types: -log p(label); a front of unknown type: -log of the
        // three types' probabilities together.
        let class_of = |b: usize, t: Option<usize>| t.map(|t| batch[b].instances[t].class);
        let labels: Vec<i64> = rois
            .iter()
            .zip(&roi_truth)
            .map(|((b, _), &t)| match class_of(*b, t) {
                None => 0,
                Some(Some(k)) => k as i64 + 1,
                Some(None) => 0, // masked out below
            })
            .collect();
        let unknown: Vec<f32> = rois
            .iter()
            .zip(&roi_truth)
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
        let class =
            -(log_p.gather(1, label_tensor) * column(known) + log_front * column(unknown)).mean();
        let mut box_index = Vec::new();
        let mut box_target = Vec::new();
        let mut orientation_index = Vec::new();
        let mut orientation_label = Vec::new();
        let mut mask_rois = Vec::new();
        let mut mask_of = Vec::new();
        let mut per_image_masks = vec![0usize; batch.len()];
        for (r, (&(b, roi), t)) in rois.iter().zip(&roi_truth).enumerate() {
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
        let zero = || Tensor::<1>::zeros([1], device);
        let foreground = orientation_label.len();
        let r#box = if box_index.is_empty() {
            zero()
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
        };
        let orientation = if foreground == 0 {
            zero()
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
        };

        // Mask and keypoint heads on (a capped number of) foreground RoIs.
        let (mask, keypoint) = if mask_rois.is_empty() {
            (zero(), zero())
        } else {
            let m = mask_rois.len();
            let cells = MASK_SIDE * MASK_SIDE;
            let pooled = roi_align_levels(levels, &strides, &mask_rois, MASK_POOL, device);
            let mut rows = Vec::new();
            let mut target = Vec::with_capacity(m * cells);
            let mut kp_rows = Vec::new();
            let mut kp_cells = Vec::new();
            for (i, (&(_, roi), instance)) in mask_rois.iter().zip(&mask_of).enumerate() {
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
        };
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
}

/// Pastes a `28 x 28` mask of logits predicted over input box `b` into a `width x height`
/// image mask (bilinear, threshold at probability 0.5, i.e. logit 0).
fn paste_mask(
    logits: &[f32],
    b: &Box2,
    view: &ViewTransform,
    width: usize,
    height: usize,
) -> Vec<bool> {
    let mut mask = vec![false; width * height];
    let image_box = view.box_to_image(*b);
    let x0 = image_box[0].floor().max(0.0) as usize;
    let y0 = image_box[1].floor().max(0.0) as usize;
    let x1 = (image_box[2].ceil() as usize).min(width);
    let y1 = (image_box[3].ceil() as usize).min(height);
    let side = MASK_SIDE as f32;
    for y in y0..y1 {
        for x in x0..x1 {
            let [ix, iy] = view.to_input([x as f32 + 0.5, y as f32 + 0.5]);
            // Mask cell coordinates with centres at integers.
            let u = (ix - b[0]) / (b[2] - b[0]) * side - 0.5;
            let v = (iy - b[1]) / (b[3] - b[1]) * side - 0.5;
            if u < -0.5 || v < -0.5 || u > side - 0.5 || v > side - 0.5 {
                continue;
            }
            let value = ajar_perception::boxes::bilinear_taps(MASK_SIDE, MASK_SIDE, v, u)
                .map(|taps| taps.iter().map(|&(i, w)| w * logits[i]).sum::<f32>())
                .unwrap_or(f32::NEG_INFINITY);
            mask[y * width + x] = value > 0.0;
        }
    }
    mask
}
