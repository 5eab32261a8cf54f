//! Collision geometry of the Stretch: the built-in primitives given to links that lack any, the
//! primitives placed at a configuration, and spheres covering them (for clearance and contact).

use nalgebra::Vector3;

use ajar_core::Result;

use super::{Configuration, StretchModel};
use crate::builtin::collision_shapes_at_zero;
use crate::tree::{KinematicTree, LinkShape};

/// The links of the gripper: what holds a handle and may press on a front (the planner lets
/// them touch the target; the simulator does not count their pressing on a front as a
/// collision).
pub const GRIPPER_LINKS: [&str; 7] = [
    "link_straight_gripper",
    "link_gripper_finger_left",
    "link_gripper_finger_right",
    "link_gripper_fingertip_left",
    "link_gripper_fingertip_right",
    "link_grasp_center",
    "link_gripper",
];

/// A sphere covering part of a link, in the link's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionSphere {
    /// Index of the link in the tree.
    pub link: usize,
    /// Centre in the link frame.
    pub centre: nalgebra::Point3<f64>,
    /// Radius (m).
    pub radius: f64,
}

impl StretchModel {
    /// Spheres covering the collision shapes of the named links (all links if `links` is empty),
    /// in their link frames.
    ///
    /// Each box is cut into a grid of cells no thicker than its thinnest dimension (its second
    /// thinnest when the two are within 30%, as for the nearly square telescoping tubes); a
    /// cylinder into slices along its axis. With `conservative`, each cell gets the sphere through
    /// its corners, so the spheres contain the shape (what clearance checks need); otherwise the
    /// sphere inscribed in the cell's cross-section, which hugs the faces (what contact needs).
    pub fn collision_spheres(&self, links: &[&str], conservative: bool) -> Vec<CollisionSphere> {
        let mut out = Vec::new();
        for (l, link) in self.tree.links().iter().enumerate() {
            if !links.is_empty() && !links.contains(&link.name.as_str()) {
                continue;
            }
            for shape in &link.collision {
                let (half, thickness) = match shape.shape {
                    ajar_core::Shape::Box { half_extents: h } => {
                        let mut sorted = [h.x, h.y, h.z];
                        sorted.sort_by(f64::total_cmp);
                        (
                            h,
                            if sorted[1] < 1.3 * sorted[0] {
                                sorted[1]
                            } else {
                                sorted[0]
                            },
                        )
                    }
                    ajar_core::Shape::Cylinder {
                        radius,
                        half_height,
                    } => (Vector3::new(radius, radius, half_height), radius),
                    ajar_core::Shape::Sphere { radius } => (Vector3::repeat(radius), radius),
                };
                if let ajar_core::Shape::Sphere { radius } = shape.shape {
                    out.push(CollisionSphere {
                        link: l,
                        centre: shape.link_from_shape * nalgebra::Point3::origin(),
                        radius,
                    });
                    continue;
                }
                let round = matches!(shape.shape, ajar_core::Shape::Cylinder { .. });
                // Cells per axis and their half sizes; a cylinder is one cell across.
                let counts = Vector3::from_fn(|axis, _| {
                    if round && axis < 2 {
                        1
                    } else {
                        (half[axis] / thickness - 1e-9).ceil().max(1.0) as usize
                    }
                });
                let cell = Vector3::from_fn(|axis, _| half[axis] / counts[axis] as f64);
                let radius = if conservative {
                    cell.norm()
                } else {
                    cell.iter().copied().fold(f64::INFINITY, f64::min)
                };
                let centre = |axis: usize, k: usize| -half[axis] + cell[axis] * (2 * k + 1) as f64;
                for i in 0..counts.x {
                    for j in 0..counts.y {
                        for k in 0..counts.z {
                            let local =
                                nalgebra::Point3::new(centre(0, i), centre(1, j), centre(2, k));
                            out.push(CollisionSphere {
                                link: l,
                                centre: shape.link_from_shape * local,
                                radius,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// Collision shapes of every link placed in base_link at a configuration.
    pub fn collision_shapes(&self, q: &Configuration) -> Vec<ajar_core::Primitive> {
        let poses = self
            .tree
            .link_poses(&self.tree_positions(q))
            .expect("one value per moving joint");
        self.tree
            .links()
            .iter()
            .zip(poses)
            .flat_map(|(link, base_from_link)| {
                link.collision.iter().map(move |s| ajar_core::Primitive {
                    name: link.name.clone(),
                    shape: s.shape,
                    frame_from_shape: base_from_link * s.link_from_shape,
                })
            })
            .collect()
    }
}

/// Gives links that have no primitive collision geometry (the URDFs' are meshes) the built-in
/// shapes, authored in base_link at the zero configuration.
pub(super) fn attach_default_collision(tree: &mut KinematicTree) -> Result<()> {
    let zero = tree.link_poses(&vec![0.0; tree.dof_count()])?;
    let bare: Vec<bool> = tree
        .links()
        .iter()
        .map(|l| l.collision.is_empty())
        .collect();
    for (link_name, shape, base_from_shape) in collision_shapes_at_zero() {
        let Some(l) = tree.link_index(link_name).filter(|&l| bare[l]) else {
            continue;
        };
        let link_from_shape = zero[l].inverse() * base_from_shape;
        tree.push_collision(
            l,
            LinkShape {
                shape,
                link_from_shape,
            },
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_moving_link_of_the_builtin_has_collision_geometry() {
        let model = StretchModel::builtin();
        for name in [
            "base_link",
            "link_mast",
            "link_lift",
            "link_arm_l4",
            "link_arm_l0",
            "link_wrist_yaw",
            "link_wrist_pitch",
            "link_wrist_roll",
            "link_straight_gripper",
            "link_gripper_finger_left",
            "link_head_tilt",
        ] {
            let link = &model.tree().links()[model.tree().link_index(name).unwrap()];
            assert!(!link.collision.is_empty(), "{name}");
        }
        // Shapes follow their links: extending the arm moves the gripper's box by the same amount.
        let at = |arm: f64| {
            model
                .collision_shapes(&Configuration {
                    arm,
                    ..Default::default()
                })
                .into_iter()
                .find(|p| p.name == "link_straight_gripper")
                .unwrap()
                .frame_from_shape
                .translation
                .vector
        };
        assert!((at(0.5) - at(0.0) - Vector3::new(0.0, -0.5, 0.0)).norm() < 1e-5);
        // At zero the gripper's box surrounds the segment between wrist and grasp centre.
        let gripper = at(0.0);
        assert!((gripper - Vector3::new(-0.0214, -0.22, 0.1155)).norm() < 1e-6);
    }

    #[test]
    fn conservative_spheres_contain_the_shapes_and_tight_ones_stay_inside() {
        let model = StretchModel::builtin();
        let tree = model.tree();
        let loose = model.collision_spheres(&[], true);
        let tight = model.collision_spheres(&[], false);
        for (l, link) in tree.links().iter().enumerate() {
            for shape in &link.collision {
                let ajar_core::Shape::Box { half_extents: h } = shape.shape else {
                    continue;
                };
                // Every point of a 5 x 5 x 5 grid over the box lies in some conservative sphere.
                for i in 0..5 {
                    for j in 0..5 {
                        for k in 0..5 {
                            let f = |n: usize, e: f64| -e + 2.0 * e * n as f64 / 4.0;
                            let p = shape.link_from_shape
                                * nalgebra::Point3::new(f(i, h.x), f(j, h.y), f(k, h.z));
                            let covered = loose
                                .iter()
                                .filter(|s| s.link == l)
                                .any(|s| (s.centre - p).norm() <= s.radius + 1e-9);
                            assert!(covered, "{}: point {p:?} uncovered", link.name);
                        }
                    }
                }
                // Tight spheres do not stick out of their box by more than a hair.
                for s in tight.iter().filter(|s| s.link == l) {
                    let c = shape.link_from_shape.inverse_transform_point(&s.centre);
                    if c.x.abs() <= h.x + 1e-9 && c.y.abs() <= h.y + 1e-9 && c.z.abs() <= h.z + 1e-9
                    {
                        for axis in 0..3 {
                            assert!(
                                c[axis].abs() + s.radius <= h[axis] + 1e-6
                                    || h[axis] < s.radius + 1e-9,
                                "{}",
                                link.name
                            );
                        }
                    }
                }
            }
        }
    }
}
