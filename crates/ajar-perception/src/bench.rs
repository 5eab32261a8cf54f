//! The lifting benchmark (`ajar bench lift`): on views whose truth is known, how far lifting
//! lands from it (handle position, normal, hinge axis and radius; median and 90th percentile)
//! for ajar's lifting ([`lift_plane_quad`]) and the paper's recipe ([`lift_paper_recipe`]) side by side, per
//! front type and with the mask eroded or dilated by 5 px; and how long lifting every
//! detection of a frame takes.
//!
//! Not here: where the views come from. The simulator renders them (`ajar-eval`'s lifting
//! views); perception never imports it.

use std::collections::BTreeMap;
use std::time::Instant;

use nalgebra::{Point3, Vector3};
use serde::Serialize;

use ajar_core::{median, quantile};
use ajar_core::{Articulation, CameraIntrinsics};

use crate::detection::Detection;
use crate::lift::{lift_paper_recipe, lift_plane_quad, LiftSettings};

/// The truth of a view's target front, in the camera optical frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthInCamera {
    /// Handle grasp point (m).
    pub handle: [f64; 3],
    /// Outward normal of the front.
    pub normal: [f64; 3],
    /// Hinge axis direction, `None` for drawers.
    pub axis_direction: Option<[f64; 3]>,
    /// Handle-to-axis distance (m), `None` for drawers.
    pub radius: Option<f64>,
}

/// One view to measure on.
pub struct BenchView<'a> {
    /// Depth image (mm, raw orientation).
    pub depth_mm: &'a [u16],
    /// Image width (px).
    pub width: usize,
    /// Image height (px).
    pub height: usize,
    /// The camera's intrinsics.
    pub intrinsics: &'a CameraIntrinsics,
    /// Every detection of the frame whose keypoint lies inside it (for the speed figures).
    pub detections: &'a [Detection],
    /// The target front's detection (for the accuracy figures).
    pub target: &'a Detection,
    /// The target front's truth.
    pub truth: TruthInCamera,
    /// How to lift (the true "up", the seed).
    pub settings: &'a LiftSettings,
}

/// Errors of one method against the truth, one entry per lifted view.
#[derive(Default, Clone)]
struct Errors {
    handle: Vec<f64>,
    normal: Vec<f64>,
    axis: Vec<f64>,
    radius: Vec<f64>,
}

impl Errors {
    fn add(&mut self, lifted: &Articulation, truth: &TruthInCamera) {
        let gt_handle = Point3::from(truth.handle);
        self.handle
            .push((lifted.handle_position - gt_handle).norm());
        let gt_n = Vector3::from(truth.normal).normalize();
        self.normal.push(
            lifted
                .surface_normal
                .dot(&gt_n)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees(),
        );
        if let (Some(axis), Some(gt)) = (lifted.hinge_axis, truth.axis_direction) {
            let d = Vector3::from(gt).normalize();
            self.axis
                .push(axis.direction.dot(&d).abs().min(1.0).acos().to_degrees());
        }
        if let (Some(r), Some(gt)) = (lifted.radius, truth.radius) {
            self.radius.push((r - gt).abs());
        }
    }
}

/// Median and 90th percentile (NaN for no values), by [`ajar_core::stats`].
#[derive(Serialize, Clone, Copy)]
struct Stat {
    median: f64,
    p90: f64,
}

fn stat(v: &[f64]) -> Stat {
    Stat {
        median: median(v).unwrap_or(f64::NAN),
        p90: quantile(v, 0.9).unwrap_or(f64::NAN),
    }
}

#[derive(Serialize)]
struct MethodStats {
    handle_err_m: Stat,
    normal_err_deg: Stat,
    axis_err_deg: Stat,
    radius_err_m: Stat,
    failures: usize,
}

fn method_stats(e: &Errors, failures: usize) -> MethodStats {
    MethodStats {
        handle_err_m: stat(&e.handle),
        normal_err_deg: stat(&e.normal),
        axis_err_deg: stat(&e.axis),
        radius_err_m: stat(&e.radius),
        failures,
    }
}

