//! How well a detector did on annotated images: COCO-style AP at IoU 0.5 on masks and boxes,
//! and, on the detections matched to ground truth, articulation-type accuracy, handle keypoint
//! error and handle-orientation accuracy, overall and per class.
//!
//! AP50 per class: detections of that class in score order are matched greedily to unmatched
//! ground truth of that class with IoU >= 0.5; precision is made monotone and averaged at 101
//! recall points (COCO's interpolation). The overall figure is the mean over classes that have
//! ground truth. The matched-pair figures pair each ground truth with the best-scoring
//! detection of any class whose mask overlaps it by IoU >= 0.5 (each detection used once), so a
//! wrong type counts against type accuracy rather than vanishing from it.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use ajar_core::{ArticulationKind, HandleOrientation};

use crate::boxes::{iou, Box2};

/// One instance, true or predicted, in image pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// Articulation type.
    pub kind: ArticulationKind,
    /// Box.
    pub bbox: Box2,
    /// Row-major mask of the image's size.
    pub mask: Vec<bool>,
    /// Handle keypoint.
    pub keypoint: [f32; 2],
    /// Handle orientation (`None`: the detector says there is no handle).
    pub orientation: Option<HandleOrientation>,
    /// Confidence (1 for ground truth).
    pub score: f32,
}

/// The truth and the predictions of one image.
#[derive(Debug, Clone, PartialEq)]
pub struct ImageResult {
    /// Width (px).
    pub width: usize,
    /// Height (px).
    pub height: usize,
    /// Ground truth.
    pub truth: Vec<Instance>,
    /// Detections.
    pub predicted: Vec<Instance>,
}

/// Figures for one class (or all).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figures {
    /// Ground-truth instances.
    pub truths: usize,
    /// Detections.
    pub detections: usize,
    /// Ground truths with a matched detection (mask IoU >= 0.5, any class).
    pub matched: usize,
    /// Mask AP at IoU 0.5.
    pub mask_ap50: f64,
    /// Box AP at IoU 0.5.
    pub box_ap50: f64,
    /// Fraction of matched pairs of the right type.
    pub type_accuracy: f64,
    /// Median handle keypoint error of matched pairs (px).
    pub keypoint_median_px: f64,
    /// Fraction of matched pairs with the right handle orientation.
    pub orientation_accuracy: f64,
}

/// Per-image error counts, to find the worst cases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImageErrors {
    /// Index into the evaluated images.
    pub image: usize,
    /// Ground truths without a matched detection.
    pub missed: usize,
    /// Detections matched to nothing.
    pub false_positives: usize,
    /// Matched with the wrong type.
    pub wrong_type: usize,
    /// Matched with the keypoint more than 10 px off.
    pub keypoint_off: usize,
    /// Matched with the wrong orientation.
    pub wrong_orientation: usize,
}

impl ImageErrors {
    /// All errors together.
    pub fn total(&self) -> usize {
        self.missed
            + self.false_positives
            + self.wrong_type
            + self.keypoint_off
            + self.wrong_orientation
    }
}

/// The whole evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DetectionMetrics {
    /// Images evaluated.
    pub images: usize,
    /// All classes.
    #[serde(flatten)]
    pub overall: Figures,
    /// By class name (`drawer`, `left_hinged`, `right_hinged`).
    pub per_class: BTreeMap<String, Figures>,
    /// Matched pairs by true type, then detected type.
    pub type_confusion: BTreeMap<String, BTreeMap<String, usize>>,
    /// Matched pairs by true handle orientation, then detected.
    pub orientation_confusion: BTreeMap<String, BTreeMap<String, usize>>,
    /// Per image, in image order.
    pub errors: Vec<ImageErrors>,
}

fn orientation_name(o: Option<HandleOrientation>) -> String {
    match o {
        Some(o) => serde_json::to_value(o)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_else(|| format!("{o:?}")),
        None => "none".to_string(),
    }
}

/// Pixels of a `width`-wide image inside `window` (clipped to the image) for which `set` holds.
fn count_in(width: usize, height: usize, window: &Box2, set: impl Fn(usize) -> bool) -> usize {
    let (x0, y0) = (
        window[0].floor().max(0.0) as usize,
        window[1].floor().max(0.0) as usize,
    );
    let x1 = (window[2].ceil().max(0.0) as usize).min(width);
    let y1 = (window[3].ceil().max(0.0) as usize).min(height);
    (y0..y1)
        .map(|y| (x0..x1).filter(|&x| set(y * width + x)).count())
        .sum()
}

