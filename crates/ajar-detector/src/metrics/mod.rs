//! How well a detector did on annotated images: COCO-style AP at IoU 0.5 on masks and boxes,
//! per class and class-agnostic; on the detections matched to ground truth, articulation-type
//! accuracy, handle keypoint error and handle-orientation accuracy, overall and per class; and
//! figures at the score the robot acts on ([`AcceptedFigures`]).
//!
//! Partly labelled truth (imported photographs, see [`crate::coco_import`]) is scored by what it
//! has:
//!
//! - Truth without a mask (boxes only) is matched by box IoU, also where mask IoU would be used
//!   (mask AP, the matched pairs, the accepted figures): "mask AP" on a box-only dataset is box
//!   AP of the predicted masks' instances against the labelled boxes, matched by the boxes.
//! - Truth of unknown type (`kind: None`, the `front` category) counts only toward class-agnostic
//!   figures: [`AgnosticFigures`] (AP, and the matched pairs' keypoint and orientation figures;
//!   the per-class and overall [`Figures`] leave it out), recall, precision and the target at
//!   the accepted score. In the per-class AP a detection that
//!   matches no truth of its class but overlaps a front of unknown type by IoU >= 0.5 is
//!   ignored (neither hit nor false), as COCO ignores detections on "ignore" regions.
//! - A truth keypoint of `None` (no handle labelled) leaves the pair out of the keypoint
//!   figures; a truth orientation of `None` (not labelled) leaves it out of the orientation
//!   figures. Hard negatives (`not_a_front`) are not truth: the caller leaves them out, and an
//!   image without any front is a negative image.
//!
//! AP50 per class: detections of that class in score order are matched greedily to unmatched
//! ground truth of that class with IoU >= 0.5; precision is made monotone and averaged at 101
//! recall points (COCO's interpolation). The overall figure is the mean over classes that have
//! ground truth; the class-agnostic one matches every detection against every front. The
//! matched-pair figures pair each ground truth with the best-scoring detection of any class
//! whose mask overlaps it by IoU >= 0.5 (each detection used once), so a wrong type counts
//! against type accuracy rather than vanishing from it.
//!
//! Masks are stored inside their tight box ([`BoxMask`]), so a dataset of large photographs
//! with many detections stays small in memory.
//!
//! Not for: running the detector, reading datasets, or AP over IoU thresholds other than 0.5.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use ajar_core::median;
use ajar_core::{ArticulationKind, HandleOrientation};

use crate::boxes::{iou, Box2};

mod accepted;
pub use accepted::{
    accepted, choose_accept_score, evaluate_accepted, front_outcomes, skill_target, target_is_ok,
    AcceptedClass, AcceptedFigures, FrontOutcome, ACCEPT_CANDIDATES, TARGET_HANDLE_FRACTION,
};
mod verdicts;
pub use verdicts::{detection_verdicts, verdict_counts, DetectionVerdict};

/// A binary mask kept inside its tight box (image pixel coordinates).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BoxMask {
    /// Left column of the box.
    pub x0: usize,
    /// Top row of the box.
    pub y0: usize,
    /// Box width (0 for an empty mask).
    pub width: usize,
    /// Box height (0 for an empty mask).
    pub height: usize,
    /// Row-major `width * height` bits inside the box.
    pub bits: Vec<bool>,
    /// Set pixels.
    pub area: usize,
}

impl BoxMask {
    /// Crops a row-major mask of an `image_width`-wide image to its set pixels.
    pub fn from_full(mask: &[bool], image_width: usize) -> BoxMask {
        let b = mask_box(mask, image_width);
        let (x0, y0) = (b[0] as usize, b[1] as usize);
        let (width, height) = (b[2] as usize - x0, b[3] as usize - y0);
        let mut bits = Vec::with_capacity(width * height);
        for y in y0..y0 + height {
            bits.extend_from_slice(&mask[y * image_width + x0..y * image_width + x0 + width]);
        }
        let area = bits.iter().filter(|&&m| m).count();
        BoxMask {
            x0,
            y0,
            width,
            height,
            bits,
            area,
        }
    }

