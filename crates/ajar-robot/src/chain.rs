//! A serial chain compiled for speed: FK of one link and its geometric Jacobian.
//!
//! The generic tree multiplies one quaternion isometry per joint, fixed joints included. For the
//! two chains the planner and perception call millions of times (base_link to the grasp centre,
//! base_link to the camera) we precompute:
//!
//! * every run of fixed joints folded into one rigid transform;
//! * every moving joint re-expressed so that it turns about / slides along its local z: with `A`
//!   any rotation taking z to the joint's axis, `origin * Rot(axis, q) = (origin A) Rz(q) A^T`, so
//!   `origin A` joins the transform before the joint and `A^T` the one after;
//! * rotations as 3x3 matrices, whose product with `Rz(q)` touches two columns only.
//!
//! Evaluating the chain is then a handful of 3x3 products and three `sin_cos` calls, and the
//! Jacobian falls out of the same pass: joint `j` at position `p_j` with axis `z_j` (both in the
//! chain's root frame) contributes `[z_j x (p_tip - p_j); z_j]` if it turns and `[z_j; 0]` if it
//! slides, scaled by how the input drives it (each telescoping segment moves a quarter of the arm).

use nalgebra::{IsometryMatrix3, Matrix3, Rotation3, SMatrix, Translation3, Unit, Vector3};

use crate::tree::{JointKind, KinematicTree};

/// How one moving joint of the chain is driven.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ChainInput {
    /// Index into the input vector.
    pub input: usize,
    /// Joint position = scale x input.
    pub scale: f64,
}

#[derive(Debug, Clone, PartialEq)]
struct Segment {
    /// Rigid transform from the previous joint's (z-aligned) frame to this joint's frame.
    before: IsometryMatrix3<f64>,
    revolute: bool,
    input: ChainInput,
}

/// A compiled serial chain from the tree's root to one link.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Chain {
    segments: Vec<Segment>,
    /// Rigid transform from the last joint's frame to the tip link.
    tail: IsometryMatrix3<f64>,
    inputs: usize,
}