/// The mask grown (`pixels` > 0) or shrunk (< 0) by a disc of that radius.
fn erode_or_dilate(mask: &[bool], w: usize, h: usize, pixels: i64) -> Vec<bool> {
    if pixels == 0 {
        return mask.to_vec();
    }
    let grow = pixels > 0;
    let r = pixels.abs();
    let mut out = mask.to_vec();
    for v in 0..h as i64 {
        for u in 0..w as i64 {
            let mut any = false;
            let mut all = true;
            for dv in -r..=r {
                for du in -r..=r {
                    if du * du + dv * dv > r * r {
                        continue;
                    }
                    let (x, y) = (u + du, v + dv);
                    let inside = x >= 0
                        && y >= 0
                        && x < w as i64
                        && y < h as i64
                        && mask[y as usize * w + x as usize];
                    any |= inside;
                    all &= inside;
                }
            }
            out[v as usize * w + u as usize] = if grow { any } else { all };
        }
    }
    out
}

/// The mask changes measured: eroded and dilated by 5 px.
const MASK_CHANGES_PX: [i64; 2] = [-5, 5];

/// The benchmark's figures so far, view by view.
#[derive(Default)]
pub struct LiftBench {
    views: usize,
    ours: Errors,
    authors: Errors,
    /// Per front type: (ours, the authors').
    by_kind: BTreeMap<String, (Errors, Errors)>,
    /// Ours with the mask eroded (-5) or dilated (5).
    mask_changed: BTreeMap<i64, Errors>,
    ours_failures: usize,
    authors_failures: usize,
    lift_ms: Vec<f64>,
    frame_ms: Vec<f64>,
    detections_per_frame: Vec<f64>,
}

impl LiftBench {
    /// Views measured.
    pub fn views(&self) -> usize {
        self.views
    }

    /// Measures one view: speed over all its detections, accuracy of both methods on its
    /// target, and ours with the target's mask eroded and dilated.
    pub fn measure(&mut self, view: &BenchView) {
        self.views += 1;
        self.time_frame(view);
        self.measure_target(view);
        self.measure_mask_changes(view);
    }

    /// Speed: every detection of the frame, ours, as `ajar perceive` would.
    fn time_frame(&mut self, view: &BenchView) {
        let frame_start = Instant::now();
        for d in view.detections {
            let _ = lift_plane_quad(&[view.depth_mm], view.intrinsics, d, view.settings);
        }
        self.frame_ms
            .push(frame_start.elapsed().as_secs_f64() * 1e3);
        self.detections_per_frame.push(view.detections.len() as f64);
    }

    /// Accuracy of both methods on the target, overall and for its type.
    fn measure_target(&mut self, view: &BenchView) {
        let kind = format!("{:?}", view.target.kind).to_lowercase();
        let entry = self.by_kind.entry(kind).or_default();
        let start = Instant::now();
        match lift_plane_quad(
            &[view.depth_mm],
            view.intrinsics,
            view.target,
            view.settings,
        ) {
            Ok(l) => {
                self.ours.add(&l.articulation, &view.truth);
                entry.0.add(&l.articulation, &view.truth);
            }
            Err(_) => self.ours_failures += 1,
        }
        self.lift_ms.push(start.elapsed().as_secs_f64() * 1e3);
        match lift_paper_recipe(
            &[view.depth_mm],
            view.intrinsics,
            view.target,
            view.settings,
        ) {
            Ok(l) => {
                self.authors.add(&l.articulation, &view.truth);
                entry.1.add(&l.articulation, &view.truth);
            }
            Err(_) => self.authors_failures += 1,
        }
    }

    /// Ours with the target's mask eroded and dilated.
    fn measure_mask_changes(&mut self, view: &BenchView) {
        for pixels in MASK_CHANGES_PX {
            let varied = Detection {
                mask: erode_or_dilate(&view.target.mask, view.width, view.height, pixels),
                ..view.target.clone()
            };
            if let Ok(l) =
                lift_plane_quad(&[view.depth_mm], view.intrinsics, &varied, view.settings)
            {
                self.mask_changed
                    .entry(pixels)
                    .or_default()
                    .add(&l.articulation, &view.truth);
            }
        }
    }

