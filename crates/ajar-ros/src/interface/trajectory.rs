//! FollowJointTrajectory goals and results: a [`Command`] to and from a one-point goal (speeds,
//! contact thresholds, timeout), and a motion's [`MoveOutcome`] to and from a result.

use ajar_core::{Error, Result};
use ajar_robot::{DriverJoint, JointGoal, MoveOutcome};

use super::{finite, ROTATE_BASE, TRAJECTORY_ACTION, TRANSLATE_BASE};
use crate::msgs::{
    error_code, FollowJointTrajectoryGoal, FollowJointTrajectoryResult, Header, JointTrajectory,
    JointTrajectoryPoint, MultiDofTrajectory, RosDuration,
};

/// What a trajectory goal asks of the robot.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Move these joints together.
    Joints(Vec<JointGoal>),
    /// Drive the base straight by this many metres (position mode).
    Translate(f64),
    /// Turn the base by this many radians (position mode).
    Rotate(f64),
}

impl Command {
    /// One line saying what it asks of the robot, for logs and errors.
    pub fn describe(&self) -> String {
        match self {
            Command::Joints(goals) => goals
                .iter()
                .map(|g| format!("{} -> {:.4}", g.joint.name(), g.position))
                .collect::<Vec<_>>()
                .join(", "),
            Command::Translate(d) => format!("translate the base {d:.3} m"),
            Command::Rotate(a) => format!("rotate the base {a:.4} rad"),
        }
    }
}

fn empty_trajectory(
    joint_names: Vec<String>,
    point: JointTrajectoryPoint,
) -> FollowJointTrajectoryGoal {
    FollowJointTrajectoryGoal {
        trajectory: JointTrajectory {
            header: Header::at(0.0, ""),
            joint_names,
            points: vec![point],
        },
        multi_dof_trajectory: MultiDofTrajectory {
            header: Header::at(0.0, ""),
            joint_names: vec![],
            points: vec![],
        },
        path_tolerance: vec![],
        component_path_tolerance: vec![],
        goal_tolerance: vec![],
        component_goal_tolerance: vec![],
        goal_time_tolerance: RosDuration::default(),
    }
}

/// A command as a one-point trajectory goal: positions; velocities when any joint has one;
/// per joint the contact threshold (effort_pct) when any joint is guarded; the
/// motion's timeout as the goal time tolerance (the point is due at once, so that is how long
/// the driver may take).
pub fn goal_msg(command: &Command, timeout: std::time::Duration) -> FollowJointTrajectoryGoal {
    let mut goal = match command {
        Command::Joints(goals) => {
            // A point's velocities and efforts are all-or-none: the joints given none take
            // their default speed, and, in a guarded goal, the largest threshold their motor
            // takes in either direction (0 would read as contact at once; servos have no guarded
            // mode and ignore it). A guarded joint's pair is symmetric (`RosRobot` checks).
            let velocities = if goals.iter().any(|g| g.velocity.is_some()) {
                goals
                    .iter()
                    .map(|g| {
                        g.velocity
                            .unwrap_or(g.joint.motion_limits().default_velocity)
                    })
                    .collect()
            } else {
                vec![]
            };
            let effort = if goals.iter().any(|g| g.contact_effort_pct.is_some()) {
                goals
                    .iter()
                    .map(|g| {
                        match (
                            g.contact_effort_pct,
                            g.joint.motion_limits().contact_effort_pct,
                        ) {
                            (Some((lo, hi)), _) => lo.abs().min(hi),
                            (None, Some(contact)) => contact.max.1.max(-contact.max.0),
                            (None, None) => 0.0,
                        }
                    })
                    .collect()
            } else {
                vec![]
            };
            empty_trajectory(
                goals.iter().map(|g| g.joint.name().to_string()).collect(),
                JointTrajectoryPoint {
                    positions: goals.iter().map(|g| g.position).collect(),
                    velocities,
                    accelerations: vec![],
                    effort,
                    time_from_start: RosDuration::default(),
                },
            )
        }
        Command::Translate(d) | Command::Rotate(d) => empty_trajectory(
            vec![match command {
                Command::Translate(_) => TRANSLATE_BASE,
                _ => ROTATE_BASE,
            }
            .to_string()],
            JointTrajectoryPoint {
                positions: vec![*d],
                ..JointTrajectoryPoint::default()
            },
        ),
    };
    goal.goal_time_tolerance = RosDuration::from_secs_f64(timeout.as_secs_f64());
    goal
}

