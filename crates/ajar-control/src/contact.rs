//! The last centimetre by touch.
//!
//! Perception leaves the handle a centimetre or two off; the arm finds it by feel, moving the
//! gripper along its approach direction until it meets the front:
//!
//! - [`TouchMotion::Extend`]: the approach runs along the arm (drawers and right-hinged doors in
//!   the authors' stances): extend the arm in 1 cm guarded steps until the arm's effort passes
//!   the threshold (the firmware's guarded contact).
//! - [`TouchMotion::Turn`]: the approach runs across the arm (left-hinged doors in the authors'
//!   stance, the arm nearly parallel to the front): retract 5 cm, turn the base 1 degree toward
//!   the front, extend 5 cm guarded, until contact: the base stalls on the front, the wrist-yaw
//!   servo's load changes, or the extension is stopped.
//!
//! The authors chose the motion by articulation type ([`TouchMotion::for_kind`]);
//! [`TouchMotion::for_approach`] chooses it from where the gripper actually points, which is what
//! matters once the planner is free to pick the stance. The authors' loops had no bound; these
//! stop after a set distance or angle and say so.

use std::time::Duration;

use serde::Serialize;

use nalgebra::Vector3;

use ajar_core::{ArticulationKind, Error, Result};
use ajar_robot::{Configuration, DriverJoint, JointGoal, MoveOutcome, Robot, StretchModel};

use crate::settle::{move_joints_arrived, rotate_base_arrived, settle, SettleSettings};

/// How the gripper closes the last gap to the front.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TouchMotion {
    /// Extend the arm.
    Extend,
    /// Turn the base; `sense` +1 turns counter-clockwise (seen from above), -1 clockwise.
    Turn {
        /// Direction of the turn that moves the gripper toward the front.
        sense: f64,
    },
}

impl TouchMotion {
    /// The authors' rule: extend for drawers and right-hinged doors, turn counter-clockwise for
    /// left-hinged ones; `None` for kinds they did not handle.
    pub fn for_kind(kind: ArticulationKind) -> Option<TouchMotion> {
        match kind {
            ArticulationKind::Drawer | ArticulationKind::RightHinged => Some(TouchMotion::Extend),
            ArticulationKind::LeftHinged => Some(TouchMotion::Turn { sense: 1.0 }),
            _ => None,
        }
    }

    /// The motion that moves the grasp centre most nearly along the gripper's approach at `q`:
    /// the arm (it extends along base -y) when the approach is within 45 degrees of it, else
    /// the base turn whose sense carries the grasp centre forward along the approach.
    pub fn for_approach(model: &StretchModel, q: &Configuration) -> TouchMotion {
        let base_from_grasp = model.grasp_center(q);
        let approach = base_from_grasp.rotation * Vector3::x();
        if approach.dot(&-Vector3::y()) >= std::f64::consts::FRAC_1_SQRT_2 {
            return TouchMotion::Extend;
        }
        let p = base_from_grasp.translation.vector;
        // Velocity of the grasp centre for a unit counter-clockwise turn: z x p.
        let turning = Vector3::new(-p.y, p.x, 0.0);
        TouchMotion::Turn {
            sense: if turning.dot(&approach) >= 0.0 {
                1.0
            } else {
                -1.0
            },
        }
    }
}

/// Bounds and thresholds of the correction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectionSettings {
    /// Arm step (m).
    pub step_m: f64,
    /// Most the arm may extend in search (m).
    pub max_extension_m: f64,
    /// Base turn per step for left-hinged doors (rad).
    pub turn_step_rad: f64,
    /// Most the base may turn in search (rad).
    pub max_turn_rad: f64,
    /// Retract/extend distance around each turn (m).
    pub retract_m: f64,
    /// Guarded-move threshold (effort_pct).
    pub contact_effort_pct: f64,
    /// A change of the wrist-yaw servo's load past this means the gripper met something while
    /// the base turned (effort_pct).
    pub wrist_yaw_change_pct: f64,
    /// Timeout per motion (s).
    pub timeout_s: f64,
    /// Waiting for the arm and base to stop between steps (a 1 degree turn is "done" at once
    /// for a driver whose base tolerance is 6 degrees).
    pub settle: SettleSettings,
}