    /// The figures as one JSON object.
    pub fn to_json(&self) -> serde_json::Value {
        let changed = |pixels: i64| {
            method_stats(
                self.mask_changed.get(&pixels).unwrap_or(&Errors::default()),
                0,
            )
        };
        serde_json::json!({
            "n": self.views,
            "ours": method_stats(&self.ours, self.ours_failures),
            "authors": method_stats(&self.authors, self.authors_failures),
            "lift_ms_median": stat(&self.frame_ms).median,
            "lift_one_detection_ms_median": stat(&self.lift_ms).median,
            "detections_per_frame_median": stat(&self.detections_per_frame).median,
            "ours_mask_eroded_5px": changed(-5),
            "ours_mask_dilated_5px": changed(5),
            "by_kind": self.by_kind.iter().map(|(k, (o, a))| (k.clone(), serde_json::json!({"ours": method_stats(o, 0), "authors": method_stats(a, 0), "n": o.handle.len()}))).collect::<BTreeMap<_, _>>(),
        })
    }

    /// The figures as a table: handle cm, normal, axis degrees and radius cm, median and p90.
    pub fn to_text(&self) -> String {
        let row = |name: &str, e: &Errors| {
            let (hd, nd, ad, rd) = (
                stat(&e.handle),
                stat(&e.normal),
                stat(&e.axis),
                stat(&e.radius),
            );
            format!(
                "{name:<26} {:>6.1} {:>6.1} | {:>5.2} {:>5.2} | {:>5.2} {:>5.2} | {:>5.1} {:>5.1}\n",
                hd.median * 100.0,
                hd.p90 * 100.0,
                nd.median,
                nd.p90,
                ad.median,
                ad.p90,
                rd.median * 100.0,
                rd.p90 * 100.0
            )
        };
        let mut text = format!(
            "{} simulated views, ground-truth 2-D detections; median and p90\n",
            self.views
        );
        text += &format!(
            "{:<26} {:>13} | {:>11} | {:>11} | {:>11}\n",
            "", "handle cm", "normal deg", "axis deg", "radius cm"
        );
        text += &row("ours", &self.ours);
        text += &row("authors", &self.authors);
        for (k, (o, a)) in &self.by_kind {
            text += &row(&format!("ours, {k}"), o);
            text += &row(&format!("authors, {k}"), a);
        }
        if let Some(e) = self.mask_changed.get(&-5) {
            text += &row("ours, mask eroded 5 px", e);
        }
        if let Some(e) = self.mask_changed.get(&5) {
            text += &row("ours, mask dilated 5 px", e);
        }
        text += &format!(
            "lifting all detections of a frame: {:.2} ms median ({} per frame); one detection {:.2} ms; failures ours {}, authors {}\n",
            stat(&self.frame_ms).median,
            stat(&self.detections_per_frame).median,
            stat(&self.lift_ms).median,
            self.ours_failures,
            self.authors_failures
        );
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_grow_and_shrink_by_a_disc() {
        let (w, h) = (9, 9);
        let mut mask = vec![false; w * h];
        for v in 2..7 {
            for u in 2..7 {
                mask[v * w + u] = true;
            }
        }
        let count = |m: &[bool]| m.iter().filter(|&&b| b).count();
        assert_eq!(erode_or_dilate(&mask, w, h, 0), mask);
        assert_eq!(count(&erode_or_dilate(&mask, w, h, -1)), 9);
        let grown = erode_or_dilate(&mask, w, h, 1);
        assert_eq!(count(&grown), 25 + 4 * 5);
        assert!(grown[4 * w + 1] && !grown[w + 1]);
    }

    #[test]
    fn an_empty_benchmark_reports_no_figures() {
        let bench = LiftBench::default();
        assert_eq!(bench.views(), 0);
        assert_eq!(bench.to_json()["n"], 0);
        assert!(bench.to_text().starts_with("0 simulated views"));
    }
}
