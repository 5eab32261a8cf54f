//! Figures at the score the robot acts on: which detections it accepts ([`accepted`], the
//! detector's own rule), which of them the skill would take for its target ([`skill_target`]),
//! recall, precision, false detections per image without any front and `target_ok`
//! ([`evaluate_accepted`]), and the accept score that serves the robot best on held-out views
//! ([`choose_accept_score`]).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::{greedy, kind_name, overlap, ratio, ImageResult, Instance};

/// One class at the accepted score.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AcceptedClass {
    /// True fronts of this class (`front`: of unknown type).
    pub truths: usize,
    /// Of them, found by an accepted detection of any type (IoU >= 0.5).
    pub found: usize,
    /// `found / truths`.
    pub recall_iou50: Option<f64>,
    /// Found by an accepted detection of this type, over `truths` (not for `front`).
    pub typed_recall_iou50: Option<f64>,
    /// Accepted detections of this class.
    pub detections: usize,
    /// Of them, the share that found a front (of any type).
    pub precision_iou50: Option<f64>,
}

/// Figures at the score the robot acts on: the detections it accepts (the rule of
/// [`accepted`]) and the target the skill would choose among them ([`skill_target`]).
/// Ratios are `None` where their denominator is 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AcceptedFigures {
    /// The score floor (the detector's `accept_score`).
    pub accept_score: f32,
    /// Accepted detections.
    pub detections: usize,
    /// True fronts.
    pub truths: usize,
    /// Share of true fronts found by an accepted detection (IoU >= 0.5, class-agnostic, mask
    /// IoU where the truth has a mask, else box; one detection per front).
    pub recall_iou50: Option<f64>,
    /// Share of accepted detections that found a front.
    pub precision_iou50: Option<f64>,
    /// Images without any front.
    pub negative_images: usize,
    /// Accepted detections per negative image.
    pub false_per_negative_image: Option<f64>,
    /// Images with at least one front.
    pub target_images: usize,
    /// Of them, images where the skill would choose any target at all.
    pub targets_chosen: usize,
    /// Share of `target_images` whose chosen target is a real front (IoU >= 0.5 with its best
    /// front) with its handle keypoint within [`TARGET_HANDLE_FRACTION`] of the image width of
    /// that front's labelled handle (IoU alone where the front has none).
    pub target_ok: Option<f64>,
    /// By true class (`drawer`, `left_hinged`, `right_hinged`, `front`).
    pub per_class: BTreeMap<String, AcceptedClass>,
}

/// Accept scores [`choose_accept_score`] tries.
pub const ACCEPT_CANDIDATES: [f32; 8] = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95];

