//! The geometry around the network, in plain Rust: anchors, box coding, proposals, and the
//! matching and sampling that turn ground truth into training targets.
//!
//! Boxes are `[x0, y0, x1, y1]` in network-input pixels (see `crate::boxes`). An
//! anchor of side `s` and ratio `r` (height / width) sits at the centre of each cell of its
//! level: width `s / sqrt(r)`, height `s * sqrt(r)`. A box is coded against a reference box as
//! `(wx dx / w, wy dy / h, ww ln(w' / w), wh ln(h' / h))`, the Faster R-CNN parameterisation:
//! weights 1 for the RPN and (10, 10, 5, 5) for the box head.

use rand::seq::SliceRandom;
use rand::Rng;

use crate::boxes::{iou, nms, Box2};

/// Weights of the RPN's box coding.
pub(crate) const RPN_WEIGHTS: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
/// Weights of the box head's coding.
pub(crate) const HEAD_WEIGHTS: [f32; 4] = [10.0, 10.0, 5.0, 5.0];
/// The largest log-scale a delta may apply (detectron2's ln(1000 / 16)).
const MAX_LOG_SCALE: f32 = 4.135;

/// Anchors of every level in the order the RPN's outputs are flattened: level, row, column,
/// ratio. `level_dims` are the `(height, width)` of P3..P6, `strides` their strides.
pub(crate) fn anchors(
    level_dims: &[(usize, usize)],
    strides: &[f32],
    sizes: &[f32],
    ratios: &[f32],
) -> Vec<Box2> {
    let mut out = Vec::new();
    for (level, &(h, w)) in level_dims.iter().enumerate() {
        let (stride, size) = (strides[level], sizes[level]);
        for y in 0..h {
            for x in 0..w {
                let (cx, cy) = ((x as f32 + 0.5) * stride, (y as f32 + 0.5) * stride);
                for &ratio in ratios {
                    let (bw, bh) = (size / ratio.sqrt(), size * ratio.sqrt());
                    out.push([cx - bw / 2.0, cy - bh / 2.0, cx + bw / 2.0, cy + bh / 2.0]);
                }
            }
        }
    }
    out
}

/// Codes `target` against `reference`.
pub(crate) fn encode(reference: &Box2, target: &Box2, weights: [f32; 4]) -> [f32; 4] {
    let (rw, rh) = (reference[2] - reference[0], reference[3] - reference[1]);
    let (rx, ry) = (reference[0] + rw / 2.0, reference[1] + rh / 2.0);
    let (tw, th) = (target[2] - target[0], target[3] - target[1]);
    let (tx, ty) = (target[0] + tw / 2.0, target[1] + th / 2.0);
    [
        weights[0] * (tx - rx) / rw,
        weights[1] * (ty - ry) / rh,
        weights[2] * (tw / rw).ln(),
        weights[3] * (th / rh).ln(),
    ]
}

/// Applies `deltas` to `reference` (the inverse of [`encode`]).
pub(crate) fn decode(reference: &Box2, deltas: &[f32], weights: [f32; 4]) -> Box2 {
    let (rw, rh) = (reference[2] - reference[0], reference[3] - reference[1]);
    let (rx, ry) = (reference[0] + rw / 2.0, reference[1] + rh / 2.0);
    let cx = rx + deltas[0] / weights[0] * rw;
    let cy = ry + deltas[1] / weights[1] * rh;
    let w = rw * (deltas[2] / weights[2]).min(MAX_LOG_SCALE).exp();
    let h = rh * (deltas[3] / weights[3]).min(MAX_LOG_SCALE).exp();
    [cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0]
}

/// Clips a box to a `width x height` image.
pub(crate) fn clip(b: &Box2, width: f32, height: f32) -> Box2 {
    [
        b[0].clamp(0.0, width),
        b[1].clamp(0.0, height),
        b[2].clamp(0.0, width),
        b[3].clamp(0.0, height),
    ]
}