    /// Whether image pixel (x, y) is set.
    pub fn get(&self, x: usize, y: usize) -> bool {
        x >= self.x0
            && y >= self.y0
            && x < self.x0 + self.width
            && y < self.y0 + self.height
            && self.bits[(y - self.y0) * self.width + (x - self.x0)]
    }

    /// The row-major mask of a `width` x `height` image (pixels outside it dropped).
    pub fn to_full(&self, width: usize, height: usize) -> Vec<bool> {
        let mut out = vec![false; width * height];
        for y in self.y0..(self.y0 + self.height).min(height) {
            for x in self.x0..(self.x0 + self.width).min(width) {
                out[y * width + x] = self.get(x, y);
            }
        }
        out
    }
}

/// Mask IoU of two cropped masks (0 when both are empty).
pub fn box_mask_iou(a: &BoxMask, b: &BoxMask) -> f32 {
    let (x0, y0) = (a.x0.max(b.x0), a.y0.max(b.y0));
    let x1 = (a.x0 + a.width).min(b.x0 + b.width);
    let y1 = (a.y0 + a.height).min(b.y0 + b.height);
    let mut inter = 0usize;
    for y in y0..y1 {
        for x in x0..x1 {
            inter += usize::from(a.get(x, y) && b.get(x, y));
        }
    }
    let union = a.area + b.area - inter;
    if union == 0 {
        0.0
    } else {
        inter as f32 / union as f32
    }
}

/// One instance, true or predicted, in image pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// Articulation type; `None` for a true front of unknown type.
    pub kind: Option<ArticulationKind>,
    /// Box `[x0, y0, x1, y1]`.
    pub bbox: Box2,
    /// The mask; `None` for truth labelled with a box only.
    pub mask: Option<BoxMask>,
    /// Handle keypoint; `None` for truth without a labelled handle.
    pub keypoint: Option<[f32; 2]>,
    /// Handle orientation (predicted `None`: the detector says there is no handle; true
    /// `None`: not labelled).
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
    /// Ground truth: fronts only (hard negatives are not truth).
    pub truth: Vec<Instance>,
    /// Detections, everything the detector returned (above its own score threshold).
    pub predicted: Vec<Instance>,
}

/// The overlap that decides a match: mask IoU where both have masks, else box IoU.
pub fn overlap(a: &Instance, b: &Instance) -> f32 {
    match (&a.mask, &b.mask) {
        (Some(ma), Some(mb)) => box_mask_iou(ma, mb),
        _ => iou(&a.bbox, &b.bbox),
    }
}

fn box_overlap(a: &Instance, b: &Instance) -> f32 {
    iou(&a.bbox, &b.bbox)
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
    /// Median handle keypoint error of matched pairs whose truth has a handle (px).
    pub keypoint_median_px: f64,
    /// Fraction of matched pairs with the right handle orientation, of those whose truth has
    /// one labelled.
    pub orientation_accuracy: f64,
}

/// Class-agnostic figures: every detection against every front, whatever their types.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AgnosticFigures {
    /// True fronts (known and unknown type).
    pub truths: usize,
    /// Of them, fronts of unknown type.
    pub unknown_type: usize,
    /// Detections.
    pub detections: usize,
    /// Fronts with a matched detection.
    pub matched: usize,
    /// Mask AP at IoU 0.5 (box IoU against box-only truth).
    pub mask_ap50: f64,
    /// Box AP at IoU 0.5.
    pub box_ap50: f64,
    /// Median handle keypoint error of matched pairs whose truth has a handle (px).
    pub keypoint_median_px: Option<f64>,
    /// Fraction of matched pairs with the right handle orientation, of those whose truth has
    /// one labelled.
    pub orientation_accuracy: Option<f64>,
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
    /// All classes of known type.
    #[serde(flatten)]
    pub overall: Figures,
    /// By class name (`drawer`, `left_hinged`, `right_hinged`).
    pub per_class: BTreeMap<String, Figures>,
    /// Every front, whatever its type.
    pub agnostic: AgnosticFigures,
    /// At the score the robot acts on.
    pub accepted: AcceptedFigures,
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

