//! Odometry to and from ajar's planar [`BasePose`].

use ajar_core::{BasePose, Result};

use super::{finite, ODOMETRY};
use crate::msgs::{
    Doubles, Header, OdometryMsg, Pose, PoseWithCovariance, Quaternion, TwistWithCovariance, Xyz,
};

/// Odometry as a base pose (x, y, yaw about z), checked finite.
pub fn base_pose_from_msg(msg: &OdometryMsg) -> Result<BasePose> {
    let p = msg.pose.pose.position;
    let q = msg.pose.pose.orientation;
    finite(ODOMETRY, &[p.x, p.y, q.x, q.y, q.z, q.w])?;
    let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    Ok(BasePose::new(p.x, p.y, yaw))
}

/// A base pose as odometry.
pub fn odometry_msg(pose: &BasePose, stamp_s: f64) -> OdometryMsg {
    let (s, c) = (pose.yaw / 2.0).sin_cos();
    OdometryMsg {
        header: Header::at(stamp_s, "odom"),
        child_frame_id: "base_link".into(),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Xyz {
                    x: pose.x,
                    y: pose.y,
                    z: 0.0,
                },
                orientation: Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: s,
                    w: c,
                },
            },
            covariance: Doubles::default(),
        },
        twist: TwistWithCovariance::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odometry_round_trips_a_base_pose() {
        for yaw in [-3.0, -1.0, 0.0, 0.7, 3.1] {
            let pose = BasePose::new(1.5, -0.25, yaw);
            let back = base_pose_from_msg(&odometry_msg(&pose, 0.0)).unwrap();
            assert!((back.x - pose.x).abs() < 1e-12 && (back.yaw - yaw).abs() < 1e-12);
        }
    }
}
