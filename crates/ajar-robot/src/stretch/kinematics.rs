//! Forward kinematics of the grasp centre and the head camera on the compiled chains, the
//! whole-body Jacobian the planner iterates on, and aiming the head at a point.

use nalgebra::{Isometry3, Matrix3, Rotation3, SMatrix, Translation3, UnitQuaternion, Vector3};

use ajar_core::BasePose;

use super::{Configuration, DriverJoint, StretchModel};

/// Whole-body degrees of freedom, in Jacobian column order.
pub const WHOLE_BODY_DOFS: [&str; 7] = [
    "base_translation",
    "base_rotation",
    "joint_lift",
    "joint_arm",
    "joint_wrist_yaw",
    "joint_wrist_pitch",
    "joint_wrist_roll",
];

/// Geometric Jacobian of the grasp centre over [`WHOLE_BODY_DOFS`]: rows are linear velocity
/// (m/s) then angular velocity (rad/s), in the world frame of the base pose.
pub type WholeBodyJacobian = SMatrix<f64, 6, 7>;

impl StretchModel {
    /// `base_from_grasp`: the grasp centre in base_link.
    pub fn grasp_center(&self, q: &Configuration) -> Isometry3<f64> {
        let (r, t) = self.grasp_chain.tip(&q.arm_inputs());
        isometry(r, t)
    }

    /// Opening between the fingertips' frames across the gripper at `q` (m); `None` when the
    /// model has no fingertip links. The rigid fingers of the URDFs cross past closed, which
    /// reads as a negative opening.
    pub fn fingertip_opening(&self, q: &Configuration) -> Option<f64> {
        let tree = self.tree();
        let left = tree.link_index("link_gripper_fingertip_left")?;
        let right = tree.link_index("link_gripper_fingertip_right")?;
        let poses = tree.link_poses(&self.tree_positions(q)).ok()?;
        let across = self.grasp_center(q).rotation * Vector3::y();
        Some((poses[left].translation.vector - poses[right].translation.vector).dot(&across))
    }

    /// The gripper joint's position (rad) where the fingertips meet: where closing fingers stop
    /// with nothing between them. `None` without fingertip links, or when they never meet
    /// within the finger joint's limits.
    pub fn fingers_meet_rad(&self) -> Option<f64> {
        let limits = self.joint(DriverJoint::Gripper).limits;
        let at = |g: f64| {
            self.fingertip_opening(&Configuration {
                gripper: g,
                ..Configuration::default()
            })
        };
        // The opening grows with the joint: bisect for zero.
        let (mut closed, mut open) = (limits.lower, limits.upper);
        if at(closed)? > 0.0 || at(open)? < 0.0 {
            return None;
        }
        for _ in 0..40 {
            let mid = 0.5 * (closed + open);
            if at(mid)? < 0.0 {
                closed = mid;
            } else {
                open = mid;
            }
        }
        Some(0.5 * (closed + open))
    }

    /// The grasp centre in the world frame of `base` (`world_from_grasp`) and its Jacobian over
    /// [`WHOLE_BODY_DOFS`] in that frame. This is the planner's inner loop.
    pub fn grasp_center_whole_body(
        &self,
        base: &BasePose,
        q: &Configuration,
    ) -> (Isometry3<f64>, WholeBodyJacobian) {
        let mut arm_jacobian = SMatrix::<f64, 6, 5>::zeros();
        let (r_base, t_base) = self
            .grasp_chain
            .tip_and_jacobian(&q.arm_inputs(), &mut arm_jacobian);
        let (s, c) = base.yaw.sin_cos();
        let world_from_base = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let t_world = world_from_base * t_base + Vector3::new(base.x, base.y, 0.0);
        let mut jacobian = WholeBodyJacobian::zeros();
        // Driving forward moves everything along the heading; turning sweeps the grasp centre
        // about the base's vertical axis (through base_link's origin).
        jacobian[(0, 0)] = c;
        jacobian[(1, 0)] = s;
        jacobian[(0, 1)] = -(t_world.y - base.y);
        jacobian[(1, 1)] = t_world.x - base.x;
        jacobian[(5, 1)] = 1.0;
        for k in 0..5 {
            let linear = world_from_base
                * Vector3::new(
                    arm_jacobian[(0, k)],
                    arm_jacobian[(1, k)],
                    arm_jacobian[(2, k)],
                );
            let angular = world_from_base
                * Vector3::new(
                    arm_jacobian[(3, k)],
                    arm_jacobian[(4, k)],
                    arm_jacobian[(5, k)],
                );
            for row in 0..3 {
                jacobian[(row, k + 2)] = linear[row];
                jacobian[(row + 3, k + 2)] = angular[row];
            }
        }
        (isometry(world_from_base * r_base, t_world), jacobian)
    }

    /// `base_from_camera`: the colour optical frame in base_link at a head pan and tilt.
    pub fn base_from_camera(&self, head_pan: f64, head_tilt: f64) -> Isometry3<f64> {
        let (r, t) = self.camera_chain.tip(&[head_pan, head_tilt]);
        isometry(r, t)
    }

