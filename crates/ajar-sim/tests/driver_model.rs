//! The simulated Stretch under stretch_driver's goal semantics (`DriverBehaviour::StretchDriver`):
//! one test per rule, each showing what the idealised behaviour does instead.

use std::time::Duration;

use ajar_robot::{DriverJoint, JointGoal, MoveOutcome, Robot};
use ajar_sim::{pushing_benchmark, DriverBehaviour, DriverMode, SimRobot};

/// The arm 3 cm from a closed drawer's panel, in a generated kitchen.
fn robot(driver: DriverBehaviour) -> SimRobot {
    let (mut robot, _) = pushing_benchmark(3).unwrap();
    robot.driver = driver;
    robot
}

fn position(robot: &mut SimRobot, joint: DriverJoint) -> f64 {
    robot
        .joint_state()
        .unwrap()
        .position_of(joint.name())
        .unwrap()
}

const LONG: Duration = Duration::from_secs(60);

#[test]
fn a_head_look_is_done_before_the_head_has_moved() {
    for driver in [DriverBehaviour::StretchDriver, DriverBehaviour::Ideal] {
        let mut robot = robot(driver);
        let start = position(&mut robot, DriverJoint::HeadTilt);
        let goal = start - 0.4;
        let outcome = robot
            .move_joints(&[JointGoal::to(DriverJoint::HeadTilt, goal)], LONG)
            .unwrap();
        assert_eq!(outcome, MoveOutcome::Reached);
        let after = position(&mut robot, DriverJoint::HeadTilt);
        match driver {
            // Within the head tilt's 0.52 rad tolerance at acceptance: done at once.
            DriverBehaviour::StretchDriver => assert!((after - start).abs() < 1e-9, "{after}"),
            DriverBehaviour::Ideal => assert!((after - goal).abs() < 1e-4, "{after}"),
        }
        // The head goes on turning afterwards.
        robot.wait(Duration::from_secs(2)).unwrap();
        assert!((position(&mut robot, DriverJoint::HeadTilt) - goal).abs() < 1e-4);
    }
}

#[test]
fn every_goal_ends_after_ten_seconds_whatever_its_timeout() {
    for driver in [DriverBehaviour::StretchDriver, DriverBehaviour::Ideal] {
        let mut robot = robot(driver);
        let lift = position(&mut robot, DriverJoint::Lift);
        let slow = JointGoal {
            velocity: Some(0.01),
            ..JointGoal::to(DriverJoint::Lift, lift + 0.15)
        };
        let t0 = robot.clock_s().unwrap();
        let outcome = robot.move_joints(&[slow], LONG).unwrap();
        let took = robot.clock_s().unwrap() - t0;
        match driver {
            DriverBehaviour::StretchDriver => {
                assert_eq!(outcome, MoveOutcome::Timeout);
                assert!((took - 10.0).abs() < 0.01, "{took} s");
            }
            DriverBehaviour::Ideal => {
                assert_eq!(outcome, MoveOutcome::Reached);
                assert!(took > 14.0, "{took} s");
            }
        }
    }
}

#[test]
fn an_unguarded_arm_goal_into_a_panel_ends_in_a_contact() {
    for driver in [DriverBehaviour::StretchDriver, DriverBehaviour::Ideal] {
        let mut robot = robot(driver);
        let arm = position(&mut robot, DriverJoint::Arm);
        let outcome = robot
            .move_joints(&[JointGoal::to(DriverJoint::Arm, arm + 0.10)], LONG)
            .unwrap();
        match driver {
            // stretch_body's default arm thresholds (+-55 effort_pct) still apply.
            DriverBehaviour::StretchDriver => assert!(
                matches!(&outcome, MoveOutcome::Contact { joint, .. } if joint == "joint_arm"),
                "{outcome:?}"
            ),
            DriverBehaviour::Ideal => {
                assert!(
                    !matches!(outcome, MoveOutcome::Contact { .. }),
                    "{outcome:?}"
                )
            }
        }
    }
}

#[test]
fn joint_goals_are_refused_in_navigation_mode_until_the_robot_is_prepared() {
    let mut robot = robot(DriverBehaviour::StretchDriver);
    robot.mode = DriverMode::Navigation;
    let tilt = position(&mut robot, DriverJoint::HeadTilt);
    let look = [JointGoal::to(DriverJoint::HeadTilt, tilt - 0.1)];
    let err = robot.move_joints(&look, LONG).unwrap_err();
    assert!(err.to_string().contains("navigation mode"), "{err}");
    assert!(err.to_string().contains("-100"), "{err}");
    robot.prepare().unwrap();
    assert_eq!(robot.mode, DriverMode::Position);
    assert_eq!(
        robot.move_joints(&look, LONG).unwrap(),
        MoveOutcome::Reached
    );
}

#[test]
fn an_unhomed_robot_moves_no_arm_and_prepare_says_why() {
    let mut robot = robot(DriverBehaviour::StretchDriver);
    robot.homed = false;
    let err = robot.prepare().unwrap_err();
    assert!(err.to_string().contains("not homed"), "{err}");
    let arm = position(&mut robot, DriverJoint::Arm);
    let outcome = robot
        .move_joints(&[JointGoal::to(DriverJoint::Arm, arm - 0.1)], LONG)
        .unwrap();
    assert_eq!(outcome, MoveOutcome::Timeout);
    assert!((position(&mut robot, DriverJoint::Arm) - arm).abs() < 1e-9);
}

#[test]
fn the_open_gripper_command_is_clamped_to_the_finger_range() {
    for driver in [DriverBehaviour::StretchDriver, DriverBehaviour::Ideal] {
        let mut robot = robot(driver);
        robot
            .move_joints(&[JointGoal::to(DriverJoint::Gripper, 0.3)], LONG)
            .unwrap();
        robot.wait(Duration::from_secs(2)).unwrap();
        let fingers = position(&mut robot, DriverJoint::Gripper);
        let expected = match driver {
            DriverBehaviour::StretchDriver => 0.20,
            DriverBehaviour::Ideal => 0.3,
        };
        assert!((fingers - expected).abs() < 1e-4, "{driver:?}: {fingers}");
    }
}

#[test]
fn a_base_turn_is_done_within_six_degrees_and_a_long_one_runs_out_of_time() {
    let mut robot = robot(DriverBehaviour::StretchDriver);
    let start = robot.base_odometry().unwrap().yaw;
    assert_eq!(robot.rotate_base(0.08, LONG).unwrap(), MoveOutcome::Reached);
    assert!((robot.base_odometry().unwrap().yaw - start).abs() < 1e-9);
    robot.wait(Duration::from_secs(3)).unwrap();
    let turned = robot.base_odometry().unwrap().yaw - start;
    assert!((turned - 0.08).abs() < 0.002, "{turned}");
    // 10 s at 0.1 rad/s: a turn of 1.5 rad cannot be one goal.
    assert_eq!(robot.rotate_base(1.5, LONG).unwrap(), MoveOutcome::Timeout);
}
