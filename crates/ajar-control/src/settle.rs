//! Waiting for the robot to arrive, or come to rest, before the next look or increment.
//!
//! stretch_driver reports a goal done once every joint is within its goal tolerance, and checks
//! first right after accepting it (`joint_trajectory_server.py`; tolerances in
//! `command_groups.py`: head tilt 0.52 rad, head pan 0.15 rad, base 6 degrees, arm 8 mm): a
//! 1 degree base turn or a small head look is "done" before it starts, and the joints go on
//! moving after the result. A frame taken then is blurred and seen from the wrong pose; an
//! increment computed from that joint state starts from where the robot was, not where it goes.
//! So the skill polls the joint states and odometry, as a client of the real driver can:
//!
//! - [`arrive`] waits until the joints of a goal (and the base, given its odometry target) are
//!   within a tight tolerance of their targets, or nothing moves for a few polls (a joint
//!   stopped by contact or a stalled finger never arrives). A robot already there costs no
//!   wait: a driver that ends goals on arrival is not slowed down, which matters in a pull
//!   where a sprung front tugs on the grip all the time the hand stands still.
//! - [`settle`] waits only for rest (before a camera frame).
//!
//! Both are bounded in time. A robot that never settles (a servo hunting) is not an error: the
//! caller goes on after the bound; the returned [`Settled`] says whether it came to rest.

use std::time::Duration;

use ajar_core::{BasePose, JointState, Result};
use ajar_robot::{DriverJoint, JointGoal, MoveOutcome, Robot};

use crate::navigate::wrap;

/// Bounds and thresholds of [`settle`] and [`arrive`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleSettings {
    /// Time between polls (s): joint states arrive at 15-30 Hz on a Stretch.
    pub poll_s: f64,
    /// Longest wait (s).
    pub max_s: f64,
    /// Polls in a row without motion that count as at rest.
    pub still_polls: usize,
    /// A joint moving slower than this is still (m/s or rad/s).
    pub joint_speed: f64,
    /// A base moving slower than this is still (m/s) ...
    pub base_speed_m_s: f64,
    /// ... and turning slower than this (rad/s).
    pub base_turn_rad_s: f64,
    /// Lift and arm within this of their targets have arrived (m) ...
    pub arrived_m: f64,
    /// ... and the revolute joints within this (rad).
    pub arrived_rad: f64,
    /// The base within this of its odometry target has arrived (m) ...
    pub base_arrived_m: f64,
    /// ... and turned within this (rad).
    pub base_arrived_rad: f64,
}

impl Default for SettleSettings {
    fn default() -> Self {
        Self {
            poll_s: 0.05,
            max_s: 3.0,
            still_polls: 2,
            joint_speed: 0.01,
            base_speed_m_s: 0.01,
            base_turn_rad_s: 0.02,
            arrived_m: 0.002,
            arrived_rad: 0.01,
            base_arrived_m: 0.003,
            base_arrived_rad: 0.01,
        }
    }
}

/// How a wait ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settled {
    /// Time waited (s).
    pub waited_s: f64,
    /// Whether the robot arrived or came to rest within the bound.
    pub at_rest: bool,
}

/// Whether anything moved between two polls `dt_s` apart: a joint faster than the threshold
/// (from positions, which every driver publishes; velocities may be absent), or the base.
fn moved(
    before: (&JointState, &BasePose),
    after: (&JointState, &BasePose),
    dt_s: f64,
    settings: &SettleSettings,
) -> bool {
    let (joints_0, base_0) = before;
    let (joints_1, base_1) = after;
    let joint_moved = joints_1.name.iter().zip(&joints_1.position).any(|(n, p)| {
        joints_0
            .position_of(n)
            .is_some_and(|p0| (p - p0).abs() > settings.joint_speed * dt_s)
    });
    let drove = (base_1.x - base_0.x).hypot(base_1.y - base_0.y) > settings.base_speed_m_s * dt_s;
    let turned = wrap(base_1.yaw - base_0.yaw).abs() > settings.base_turn_rad_s * dt_s;
    joint_moved || drove || turned
}

