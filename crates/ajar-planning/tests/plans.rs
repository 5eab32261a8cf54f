//! Plans on the benchmark set, checked independently of the solver.

use ajar_core::distance_to_point;
use ajar_core::{Articulation, ArticulationKind, HandleOrientation, Shape};
use ajar_planning::{plan, ArticulationFile, PlanSettings, Solver};
use ajar_robot::StretchModel;
use nalgebra::{Point3, Vector3};

const GRIPPER: [&str; 5] = [
    "link_straight_gripper",
    "link_gripper_finger_left",
    "link_gripper_finger_right",
    "link_gripper_fingertip_left",
    "link_gripper_fingertip_right",
];

#[test]
fn reached_waypoints_meet_their_targets_inside_the_limits() {
    let model = StretchModel::builtin();
    let mut successes = 0;
    for case in ajar_planning::bench_cases(100, 40) {
        let result = plan(
            &model,
            &case.articulation,
            &case.scene,
            &PlanSettings::default(),
        )
        .unwrap();
        let targets =
            ajar_planning::end_effector_targets(&case.articulation, &Default::default()).unwrap();
        for (k, w) in result
            .waypoints
            .iter()
            .enumerate()
            .filter(|(_, w)| w.reached)
        {
            let q = w.q.configuration();
            model
                .check_limits(&q)
                .unwrap_or_else(|e| panic!("seed {} waypoint {k}: {e}", case.seed));
            let (pose, _) = model.grasp_center_whole_body(&w.q.base(), &q);
            let error = (pose.translation.vector - Vector3::from(w.target_base)).norm();
            assert!(error < 0.005, "seed {} waypoint {k}: {error} m", case.seed);
            // The gripper points along the waypoint's approach within 3 degrees of yaw (it may
            // pitch to reach a handle out of level reach).
            let approach = pose.rotation * Vector3::x();
            let yaw =
                approach.y.atan2(approach.x) - targets[k].approach.y.atan2(targets[k].approach.x);
            let yaw = (yaw + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(
                yaw.abs() < 3f64.to_radians(),
                "seed {} waypoint {k}: yaw off {yaw}",
                case.seed
            );
        }
        successes += usize::from(result.success());
    }
    assert!(successes >= 37, "only {successes} of 40 plans succeeded");
}

/// Points filling each collision box of the robot on a 1 cm grid (an independent check of the
/// sphere model the planner uses).
fn volume_points(
    model: &StretchModel,
    w: &ajar_planning::WaypointResult,
) -> Vec<(String, Point3<f64>)> {
    let s_from_base = w.q.base().world_from_base();
    let mut out = Vec::new();
    for p in model.collision_shapes(&w.q.configuration()) {
        let Shape::Box { half_extents: h } = p.shape else {
            continue;
        };
        let n = h.map(|e| ((2.0 * e / 0.01).ceil() as usize).max(1));
        for i in 0..=n.x {
            for j in 0..=n.y {
                for k in 0..=n.z {
                    let f = |c: usize, n: usize, e: f64| -e + 2.0 * e * c as f64 / n as f64;
                    let local = Point3::new(f(i, n.x, h.x), f(j, n.y, h.y), f(k, n.z, h.z));
                    out.push((p.name.clone(), s_from_base * (p.frame_from_shape * local)));
                }
            }
        }
    }
    out
}

#[test]
fn no_waypoint_reported_collision_free_intersects_the_scene() {
    let model = StretchModel::builtin();
    let mut checked = 0;
    for case in ajar_planning::bench_cases(300, 12) {
        let result = plan(
            &model,
            &case.articulation,
            &case.scene,
            &PlanSettings::default(),
        )
        .unwrap();
        for w in result.waypoints.iter().filter(|w| w.collision_free) {
            // The scene at this waypoint: the target front turned or slid by its opening.
            let moved = match (case.articulation.kind, case.articulation.hinge_axis) {
                (ArticulationKind::Drawer, _) => {
                    let d = case.articulation.surface_normal.into_inner() * w.opening;
                    nalgebra::Isometry3::translation(d.x, d.y, d.z)
                }
                (_, Some(axis)) => {
                    let r = case.articulation.handle_position - axis.point;
                    let sense = if axis
                        .direction
                        .cross(&r)
                        .dot(&case.articulation.surface_normal)
                        >= 0.0
                    {
                        1.0
                    } else {
                        -1.0
                    };
                    let turn = nalgebra::UnitQuaternion::from_axis_angle(
                        &nalgebra::Unit::new_normalize(axis.direction.into_inner() * sense),
                        w.opening,
                    );
                    nalgebra::Isometry3::from_parts(
                        nalgebra::Translation3::from(axis.point.coords),
                        turn,
                    ) * nalgebra::Isometry3::translation(
                        -axis.point.x,
                        -axis.point.y,
                        -axis.point.z,
                    )
                }
                _ => nalgebra::Isometry3::identity(),
            };
            for (link, point) in volume_points(&model, w) {
                for p in case.scene.iter().filter(|p| p.name != "floor") {
                    let target = p.name.starts_with("target");
                    if target && p.name.ends_with("handle") && GRIPPER.contains(&link.as_str()) {
                        continue;
                    }
                    let pose = if target {
                        moved * p.frame_from_shape
                    } else {
                        p.frame_from_shape
                    };
                    let (d, _, _) = distance_to_point(&p.shape, &pose, &point);
                    // The fingers may press 1 cm into the target's panel (foam pads, the planner's
                    // allowance); nothing else may enter anything.
                    let allowed = if target && GRIPPER.contains(&link.as_str()) {
                        -0.01
                    } else {
                        0.0
                    };
                    assert!(
                        d >= allowed - 1e-9,
                        "seed {}: {link} inside {} by {:.1} mm",
                        case.seed,
                        p.name,
                        -d * 1e3
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(
        checked > 80,
        "only {checked} collision-free waypoints checked"
    );
}

#[test]
fn an_unreachable_handle_fails_clearly() {
    let model = StretchModel::builtin();
    let far = ArticulationFile {
        kind: ArticulationKind::Drawer,
        handle_base: [3.0, 0.0, 2.0],
        normal_base: [-1.0, 0.0, 0.0],
        handle_orientation: HandleOrientation::Horizontal,
        axis_base: None,
        radius: None,
    }
    .to_articulation()
    .unwrap();
    for solver in [Solver::SeqIkCollisionAware, Solver::Baseline] {
        let mut settings = PlanSettings {
            solver,
            ..PlanSettings::default()
        };
        settings.baseline.max_iterations = 2000;
        // Judged: the authors' plan as released would send these anyway (below).
        settings.baseline.as_released = false;
        let result = plan(&model, &far, &[], &settings).unwrap();
        assert_eq!(result.reached_count, 0, "{solver:?}");
        assert!(!result.success());
        if solver == Solver::Baseline {
            settings.baseline.as_released = true;
            let released = plan(&model, &far, &[], &settings).unwrap();
            assert_eq!(released.reached_count, 0);
            // What their code sent a robot: every waypoint inside the joint limits, reached
            // or not.
            for w in &released.waypoints {
                assert_eq!(
                    w.executable,
                    model.check_limits(&w.q.configuration()).is_ok()
                );
            }
            assert!(released
                .waypoints
                .iter()
                .any(|w| w.executable && !w.reached));
        }
        for w in &result.waypoints {
            let reason = w.reason.as_deref().unwrap_or("");
            assert!(
                reason.starts_with("unreachable") || reason.starts_with("joint limit"),
                "{reason}"
            );
        }
    }
}

#[test]
fn malformed_articulations_name_the_field() {
    let cases = [
        (
            r#"{"kind": "drawer", "handle_base": [1, 0, NaN], "normal_base": [-1, 0, 0], "handle_orientation": "horizontal"}"#,
            "expected value",
        ),
        (
            r#"{"kind": "drawer", "handle_base": [1, 0, 0.5], "normal_base": [0, 0, 0], "handle_orientation": "horizontal"}"#,
            "normal_base",
        ),
        (
            r#"{"kind": "left_hinged", "handle_base": [1, 0, 0.5], "normal_base": [-1, 0, 0], "handle_orientation": "vertical", "axis_base": {"point": [1, 0.4, 0], "direction": [0, 0, 1]}, "radius": null}"#,
            "radius",
        ),
        (
            r#"{"kind": "left_hinged", "handle_base": [1, 0, 0.5], "normal_base": [-1, 0, 0], "handle_orientation": "vertical", "radius": 0.4}"#,
            "axis_base",
        ),
        (
            r#"{"kind": "drawer", "handle_base": [1, 0, 0.5], "normal_base": [-1, 0, 0], "handle_orientation": "sideways"}"#,
            "sideways",
        ),
        (
            r#"{"kind": "drawer", "handle_base": [1, 0, 0.5], "normal_base": [-1, 0, 0], "handle_orientation": "horizontal", "colour": 1}"#,
            "colour",
        ),
    ];
    for (text, field) in cases {
        let err = ArticulationFile::from_json(text, "art.json")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("art.json") && err.contains(field),
            "expected {field:?} in {err}"
        );
    }
    // JSON has no NaN literal; a non-finite value from arithmetic is caught by validation.
    let nan = ArticulationFile {
        kind: ArticulationKind::Drawer,
        handle_base: [1.0, f64::NAN, 0.5],
        normal_base: [-1.0, 0.0, 0.0],
        handle_orientation: HandleOrientation::Horizontal,
        axis_base: None,
        radius: None,
    };
    assert!(nan
        .to_articulation()
        .unwrap_err()
        .to_string()
        .contains("handle_base"));
    let _: Option<Articulation> = None;
}

#[test]
fn a_first_waypoint_short_by_the_touch_reserve_says_so() {
    // The base fixed where it stands, a drawer handle (facing the arm, which points along -y)
    // 0.48 m of extension out: within the arm's 0.52 m, beyond the 0.44 m the first waypoint
    // may use (the rest is kept for touch).
    let model = StretchModel::builtin();
    let q = ajar_robot::Configuration {
        lift: 0.5,
        arm: 0.48,
        ..Default::default()
    };
    let grasp = model.grasp_center(&q).translation.vector;
    let drawer = ArticulationFile {
        kind: ArticulationKind::Drawer,
        handle_base: [grasp.x, grasp.y, grasp.z],
        normal_base: [0.0, 1.0, 0.0],
        handle_orientation: HandleOrientation::Horizontal,
        axis_base: None,
        radius: None,
    }
    .to_articulation()
    .unwrap();
    let mut settings = PlanSettings {
        fixed_navigation: Some(ajar_core::BasePose::default()),
        ..PlanSettings::default()
    };
    settings.seqik.base_fixed = true;
    let result = plan(&model, &drawer, &[], &settings).unwrap();
    let first = &result.waypoints[0];
    assert!(!first.reached);
    let reason = first.reason.as_deref().unwrap_or("");
    assert!(
        reason.starts_with("joint limit: joint_arm, less the extension kept for touch"),
        "{reason}"
    );
    // With no reserve it is reached.
    settings.seqik.touch_reserve_m = 0.0;
    let result = plan(&model, &drawer, &[], &settings).unwrap();
    assert!(result.waypoints[0].reached, "{:?}", result.waypoints[0]);
}
