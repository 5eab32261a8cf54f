//! What each detection was, as the per-class AP counts it: a hit, or which kind of false
//! positive (after Hoiem et al., "Diagnosing error in object detectors", 2012, as COCO's
//! analysis tool splits them):
//!
//! - `hit`: matched one to one to a true front of its own type (mask IoU >= 0.5, greedy, best
//!   score first, exactly as [`super::average_precision`]'s inputs are made);
//! - `on_unknown_front`: on a front of unknown type, which the per-class AP ignores;
//! - `duplicate`: on a front of its own type that a better-scored detection already took;
//! - `wrong_type`: on a front of another type (IoU >= 0.5);
//! - `localisation`: overlapping a front by IoU 0.1-0.5 (a part of a front, a box over two);
//! - `background`: overlapping no front by 0.1.
//!
//! Counting by score says what lowers a class's AP: false positives that score above the class's
//! hits push its precision down. Not here: the AP itself (the parent module).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{greedy, kind_name, overlap, ImageResult, Instance, KINDS};

/// Overlap under which a false positive is background rather than a poor localisation.
const BACKGROUND_OVERLAP: f32 = 0.1;

/// What one detection was (a row of `detections.jsonl`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DetectionVerdict {
    /// Detected class.
    pub kind: String,
    /// Class score.
    pub score: f32,
    /// Box `[x0, y0, x1, y1]` as shares of the image's width and height.
    pub bbox: [f32; 4],
    /// `hit`, `on_unknown_front`, `duplicate`, `wrong_type`, `localisation` or `background`.
    pub verdict: String,
    /// The best overlap with any true front (mask IoU where both have masks, else box IoU).
    pub best_overlap: f32,
    /// That front's class (`none` when it overlaps no front at all).
    pub best_overlap_kind: String,
    /// True fronts whose box lies at least 80% inside this detection's box: two or more for a
    /// box drawn over a pair of doors or a stack of drawers.
    pub fronts_inside: usize,
}

/// The verdict on every detection of `image`, best score first.
pub fn detection_verdicts(image: &ImageResult) -> Vec<DetectionVerdict> {
    let mut order: Vec<&Instance> = image.predicted.iter().collect();
    order.sort_by(|a, b| b.score.total_cmp(&a.score));
    let truth: Vec<&Instance> = image.truth.iter().collect();
    // Per-class greedy matching, as the AP makes it.
    let mut hit = vec![false; order.len()];
    for kind in KINDS {
        let of_kind: Vec<usize> = (0..order.len())
            .filter(|&i| order[i].kind == Some(kind))
            .collect();
        let pred: Vec<&Instance> = of_kind.iter().map(|&i| order[i]).collect();
        let truth_of_kind: Vec<&Instance> = truth
            .iter()
            .copied()
            .filter(|t| t.kind == Some(kind))
            .collect();
        for (i, m) in of_kind.iter().zip(greedy(&pred, &truth_of_kind, &overlap)) {
            hit[*i] = m.is_some();
        }
    }
    let (w, h) = (image.width.max(1) as f32, image.height.max(1) as f32);
    order
        .iter()
        .zip(&hit)
        .map(|(p, &is_hit)| {
            let overlaps: Vec<(f32, &Instance)> =
                truth.iter().map(|t| (overlap(p, t), *t)).collect();
            let best = overlaps
                .iter()
                .filter(|(v, _)| *v > 0.0)
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(v, t)| (*v, kind_name(t.kind)));
            let on =
                |f: &dyn Fn(&Instance) -> bool| overlaps.iter().any(|(v, t)| *v >= 0.5 && f(t));
            let verdict = if is_hit {
                "hit"
            } else if on(&|t| t.kind.is_none()) {
                "on_unknown_front"
            } else if on(&|t| t.kind == p.kind) {
                "duplicate"
            } else if on(&|t| t.kind != p.kind) {
                "wrong_type"
            } else if best.is_some_and(|(v, _)| v >= BACKGROUND_OVERLAP) {
                "localisation"
            } else {
                "background"
            };
            let [x0, y0, x1, y1] = p.bbox;
            DetectionVerdict {
                kind: kind_name(p.kind).to_string(),
                score: p.score,
                bbox: [x0 / w, y0 / h, x1 / w, y1 / h],
                verdict: verdict.to_string(),
                best_overlap: best.map_or(0.0, |b| b.0),
                best_overlap_kind: best.map_or("none", |b| b.1).to_string(),
                fronts_inside: truth
                    .iter()
                    .filter(|t| inside_share(&t.bbox, &p.bbox) >= 0.8)
                    .count(),
            }
        })
        .collect()
}