/// Whether every target is met: each goal's joint within the arrival tolerance (a joint the
/// state lacks is not), and the base at `odometry` where given. No target: never.
fn arrived(
    (joints, base): (&JointState, &BasePose),
    goals: &[JointGoal],
    odometry: Option<&BasePose>,
    settings: &SettleSettings,
) -> bool {
    if goals.is_empty() && odometry.is_none() {
        return false;
    }
    let joints_there = goals.iter().all(|g| {
        let tolerance = match g.joint {
            DriverJoint::Lift | DriverJoint::Arm => settings.arrived_m,
            _ => settings.arrived_rad,
        };
        joints
            .position_of(g.joint.name())
            .is_some_and(|p| (p - g.position).abs() <= tolerance)
    });
    let base_there = odometry.is_none_or(|target| {
        (base.x - target.x).hypot(base.y - target.y) <= settings.base_arrived_m
            && wrap(base.yaw - target.yaw).abs() <= settings.base_arrived_rad
    });
    joints_there && base_there
}

/// Polls joint states and odometry until nothing moved for `still_polls` polls in a row, or
/// `max_s` passed.
pub fn settle(robot: &mut impl Robot, settings: &SettleSettings) -> Result<Settled> {
    arrive(robot, &[], None, settings)
}

/// Polls joint states and odometry until the joints of `goals`, and the base at `odometry`
/// (its odometry target) where given, are there; or nothing moved for `still_polls` polls in a
/// row; or `max_s` passed. Returns at once, without a poll, when they are already there.
pub fn arrive(
    robot: &mut impl Robot,
    goals: &[JointGoal],
    odometry: Option<&BasePose>,
    settings: &SettleSettings,
) -> Result<Settled> {
    let poll = Duration::from_secs_f64(settings.poll_s.max(1e-3));
    let max_polls = (settings.max_s / poll.as_secs_f64()).ceil().max(1.0) as usize;
    let mut last = (robot.joint_state()?, robot.base_odometry()?);
    if arrived((&last.0, &last.1), goals, odometry, settings) {
        return Ok(Settled {
            waited_s: 0.0,
            at_rest: true,
        });
    }
    let mut still = 0;
    for k in 1..=max_polls {
        robot.wait(poll)?;
        let now = (robot.joint_state()?, robot.base_odometry()?);
        let there = arrived((&now.0, &now.1), goals, odometry, settings);
        // Rest is judged between joint states, not polls: a poll that brought no new one (the
        // driver publishes at 15-30 Hz, less when its machine is busy) says nothing of motion,
        // and two polls reading one message once took a turning head for a still one (the
        // frame then saw it 4 degrees from where the joint state put it). A source that
        // stamps nothing (0) is judged per poll.
        let (stamp_0, stamp_1) = (last.0.stamp_s, now.0.stamp_s);
        let unstamped = stamp_0 == 0.0 && stamp_1 == 0.0;
        if unstamped || stamp_1 != stamp_0 {
            let dt_s = if unstamped || stamp_1 < stamp_0 {
                poll.as_secs_f64()
            } else {
                stamp_1 - stamp_0
            };
            if moved((&last.0, &last.1), (&now.0, &now.1), dt_s, settings) {
                still = 0;
            } else {
                still += 1;
            }
            last = now;
        }
        if there || still >= settings.still_polls {
            return Ok(Settled {
                waited_s: k as f64 * poll.as_secs_f64(),
                at_rest: true,
            });
        }
    }
    Ok(Settled {
        waited_s: max_polls as f64 * poll.as_secs_f64(),
        at_rest: false,
    })
}

/// A base motion has arrived when at most this share of it is left (or the tolerance of
/// [`SettleSettings`], whichever is smaller): stretch_driver calls a base goal done within 5 mm
/// or 6 degrees while the wheels go on, and a new base goal replaces the rest of the old one
/// (`stretch_body` `Base.translate_by` / `rotate_by` set a new wheel target), so a 0.2 degree
/// turn of a pull increment followed at once by a drive would never be turned at all.
const MOTION_LEFT_FRACTION: f64 = 0.05;

