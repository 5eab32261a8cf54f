//! The calibration overlay: the few offsets that separate one real Stretch from the nominal model.
//!
//! A calibrated Stretch differs from its nominal URDF mostly in where the head looks and where the
//! arm sits: ~3 degrees of head pan, ~1.7 degrees of mast tilt, ~9 mm at the arm mount. Each offset
//! here edits one joint origin of the tree, so the result is again a plain kinematic tree:
//!
//! * head pan / tilt zero: `origin * Rot(axis, offset)`, so the joint reads `q` where the true
//!   angle is `q + offset`;
//! * mast tilt: the mast turns about its foot (`joint_mast`'s origin) by `roll` about base x and
//!   `pitch` about base y, carrying the lift, arm and head with it;
//! * camera mount: `camera_joint`'s origin composed with a small pose (translation + rpy);
//! * arm mount: `joint_arm_l4`'s origin shifted by a translation in the lift frame.
//!
//! The simulator applies a seeded overlay to make the "true" robot; a real robot's calibrated URDF
//! already contains its own.

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use ajar_core::ensure_finite;
use ajar_core::isometry_from_xyz_rpy;
use ajar_core::{Error, Result};

use crate::tree::KinematicTree;

/// Offsets from the nominal model (SI units; all zero = nominal).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Calibration {
    /// True head pan = reported + this (rad).
    pub head_pan_offset_rad: f64,
    /// True head tilt = reported + this (rad).
    pub head_tilt_offset_rad: f64,
    /// Mast tilt at its foot: roll about base x and pitch about base y (rad).
    pub mast_tilt_rad: [f64; 2],
    /// Camera mount error on `camera_joint`: translation (m).
    pub camera_mount_xyz_m: [f64; 3],
    /// Camera mount error on `camera_joint`: roll, pitch, yaw (rad).
    pub camera_mount_rpy_rad: [f64; 3],
    /// Shift of the arm's mount on the lift carriage (`joint_arm_l4`), in the lift frame (m).
    pub arm_mount_offset_m: [f64; 3],
}

impl Calibration {
    /// Errors unless every value is finite.
    pub fn validate(&self, input: &str) -> Result<()> {
        ensure_finite(
            &format!("{input}.head_pan_offset_rad"),
            &[self.head_pan_offset_rad],
        )?;
        ensure_finite(
            &format!("{input}.head_tilt_offset_rad"),
            &[self.head_tilt_offset_rad],
        )?;
        ensure_finite(&format!("{input}.mast_tilt_rad"), &self.mast_tilt_rad)?;
        ensure_finite(
            &format!("{input}.camera_mount_xyz_m"),
            &self.camera_mount_xyz_m,
        )?;
        ensure_finite(
            &format!("{input}.camera_mount_rpy_rad"),
            &self.camera_mount_rpy_rad,
        )?;
        ensure_finite(
            &format!("{input}.arm_mount_offset_m"),
            &self.arm_mount_offset_m,
        )
    }

    /// Whether this is the identity overlay.
    pub fn is_nominal(&self) -> bool {
        *self == Calibration::default()
    }

    /// Returns `tree` with the offsets applied to its joint origins.
    pub fn apply(&self, tree: &KinematicTree) -> Result<KinematicTree> {
        self.validate("calibration")?;
        let mut out = tree.clone();
        let joint = |name: &str| {
            tree.joint_index(name).ok_or_else(|| {
                Error::invalid(
                    "calibration",
                    format!("the model has no joint {name:?} to calibrate"),
                )
            })
        };
        for (name, offset) in [
            ("joint_head_pan", self.head_pan_offset_rad),
            ("joint_head_tilt", self.head_tilt_offset_rad),
        ] {
            let j = joint(name)?;
            let axis = tree.joints()[j].axis;
            let origin = out.origin_mut(j);
            *origin *= UnitQuaternion::from_axis_angle(&axis, offset);
        }
        let mast = out.origin_mut(joint("joint_mast")?);
        let [roll, pitch] = self.mast_tilt_rad;
        mast.rotation = UnitQuaternion::from_euler_angles(roll, pitch, 0.0) * mast.rotation;
        let camera = out.origin_mut(joint("camera_joint")?);
        *camera *= isometry_from_xyz_rpy(self.camera_mount_xyz_m, self.camera_mount_rpy_rad);
        let arm = out.origin_mut(joint("joint_arm_l4")?);
        arm.translation =
            Translation3::from(arm.translation.vector + Vector3::from(self.arm_mount_offset_m));
        Ok(out)
    }
}