/// The share of box `a`'s area that lies inside box `b`.
fn inside_share(a: &[f32; 4], b: &[f32; 4]) -> f32 {
    let iw = (a[2].min(b[2]) - a[0].max(b[0])).max(0.0);
    let ih = (a[3].min(b[3]) - a[1].max(b[1])).max(0.0);
    let area = (a[2] - a[0]).max(0.0) * (a[3] - a[1]).max(0.0);
    if area > 0.0 {
        iw * ih / area
    } else {
        0.0
    }
}

/// Detections by class, then verdict, over `images`; only those scoring at least `min_score`.
pub fn verdict_counts(
    images: &[ImageResult],
    min_score: f32,
) -> BTreeMap<String, BTreeMap<String, usize>> {
    let mut counts: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
    for v in images.iter().flat_map(detection_verdicts) {
        if v.score >= min_score {
            *counts
                .entry(v.kind)
                .or_default()
                .entry(v.verdict)
                .or_default() += 1;
        }
    }
    counts
}

#[cfg(test)]
mod tests {
    use super::super::tests::{box_only_front, instance};
    use super::*;
    use ajar_core::ArticulationKind::{Drawer, LeftHinged, RightHinged};

    #[test]
    fn each_false_positive_is_named_by_what_it_overlaps() {
        let (w, h) = (100, 60);
        let door = instance(LeftHinged, [10, 10, 30, 50], 1.0, w, h);
        let drawer = instance(Drawer, [40, 10, 70, 20], 1.0, w, h);
        let unknown = box_only_front([75, 30, 95, 55]);
        let image = ImageResult {
            width: w,
            height: h,
            truth: vec![door.clone(), drawer, unknown],
            predicted: vec![
                instance(LeftHinged, [10, 10, 30, 50], 0.9, w, h), // hit
                instance(LeftHinged, [10, 12, 30, 50], 0.8, w, h), // duplicate
                instance(RightHinged, [11, 10, 30, 50], 0.7, w, h), // wrong type
                instance(Drawer, [40, 10, 52, 20], 0.6, w, h),     // part of the drawer
                instance(Drawer, [0, 52, 8, 60], 0.5, w, h),       // background
                instance(RightHinged, [75, 30, 95, 55], 0.4, w, h), // on the unknown front
                instance(LeftHinged, [8, 8, 72, 52], 0.3, w, h),   // over door and drawer
            ],
        };
        let verdicts = detection_verdicts(&image);
        let names: Vec<&str> = verdicts.iter().map(|v| v.verdict.as_str()).collect();
        assert_eq!(
            names,
            [
                "hit",
                "duplicate",
                "wrong_type",
                "localisation",
                "background",
                "on_unknown_front",
                "localisation"
            ]
        );
        assert_eq!(verdicts[0].best_overlap, 1.0);
        assert_eq!(verdicts[2].best_overlap_kind, "left_hinged");
        assert_eq!(
            (
                verdicts[4].best_overlap,
                verdicts[4].best_overlap_kind.as_str()
            ),
            (0.0, "none")
        );
        assert_eq!(verdicts[6].fronts_inside, 2);
        assert_eq!(verdicts[0].fronts_inside, 1);
        assert!((verdicts[0].bbox[2] - 0.3).abs() < 1e-6);
        let counts = verdict_counts(std::slice::from_ref(&image), 0.55);
        assert_eq!(counts["left_hinged"]["hit"], 1);
        assert_eq!(counts["left_hinged"]["duplicate"], 1);
        assert_eq!(counts["right_hinged"]["wrong_type"], 1);
        assert_eq!(counts["drawer"]["localisation"], 1);
        assert!(!counts["drawer"].contains_key("background"));
        let empty = ImageResult {
            width: w,
            height: h,
            truth: vec![],
            predicted: vec![instance(Drawer, [0, 0, 10, 10], 0.9, w, h)],
        };
        let v = detection_verdicts(&empty);
        assert_eq!(
            (v[0].verdict.as_str(), v[0].best_overlap_kind.as_str()),
            ("background", "none")
        );
    }
}
