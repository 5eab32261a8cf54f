//! What Hello Robot's `stretch_driver` (ROS 2 Humble, `stretch_ros2`) does with a goal, so that
//! the simulated Stretch is as awkward as the real one. Each rule names the driver code it
//! mirrors:
//!
//! * A joint goal succeeds once every joint of it is within its tolerance, and the first check
//!   runs right after the goal is accepted, before the motors move (`joint_trajectory_server.py`,
//!   `execute_cb`; the tolerances are the `goal_tolerance` of each joint's command group in
//!   `command_groups.py`). So a goal can report success before the motion is done, or before it
//!   starts; the joints go on moving to their targets after the result is sent.
//! * Each goal has a fixed 10 s (`default_goal_timeout_s`); `goal_time_tolerance` is ignored.
//!   Past it the goal aborts with `PATH_TOLERANCE_VIOLATED` (-4), which a client sees as a
//!   timeout. Fingers stopped by a handle never reach their target, so a closing gripper always
//!   ends this way.
//! * Lift and arm goals without an effort carry stretch_body's default contact thresholds (lift
//!   -10/+69, arm +-55 effort_pct), so an unguarded motion into an obstacle ends in a contact
//!   (error code 100) rather than pushing on.
//! * Joint goals are refused in navigation mode (-100); the driver keeps its mode across client
//!   sessions; a robot that is not homed (`/is_homed`) moves neither lift nor arm.
//! * The gripper's command is clamped to the finger range (about -0.38..0.20 rad,
//!   `command_groups.py`, `GripperCommandGroup`), silently.
//! * The gripper's published effort is the Dynamixel servo's signed load: squeezing reads
//!   negative (stretch_body `StretchGripper`), and a finger pressed on anything reads a load,
//!   with noise (`gripper_servo`). Fingers closed on nothing stop where their tips meet and
//!   squeeze each other: the load alone does not say a handle is held, the position does.
//!
//! [`DriverBehaviour::Ideal`] keeps the earlier, idealised behaviour (goals end when every joint
//! has arrived, a grasped gripper ends its goal, the caller's timeout).

use serde::{Deserialize, Serialize};

use ajar_robot::DriverJoint;

/// How the simulated Stretch ends its goals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriverBehaviour {
    /// As `stretch_driver` does: the default.
    #[default]
    StretchDriver,
    /// Goals end when every joint has arrived and the caller's timeout holds: what no real
    /// driver does. Kept for comparison with the studies run before the driver model.
    Ideal,
}

/// The driver's mode (`/switch_to_position_mode`, `/switch_to_navigation_mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DriverMode {
    /// Joint goals and incremental base goals: what ajar needs.
    #[default]
    Position,
    /// Velocity control of the base on `/stretch/cmd_vel`; joint goals are refused (-100).
    Navigation,
}

/// Every goal's fixed time limit (s): `joint_trajectory_server.py`'s `default_goal_timeout_s`.
pub const GOAL_TIME_LIMIT_S: f64 = 10.0;

/// Base translation goal tolerance (m), `command_groups.py` (`MobileBaseCommandGroup`).
const BASE_TRANSLATION_TOLERANCE_M: f64 = 0.005;

/// Base rotation goal tolerance (rad): 6 degrees.
const BASE_ROTATION_TOLERANCE_RAD: f64 = 6.0 * std::f64::consts::PI / 180.0;

/// The finger range the driver clamps gripper commands to (rad).
pub const FINGER_RANGE_RAD: (f64, f64) = (-0.38, 0.20);

/// stretch_body's default contact thresholds (effort_pct) that unguarded goals still carry.
pub fn default_contact_effort_pct(joint: DriverJoint) -> Option<(f64, f64)> {
    match joint {
        DriverJoint::Lift => Some((-10.0, 69.0)),
        DriverJoint::Arm => Some((-55.0, 55.0)),
        _ => None,
    }
}

/// A joint's goal tolerance (m or rad), `command_groups.py`.
pub fn goal_tolerance(joint: DriverJoint) -> f64 {
    match joint {
        DriverJoint::Lift => 0.015,
        DriverJoint::Arm => 0.008,
        DriverJoint::WristYaw
        | DriverJoint::WristPitch
        | DriverJoint::WristRoll
        | DriverJoint::Gripper => 0.015,
        DriverJoint::HeadPan => 0.15,
        DriverJoint::HeadTilt => 0.52,
    }
}

/// Whether the driver reports a goal done: every joint within its tolerance of its target.
fn within_tolerance(errors: impl IntoIterator<Item = (DriverJoint, f64)>) -> bool {
    errors
        .into_iter()
        .all(|(joint, error)| error.abs() <= goal_tolerance(joint))
}

