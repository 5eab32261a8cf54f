//! The detector against an annotated dataset (`ajar detect-eval`): mask and box AP50, type,
//! keypoint and orientation figures, per class and class-agnostic; recall, precision, false
//! detections per negative image and the skill's target at the score the robot acts on; the
//! accept score the images suggest; and overlays of the worst images.
//!
//! Works on simulated datasets and on imported photographs (`ajar dataset import`: JPEG or PNG,
//! boxes without masks, fronts of unknown type, hard negatives); how partial truth is scored is
//! in `ajar_detector::metrics`. Not here: the metrics themselves (`ajar_detector::metrics`).

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};

use ajar_core::decode_rle;
use ajar_core::median;
use ajar_core::HandleOrientation;
use ajar_core::{CocoAnnotation, CocoDataset};
use ajar_detector::metrics::{
    choose_accept_score, detection_verdicts, evaluate, front_outcomes, verdict_counts,
    AcceptedFigures, BoxMask, DetectionMetrics, Figures, ImageResult, Instance,
};
use ajar_detector::{kind_of, orientation_of};
use ajar_detector::{Detector, Device};
use ajar_image::{blend_mask, draw_disc, draw_line, draw_text, read_image_rgb8, RgbImage};

/// The dataset in `data` (`annotations.json`), read and validated, ready for
/// [`evaluate_detector`].
pub fn read_evaluation_set(data: &Path) -> Result<CocoDataset> {
    let dataset = ajar_detector::read_dataset(data)?;
    let source = data.join("annotations.json").display().to_string();
    ajar_core::validate_dataset(&dataset, &source)?;
    // Figures over no image are no figures (a median time of NaN ms, an AP of nothing).
    if dataset.images.is_empty() {
        anyhow::bail!("{source}: the dataset has no images to evaluate on");
    }
    Ok(dataset)
}

/// What the detector did on a dataset, and the figures.
pub struct DetectorEvaluation {
    dataset: CocoDataset,
    results: Vec<ImageResult>,
    /// The figures at the model's accept score, and per image the errors.
    pub metrics: DetectionMetrics,
    /// The acted-on figures at every candidate accept score ...
    pub sweep: Vec<AcceptedFigures>,
    /// ... and the one that serves the robot best on this data.
    pub suggested_accept_score: f32,
    /// Median time of the detector per image (ms).
    pub detect_ms_median: f64,
}

/// Runs `detector` on every image of `dataset` (read from `data` by [`read_evaluation_set`]),
/// calling `on_image` after each, and scores it.
pub fn evaluate_detector(
    detector: &Detector,
    device: &Device,
    data: &Path,
    dataset: CocoDataset,
    on_image: &dyn Fn(),
) -> Result<DetectorEvaluation> {
    let source = data.join("annotations.json").display().to_string();
    let (results, times) = detect_all(detector, device, data, &dataset, &source, on_image)?;
    let metrics = evaluate(&results, detector.config.accept_score);
    let (suggested, sweep) = choose_accept_score(&results);
    let ms = median(&times).unwrap_or(f64::NAN);
    Ok(DetectorEvaluation {
        dataset,
        results,
        metrics,
        sweep,
        suggested_accept_score: suggested,
        detect_ms_median: ms,
    })
}

impl DetectorEvaluation {
    /// The figures as JSON, naming `model`; with each image's errors or without.
    pub fn to_json(&self, model: &str, with_errors: bool) -> Result<serde_json::Value> {
        let mut value = serde_json::to_value(&self.metrics)?;
        if !with_errors {
            if let Some(map) = value.as_object_mut() {
                map.remove("errors");
            }
        }
        value["model"] = model.into();
        value["detect_ms_median"] = self.detect_ms_median.into();
        value["accept_sweep"] = serde_json::to_value(&self.sweep)?;
        value["suggested_accept_score"] = self.suggested_accept_score.into();
        // What the detections were, by class: all of them (what the AP sees), and those scoring at
        // least the accept score.
        value["verdicts"] = serde_json::to_value(verdict_counts(&self.results, 0.0))?;
        value["verdicts_above_accept_score"] = serde_json::to_value(verdict_counts(
            &self.results,
            self.metrics.accepted.accept_score,
        ))?;
        Ok(value)
    }