impl Default for CorrectionSettings {
    fn default() -> Self {
        Self {
            step_m: 0.01,
            max_extension_m: 0.15,
            turn_step_rad: 1f64.to_radians(),
            max_turn_rad: 20f64.to_radians(),
            retract_m: 0.05,
            contact_effort_pct: 40.0,
            wrist_yaw_change_pct: 10.0,
            timeout_s: 10.0,
            settle: SettleSettings::default(),
        }
    }
}

/// What the correction found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CorrectionReport {
    /// Arm extension added before contact (m).
    pub extended_m: f64,
    /// Base turn added before contact (rad).
    pub turned_rad: f64,
    /// Guarded steps taken.
    pub steps: usize,
    /// The effort at contact (effort_pct).
    pub contact_effort_pct: f64,
}

fn arm_position(robot: &mut impl Robot) -> Result<f64> {
    robot
        .joint_state()?
        .position_of("joint_arm")
        .ok_or_else(|| Error::invalid("joint state", "joint_arm is missing"))
}

fn wrist_yaw_load(robot: &mut impl Robot) -> Result<f64> {
    Ok(robot
        .joint_state()?
        .effort_of(DriverJoint::WristYaw.name())
        .unwrap_or(0.0))
}

fn guarded_arm(
    robot: &mut impl Robot,
    to: f64,
    settings: &CorrectionSettings,
) -> Result<MoveOutcome> {
    let outcome = robot.move_joints(
        &[JointGoal::to(DriverJoint::Arm, to).guarded(settings.contact_effort_pct)],
        Duration::from_secs_f64(settings.timeout_s),
    )?;
    // At rest, not merely arrived: the arm's effort settles too before the next step reads it.
    settle(robot, &settings.settle)?;
    Ok(outcome)
}

/// Moves until the gripper touches the front, within the settings' bounds.
pub fn correct_by_touch(
    robot: &mut impl Robot,
    motion: TouchMotion,
    arm_upper: f64,
    settings: &CorrectionSettings,
) -> Result<CorrectionReport> {
    let start = arm_position(robot)?;
    let fail = |why: String| Error::Infeasible {
        what: "contact correction".into(),
        why,
    };
    match motion {
        TouchMotion::Extend => {
            let steps = (settings.max_extension_m / settings.step_m).ceil() as usize;
            for k in 1..=steps {
                let goal = (start + settings.step_m * k as f64).min(arm_upper);
                if let MoveOutcome::Contact { effort_pct, .. } = guarded_arm(robot, goal, settings)?
                {
                    return Ok(CorrectionReport {
                        extended_m: arm_position(robot)? - start,
                        turned_rad: 0.0,
                        steps: k,
                        contact_effort_pct: effort_pct,
                    });
                }
                if goal >= arm_upper {
                    return Err(fail(format!(
                        "the arm reached its limit ({arm_upper} m) without touching anything"
                    )));
                }
            }
            Err(fail(format!(
                "no contact within {:.0} cm of extension",
                settings.max_extension_m * 100.0
            )))
        }
        TouchMotion::Turn { sense } => {
            let steps = (settings.max_turn_rad / settings.turn_step_rad).ceil() as usize;
            let timeout = Duration::from_secs_f64(settings.timeout_s);
            let resting_load = wrist_yaw_load(robot)?;
            for k in 1..=steps {
                let here = arm_position(robot)?;
                let back = (here - settings.retract_m).max(0.0);
                let retract = [JointGoal::to(DriverJoint::Arm, back)];
                move_joints_arrived(robot, &retract, timeout, &settings.settle)?;
                let turn = rotate_base_arrived(
                    robot,
                    sense * settings.turn_step_rad,
                    timeout,
                    &settings.settle,
                )?;
                let load_change = (wrist_yaw_load(robot)? - resting_load).abs();
                let out = (back + settings.retract_m).min(arm_upper);
                let extension = guarded_arm(robot, out, settings)?;
                let effort = match (turn, extension) {
                    (MoveOutcome::Contact { effort_pct, .. }, _)
                    | (_, MoveOutcome::Contact { effort_pct, .. }) => Some(effort_pct),
                    _ if load_change > settings.wrist_yaw_change_pct => Some(load_change),
                    _ => None,
                };
                if let Some(contact_effort_pct) = effort {
                    return Ok(CorrectionReport {
                        extended_m: arm_position(robot)? - start,
                        turned_rad: sense * settings.turn_step_rad * k as f64,
                        steps: k,
                        contact_effort_pct,
                    });
                }
            }
            Err(fail(format!(
                "no contact within {:.0} degrees of turning",
                settings.max_turn_rad.to_degrees()
            )))
        }
    }
}
