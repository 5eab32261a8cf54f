//! The skill's stages on the simulated Stretch: the motions they are made of (navigation, touch),
//! and stages run one at a time, each failing in its own stage with its own reason (an error from
//! the scene or the robot becomes stage `robot`).

use ajar_control::{
    correct_by_touch, navigate, open_front, CorrectionSettings, NavigationSettings, PreGrasp,
    Skill, SkillSettings, Stage, StageFailure, Step, TouchMotion,
};
use ajar_core::{Articulation, ArticulationKind, BasePose, Error, HandleOrientation, Primitive};
use ajar_perception::Detection;
use ajar_robot::{Configuration, DriverJoint, Robot, StretchModel};
use ajar_sim::{generate, pushing_benchmark, FloorType, GenerateParams, SimRobot, SimRobotSetup};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;

fn empty_room(floor: FloorType) -> SimRobot {
    let mut scene = generate(
        4,
        &GenerateParams {
            floor: Some(floor),
            ..Default::default()
        },
    );
    scene.units.clear();
    scene.clutter.clear();
    let model = StretchModel::builtin();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let intrinsics = ajar_sim::d435_intrinsics(&mut rng);
    let start = BasePose::new(
        scene.room.size[0] / 2.0 - 0.5,
        scene.room.size[1] / 2.0 - 0.5,
        0.0,
    );
    SimRobot::new(SimRobotSetup {
        scene,
        true_model: model.clone(),
        believed_model: model,
        intrinsics,
        base_in_room: start,
        joints: Configuration {
            lift: 0.4,
            ..Default::default()
        },
        seed: 4,
    })
}

/// The true pose reached, relative to where the robot started.
fn relative(start: &BasePose, end: &BasePose) -> BasePose {
    let p = start.world_from_base().inverse() * nalgebra::Point3::new(end.x, end.y, 0.0);
    BasePose::new(p.x, p.y, end.yaw - start.yaw)
}

#[test]
fn navigation_reaches_the_target_on_tile_and_falls_short_on_carpet() {
    let target = BasePose::new(0.8, 0.4, 0.5);
    let mut errors = Vec::new();
    for floor in [FloorType::Tile, FloorType::Carpet] {
        let mut robot = empty_room(floor);
        let start = robot.true_base();
        let report = navigate(&mut robot, &target, &NavigationSettings::default()).unwrap();
        let got = relative(&start, &robot.true_base());
        errors.push((
            (got.x - target.x).hypot(got.y - target.y),
            (got.yaw - target.yaw).abs(),
        ));
        // Odometry believes it arrived.
        let odo = relative(&report.odometry_start, &report.odometry_end);
        assert!(
            (odo.x - target.x).hypot(odo.y - target.y) < 0.01
                && (odo.yaw - target.yaw).abs() < 0.01,
            "{odo:?}"
        );
        assert!(robot.violations.is_empty());
    }
    assert!(
        errors[0].0 < 0.03 && errors[0].1 < 2f64.to_radians(),
        "tile {:?}",
        errors[0]
    );
    assert!(
        errors[1].0 > errors[0].0 && errors[1].1 > 3f64.to_radians(),
        "carpet {:?}",
        errors[1]
    );
    let mut robot = empty_room(FloorType::Tile);
    assert!(navigate(
        &mut robot,
        &BasePose::new(5.0, 0.0, 0.0),
        &NavigationSettings::default()
    )
    .is_err());
}

#[test]
fn contact_correction_stops_at_contact() {
    // The gripper starts 3 cm from a closed drawer's panel.
    let (mut robot, _) = pushing_benchmark(3).unwrap();
    let upper = robot.physics.model.joint(DriverJoint::Arm).limits.upper;
    let report = correct_by_touch(
        &mut robot,
        TouchMotion::Extend,
        upper,
        &CorrectionSettings::default(),
    )
    .unwrap();
    assert!(
        report.extended_m > 0.015 && report.extended_m < 0.06,
        "{report:?}"
    );
    assert!(report.contact_effort_pct > 40.0);
    assert!(report.steps >= 2 && report.steps <= 6, "{report:?}");
    assert!(robot.violations.is_empty());
}

