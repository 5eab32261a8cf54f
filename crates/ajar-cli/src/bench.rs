//! `ajar bench ...`: speed (and, for lifting and planning, accuracy) figures measured on this
//! machine. The planning and lifting benchmarks themselves live with what they measure
//! (`ajar_planning::benchset`, `ajar_perception::bench` on `ajar_eval`'s simulated views).

use std::collections::BTreeMap;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use serde::Serialize;

use ajar_perception::{lift_plane_quad, LiftSettings};
use ajar_planning::Solver;
use ajar_planning::SolverFigures;
use ajar_robot::StretchModel;

use crate::common::load_detector;

/// What `ajar bench` was asked.
#[derive(clap::Args)]
pub(crate) struct BenchArgs {
    #[command(subcommand)]
    command: BenchCommand,
}

#[derive(clap::Subcommand)]
enum BenchCommand {
    /// Frames per second of a 640x480 RGB-D render of a kitchen.
    Sim {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Frames to time.
        #[arg(long, default_value_t = 60)]
        frames: usize,
    },
    /// Median time of the detector plus lifting on 640x480 simulated frames.
    Perceive {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Frames to time.
        #[arg(long, default_value_t = 30)]
        frames: usize,
        /// Weights file; default: the shipped model.
        #[arg(long)]
        model: Option<PathBuf>,
    },
    /// Median time of the robot's own map per 640x480 depth frame: a first look into an empty
    /// map, a second look updating it (carving what it sees through), and the planner's boxes.
    Map {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Frames to time.
        #[arg(long, default_value_t = 30)]
        frames: usize,
    },
    /// Accuracy of lifting (ours and the authors') on simulated views, and its speed.
    Lift {
        /// Number of views.
        #[arg(long, default_value_t = 500)]
        n: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Success rate and median plan time of both solvers on the seeded benchmark set.
    Plan {
        /// Number of articulations.
        #[arg(long, default_value_t = 1000)]
        n: usize,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Run ours only (the baseline can take minutes).
        #[arg(long)]
        skip_baseline: bool,
    },
    /// Median time of grasp-centre FK plus the whole-body Jacobian (built-in and URDF-loaded).
    Robot {
        /// URDF for the URDF-loaded measurement; default: the official file from ../shared if
        /// found, else the built-in model exported to URDF and read back.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Number of timed batches per figure (the median is over these).
        #[arg(long, default_value_t = 301)]
        samples: usize,
    },
}

/// Runs `ajar bench ...`.
pub(crate) fn run(args: BenchArgs) -> Result<String> {
    match args.command {
        BenchCommand::Sim { json, frames } => sim(json, frames),
        BenchCommand::Perceive {
            json,
            frames,
            model,
        } => perceive(frames, json, model.as_deref()),
        BenchCommand::Map { json, frames } => map(frames, json),
        BenchCommand::Lift { n, json } => lift(n, json),
        BenchCommand::Plan {
            n,
            json,
            skip_baseline,
        } => plan(n, json, skip_baseline),
        BenchCommand::Robot {
            urdf,
            json,
            samples,
        } => robot(urdf.as_deref(), json, samples),
    }
}

/// The median ([`ajar_core::median`]: the mean of the two middle values of an even
/// count), NaN for none.
fn median(v: &[f64]) -> f64 {
    ajar_core::median(v).unwrap_or(f64::NAN)
}

#[derive(Serialize)]
struct RobotBench {
    fk_jacobian_median_us: f64,
    fk_jacobian_urdf_median_us: f64,
    camera_pose_median_us: f64,
    link_poses_median_us: f64,
    urdf_model: String,
}

fn official_urdf() -> Option<PathBuf> {
    let relative =
        "robots/stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_dex_wrist.urdf";
    [PathBuf::from("../shared"), PathBuf::from("shared")]
        .into_iter()
        .map(|dir| dir.join(relative))
        .find(|p| p.is_file())
}

/// `ajar bench robot`: grasp-centre FK with the whole-body Jacobian, the camera pose and every
/// link's pose, built-in and URDF-loaded (timed by `ajar_robot::bench`).
fn robot(urdf: Option<&Path>, json: bool, samples: usize) -> Result<String> {
    anyhow::ensure!(samples > 0, "--samples must be at least 1");
    let builtin = StretchModel::builtin();
    let urdf_model = match urdf.map(Path::to_path_buf).or_else(official_urdf) {
        Some(path) => StretchModel::from_urdf_file(&path)?,
        None => StretchModel::from_urdf_str(
            &ajar_robot::write_urdf(builtin.tree()),
            "built-in model exported to URDF",
        )?,
    };
    let times = ajar_robot::time_kinematics(&builtin, &urdf_model, samples);
    let result = RobotBench {
        fk_jacobian_median_us: times.fk_jacobian_us,
        fk_jacobian_urdf_median_us: times.fk_jacobian_urdf_us,
        camera_pose_median_us: times.camera_pose_us,
        link_poses_median_us: times.link_poses_us,
        urdf_model: urdf_model.source().to_string(),
    };
    if json {
        return Ok(serde_json::to_string(&result)? + "\n");
    }
    Ok(format!(
        "grasp-centre FK + whole-body Jacobian, built-in model: {:.3} µs median\n\
         grasp-centre FK + whole-body Jacobian, URDF-loaded ({}): {:.3} µs median\n\
         camera pose at a head pan/tilt: {:.3} µs median\n\
         all {} link poses: {:.3} µs median\n",
        result.fk_jacobian_median_us,
        result.urdf_model,
        result.fk_jacobian_urdf_median_us,
        result.camera_pose_median_us,
        builtin.tree().links().len(),
        result.link_poses_median_us
    ))
}

#[derive(Serialize)]
struct SimBench {
    render_fps: f64,
    physics_realtime_factor: f64,
    physics_fronts: usize,
    physics_step_us_median: f64,
    render_ms_median: f64,
    sensor_ms_median: f64,
    triangles_scene_solids: usize,
    threads: usize,
}

/// `ajar bench sim`: the renderer, the sensor and physics on a kitchen.
fn sim(json: bool, frames: usize) -> Result<String> {
    use ajar_sim::{
        capture, generate, render, Environment, GenerateParams, RenderSettings, SensorNoise,
    };
    anyhow::ensure!(frames > 0, "--frames must be at least 1");
    let scene = generate(
        1,
        &GenerateParams {
            environment: Some(Environment::Kitchen),
            ..Default::default()
        },
    );
    let (view, _) = ajar_sim::sample_view(&scene, 1)?;
    let solids = view.solids.clone();
    let mut render_ms = Vec::with_capacity(frames);
    let mut sensor_ms = Vec::with_capacity(frames);
    for frame in 0..frames {
        let start = Instant::now();
        let rendered = render(
            &solids,
            &scene.lights,
            &view.intrinsics,
            &view.room_from_camera,
            &RenderSettings::default(),
        );
        render_ms.push(start.elapsed().as_secs_f64() * 1e3);
        let start = Instant::now();
        black_box(capture(
            &rendered,
            &solids,
            &SensorNoise::REALISTIC,
            frame as u64,
        ));
        sensor_ms.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let (r, s) = (median(&render_ms), median(&sensor_ms));

    // Physics: the arm pushes a closed drawer (guarded, so it stops on contact and pushes again).
    use ajar_robot::{DriverJoint, JointGoal, Robot};
    let (mut robot, _) = ajar_sim::pushing_benchmark(3)?;
    let fronts = robot.physics.state.len();
    let start = Instant::now();
    let simulated_start = robot.physics.time_s;
    let arm = robot.physics.joints.arm;
    for _ in 0..4 {
        robot.move_joints(
            &[JointGoal::to(DriverJoint::Arm, arm + 0.1).guarded(60.0)],
            std::time::Duration::from_secs(2),
        )?;
        robot.move_joints(
            &[JointGoal::to(DriverJoint::Arm, arm)],
            std::time::Duration::from_secs(2),
        )?;
    }
    let wall = start.elapsed().as_secs_f64();
    let simulated = robot.physics.time_s - simulated_start;
    let result = SimBench {
        render_fps: 1e3 / (r + s),
        physics_realtime_factor: simulated / wall,
        physics_fronts: fronts,
        physics_step_us_median: wall / (simulated / robot.physics.params.dt) * 1e6,
        render_ms_median: r,
        sensor_ms_median: s,
        triangles_scene_solids: solids.len(),
        threads: rayon::current_num_threads(),
    };
    if json {
        return Ok(serde_json::to_string(&result)? + "\n");
    }
    Ok(format!(
        "640x480 RGB-D of a kitchen ({} solids, {} threads): render {:.2} ms + sensor {:.2} ms median = {:.1} frames/s\n\
         physics, kitchen with {} fronts, arm pushing a drawer: {:.1} x real time ({:.1} us per 1 ms step)\n",
        result.triangles_scene_solids,
        result.threads,
        r,
        s,
        result.render_fps,
        result.physics_fronts,
        result.physics_realtime_factor,
        result.physics_step_us_median
    ))
}

/// `ajar bench perceive`: the detector plus lifting of every accepted detection, per 640x480
/// frame, on held-out simulated views (seeds from 1,000,000).
fn perceive(frames: usize, json: bool, model: Option<&Path>) -> Result<String> {
    anyhow::ensure!(frames > 0, "--frames must be at least 1");
    let (detector, device, name) = load_detector(model)?;
    let mut detect_ms = Vec::new();
    let mut total_ms = Vec::new();
    let mut lifted_per_frame = Vec::new();
    let mut views = held_out_views(500_000);
    // One untimed frame first: the first pass allocates.
    let mut warm = true;
    while total_ms.len() < frames {
        let Some(view) = views.next() else {
            break;
        };
        let k = &view.intrinsics;
        let (w, h) = (k.width as usize, k.height as usize);
        let start = Instant::now();
        let dets = ajar_detector::detect_raw_frame(&detector, &view.rgb, w, h, &device);
        let detected = start.elapsed().as_secs_f64() * 1e3;
        let lifted = dets
            .iter()
            .filter(|d| lift_plane_quad(&[&view.depth_mm], k, d, &LiftSettings::default()).is_ok())
            .count();
        let total = start.elapsed().as_secs_f64() * 1e3;
        if std::mem::take(&mut warm) {
            continue;
        }
        detect_ms.push(detected);
        total_ms.push(total);
        lifted_per_frame.push(lifted as f64);
    }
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

/// Held-out simulated views (seeds from 1,000,000 + `offset` + 1), skipping seeds that give no
/// view.
fn held_out_views(offset: u64) -> impl Iterator<Item = ajar_sim::View> {
    (ajar_sim::EVALUATION_SEEDS_FROM + offset + 1..)
        .filter_map(|seed| ajar_sim::dataset_view(seed).ok())
}

/// `ajar bench map`: the robot's own map on held-out simulated views (seeds from 1,000,000).
fn map(frames: usize, json: bool) -> Result<String> {
    use ajar_perception::{MapSettings, WorldMap};
    anyhow::ensure!(frames > 0, "--frames must be at least 1");
    let (mut first_ms, mut update_ms, mut boxes_ms) = (Vec::new(), Vec::new(), Vec::new());
    let (mut voxels, mut boxes) = (Vec::new(), Vec::new());
    for view in held_out_views(600_000).take(frames) {
        let k = &view.intrinsics;
        let camera = view.room_from_camera;
        // The base under the camera, facing where it looks.
        let forward = camera.rotation * nalgebra::Vector3::z();
        let base = ajar_core::BasePose::new(
            camera.translation.x,
            camera.translation.y,
            forward.y.atan2(forward.x),
        );
        let mut map = WorldMap::new(MapSettings::default());
        let start = Instant::now();
        map.integrate(&view.depth_mm, k, &camera, &[])?;
        first_ms.push(start.elapsed().as_secs_f64() * 1e3);
        let start = Instant::now();
        map.integrate(&view.depth_mm, k, &camera, &[])?;
        update_ms.push(start.elapsed().as_secs_f64() * 1e3);
        let start = Instant::now();
        let planned = map.primitives_in(&base.world_from_base().inverse(), 3.0, None);
        boxes_ms.push(start.elapsed().as_secs_f64() * 1e3);
        voxels.push(map.occupied() as f64);
        boxes.push(planned.len() as f64);
    }
    let value = serde_json::json!({
        "frames": frames,
        "width": 640,
        "height": 480,
        "first_look_ms_median": median(&first_ms),
        "update_ms_median": median(&update_ms),
        "boxes_ms_median": median(&boxes_ms),
        "voxels_median": median(&voxels),
        "boxes_median": median(&boxes),
    });
    if json {
        return Ok(serde_json::to_string_pretty(&value)? + "\n");
    }
    Ok(format!(
        "{frames} held-out 640x480 depth frames: first look {:.1} ms, update {:.1} ms, planner's boxes {:.1} ms median ({} voxels, {} boxes)\n",
        median(&first_ms),
        median(&update_ms),
        median(&boxes_ms),
        median(&voxels),
        median(&boxes)
    ))
}

/// `ajar bench lift`: lifting's accuracy and speed on simulated views.
fn lift(n: usize, json: bool) -> Result<String> {
    let bench = ajar_eval::lift_benchmark(n)?;
    if json {
        return Ok(serde_json::to_string(&bench.to_json())? + "\n");
    }
    Ok(bench.to_text())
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

/// `ajar bench plan`: both solvers (or ours only) on the first `n` cases of the benchmark set.
fn plan(n: usize, json: bool, skip_baseline: bool) -> Result<String> {
    anyhow::ensure!(n > 0, "--n must be at least 1");
    let model = StretchModel::builtin();
    let cases = ajar_planning::bench_cases(0, n);
    let ours = ajar_planning::measure_solver(&model, &cases, Solver::SeqIkCollisionAware)?;
    let baseline = if skip_baseline {
        SolverFigures {
            success_rate: f64::NAN,
            median_ms: f64::NAN,
            p90_ms: f64::NAN,
            failure_reasons: BTreeMap::new(),
            table_pose_kept: 0.0,
        }
    } else {
        ajar_planning::measure_solver(&model, &cases, Solver::Baseline)?
    };
    let result = PlanBench {
        n,
        ajar_success_rate: ours.success_rate,
        baseline_success_rate: baseline.success_rate,
        ajar_median_ms: ours.median_ms,
        baseline_median_ms: baseline.median_ms,
        ajar_p90_ms: ours.p90_ms,
        baseline_p90_ms: baseline.p90_ms,
        ajar_failure_reasons: ours.failure_reasons,
        baseline_failure_reasons: baseline.failure_reasons,
        ajar_table_pose_kept: ours.table_pose_kept,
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