/// The gripper command the driver sends on: clamped to the finger range.
fn clamp_finger(position: f64) -> f64 {
    position.clamp(FINGER_RANGE_RAD.0, FINGER_RANGE_RAD.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_head_tilt_half_a_radian_away_already_counts_as_there() {
        assert!(within_tolerance([
            (DriverJoint::HeadTilt, 0.5),
            (DriverJoint::HeadPan, 0.1)
        ]));
        assert!(!within_tolerance([(DriverJoint::Arm, 0.01)]));
        assert!(within_tolerance([(DriverJoint::Lift, -0.014)]));
    }

    #[test]
    fn the_open_gripper_command_is_clamped_to_the_finger_range() {
        assert_eq!(clamp_finger(0.3), 0.20);
        assert_eq!(clamp_finger(-1.0), -0.38);
        assert_eq!(clamp_finger(0.1), 0.1);
    }

    #[test]
    fn only_lift_and_arm_carry_default_contact_thresholds() {
        assert_eq!(
            default_contact_effort_pct(DriverJoint::Lift),
            Some((-10.0, 69.0))
        );
        assert_eq!(
            default_contact_effort_pct(DriverJoint::Arm),
            Some((-55.0, 55.0))
        );
        assert_eq!(default_contact_effort_pct(DriverJoint::WristYaw), None);
    }
}

/// The simulated Stretch's goals as [`DriverBehaviour::StretchDriver`] ends them.
mod motion {
    use std::time::Duration;

    use ajar_core::Result;
    use ajar_robot::{Configuration, DriverJoint, JointGoal, MoveOutcome};

    use super::{
        clamp_finger, default_contact_effort_pct, within_tolerance, BASE_ROTATION_TOLERANCE_RAD,
        BASE_TRANSLATION_TOLERANCE_M, GOAL_TIME_LIMIT_S,
    };
    use crate::physics::sim_robot::{
        BaseDrive, SimRobot, CONTACT_DWELL_S, FINGER_WIDTH_M, GRIPPER_STALL_N,
    };

    impl SimRobot {
        /// One joint goal as stretch_driver runs it (the caller has checked the mode).
        pub(in crate::physics) fn move_joints_as_driver(
            &mut self,
            goals: &[JointGoal],
            timeout: Duration,
        ) -> Result<MoveOutcome> {
            for goal in goals {
                self.check_goal(goal)?;
            }
            let goals: Vec<JointGoal> = goals
                .iter()
                .map(|g| {
                    let mut g = *g;
                    if g.joint == DriverJoint::Gripper {
                        g.position = clamp_finger(g.position);
                    }
                    if g.contact_effort_pct.is_none() {
                        g.contact_effort_pct = default_contact_effort_pct(g.joint);
                    }
                    g
                })
                .collect();
            self.accept_gripper_goal(&goals);
            // A new goal takes over its joints; other joints go on to their earlier targets.
            self.targets
                .retain(|t| !goals.iter().any(|g| g.joint == t.joint));
            self.targets.extend(goals.iter().copied());
            let dt = self.physics.params.dt;
            let limit = (timeout.as_secs_f64().min(GOAL_TIME_LIMIT_S) / dt).ceil() as usize;
            let mut dwell = vec![0.0f64; goals.len()];
            for _ in 0..limit {
                // Checked first right after the goal is accepted, before the motors move.
                if self.goal_within_tolerance(&goals) {
                    return Ok(MoveOutcome::Reached);
                }
                self.advance();
                if let Some(contact) = self.contact(&goals, &mut dwell) {
                    return Ok(contact);
                }
            }
            if self.goal_within_tolerance(&goals) {
                return Ok(MoveOutcome::Reached);
            }
            Ok(MoveOutcome::Timeout)
        }

        fn goal_within_tolerance(&self, goals: &[JointGoal]) -> bool {
            within_tolerance(
                goals
                    .iter()
                    .map(|g| (g.joint, g.position - self.physics.joints.get(g.joint))),
            )
        }

        /// A closing gripper goal sets how far the fingers sweep; an opening one lets go.
        fn accept_gripper_goal(&mut self, goals: &[JointGoal]) {
            let Some(g) = goals.iter().find(|g| g.joint == DriverJoint::Gripper) else {
                return;
            };
            if g.position > self.physics.joints.gripper + 1e-6 {
                self.physics.release();
            }
            self.gripper_blocked = false;
            self.capture_m = (self.physics.gripper_aperture() / 2.0 - FINGER_WIDTH_M).max(0.01);
        }

        /// A guarded joint of `goals` whose filtered effort stayed past its thresholds for
        /// 50 ms (the firmware's guarded move): it stops there (its target dropped) and the
        /// goal ends in a contact. `dwell` holds each goal's time past its thresholds so far.
        pub(in crate::physics) fn contact(
            &mut self,
            goals: &[JointGoal],
            dwell: &mut [f64],
        ) -> Option<MoveOutcome> {
            let dt = self.physics.params.dt;
            for (k, goal) in goals.iter().enumerate() {
                let Some((lo, hi)) = goal.contact_effort_pct else {
                    continue;
                };
                let effort = match goal.joint {
                    DriverJoint::Lift => self.filtered_effort.0,
                    DriverJoint::Arm => self.filtered_effort.1,
                    _ => continue,
                };
                dwell[k] = if effort < lo || effort > hi {
                    dwell[k] + dt
                } else {
                    0.0
                };
                if dwell[k] >= CONTACT_DWELL_S {
                    self.targets.retain(|t| t.joint != goal.joint);
                    return Some(MoveOutcome::Contact {
                        joint: goal.joint.name().to_string(),
                        effort_pct: effort,
                    });
                }
            }
            None
        }

        /// One base goal as stretch_driver runs it: done once within 5 mm or 6 degrees of the
        /// commanded motion (the rest goes on), 10 s at most.
        pub(in crate::physics) fn drive_base_as_driver(
            &mut self,
            drive: BaseDrive,
            timeout: Duration,
        ) -> Result<MoveOutcome> {
            let dt = self.physics.params.dt;
            self.pending_base = Some(drive);
            let limit = (timeout.as_secs_f64().min(GOAL_TIME_LIMIT_S) / dt).ceil() as usize;
            for _ in 0..limit {
                let Some(drive) = self.pending_base else {
                    // Cleared in the last step: by an obstacle, since a motion that ran out of
                    // steps was within its tolerance (and reported) a step before.
                    return Ok(MoveOutcome::Contact {
                        joint: "base (blocked)".into(),
                        effort_pct: 100.0,
                    });
                };
                let left_s = drive.steps_left as f64 * dt;
                if (drive.believed.0 * left_s).abs() <= BASE_TRANSLATION_TOLERANCE_M
                    && (drive.believed.1 * left_s).abs() <= BASE_ROTATION_TOLERANCE_RAD
                {
                    return Ok(MoveOutcome::Reached);
                }
                self.advance();
            }
            // The driver aborts the goal; the base stops.
            self.pending_base = None;
            Ok(MoveOutcome::Timeout)
        }

        /// One physics step of everything the motors are doing: every joint toward its target
        /// at its speed (lift and arm only once homed; fingers stopped by what they press on),
        /// and the base motion under way.
        pub(in crate::physics) fn advance(&mut self) {
            let dt = self.physics.params.dt;
            let mut velocity = Configuration::default();
            for goal in &self.targets {
                let homing_needed = matches!(goal.joint, DriverJoint::Lift | DriverJoint::Arm);
                if homing_needed && !self.homed
                    || goal.joint == DriverJoint::Gripper && self.gripper_blocked
                {
                    continue;
                }
                let info = self.believed.joint(goal.joint);
                let speed = goal.velocity.unwrap_or(info.motion.default_velocity);
                let error = goal.position - self.physics.joints.get(goal.joint);
                velocity.set(goal.joint, (error / dt).clamp(-speed, speed));
            }
            let base = self
                .pending_base
                .map_or((0.0, 0.0), |d| (d.forward, d.turn));
            let before = self.physics.base;
            self.step(&velocity, base);
            self.advance_base(before);
            self.advance_fingers();
        }

        fn advance_base(&mut self, before: ajar_core::BasePose) {
            let Some(mut drive) = self.pending_base else {
                return;
            };
            self.integrate_odometry(drive.believed);
            if self.base_blocked().is_some() {
                self.physics.base = before;
                self.pending_base = None;
                return;
            }
            drive.steps_left = drive.steps_left.saturating_sub(1);
            self.pending_base = (drive.steps_left > 0).then_some(drive);
        }

        /// Closing fingers catch a grip within their sweep and stop on it, or stall against
        /// anything else they press on, or meet each other; either way the servo keeps
        /// squeezing (its goal never completes). Fingers freed from what stalled them close on.
        fn advance_fingers(&mut self) {
            let closing = self.targets.iter().any(|g| {
                g.joint == DriverJoint::Gripper && g.position < self.physics.joints.gripper - 1e-6
            });
            if !closing || self.physics.grasp.is_some() {
                return;
            }
            if let Some((grasp, diameter)) = self.physics.grasp_candidate(self.capture_m) {
                if self.physics.gripper_aperture() <= diameter + 0.002 {
                    self.physics.grasp = Some(grasp);
                    self.gripper_blocked = true;
                    return;
                }
            }
            // The fingertips meet and press on each other: closed on nothing, they stop too.
            self.gripper_blocked = self.physics.loads.finger_n > GRIPPER_STALL_N
                || self.physics.gripper_aperture() <= 0.0;
        }
    }
}