/// The accept score that serves the robot best on `images` (held-out views, never the set
/// the figures are reported on): the highest `target_ok`, then the fewest false detections per
/// negative image, then the higher score. Returns it with the figures at every candidate.
pub fn choose_accept_score(images: &[ImageResult]) -> (f32, Vec<AcceptedFigures>) {
    let sweep: Vec<AcceptedFigures> = ACCEPT_CANDIDATES
        .iter()
        .map(|&s| evaluate_accepted(images, s))
        .collect();
    let key = |f: &AcceptedFigures| {
        (
            f.target_ok.unwrap_or(0.0),
            -f.false_per_negative_image.unwrap_or(0.0),
            f64::from(f.accept_score),
        )
    };
    let best = sweep
        .iter()
        .max_by(|a, b| {
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
        .map_or(ACCEPT_CANDIDATES[0], |f| f.accept_score);
    (best, sweep)
}

/// How near (as a fraction of the image width) the chosen target's handle must be to the
/// labelled one for [`AcceptedFigures::target_ok`].
pub const TARGET_HANDLE_FRACTION: f64 = 0.05;

/// The detections the robot acts on, best first, by the rule of
/// `ajar_detector::detections::accept` (kept in step with it; perception cannot depend on the
/// detector): in score order, a detection is skipped when it scores under `accept_score`, says
/// "no handle" (orientation `None`) or has no keypoint, when its keypoint falls outside the
/// image, or when the keypoint's pixel lies in the mask of one already accepted.
pub fn accepted(
    predicted: &[Instance],
    width: usize,
    height: usize,
    accept_score: f32,
) -> Vec<&Instance> {
    if width == 0 || height == 0 {
        return Vec::new();
    }
    let mut order: Vec<&Instance> = predicted
        .iter()
        .filter(|p| p.score >= accept_score)
        .collect();
    order.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut out: Vec<&Instance> = Vec::new();
    for p in order {
        let (Some(_), Some([u, v])) = (p.orientation, p.keypoint) else {
            continue;
        };
        if !(u >= 0.0 && v >= 0.0 && u < width as f32 && v < height as f32) {
            continue;
        }
        let (x, y) = (
            (u.round() as usize).min(width - 1),
            (v.round() as usize).min(height - 1),
        );
        if out
            .iter()
            .any(|d| d.mask.as_ref().is_some_and(|m| m.get(x, y)))
        {
            continue;
        }
        out.push(p);
    }
    out
}

/// The target the skill would choose among accepted detections (best first), by its first
/// look's rule (`ajar_control::perceive`): of the detections whose keypoint lies inside
/// the image (`keypoint_inside`: within [0, w - 1] x [0, h - 1]), the one whose handle keypoint
/// is nearest the principal point, the earlier (better-scoring) one on a tie. Without
/// intrinsics the principal point is taken as the image centre ((w - 1) / 2, (h - 1) / 2). The
/// skill also skips detections that fail to lift to 3-D (too little depth on the front): with
/// 2-D photographs every detection counts as lifted.
pub fn skill_target<'a>(
    accepted: &[&'a Instance],
    width: usize,
    height: usize,
) -> Option<&'a Instance> {
    let (cx, cy) = ((width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0);
    let mut best: Option<(f64, &Instance)> = None;
    for &d in accepted {
        let Some([u, v]) = d.keypoint.map(|k| k.map(f64::from)) else {
            continue;
        };
        if !(u >= 0.0 && v >= 0.0 && u <= width as f64 - 1.0 && v <= height as f64 - 1.0) {
            continue;
        }
        let distance = (u - cx).hypot(v - cy);
        if best.is_none_or(|(s, _)| distance < s) {
            best = Some((distance, d));
        }
    }
    best.map(|(_, d)| d)
}

/// Whether a chosen target is right: a real front (IoU >= 0.5 with the front it overlaps
/// most) whose labelled handle, if any, lies within [`TARGET_HANDLE_FRACTION`] of the image
/// width of the target's handle keypoint.
pub fn target_is_ok(target: &Instance, truth: &[Instance], width: usize) -> bool {
    let best = truth
        .iter()
        .map(|t| (t, overlap(target, t)))
        .filter(|&(_, v)| v >= 0.5)
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let Some((front, _)) = best else {
        return false;
    };
    match (front.keypoint, target.keypoint) {
        (Some(t), Some(p)) => {
            let d = f64::from(t[0] - p[0]).hypot(f64::from(t[1] - p[1]));
            d <= TARGET_HANDLE_FRACTION * width as f64
        }
        (Some(_), None) => false,
        (None, _) => true,
    }
}

/// The detections of `image` accepted at `accept_score`, its true fronts, and for each accepted
/// detection the front it is matched to, one to one (greedy, best score first, IoU >= 0.5): how
/// the recall and [`front_outcomes`] both count a front found.
fn accepted_matches(
    image: &ImageResult,
    accept_score: f32,
) -> (Vec<&Instance>, Vec<&Instance>, Vec<Option<usize>>) {
    let acc = accepted(&image.predicted, image.width, image.height, accept_score);
    let truth: Vec<&Instance> = image.truth.iter().collect();
    let matches = greedy(&acc, &truth, &overlap);
    (acc, truth, matches)
}

/// The figures at `accept_score` (see [`AcceptedFigures`]).
pub fn evaluate_accepted(images: &[ImageResult], accept_score: f32) -> AcceptedFigures {
    // Per class name: truths, found, found by its own type, detections, detections that hit.
    let names = ["drawer", "left_hinged", "right_hinged", "front"];
    let mut per: BTreeMap<&str, [usize; 5]> = names.iter().map(|n| (*n, [0; 5])).collect();
    let (mut detections, mut truths, mut found) = (0, 0, 0);
    let (mut negative_images, mut negative_detections) = (0, 0);
    let (mut target_images, mut chosen, mut ok) = (0, 0, 0);
    for image in images {
        let (acc, truth, matches) = accepted_matches(image, accept_score);
        detections += acc.len();
        truths += truth.len();
        found += matches.iter().flatten().count();
        for t in &truth {
            per.entry(kind_name(t.kind)).or_default()[0] += 1;
        }
        for (p, m) in acc.iter().zip(&matches) {
            let detected = per.entry(kind_name(p.kind)).or_default();
            detected[3] += 1;
            detected[4] += usize::from(m.is_some());
            if let Some(t) = m {
                let t = truth[*t];
                let counts = per.entry(kind_name(t.kind)).or_default();
                counts[1] += 1;
                counts[2] += usize::from(t.kind.is_some() && t.kind == p.kind);
            }
        }
        if truth.is_empty() {
            negative_images += 1;
            negative_detections += acc.len();
        } else {
            target_images += 1;
            if let Some(target) = skill_target(&acc, image.width, image.height) {
                chosen += 1;
                ok += usize::from(target_is_ok(target, &image.truth, image.width));
            }
        }
    }
    let per_class = per
        .into_iter()
        .map(|(name, [t, f, typed, d, h])| {
            let unknown = name == ajar_core::FRONT_OF_UNKNOWN_TYPE_NAME;
            (
                name.to_string(),
                AcceptedClass {
                    truths: t,
                    found: f,
                    recall_iou50: ratio(f, t),
                    typed_recall_iou50: if unknown { None } else { ratio(typed, t) },
                    detections: d,
                    precision_iou50: ratio(h, d),
                },
            )
        })
        .collect();
    AcceptedFigures {
        accept_score,
        detections,
        truths,
        recall_iou50: ratio(found, truths),
        precision_iou50: ratio(found, detections),
        negative_images,
        false_per_negative_image: ratio(negative_detections, negative_images),
        target_images,
        targets_chosen: chosen,
        target_ok: ratio(ok, target_images),
        per_class,
    }
}

/// What became of one true front (a row of `fronts.jsonl`, for error analysis in numbers: by
/// size, shape or handle place, which fronts are missed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontOutcome {
    /// True class (`front`: of unknown type).
    pub kind: String,
    /// Box `[x0, y0, x1, y1]` as shares of the image's width and height.
    pub bbox: [f32; 4],
    /// Width over height of the box, in pixels.
    pub aspect: f32,
    /// The labelled handle within the box (0 left or top, 1 right or bottom), where labelled.
    pub handle_in_box: Option<[f32; 2]>,
    /// The best overlap (mask IoU where both have masks, else box IoU) of any detection at any
    /// score.
    pub best_overlap: f32,
    /// Score of the detection of `best_overlap` (0 without any detection).
    pub best_score: f32,
    /// Found by an accepted detection, matched one to one as the recall counts it.
    pub found_accepted: bool,
    /// ... and that detection has the front's type (false for a front of unknown type).
    pub typed_accepted: bool,
}

/// What became of each true front of `image` at `accept_score` (see [`FrontOutcome`]).
pub fn front_outcomes(image: &ImageResult, accept_score: f32) -> Vec<FrontOutcome> {
    let (acc, truth, matches) = accepted_matches(image, accept_score);
    let mut matched_by: Vec<Option<&Instance>> = vec![None; truth.len()];
    for (p, m) in acc.iter().zip(&matches) {
        if let Some(t) = m {
            matched_by[*t] = Some(p);
        }
    }
    let (w, h) = (image.width.max(1) as f32, image.height.max(1) as f32);
    truth
        .iter()
        .zip(&matched_by)
        .map(|(t, by)| {
            let [x0, y0, x1, y1] = t.bbox;
            let (bw, bh) = ((x1 - x0).max(1e-6), (y1 - y0).max(1e-6));
            let (best_overlap, best_score) = image
                .predicted
                .iter()
                .map(|p| (overlap(p, t), p.score))
                .max_by(|a, b| a.0.total_cmp(&b.0))
                .unwrap_or((0.0, 0.0));
            FrontOutcome {
                kind: kind_name(t.kind).to_string(),
                bbox: [x0 / w, y0 / h, x1 / w, y1 / h],
                aspect: bw / bh,
                handle_in_box: t.keypoint.map(|[u, v]| [(u - x0) / bw, (v - y0) / bh]),
                best_overlap,
                best_score,
                found_accepted: by.is_some(),
                typed_accepted: by.is_some_and(|p| t.kind.is_some() && p.kind == t.kind),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::tests::{box_only_front, instance};
    use super::*;
    use ajar_core::ArticulationKind;

    #[test]
    fn acceptance_follows_the_robots_rule() {
        let (w, h) = (10, 4);
        let mut a = instance(ArticulationKind::LeftHinged, [0, 0, 5, 4], 0.9, w, h);
        a.keypoint = Some([2.0, 1.0]);
        // Its keypoint lies inside the first one's mask.
        let mut b = instance(ArticulationKind::LeftHinged, [3, 0, 8, 4], 0.8, w, h);
        b.keypoint = Some([4.0, 2.0]);
        // Keypoint outside the image.
        let mut c = instance(ArticulationKind::LeftHinged, [6, 0, 10, 4], 0.75, w, h);
        c.keypoint = Some([12.0, 1.0]);
        // No handle.
        let mut d = instance(ArticulationKind::LeftHinged, [6, 0, 10, 4], 0.75, w, h);
        d.orientation = None;
        // Too unsure.
        let mut e = instance(ArticulationKind::LeftHinged, [5, 0, 6, 4], 0.3, w, h);
        e.keypoint = Some([5.0, 1.0]);
        let mut f = instance(ArticulationKind::LeftHinged, [6, 0, 10, 4], 0.6, w, h);
        f.keypoint = Some([8.0, 3.0]);
        let all = vec![e, f, a, b, c, d];
        let got = accepted(&all, w, h, 0.5);
        assert_eq!(got.len(), 2);
        assert_eq!(got[0].score, 0.9);
        assert_eq!(got[1].keypoint, Some([8.0, 3.0]));
        assert_eq!(accepted(&all, w, h, 0.2).len(), 3);
    }

    #[test]
    fn the_skill_takes_the_handle_nearest_the_centre() {
        let (w, h) = (101, 51);
        let mut near = instance(ArticulationKind::Drawer, [40, 20, 60, 30], 0.7, w, h);
        near.keypoint = Some([52.0, 25.0]);
        let mut far = instance(ArticulationKind::Drawer, [0, 0, 20, 20], 0.9, w, h);
        far.keypoint = Some([10.0, 10.0]);
        // On the border: u = w - 0.5 is accepted by the detector but not inside for the skill.
        let mut edge = instance(ArticulationKind::Drawer, [90, 20, 101, 30], 0.95, w, h);
        edge.keypoint = Some([100.5, 25.0]);
        // As near as `near` (mirror image) but scoring less: the tie goes to the better score.
        let mut twin = near.clone();
        twin.keypoint = Some([48.0, 25.0]);
        twin.score = 0.6;
        let acc = vec![&edge, &far, &near, &twin];
        assert_eq!(skill_target(&acc, w, h).map(|t| t.score), Some(0.7));
        assert!(skill_target(&[&edge], w, h).is_none());
        assert!(skill_target(&[], w, h).is_none());
    }

    #[test]
    fn accepted_figures_of_a_hand_made_set() {
        let (w, h) = (100, 100);
        // Image A: a drawer with mask and handle, a box-only front of unknown type.
        let a = ImageResult {
            width: w,
            height: h,
            truth: vec![
                instance(ArticulationKind::Drawer, [0, 0, 20, 20], 1.0, w, h),
                box_only_front([60, 60, 90, 90]),
            ],
            predicted: {
                let drawer = instance(ArticulationKind::Drawer, [0, 0, 20, 20], 0.9, w, h);
                // Box IoU 28/30 with the box-only front; its handle is nearer the centre.
                let mut door = instance(ArticulationKind::RightHinged, [60, 60, 90, 88], 0.8, w, h);
                door.keypoint = Some([75.0, 74.0]);
                let unsure = instance(ArticulationKind::Drawer, [30, 0, 50, 20], 0.5, w, h);
                let mut no_handle = instance(ArticulationKind::Drawer, [0, 30, 20, 50], 0.95, w, h);
                no_handle.orientation = None;
                vec![drawer, door, unsure, no_handle]
            },
        };
        // Image B: no front; one false detection accepted, one below the score.
        let b = ImageResult {
            width: w,
            height: h,
            truth: vec![],
            predicted: vec![
                instance(ArticulationKind::LeftHinged, [10, 10, 40, 90], 0.75, w, h),
                instance(ArticulationKind::Drawer, [50, 10, 80, 30], 0.3, w, h),
            ],
        };
        // Image C: the door found, but its handle 13 px (over 5% of 100 px) off.
        let c = ImageResult {
            width: w,
            height: h,
            truth: {
                let mut door = instance(ArticulationKind::LeftHinged, [40, 40, 60, 60], 1.0, w, h);
                door.keypoint = Some([45.0, 50.0]);
                vec![door]
            },
            predicted: {
                let mut door = instance(ArticulationKind::LeftHinged, [40, 40, 60, 60], 0.9, w, h);
                door.keypoint = Some([58.0, 50.0]);
                vec![door]
            },
        };
        let f = evaluate_accepted(&[a, b, c], 0.7);
        assert_eq!((f.detections, f.truths), (4, 3));
        assert_eq!(f.recall_iou50, Some(1.0));
        assert_eq!(f.precision_iou50, Some(0.75));
        assert_eq!(f.negative_images, 1);
        assert_eq!(f.false_per_negative_image, Some(1.0));
        // A: the skill takes the door on the unknown front (no labelled handle: IoU decides),
        // right; C: the right front with the handle too far off, wrong.
        assert_eq!((f.target_images, f.targets_chosen), (2, 2));
        assert_eq!(f.target_ok, Some(0.5));
        let drawer = &f.per_class["drawer"];
        assert_eq!((drawer.truths, drawer.found, drawer.detections), (1, 1, 1));
        assert_eq!(drawer.typed_recall_iou50, Some(1.0));
        let front = &f.per_class["front"];
        assert_eq!((front.truths, front.found), (1, 1));
        assert_eq!(
            (front.typed_recall_iou50, front.precision_iou50),
            (None, None)
        );
        let right = &f.per_class["right_hinged"];
        assert_eq!((right.truths, right.detections), (0, 1));
        assert_eq!(
            (right.recall_iou50, right.precision_iou50),
            (None, Some(1.0))
        );
        // Left-hinged: one found (C), one false (B).
        assert_eq!(f.per_class["left_hinged"].precision_iou50, Some(0.5));
        // Nothing to judge: ratios are absent, not zero.
        let empty = evaluate_accepted(&[], 0.7);
        assert_eq!((empty.recall_iou50, empty.target_ok), (None, None));
        let json = serde_json::to_value(&empty).unwrap();
        assert!(json["target_ok"].is_null());
    }

    #[test]
    fn each_front_says_whether_it_was_found_typed_or_only_seen_below_the_score() {
        let (w, h) = (100, 50);
        let drawer = instance(ArticulationKind::Drawer, [0, 0, 20, 10], 1.0, w, h);
        let door = instance(ArticulationKind::LeftHinged, [50, 0, 70, 50], 1.0, w, h);
        let missed = box_only_front([80, 40, 90, 50]);
        let image = ImageResult {
            width: w,
            height: h,
            truth: vec![drawer, door, missed],
            predicted: vec![
                // The drawer, found but taken for a right door.
                instance(ArticulationKind::RightHinged, [0, 0, 20, 10], 0.9, w, h),
                // The door, seen only under the accept score.
                instance(ArticulationKind::LeftHinged, [50, 0, 70, 40], 0.5, w, h),
            ],
        };
        let rows = front_outcomes(&image, 0.7);
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[0].kind, "drawer");
        assert!(rows[0].found_accepted && !rows[0].typed_accepted);
        assert_eq!(rows[0].bbox, [0.0, 0.0, 0.2, 0.2]);
        assert_eq!(rows[0].aspect, 2.0);
        assert_eq!(rows[0].handle_in_box, Some([0.5, 0.5]));
        assert!(!rows[1].found_accepted && !rows[1].typed_accepted);
        assert!((rows[1].best_overlap - 0.8).abs() < 1e-6 && rows[1].best_score == 0.5);
        assert_eq!(
            (rows[2].kind.as_str(), rows[2].best_overlap),
            ("front", 0.0)
        );
        assert_eq!(rows[2].handle_in_box, None);
        // At a lower score the door is found with its type, as the recall counts it.
        let low = front_outcomes(&image, 0.4);
        assert!(low[1].found_accepted && low[1].typed_accepted);
        let found = low.iter().filter(|r| r.found_accepted).count();
        assert_eq!(
            evaluate_accepted(&[image], 0.4).recall_iou50,
            Some(found as f64 / 3.0)
        );
    }

    #[test]
    fn the_accept_score_is_chosen_for_the_target_then_the_negatives() {
        let (w, h) = (100, 100);
        // A front found at 0.65; on a negative image a false detection at 0.75.
        let with_front = ImageResult {
            width: w,
            height: h,
            truth: vec![instance(
                ArticulationKind::Drawer,
                [40, 40, 60, 60],
                1.0,
                w,
                h,
            )],
            predicted: vec![instance(
                ArticulationKind::Drawer,
                [40, 40, 60, 60],
                0.65,
                w,
                h,
            )],
        };
        let negative = ImageResult {
            width: w,
            height: h,
            truth: vec![],
            predicted: vec![instance(
                ArticulationKind::Drawer,
                [10, 10, 30, 30],
                0.75,
                w,
                h,
            )],
        };
        let (best, sweep) = choose_accept_score(&[with_front, negative]);
        assert_eq!(sweep.len(), ACCEPT_CANDIDATES.len());
        // 0.3-0.6 all find the target; of them none avoids the 0.75 false detection, so the
        // highest, 0.6, wins the tie.
        assert_eq!(best, 0.6);
        let at = |s: f32| sweep.iter().find(|f| f.accept_score == s).unwrap();
        assert_eq!(at(0.6).target_ok, Some(1.0));
        assert_eq!(at(0.7).target_ok, Some(0.0));
        assert_eq!(at(0.8).false_per_negative_image, Some(0.0));
    }
}
