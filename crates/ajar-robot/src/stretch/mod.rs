//! The Stretch as the driver sees it, on top of a [`KinematicTree`].
//!
//! stretch_driver exposes eight joints: `joint_lift`, `joint_arm` (alias `wrist_extension`, the
//! sum of the four telescoping segments `joint_arm_l0..l3`, each moving a quarter of it),
//! `joint_wrist_yaw`, `joint_wrist_pitch`, `joint_wrist_roll`, the gripper
//! (`joint_gripper_finger_left`, driving both finger joints) and `joint_head_pan` / `joint_head_tilt`.
//! A [`Configuration`] holds one value per driver joint; the mobile base adds a planar
//! [`BasePose`](ajar_core::BasePose). Whole-body quantities use the order of
//! [`WHOLE_BODY_DOFS`]: base translation along its heading, base rotation, lift, arm, wrist yaw,
//! pitch, roll.
//!
//! Frames: every pose returned here is in base_link unless its name says otherwise
//! (`world_from_grasp` is in the frame the [`BasePose`](ajar_core::BasePose) is given in).
//!
//! The model is split by concept: [`DriverJoint`] and what the model knows of each (`joints`),
//! the driver's [`Configuration`] (`configuration`), building and checking a model from a tree
//! or a URDF (`loading`), driver joints onto tree joints, limits and joint states (`positions`),
//! forward kinematics and the whole-body Jacobian (`kinematics`), and collision geometry
//! (`collision`).

mod collision;
mod configuration;
mod joints;
mod kinematics;
mod loading;
mod positions;

pub use collision::{CollisionSphere, GRIPPER_LINKS};
pub use configuration::Configuration;
pub use joints::{DriverJoint, DriverJointInfo};
pub use kinematics::{WholeBodyJacobian, WHOLE_BODY_DOFS};

use crate::calibration::Calibration;
use crate::chain::Chain;
use crate::tree::KinematicTree;

/// A kinematic model of a Stretch RE2, nominal or calibrated.
#[derive(Debug, Clone)]
pub struct StretchModel {
    /// Where the model came from (`built-in model` or a file path).
    source: String,
    /// The tree as loaded, before any calibration overlay.
    uncalibrated: KinematicTree,
    calibration: Calibration,
    /// The tree the model computes with (calibration applied).
    tree: KinematicTree,
    joints: Vec<DriverJointInfo>,
    /// For every tree joint, the driver joint moving it and its share.
    drive: Vec<Option<(DriverJoint, f64)>>,
    grasp_link: usize,
    camera_link: usize,
    grasp_chain: Chain,
    camera_chain: Chain,
}

/// Name of the grasp-centre link.
pub(crate) const GRASP_LINK: &str = "link_grasp_center";
/// Name of the colour camera's optical frame.
pub(crate) const CAMERA_LINK: &str = "camera_color_optical_frame";

impl StretchModel {
    /// Where the model came from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The calibration overlay in effect.
    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// The kinematic tree (calibration applied).
    pub fn tree(&self) -> &KinematicTree {
        &self.tree
    }

    /// Limits and presence of every driver joint, in [`DriverJoint::ALL`] order.
    pub fn joints(&self) -> &[DriverJointInfo] {
        &self.joints
    }

    /// What the model knows about one driver joint.
    pub fn joint(&self, joint: DriverJoint) -> &DriverJointInfo {
        &self.joints[joint as usize]
    }

    /// Whether the model has the dex wrist's pitch and roll.
    pub fn has_dex_wrist(&self) -> bool {
        self.joint(DriverJoint::WristPitch).present && self.joint(DriverJoint::WristRoll).present
    }
}

/// Whether two poses agree to `tol` in translation (m) and rotation (rad).
#[cfg(test)]
fn pose_close(a: &nalgebra::Isometry3<f64>, b: &nalgebra::Isometry3<f64>, tol: f64) -> bool {
    (a.translation.vector - b.translation.vector).norm() < tol
        && a.rotation.angle_to(&b.rotation) < tol
}
