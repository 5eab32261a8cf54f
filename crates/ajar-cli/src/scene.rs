//! `ajar scene ...`: generated and saved scenes, rendered from the robot's head camera.

use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use ajar_core::{BasePose, PoseJson};
use ajar_image::{upright, write_png_gray16, write_png_rgb8};
use ajar_robot::{Calibration, Configuration, StretchModel};
use ajar_sim::generate::{generate, GenerateParams};
use ajar_sim::scene::Scene;
use ajar_sim::view::{depth_picture, overlay, sample_view, View};

#[derive(Serialize)]
struct ViewFile {
    seed: u64,
    base_room: BasePose,
    joints: Configuration,
    calibration_error: Calibration,
    room_from_camera: PoseJson,
    base_from_camera_true: PoseJson,
    base_from_camera_believed: PoseJson,
}

fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value)? + "\n";
    std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
}

/// Writes every file of a view into `out`.
pub fn write_view(
    scene: &Scene,
    view: &View,
    calibration: &Calibration,
    seed: u64,
    out: &Path,
) -> Result<String> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    std::fs::write(out.join("scene.json"), scene.to_json())
        .with_context(|| format!("writing {}", out.display()))?;
    let (w, h) = (view.rendered.width, view.rendered.height);
    write_png_rgb8(&out.join("rgb.png"), w, h, &view.rgb)?;
    write_png_gray16(&out.join("depth.png"), w, h, &view.depth_mm)?;
    write_json(&out.join("intrinsics.json"), &view.intrinsics)?;
    write_json(&out.join("labels.json"), &view.labels)?;
    let picture = overlay(view);
    picture.write_png(&out.join("overlay.png"))?;
    write_png_rgb8(
        &out.join("rgb_upright.png"),
        h,
        w,
        &upright(&view.rgb, w, h, 3),
    )?;
    let depth = depth_picture(view);
    depth.write_png(&out.join("depth_upright.png"))?;
    let believed = StretchModel::builtin();
    let true_model = believed.with_calibration(calibration)?;
    let (pan, tilt) = (
        view.placement.joints.head_pan,
        view.placement.joints.head_tilt,
    );
    write_json(
        &out.join("view.json"),
        &ViewFile {
            seed,
            base_room: view.placement.base,
            joints: view.placement.joints,
            calibration_error: *calibration,
            room_from_camera: PoseJson::from(&view.room_from_camera),
            base_from_camera_true: PoseJson::from(&true_model.base_from_camera(pan, tilt)),
            base_from_camera_believed: PoseJson::from(&believed.base_from_camera(pan, tilt)),
        },
    )?;
    Ok(format!(
        "{}: {} ({} fronts), target {}, {} labelled objects; wrote {}\n",
        scene.name,
        format!("{:?}", scene.environment).to_lowercase(),
        scene.fronts().count(),
        view.labels.target.as_deref().unwrap_or("none"),
        view.labels.objects.len(),
        out.display()
    ))
}

pub fn render(seed: u64, out: &Path) -> Result<String> {
    let scene = generate(seed, &GenerateParams::default());
    let (view, calibration) = sample_view(&scene, seed)?;
    write_view(&scene, &view, &calibration, seed, out)
}

pub fn show(scene_path: &Path, seed: u64, out: &Path) -> Result<String> {
    let scene = Scene::load(scene_path)?;
    let (view, calibration) = sample_view(&scene, seed)?;
    write_view(&scene, &view, &calibration, seed, out)
}
