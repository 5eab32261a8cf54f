//! Speed and effort limits of the Stretch RE2 that a URDF does not carry.
//!
//! URDFs give position limits (the model reads those from the tree) but list 1.0 as every
//! velocity. The figures here are Hello Robot's stretch_body defaults (see ARCHITECTURE.md,
//! 'The Stretch and its driver'); where no source gave a figure (wrist pitch and roll, head,
//! gripper) the value is a conservative 1 rad/s, marked as such.

use serde::Serialize;

/// Limits of one driver joint beyond its position range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MotionLimits {
    /// Fastest allowed speed (m/s or rad/s).
    pub max_velocity: f64,
    /// Speed the driver uses by default (m/s or rad/s).
    pub default_velocity: f64,
    /// Contact thresholds on the `effort_pct` scale (100 x current / 4.35 A) for guarded moves:
    /// the default (negative, positive) pair and the largest allowed pair; `None` for Dynamixel
    /// joints, which report load but have no guarded mode.
    pub contact_effort_pct: Option<ContactEffort>,
}

/// Guarded-move effort thresholds (effort_pct).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ContactEffort {
    /// Default thresholds (pushing negative, pushing positive).
    pub default: (f64, f64),
    /// Largest thresholds the firmware accepts.
    pub max: (f64, f64),
}

/// Lift: 0.15 m/s max, 0.11 default; contact thresholds [-10, 69].
pub(crate) const LIFT: MotionLimits = MotionLimits {
    max_velocity: 0.15,
    default_velocity: 0.11,
    contact_effort_pct: Some(ContactEffort {
        default: (-10.0, 69.0),
        max: (-10.0, 69.0),
    }),
};

/// Telescoping arm: 0.4 m/s max, 0.14 default; contact +-55 default, +-90 max.
pub(crate) const ARM: MotionLimits = MotionLimits {
    max_velocity: 0.4,
    default_velocity: 0.14,
    contact_effort_pct: Some(ContactEffort {
        default: (-55.0, 55.0),
        max: (-90.0, 90.0),
    }),
};

/// Wrist yaw: 3 rad/s max.
pub(crate) const WRIST_YAW: MotionLimits = MotionLimits {
    max_velocity: 3.0,
    default_velocity: 1.0,
    contact_effort_pct: None,
};

/// Dex wrist pitch and roll, head pan and tilt, gripper: conservative 1 rad/s (no source figure).
pub(crate) const SERVO: MotionLimits = MotionLimits {
    max_velocity: 1.0,
    default_velocity: 0.5,
    contact_effort_pct: None,
};

/// Speed limits of the differential-drive base.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BaseLimits {
    /// Fastest wheel surface speed (m/s).
    pub max_wheel_speed: f64,
    /// Translation speed cap while the arm is extended (m/s).
    pub max_speed_arm_out: f64,
    /// Distance between the wheel contact points (m).
    pub wheel_track: f64,
    /// The authors' open-loop navigation speeds: translation (m/s) and rotation (rad/s).
    pub navigation_speed: (f64, f64),
}

impl BaseLimits {
    /// Fastest rotation in place (rad/s): both wheels at full speed in opposite directions.
    pub fn max_yaw_rate(&self) -> f64 {
        2.0 * self.max_wheel_speed / self.wheel_track
    }
}

/// Stretch RE2 base: 0.3 m/s per wheel, 0.1 m/s with the arm out, wheels 0.3407 m apart.
pub const BASE_LIMITS: BaseLimits = BaseLimits {
    max_wheel_speed: 0.3,
    max_speed_arm_out: 0.1,
    wheel_track: 2.0 * 0.17035,
    navigation_speed: (0.08, 0.1),
};
