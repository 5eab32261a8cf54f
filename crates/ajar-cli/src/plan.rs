//! `ajar plan`: a whole-body opening plan for an articulation, as plan.json and plan.png.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use ajar_core::Primitive;
use ajar_eval::draw_plan;
use ajar_planning::{plan, ArticulationFile, PlanSettings, Solver};
use ajar_sim::Scene;

use crate::common::{choice, load_robot_model};

/// What `ajar plan` was asked.
#[derive(clap::Args)]
pub(crate) struct PlanArgs {
    /// Articulation JSON (base frame = base_link where the robot stands now).
    #[arg(long)]
    articulation: PathBuf,
    /// Planning scene: a scene file (JSON, TOML, URDF; its room frame taken as the start
    /// frame) or a JSON list of primitives.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// A Stretch URDF; default: built-in model.
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// `ajar` (ours) or `baseline` (the authors' recipe).
    #[arg(long, default_value = "ajar", value_parser = choice::<Solver>("solver"))]
    solver: Solver,
    /// Output folder for plan.json and plan.png.
    #[arg(long)]
    out: PathBuf,
}

/// Planning primitives of a scene file around the robot's start (the scene's room frame is taken
/// as the start frame: a scene used with `ajar plan` is written from where the robot stands).
fn scene_primitives(path: &Path) -> Result<Vec<Primitive>> {
    if path.extension().is_some_and(|e| e == "json") {
        // A plain list of primitives is accepted too.
        let text = ajar_core::read_text(path, ajar_core::MAX_TEXT_BYTES)?;
        if let Ok(list) = serde_json::from_str::<Vec<Primitive>>(&text) {
            let input = path.display().to_string();
            for p in &list {
                p.validate(&input)?;
            }
            return Ok(list);
        }
    }
    let scene = Scene::load(path)?;
    Ok(ajar_sim::planning_scene(
        &scene,
        &[],
        &nalgebra::Point3::origin(),
        50.0,
    ))
}

/// Runs `ajar plan`.
pub(crate) fn run(args: PlanArgs) -> Result<String> {
    let PlanArgs {
        articulation,
        scene,
        urdf,
        solver,
        out,
    } = args;
    let (articulation, out) = (articulation.as_path(), out.as_path());
    let model = load_robot_model(urdf.as_deref())?;
    let text = ajar_core::read_text(articulation, ajar_core::MAX_TEXT_BYTES)?;
    let art = ArticulationFile::from_json(&text, &articulation.display().to_string())?;
    let primitives = match scene.as_deref() {
        Some(path) => scene_primitives(path)?,
        None => Vec::new(),
    };
    let settings = PlanSettings {
        solver,
        ..PlanSettings::default()
    };
    let result = plan(&model, &art, &primitives, &settings)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    ajar_core::write_atomic(
        &out.join("plan.json"),
        serde_json::to_string_pretty(&result)? + "\n",
    )?;
    let picture = draw_plan(&model, &result, &primitives);
    picture.write_png(&out.join("plan.png"))?;
    Ok(format!(
        "{} plan: {} of {} waypoints reached ({} in a row) from base ({:.2}, {:.2}, {:.0} deg), {:.2} ms; wrote {}\n",
        solver.title(),
        result.reached_count,
        result.waypoints.len(),
        result.executable_count,
        result.navigation_target.x,
        result.navigation_target.y,
        result.navigation_target.yaw.to_degrees(),
        result.plan_ms,
        out.display()
    ))
}
