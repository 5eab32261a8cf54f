//! The planning benchmark: seeded random articulations in front of a wall of cabinets.
//!
//! Each case: a wall at y = 0 of a local room frame with a run of cabinets 0.55 m deep in front of
//! it; the target front is a drawer or a door hinged left or right, handle 0.1-1.1 m high, door
//! radius 0.2-0.6 m, handle horizontal or vertical; the robot starts about 1.5 m away at a random
//! yaw. Everything is expressed in the robot's start frame, as perception would deliver it, with
//! the scene's primitives named so the planner can find and move the target front.
//! [`measure`] plans a set of cases with one solver: success, time and failure reasons.

use std::collections::BTreeMap;
use std::time::Instant;

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use ajar_core::{median, quantile};
use ajar_core::{
    Articulation, ArticulationKind, BasePose, HandleOrientation, HingeAxis, Primitive, Result,
    Shape,
};
use ajar_robot::StretchModel;

use crate::plan::{plan, Plan, PlanSettings, Solver};

/// One benchmark case.
#[derive(Debug, Clone)]
pub struct Case {
    /// Seed it came from.
    pub seed: u64,
    /// Target (start frame).
    pub articulation: Articulation,
    /// Scene (start frame).
    pub scene: Vec<Primitive>,
}

fn cuboid(name: &str, centre: Vector3<f64>, size: Vector3<f64>) -> Primitive {
    Primitive {
        name: name.into(),
        shape: Shape::Box {
            half_extents: size / 2.0,
        },
        frame_from_shape: Isometry3::translation(centre.x, centre.y, centre.z),
    }
}

/// The case for `seed`.
pub fn case(seed: u64) -> Case {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x706c_616e);
    let kind = match rng.random_range(0..3) {
        0 => ArticulationKind::Drawer,
        1 => ArticulationKind::LeftHinged,
        _ => ArticulationKind::RightHinged,
    };
    let orientation = if rng.random_bool(0.5) {
        HandleOrientation::Horizontal
    } else {
        HandleOrientation::Vertical
    };
    let height: f64 = rng.random_range(0.1..1.1);
    let depth = 0.55;
    let thickness = 0.02;
    let standoff = rng.random_range(0.025..0.045);
    let face_y = depth + thickness; // outer face of the fronts
    let handle = Point3::new(0.0, face_y + standoff, height);
    let mut scene = vec![
        cuboid(
            "wall",
            Vector3::new(0.0, -0.05, 1.3),
            Vector3::new(8.0, 0.1, 2.6),
        ),
        cuboid(
            "floor",
            Vector3::new(0.0, 1.5, -0.05),
            Vector3::new(8.0, 6.0, 0.1),
        ),
    ];
    // Carcasses to both sides and behind the target (their tops a little above the handle).
    let top = (height + rng.random_range(0.15..0.4)).max(0.3);
    let bottom = if height > 0.95 {
        (height - 0.45).max(0.0)
    } else {
        0.0
    };
    let (front_width, front_height, radius) = match kind {
        ArticulationKind::Drawer => (
            rng.random_range(0.35..0.8),
            rng.random_range(0.12..0.3),
            None,
        ),
        _ => {
            let r = rng.random_range(0.2..0.6);
            (r + 0.04, rng.random_range(0.45..0.85), Some(r))
        }
    };
    scene.push(cuboid(
        "carcass",
        Vector3::new(0.0, depth / 2.0, (top + bottom) / 2.0),
        Vector3::new(3.0, depth, top - bottom),
    ));
    // The front: a drawer centred on its handle; a door from its hinge edge to past the handle.
    let (centre_x, axis) = match kind {
        ArticulationKind::Drawer => (0.0, None),
        // Facing the front (looking along -y), the viewer's left is +x.
        ArticulationKind::LeftHinged => {
            let r = radius.unwrap_or(0.3);
            (
                r - front_width / 2.0 + 0.02,
                Some(Point3::new(r, face_y, 0.0)),
            )
        }
        _ => {
            let r = radius.unwrap_or(0.3);
            (
                -(r - front_width / 2.0 + 0.02),
                Some(Point3::new(-r, face_y, 0.0)),
            )
        }
    };
    let front_z = (height - front_height / 2.0).max(bottom) + front_height / 2.0;
    scene.push(cuboid(
        "target",
        Vector3::new(centre_x, depth + thickness / 2.0, front_z),
        Vector3::new(front_width, thickness, front_height),
    ));
    let bar = match orientation {
        HandleOrientation::Horizontal => Vector3::new(0.16, 0.012, 0.012),
        _ => Vector3::new(0.012, 0.012, 0.16),
    };
    scene.push(cuboid("target/handle", handle.coords, bar));
    scene.push(cuboid(
        "target/handle",
        Vector3::new(0.0, face_y + standoff / 2.0, height),
        Vector3::new(0.01, standoff, 0.01),
    ));
    // Neighbouring closed fronts.
    for side in [-1.0, 1.0] {
        let x = centre_x + side * (front_width / 2.0 + 0.25);
        scene.push(cuboid(
            "neighbour",
            Vector3::new(x, depth + thickness / 2.0, front_z),
            Vector3::new(0.48, thickness, front_height),
        ));
    }
    // The robot ~1.5 m away at a random yaw (room frame), then everything in its start frame.
    let angle: f64 = rng.random_range(-0.6..0.6);
    let distance = 1.5 + rng.random_range(-0.1..0.1);
    let start = BasePose::new(
        distance * angle.sin(),
        face_y + distance * angle.cos(),
        rng.random_range(-3.1..3.1),
    );
    let start_from_room = start.world_from_base().inverse();
    let articulation_room = Articulation {
        frame: "room".into(),
        kind,
        handle_position: handle,
        handle_orientation: orientation,
        surface_normal: Vector3::y_axis(),
        hinge_axis: axis.map(|point| HingeAxis {
            point,
            direction: Vector3::z_axis(),
        }),
        radius,
    };
    let articulation = articulation_room.transformed(&start_from_room, "base_link");
    let scene = scene
        .into_iter()
        .map(|p| Primitive {
            frame_from_shape: start_from_room * p.frame_from_shape,
            ..p
        })
        .collect();
    Case {
        seed,
        articulation,
        scene,
    }
}