    /// Writes `metrics.json` (with each image's errors), `fronts.jsonl` (what became of each
    /// true front), `detections.jsonl` (what each detection was) and overlays of the `worst`
    /// images into `dir`; `data` is the dataset's folder, `model` the detector's name.
    pub fn write(&self, dir: &Path, data: &Path, model: &str, worst: usize) -> Result<()> {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        write_worst(
            dir,
            data,
            &self.dataset,
            &self.metrics,
            &self.results,
            worst,
        )?;
        let value = self.to_json(model, true)?;
        ajar_core::write_atomic(
            &dir.join("metrics.json"),
            serde_json::to_string_pretty(&value)?,
        )?;
        ajar_core::write_atomic(&dir.join("fronts.jsonl"), self.fronts_jsonl()?)?;
        ajar_core::write_atomic(&dir.join("detections.jsonl"), self.detections_jsonl()?)?;
        Ok(())
    }

    /// One JSON line per detection, best score first within each image
    /// ([`ajar_detector::metrics::DetectionVerdict`]: a hit or which kind of false positive, with
    /// its image's id and file name).
    pub fn detections_jsonl(&self) -> Result<String> {
        self.jsonl_rows(|result| {
            detection_verdicts(result)
                .iter()
                .map(serde_json::to_value)
                .collect()
        })
    }

    /// One JSON line per true front at the model's accept score
    /// ([`ajar_detector::metrics::FrontOutcome`], with its image's id and file name): error
    /// analysis in numbers, which can be shared where a dataset's photos cannot.
    pub fn fronts_jsonl(&self) -> Result<String> {
        let accept_score = self.metrics.accepted.accept_score;
        self.jsonl_rows(|result| {
            front_outcomes(result, accept_score)
                .iter()
                .map(serde_json::to_value)
                .collect()
        })
    }

    /// JSON lines of the rows `rows_of` makes of each image's result, each with the image's id
    /// and file name (without its folder).
    fn jsonl_rows(
        &self,
        rows_of: impl Fn(&ImageResult) -> serde_json::Result<Vec<serde_json::Value>>,
    ) -> Result<String> {
        let mut text = String::new();
        for (image, result) in self.dataset.images.iter().zip(&self.results) {
            let file = Path::new(&image.file_name).file_name().map_or_else(
                || image.file_name.clone(),
                |f| f.to_string_lossy().into_owned(),
            );
            for mut row in rows_of(result)? {
                row["image_id"] = image.id.into();
                row["file_name"] = file.clone().into();
                text += &serde_json::to_string(&row)?;
                text.push('\n');
            }
        }
        Ok(text)
    }

    /// The figures as text tables, with the accept-score sweep; `model` and `data` name the
    /// detector and the dataset.
    pub fn describe(&self, model: &str, data: &Path) -> String {
        describe(&self.metrics, model, data, self.detect_ms_median)
            + &sweep_table(&self.sweep, self.suggested_accept_score)
    }
}

/// The truth an annotation gives: `None` for a hard negative (`not_a_front`), which is not truth.
fn truth_instance(a: &CocoAnnotation, width: usize, at: &str) -> Result<Option<Instance>> {
    if !a.is_front() {
        return Ok(None);
    }
    let [x, y, w, h] = a.bbox.map(|v| v as f32);
    let mask = match &a.segmentation {
        Some(rle) => Some(BoxMask::from_full(&decode_rle(rle, at)?, width)),
        None => None,
    };
    Ok(Some(Instance {
        kind: a.kind(),
        bbox: [x, y, x + w, y + h],
        mask,
        keypoint: a.handle().map(|[u, v]| [u as f32, v as f32]),
        orientation: a.handle_orientation,
        score: 1.0,
    }))
}

