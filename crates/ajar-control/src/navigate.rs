//! Driving the base to a planned pose: rotate toward it, translate, rotate to its heading.
//!
//! The target is given in the base frame where the robot stands now (x forward, y left). Motions
//! are open loop on the real robot (position mode: `rotate_mobile_base`, `translate_mobile_base`);
//! the report carries odometry before and after so a caller can look again and correct.
//!
//! stretch_driver gives every goal a fixed 10 s (`joint_trajectory_server.py`,
//! `default_goal_timeout_s`) and the base drives at about 0.1 m/s, so a long motion is sent in
//! pieces of at most [`NavigationSettings::max_piece_m`] and [`NavigationSettings::max_piece_rad`],
//! and the base is let come to rest after each (the driver reports a base goal done within 5 mm
//! or 6 degrees of it, and the wheels go on turning).

use std::time::Duration;

use serde::Serialize;

use ajar_core::{BasePose, Error, Result};
use ajar_robot::{MoveOutcome, Robot};

use crate::settle::{settle, SettleSettings};

/// Bounds of a navigation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavigationSettings {
    /// Longest translation accepted (m).
    pub max_distance_m: f64,
    /// Shorter translations than this are skipped (m).
    pub min_distance_m: f64,
    /// Timeout per motion (s).
    pub timeout_s: f64,
    /// Longest translation sent as one goal (m): well inside the driver's 10 s at 0.1 m/s.
    pub max_piece_m: f64,
    /// Largest rotation sent as one goal (rad).
    pub max_piece_rad: f64,
    /// Waiting for the base to stop after each piece.
    pub settle: SettleSettings,
}

impl Default for NavigationSettings {
    fn default() -> Self {
        Self {
            max_distance_m: 3.0,
            min_distance_m: 0.005,
            timeout_s: 60.0,
            max_piece_m: 0.6,
            max_piece_rad: 0.8,
            settle: SettleSettings::default(),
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

/// An angle in [-pi, pi).
pub(crate) fn wrap(angle: f64) -> f64 {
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

/// `total` in equal pieces of at most `largest` (none for zero).
fn pieces(total: f64, largest: f64) -> impl Iterator<Item = f64> {
    let n = if total == 0.0 {
        0
    } else {
        (total.abs() / largest.max(1e-3)).ceil().max(1.0) as usize
    };
    std::iter::repeat_n(total / n.max(1) as f64, n)
}

/// Drives to `target` (current base frame) by rotate-translate-rotate.
pub fn navigate<R: Robot>(
    robot: &mut R,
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
    let rotate = |robot: &mut R, angle: f64, what: &str| -> Result<()> {
        for piece in pieces(angle, settings.max_piece_rad) {
            expect_reached(robot.rotate_base(piece, timeout)?, what)?;
            settle(robot, &settings.settle)?;
        }
        Ok(())
    };
    if rotate_1 != 0.0 {
        rotate(robot, rotate_1, "the first rotation")?;
    }
    for piece in pieces(translate, settings.max_piece_m) {
        expect_reached(robot.translate_base(piece, timeout)?, "the translation")?;
        settle(robot, &settings.settle)?;
    }
    if rotate_2.abs() > 1e-6 {
        rotate(robot, rotate_2, "the final rotation")?;
    }
    Ok(NavigationReport {
        rotate_1_rad: rotate_1,
        translate_m: translate,
        rotate_2_rad: rotate_2,
        odometry_start,
        odometry_end: robot.base_odometry()?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_motion_goes_in_equal_pieces_no_larger_than_allowed() {
        let p: Vec<f64> = pieces(1.5, 0.6).collect();
        assert_eq!(p.len(), 3);
        assert!(p.iter().all(|x| (x - 0.5).abs() < 1e-12));
        let back: Vec<f64> = pieces(-0.3, 0.6).collect();
        assert_eq!(back, [-0.3]);
        assert_eq!(pieces(0.0, 0.6).count(), 0);
    }
}