/// Mask IoU. Masks are taken to be empty outside their own box (true of COCO boxes, which
/// enclose their masks, and of predictions, which are pasted inside theirs), so only the boxes
/// are scanned, not the whole image.
pub fn mask_iou(a: &Instance, b: &Instance, width: usize) -> f32 {
    let inter_box = [
        a.bbox[0].max(b.bbox[0]),
        a.bbox[1].max(b.bbox[1]),
        a.bbox[2].min(b.bbox[2]),
        a.bbox[3].min(b.bbox[3]),
    ];
    let height = a.mask.len().min(b.mask.len()) / width.max(1);
    let area_a = count_in(width, height, &a.bbox, |i| a.mask[i]);
    let area_b = count_in(width, height, &b.bbox, |i| b.mask[i]);
    // An empty or inverted intersection box scans nothing.
    let inter = count_in(width, height, &inter_box, |i| a.mask[i] && b.mask[i]);
    let union = area_a + area_b - inter;
    if union == 0 {
        0.0
    } else {
        inter as f32 / union as f32
    }
}

/// The box enclosing a mask's pixels (`[0; 4]` for an empty mask).
pub fn mask_box(mask: &[bool], width: usize) -> Box2 {
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for (i, _) in mask.iter().enumerate().filter(|(_, &v)| v) {
        let (x, y) = (i % width, i / width);
        x0 = x0.min(x);
        y0 = y0.min(y);
        x1 = x1.max(x + 1);
        y1 = y1.max(y + 1);
    }
    if x0 == usize::MAX {
        return [0.0; 4];
    }
    [x0 as f32, y0 as f32, x1 as f32, y1 as f32]
}