fn line(name: &str, f: &Figures) -> String {
    format!(
        "{name:<13} {:>6} {:>6} {:>8.3} {:>8.3} {:>8.1}% {:>9.2} {:>8.1}%\n",
        f.truths,
        f.detections,
        f.mask_ap50,
        f.box_ap50,
        100.0 * f.type_accuracy,
        f.keypoint_median_px,
        100.0 * f.orientation_accuracy
    )
}

/// Text table of the figures.
fn describe(m: &DetectionMetrics, model: &str, data: &Path, ms: f64) -> String {
    let mut s = format!(
        "{} images of {} with {model}; detector {ms:.0} ms median per image\n{:<13} {:>6} {:>6} {:>8} {:>8} {:>9} {:>9} {:>9}\n",
        m.images,
        data.display(),
        "class",
        "truth",
        "dets",
        "maskAP50",
        "boxAP50",
        "type",
        "kp px",
        "orient"
    );
    s += &line("all", &m.overall);
    for (name, f) in &m.per_class {
        s += &line(name, f);
    }
    let g = &m.agnostic;
    s += &format!(
        "class-agnostic: {} fronts ({} of unknown type), {} detections, {} matched; maskAP50 \
         {:.3}, boxAP50 {:.3}, keypoint median {} px, orientation {}\n",
        g.truths,
        g.unknown_type,
        g.detections,
        g.matched,
        g.mask_ap50,
        g.box_ap50,
        g.keypoint_median_px
            .map_or_else(|| "-".to_string(), |v| format!("{v:.2}")),
        percent(g.orientation_accuracy)
    );
    s += &accepted_table(&m.accepted);
    for (what, confusion) in [
        ("type", &m.type_confusion),
        ("orientation", &m.orientation_confusion),
    ] {
        let rows: Vec<String> = confusion
            .iter()
            .map(|(truth, detected)| {
                let cells: Vec<String> = detected.iter().map(|(d, n)| format!("{d} {n}")).collect();
                format!("{truth} -> {}", cells.join(", "))
            })
            .collect();
        s += &format!("{what} (truth -> detected): {}\n", rows.join("; "));
    }
    s
}

fn percent(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |v| format!("{:.1}%", 100.0 * v))
}

/// The acted-on figures at every candidate accept score, and the one that serves the robot
/// best on this data (choose it on held-out views, never on the set you report).
fn sweep_table(sweep: &[AcceptedFigures], suggested: f32) -> String {
    let mut s =
        String::from("accept score sweep: score  recall  precision  false/neg  target_ok\n");
    for f in sweep {
        s += &format!(
            "                    {:>5.2} {:>7} {:>10} {:>10} {:>10}\n",
            f.accept_score,
            percent(f.recall_iou50),
            percent(f.precision_iou50),
            f.false_per_negative_image
                .map_or("-".into(), |v| format!("{v:.2}")),
            percent(f.target_ok)
        );
    }
    s + &format!(
        "suggested accept_score on this data: {suggested:.2} (`ajar model set-accept-score` writes it into a model)\n"
    )
}

/// The figures at the accepted score, as text.
fn accepted_table(a: &AcceptedFigures) -> String {
    let mut s = format!(
        "at accept_score {:.2} (what the robot acts on): {} detections; recall@IoU0.5 {}, \
         precision@IoU0.5 {}, false per negative image {} ({} images), target_ok {} ({} of {} \
         images with fronts chose a target)\n{:<13} {:>6} {:>7} {:>8} {:>6} {:>9}\n",
        a.accept_score,
        a.detections,
        percent(a.recall_iou50),
        percent(a.precision_iou50),
        a.false_per_negative_image
            .map_or_else(|| "-".to_string(), |v| format!("{v:.2}")),
        a.negative_images,
        percent(a.target_ok),
        a.targets_chosen,
        a.target_images,
        "accepted",
        "truth",
        "recall",
        "typed",
        "dets",
        "precision"
    );
    for (name, c) in a
        .per_class
        .iter()
        .filter(|(_, c)| c.truths + c.detections > 0)
    {
        s += &format!(
            "{name:<13} {:>6} {:>7} {:>8} {:>6} {:>9}\n",
            c.truths,
            percent(c.recall_iou50),
            percent(c.typed_recall_iou50),
            c.detections,
            percent(c.precision_iou50)
        );
    }
    s
}

