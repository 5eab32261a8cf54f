//! `ajar detect-eval`: the detector against an annotated dataset (mask and box AP50, type,
//! keypoint and orientation figures, per class) with overlays of the worst images; and the
//! model loading every command shares.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};

use ajar_core::coco::CocoAnnotation;
use ajar_core::mask::decode_rle;
use ajar_core::HandleOrientation;
use ajar_detector::detections::{kind_of, orientation_of};
use ajar_detector::Detector;
use ajar_image::{blend_mask, draw_disc, draw_line, draw_text, read_png_rgb8, RgbImage};
use ajar_perception::metrics::{evaluate, DetectionMetrics, Figures, ImageResult, Instance};

/// The model named by `--model`, or the shipped one; with a name for reports.
pub fn load_model(path: Option<&Path>) -> Result<(Detector, ajar_detector::Device, String)> {
    match path {
        Some(p) => {
            let (d, device) = ajar_detector::from_file(p)?;
            Ok((d, device, p.display().to_string()))
        }
        None => {
            let (d, device) = ajar_detector::shipped()?;
            Ok((
                d,
                device,
                "shipped models/ajar-detector.safetensors".to_string(),
            ))
        }
    }
}

fn truth_instance(a: &CocoAnnotation, at: &str) -> Result<Instance> {
    let [x, y, w, h] = a.bbox.map(|v| v as f32);
    Ok(Instance {
        kind: ajar_core::coco::CATEGORIES
            .get((a.category_id as usize).wrapping_sub(1))
            .copied()
            .with_context(|| format!("{at}: category {} unknown", a.category_id))?,
        bbox: [x, y, x + w, y + h],
        mask: decode_rle(&a.segmentation, at)?,
        keypoint: [a.keypoints[0] as f32, a.keypoints[1] as f32],
        orientation: Some(a.handle_orientation),
        score: 1.0,
    })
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
pub fn describe(m: &DetectionMetrics, model: &str, data: &Path, ms: f64) -> String {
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
    let colour = |k: ajar_core::ArticulationKind| match k {
        ajar_core::ArticulationKind::Drawer => [60, 180, 255],
        ajar_core::ArticulationKind::LeftHinged => [80, 220, 80],
        _ => [255, 140, 40],
    };
    for p in &r.predicted {
        blend_mask(&mut img, &p.mask, colour(p.kind), 0.35);
    }
    for t in &r.truth {
        let b = t.bbox.map(f64::from);
        let corners = [(b[0], b[1]), (b[2], b[1]), (b[2], b[3]), (b[0], b[3])];
        ajar_image::draw_polygon(&mut img, &corners, [255, 255, 255], 1);
        draw_disc(
            &mut img,
            (t.keypoint[0] as f64, t.keypoint[1] as f64),
            4.0,
            [255, 255, 255],
        );
    }
    for p in &r.predicted {
        let b = p.bbox.map(f64::from);
        let corners = [(b[0], b[1]), (b[2], b[1]), (b[2], b[3]), (b[0], b[3])];
        ajar_image::draw_polygon(&mut img, &corners, colour(p.kind), 2);
        let (u, v) = (p.keypoint[0] as f64, p.keypoint[1] as f64);
        draw_line(&mut img, (u - 6.0, v), (u + 6.0, v), [255, 0, 255], 2);
        draw_line(&mut img, (u, v - 6.0), (u, v + 6.0), [255, 0, 255], 2);
        let label = format!(
            "{} {:.2} {}",
            ajar_core::coco::category_name(p.kind),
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

/// Runs `ajar detect-eval`.
pub fn detect_eval(
    data: &Path,
    model: Option<&Path>,
    json: bool,
    out: Option<&Path>,
    worst: usize,
) -> Result<String> {
    let (detector, device, name) = load_model(model)?;
    let dataset = ajar_perception::dataset::read_dataset(data)?;
    let source = data.join("annotations.json").display().to_string();
    ajar_core::coco::validate(&dataset, &source)?;
    let bar = crate::progress_bar(dataset.images.len(), "images")?;
    let mut results = Vec::with_capacity(dataset.images.len());
    let mut times = Vec::with_capacity(dataset.images.len());
    for image in &dataset.images {
        let path = data.join(&image.file_name);
        let (w, h, rgb) = read_png_rgb8(&path)?;
        let truth = dataset
            .annotations
            .iter()
            .filter(|a| a.image_id == image.id)
            .map(|a| truth_instance(a, &format!("{source}: annotation {}", a.id)))
            .collect::<Result<Vec<_>>>()?;
        let began = Instant::now();
        let raw = detector.detect(&rgb, w, h, &device);
        times.push(began.elapsed().as_secs_f64() * 1e3);
        let predicted = raw
            .into_iter()
            .map(|r| Instance {
                kind: kind_of(r.class),
                bbox: r.bbox,
                mask: r.mask,
                keypoint: r.keypoint,
                orientation: orientation_of(&r.orientation),
                score: r.score,
            })
            .collect();
        results.push(ImageResult {
            width: w,
            height: h,
            truth,
            predicted,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let metrics = evaluate(&results);
    times.sort_by(f64::total_cmp);
    let ms = times.get(times.len() / 2).copied().unwrap_or(f64::NAN);
    if let Some(dir) = out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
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
            let (w, h, rgb) = read_png_rgb8(&data.join(&image.file_name))?;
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
        let mut value = serde_json::to_value(&metrics)?;
        value["model"] = name.clone().into();
        value["detect_ms_median"] = ms.into();
        std::fs::write(
            dir.join("metrics.json"),
            serde_json::to_string_pretty(&value)?,
        )
        .with_context(|| format!("writing {}", dir.display()))?;
    }
    if json {
        let mut value = serde_json::to_value(&metrics)?;
        if let Some(map) = value.as_object_mut() {
            map.remove("errors");
        }
        value["model"] = name.into();
        value["detect_ms_median"] = ms.into();
        return Ok(serde_json::to_string_pretty(&value)? + "\n");
    }
    Ok(describe(&metrics, &name, data, ms))
}