/// For each box, the index of the ground-truth box it overlaps most and that IoU (`None` when
/// there is no ground truth).
pub(crate) fn best_match(boxes: &[Box2], truth: &[Box2]) -> Vec<Option<(usize, f32)>> {
    boxes
        .iter()
        .map(|b| {
            truth
                .iter()
                .enumerate()
                .map(|(i, t)| (i, iou(b, t)))
                .max_by(|a, b| a.1.total_cmp(&b.1))
        })
        .collect()
}

/// The RPN's training targets for one image.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RpnTargets {
    /// Sampled anchor indices and their label (1 object, 0 background).
    pub sampled: Vec<(usize, f32)>,
    /// Positive anchor indices and their coded ground truth.
    pub positives: Vec<(usize, [f32; 4])>,
}

/// Labels anchors (object at IoU >= 0.7 or when an anchor is some box's best, background
/// below 0.3, else ignored) and samples `per_image` of them, at most half objects.
pub(crate) fn rpn_targets(
    anchors: &[Box2],
    truth: &[Box2],
    per_image: usize,
    rng: &mut impl Rng,
) -> RpnTargets {
    let matches = best_match(anchors, truth);
    let mut label: Vec<i8> = matches
        .iter()
        .map(|m| match m {
            Some((_, v)) if *v >= 0.7 => 1,
            Some((_, v)) if *v >= 0.3 => -1,
            _ => 0,
        })
        .collect();
    let mut assigned: Vec<Option<usize>> = matches.iter().map(|m| m.map(|(i, _)| i)).collect();
    // Every ground-truth box gets its best anchors (ties included), however low the overlap.
    for (t, truth_box) in truth.iter().enumerate() {
        let overlaps: Vec<f32> = anchors.iter().map(|a| iou(a, truth_box)).collect();
        let best = overlaps.iter().copied().fold(0.0f32, f32::max);
        if best <= 0.0 {
            continue;
        }
        for (a, &v) in overlaps.iter().enumerate() {
            if v >= best - 1e-6 {
                label[a] = 1;
                assigned[a] = Some(t);
            }
        }
    }
    let mut positive: Vec<usize> = (0..anchors.len()).filter(|&a| label[a] == 1).collect();
    let mut negative: Vec<usize> = (0..anchors.len()).filter(|&a| label[a] == 0).collect();
    positive.shuffle(rng);
    negative.shuffle(rng);
    positive.truncate(per_image / 2);
    negative.truncate(per_image - positive.len());
    let positives = positive
        .iter()
        .filter_map(|&a| assigned[a].map(|t| (a, encode(&anchors[a], &truth[t], RPN_WEIGHTS))))
        .collect();
    let sampled = positive
        .iter()
        .map(|&a| (a, 1.0))
        .chain(negative.iter().map(|&a| (a, 0.0)))
        .collect();
    RpnTargets { sampled, positives }
}

/// Proposals of one image from its anchors, objectness logits and deltas (flattened in anchor
/// order): the best `pre_nms` by score, decoded and clipped to the `width x height` image,
/// boxes under 1 px dropped, NMS at 0.7, the best `keep` returned with their logits.
pub(crate) fn proposals(
    anchors: &[Box2],
    logits: &[f32],
    deltas: &[f32],
    (width, height): (f32, f32),
    pre_nms: usize,
    keep: usize,
) -> Vec<(Box2, f32)> {
    let mut order: Vec<usize> = (0..anchors.len()).collect();
    order.sort_by(|&a, &b| logits[b].total_cmp(&logits[a]));
    order.truncate(pre_nms);
    let mut boxes = Vec::with_capacity(order.len());
    let mut scores = Vec::with_capacity(order.len());
    for &a in &order {
        let b = clip(
            &decode(&anchors[a], &deltas[4 * a..4 * a + 4], RPN_WEIGHTS),
            width,
            height,
        );
        if b[2] - b[0] >= 1.0 && b[3] - b[1] >= 1.0 && logits[a].is_finite() {
            boxes.push(b);
            scores.push(logits[a]);
        }
    }
    nms(&boxes, &scores, 0.7)
        .into_iter()
        .take(keep)
        .map(|i| (boxes[i], scores[i]))
        .collect()
}

