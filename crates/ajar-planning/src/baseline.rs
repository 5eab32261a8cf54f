//! The authors' released SeqIK recipe, kept as a baseline to measure ours against.
//!
//! Per waypoint, warm-started from the previous one: damped least squares on the full 6-D pose
//! error of the grasp centre, `dq = step * J^T (J J^T + damping I)^-1 e` with step 0.1 and
//! damping 1e-12, base x/y pinned at the navigation target (base yaw free), wrist pitch and roll
//! free, no collision or smoothness term, until |e| < 1e-4 or 50,000 iterations. Joints are
//! clamped to their limits (the Stretch's driver would refuse anything else). The target
//! orientation is the level gripper pointing into the front with the handle's roll.

use nalgebra::{Matrix6, Rotation3, SVector, UnitQuaternion, Vector3, Vector6};

use ajar_core::BasePose;
use ajar_robot::{Configuration, DriverJoint, StretchModel};

use crate::collision::{Clearance, CollisionModel};
use crate::navigation::wrap;
use crate::trajectory::EeTarget;

/// The recipe's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaselineSettings {
    /// Step size.
    pub step: f64,
    /// Damping.
    pub damping: f64,
    /// Convergence threshold on |e|.
    pub tolerance: f64,
    /// Iteration cap per waypoint.
    pub max_iterations: usize,
    /// Execute what the solver returns, as the authors' released code did (no judging by
    /// ajar's 5 mm / 3 degree and clearance rules); off: judged as ajar's plans are.
    pub as_released: bool,
}

impl Default for BaselineSettings {
    fn default() -> Self {
        Self {
            step: 0.1,
            damping: 1e-12,
            tolerance: 1e-4,
            max_iterations: 50_000,
            as_released: true,
        }
    }
}

/// A baseline waypoint result.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineSolution {
    /// Base pose (x, y pinned).
    pub base: BasePose,
    /// Joints.
    pub q: Configuration,
    /// Position error (m).
    pub position_residual: f64,
    /// Gripper yaw error (rad).
    pub yaw_residual: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Closest approach to the scene within `margin` (reported, never avoided).
    pub clearance: Option<Clearance>,
}

/// The target rotation: the grasp frame of a level gripper with the target's roll, turned so it
/// points along the approach.
fn target_rotation(model: &StretchModel, target: &EeTarget) -> UnitQuaternion<f64> {
    let reference = model.grasp_center(&Configuration {
        wrist_roll: target.roll,
        ..Default::default()
    });
    let approach = reference.rotation * Vector3::x();
    let turn = target.approach.y.atan2(target.approach.x) - approach.y.atan2(approach.x);
    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn) * reference.rotation
}

/// Solves one waypoint from the previous solution (`base`, `q`).
pub(crate) fn solve(
    model: &StretchModel,
    collision: &CollisionModel,
    settings: &BaselineSettings,
    target: &EeTarget,
    base: &BasePose,
    q: &Configuration,
    margin: f64,
) -> BaselineSolution {
    let r_target = target_rotation(model, target);
    let l = |j: DriverJoint| model.joint(j).limits;
    let joints = [
        DriverJoint::Lift,
        DriverJoint::Arm,
        DriverJoint::WristYaw,
        DriverJoint::WristPitch,
        DriverJoint::WristRoll,
    ];
    let (mut base, mut q) = (*base, *q);
    let mut iterations = 0;
    let error = |pose: &nalgebra::Isometry3<f64>| {
        let dp: Vector3<f64> = target.position.coords - pose.translation.vector;
        let dr = Rotation3::from(r_target * pose.rotation.inverse()).scaled_axis();
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    };
    while iterations < settings.max_iterations {
        let (pose, j) = model.grasp_center_whole_body(&base, &q);
        let e = error(&pose);
        if e.norm() < settings.tolerance {
            break;
        }
        iterations += 1;
        // Columns: base rotation, lift, arm, wrist yaw, pitch, roll (base x/y pinned).
        let mut jac = Matrix6::zeros();
        for (col, source) in [1usize, 2, 3, 4, 5, 6].iter().enumerate() {
            jac.set_column(col, &j.column(*source));
        }
        let jjt = jac * jac.transpose() + Matrix6::identity() * settings.damping;
        let Some(inv) = jjt.try_inverse() else { break };
        let dq: SVector<f64, 6> = jac.transpose() * (inv * e) * settings.step;
        base.yaw += dq[0];
        for (k, joint) in joints.iter().enumerate() {
            let lim = l(*joint);
            q.set(
                *joint,
                (q.get(*joint) + dq[k + 1]).clamp(lim.lower, lim.upper),
            );
        }
    }
    let (pose, _) = model.grasp_center_whole_body(&base, &q);
    let approach = pose.rotation * Vector3::x();
    let clearance = collision.check(model, &base, &q, target.opening, margin, None);
    BaselineSolution {
        base,
        q,
        position_residual: (target.position.coords - pose.translation.vector).norm(),
        yaw_residual: wrap(
            target.approach.y.atan2(target.approach.x) - approach.y.atan2(approach.x),
        )
        .abs(),
        iterations,
        clearance,
    }
}