pub(crate) fn kind_name(kind: Option<ArticulationKind>) -> &'static str {
    match kind {
        Some(k) => ajar_core::category_name(k),
        None => ajar_core::FRONT_OF_UNKNOWN_TYPE_NAME,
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

pub(crate) fn ratio(a: usize, b: usize) -> Option<f64> {
    (b > 0).then(|| a as f64 / b as f64)
}

/// Greedy matching: each detection (in the order given) takes the unused truth it overlaps
/// most, if by at least 0.5. The matched truth index per detection.
pub(crate) fn greedy(
    pred: &[&Instance],
    truth: &[&Instance],
    overlap: &dyn Fn(&Instance, &Instance) -> f32,
) -> Vec<Option<usize>> {
    let mut used = vec![false; truth.len()];
    pred.iter()
        .map(|p| {
            let best = (0..truth.len())
                .filter(|&t| !used[t])
                .map(|t| (t, overlap(p, truth[t])))
                .filter(|&(_, v)| v >= 0.5)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            best.map(|(t, _)| {
                used[t] = true;
                t
            })
        })
        .collect()
}

/// One class's AP inputs in one image: `(score, hit)` per detection, leaving out detections
/// that match no truth of the class but lie on a front of unknown type.
fn class_hits(
    pred: &[&Instance],
    truth: &[&Instance],
    unknown: &[&Instance],
    overlap: &dyn Fn(&Instance, &Instance) -> f32,
) -> Vec<(f32, bool)> {
    greedy(pred, truth, overlap)
        .into_iter()
        .zip(pred)
        .filter_map(|(m, p)| match m {
            Some(_) => Some((p.score, true)),
            None if unknown.iter().any(|u| overlap(p, u) >= 0.5) => None,
            None => Some((p.score, false)),
        })
        .collect()
}

const KINDS: [ArticulationKind; 3] = [
    ArticulationKind::Drawer,
    ArticulationKind::LeftHinged,
    ArticulationKind::RightHinged,
];

/// A matched pair: whether the type is right (`None`: truth of unknown type), the keypoint
/// error (`None`: no labelled handle), whether the orientation is right (`None`: unlabelled).
type Pair = (Option<bool>, Option<f64>, Option<bool>);

/// AP inputs, `(score, hit)` per detection, by class (3 = class-agnostic).
type Hits = BTreeMap<usize, Vec<(f32, bool)>>;

/// Index of the class-agnostic entry in [`Tally`]'s per-class arrays and maps.
const AGNOSTIC: usize = 3;

/// What the evaluation gathers image by image before it computes any figure.
#[derive(Default)]
struct Tally {
    /// AP inputs by mask overlap (box overlap against box-only truth).
    mask_hits: Hits,
    /// AP inputs by box overlap.
    box_hits: Hits,
    /// Matched pairs per true class of known type.
    pairs: BTreeMap<usize, Vec<Pair>>,
    /// Ground truths per class (and class-agnostic).
    truths: [usize; 4],
    /// Detections per class (and class-agnostic).
    detections: [usize; 4],
    /// Fronts of unknown type.
    unknown_type: usize,
    /// Every matched pair, whatever the truth's type.
    agnostic_pairs: Vec<Pair>,
    /// Per-image error counts, in image order.
    errors: Vec<ImageErrors>,
    /// Matched pairs by true type, then detected type.
    type_confusion: BTreeMap<String, BTreeMap<String, usize>>,
    /// Matched pairs by true handle orientation, then detected.
    orientation_confusion: BTreeMap<String, BTreeMap<String, usize>>,
}

impl Tally {
    /// Adds one image: its AP inputs, then its matched pairs and error counts.
    fn add_image(&mut self, index: usize, image: &ImageResult) {
        let mut order: Vec<&Instance> = image.predicted.iter().collect();
        order.sort_by(|a, b| b.score.total_cmp(&a.score));
        self.add_ap_inputs(&order, image);
        let all: Vec<&Instance> = image.truth.iter().collect();
        let errors = self.add_pairs(index, &order, &all);
        self.errors.push(errors);
    }

    /// The AP inputs of one image, per class and class-agnostic; `order` is its detections, best
    /// score first.
    fn add_ap_inputs(&mut self, order: &[&Instance], image: &ImageResult) {
        let unknown: Vec<&Instance> = image.truth.iter().filter(|t| t.kind.is_none()).collect();
        self.unknown_type += unknown.len();
        for (c, &kind) in KINDS.iter().enumerate() {
            let pred: Vec<&Instance> = order
                .iter()
                .copied()
                .filter(|p| p.kind == Some(kind))
                .collect();
            let truth: Vec<&Instance> = image
                .truth
                .iter()
                .filter(|t| t.kind == Some(kind))
                .collect();
            self.truths[c] += truth.len();
            self.detections[c] += pred.len();
            self.mask_hits
                .entry(c)
                .or_default()
                .extend(class_hits(&pred, &truth, &unknown, &overlap));
            self.box_hits.entry(c).or_default().extend(class_hits(
                &pred,
                &truth,
                &unknown,
                &box_overlap,
            ));
        }
        // Class-agnostic: every detection against every front.
        let all: Vec<&Instance> = image.truth.iter().collect();
        self.truths[AGNOSTIC] += all.len();
        self.detections[AGNOSTIC] += order.len();
        self.mask_hits
            .entry(AGNOSTIC)
            .or_default()
            .extend(class_hits(order, &all, &[], &overlap));
        self.box_hits
            .entry(AGNOSTIC)
            .or_default()
            .extend(class_hits(order, &all, &[], &box_overlap));
    }

    /// The class-agnostic pairs of one image by mask IoU (box IoU for box-only truth), best
    /// score first, into the confusions and pair lists; returns the image's error counts.
    fn add_pairs(&mut self, index: usize, order: &[&Instance], all: &[&Instance]) -> ImageErrors {
        let class_of = |k: Option<ArticulationKind>| KINDS.iter().position(|&c| Some(c) == k);
        let matches = greedy(order, all, &overlap);
        let mut e = ImageErrors {
            image: index,
            missed: all.len() - matches.iter().flatten().count(),
            false_positives: 0,
            wrong_type: 0,
            keypoint_off: 0,
            wrong_orientation: 0,
        };
        for (p, m) in order.iter().zip(&matches) {
            let Some(t) = m else {
                e.false_positives += 1;
                continue;
            };
            let truth = all[*t];
            let right_type = truth.kind.map(|k| p.kind == Some(k));
            let error = match (p.keypoint, truth.keypoint) {
                (Some(a), Some(b)) => Some(f64::from(a[0] - b[0]).hypot(f64::from(a[1] - b[1]))),
                _ => None,
            };
            let right_orientation = truth.orientation.map(|o| p.orientation == Some(o));
            if truth.kind.is_some() {
                *self
                    .type_confusion
                    .entry(kind_name(truth.kind).to_string())
                    .or_default()
                    .entry(kind_name(p.kind).to_string())
                    .or_default() += 1;
            }
            if truth.orientation.is_some() {
                *self
                    .orientation_confusion
                    .entry(orientation_name(truth.orientation))
                    .or_default()
                    .entry(orientation_name(p.orientation))
                    .or_default() += 1;
            }
            e.wrong_type += usize::from(right_type == Some(false));
            e.keypoint_off += usize::from(error.is_some_and(|d| d > 10.0));
            e.wrong_orientation += usize::from(right_orientation == Some(false));
            self.agnostic_pairs
                .push((right_type, error, right_orientation));
            if let Some(c) = class_of(truth.kind) {
                self.pairs
                    .entry(c)
                    .or_default()
                    .push((right_type, error, right_orientation));
            }
        }
        e
    }

    /// AP of class `c` (or [`AGNOSTIC`]) from `hits`.
    fn ap(&self, hits: &Hits, c: usize) -> f64 {
        average_precision(hits.get(&c).cloned().unwrap_or_default(), self.truths[c])
    }

    /// The figures of `classes` together: AP averaged over those with ground truth, the pair
    /// figures over all their pairs.
    fn figures(&self, classes: &[usize]) -> Figures {
        let with_truth: Vec<usize> = classes
            .iter()
            .copied()
            .filter(|&c| self.truths[c] > 0)
            .collect();
        let mean_ap = |hits: &Hits| {
            if with_truth.is_empty() {
                return 0.0;
            }
            with_truth.iter().map(|&c| self.ap(hits, c)).sum::<f64>() / with_truth.len() as f64
        };
        let all: Vec<Pair> = classes
            .iter()
            .flat_map(|c| self.pairs.get(c).cloned().unwrap_or_default())
            .collect();
        let share = |values: Vec<bool>| {
            values.iter().filter(|&&v| v).count() as f64 / values.len().max(1) as f64
        };
        let keypoint_errors: Vec<f64> = all.iter().filter_map(|p| p.1).collect();
        Figures {
            truths: classes.iter().map(|&c| self.truths[c]).sum(),
            detections: classes.iter().map(|&c| self.detections[c]).sum(),
            matched: all.len(),
            mask_ap50: mean_ap(&self.mask_hits),
            box_ap50: mean_ap(&self.box_hits),
            type_accuracy: share(all.iter().filter_map(|p| p.0).collect()),
            keypoint_median_px: median(&keypoint_errors).unwrap_or(f64::NAN),
            orientation_accuracy: share(all.iter().filter_map(|p| p.2).collect()),
        }
    }

    /// The class-agnostic figures.
    fn agnostic(&self) -> AgnosticFigures {
        let keypoint_errors: Vec<f64> = self.agnostic_pairs.iter().filter_map(|p| p.1).collect();
        let right: Vec<bool> = self.agnostic_pairs.iter().filter_map(|p| p.2).collect();
        AgnosticFigures {
            truths: self.truths[AGNOSTIC],
            unknown_type: self.unknown_type,
            detections: self.detections[AGNOSTIC],
            matched: self.agnostic_pairs.len(),
            mask_ap50: self.ap(&self.mask_hits, AGNOSTIC),
            box_ap50: self.ap(&self.box_hits, AGNOSTIC),
            keypoint_median_px: median(&keypoint_errors),
            orientation_accuracy: ratio(right.iter().filter(|&&r| r).count(), right.len()),
        }
    }
}

/// Evaluates `images`; the [`AcceptedFigures`] at `accept_score`.
pub fn evaluate(images: &[ImageResult], accept_score: f32) -> DetectionMetrics {
    let mut tally = Tally::default();
    for (index, image) in images.iter().enumerate() {
        tally.add_image(index, image);
    }
    let per_class = KINDS
        .iter()
        .enumerate()
        .map(|(c, &k)| (ajar_core::category_name(k).to_string(), tally.figures(&[c])))
        .collect();
    DetectionMetrics {
        images: images.len(),
        overall: tally.figures(&[0, 1, 2]),
        per_class,
        agnostic: tally.agnostic(),
        accepted: evaluate_accepted(images, accept_score),
        type_confusion: tally.type_confusion,
        orientation_confusion: tally.orientation_confusion,
        errors: tally.errors,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn full_mask(b: [usize; 4], width: usize, height: usize) -> Vec<bool> {
        let mut mask = vec![false; width * height];
        for y in b[1]..b[3] {
            for x in b[0]..b[2] {
                mask[y * width + x] = true;
            }
        }
        mask
    }

    pub(crate) fn instance(
        kind: ArticulationKind,
        b: [usize; 4],
        score: f32,
        width: usize,
        height: usize,
    ) -> Instance {
        Instance {
            kind: Some(kind),
            bbox: b.map(|v| v as f32),
            mask: Some(BoxMask::from_full(&full_mask(b, width, height), width)),
            keypoint: Some([(b[0] + b[2]) as f32 / 2.0, (b[1] + b[3]) as f32 / 2.0]),
            orientation: Some(HandleOrientation::Horizontal),
            score,
        }
    }

    /// A front of unknown type labelled with a box only and no handle.
    fn m_mask(w: usize, h: usize) -> Vec<bool> {
        let mut mask = vec![false; w * h];
        mask[2 * w + 1] = true;
        mask[3 * w + 2] = true;
        mask
    }

    pub(crate) fn box_only_front(b: [usize; 4]) -> Instance {
        Instance {
            kind: None,
            bbox: b.map(|v| v as f32),
            mask: None,
            keypoint: None,
            orientation: None,
            score: 1.0,
        }
    }

    #[test]
    fn cropped_masks_round_trip_and_overlap() {
        let (w, h) = (12, 9);
        let a = full_mask([2, 1, 6, 5], w, h);
        let m = BoxMask::from_full(&a, w);
        assert_eq!((m.x0, m.y0, m.width, m.height, m.area), (2, 1, 4, 4, 16));
        assert_eq!(m.to_full(w, h), a);
        assert!(m.get(2, 1) && !m.get(6, 1) && !m.get(0, 0));
        let b = BoxMask::from_full(&full_mask([4, 1, 8, 5], w, h), w);
        // 8 shared of 24.
        assert!((box_mask_iou(&m, &b) - 8.0 / 24.0).abs() < 1e-6);
        let empty = BoxMask::from_full(&vec![false; w * h], w);
        assert_eq!(empty.area, 0);
        assert_eq!(box_mask_iou(&empty, &empty), 0.0);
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
        door.keypoint = Some([25.0 + 3.0, 10.0 + 4.0]);
        let predicted = vec![
            instance(ArticulationKind::Drawer, [0, 0, 10, 10], 0.9, w, h),
            door,
            instance(ArticulationKind::Drawer, [30, 20, 40, 30], 0.3, w, h),
        ];
        let m = evaluate(
            &[ImageResult {
                width: w,
                height: h,
                truth,
                predicted,
            }],
            0.7,
        );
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
        // Class-agnostic: two hits then the false positive: AP 1.
        assert!((m.agnostic.mask_ap50 - 1.0).abs() < 1e-12);
        assert_eq!((m.agnostic.truths, m.agnostic.matched), (2, 2));
        assert_eq!(mask_box(&m_mask(w, h), w), [1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn fronts_of_unknown_type_count_only_class_agnostically() {
        let (w, h) = (40, 30);
        let truth = vec![
            instance(ArticulationKind::Drawer, [0, 0, 10, 10], 1.0, w, h),
            box_only_front([20, 0, 30, 10]),
        ];
        // The better-scoring drawer lies on the front of unknown type (box IoU 0.9): ignored
        // by the drawer AP, a hit for the class-agnostic AP.
        let predicted = vec![
            instance(ArticulationKind::Drawer, [0, 0, 10, 10], 0.9, w, h),
            instance(ArticulationKind::Drawer, [20, 0, 30, 9], 0.95, w, h),
        ];
        let m = evaluate(
            &[ImageResult {
                width: w,
                height: h,
                truth,
                predicted,
            }],
            0.7,
        );
        assert!((m.per_class["drawer"].mask_ap50 - 1.0).abs() < 1e-12);
        assert_eq!(m.per_class["drawer"].truths, 1);
        assert!((m.agnostic.mask_ap50 - 1.0).abs() < 1e-12);
        assert_eq!((m.agnostic.truths, m.agnostic.unknown_type), (2, 1));
        // Only the drawer's pair has a labelled handle and orientation.
        assert_eq!(m.agnostic.keypoint_median_px, Some(0.0));
        assert_eq!(m.agnostic.orientation_accuracy, Some(1.0));
        assert_eq!((m.overall.matched, m.agnostic.matched), (1, 2));
        assert_eq!(m.errors[0].false_positives + m.errors[0].missed, 0);
        // The unknown front's pair has no type, keypoint or orientation to judge.
        assert_eq!(m.type_confusion["drawer"]["drawer"], 1);
        assert_eq!(m.type_confusion.len(), 1);
        assert_eq!(m.orientation_confusion["horizontal"]["horizontal"], 1);
        assert_eq!(m.overall.type_accuracy, 1.0);
    }
}
