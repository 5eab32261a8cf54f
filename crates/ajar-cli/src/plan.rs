//! `ajar plan` and `ajar bench plan`: whole-body opening plans.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use serde::Serialize;

use ajar_core::Primitive;
use ajar_image::{draw_disc, draw_line, draw_text, RgbImage};
use ajar_planning::benchset;
use ajar_planning::{plan, ArticulationFile, Plan, PlanSettings, Solver};
use ajar_robot::StretchModel;
use ajar_sim::scene::Scene;

use crate::robot::load_model;

/// Planning primitives of a scene file around the robot's start (the scene's room frame is taken
/// as the start frame: a scene used with `ajar plan` is written from where the robot stands).
fn scene_primitives(path: &Path) -> Result<Vec<Primitive>> {
    if path.extension().is_some_and(|e| e == "json") {
        // A plain list of primitives is accepted too.
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        if let Ok(list) = serde_json::from_str::<Vec<Primitive>>(&text) {
            return Ok(list);
        }
    }
    let scene = Scene::load(path)?;
    Ok(ajar_sim::world::planning_scene(
        &scene,
        &[],
        &nalgebra::Point3::origin(),
        50.0,
    ))
}

pub fn run(
    articulation: &Path,
    scene: Option<&Path>,
    urdf: Option<&Path>,
    solver: Solver,
    out: &Path,
) -> Result<String> {
    let model = load_model(urdf)?;
    let text = std::fs::read_to_string(articulation)
        .with_context(|| format!("reading {}", articulation.display()))?;
    let art = ArticulationFile::from_json(&text, &articulation.display().to_string())?;
    let primitives = match scene {
        Some(path) => scene_primitives(path)?,
        None => Vec::new(),
    };
    let settings = PlanSettings {
        solver,
        ..PlanSettings::default()
    };
    let result = plan(&model, &art, &primitives, &settings)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    std::fs::write(
        out.join("plan.json"),
        serde_json::to_string_pretty(&result)? + "\n",
    )
    .with_context(|| format!("writing {}", out.display()))?;
    let picture = draw_plan(&model, &result, &primitives);
    picture.write_png(&out.join("plan.png"))?;
    Ok(format!(
        "{:?} plan: {} of {} waypoints reached ({} in a row) from base ({:.2}, {:.2}, {:.0} deg), {:.2} ms; wrote {}\n",
        solver,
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

/// The 12 edges of a box primitive, projected by `project`.
fn draw_box(
    img: &mut RgbImage,
    pose: &nalgebra::Isometry3<f64>,
    half: &nalgebra::Vector3<f64>,
    project: &dyn Fn(&nalgebra::Point3<f64>) -> (f64, f64),
    colour: [u8; 3],
) {
    let corner = |i: usize| {
        let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
        pose * nalgebra::Point3::new(s(1) * half.x, s(2) * half.y, s(4) * half.z)
    };
    for a in 0..8usize {
        for bit in [1usize, 2, 4] {
            let b = a | bit;
            if b != a {
                draw_line(img, project(&corner(a)), project(&corner(b)), colour, 1);
            }
        }
    }
}

/// Top-down (left) and side (right) views of the robot at the first, middle and last waypoints
/// against the scene, with every waypoint's target.
pub fn draw_plan(model: &StretchModel, result: &Plan, scene: &[Primitive]) -> RgbImage {
    use nalgebra::{Point3, Vector3};
    let (w, h) = (1200usize, 600usize);
    let mut img = RgbImage::new(w, h);
    img.data.iter_mut().for_each(|c| *c = 245);
    let targets: Vec<Point3<f64>> = result
        .waypoints
        .iter()
        .map(|wp| Point3::from(wp.target_base))
        .collect();
    let nav = result.navigation_target;
    let middle = (targets.iter().fold(Vector3::zeros(), |a, p| a + p.coords)
        / targets.len().max(1) as f64
        + Vector3::new(nav.x, nav.y, 0.0))
        / 2.0;
    let scale = 260.0; // pixels per metre
    let top = move |p: &Point3<f64>| {
        (
            300.0 + (p.x - middle.x) * scale,
            300.0 - (p.y - middle.y) * scale,
        )
    };
    // Side view: look along the base's heading at the navigation target (the arm reaches sideways).
    let across = Vector3::new(-nav.yaw.sin(), nav.yaw.cos(), 0.0);
    let side = move |p: &Point3<f64>| {
        (
            900.0 - (p.coords - middle).dot(&across) * scale,
            560.0 - p.z * scale * 0.75,
        )
    };
    for primitive in scene
        .iter()
        .filter(|p| p.name != "floor" && p.name != "wall")
    {
        if let ajar_core::Shape::Box { half_extents } = primitive.shape {
            let colour = if primitive.name.starts_with("target") {
                [200, 80, 60]
            } else {
                [150, 150, 150]
            };
            draw_box(
                &mut img,
                &primitive.frame_from_shape,
                &half_extents,
                &top,
                colour,
            );
            draw_box(
                &mut img,
                &primitive.frame_from_shape,
                &half_extents,
                &side,
                colour,
            );
        }
    }
    draw_line(&mut img, (600.0, 0.0), (600.0, h as f64), [0, 0, 0], 1);
    let n = result.waypoints.len();
    for (k, wp) in result.waypoints.iter().enumerate() {
        if k == 0 || k == n / 2 || k + 1 == n {
            let colour = match (wp.reached, k) {
                (false, _) => [220, 40, 40],
                (true, 0) => [20, 120, 40],
                (true, k) if k + 1 == n => [30, 90, 200],
                _ => [120, 170, 120],
            };
            let s_from_base = wp.q.base().world_from_base();
            for p in model.collision_shapes(&wp.q.configuration()) {
                if let ajar_core::Shape::Box { half_extents } = p.shape {
                    let pose = s_from_base * p.frame_from_shape;
                    draw_box(&mut img, &pose, &half_extents, &top, colour);
                    draw_box(&mut img, &pose, &half_extents, &side, colour);
                }
            }
        }
        let t = Point3::from(wp.target_base);
        let marker = if wp.reached {
            [30, 30, 200]
        } else {
            [220, 40, 40]
        };
        draw_disc(&mut img, top(&t), 3.0, marker);
        draw_disc(&mut img, side(&t), 3.0, marker);
    }
    let start = Point3::new(nav.x, nav.y, 0.0);
    let heading = Point3::new(
        nav.x + 0.3 * nav.yaw.cos(),
        nav.y + 0.3 * nav.yaw.sin(),
        0.0,
    );
    draw_line(&mut img, top(&start), top(&heading), [0, 0, 0], 2);
    draw_text(
        &mut img,
        8,
        8,
        &format!(
            "top view: {} of {} reached ({:?}); first green, middle pale, last blue",
            result.reached_count, n, result.solver
        ),
        [255, 255, 255],
        1,
    );
    draw_text(
        &mut img,
        608,
        8,
        "side view, looking along the base's heading",
        [255, 255, 255],
        1,
    );
    img
}

#[derive(Serialize)]
struct PlanBench {
    n: usize,
    ajar_success_rate: f64,
    baseline_success_rate: f64,
    ajar_median_ms: f64,
    baseline_median_ms: f64,
    ajar_p90_ms: f64,
    baseline_p90_ms: f64,
    ajar_failure_reasons: BTreeMap<String, usize>,
    baseline_failure_reasons: BTreeMap<String, usize>,
    ajar_table_pose_kept: f64,
}

/// One solver over the set: success rate, median and p90 ms, failure reasons, table pose kept.
type SolverRun = (f64, f64, f64, BTreeMap<String, usize>, f64);

fn reason_class(plan: &Plan) -> String {
    let first = plan
        .waypoints
        .iter()
        .filter_map(|w| w.reason.as_deref())
        .next()
        .unwrap_or("none");
    first.split(':').next().unwrap_or("none").to_string()
}

pub fn bench(n: usize, json: bool, skip_baseline: bool) -> Result<String> {
    anyhow::ensure!(n > 0, "--n must be at least 1");
    let model = StretchModel::builtin();
    let cases = benchset::cases(0, n);
    let run = |solver: Solver| -> Result<SolverRun> {
        let settings = PlanSettings {
            solver,
            ..PlanSettings::default()
        };
        let mut times = Vec::with_capacity(n);
        let mut successes = 0;
        let mut kept = 0;
        let mut reasons = BTreeMap::new();
        for case in &cases {
            let start = Instant::now();
            let result = plan(&model, &case.articulation, &case.scene, &settings)?;
            times.push(start.elapsed().as_secs_f64() * 1e3);
            if result.success() {
                successes += 1;
            } else {
                *reasons.entry(reason_class(&result)).or_insert(0) += 1;
            }
            kept += usize::from(result.table_target_used);
        }
        times.sort_by(f64::total_cmp);
        Ok((
            successes as f64 / n as f64,
            times[n / 2],
            times[(n * 9 / 10).min(n - 1)],
            reasons,
            kept as f64 / n as f64,
        ))
    };
    let (a_rate, a_ms, a_p90, a_reasons, a_kept) = run(Solver::Ajar)?;
    let (b_rate, b_ms, b_p90, b_reasons, _) = if skip_baseline {
        (f64::NAN, f64::NAN, f64::NAN, BTreeMap::new(), 0.0)
    } else {
        run(Solver::Baseline)?
    };
    let result = PlanBench {
        n,
        ajar_success_rate: a_rate,
        baseline_success_rate: b_rate,
        ajar_median_ms: a_ms,
        baseline_median_ms: b_ms,
        ajar_p90_ms: a_p90,
        baseline_p90_ms: b_p90,
        ajar_failure_reasons: a_reasons,
        baseline_failure_reasons: b_reasons,
        ajar_table_pose_kept: a_kept,
    };
    if json {
        return Ok(serde_json::to_string(&result)? + "\n");
    }
    Ok(format!(
        "{n} articulations: ajar {:.1}% success, {:.3} ms median, {:.2} ms p90 (table pose kept {:.0}%), failures {:?}\n\
         baseline {:.1}% success, {:.3} ms median, {:.2} ms p90, failures {:?}\n",
        100.0 * result.ajar_success_rate,
        result.ajar_median_ms,
        result.ajar_p90_ms,
        100.0 * result.ajar_table_pose_kept,
        result.ajar_failure_reasons,
        100.0 * result.baseline_success_rate,
        result.baseline_median_ms,
        result.baseline_p90_ms,
        result.baseline_failure_reasons
    ))
}
