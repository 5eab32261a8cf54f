//! `ajar perceive` and `ajar bench lift`: lifting detections to articulations.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use serde::Serialize;

use ajar_core::{Articulation, ArticulationKind, CameraIntrinsics, JointState};
use ajar_image::{
    draw_disc, draw_line, draw_polygon, draw_text, read_png_gray16, read_png_rgb8, upright,
    upright_from_raw, RgbImage,
};
use ajar_perception::{
    keypoint_inside, lift_authors, lift_ours, read_detections, Detection, LiftSettings, Lifted,
};
use ajar_robot::StretchModel;

#[derive(Serialize)]
struct AxisOut {
    point: [f64; 3],
    direction: [f64; 3],
}

#[derive(Serialize)]
struct ArticulationOut {
    kind: ArticulationKind,
    score: f64,
    handle_orientation: ajar_core::HandleOrientation,
    handle_camera: [f64; 3],
    normal_camera: [f64; 3],
    axis_camera: Option<AxisOut>,
    radius: Option<f64>,
    corners_camera: [[f64; 3]; 4],
    #[serde(skip_serializing_if = "Option::is_none")]
    id: Option<String>,
    hinge_side_corrected: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    handle_base: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    normal_base: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    axis_base: Option<AxisOut>,
}

fn p3(p: &Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}
fn v3(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn axis_out(a: &Articulation) -> Option<AxisOut> {
    a.hinge_axis.map(|h| AxisOut {
        point: p3(&h.point),
        direction: v3(&h.direction),
    })
}

pub fn perceive(
    rgb: &Path,
    depth: &Path,
    intrinsics: &Path,
    detections: Option<&Path>,
    detector: Option<&Path>,
    joint_state: Option<&Path>,
    out: Option<&Path>,
) -> Result<String> {
    let (w, h, colour) = read_png_rgb8(rgb)?;
    let (dw, dh, depth_mm) = read_png_gray16(depth)?;
    if (w, h) != (dw, dh) {
        bail!(
            "{} is {w}x{h} but {} is {dw}x{dh}: colour and depth must be aligned",
            rgb.display(),
            depth.display()
        );
    }
    let text = std::fs::read_to_string(intrinsics)
        .with_context(|| format!("reading {}", intrinsics.display()))?;
    let k: CameraIntrinsics =
        serde_json::from_str(&text).with_context(|| format!("{}", intrinsics.display()))?;
    k.validate(&intrinsics.display().to_string())?;
    if (k.width as usize, k.height as usize) != (w, h) {
        bail!(
            "{}: intrinsics are for {}x{} but the images are {w}x{h}",
            intrinsics.display(),
            k.width,
            k.height
        );
    }
    let (dets, source) = match detections {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            let source = path.display().to_string();
            (read_detections(&text, w, h, &source)?, source)
        }
        None => {
            let (detector, device, name) = crate::detect::load_model(detector)?;
            let dets =
                ajar_detector::detections::detect_raw_frame(&detector, &colour, w, h, &device);
            (dets, format!("detections of {name}"))
        }
    };
    let model = StretchModel::builtin();
    let base_from_camera = match joint_state {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            let state: JointState =
                serde_json::from_str(&text).with_context(|| format!("{}", path.display()))?;
            let q = model.configuration_from_joint_state(&state, &path.display().to_string())?;
            Some(model.base_from_camera(q.head_pan, q.head_tilt))
        }
        None => None,
    };
    let settings = LiftSettings {
        up_camera: base_from_camera.map(|t| t.inverse().rotation * Vector3::z()),
        ..LiftSettings::default()
    };
    let mut lifted = Vec::new();
    let mut skipped = Vec::new();
    for (i, d) in dets.iter().enumerate() {
        if !keypoint_inside(d, w, h) {
            skipped.push(serde_json::json!({"index": i, "reason": format!("handle keypoint {:?} lies outside the image", d.handle_px)}));
            continue;
        }
        let l = lift_ours(&[&depth_mm], &k, d, &settings)
            .map_err(|e| e.within(&format!("{source}: objects[{i}]")))?;
        lifted.push(l);
    }
    let articulations: Vec<ArticulationOut> = lifted
        .iter()
        .map(|l| {
            let a = &l.articulation;
            let base = base_from_camera.map(|t| a.transformed(&t, "base_link"));
            ArticulationOut {
                kind: a.kind,
                score: l.score,
                handle_orientation: a.handle_orientation,
                handle_camera: p3(&a.handle_position),
                normal_camera: v3(&a.surface_normal),
                axis_camera: axis_out(a),
                radius: a.radius,
                corners_camera: l.corners.map(|c| p3(&c)),
                id: l.id.clone(),
                hinge_side_corrected: l.hinge_side_corrected,
                handle_base: base.as_ref().map(|b| p3(&b.handle_position)),
                normal_base: base.as_ref().map(|b| v3(&b.surface_normal)),
                axis_base: base.as_ref().and_then(axis_out),
            }
        })
        .collect();
    let json = serde_json::to_string_pretty(
        &serde_json::json!({ "articulations": articulations, "skipped": skipped }),
    )? + "\n";
    match out {
        Some(dir) => {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            std::fs::write(dir.join("articulations.json"), &json)
                .with_context(|| format!("writing {}", dir.display()))?;
            let picture = overlay(&colour, w, h, &k, &lifted);
            picture.write_png(&dir.join("overlay.png"))?;
            Ok(format!(
                "lifted {} detections ({} skipped: keypoint outside the image); wrote {}\n",
                lifted.len(),
                skipped.len(),
                dir.display()
            ))
        }
        None => Ok(json),
    }
}