/// The timeout a goal carries (its goal time tolerance), `None` when it carries none.
pub fn goal_timeout(goal: &FollowJointTrajectoryGoal) -> Option<std::time::Duration> {
    let s = goal.goal_time_tolerance.as_secs_f64();
    (s > 0.0).then(|| std::time::Duration::from_secs_f64(s))
}

/// A trajectory goal as a command, checked: one point, known joints, one position each, finite,
/// the base alone.
pub fn command_from_goal(goal: &FollowJointTrajectoryGoal) -> Result<Command> {
    let input = TRAJECTORY_ACTION;
    let t = &goal.trajectory;
    let [point] = t.points.as_slice() else {
        return Err(Error::invalid(
            input,
            format!(
                "{} points; ajar's driver runs one-point goals",
                t.points.len()
            ),
        ));
    };
    let n = t.joint_names.len();
    if n == 0 || point.positions.len() != n {
        return Err(Error::invalid(
            input,
            format!("{n} joint names but {} positions", point.positions.len()),
        ));
    }
    for (field, values) in [("velocities", &point.velocities), ("effort", &point.effort)] {
        if !values.is_empty() && values.len() != n {
            return Err(Error::invalid(
                input,
                format!("{n} joint names but {} {field}", values.len()),
            ));
        }
    }
    finite(&format!("{input}.positions"), &point.positions)?;
    finite(&format!("{input}.velocities"), &point.velocities)?;
    finite(&format!("{input}.effort"), &point.effort)?;
    let base = t
        .joint_names
        .iter()
        .any(|j| j == TRANSLATE_BASE || j == ROTATE_BASE);
    if base {
        if n != 1 {
            return Err(Error::invalid(
                input,
                "a base motion must be the goal's only joint",
            ));
        }
        return Ok(if t.joint_names[0] == TRANSLATE_BASE {
            Command::Translate(point.positions[0])
        } else {
            Command::Rotate(point.positions[0])
        });
    }
    let goals = t
        .joint_names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let joint = DriverJoint::from_name(name).ok_or_else(|| {
                Error::invalid(input, format!("unknown joint {name:?} in the trajectory"))
            })?;
            // One threshold for both directions, clamped to what the motor takes (as
            // stretch_body does); servos have no guarded mode and ignore it.
            let effort = point.effort.get(k).copied().unwrap_or(0.0);
            let contact_effort_pct = match joint.motion_limits().contact_effort_pct {
                Some(contact) if effort > 0.0 => {
                    Some((-effort.min(-contact.max.0), effort.min(contact.max.1)))
                }
                _ => None,
            };
            Ok(JointGoal {
                joint,
                position: point.positions[k],
                velocity: point.velocities.get(k).copied(),
                contact_effort_pct,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Command::Joints(goals))
}

/// How a motion ended, as a trajectory result: success; 100 for a contact (stretch_driver's
/// code) with the joint and its effort in the text; a limit or a timeout as a goal tolerance
/// violation saying which.
pub fn result_msg(outcome: &MoveOutcome) -> FollowJointTrajectoryResult {
    let (error_code, error_string) = match outcome {
        MoveOutcome::Reached => (error_code::SUCCESSFUL, String::new()),
        MoveOutcome::Contact { joint, effort_pct } => (
            error_code::CONTACT,
            format!("contact: {joint} at effort_pct {effort_pct}"),
        ),
        MoveOutcome::Limit { joint } => (
            error_code::GOAL_TOLERANCE_VIOLATED,
            format!("limit: {joint}"),
        ),
        // As stretch_driver ends a goal that ran out of its 10 s.
        MoveOutcome::Timeout => (error_code::PATH_TOLERANCE_VIOLATED, "timeout".to_string()),
    };
    FollowJointTrajectoryResult {
        error_code,
        error_string,
    }
}

/// A trajectory result as a motion's outcome. A contact names its joint and effort when the
/// text says (`contact: JOINT at effort_pct E`, as ajar's driver writes); from stretch_driver's
/// own text the first guarded joint and its last effort stand in. Other failures are errors.
pub fn outcome_from_result(
    result: &FollowJointTrajectoryResult,
    command: &Command,
    last_effort: impl Fn(&str) -> f64,
) -> Result<MoveOutcome> {
    let text = result.error_string.trim();
    match result.error_code {
        error_code::SUCCESSFUL => Ok(MoveOutcome::Reached),
        error_code::CONTACT => {
            if let Some((joint, effort)) = text
                .strip_prefix("contact: ")
                .and_then(|t| t.split_once(" at effort_pct "))
            {
                if let Ok(effort_pct) = effort.trim().parse::<f64>() {
                    return Ok(MoveOutcome::Contact {
                        joint: joint.to_string(),
                        effort_pct,
                    });
                }
            }
            let joint = match command {
                Command::Joints(goals) => goals
                    .iter()
                    .find(|g| g.contact_effort_pct.is_some())
                    .or(goals.first())
                    .map_or("unknown".to_string(), |g| g.joint.name().to_string()),
                _ => "base".to_string(),
            };
            let effort_pct = last_effort(&joint);
            Ok(MoveOutcome::Contact { joint, effort_pct })
        }
        // stretch_driver's fixed 10 s per goal ran out (a gripper closed on a handle always
        // ends so): a timeout, not an error.
        error_code::PATH_TOLERANCE_VIOLATED => Ok(MoveOutcome::Timeout),
        error_code::GOAL_TOLERANCE_VIOLATED if text.starts_with("limit: ") => {
            Ok(MoveOutcome::Limit {
                joint: text["limit: ".len()..].to_string(),
            })
        }
        error_code::WRONG_MODE => Err(Error::Infeasible {
            what: format!("{TRAJECTORY_ACTION}: {}", command.describe()),
            why: format!(
                "the driver is in navigation mode and refuses joint goals (-100: {text}); \
                 switch it to position mode"
            ),
        }),
        code => Err(Error::Infeasible {
            what: format!("{TRAJECTORY_ACTION}: {}", command.describe()),
            why: format!("the driver answered error code {code}: {text}"),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(code: i32, text: &str) -> FollowJointTrajectoryResult {
        FollowJointTrajectoryResult {
            error_code: code,
            error_string: text.into(),
        }
    }

    #[test]
    fn the_drivers_ten_second_abort_is_a_timeout_and_navigation_mode_says_so() {
        let close = Command::Joints(vec![JointGoal::to(DriverJoint::Gripper, -0.25)]);
        // stretch_driver aborts a gripper closed on a handle after its fixed 10 s with -4.
        let got = outcome_from_result(&result(-4, ""), &close, |_| 0.0).unwrap();
        assert_eq!(got, MoveOutcome::Timeout);
        let look = Command::Joints(vec![JointGoal::to(DriverJoint::HeadTilt, -0.5)]);
        let e = outcome_from_result(&result(-100, "--"), &look, |_| 0.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("navigation mode"), "{e}");
        // A contact reported without the joint's name is blamed on the guarded joint.
        let pull = Command::Joints(vec![
            JointGoal::to(DriverJoint::Lift, 0.6),
            JointGoal::to(DriverJoint::Arm, 0.2).guarded(40.0),
        ]);
        let got = outcome_from_result(&result(100, "--"), &pull, |_| 61.0).unwrap();
        assert_eq!(
            got,
            MoveOutcome::Contact {
                joint: "joint_arm".into(),
                effort_pct: 61.0
            }
        );
    }

    #[test]
    fn commands_survive_the_trajectory_goal() {
        let commands = [
            Command::Joints(vec![
                JointGoal::to(DriverJoint::Lift, 0.6),
                JointGoal::to(DriverJoint::Arm, 0.25),
            ]),
            Command::Joints(vec![JointGoal::to(DriverJoint::Arm, 0.25).guarded(40.0)]),
            Command::Joints(vec![JointGoal {
                velocity: Some(0.05),
                ..JointGoal::to(DriverJoint::WristYaw, 1.2)
            }]),
            Command::Translate(-0.12),
            Command::Rotate(0.3),
        ];
        let timeout = std::time::Duration::from_millis(12_500);
        for c in commands {
            let goal = goal_msg(&c, timeout);
            assert_eq!(command_from_goal(&goal).unwrap(), c);
            assert_eq!(goal_timeout(&goal), Some(timeout));
        }
        let mut goal = goal_msg(&Command::Rotate(0.3), timeout);
        goal.trajectory.joint_names.push("joint_lift".into());
        goal.trajectory.points[0].positions.push(0.2);
        assert!(command_from_goal(&goal).is_err());
        let mut goal = goal_msg(
            &Command::Joints(vec![JointGoal::to(DriverJoint::Lift, 0.6)]),
            timeout,
        );
        goal.trajectory.joint_names[0] = "joint_knee".into();
        let e = command_from_goal(&goal).unwrap_err().to_string();
        assert!(e.contains("joint_knee"), "{e}");
    }

    #[test]
    fn a_point_gives_every_joint_a_speed_and_a_threshold_or_none() {
        // Beside a guarded arm, the lift gets its motor's widest threshold, not 0 (which the
        // driver would read as contact at once), and the wrist its default speed.
        let goal = goal_msg(
            &Command::Joints(vec![
                JointGoal::to(DriverJoint::Lift, 0.6),
                JointGoal {
                    velocity: Some(0.1),
                    ..JointGoal::to(DriverJoint::Arm, 0.25).guarded(40.0)
                },
                JointGoal::to(DriverJoint::WristYaw, 0.5),
            ]),
            std::time::Duration::from_secs(5),
        );
        let point = &goal.trajectory.points[0];
        assert_eq!(point.effort, vec![69.0, 40.0, 0.0]);
        assert_eq!(point.velocities, vec![0.11, 0.1, 1.0]);
        // Read back as the driver would: thresholds clamped to the motor's, none for servos.
        let Command::Joints(goals) = command_from_goal(&goal).unwrap() else {
            panic!("not joints")
        };
        assert_eq!(goals[0].contact_effort_pct, Some((-10.0, 69.0)));
        assert_eq!(goals[1].contact_effort_pct, Some((-40.0, 40.0)));
        assert_eq!(goals[2].contact_effort_pct, None);
    }

    #[test]
    fn outcomes_survive_the_trajectory_result() {
        let command = Command::Joints(vec![JointGoal::to(DriverJoint::Arm, 0.3).guarded(40.0)]);
        for outcome in [
            MoveOutcome::Reached,
            MoveOutcome::Contact {
                joint: "joint_arm".into(),
                effort_pct: 41.25,
            },
            MoveOutcome::Limit {
                joint: "joint_lift".into(),
            },
            MoveOutcome::Timeout,
        ] {
            let back = outcome_from_result(&result_msg(&outcome), &command, |_| 0.0).unwrap();
            assert_eq!(back, outcome);
        }
        // stretch_driver's own contact text: the guarded joint and its last effort.
        let driver = FollowJointTrajectoryResult {
            error_code: 100,
            error_string: "Contact detected".into(),
        };
        assert_eq!(
            outcome_from_result(&driver, &command, |_| 57.0).unwrap(),
            MoveOutcome::Contact {
                joint: "joint_arm".into(),
                effort_pct: 57.0
            }
        );
        let invalid = FollowJointTrajectoryResult {
            error_code: -2,
            error_string: "bad joints".into(),
        };
        assert!(outcome_from_result(&invalid, &command, |_| 0.0).is_err());
    }
}