/// The RoIs that train the box head, for one image: `rois` (proposals plus the ground truth),
/// each with the ground-truth index it stands for (`None` for background: IoU below 0.5).
/// At most a quarter are foreground.
pub(crate) fn sample_rois(
    proposals: &[Box2],
    truth: &[Box2],
    per_image: usize,
    rng: &mut impl Rng,
) -> Vec<(Box2, Option<usize>)> {
    let candidates: Vec<Box2> = proposals.iter().chain(truth.iter()).copied().collect();
    let matches = best_match(&candidates, truth);
    let mut foreground = Vec::new();
    let mut background = Vec::new();
    for (i, m) in matches.iter().enumerate() {
        match m {
            Some((t, v)) if *v >= 0.5 => foreground.push((candidates[i], Some(*t))),
            _ => background.push((candidates[i], None)),
        }
    }
    foreground.shuffle(rng);
    background.shuffle(rng);
    foreground.truncate(per_image / 4);
    background.truncate(per_image - foreground.len());
    foreground.into_iter().chain(background).collect()
}

/// The `side x side` mask target of `roi`: 1 where the ground-truth mask covers the cell's
/// centre. `covered(x, y)` reads the mask at network-input pixel coordinates.
pub(crate) fn mask_target(roi: &Box2, side: usize, covered: impl Fn(f32, f32) -> bool) -> Vec<f32> {
    let (w, h) = (
        (roi[2] - roi[0]) / side as f32,
        (roi[3] - roi[1]) / side as f32,
    );
    let mut out = Vec::with_capacity(side * side);
    for row in 0..side {
        for col in 0..side {
            let x = roi[0] + (col as f32 + 0.5) * w;
            let y = roi[1] + (row as f32 + 0.5) * h;
            out.push(if covered(x, y) { 1.0 } else { 0.0 });
        }
    }
    out
}

/// The heatmap cell (row-major in `side x side`) of a keypoint inside `roi`, `None` outside.
pub(crate) fn keypoint_cell(roi: &Box2, side: usize, keypoint: [f32; 2]) -> Option<usize> {
    let u = (keypoint[0] - roi[0]) / (roi[2] - roi[0]) * side as f32;
    let v = (keypoint[1] - roi[1]) / (roi[3] - roi[1]) * side as f32;
    if !(u >= 0.0 && v >= 0.0 && u < side as f32 && v < side as f32) {
        return None;
    }
    Some(v as usize * side + u as usize)
}