/// Turns the base by `angle_rad` and waits until odometry says it has turned (or stopped).
pub fn rotate_base_arrived(
    robot: &mut impl Robot,
    angle_rad: f64,
    timeout: Duration,
    settings: &SettleSettings,
) -> Result<MoveOutcome> {
    let start = robot.base_odometry()?;
    let target = BasePose::new(start.x, start.y, start.yaw + angle_rad);
    let outcome = robot.rotate_base(angle_rad, timeout)?;
    // A turn smaller than the arrival tolerance must still be let run: the next base goal
    // replaces what is left of this one.
    let tight = SettleSettings {
        base_arrived_rad: settings
            .base_arrived_rad
            .min(MOTION_LEFT_FRACTION * angle_rad.abs()),
        ..*settings
    };
    arrive(robot, &[], Some(&target), &tight)?;
    Ok(outcome)
}

/// Drives the base `distance_m` along its heading and waits until odometry says it has
/// arrived (or stopped).
pub fn translate_base_arrived(
    robot: &mut impl Robot,
    distance_m: f64,
    timeout: Duration,
    settings: &SettleSettings,
) -> Result<MoveOutcome> {
    let start = robot.base_odometry()?;
    let (sin, cos) = start.yaw.sin_cos();
    let target = BasePose::new(
        start.x + distance_m * cos,
        start.y + distance_m * sin,
        start.yaw,
    );
    let outcome = robot.translate_base(distance_m, timeout)?;
    let tight = SettleSettings {
        base_arrived_m: settings
            .base_arrived_m
            .min(MOTION_LEFT_FRACTION * distance_m.abs()),
        ..*settings
    };
    arrive(robot, &[], Some(&target), &tight)?;
    Ok(outcome)
}

/// Moves joints and waits until they are there (or stopped).
pub fn move_joints_arrived(
    robot: &mut impl Robot,
    goals: &[JointGoal],
    timeout: Duration,
    settings: &SettleSettings,
) -> Result<MoveOutcome> {
    let outcome = robot.move_joints(goals, timeout)?;
    arrive(robot, goals, None, settings)?;
    Ok(outcome)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(arm: f64) -> JointState {
        JointState {
            name: vec!["joint_arm".into(), "joint_lift".into()],
            position: vec![arm, 0.6],
            ..Default::default()
        }
    }

    #[test]
    fn a_joint_or_the_base_moving_counts_as_motion() {
        let s = SettleSettings::default();
        let base = BasePose::default();
        // 1 mm in 50 ms is 2 cm/s: moving; 0.2 mm is 4 mm/s: still.
        assert!(moved(
            (&state(0.1), &base),
            (&state(0.101), &base),
            0.05,
            &s
        ));
        assert!(!moved(
            (&state(0.1), &base),
            (&state(0.1002), &base),
            0.05,
            &s
        ));
        let turned = BasePose::new(0.0, 0.0, 0.01);
        assert!(moved(
            (&state(0.1), &base),
            (&state(0.1), &turned),
            0.05,
            &s
        ));
        let drove = BasePose::new(0.002, 0.0, 0.0);
        assert!(moved((&state(0.1), &base), (&state(0.1), &drove), 0.05, &s));
    }

    #[test]
    fn a_goal_has_arrived_within_the_tight_tolerance_and_no_target_never_arrives() {
        let s = SettleSettings::default();
        let base = BasePose::default();
        let goal = [JointGoal::to(DriverJoint::Arm, 0.1)];
        assert!(arrived((&state(0.1015), &base), &goal, None, &s));
        // Within the driver's 8 mm, not within 2 mm: still on its way.
        assert!(!arrived((&state(0.106), &base), &goal, None, &s));
        assert!(!arrived((&state(0.1), &base), &[], None, &s));
        let turned = BasePose::new(0.0, 0.0, 0.05);
        assert!(!arrived((&state(0.1), &base), &goal, Some(&turned), &s));
        assert!(arrived((&state(0.1), &turned), &goal, Some(&turned), &s));
        // A joint the state does not carry has not arrived.
        let head = [JointGoal::to(DriverJoint::HeadPan, 0.0)];
        assert!(!arrived((&state(0.1), &base), &head, None, &s));
    }
}