/// Upright picture: quadrilateral, normal arrow, hinge axis and handle for each articulation.
/// The colour image (upright) with each lifted front's corners, normal, handle and hinge axis.
pub fn overlay(
    rgb: &[u8],
    w: usize,
    h: usize,
    k: &CameraIntrinsics,
    lifted: &[Lifted],
) -> RgbImage {
    let mut img = RgbImage::from_raw(h, w, upright(rgb, w, h, 3)).expect("sizes match");
    let project = |p: &Point3<f64>| {
        let px = k
            .project(p)
            .unwrap_or(nalgebra::Point2::new(f64::NAN, f64::NAN));
        upright_from_raw(px.x, px.y, h)
    };
    for l in lifted {
        let a = &l.articulation;
        let colour = match a.kind {
            ArticulationKind::Drawer => [60, 180, 75],
            ArticulationKind::LeftHinged => [0, 130, 200],
            _ => [245, 130, 48],
        };
        draw_polygon(
            &mut img,
            &l.corners.iter().map(project).collect::<Vec<_>>(),
            colour,
            2,
        );
        let tip = a.handle_position + a.surface_normal.into_inner() * 0.15;
        draw_line(
            &mut img,
            project(&a.handle_position),
            project(&tip),
            [255, 255, 0],
            2,
        );
        if let Some(axis) = a.hinge_axis {
            let top = axis.point + axis.direction.into_inner() * 0.8;
            draw_line(
                &mut img,
                project(&axis.point),
                project(&top),
                [230, 25, 75],
                3,
            );
        }
        draw_disc(&mut img, project(&a.handle_position), 5.0, [255, 255, 255]);
        draw_disc(&mut img, project(&a.handle_position), 3.0, colour);
        let (x, y) = project(&l.corners[0]);
        if x.is_finite() && y.is_finite() {
            draw_text(
                &mut img,
                x.max(0.0) as i64 + 3,
                y.max(0.0) as i64 + 3,
                &format!("{:?} {:.2}", a.kind, l.score).to_lowercase(),
                [255, 255, 255],
                1,
            );
        }
    }
    img
}

// ---------------------------------------------------------------------------------------------
// The accuracy benchmark.

