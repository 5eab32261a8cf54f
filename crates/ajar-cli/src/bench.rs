//! `ajar bench ...`: speed figures measured on this machine.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use serde::Serialize;

use ajar_core::BasePose;
use ajar_robot::{Configuration, StretchModel};

/// Median over `samples` batches of the per-call time (µs) of `f(i)`.
pub fn median_us(samples: usize, batch: usize, mut f: impl FnMut(usize)) -> f64 {
    let mut times: Vec<f64> = (0..samples)
        .map(|s| {
            let start = Instant::now();
            for k in 0..batch {
                f(s * batch + k);
            }
            start.elapsed().as_secs_f64() * 1e6 / batch as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

fn random_inputs(model: &StretchModel, n: usize) -> Vec<(BasePose, Configuration)> {
    let mut rng = StdRng::seed_from_u64(7);
    (0..n)
        .map(|_| {
            let mut q = Configuration::default();
            for info in model.joints().iter().filter(|i| i.present) {
                q.set(
                    info.joint,
                    rng.random_range(info.limits.lower..=info.limits.upper),
                );
            }
            let base = BasePose::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
                rng.random_range(-3.1..3.1),
            );
            (base, q)
        })
        .collect()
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

pub fn robot(urdf: Option<&Path>, json: bool, samples: usize) -> Result<String> {
    anyhow::ensure!(samples > 0, "--samples must be at least 1");
    let builtin = StretchModel::builtin();
    let urdf_model = match urdf.map(Path::to_path_buf).or_else(official_urdf) {
        Some(path) => StretchModel::from_urdf_file(&path)?,
        None => StretchModel::from_urdf_str(
            &ajar_robot::urdf::write_urdf(builtin.tree()),
            "built-in model exported to URDF",
        )?,
    };
    let inputs = random_inputs(&builtin, 1024);
    let fk_jacobian = |model: &StretchModel| {
        median_us(samples, 2000, |i| {
            let (base, q) = &inputs[i & 1023];
            black_box(model.grasp_center_whole_body(black_box(base), black_box(q)));
        })
    };
    let result = RobotBench {
        fk_jacobian_median_us: fk_jacobian(&builtin),
        fk_jacobian_urdf_median_us: fk_jacobian(&urdf_model),
        camera_pose_median_us: median_us(samples, 2000, |i| {
            let (_, q) = &inputs[i & 1023];
            black_box(builtin.base_from_camera(black_box(q.head_pan), black_box(q.head_tilt)));
        }),
        link_poses_median_us: median_us(samples, 200, |i| {
            let (_, q) = &inputs[i & 1023];
            black_box(builtin.link_poses(black_box(q)));
        }),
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

pub fn sim(json: bool, frames: usize) -> Result<String> {
    use ajar_sim::camera::{capture, SensorNoise};
    use ajar_sim::generate::{generate, GenerateParams};
    use ajar_sim::render::{render, RenderSettings};
    use ajar_sim::scene::Environment;
    anyhow::ensure!(frames > 0, "--frames must be at least 1");
    let scene = generate(
        1,
        &GenerateParams {
            environment: Some(Environment::Kitchen),
            ..Default::default()
        },
    );
    let (view, _) = ajar_sim::view::sample_view(&scene, 1)?;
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
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (r, s) = (median(&mut render_ms), median(&mut sensor_ms));

    // Physics: the arm pushes a closed drawer (guarded, so it stops on contact and pushes again).
    use ajar_robot::{DriverJoint, JointGoal, Robot};
    let (mut robot, _) = ajar_sim::sim_robot::pushing_benchmark(3)?;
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
