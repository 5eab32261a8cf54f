//! The joints stretch_driver commands and reports, how each maps onto the tree's joints, and what
//! a loaded model knows about each (presence, position and motion limits).

use serde::Serialize;

use crate::limits::{self, MotionLimits};
use crate::tree::{JointKind, PositionLimits};

/// The joints stretch_driver commands and reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
pub enum DriverJoint {
    /// `joint_lift`, m.
    Lift,
    /// `joint_arm`, m (sum of the four telescoping segments).
    Arm,
    /// `joint_wrist_yaw`, rad.
    WristYaw,
    /// `joint_wrist_pitch`, rad (dex wrist).
    WristPitch,
    /// `joint_wrist_roll`, rad (dex wrist).
    WristRoll,
    /// `joint_gripper_finger_left`, rad of finger opening (both fingers follow).
    Gripper,
    /// `joint_head_pan`, rad.
    HeadPan,
    /// `joint_head_tilt`, rad.
    HeadTilt,
}

impl DriverJoint {
    /// All driver joints in [`Configuration`] order.
    pub const ALL: [DriverJoint; 8] = [
        DriverJoint::Lift,
        DriverJoint::Arm,
        DriverJoint::WristYaw,
        DriverJoint::WristPitch,
        DriverJoint::WristRoll,
        DriverJoint::Gripper,
        DriverJoint::HeadPan,
        DriverJoint::HeadTilt,
    ];

    /// The driver's name.
    pub fn name(self) -> &'static str {
        match self {
            DriverJoint::Lift => "joint_lift",
            DriverJoint::Arm => "joint_arm",
            DriverJoint::WristYaw => "joint_wrist_yaw",
            DriverJoint::WristPitch => "joint_wrist_pitch",
            DriverJoint::WristRoll => "joint_wrist_roll",
            DriverJoint::Gripper => "joint_gripper_finger_left",
            DriverJoint::HeadPan => "joint_head_pan",
            DriverJoint::HeadTilt => "joint_head_tilt",
        }
    }

    /// Looks a driver joint up by its name or the driver's alias (`wrist_extension`).
    pub fn from_name(name: &str) -> Option<DriverJoint> {
        if name == "wrist_extension" {
            return Some(DriverJoint::Arm);
        }
        DriverJoint::ALL.into_iter().find(|j| j.name() == name)
    }

    /// The tree joints this driver joint moves, each with its share of the motion.
    pub(super) fn tree_joints(self) -> &'static [(&'static str, f64)] {
        match self {
            DriverJoint::Lift => &[("joint_lift", 1.0)],
            DriverJoint::Arm => &[
                ("joint_arm_l0", 0.25),
                ("joint_arm_l1", 0.25),
                ("joint_arm_l2", 0.25),
                ("joint_arm_l3", 0.25),
            ],
            DriverJoint::WristYaw => &[("joint_wrist_yaw", 1.0)],
            DriverJoint::WristPitch => &[("joint_wrist_pitch", 1.0)],
            DriverJoint::WristRoll => &[("joint_wrist_roll", 1.0)],
            DriverJoint::Gripper => &[
                ("joint_gripper_finger_left", 1.0),
                ("joint_gripper_finger_right", 1.0),
            ],
            DriverJoint::HeadPan => &[("joint_head_pan", 1.0)],
            DriverJoint::HeadTilt => &[("joint_head_tilt", 1.0)],
        }
    }

    /// Speed and contact limits (stretch_body's figures; see ARCHITECTURE.md, 'The Stretch and
    /// its driver').
    pub fn motion_limits(self) -> MotionLimits {
        match self {
            DriverJoint::Lift => limits::LIFT,
            DriverJoint::Arm => limits::ARM,
            DriverJoint::WristYaw => limits::WRIST_YAW,
            _ => limits::SERVO,
        }
    }

    /// Whether a model may lack this joint (a Stretch without the dex wrist or without a gripper).
    pub(super) fn optional(self) -> bool {
        matches!(
            self,
            DriverJoint::WristPitch | DriverJoint::WristRoll | DriverJoint::Gripper
        )
    }
}

/// What the model knows about one driver joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriverJointInfo {
    /// Which joint.
    pub joint: DriverJoint,
    /// Driver name.
    pub name: &'static str,
    /// Prismatic (m) or revolute (rad).
    pub kind: JointKind,
    /// Whether the loaded model has this joint.
    pub present: bool,
    /// Position limits of the driver joint (for the arm, the segments' limits summed).
    pub limits: PositionLimits,
    /// Velocity and effort limits.
    pub motion: MotionLimits,
}