/// The keypoint a heatmap puts in `roi`: the best cell, refined by the softmax-weighted centre
/// of its 3x3 neighbourhood (sub-cell precision), in network-input pixels.
pub(crate) fn keypoint_from_heatmap(roi: &Box2, side: usize, logits: &[f32]) -> [f32; 2] {
    let best = (0..logits.len())
        .max_by(|&a, &b| logits[a].total_cmp(&logits[b]))
        .unwrap_or(0);
    let (row, col) = ((best / side) as i64, (best % side) as i64);
    let (mut sum, mut su, mut sv) = (0.0f32, 0.0f32, 0.0f32);
    for dr in -1..=1 {
        for dc in -1..=1 {
            let (r, c) = (row + dr, col + dc);
            if r < 0 || c < 0 || r >= side as i64 || c >= side as i64 {
                continue;
            }
            let weight = (logits[(r as usize) * side + c as usize] - logits[best]).exp();
            sum += weight;
            su += weight * (c as f32 + 0.5);
            sv += weight * (r as f32 + 0.5);
        }
    }
    let (u, v) = (su / sum, sv / sum);
    [
        roi[0] + u / side as f32 * (roi[2] - roi[0]),
        roi[1] + v / side as f32 * (roi[3] - roi[1]),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn coding_round_trips() {
        let reference = [10.0, 20.0, 50.0, 100.0];
        let target = [12.0, 18.0, 70.0, 90.0];
        for weights in [RPN_WEIGHTS, HEAD_WEIGHTS] {
            let d = encode(&reference, &target, weights);
            let back = decode(&reference, &d, weights);
            for i in 0..4 {
                assert!((back[i] - target[i]).abs() < 1e-4, "{back:?}");
            }
        }
        assert_eq!(encode(&reference, &reference, HEAD_WEIGHTS), [0.0; 4]);
    }

    #[test]
    fn anchors_sit_on_cell_centres_with_their_ratio() {
        let a = anchors(&[(1, 2)], &[8.0], &[32.0], &[1.0, 4.0]);
        assert_eq!(a.len(), 4);
        assert_eq!(a[0], [4.0 - 16.0, 4.0 - 16.0, 4.0 + 16.0, 4.0 + 16.0]);
        // Ratio 4: width 16, height 64, at the second cell's centre (12, 4).
        assert_eq!(a[3], [12.0 - 8.0, 4.0 - 32.0, 12.0 + 8.0, 4.0 + 32.0]);
    }

    #[test]
    fn rpn_targets_give_every_box_an_anchor() {
        let a = anchors(&[(4, 4)], &[16.0], &[16.0], &[1.0]);
        // A box no anchor overlaps by 0.7 still gets its best anchor.
        let truth = [[0.0, 0.0, 30.0, 10.0]];
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let t = rpn_targets(&a, &truth, 8, &mut rng);
        assert_eq!(t.positives.len(), 1);
        assert_eq!(t.sampled.len(), 8);
        assert_eq!(t.sampled.iter().filter(|s| s.1 == 1.0).count(), 1);
        let (anchor, code) = t.positives[0];
        let back = decode(&a[anchor], &code, RPN_WEIGHTS);
        assert!((back[2] - 30.0).abs() < 1e-3);
    }

    #[test]
    fn proposals_decode_clip_and_suppress() {
        let a = [
            [0.0, 0.0, 10.0, 10.0],
            [1.0, 1.0, 11.0, 11.0],
            [50.0, 50.0, 90.0, 90.0],
        ];
        let logits = [2.0, 1.0, 0.5];
        let deltas = [0.0; 12];
        let p = proposals(&a, &logits, &deltas, (80.0, 80.0), 10, 10);
        // The first two overlap by IoU 0.68, under the 0.7 threshold, so both stay...
        assert_eq!(p.len(), 3);
        // ...and the third is clipped to the image.
        assert_eq!(p[2].0, [50.0, 50.0, 80.0, 80.0]);
        let p = proposals(&a, &logits, &deltas, (80.0, 80.0), 10, 1);
        assert_eq!(p.len(), 1);
    }

    #[test]
    fn sampled_rois_include_the_truth_and_cap_the_foreground() {
        let truth = [[0.0, 0.0, 10.0, 10.0]];
        let proposals = vec![[50.0, 50.0, 60.0, 60.0]; 10];
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let rois = sample_rois(&proposals, &truth, 8, &mut rng);
        assert_eq!(rois.len(), 8);
        assert_eq!(rois.iter().filter(|r| r.1 == Some(0)).count(), 1);
    }

    #[test]
    fn keypoints_go_to_cells_and_back() {
        let roi = [10.0, 10.0, 38.0, 66.0];
        let kp = [20.5, 30.0];
        let cell = keypoint_cell(&roi, 28, kp).unwrap();
        let mut logits = vec![-10.0; 28 * 28];
        logits[cell] = 10.0;
        let back = keypoint_from_heatmap(&roi, 28, &logits);
        // Within half a cell (1 px by 2 px here).
        assert!(
            (back[0] - kp[0]).abs() <= 0.5 && (back[1] - kp[1]).abs() <= 1.0,
            "{back:?}"
        );
        assert_eq!(keypoint_cell(&roi, 28, [5.0, 20.0]), None);
        let mask = mask_target(&roi, 4, |x, _| x < 24.0);
        assert_eq!(&mask[..4], &[1.0, 1.0, 0.0, 0.0]);
    }
}