fn orientation_name(o: Option<HandleOrientation>) -> &'static str {
    match o {
        Some(HandleOrientation::Horizontal) => "horizontal",
        Some(HandleOrientation::Vertical) => "vertical",
        Some(HandleOrientation::Knob) => "knob",
        None => "no handle",
    }
}

fn overlay(rgb: &[u8], w: usize, h: usize, r: &ImageResult, title: &str) -> RgbImage {
    let mut img = RgbImage::from_raw(w, h, rgb.to_vec()).unwrap_or_else(|| RgbImage::new(w, h));
    let colour = |k: Option<ajar_core::ArticulationKind>| match k {
        Some(ajar_core::ArticulationKind::Drawer) => [60, 180, 255],
        Some(ajar_core::ArticulationKind::LeftHinged) => [80, 220, 80],
        Some(_) => [255, 140, 40],
        None => [200, 200, 200],
    };
    for p in &r.predicted {
        if let Some(mask) = &p.mask {
            blend_mask(&mut img, &mask.to_full(w, h), colour(p.kind), 0.35);
        }
    }
    for t in &r.truth {
        let b = t.bbox.map(f64::from);
        let corners = [(b[0], b[1]), (b[2], b[1]), (b[2], b[3]), (b[0], b[3])];
        ajar_image::draw_polygon(&mut img, &corners, [255, 255, 255], 1);
        if let Some([u, v]) = t.keypoint {
            draw_disc(&mut img, (u as f64, v as f64), 4.0, [255, 255, 255]);
        }
    }
    for p in &r.predicted {
        let b = p.bbox.map(f64::from);
        let corners = [(b[0], b[1]), (b[2], b[1]), (b[2], b[3]), (b[0], b[3])];
        ajar_image::draw_polygon(&mut img, &corners, colour(p.kind), 2);
        if let Some([u, v]) = p.keypoint.map(|k| k.map(f64::from)) {
            draw_line(&mut img, (u - 6.0, v), (u + 6.0, v), [255, 0, 255], 2);
            draw_line(&mut img, (u, v - 6.0), (u, v + 6.0), [255, 0, 255], 2);
        }
        let label = format!(
            "{} {:.2} {}",
            p.kind.map_or("front", ajar_core::category_name),
            p.score,
            orientation_name(p.orientation)
        );
        draw_text(
            &mut img,
            b[0] as i64 + 3,
            b[1] as i64 + 3,
            &label,
            colour(p.kind),
            1,
        );
    }
    draw_text(&mut img, 4, 4, title, [255, 255, 0], 1);
    img
}

/// A detection of an image `width` pixels wide as the metrics read it.
fn predicted_instance(r: &ajar_detector::RawDetection, width: usize) -> Instance {
    Instance {
        kind: Some(kind_of(r.class)),
        bbox: r.bbox,
        mask: Some(BoxMask::from_full(&r.mask, width)),
        keypoint: Some(r.keypoint),
        orientation: orientation_of(&r.orientation),
        score: r.score,
    }
}