/// Cases `first..first + n`.
pub fn cases(first: u64, n: usize) -> Vec<Case> {
    (first..first + n as u64).map(case).collect()
}

/// One solver over a set of cases, as `ajar bench plan` reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverFigures {
    /// Share of cases planned successfully.
    pub success_rate: f64,
    /// Median plan time (ms).
    pub median_ms: f64,
    /// 90th percentile of the plan time (ms).
    pub p90_ms: f64,
    /// Failed cases by the class of their first waypoint's reason (before any `:`).
    pub failure_reasons: BTreeMap<String, usize>,
    /// Share of cases where the table's base pose was kept.
    pub table_pose_kept: f64,
}

/// The class of a plan's first reason (`none` when no waypoint gives one).
fn reason_class(plan: &Plan) -> String {
    let first = plan
        .waypoints
        .iter()
        .filter_map(|w| w.reason.as_deref())
        .next()
        .unwrap_or("none");
    first.split(':').next().unwrap_or("none").to_string()
}

/// Plans every case (at least one) with `solver`, timing each.
pub fn measure(model: &StretchModel, cases: &[Case], solver: Solver) -> Result<SolverFigures> {
    let n = cases.len();
    let mut settings = PlanSettings {
        solver,
        ..PlanSettings::default()
    };
    // Judged as ajar's plans are: the benchmark measures what the solver reaches.
    settings.baseline.as_released = false;
    let mut times = Vec::with_capacity(n);
    let mut successes = 0;
    let mut kept = 0;
    let mut reasons = BTreeMap::new();
    for case in cases {
        let start = Instant::now();
        let result = plan(model, &case.articulation, &case.scene, &settings)?;
        times.push(start.elapsed().as_secs_f64() * 1e3);
        if result.success() {
            successes += 1;
        } else {
            *reasons.entry(reason_class(&result)).or_insert(0) += 1;
        }
        kept += usize::from(result.table_target_used);
    }
    Ok(SolverFigures {
        success_rate: successes as f64 / n as f64,
        median_ms: median(&times).unwrap_or(f64::NAN),
        p90_ms: quantile(&times, 0.9).unwrap_or(f64::NAN),
        failure_reasons: reasons,
        table_pose_kept: kept as f64 / n as f64,
    })
}
