//! Small geometry and command helpers the stages share: base motion between two whole-body
//! poses, interpolation of the arm's joints, how finely to split a pull step, and the planning
//! scene carried into the frame where the robot stood after navigating.

use nalgebra::Point3;

use ajar_core::{BasePose, Result};
use ajar_robot::{Configuration, DriverJoint, JointGoal, Robot, StretchModel};

use super::SkillSettings;

/// The base motion between two whole-body poses (both in one frame), as a navigation target in
/// the first one's base frame. Its turn is the shorter way round, within [-pi, pi): a planner
/// may hand back a yaw many turns away (the authors' solver, executed as returned, gave a step
/// of 386 rad, 61.5 turns), and a turn of that size sent to a driver would spin the base on the
/// spot.
pub(super) fn relative(from: &BasePose, to: &BasePose) -> BasePose {
    let p = from.world_from_base().inverse() * Point3::new(to.x, to.y, 0.0);
    BasePose::new(p.x, p.y, crate::navigate::wrap(to.yaw - from.yaw))
}

/// How far short of closed the fingers must have stopped for something to be between them
/// (rad): a 1 cm bar holds them about 0.03 rad open of where their tips meet.
const FINGERS_STOPPED_SHORT_RAD: f64 = 0.02;

/// Whether the gripper holds something: the size of its servo's load past the holding
/// threshold, with the fingers stopped short of closed. Closed is where `model`'s fingertips
/// meet (a Stretch's fingers closed on nothing squeeze each other there, and the servo reads
/// the same load as on a handle), or the closed command if that comes first.
pub(super) fn holding<R: Robot>(
    robot: &mut R,
    model: &StretchModel,
    settings: &SkillSettings,
) -> Result<bool> {
    let state = robot.joint_state()?;
    let gripper = DriverJoint::Gripper.name();
    // The servo's load is signed (squeezing reads negative on a Stretch): its size counts.
    let load = state.effort_of(gripper).unwrap_or(0.0).abs();
    let closed = model
        .fingers_meet_rad()
        .map_or(settings.gripper_closed, |meet| {
            meet.max(settings.gripper_closed)
        });
    // Fingers that closed all the way hold nothing, whatever the load.
    let fingers = state.position_of(gripper).unwrap_or(closed);
    Ok(load >= settings.holding_load_pct && fingers > closed + FINGERS_STOPPED_SHORT_RAD)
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

/// Goals for the lift and the wrist joints the robot has (an RE2 without the dex wrist refuses
/// any goal naming pitch or roll with -2, INVALID_JOINTS).
pub(super) fn arm_goals(model: &StretchModel, q: &Configuration) -> Vec<JointGoal> {
    [
        JointGoal::to(DriverJoint::Lift, q.lift),
        JointGoal::to(DriverJoint::WristYaw, q.wrist_yaw),
        JointGoal::to(DriverJoint::WristPitch, q.wrist_pitch),
        JointGoal::to(DriverJoint::WristRoll, q.wrist_roll),
    ]
    .into_iter()
    .filter(|g| model.joint(g.joint).present)
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_base_step_turns_the_shorter_way_whatever_whole_turns_the_plan_adds() {
        let from = BasePose::new(0.5, -0.2, 0.3);
        for turns in [-61.0, -1.0, 0.0, 1.0, 61.0] {
            let to = BasePose::new(0.9, 0.1, 0.3 + 0.25 + turns * std::f64::consts::TAU);
            let step = relative(&from, &to);
            assert!(
                (step.yaw - 0.25).abs() < 1e-6,
                "{turns} turns: {}",
                step.yaw
            );
            // The position part does not depend on the yaw's turns.
            let (s, c) = 0.3f64.sin_cos();
            let (dx, dy) = (0.4, 0.3);
            assert!((step.x - (c * dx + s * dy)).abs() < 1e-9);
            assert!((step.y - (-s * dx + c * dy)).abs() < 1e-9);
        }
        let back = relative(&from, &BasePose::new(0.5, -0.2, 0.3 - 3.0));
        assert!((back.yaw + 3.0).abs() < 1e-9, "{}", back.yaw);
    }

    #[test]
    fn without_the_dex_wrist_no_goal_names_pitch_or_roll() {
        let q = Configuration {
            lift: 0.6,
            wrist_pitch: -0.3,
            wrist_roll: 0.2,
            ..Default::default()
        };
        let dex = StretchModel::builtin();
        let named = |goals: Vec<JointGoal>| goals.iter().map(|g| g.joint).collect::<Vec<_>>();
        assert_eq!(
            named(arm_goals(&dex, &q)),
            [
                DriverJoint::Lift,
                DriverJoint::WristYaw,
                DriverJoint::WristPitch,
                DriverJoint::WristRoll
            ]
        );
        // The official standard-gripper RE2 (read where it lies; skipped without ../shared).
        let urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(
            "../../../shared/robots/stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_gripper.urdf",
        );
        if !urdf.exists() {
            eprintln!("skipped: {} is absent", urdf.display());
            return;
        }
        let standard = StretchModel::from_urdf_file(&urdf).unwrap();
        assert!(!standard.has_dex_wrist());
        assert_eq!(
            named(arm_goals(&standard, &q)),
            [DriverJoint::Lift, DriverJoint::WristYaw]
        );
    }
}
