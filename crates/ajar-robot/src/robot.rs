//! The `Robot` trait: what ajar needs from a Stretch, whichever backend drives it.
//!
//! Every call blocks until the motion ends or its timeout passes, and reports how it ended, so a
//! skill written against this trait runs unchanged on the simulator and on a real robot through
//! stretch_driver (FollowJointTrajectory goals with per-point effort thresholds for guarded
//! moves, `translate_mobile_base` / `rotate_mobile_base` in position mode, `/stop_the_robot`).
//! Nothing here knows about a simulator.

use std::time::Duration;

use serde::{Deserialize, Serialize};

use ajar_core::{BasePose, JointState, Result, RgbdFrame};

use crate::stretch::DriverJoint;

/// How a motion ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "outcome", rename_all = "snake_case")]
pub enum MoveOutcome {
    /// Every joint reached its goal.
    Reached,
    /// A guarded joint's effort passed its threshold and the joint stopped (stretch_driver's
    /// error code 100).
    Contact {
        /// The joint that felt it.
        joint: String,
        /// Its filtered effort when it stopped (effort_pct).
        effort_pct: f64,
    },
    /// A joint stopped at its position limit before the goal.
    Limit {
        /// The joint.
        joint: String,
    },
    /// The timeout passed first; the robot was stopped.
    Timeout,
}

/// One joint's goal in a [`Robot::move_joints`] call.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointGoal {
    /// Which joint.
    pub joint: DriverJoint,
    /// Target position (m or rad).
    pub position: f64,
    /// Speed (m/s or rad/s); `None` = the joint's default speed.
    pub velocity: Option<f64>,
    /// Guarded move: stop when the effort leaves (negative, positive) effort_pct. Only the lift
    /// and arm support it, as on the real robot.
    pub contact_effort_pct: Option<(f64, f64)>,
}

impl JointGoal {
    /// An unguarded goal at the default speed.
    pub fn to(joint: DriverJoint, position: f64) -> Self {
        Self {
            joint,
            position,
            velocity: None,
            contact_effort_pct: None,
        }
    }

    /// The same goal, guarded by symmetric effort thresholds.
    pub fn guarded(mut self, threshold_pct: f64) -> Self {
        self.contact_effort_pct = Some((-threshold_pct, threshold_pct));
        self
    }
}

/// A Stretch RE2, simulated or real.
pub trait Robot {
    /// Current joint positions, velocities and efforts with the driver's names.
    fn joint_state(&mut self) -> Result<JointState>;

    /// The latest aligned colour and depth frame from the head camera (raw orientation).
    fn camera_frame(&mut self) -> Result<RgbdFrame>;

    /// Moves the given joints together and blocks until they arrive, a guarded joint feels
    /// contact, a limit stops them, or `timeout` passes (then the robot is stopped).
    fn move_joints(&mut self, goals: &[JointGoal], timeout: Duration) -> Result<MoveOutcome>;

    /// Drives the base straight along its heading by `distance_m` (negative = backwards).
    fn translate_base(&mut self, distance_m: f64, timeout: Duration) -> Result<MoveOutcome>;

    /// Turns the base in place by `angle_rad` (positive = counter-clockwise from above).
    fn rotate_base(&mut self, angle_rad: f64, timeout: Duration) -> Result<MoveOutcome>;

    /// Where the base believes it is: wheel odometry integrated since start-up, in the odometry
    /// frame (`/odom` on the real robot). On carpet this drifts from the truth.
    fn base_odometry(&mut self) -> Result<BasePose>;

    /// Stops every motion now.
    fn stop(&mut self) -> Result<()>;

    /// Gets the robot ready for a skill: the driver in position mode (joint goals are refused in
    /// navigation mode, and the driver keeps its mode from an earlier session) and the robot
    /// homed (an unhomed Stretch moves neither lift nor arm). An error says which, and why.
    fn prepare(&mut self) -> Result<()> {
        Ok(())
    }

    /// Whether the robot is homed (stretch_driver's `/is_homed`), where the backend knows:
    /// an unhomed Stretch moves neither lift nor arm, and every goal for them times out.
    fn is_homed(&mut self) -> Option<bool> {
        None
    }

    /// Homes the robot (stretch_driver's `/home_the_robot`: lift, arm and gripper find their
    /// ends, the joints move).
    fn home(&mut self) -> Result<()> {
        Ok(())
    }

    /// Lets `duration` pass: motions the driver already reported done may still be under way
    /// (it reports success once every joint is within its tolerance), and go on meanwhile.
    fn wait(&mut self, duration: Duration) -> Result<()> {
        std::thread::sleep(duration);
        Ok(())
    }

    /// Seconds on the robot's own clock, for timing stages: simulated time in the simulator
    /// (which runs faster or slower than the wall), `None` where the backend has no clock of its
    /// own (then the wall clock is the robot's).
    fn clock_s(&mut self) -> Option<f64> {
        None
    }
}
