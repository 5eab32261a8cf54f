//! The detector as a system: an upright RGB image in, detections out; and, while training, a
//! batch of annotated images in, losses out.
//!
//! Inference: pyramid → RPN → proposals (NMS 0.7, `test_proposals`) → box head → per-class
//! scores above `score_threshold`, class-specific boxes, class-wise NMS → mask, keypoint and
//! orientation heads on the final boxes → masks pasted back at the image's size.
//!
//! Training's half, the loss over a batch, lives in `losses.rs` ([`Detector::losses`]); its inputs
//! and parts ([`TrainSample`], [`TrainInstance`], [`LossParts`]) are re-exported here.

use burn::tensor::activation::softmax;
use burn::tensor::{Device, Tensor, TensorData};

use ajar_core::{ArticulationKind, HandleOrientation};

use crate::boxes::{nms, Box2};
use crate::config::{DetectorConfig, BOX_POOL, CLASSES, MASK_POOL, MASK_SIDE, ORIENTATIONS};
use crate::input::{canvas_side, fit_scale, render_input, ColourJitter, ViewTransform};
use crate::network::{Network, Pyramid, RpnOutput};
use crate::roi::roi_align_levels;
use crate::targets::{self, decode, keypoint_from_heatmap, HEAD_WEIGHTS};

pub(crate) use crate::losses::{LossParts, TrainInstance, TrainSample};

/// Anchors kept per image before the proposal NMS.
pub(crate) const PRE_NMS: usize = 2000;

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

/// A door's hinge side from its handle keypoint ([`DetectorConfig::hinge_from_handle`]), by
/// the rule that types box-only real labels ([`crate::kind_from_handle`]): left-hinged where
/// the handle is in the right 30% of the box, right-hinged in the left 30% (unless it is a
/// horizontal bar on a wide front). Drawers, and doors whose handle says nothing, keep their
/// class.
pub(crate) fn hinge_from_handle(detection: &mut RawDetection) {
    const LEFT_HINGED: usize = 1;
    const RIGHT_HINGED: usize = 2;
    if !matches!(detection.class, LEFT_HINGED | RIGHT_HINGED) {
        return;
    }
    let [x0, y0, x1, y1] = detection.bbox.map(f64::from);
    // The orientation head's order: none, knob, vertical, horizontal.
    let orientation = match (0..ORIENTATIONS)
        .max_by(|&a, &b| detection.orientation[a].total_cmp(&detection.orientation[b]))
    {
        Some(1) => Some(HandleOrientation::Knob),
        Some(2) => Some(HandleOrientation::Vertical),
        Some(3) => Some(HandleOrientation::Horizontal),
        _ => None,
    };
    let bbox = [x0, y0, x1 - x0, y1 - y0];
    match crate::kind_from_handle(bbox, f64::from(detection.keypoint[0]), orientation) {
        Some(ArticulationKind::LeftHinged) => detection.class = LEFT_HINGED,
        Some(ArticulationKind::RightHinged) => detection.class = RIGHT_HINGED,
        _ => {}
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

pub(crate) fn to_vec(t: Tensor<1>) -> Vec<f32> {
    t.into_data()
        .convert::<f32>()
        .try_to_vec::<f32>()
        .unwrap_or_default()
}

/// RPN outputs flattened in anchor order: logits `[batch * anchors]`, deltas
/// `[batch * anchors * 4]`.
pub(crate) fn flatten_rpn(rpn: RpnOutput) -> (Tensor<1>, Tensor<1>, usize) {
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

    pub(crate) fn anchors_for(&self, pyramid: &Pyramid) -> Vec<Box2> {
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
    pub(crate) fn pooled_levels<'p>(&self, pyramid: &'p Pyramid) -> (&'p [Tensor<4>], Vec<f32>) {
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
    /// [`crate::mirror_tta`]). The network must live on a device without autodiff (see
    /// [`crate::weights::load`]).
    pub fn detect(
        &self,
        rgb: &[u8],
        width: usize,
        height: usize,
        device: &Device,
    ) -> Vec<RawDetection> {
        let plain = self.detect_view(rgb, width, height, device, false);
        let mut detections = if self.config.flip_test {
            let mirrored = self.detect_view(rgb, width, height, device, true);
            crate::mirror_tta::merge_twins(plain, mirrored)
        } else {
            plain
        };
        if self.config.hinge_from_handle {
            detections.iter_mut().for_each(hinge_from_handle);
        }
        detections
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
            let value = crate::boxes::bilinear_taps(MASK_SIDE, MASK_SIDE, v, u)
                .map(|taps| taps.iter().map(|&(i, w)| w * logits[i]).sum::<f32>())
                .unwrap_or(f32::NEG_INFINITY);
            mask[y * width + x] = value > 0.0;
        }
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;

    fn door(class: usize, keypoint_u: f32) -> RawDetection {
        RawDetection {
            bbox: [100.0, 50.0, 300.0, 400.0],
            class,
            score: 0.9,
            mask: Vec::new(),
            keypoint: [keypoint_u, 200.0],
            orientation: [0.0, 0.0, 1.0, 0.0],
        }
    }

    #[test]
    fn a_doors_hinge_is_the_edge_away_from_its_handle() {
        // Handle at 90% across: hinge on the left, whatever the classifier said.
        for class in [1, 2] {
            let mut d = door(class, 280.0);
            hinge_from_handle(&mut d);
            assert_eq!(d.class, 1);
            let mut d = door(class, 120.0);
            hinge_from_handle(&mut d);
            assert_eq!(d.class, 2);
            // In the middle (a bar along the top edge): the classifier's side stays.
            let mut d = door(class, 200.0);
            hinge_from_handle(&mut d);
            assert_eq!(d.class, class);
        }
        // Drawers are never re-typed.
        let mut d = door(0, 280.0);
        hinge_from_handle(&mut d);
        assert_eq!(d.class, 0);
    }
}
