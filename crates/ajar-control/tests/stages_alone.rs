//! Stages of the skill run one at a time on the simulated Stretch: each fails in its own stage
//! with its own reason, and an error from the scene or the robot becomes stage `robot`.

use ajar_control::{
    open_front, PreGrasp, Skill, SkillSettings, Stage, StageFailure, Step, TouchMotion,
};
use ajar_core::{Articulation, ArticulationKind, BasePose, Error, HandleOrientation, Primitive};
use ajar_perception::Detection;
use ajar_robot::{Configuration, DriverJoint, Robot, StretchModel};
use ajar_sim::{generate, pushing_benchmark, GenerateParams, SimRobot, SimRobotSetup};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;

fn empty_room() -> SimRobot {
    let mut scene = generate(4, &GenerateParams::default());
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
    let mut robot = empty_room();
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
    let mut robot = empty_room();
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
    let mut robot = empty_room();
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
