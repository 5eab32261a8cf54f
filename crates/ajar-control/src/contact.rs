//! The last centimetre by touch.
//!
//! Perception leaves the handle a centimetre or two off; the arm finds it by feel. Drawers and
//! right-hinged doors: extend the arm in 1 cm guarded steps until the arm's effort passes the
//! threshold (the firmware's guarded contact). Left-hinged doors, where the arm runs nearly
//! parallel to the front: retract 5 cm, turn the base 1 degree counter-clockwise, extend 5 cm
//! guarded, until contact. The authors' loops had no bound; these stop after a set distance or
//! angle and say so.

use std::time::Duration;

use serde::Serialize;

use ajar_core::{ArticulationKind, Error, Result};
use ajar_robot::{DriverJoint, JointGoal, MoveOutcome, Robot};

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
    /// Timeout per motion (s).
    pub timeout_s: f64,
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
            timeout_s: 10.0,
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

fn guarded_arm(
    robot: &mut impl Robot,
    to: f64,
    settings: &CorrectionSettings,
) -> Result<MoveOutcome> {
    robot.move_joints(
        &[JointGoal::to(DriverJoint::Arm, to).guarded(settings.contact_effort_pct)],
        Duration::from_secs_f64(settings.timeout_s),
    )
}

/// Moves until the gripper touches the front, within the settings' bounds.
pub fn correct_by_touch(
    robot: &mut impl Robot,
    kind: ArticulationKind,
    arm_upper: f64,
    settings: &CorrectionSettings,
) -> Result<CorrectionReport> {
    let start = arm_position(robot)?;
    let fail = |why: String| Error::Infeasible {
        what: "contact correction".into(),
        why,
    };
    match kind {
        ArticulationKind::Drawer | ArticulationKind::RightHinged => {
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
        ArticulationKind::LeftHinged => {
            let steps = (settings.max_turn_rad / settings.turn_step_rad).ceil() as usize;
            let timeout = Duration::from_secs_f64(settings.timeout_s);
            for k in 1..=steps {
                let here = arm_position(robot)?;
                let back = (here - settings.retract_m).max(0.0);
                robot.move_joints(&[JointGoal::to(DriverJoint::Arm, back)], timeout)?;
                robot.rotate_base(settings.turn_step_rad, timeout)?;
                let out = (back + settings.retract_m).min(arm_upper);
                if let MoveOutcome::Contact { effort_pct, .. } = guarded_arm(robot, out, settings)?
                {
                    return Ok(CorrectionReport {
                        extended_m: arm_position(robot)? - start,
                        turned_rad: settings.turn_step_rad * k as f64,
                        steps: k,
                        contact_effort_pct: effort_pct,
                    });
                }
            }
            Err(fail(format!(
                "no contact within {:.0} degrees of turning",
                settings.max_turn_rad.to_degrees()
            )))
        }
        other => Err(fail(format!("{other:?} fronts are not supported yet"))),
    }
}