#[test]
fn contact_correction_fails_cleanly_when_nothing_is_there() {
    let mut robot = empty_room(FloorType::Tile);
    let upper = robot.physics.model.joint(DriverJoint::Arm).limits.upper;
    let start = robot
        .joint_state()
        .unwrap()
        .position_of("joint_arm")
        .unwrap();
    let err = correct_by_touch(
        &mut robot,
        TouchMotion::Extend,
        upper,
        &CorrectionSettings::default(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("no contact within 15 cm"), "{err}");
    let end = robot
        .joint_state()
        .unwrap()
        .position_of("joint_arm")
        .unwrap();
    assert!(
        (end - start - 0.15).abs() < 0.002,
        "searched {} m",
        end - start
    );
    let err = correct_by_touch(
        &mut robot,
        TouchMotion::Turn { sense: 1.0 },
        upper,
        &CorrectionSettings::default(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("20 degrees"), "{err}");
    assert!(robot.violations.is_empty());
}

fn nothing_seen(_: &mut SimRobot, _: &ajar_core::RgbdFrame) -> ajar_core::Result<Vec<Detection>> {
    Ok(Vec::new())
}

fn no_obstacles(_: &mut SimRobot) -> ajar_core::Result<Vec<Primitive>> {
    Ok(Vec::new())
}

/// A drawer handle 0.9 m ahead of the base at counter height.
fn drawer_ahead() -> Articulation {
    Articulation {
        frame: "base_link".into(),
        kind: ArticulationKind::Drawer,
        handle_position: Point3::new(0.9, -0.3, 0.7),
        handle_orientation: HandleOrientation::Horizontal,
        surface_normal: -Vector3::x_axis(),
        hinge_axis: None,
        radius: None,
    }
}

#[test]
fn with_nothing_detected_the_attempt_ends_in_perception_after_one_step() {
    let mut robot = empty_room(FloorType::Tile);
    let model = StretchModel::builtin();
    let settings = SkillSettings::default();
    let attempt = open_front(
        &mut robot,
        &model,
        &mut nothing_seen,
        &mut no_obstacles,
        &settings,
    );
    let failure = attempt.failure().expect("nothing to open");
    assert_eq!(failure.stage, Stage::Perception, "{failure}");
    assert_eq!(attempt.waypoints_executed, 0);
    let steps: Vec<Step> = attempt.timings.iter().map(|t| t.step).collect();
    assert_eq!(steps, [Step::Perceive]);
    // Perception gave up before a sighting, so no frame was kept.
    assert!(attempt.frames.is_empty());
}

#[test]
fn a_scene_that_cannot_be_had_is_a_robot_failure_of_the_stance() {
    let mut robot = empty_room(FloorType::Tile);
    let model = StretchModel::builtin();
    let settings = SkillSettings::default();
    let mut broken_map = |_: &mut SimRobot| -> ajar_core::Result<Vec<Primitive>> {
        Err(Error::invalid("map", "no depth yet"))
    };
    let mut detect = nothing_seen;
    let mut skill = Skill::new(&mut robot, &model, &mut detect, &mut broken_map, &settings);
    let failure = skill.choose_stance(&drawer_ahead()).unwrap_err();
    assert_eq!(
        failure,
        StageFailure::new(Stage::Robot, "map: no depth yet"),
        "{failure}"
    );
    let attempt = skill.finish(Err(failure));
    assert_eq!(attempt.failure().map(|f| f.stage), Some(Stage::Robot));
    let steps: Vec<Step> = attempt.timings.iter().map(|t| t.step).collect();
    assert_eq!(steps, [Step::Perceive, Step::Plan]);
}

#[test]
fn the_stance_for_a_reachable_drawer_is_a_pose_the_navigate_stage_reaches() {
    let mut robot = empty_room(FloorType::Tile);
    let start = robot.true_base();
    let model = StretchModel::builtin();
    let settings = SkillSettings::default();
    let (mut detect, mut scene) = (nothing_seen, no_obstacles);
    let mut skill = Skill::new(&mut robot, &model, &mut detect, &mut scene, &settings);
    let stance = skill.choose_stance(&drawer_ahead()).expect("a plan");
    assert!(stance.x.hypot(stance.y) < 1.5, "{stance:?}");
    skill.navigate(&stance).expect("an empty room");
    let state = skill.robot().joint_state().unwrap();
    assert!(state.position_of(DriverJoint::Arm.name()).unwrap() < 0.01);
    let attempt = skill.finish(Ok(()));
    assert!(attempt.failure().is_none());
    let end = robot.true_base();
    let moved = (end.x - start.x).hypot(end.y - start.y);
    assert!(
        (moved - stance.x.hypot(stance.y)).abs() < 0.05,
        "moved {moved} m for a stance {stance:?}"
    );
    assert!(robot.violations.is_empty(), "{:?}", robot.violations);
}

#[test]
fn touch_finds_the_panel_and_grasp_fails_in_its_own_stage_beside_the_handle() {
    // The gripper starts 3 cm from a closed drawer's panel, aimed beside its handle.
    let (mut robot, _) = pushing_benchmark(3).unwrap();
    let model = robot.physics.model.clone();
    let state = robot.joint_state().unwrap();
    let q = model
        .configuration_from_joint_state(&state, "joint state")
        .unwrap();
    let settings = SkillSettings::default();
    let pre = PreGrasp {
        base: BasePose::default(),
        q,
        motion: TouchMotion::Extend,
        lever_m: 0.5,
        gap_turn_rad: settings.approach_gap_m / 0.5,
        arm_short_m: q.arm,
        arm_upper_m: model.joint(DriverJoint::Arm).limits.upper,
        free_wrist_load_pct: 0.0,
    };
    let (mut detect, mut scene) = (nothing_seen, no_obstacles);
    let mut skill = Skill::new(&mut robot, &model, &mut detect, &mut scene, &settings);
    skill.touch(&pre).expect("the panel is 3 cm away");
    let extended = skill.attempt().contact_extension_m.unwrap();
    assert!(extended > 0.015 && extended < 0.06, "{extended}");
    let failure = skill.grasp(&pre).unwrap_err();
    assert_eq!(failure.stage, Stage::Grasp, "{failure}");
    assert!(
        failure.reason.contains("closed on nothing (3 tries)"),
        "{failure}"
    );
    assert_eq!(skill.attempt().grasp_tries, 3);
    assert_eq!(skill.attempt().waypoints_executed, 0);
}