    /// Head pan and tilt that put `target_base` (a point in base_link) on the camera's optical
    /// axis, clamped to the head's limits. Gauss-Newton on the target's normalised image
    /// coordinates, started from the pan that faces the target.
    pub fn head_angles_to_look_at(&self, target_base: &nalgebra::Point3<f64>) -> (f64, f64) {
        let pan_limits = self.joint(DriverJoint::HeadPan).limits;
        let tilt_limits = self.joint(DriverJoint::HeadTilt).limits;
        let residual = |pan: f64, tilt: f64| {
            let p = self.base_from_camera(pan, tilt).inverse() * target_base;
            nalgebra::Vector2::new(p.x.atan2(p.z), p.y.atan2(p.z))
        };
        let mut pan = pan_limits.clamp(target_base.y.atan2(target_base.x));
        let mut tilt = 0.0;
        for _ in 0..30 {
            let r = residual(pan, tilt);
            if r.norm() < 1e-10 {
                break;
            }
            let h = 1e-6;
            let d_pan = (residual(pan + h, tilt) - r) / h;
            let d_tilt = (residual(pan, tilt + h) - r) / h;
            let jacobian = nalgebra::Matrix2::from_columns(&[d_pan, d_tilt]);
            let Some(step) = jacobian.try_inverse().map(|inv| inv * r) else {
                break;
            };
            pan = pan_limits.clamp(pan - step.x);
            tilt = tilt_limits.clamp(tilt - step.y);
        }
        (pan, tilt)
    }
}

fn isometry(r: Matrix3<f64>, t: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stretch::{pose_close, CAMERA_LINK, GRASP_LINK};

    #[test]
    fn builtin_zero_pose_matches_the_design_figures() {
        let model = StretchModel::builtin();
        let grasp = model
            .grasp_center(&Configuration::default())
            .translation
            .vector;
        assert!(
            (grasp - Vector3::new(-0.021, -0.409, 0.116)).norm() < 2e-3,
            "{grasp:?}"
        );
        let camera = model.base_from_camera(0.0, 0.0);
        assert!((camera.translation.vector - Vector3::new(0.045, -0.003, 1.322)).norm() < 2e-3);
        // Optical frame: z looks forward (base +x), image x points down, image y left.
        let r = camera.rotation;
        assert!((r * Vector3::z() - Vector3::x()).norm() < 1e-3);
        assert!((r * Vector3::x() - (-Vector3::z())).norm() < 1e-3);
        assert!((r * Vector3::y() - Vector3::y()).norm() < 1e-3);
        assert!(model.has_dex_wrist());
        assert!((model.joint(DriverJoint::Arm).limits.upper - 0.52).abs() < 1e-12);
    }

    #[test]
    fn directions_follow_the_design_conventions() {
        let model = StretchModel::builtin();
        let zero = Configuration::default();
        let at = |q: Configuration| model.grasp_center(&q).translation.vector;
        // The arm extends along -y; the lift raises z one for one (to the URDF's rounding of
        // pi/2 as 1.5708, which tilts the arm by 7e-6 rad).
        let out = at(Configuration { arm: 0.3, ..zero }) - at(zero);
        assert!(
            (out - Vector3::new(0.0, -0.3, 0.0)).norm() < 1e-5,
            "{out:?}"
        );
        let up = at(Configuration { lift: 0.5, ..zero }) - at(zero);
        assert!((up - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-5, "{up:?}");
        // Positive yaw turns the gripper counter-clockwise from above: its tip moves toward +x.
        let yawed = at(Configuration {
            wrist_yaw: 0.3,
            ..zero
        }) - at(zero);
        assert!(yawed.x > 0.05, "{yawed:?}");
        // Negative pitch points the gripper down.
        let pitched = at(Configuration {
            wrist_pitch: -0.8,
            ..zero
        }) - at(zero);
        assert!(pitched.z < -0.1, "{pitched:?}");
    }

    #[test]
    fn compiled_chains_match_the_tree_walk() {
        let model = StretchModel::builtin();
        let q = Configuration {
            lift: 0.8,
            arm: 0.4,
            wrist_yaw: 1.3,
            wrist_pitch: -1.0,
            wrist_roll: 2.0,
            gripper: 0.1,
            head_pan: -2.0,
            head_tilt: 0.5,
        };
        let poses = model.link_poses(&q);
        let find = |name: &str| poses.iter().find(|(n, _)| *n == name).unwrap().1;
        assert!(pose_close(
            &model.grasp_center(&q),
            &find(GRASP_LINK),
            1e-12
        ));
        assert!(pose_close(
            &model.base_from_camera(q.head_pan, q.head_tilt),
            &find(CAMERA_LINK),
            1e-12
        ));
        let (world_from_grasp, _) =
            model.grasp_center_whole_body(&BasePose::new(1.0, 2.0, 0.5), &q);
        let expected = BasePose::new(1.0, 2.0, 0.5).world_from_base() * find(GRASP_LINK);
        assert!(pose_close(&world_from_grasp, &expected, 1e-12));
    }

    #[test]
    fn the_head_looks_at_what_it_is_asked_to() {
        let model = StretchModel::builtin();
        for target in [
            nalgebra::Point3::new(1.5, 0.0, 0.8),
            nalgebra::Point3::new(1.0, 0.6, 0.3),
            nalgebra::Point3::new(0.8, -0.9, 1.2),
            nalgebra::Point3::new(-0.5, -1.5, 0.5),
        ] {
            let (pan, tilt) = model.head_angles_to_look_at(&target);
            let p = model.base_from_camera(pan, tilt).inverse() * target;
            assert!(
                p.z > 0.0 && (p.x / p.z).abs() < 1e-6 && (p.y / p.z).abs() < 1e-6,
                "{target:?}: {p:?}"
            );
        }
    }
}
