//! The skill's first stages on the simulated Stretch.

use ajar_control::{
    correct_by_touch, navigate, CorrectionSettings, NavigationSettings, TouchMotion,
};
use ajar_core::BasePose;
use ajar_robot::{Configuration, DriverJoint, Robot, StretchModel};
use ajar_sim::{generate, pushing_benchmark, FloorType, GenerateParams, SimRobot, SimRobotSetup};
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
