//! Driving the base to a planned pose: rotate toward it, translate, rotate to its heading.
//!
//! The target is given in the base frame where the robot stands now (x forward, y left). Motions
//! are open loop on the real robot (position mode: `rotate_mobile_base`, `translate_mobile_base`);
//! the report carries odometry before and after so a caller can look again and correct.

use std::time::Duration;

use serde::Serialize;

use ajar_core::{BasePose, Error, Result};
use ajar_robot::{MoveOutcome, Robot};

/// Bounds of a navigation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavigationSettings {
    /// Longest translation accepted (m).
    pub max_distance_m: f64,
    /// Shorter translations than this are skipped (m).
    pub min_distance_m: f64,
    /// Timeout per motion (s).
    pub timeout_s: f64,
}

impl Default for NavigationSettings {
    fn default() -> Self {
        Self {
            max_distance_m: 3.0,
            min_distance_m: 0.005,
            timeout_s: 60.0,
        }
    }
}

/// What a navigation did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NavigationReport {
    /// First rotation (rad).
    pub rotate_1_rad: f64,
    /// Translation (m).
    pub translate_m: f64,
    /// Final rotation (rad).
    pub rotate_2_rad: f64,
    /// Odometry before.
    pub odometry_start: BasePose,
    /// Odometry after.
    pub odometry_end: BasePose,
}

fn wrap(angle: f64) -> f64 {
    (angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

fn expect_reached(outcome: MoveOutcome, what: &str) -> Result<()> {
    match outcome {
        MoveOutcome::Reached => Ok(()),
        other => Err(Error::Infeasible {
            what: what.to_string(),
            why: format!("the base stopped: {other:?}"),
        }),
    }
}

/// Drives to `target` (current base frame) by rotate-translate-rotate.
pub fn navigate(
    robot: &mut impl Robot,
    target: &BasePose,
    settings: &NavigationSettings,
) -> Result<NavigationReport> {
    target.validate("navigation target")?;
    let distance = target.x.hypot(target.y);
    if distance > settings.max_distance_m {
        return Err(Error::Infeasible {
            what: format!("driving {distance:.2} m"),
            why: format!(
                "more than the {:.1} m a navigation may cover",
                settings.max_distance_m
            ),
        });
    }
    let timeout = Duration::from_secs_f64(settings.timeout_s);
    let odometry_start = robot.base_odometry()?;
    let (rotate_1, translate, rotate_2) = if distance < settings.min_distance_m {
        (0.0, 0.0, wrap(target.yaw))
    } else {
        let heading = target.y.atan2(target.x);
        // Drive backwards when the target lies behind: turn less.
        let (heading, signed) = if heading.abs() > std::f64::consts::FRAC_PI_2 {
            (wrap(heading + std::f64::consts::PI), -distance)
        } else {
            (heading, distance)
        };
        (heading, signed, wrap(target.yaw - heading))
    };
    if rotate_1 != 0.0 {
        expect_reached(robot.rotate_base(rotate_1, timeout)?, "the first rotation")?;
    }
    if translate != 0.0 {
        expect_reached(robot.translate_base(translate, timeout)?, "the translation")?;
    }
    if rotate_2.abs() > 1e-6 {
        expect_reached(robot.rotate_base(rotate_2, timeout)?, "the final rotation")?;
    }
    Ok(NavigationReport {
        rotate_1_rad: rotate_1,
        translate_m: translate,
        rotate_2_rad: rotate_2,
        odometry_start,
        odometry_end: robot.base_odometry()?,
    })
}
