//! Small geometry and command helpers the stages share: base motion between two whole-body
//! poses, interpolation of the arm's joints, how finely to split a pull step, and the planning
//! scene carried into the frame where the robot stood after navigating.

use nalgebra::Point3;

use ajar_core::{BasePose, Primitive, Result};
use ajar_robot::{Configuration, DriverJoint, JointGoal, Robot};

use super::{SceneFn, SkillSettings};

/// The base motion between two whole-body poses (both in one frame), as a navigation target in
/// the first one's base frame.
pub(super) fn relative(from: &BasePose, to: &BasePose) -> BasePose {
    let p = from.world_from_base().inverse() * Point3::new(to.x, to.y, 0.0);
    BasePose::new(p.x, p.y, to.yaw - from.yaw)
}

pub(super) fn holding<R: Robot>(robot: &mut R, settings: &SkillSettings) -> Result<bool> {
    let state = robot.joint_state()?;
    Ok(state.effort_of(DriverJoint::Gripper.name()).unwrap_or(0.0) >= settings.holding_load_pct)
}

/// Joint values a fraction `t` of the way from `a` to `b` (arm, lift and wrist).
pub(super) fn lerp(a: &Configuration, b: &Configuration, t: f64) -> Configuration {
    let mix = |x: f64, y: f64| x + (y - x) * t;
    Configuration {
        lift: mix(a.lift, b.lift),
        arm: mix(a.arm, b.arm),
        wrist_yaw: mix(a.wrist_yaw, b.wrist_yaw),
        wrist_pitch: mix(a.wrist_pitch, b.wrist_pitch),
        wrist_roll: mix(a.wrist_roll, b.wrist_roll),
        ..*b
    }
}

/// Increments that move the hand about `size_m` each between two waypoints (1 to 12): base
/// turns count at the arm's reach (~0.6 m), wrist turns at the gripper's (~0.25 m).
pub(super) fn increments(
    step: &BasePose,
    a: &Configuration,
    b: &Configuration,
    size_m: f64,
) -> usize {
    let travel = [
        step.x.hypot(step.y),
        step.yaw.abs() * 0.6,
        (b.lift - a.lift).abs(),
        (b.arm - a.arm).abs(),
        (b.wrist_yaw - a.wrist_yaw).abs() * 0.25,
        (b.wrist_pitch - a.wrist_pitch).abs() * 0.25,
    ]
    .into_iter()
    .fold(0.0, f64::max);
    ((travel / size_m.max(1e-3)).ceil() as usize).clamp(1, 12)
}

pub(super) fn arm_goals(q: &Configuration) -> Vec<JointGoal> {
    vec![
        JointGoal::to(DriverJoint::Lift, q.lift),
        JointGoal::to(DriverJoint::WristYaw, q.wrist_yaw),
        JointGoal::to(DriverJoint::WristPitch, q.wrist_pitch),
        JointGoal::to(DriverJoint::WristRoll, q.wrist_roll),
    ]
}

/// The planning scene in the frame where the robot stood after navigating, given that it now
/// stands at `current` in that frame.
pub(super) fn scene_in<R: Robot>(
    robot: &mut R,
    scene: &mut SceneFn<'_, R>,
    current: &BasePose,
) -> Result<Vec<Primitive>> {
    let frame_from_base = current.world_from_base();
    Ok(scene(robot)?
        .into_iter()
        .map(|p| Primitive {
            frame_from_shape: frame_from_base * p.frame_from_shape,
            ..p
        })
        .collect())
}
