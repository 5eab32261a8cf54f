//! `ajar perceive`: lifting detections (a file's, or the learned detector's) to articulations
//! with the aligned depth image, as articulations.json and overlay.png.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use nalgebra::{Point3, Vector3};
use serde::Serialize;

use ajar_core::{Articulation, ArticulationKind, CameraIntrinsics, JointState};
use ajar_eval::draw_lifted;
use ajar_image::{read_png_gray16, read_png_rgb8};
use ajar_perception::{keypoint_inside, lift_plane_quad, read_detections, LiftSettings};
use ajar_robot::StretchModel;

use crate::common::load_detector;

/// What `ajar perceive` was asked.
#[derive(clap::Args)]
pub(crate) struct PerceiveArgs {
    /// Colour image (PNG, raw orientation).
    #[arg(long)]
    rgb: PathBuf,
    /// Aligned depth (16-bit PNG, mm).
    #[arg(long)]
    depth: PathBuf,
    /// Intrinsics JSON (width, height, fx, fy, cx, cy, distortion).
    #[arg(long)]
    intrinsics: PathBuf,
    /// Detections: the simulator's labels.json or a detector's output in that shape;
    /// without it the learned detector runs.
    #[arg(long)]
    detections: Option<PathBuf>,
    /// Detector weights when --detections is absent; default: the shipped model.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Joint state JSON (names, positions): adds the base frame and the true "up".
    #[arg(long)]
    joint_state: Option<PathBuf>,
    /// Output folder for articulations.json and overlay.png (default: JSON to stdout).
    #[arg(long)]
    out: Option<PathBuf>,
}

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

/// Runs `ajar perceive`.
pub(crate) fn run(args: PerceiveArgs) -> Result<String> {
    let (w, h, colour, depth_mm) = read_images(&args.rgb, &args.depth)?;
    let k = read_intrinsics(&args.intrinsics, w, h)?;
    let (dets, source) = match &args.detections {
        Some(path) => {
            let text = ajar_core::read_text(path, ajar_core::MAX_TEXT_BYTES)?;
            let source = path.display().to_string();
            (read_detections(&text, w, h, &source)?, source)
        }
        None => {
            let (detector, device, name) = load_detector(args.model.as_deref())?;
            let dets = ajar_detector::detect_raw_frame(&detector, &colour, w, h, &device);
            (dets, format!("detections of {name}"))
        }
    };
    let base_from_camera = match &args.joint_state {
        Some(path) => Some(base_from_camera(path)?),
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
        // As the robot path does: a detection that cannot be lifted (too few depth readings in
        // a far-away front, a corner whose ray misses the plane) is reported and the rest of
        // the frame is kept.
        match lift_plane_quad(&[&depth_mm], &k, d, &settings) {
            Ok(l) => lifted.push(l),
            Err(e) => skipped.push(serde_json::json!({
                "index": i,
                "reason": e.within(&format!("{source}: objects[{i}]")).to_string(),
            })),
        }
    }
    let articulations: Vec<ArticulationOut> = lifted
        .iter()
        .map(|l| articulation_out(l, base_from_camera.as_ref()))
        .collect();
    let json = serde_json::to_string_pretty(
        &serde_json::json!({ "articulations": articulations, "skipped": skipped }),
    )? + "\n";
    match &args.out {
        Some(dir) => {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            ajar_core::write_atomic(&dir.join("articulations.json"), &json)?;
            let picture = draw_lifted(&colour, w, h, &k, &lifted);
            picture.write_png(&dir.join("overlay.png"))?;
            Ok(format!(
                "lifted {} detections ({} skipped, each with its reason in articulations.json); wrote {}\n",
                lifted.len(),
                skipped.len(),
                dir.display()
            ))
        }
        None => Ok(json),
    }
}

/// The colour image and the aligned depth: (width, height, RGB, depth mm).
fn read_images(rgb: &Path, depth: &Path) -> Result<(usize, usize, Vec<u8>, Vec<u16>)> {
    let (w, h, colour) = read_png_rgb8(rgb)?;
    let (dw, dh, depth_mm) = read_png_gray16(depth)?;
    if (w, h) != (dw, dh) {
        bail!(
            "{} is {w}x{h} but {} is {dw}x{dh}: colour and depth must be aligned",
            rgb.display(),
            depth.display()
        );
    }
    Ok((w, h, colour, depth_mm))
}

/// The intrinsics file, checked against the images' size `w` x `h`.
fn read_intrinsics(intrinsics: &Path, w: usize, h: usize) -> Result<CameraIntrinsics> {
    let text = ajar_core::read_text(intrinsics, ajar_core::MAX_TEXT_BYTES)?;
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
    Ok(k)
}

/// The camera's pose in base_link at the head angles of the joint state file `path`.
fn base_from_camera(path: &Path) -> Result<nalgebra::Isometry3<f64>> {
    let model = StretchModel::builtin();
    let text = ajar_core::read_text(path, ajar_core::MAX_TEXT_BYTES)?;
    let state: JointState =
        serde_json::from_str(&text).with_context(|| format!("{}", path.display()))?;
    let q = model.configuration_from_joint_state(&state, &path.display().to_string())?;
    Ok(model.base_from_camera(q.head_pan, q.head_tilt))
}

/// One lifted front as `articulations.json` writes it, in base_link too when known.
fn articulation_out(
    l: &ajar_perception::Lifted,
    base_from_camera: Option<&nalgebra::Isometry3<f64>>,
) -> ArticulationOut {
    let a = &l.articulation;
    let base = base_from_camera.map(|t| a.transformed(t, "base_link"));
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
}
