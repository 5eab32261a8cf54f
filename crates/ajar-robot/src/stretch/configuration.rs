//! A [`Configuration`]: one value per driver joint, the robot's pose apart from the base.

use serde::Serialize;

use super::DriverJoint;

/// One value per driver joint (m or rad). Joints a model lacks stay at 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Configuration {
    /// Lift height above its lowest position, m.
    pub lift: f64,
    /// Arm extension, m.
    pub arm: f64,
    /// Wrist yaw, rad (positive turns the gripper counter-clockwise seen from above).
    pub wrist_yaw: f64,
    /// Wrist pitch, rad (negative points the gripper down).
    pub wrist_pitch: f64,
    /// Wrist roll, rad.
    pub wrist_roll: f64,
    /// Gripper finger angle, rad.
    pub gripper: f64,
    /// Head pan, rad.
    pub head_pan: f64,
    /// Head tilt, rad.
    pub head_tilt: f64,
}

impl Configuration {
    /// The value of one driver joint.
    pub fn get(&self, joint: DriverJoint) -> f64 {
        match joint {
            DriverJoint::Lift => self.lift,
            DriverJoint::Arm => self.arm,
            DriverJoint::WristYaw => self.wrist_yaw,
            DriverJoint::WristPitch => self.wrist_pitch,
            DriverJoint::WristRoll => self.wrist_roll,
            DriverJoint::Gripper => self.gripper,
            DriverJoint::HeadPan => self.head_pan,
            DriverJoint::HeadTilt => self.head_tilt,
        }
    }

    /// Sets one driver joint.
    pub fn set(&mut self, joint: DriverJoint, value: f64) {
        *match joint {
            DriverJoint::Lift => &mut self.lift,
            DriverJoint::Arm => &mut self.arm,
            DriverJoint::WristYaw => &mut self.wrist_yaw,
            DriverJoint::WristPitch => &mut self.wrist_pitch,
            DriverJoint::WristRoll => &mut self.wrist_roll,
            DriverJoint::Gripper => &mut self.gripper,
            DriverJoint::HeadPan => &mut self.head_pan,
            DriverJoint::HeadTilt => &mut self.head_tilt,
        } = value;
    }

    /// The five arm inputs of the grasp chain: lift, arm, wrist yaw, pitch, roll.
    pub(super) fn arm_inputs(&self) -> [f64; 5] {
        [
            self.lift,
            self.arm,
            self.wrist_yaw,
            self.wrist_pitch,
            self.wrist_roll,
        ]
    }
}
