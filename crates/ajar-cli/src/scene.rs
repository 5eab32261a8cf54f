//! `ajar scene ...`: generated and saved scenes, rendered from the robot's head camera.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Serialize;

use ajar_core::{BasePose, PoseJson};
use ajar_image::{upright, write_png_gray16, write_png_rgb8};
use ajar_robot::{Calibration, Configuration, StretchModel};
use ajar_sim::{depth_picture, generate, overlay, sample_view, GenerateParams, Scene, View};

/// What `ajar scene` was asked.
#[derive(clap::Args)]
pub(crate) struct SceneArgs {
    #[command(subcommand)]
    command: SceneCommand,
}

#[derive(clap::Subcommand)]
enum SceneCommand {
    /// Generate a room from a seed, place the robot ~1.5 m from a front and render what it sees.
    Render {
        /// Scene seed (the same seed gives the same files).
        #[arg(long)]
        seed: u64,
        /// Generate with the wider front designs of real furniture (edge bars, corner knobs,
        /// tall pull-outs, glass doors, centre stiles), as `ajar eval --suite wide` does.
        #[arg(long)]
        wide: bool,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// The same for a saved scene file (JSON or TOML) or a URDF object (against a wall).
    Show {
        /// The scene.
        #[arg(long)]
        scene: PathBuf,
        /// A URDF object's up axis: `z` (ROS) or `y` (many mesh exports, PartNet-Mobility).
        #[arg(long, default_value = "z", value_parser = ["z", "y"])]
        up: String,
        /// A URDF object's scale: every length multiplied by it (0.01 to 100).
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        /// Mount a URDF object's carcass this high above the floor (m; a wall cabinet: 1.4).
        #[arg(long)]
        elevation: Option<f64>,
        /// Seed for the robot's placement and the sensor.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
}

/// Runs `ajar scene ...`.
pub(crate) fn run(args: SceneArgs) -> Result<String> {
    match args.command {
        SceneCommand::Render { seed, wide, out } => render(seed, wide, &out),
        SceneCommand::Show {
            scene,
            up,
            scale,
            elevation,
            seed,
            out,
        } => {
            let how = ajar_sim::UrdfImport {
                up: if up == "y" {
                    ajar_sim::UpAxis::Y
                } else {
                    ajar_sim::UpAxis::Z
                },
                scale,
                elevation,
            };
            show(&scene, &how, seed, &out)
        }
    }
}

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
    Ok(ajar_core::write_atomic(path, text)?)
}

/// Writes every file of a view into `out`.
fn write_view(
    scene: &Scene,
    view: &View,
    calibration: &Calibration,
    seed: u64,
    out: &Path,
) -> Result<String> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    ajar_core::write_atomic(&out.join("scene.json"), scene.to_json())?;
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

fn render(seed: u64, wide: bool, out: &Path) -> Result<String> {
    let params = GenerateParams {
        wider_designs: wide,
        ..GenerateParams::default()
    };
    let scene = generate(seed, &params);
    let (view, calibration) = sample_view(&scene, seed)?;
    write_view(&scene, &view, &calibration, seed, out)
}

fn show(scene_path: &Path, how: &ajar_sim::UrdfImport, seed: u64, out: &Path) -> Result<String> {
    let urdf = scene_path.extension().and_then(|e| e.to_str()) == Some("urdf");
    // The flags, where given; else the file's own NAME.import.toml, if any.
    let how = &if urdf && *how == ajar_sim::UrdfImport::default() {
        ajar_sim::UrdfImport::beside(scene_path)?
    } else {
        *how
    };
    let (scene, guessed) = if urdf {
        ajar_sim::scene_with_urdf_object_noted(scene_path, how)?
    } else {
        if *how != ajar_sim::UrdfImport::default() {
            anyhow::bail!(
                "--up, --scale and --elevation are for URDF objects; {} is a scene file",
                scene_path.display()
            );
        }
        (Scene::load(scene_path)?, Vec::new())
    };
    let summary = if urdf {
        let guesses: String = guessed
            .iter()
            .map(|g| format!("  guessed: {g}\n"))
            .collect();
        imported(&scene, how) + &guesses
    } else {
        String::new()
    };
    // What was imported is worth seeing even where no view can be placed (every handle out of
    // reach, say).
    let (view, calibration) = sample_view(&scene, seed)
        .map_err(|e| anyhow::anyhow!("{summary}cannot place the robot to look: {e}"))?;
    let written = write_view(&scene, &view, &calibration, seed, out)?;
    Ok(summary + &written)
}

/// What a URDF object became: its unit's box and each front's kind, range and handle, with a
/// warning for what the robot cannot use.
fn imported(scene: &Scene, how: &ajar_sim::UrdfImport) -> String {
    use ajar_sim::{FrontKind, Hinge};
    let mut text = String::new();
    // Where the robot can grasp (the built-in model's lift range at the gripper's height).
    let (low, high) = ajar_sim::handle_height_range(&ajar_robot::StretchModel::builtin());
    let truths = ajar_sim::front_truths(scene, &ajar_sim::initial_joints(scene));
    for unit in &scene.units {
        text += &format!(
            "imported {} (up {}, scale {}): {:.2} m wide, {:.2} m deep, {:.2} m tall, {} fronts\n",
            unit.id,
            match how.up {
                ajar_sim::UpAxis::Z => "z",
                ajar_sim::UpAxis::Y => "y",
            },
            how.scale,
            unit.width,
            unit.depth,
            unit.height,
            unit.fronts.len()
        );
        let textured = unit
            .visuals
            .iter()
            .chain(unit.fronts.iter().flat_map(|f| &f.visuals))
            .filter(|m| m.texture.is_some())
            .count();
        text += &format!(
            "  carcass touches as {}; {} of its meshes textured\n",
            if unit.collision.is_empty() {
                "a box of boards".to_string()
            } else {
                let n = unit.collision.len();
                format!(
                    "{n} box{} from its collision geometry",
                    if n == 1 { "" } else { "es" }
                )
            },
            textured
        );
        for front in &unit.fronts {
            let motion = match (front.kind, front.hinge) {
                (FrontKind::Drawer, _) => {
                    format!("drawer, slides out 0 to {:.2} m", front.joint.upper)
                }
                (_, hinge) => format!(
                    "door hinged {}, opens 0 to {:.0} degrees",
                    match hinge {
                        Some(Hinge::Left) => "left",
                        Some(Hinge::Right) => "right",
                        Some(Hinge::Top) => "top",
                        Some(Hinge::Bottom) => "bottom",
                        None => "nowhere",
                    },
                    front.joint.upper.to_degrees()
                ),
            };
            let handle = front.handle.as_ref().map_or("no handle".to_string(), |h| {
                format!(
                    "{:?} handle {:.2} m long, {:.0} mm thick, at {:.2} across and {:.2} up the panel",
                    h.orientation,
                    h.length,
                    h.diameter * 1000.0,
                    h.u,
                    h.v
                )
                .to_lowercase()
            });
            text += &format!(
                "  {}: {motion}; {:.2} x {:.2} m panel {:.2} m up; {handle}\n",
                front.id, front.width, front.height, front.bottom
            );
            if front.handle.is_none() {
                text += &format!(
                    "  warning: {} has no handle (nothing stands proud of its panel): the robot cannot grasp it\n",
                    front.id
                );
            } else if let Some(t) = truths.iter().find(|t| t.id == front.id) {
                let z = t.handle_room.z;
                if !(low..=high).contains(&z) {
                    text += &format!(
                        "  warning: {}'s handle is {z:.2} m above the floor, outside the {low:.2}-{high:.2} m the gripper reaches: no episode aims at it\n",
                        front.id
                    );
                }
            }
        }
    }
    text
}
