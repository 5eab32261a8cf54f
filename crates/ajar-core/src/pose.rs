//! Rigid transforms and their JSON form.
//!
//! Poses are `nalgebra::Isometry3<f64>` everywhere; a variable named `base_from_camera` maps
//! points expressed in the camera frame into the base frame (`p_base = base_from_camera * p_camera`).
//! [`BasePose`] is the planar pose of the mobile base on the floor (x, y, yaw in a world frame).

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{ensure_finite, Error, Result};

/// Planar pose of the robot base in a world (map or odom) frame: position on the floor and heading.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct BasePose {
    /// Metres along world x.
    pub x: f64,
    /// Metres along world y.
    pub y: f64,
    /// Heading in radians, counter-clockwise from world x.
    pub yaw: f64,
}

impl BasePose {
    /// A base pose from its components.
    pub fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self { x, y, yaw }
    }

    /// The 3-D transform `world_from_base` of this planar pose.
    pub fn world_from_base(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(self.x, self.y, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.yaw),
        )
    }

    /// Errors unless all components are finite.
    pub fn validate(&self, name: &str) -> Result<()> {
        ensure_finite(name, &[self.x, self.y, self.yaw])
    }
}

/// The JSON form of a pose: `{"translation": [x, y, z], "rotation_xyzw": [x, y, z, w]}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseJson {
    /// Metres.
    pub translation: [f64; 3],
    /// Unit quaternion, scalar last (ROS order).
    pub rotation_xyzw: [f64; 4],
}

impl From<&Isometry3<f64>> for PoseJson {
    fn from(pose: &Isometry3<f64>) -> Self {
        let t = pose.translation.vector;
        let q = pose.rotation.quaternion();
        // One sign convention (w >= 0) so equal rotations print equally.
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        PoseJson {
            translation: [t.x, t.y, t.z],
            rotation_xyzw: [s * q.i, s * q.j, s * q.k, s * q.w],
        }
    }
}

impl PoseJson {
    /// Converts back to an isometry; `name` labels the input in errors.
    pub fn to_isometry(&self, name: &str) -> Result<Isometry3<f64>> {
        ensure_finite(&format!("{name}.translation"), &self.translation)?;
        ensure_finite(&format!("{name}.rotation_xyzw"), &self.rotation_xyzw)?;
        let [x, y, z, w] = self.rotation_xyzw;
        let q = Quaternion::new(w, x, y, z);
        let norm = q.norm();
        if (norm - 1.0).abs() > 1e-3 {
            return Err(Error::invalid(
                format!("{name}.rotation_xyzw"),
                format!("quaternion norm is {norm}, expected 1"),
            ));
        }
        let [tx, ty, tz] = self.translation;
        Ok(Isometry3::from_parts(
            Translation3::new(tx, ty, tz),
            UnitQuaternion::from_quaternion(q),
        ))
    }
}

/// Rotation from URDF roll-pitch-yaw (fixed axes x, then y, then z: `R = Rz(yaw) Ry(pitch) Rx(roll)`).
pub fn rotation_from_rpy(roll: f64, pitch: f64, yaw: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(roll, pitch, yaw)
}

/// Isometry from URDF `xyz` and `rpy`.
pub fn isometry_from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        rotation_from_rpy(rpy[0], rpy[1], rpy[2]),
    )
}

/// URDF roll, pitch, yaw of a rotation (inverse of [`rotation_from_rpy`]).
///
/// Uses atan2 on every angle so that rotations near pitch = +-pi/2 (common in the Stretch URDFs,
/// which write pi/2 as 1.5708) keep full precision.
pub fn rpy_from_rotation(rotation: &UnitQuaternion<f64>) -> [f64; 3] {
    let m = rotation.to_rotation_matrix().into_inner();
    let cos_pitch = m[(0, 0)].hypot(m[(1, 0)]);
    let pitch = (-m[(2, 0)]).atan2(cos_pitch);
    if cos_pitch < 1e-9 {
        // Gimbal lock: only roll -+ yaw is defined. Take yaw = 0, then R = Ry(p) Rx(r), whose
        // second row is (0, cos r, -sin r).
        return [(-m[(1, 2)]).atan2(m[(1, 1)]), pitch, 0.0];
    }
    let roll = m[(2, 1)].atan2(m[(2, 2)]);
    let yaw = m[(1, 0)].atan2(m[(0, 0)]);
    [roll, pitch, yaw]
}

/// Angle in radians between two rotations.
pub fn rotation_angle_between(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    a.angle_to(b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn rpy_matches_urdf_convention() {
        // URDF: rpy = (r, p, y) means R = Rz(y) * Ry(p) * Rx(r).
        let (r, p, y) = (0.3, -0.7, 1.9);
        let expected = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), y)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), p)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r);
        assert!(rotation_from_rpy(r, p, y).angle_to(&expected) < 1e-12);
    }

    #[test]
    fn pose_json_rejects_bad_quaternion_and_nan() {
        let bad = PoseJson {
            translation: [0.0; 3],
            rotation_xyzw: [0.0, 0.0, 0.0, 2.0],
        };
        let err = bad.to_isometry("camera").unwrap_err().to_string();
        assert!(err.contains("camera.rotation_xyzw"), "{err}");
        let nan = PoseJson {
            translation: [f64::NAN, 0.0, 0.0],
            rotation_xyzw: [0.0, 0.0, 0.0, 1.0],
        };
        assert!(nan
            .to_isometry("p")
            .unwrap_err()
            .to_string()
            .contains("p.translation"));
    }

    proptest! {
        #[test]
        fn rpy_round_trips_even_near_gimbal_lock(r in -3.1..3.1f64, p in -1.5707964..1.5707964f64, y in -3.1..3.1f64) {
            let rotation = rotation_from_rpy(r, p, y);
            let [r2, p2, y2] = rpy_from_rotation(&rotation);
            prop_assert!(rotation_from_rpy(r2, p2, y2).angle_to(&rotation) < 1e-9);
        }

        #[test]
        fn rpy_round_trips_at_gimbal_lock(r in -3.1..3.1f64, y in -3.1..3.1f64, sign in proptest::bool::ANY) {
            let p = if sign { std::f64::consts::FRAC_PI_2 } else { -std::f64::consts::FRAC_PI_2 };
            let rotation = rotation_from_rpy(r, p, y);
            let [r2, p2, y2] = rpy_from_rotation(&rotation);
            prop_assert!(rotation_from_rpy(r2, p2, y2).angle_to(&rotation) < 1e-9);
        }

        #[test]
        fn pose_json_round_trips(x in -5.0..5.0f64, y in -5.0..5.0f64, z in -5.0..5.0f64,
                                 r in -3.1..3.1f64, p in -1.5..1.5f64, w in -3.1..3.1f64) {
            let pose = isometry_from_xyz_rpy([x, y, z], [r, p, w]);
            let back = PoseJson::from(&pose).to_isometry("pose").unwrap();
            prop_assert!((back.translation.vector - pose.translation.vector).norm() < 1e-12);
            prop_assert!(back.rotation.angle_to(&pose.rotation) < 1e-9);
        }

        #[test]
        fn base_pose_maps_forward_to_heading(x in -5.0..5.0f64, y in -5.0..5.0f64, yaw in -3.1..3.1f64) {
            let world_from_base = BasePose::new(x, y, yaw).world_from_base();
            let ahead = world_from_base * nalgebra::Point3::new(1.0, 0.0, 0.0);
            prop_assert!((ahead.x - (x + yaw.cos())).abs() < 1e-12);
            prop_assert!((ahead.y - (y + yaw.sin())).abs() < 1e-12);
        }
    }
}