/// Runs the detector on every image of `dataset` (in `data`): each image's truth and
/// detections, and the detector's time per image (ms).
fn detect_all(
    detector: &Detector,
    device: &Device,
    data: &Path,
    dataset: &CocoDataset,
    source: &str,
    on_image: &dyn Fn(),
) -> Result<(Vec<ImageResult>, Vec<f64>)> {
    let mut annotations_of: std::collections::BTreeMap<u64, Vec<&CocoAnnotation>> =
        std::collections::BTreeMap::new();
    for a in &dataset.annotations {
        annotations_of.entry(a.image_id).or_default().push(a);
    }
    let mut results = Vec::with_capacity(dataset.images.len());
    let mut times = Vec::with_capacity(dataset.images.len());
    for image in &dataset.images {
        let path = data.join(&image.file_name);
        let (w, h, rgb) = read_image_rgb8(&path)?;
        anyhow::ensure!(
            (w, h) == (image.width, image.height),
            "{}: is {w}x{h}, but image {} says {}x{}",
            path.display(),
            image.id,
            image.width,
            image.height
        );
        let truth = annotations_of
            .get(&image.id)
            .into_iter()
            .flatten()
            .map(|a| truth_instance(a, w, &format!("{source}: annotation {}", a.id)))
            .filter_map(Result::transpose)
            .collect::<Result<Vec<_>>>()?;
        let began = Instant::now();
        let raw = detector.detect(&rgb, w, h, device);
        times.push(began.elapsed().as_secs_f64() * 1e3);
        let predicted = raw.iter().map(|r| predicted_instance(r, w)).collect();
        results.push(ImageResult {
            width: w,
            height: h,
            truth,
            predicted,
        });
        on_image();
    }
    Ok((results, times))
}

/// Overlays of the `worst` images with the most errors into `dir` (replacing an earlier run's).
fn write_worst(
    dir: &Path,
    data: &Path,
    dataset: &CocoDataset,
    metrics: &DetectionMetrics,
    results: &[ImageResult],
    worst: usize,
) -> Result<()> {
    // Overlays of an earlier run would mix with these.
    for entry in std::fs::read_dir(dir)?.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with("worst_") && name.ends_with(".png") {
            std::fs::remove_file(entry.path())?;
        }
    }
    let mut order: Vec<usize> = (0..results.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(metrics.errors[i].total()));
    for (rank, &i) in order.iter().take(worst).enumerate() {
        let e = &metrics.errors[i];
        if e.total() == 0 {
            break;
        }
        let image = &dataset.images[i];
        let (w, h, rgb) = read_image_rgb8(&data.join(&image.file_name))?;
        let title = format!(
            "image {}: missed {} false {} type {} keypoint {} orientation {}",
            image.id,
            e.missed,
            e.false_positives,
            e.wrong_type,
            e.keypoint_off,
            e.wrong_orientation
        );
        overlay(&rgb, w, h, &results[i], &title)
            .write_png(&dir.join(format!("worst_{rank:02}_image_{}.png", image.id)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ajar_detector::accept;
    use ajar_detector::metrics::accepted;
    use ajar_detector::RawDetection;

    /// The metrics' copy of the robot's acceptance rule agrees with the detector's own, on
    /// overlapping detections with handles inside, outside and on the border of the image.
    #[test]
    fn metrics_accept_what_the_robot_accepts() {
        let (w, h) = (12, 6);
        let mut raw = Vec::new();
        let mut seed = 7u64;
        let mut next = |n: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % n
        };
        for _ in 0..40 {
            let x0 = next(8) as usize;
            let x1 = (x0 + 1 + next(5) as usize).min(w);
            let mut mask = vec![false; w * h];
            for y in 0..h {
                for x in x0..x1 {
                    mask[y * w + x] = true;
                }
            }
            let mut orientation = [0.0; 4];
            orientation[next(4) as usize] = 1.0;
            raw.push(RawDetection {
                bbox: [x0 as f32, 0.0, x1 as f32, h as f32],
                class: next(3) as usize,
                score: next(100) as f32 / 100.0,
                mask,
                keypoint: [next(28) as f32 / 2.0 - 0.5, next(14) as f32 / 2.0 - 0.5],
                orientation,
            });
        }
        for n in [1, 3, 8, 40] {
            let raw = &raw[..n];
            let instances: Vec<Instance> = raw.iter().map(|r| predicted_instance(r, w)).collect();
            for score in [0.0, 0.3, 0.7] {
                let robot: Vec<[f64; 2]> = accept(raw, w, h, score)
                    .iter()
                    .map(|d| d.handle_px)
                    .collect();
                let ours: Vec<[f64; 2]> = accepted(&instances, w, h, score)
                    .iter()
                    .filter_map(|i| i.keypoint.map(|k| k.map(f64::from)))
                    .collect();
                assert_eq!(robot, ours, "{n} detections at score {score}");
            }
        }
    }
}