/// A rotation taking the z axis onto `axis`.
fn rotation_z_to(axis: &Unit<Vector3<f64>>) -> Rotation3<f64> {
    Rotation3::rotation_between(&Vector3::z(), axis).unwrap_or_else(|| {
        // axis = -z: any half turn about a horizontal axis.
        Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

fn to_matrix_isometry(pose: &nalgebra::Isometry3<f64>) -> IsometryMatrix3<f64> {
    IsometryMatrix3::from_parts(pose.translation, pose.rotation.to_rotation_matrix())
}

impl Chain {
    /// Compiles the path from the root to `tip`. `drive(joint index)` says which input moves a
    /// moving joint; joints it returns `None` for are held at zero.
    pub(crate) fn compile(
        tree: &KinematicTree,
        tip: usize,
        inputs: usize,
        drive: impl Fn(usize) -> Option<ChainInput>,
    ) -> Chain {
        let mut segments = Vec::new();
        let mut pending = IsometryMatrix3::identity();
        for j in tree.path_to(tip) {
            let joint = &tree.joints()[j];
            let origin = to_matrix_isometry(&joint.origin);
            match (joint.kind, drive(j)) {
                (JointKind::Fixed, _) | (_, None) => pending *= origin,
                (kind, Some(input)) => {
                    let align = rotation_z_to(&joint.axis);
                    let before = pending
                        * origin
                        * IsometryMatrix3::from_parts(Translation3::identity(), align);
                    segments.push(Segment {
                        before,
                        revolute: kind != JointKind::Prismatic,
                        input,
                    });
                    pending =
                        IsometryMatrix3::from_parts(Translation3::identity(), align.inverse());
                }
            }
        }
        Chain {
            segments,
            tail: pending,
            inputs,
        }
    }

    /// Pose of the tip in the root frame as (rotation matrix, translation).
    #[inline]
    pub(crate) fn tip(&self, q: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
        let (r, t) = self.walk(q, |_, _, _, _| {});
        (r, t)
    }

    /// Pose of the tip and the 6 x inputs geometric Jacobian (linear rows first) in the root frame.
    #[inline]
    pub(crate) fn tip_and_jacobian<const N: usize>(
        &self,
        q: &[f64],
        jacobian: &mut SMatrix<f64, 6, N>,
    ) -> (Matrix3<f64>, Vector3<f64>) {
        debug_assert_eq!(N, self.inputs);
        // A turning joint's linear column is a x (t - o) = a x t - a x o. The tip t is known only
        // at the end of the walk, so collect a (angular rows) and -a x o (linear rows) on the
        // way and add (angular) x t to the linear rows afterwards.
        jacobian.fill(0.0);
        let (r, t) = self.walk(q, |axis, origin, revolute, input| {
            let mut col = jacobian.column_mut(input.input);
            let s = input.scale;
            if revolute {
                let moment = axis.cross(&origin);
                for k in 0..3 {
                    col[k] -= s * moment[k];
                    col[k + 3] += s * axis[k];
                }
            } else {
                for k in 0..3 {
                    col[k] += s * axis[k];
                }
            }
        });
        for mut col in jacobian.column_iter_mut() {
            let angular = Vector3::new(col[3], col[4], col[5]);
            let extra = angular.cross(&t);
            for k in 0..3 {
                col[k] += extra[k];
            }
        }
        (r, t)
    }

    #[inline(always)]
    fn walk(
        &self,
        q: &[f64],
        mut visit: impl FnMut(Vector3<f64>, Vector3<f64>, bool, ChainInput),
    ) -> (Matrix3<f64>, Vector3<f64>) {
        let mut r = Matrix3::identity();
        let mut t = Vector3::zeros();
        for seg in &self.segments {
            t += r * seg.before.translation.vector;
            r *= seg.before.rotation.matrix();
            let value = q[seg.input.input] * seg.input.scale;
            if seg.revolute {
                let (s, c) = value.sin_cos();
                let x = r.column(0).into_owned();
                let y = r.column(1).into_owned();
                r.set_column(0, &(x * c + y * s));
                r.set_column(1, &(y * c - x * s));
                visit(r.column(2).into_owned(), t, true, seg.input);
            } else {
                let z = r.column(2).into_owned();
                visit(z, t, false, seg.input);
                t += z * value;
            }
        }
        t += r * self.tail.translation.vector;
        r *= self.tail.rotation.matrix();
        (r, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tree::{Joint, Link, PositionLimits};
    use nalgebra::{Isometry3, UnitQuaternion};

    #[test]
    fn compiled_chain_matches_tree_with_odd_axes() {
        let link = |n: &str| Link {
            name: n.into(),
            collision: vec![],
        };
        let joint =
            |name: &str, kind, parent, child, axis: Vector3<f64>, xyz: [f64; 3], rpy: [f64; 3]| {
                Joint {
                    name: name.into(),
                    kind,
                    parent,
                    child,
                    origin: Isometry3::from_parts(
                        Translation3::new(xyz[0], xyz[1], xyz[2]),
                        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                    ),
                    axis: Unit::new_normalize(axis),
                    limits: Some(PositionLimits {
                        lower: -5.0,
                        upper: 5.0,
                    }),
                }
            };
        let tree = KinematicTree::new(
            "t",
            vec![link("a"), link("b"), link("c"), link("d")],
            vec![
                joint(
                    "j0",
                    JointKind::Revolute,
                    0,
                    1,
                    Vector3::new(0.0, 0.0, -1.0),
                    [0.1, 0.2, 0.3],
                    [0.4, -0.2, 1.0],
                ),
                joint(
                    "j1",
                    JointKind::Prismatic,
                    1,
                    2,
                    Vector3::new(1.0, 2.0, -0.5),
                    [0.0, 0.3, 0.0],
                    [1.5, 0.0, 0.0],
                ),
                joint(
                    "j2",
                    JointKind::Fixed,
                    2,
                    3,
                    Vector3::z(),
                    [0.2, 0.0, 0.1],
                    [0.0, 0.7, 0.0],
                ),
            ],
            "test",
        )
        .unwrap();
        let chain = Chain::compile(&tree, 3, 2, |j| {
            (j < 2).then_some(ChainInput {
                input: j,
                scale: 1.0,
            })
        });
        for q in [[0.0, 0.0], [0.7, -0.3], [-2.0, 1.2]] {
            let expected = tree.link_poses(&q).unwrap()[3];
            let (r, t) = chain.tip(&q);
            assert!((t - expected.translation.vector).norm() < 1e-12);
            assert!((r - expected.rotation.to_rotation_matrix().into_inner()).norm() < 1e-12);
        }
    }
}