#[derive(Default, Clone)]
struct Errors {
    handle: Vec<f64>,
    normal: Vec<f64>,
    axis: Vec<f64>,
    radius: Vec<f64>,
}

impl Errors {
    fn add(&mut self, lifted: &Articulation, truth: &ajar_sim::labels::ObjectLabel) {
        let gt_handle = Point3::from(truth.handle_camera);
        self.handle
            .push((lifted.handle_position - gt_handle).norm());
        let gt_n = Vector3::from(truth.normal_camera).normalize();
        self.normal.push(
            lifted
                .surface_normal
                .dot(&gt_n)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees(),
        );
        if let (Some(axis), Some(gt)) = (lifted.hinge_axis, truth.axis_camera) {
            let d = Vector3::from(gt.direction).normalize();
            self.axis
                .push(axis.direction.dot(&d).abs().min(1.0).acos().to_degrees());
        }
        if let (Some(r), Some(gt)) = (lifted.radius, truth.radius) {
            self.radius.push((r - gt).abs());
        }
    }
}

#[derive(Serialize, Clone, Copy)]
struct Stat {
    median: f64,
    p90: f64,
}

fn stat(v: &[f64]) -> Stat {
    if v.is_empty() {
        return Stat {
            median: f64::NAN,
            p90: f64::NAN,
        };
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    Stat {
        median: s[s.len() / 2],
        p90: s[(s.len() * 9 / 10).min(s.len() - 1)],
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

pub fn bench_lift(n: usize, json: bool) -> Result<String> {
    use ajar_sim::camera::SensorNoise;
    use ajar_sim::generate::{generate, GenerateParams};
    use ajar_sim::render::RenderSettings;
    use ajar_sim::scene::FloorType;
    use ajar_sim::view::{
        base_fits, random_calibration_error, render_view, travel_posture, Placement,
    };
    use ajar_sim::world::front_truths;
    anyhow::ensure!(n > 0, "--n must be at least 1");
    let believed = StretchModel::builtin();
    let mut ours = Errors::default();
    let mut authors = Errors::default();
    let mut by_kind: BTreeMap<String, (Errors, Errors)> = BTreeMap::new();
    let mut variants: BTreeMap<i64, Errors> = BTreeMap::new();
    let (mut ours_failures, mut authors_failures) = (0, 0);
    let mut lift_ms = Vec::new();
    let mut frame_ms = Vec::new();
    let mut detections_per_frame = Vec::new();
    let mut views = 0;
    let mut seed = 1_000_000u64;
    while views < n {
        seed += 1;
        let floor = if seed.is_multiple_of(2) {
            FloorType::Tile
        } else {
            FloorType::Carpet
        };
        let scene = generate(
            seed,
            &GenerateParams {
                floor: Some(floor),
                ..Default::default()
            },
        );
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let truths = front_truths(&scene, &[]);
        let candidates: Vec<usize> = truths
            .iter()
            .filter(|t| t.handle_orientation.is_some() && t.normal_room.z.abs() < 0.5)
            .map(|t| t.index)
            .collect();
        if candidates.is_empty() {
            continue;
        }
        let target = candidates[rng.random_range(0..candidates.len())];
        let truth = &truths[target];
        // 0.8-2.5 m away, up to 45 degrees off the normal, the arm side to the front.
        let distance = rng.random_range(0.8..2.5);
        let off = rng.random_range(-45f64..45.0).to_radians();
        let n_xy = Vector3::new(truth.normal_room.x, truth.normal_room.y, 0.0).normalize();
        let dir = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), off) * n_xy;
        let spot = truth.handle_room.coords + dir * distance;
        let to_handle = -dir;
        let yaw = to_handle.y.atan2(to_handle.x) + rng.random_range(-0.8..0.8);
        let base = ajar_core::BasePose::new(spot.x, spot.y, yaw);
        if base_fits(&scene, &base).is_err() {
            continue;
        }
        let mut joints = travel_posture();
        let handle_base = base.world_from_base().inverse() * truth.handle_room;
        (joints.head_pan, joints.head_tilt) = believed.head_angles_to_look_at(&handle_base);
        let calibration = random_calibration_error(&mut rng, 1.0);
        let true_model = believed.with_calibration(&calibration)?;
        let intrinsics = ajar_sim::camera::d435_intrinsics(&mut rng);
        let placement = Placement { base, joints };
        let view = render_view(
            &scene,
            &[],
            &placement,
            &true_model,
            &intrinsics,
            &SensorNoise::REALISTIC,
            &RenderSettings::default(),
            seed,
            Some(target),
        );
        let Some(label) = view
            .labels
            .objects
            .iter()
            .find(|o| Some(&o.id) == view.labels.target.as_ref())
        else {
            continue;
        };
        if label.visible_fraction < 0.5 || !label.handle_visible {
            continue;
        }
        views += 1;
        let (w, h) = (view.rendered.width, view.rendered.height);
        // Speed: every detection of the frame (ground truth 2-D), ours, as `ajar perceive` would.
        let all: Vec<Detection> = view
            .labels
            .objects
            .iter()
            .filter_map(|o| {
                let d = Detection {
                    kind: o.kind,
                    mask: ajar_core::mask::decode_rle(&o.mask_rle, &o.id).ok()?,
                    handle_px: o.handle_px,
                    handle_orientation: o.handle_orientation,
                    score: 1.0,
                    id: None,
                };
                keypoint_inside(&d, w, h).then_some(d)
            })
            .collect();
        let mask = ajar_core::mask::decode_rle(&label.mask_rle, &label.id)?;
        let detection = Detection {
            kind: label.kind,
            mask,
            handle_px: label.handle_px,
            handle_orientation: label.handle_orientation,
            score: 1.0,
            id: Some(label.id.clone()),
        };
        let up = believed
            .base_from_camera(joints.head_pan, joints.head_tilt)
            .inverse()
            .rotation
            * Vector3::z();
        let settings = LiftSettings {
            up_camera: Some(up),
            seed,
            ..LiftSettings::default()
        };
        let kind = format!("{:?}", label.kind).to_lowercase();
        let entry = by_kind.entry(kind).or_default();
        let frame_start = Instant::now();
        for d in &all {
            let _ = lift_ours(&[&view.depth_mm], &intrinsics, d, &settings);
        }
        frame_ms.push(frame_start.elapsed().as_secs_f64() * 1e3);
        detections_per_frame.push(all.len() as f64);
        let start = Instant::now();
        match lift_ours(&[&view.depth_mm], &intrinsics, &detection, &settings) {
            Ok(l) => {
                ours.add(&l.articulation, label);
                entry.0.add(&l.articulation, label);
            }
            Err(_) => ours_failures += 1,
        }
        lift_ms.push(start.elapsed().as_secs_f64() * 1e3);
        match lift_authors(&[&view.depth_mm], &intrinsics, &detection, &settings) {
            Ok(l) => {
                authors.add(&l.articulation, label);
                entry.1.add(&l.articulation, label);
            }
            Err(_) => authors_failures += 1,
        }
        for pixels in [-5i64, 5] {
            let varied = Detection {
                mask: erode_or_dilate(&detection.mask, w, h, pixels),
                ..detection.clone()
            };
            if let Ok(l) = lift_ours(&[&view.depth_mm], &intrinsics, &varied, &settings) {
                variants
                    .entry(pixels)
                    .or_default()
                    .add(&l.articulation, label);
            }
        }
    }
    let result = serde_json::json!({
        "n": views,
        "ours": method_stats(&ours, ours_failures),
        "authors": method_stats(&authors, authors_failures),
        "lift_ms_median": stat(&frame_ms).median,
        "lift_one_detection_ms_median": stat(&lift_ms).median,
        "detections_per_frame_median": stat(&detections_per_frame).median,
        "ours_mask_eroded_5px": method_stats(variants.get(&-5).unwrap_or(&Errors::default()), 0),
        "ours_mask_dilated_5px": method_stats(variants.get(&5).unwrap_or(&Errors::default()), 0),
        "by_kind": by_kind.iter().map(|(k, (o, a))| (k.clone(), serde_json::json!({"ours": method_stats(o, 0), "authors": method_stats(a, 0), "n": o.handle.len()}))).collect::<BTreeMap<_, _>>(),
    });
    if json {
        return Ok(serde_json::to_string(&result)? + "\n");
    }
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
    let mut text =
        format!("{views} simulated views, ground-truth 2-D detections; median and p90\n");
    text += &format!(
        "{:<26} {:>13} | {:>11} | {:>11} | {:>11}\n",
        "", "handle cm", "normal deg", "axis deg", "radius cm"
    );
    text += &row("ours", &ours);
    text += &row("authors", &authors);
    for (k, (o, a)) in &by_kind {
        text += &row(&format!("ours, {k}"), o);
        text += &row(&format!("authors, {k}"), a);
    }
    if let Some(e) = variants.get(&-5) {
        text += &row("ours, mask eroded 5 px", e);
    }
    if let Some(e) = variants.get(&5) {
        text += &row("ours, mask dilated 5 px", e);
    }
    text += &format!(
        "lifting all detections of a frame: {:.2} ms median ({} per frame); one detection {:.2} ms; failures ours {ours_failures}, authors {authors_failures}\n",
        stat(&frame_ms).median,
        stat(&detections_per_frame).median,
        stat(&lift_ms).median
    );
    Ok(text)
}

/// `ajar bench perceive`: the detector plus lifting of every accepted detection, per 640x480
/// frame, on held-out simulated views (seeds from 1,000,000).
pub fn bench_perceive(frames: usize, json: bool, model: Option<&Path>) -> Result<String> {
    anyhow::ensure!(frames > 0, "--frames must be at least 1");
    let (detector, device, name) = crate::detect::load_model(model)?;
    let mut detect_ms = Vec::new();
    let mut total_ms = Vec::new();
    let mut lifted_per_frame = Vec::new();
    let mut seed = ajar_sim::dataset::EVALUATION_SEEDS_FROM + 500_000;
    // One untimed frame first: the first pass allocates.
    let mut warm = true;
    while total_ms.len() < frames {
        seed += 1;
        let Ok(view) = ajar_sim::dataset::dataset_view(seed) else {
            continue;
        };
        let k = &view.intrinsics;
        let (w, h) = (k.width as usize, k.height as usize);
        let start = std::time::Instant::now();
        let dets = ajar_detector::detections::detect_raw_frame(&detector, &view.rgb, w, h, &device);
        let detected = start.elapsed().as_secs_f64() * 1e3;
        let lifted = dets
            .iter()
            .filter(|d| lift_ours(&[&view.depth_mm], k, d, &LiftSettings::default()).is_ok())
            .count();
        let total = start.elapsed().as_secs_f64() * 1e3;
        if std::mem::take(&mut warm) {
            continue;
        }
        detect_ms.push(detected);
        total_ms.push(total);
        lifted_per_frame.push(lifted as f64);
    }
    let median = |v: &[f64]| stat(v).median;
    let value = serde_json::json!({
        "model": name,
        "frames": frames,
        "width": 640,
        "height": 480,
        "perceive_ms_median": median(&total_ms),
        "detect_ms_median": median(&detect_ms),
        "lifted_per_frame_median": median(&lifted_per_frame),
        "threads": rayon::current_num_threads(),
    });
    if json {
        return Ok(serde_json::to_string_pretty(&value)? + "\n");
    }
    Ok(format!(
        "{frames} held-out 640x480 frames with {name}: detector + lifting {:.0} ms median (detector {:.0} ms), {} fronts lifted per frame\n",
        median(&total_ms),
        median(&detect_ms),
        median(&lifted_per_frame)
    ))
}