/// COCO's 101-point interpolated average precision of detections `(score, is_true_positive)`
/// against `truths` ground-truth instances.
pub fn average_precision(mut detections: Vec<(f32, bool)>, truths: usize) -> f64 {
    if truths == 0 {
        return 0.0;
    }
    detections.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut precision = Vec::with_capacity(detections.len());
    let mut recall = Vec::with_capacity(detections.len());
    let (mut tp, mut fp) = (0usize, 0usize);
    for (_, hit) in &detections {
        if *hit {
            tp += 1;
        } else {
            fp += 1;
        }
        precision.push(tp as f64 / (tp + fp) as f64);
        recall.push(tp as f64 / truths as f64);
    }
    for i in (0..precision.len().saturating_sub(1)).rev() {
        precision[i] = precision[i].max(precision[i + 1]);
    }
    let mut sum = 0.0;
    for k in 0..=100 {
        let r = k as f64 / 100.0;
        let at = recall.partition_point(|&v| v < r - 1e-12);
        if at < precision.len() {
            sum += precision[at];
        }
    }
    sum / 101.0
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// Greedy matching of one class's detections to its ground truth in one image: for each
/// detection (in the order given), whether it hit.
fn match_class(
    pred: &[&Instance],
    truth: &[&Instance],
    overlap: &dyn Fn(&Instance, &Instance) -> f32,
) -> Vec<bool> {
    let mut used = vec![false; truth.len()];
    pred.iter()
        .map(|p| {
            let best = (0..truth.len())
                .filter(|&t| !used[t])
                .map(|t| (t, overlap(p, truth[t])))
                .filter(|&(_, v)| v >= 0.5)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((t, _)) = best {
                used[t] = true;
                true
            } else {
                false
            }
        })
        .collect()
}

const KINDS: [ArticulationKind; 3] = [
    ArticulationKind::Drawer,
    ArticulationKind::LeftHinged,
    ArticulationKind::RightHinged,
];

/// Evaluates `images`.
pub fn evaluate(images: &[ImageResult]) -> DetectionMetrics {
    // AP inputs per class: (score, hit) for masks and boxes, and truth counts.
    let mut mask_hits: BTreeMap<usize, Vec<(f32, bool)>> = BTreeMap::new();
    let mut box_hits: BTreeMap<usize, Vec<(f32, bool)>> = BTreeMap::new();
    // Matched pairs per true class: (type right, keypoint error, orientation right).
    let mut pairs: BTreeMap<usize, Vec<(bool, f64, bool)>> = BTreeMap::new();
    let mut truths = [0usize; 3];
    let mut detections = [0usize; 3];
    let mut errors = Vec::with_capacity(images.len());
    let mut type_confusion: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    let mut orientation_confusion: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    let class_of = |k: ArticulationKind| KINDS.iter().position(|&c| c == k);
    for (index, image) in images.iter().enumerate() {
        let mut order: Vec<&Instance> = image.predicted.iter().collect();
        order.sort_by(|a, b| b.score.total_cmp(&a.score));
        for (c, &kind) in KINDS.iter().enumerate() {
            let pred: Vec<&Instance> = order.iter().copied().filter(|p| p.kind == kind).collect();
            let truth: Vec<&Instance> = image.truth.iter().filter(|t| t.kind == kind).collect();
            truths[c] += truth.len();
            detections[c] += pred.len();
            let width = image.width;
            let by_mask = match_class(&pred, &truth, &|a, b| mask_iou(a, b, width));
            let by_box = match_class(&pred, &truth, &|a, b| iou(&a.bbox, &b.bbox));
            for (i, p) in pred.iter().enumerate() {
                mask_hits.entry(c).or_default().push((p.score, by_mask[i]));
                box_hits.entry(c).or_default().push((p.score, by_box[i]));
            }
        }
        // Class-agnostic pairs by mask IoU, best-scoring detection first.
        let mut used = vec![false; image.truth.len()];
        let mut e = ImageErrors {
            image: index,
            missed: 0,
            false_positives: 0,
            wrong_type: 0,
            keypoint_off: 0,
            wrong_orientation: 0,
        };
        for p in &order {
            let best = (0..image.truth.len())
                .filter(|&t| !used[t])
                .map(|t| (t, mask_iou(p, &image.truth[t], image.width)))
                .filter(|&(_, v)| v >= 0.5)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            let Some((t, _)) = best else {
                e.false_positives += 1;
                continue;
            };
            used[t] = true;
            let truth = &image.truth[t];
            let right_type = p.kind == truth.kind;
            let dx = (p.keypoint[0] - truth.keypoint[0]) as f64;
            let dy = (p.keypoint[1] - truth.keypoint[1]) as f64;
            let error = (dx * dx + dy * dy).sqrt();
            let right_orientation = p.orientation == truth.orientation;
            *type_confusion
                .entry(ajar_core::coco::category_name(truth.kind).to_string())
                .or_default()
                .entry(ajar_core::coco::category_name(p.kind).to_string())
                .or_default() += 1;
            *orientation_confusion
                .entry(orientation_name(truth.orientation))
                .or_default()
                .entry(orientation_name(p.orientation))
                .or_default() += 1;
            e.wrong_type += usize::from(!right_type);
            e.keypoint_off += usize::from(error > 10.0);
            e.wrong_orientation += usize::from(!right_orientation);
            if let Some(c) = class_of(truth.kind) {
                pairs
                    .entry(c)
                    .or_default()
                    .push((right_type, error, right_orientation));
            }
        }
        e.missed = used.iter().filter(|u| !**u).count();
        errors.push(e);
    }
    let figures = |classes: &[usize]| -> Figures {
        let with_truth: Vec<usize> = classes.iter().copied().filter(|&c| truths[c] > 0).collect();
        let mean_ap = |hits: &BTreeMap<usize, Vec<(f32, bool)>>| {
            if with_truth.is_empty() {
                return 0.0;
            }
            with_truth
                .iter()
                .map(|c| average_precision(hits.get(c).cloned().unwrap_or_default(), truths[*c]))
                .sum::<f64>()
                / with_truth.len() as f64
        };
        let all: Vec<(bool, f64, bool)> = classes
            .iter()
            .flat_map(|c| pairs.get(c).cloned().unwrap_or_default())
            .collect();
        let n = all.len().max(1) as f64;
        Figures {
            truths: classes.iter().map(|&c| truths[c]).sum(),
            detections: classes.iter().map(|&c| detections[c]).sum(),
            matched: all.len(),
            mask_ap50: mean_ap(&mask_hits),
            box_ap50: mean_ap(&box_hits),
            type_accuracy: all.iter().filter(|p| p.0).count() as f64 / n,
            keypoint_median_px: median(all.iter().map(|p| p.1).collect()),
            orientation_accuracy: all.iter().filter(|p| p.2).count() as f64 / n,
        }
    };
    let per_class = KINDS
        .iter()
        .enumerate()
        .map(|(c, &k)| (ajar_core::coco::category_name(k).to_string(), figures(&[c])))
        .collect();
    DetectionMetrics {
        images: images.len(),
        overall: figures(&[0, 1, 2]),
        per_class,
        type_confusion,
        orientation_confusion,
        errors,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn instance(
        kind: ArticulationKind,
        b: [usize; 4],
        score: f32,
        width: usize,
        height: usize,
    ) -> Instance {
        let mut mask = vec![false; width * height];
        for y in b[1]..b[3] {
            for x in b[0]..b[2] {
                mask[y * width + x] = true;
            }
        }
        Instance {
            kind,
            bbox: b.map(|v| v as f32),
            mask,
            keypoint: [(b[0] + b[2]) as f32 / 2.0, (b[1] + b[3]) as f32 / 2.0],
            orientation: Some(HandleOrientation::Horizontal),
            score,
        }
    }

    #[test]
    fn average_precision_of_hand_computed_rankings() {
        // Perfect ranking: AP 1.
        assert!((average_precision(vec![(0.9, true), (0.8, true)], 2) - 1.0).abs() < 1e-12);
        // One hit then one miss, one of two truths found: precision 1 up to recall 0.5,
        // nothing beyond: 51 of 101 points.
        let ap = average_precision(vec![(0.9, true), (0.5, false)], 2);
        assert!((ap - 51.0 / 101.0).abs() < 1e-12, "{ap}");
        // Miss first, then hit: precision 0.5 at recall 1 everywhere.
        let ap = average_precision(vec![(0.9, false), (0.5, true)], 1);
        assert!((ap - 0.5).abs() < 1e-12, "{ap}");
        assert_eq!(average_precision(vec![], 3), 0.0);
    }

    #[test]
    fn evaluation_counts_types_keypoints_and_misses() {
        let (w, h) = (40, 30);
        let truth = vec![
            instance(ArticulationKind::Drawer, [0, 0, 10, 10], 1.0, w, h),
            instance(ArticulationKind::LeftHinged, [20, 0, 30, 20], 1.0, w, h),
        ];
        // The drawer found exactly; the door found with the wrong type and a shifted
        // keypoint; one false positive.
        let mut door = instance(ArticulationKind::RightHinged, [20, 0, 30, 19], 0.8, w, h);
        door.keypoint = [25.0 + 3.0, 10.0 + 4.0];
        let predicted = vec![
            instance(ArticulationKind::Drawer, [0, 0, 10, 10], 0.9, w, h),
            door,
            instance(ArticulationKind::Drawer, [30, 20, 40, 30], 0.3, w, h),
        ];
        let m = evaluate(&[ImageResult {
            width: w,
            height: h,
            truth,
            predicted,
        }]);
        assert_eq!(m.overall.matched, 2);
        assert!((m.overall.type_accuracy - 0.5).abs() < 1e-12);
        // Keypoint errors 0 and 5: median 2.5.
        assert!((m.overall.keypoint_median_px - 2.5).abs() < 1e-9);
        assert_eq!(m.errors[0].false_positives, 1);
        assert_eq!(m.errors[0].wrong_type, 1);
        assert_eq!(m.errors[0].missed, 0);
        assert_eq!(m.type_confusion["left_hinged"]["right_hinged"], 1);
        assert_eq!(m.orientation_confusion["horizontal"]["horizontal"], 2);
        // Drawer AP 1 (the false positive ranks below the hit); left-hinged AP 0 (no
        // left-hinged detection); right-hinged has no truth and is left out of the mean.
        assert!((m.per_class["drawer"].mask_ap50 - 1.0).abs() < 1e-12);
        assert_eq!(m.per_class["left_hinged"].mask_ap50, 0.0);
        assert!((m.overall.mask_ap50 - 0.5).abs() < 1e-12);
        assert_eq!(mask_box(&m_mask(w, h), w), [1.0, 2.0, 3.0, 4.0]);
    }

    fn m_mask(w: usize, h: usize) -> Vec<bool> {
        let mut mask = vec![false; w * h];
        mask[2 * w + 1] = true;
        mask[3 * w + 2] = true;
        mask
    }
}
