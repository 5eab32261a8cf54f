//! Collision primitives: the robot's link shapes and the planning scene are lists of these.
//!
//! A [`Shape`] is centred on its own origin (boxes by half extents, cylinders along their local z
//! with a half height); a [`Primitive`] places a shape in a frame with `frame_from_shape`.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// A convex primitive centred on its own origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// Axis-aligned box in its own frame.
    Box {
        /// Half extents along x, y, z (m).
        half_extents: Vector3<f64>,
    },
    /// Cylinder along its local z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half of the length along z (m).
        half_height: f64,
    },
    /// Sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
}

impl Shape {
    /// Checks that every dimension is finite and positive.
    pub fn validate(&self, input: &str) -> Result<()> {
        let dims: Vec<f64> = match self {
            Shape::Box { half_extents } => half_extents.iter().copied().collect(),
            Shape::Cylinder {
                radius,
                half_height,
            } => vec![*radius, *half_height],
            Shape::Sphere { radius } => vec![*radius],
        };
        if dims.iter().any(|d| !d.is_finite() || *d <= 0.0) {
            return Err(Error::invalid(
                input,
                format!("shape dimensions must be finite and positive, got {dims:?}"),
            ));
        }
        Ok(())
    }

    /// Radius of the smallest sphere about the origin that contains the shape.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Box { half_extents } => half_extents.norm(),
            Shape::Cylinder {
                radius,
                half_height,
            } => radius.hypot(*half_height),
            Shape::Sphere { radius } => *radius,
        }
    }

    /// Half extents of the axis-aligned box that contains the shape turned by `rotation` (about
    /// its origin): a tighter broad phase than the bounding sphere for long, thin boxes.
    pub fn aabb_half_extents(&self, rotation: &UnitQuaternion<f64>) -> Vector3<f64> {
        let local = match self {
            Shape::Box { half_extents } => *half_extents,
            Shape::Cylinder {
                radius,
                half_height,
            } => Vector3::new(*radius, *radius, *half_height),
            Shape::Sphere { radius } => return Vector3::repeat(*radius),
        };
        rotation.to_rotation_matrix().matrix().abs() * local
    }
}

/// The name a robot's own map gives the target front's panel in a planning scene; its handle
/// and the map's boxes of it are `target/...`. The planner moves these along the opening.
pub const PERCEIVED_TARGET: &str = "target";

/// A shape placed in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Primitive {
    /// What the primitive belongs to (a link name, `cabinet_3/front_1`, ...).
    pub name: String,
    /// The shape.
    pub shape: Shape,
    /// Where the shape sits in the enclosing frame.
    pub frame_from_shape: Isometry3<f64>,
}

impl Primitive {
    /// Checks what a file may get wrong: the shape's dimensions (finite, positive), a finite
    /// position, and a rotation that is a unit quaternion (a file's zero or unnormalised
    /// quaternion is refused, not dropped or silently renormalised).
    pub fn validate(&self, input: &str) -> Result<()> {
        let what = format!("{input}: primitive {:?}", self.name);
        self.shape.validate(&what)?;
        let t = self.frame_from_shape.translation.vector;
        if t.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                &what,
                format!("its position must be finite, got {:?}", t.as_slice()),
            ));
        }
        let q = self.frame_from_shape.rotation.coords;
        if q.iter().any(|v| !v.is_finite()) || (q.norm() - 1.0).abs() > 1e-6 {
            return Err(Error::invalid(
                &what,
                format!(
                    "its rotation must be a unit quaternion, got {:?} (norm {})",
                    q.as_slice(),
                    q.norm()
                ),
            ));
        }
        Ok(())
    }
}

/// Signed distance from `point` to the surface of `shape` placed by `frame_from_shape` (negative
/// inside), with the outward unit normal at the closest surface point and that point, all in the
/// enclosing frame. Exact for boxes, cylinders and spheres.
pub fn distance_to_point(
    shape: &Shape,
    frame_from_shape: &Isometry3<f64>,
    point: &nalgebra::Point3<f64>,
) -> (f64, Vector3<f64>, nalgebra::Point3<f64>) {
    use nalgebra::Point3;
    let c = frame_from_shape.inverse_transform_point(point);
    let (distance, normal, surface) = match *shape {
        Shape::Box { half_extents: h } => {
            let q = Point3::new(
                c.x.clamp(-h.x, h.x),
                c.y.clamp(-h.y, h.y),
                c.z.clamp(-h.z, h.z),
            );
            let d = c - q;
            let dist = d.norm();
            if dist > 1e-12 {
                (dist, d / dist, q)
            } else {
                // Inside: leave through the nearest face.
                let margins = [h.x - c.x.abs(), h.y - c.y.abs(), h.z - c.z.abs()];
                let axis = (0..3)
                    .min_by(|&a, &b| margins[a].total_cmp(&margins[b]))
                    .unwrap_or(0);
                let mut n = Vector3::zeros();
                n[axis] = if c[axis] >= 0.0 { 1.0 } else { -1.0 };
                let mut s = c;
                s[axis] = n[axis] * h[axis];
                (-margins[axis], n, s)
            }
        }
        Shape::Cylinder {
            radius: r,
            half_height: hh,
        } => {
            let rho = c.x.hypot(c.y);
            let radial = if rho > 1e-12 {
                Vector3::new(c.x / rho, c.y / rho, 0.0)
            } else {
                Vector3::x()
            };
            let q = Point3::from(radial * rho.min(r) + Vector3::new(0.0, 0.0, c.z.clamp(-hh, hh)));
            let d = c - q;
            let dist = d.norm();
            if dist > 1e-12 {
                (dist, d / dist, q)
            } else if r - rho < hh - c.z.abs() {
                (
                    rho - r,
                    radial,
                    Point3::from(radial * r + Vector3::new(0.0, 0.0, c.z)),
                )
            } else {
                let n = Vector3::new(0.0, 0.0, if c.z >= 0.0 { 1.0 } else { -1.0 });
                (c.z.abs() - hh, n, Point3::new(c.x, c.y, hh * n.z))
            }
        }
        Shape::Sphere { radius: r } => {
            let d = c.coords;
            let dist = d.norm();
            let n = if dist > 1e-12 { d / dist } else { Vector3::z() };
            (dist - r, n, Point3::from(n * r))
        }
    };
    (
        distance,
        frame_from_shape.rotation * normal,
        frame_from_shape * surface,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;
    use proptest::prelude::*;

    #[test]
    fn a_primitive_from_a_file_with_a_negative_size_or_a_zero_quaternion_is_refused() {
        let parse = |text: &str| serde_json::from_str::<Primitive>(text).unwrap();
        let good = parse(
            r#"{"name": "wall", "shape": {"type": "box", "half_extents": [0.5, 0.1, 1.0]},
                "frame_from_shape": {"rotation": [0, 0, 0, 1], "translation": [1, 0, 0]}}"#,
        );
        good.validate("scene.json").unwrap();
        let negative = parse(
            r#"{"name": "wall", "shape": {"type": "box", "half_extents": [-0.5, 0.1, 1.0]},
                "frame_from_shape": {"rotation": [0, 0, 0, 1], "translation": [1, 0, 0]}}"#,
        );
        let err = negative.validate("scene.json").unwrap_err().to_string();
        assert!(
            err.contains("scene.json") && err.contains("finite and positive"),
            "{err}"
        );
        let zero = parse(
            r#"{"name": "wall", "shape": {"type": "box", "half_extents": [0.5, 0.1, 1.0]},
                "frame_from_shape": {"rotation": [0, 0, 0, 0], "translation": [1, 0, 0]}}"#,
        );
        let err = zero.validate("scene.json").unwrap_err().to_string();
        assert!(err.contains("unit quaternion"), "{err}");
    }

    proptest! {
        #[test]
        fn box_distance_matches_brute_force(x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64) {
            let shape = Shape::Box { half_extents: Vector3::new(0.3, 0.2, 0.1) };
            let pose = Isometry3::new(Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.2, 0.4, -0.3));
            let p = Point3::new(x, y, z);
            let (d, n, s) = distance_to_point(&shape, &pose, &p);
            // The closest point is on the surface and the point lies along the normal from it.
            let local = pose.inverse_transform_point(&s);
            let on_face = [local.x.abs() - 0.3, local.y.abs() - 0.2, local.z.abs() - 0.1].iter().any(|m| m.abs() < 1e-9);
            prop_assert!(on_face);
            prop_assert!(((p - s) - n * d).norm() < 1e-9);
        }

        #[test]
        fn cylinder_distance_is_consistent(x in -1.0..1.0f64, y in -1.0..1.0f64, z in -1.0..1.0f64) {
            let shape = Shape::Cylinder { radius: 0.2, half_height: 0.3 };
            let pose = Isometry3::new(Vector3::new(0.0, 0.1, 0.0), Vector3::new(0.5, 0.0, 0.2));
            let p = Point3::new(x, y, z);
            let (d, n, s) = distance_to_point(&shape, &pose, &p);
            prop_assert!(((p - s) - n * d).norm() < 1e-9);
            let local = pose.inverse_transform_point(&p);
            let inside = local.x.hypot(local.y) < 0.2 && local.z.abs() < 0.3;
            prop_assert_eq!(inside, d < 0.0);
        }

        #[test]
        fn every_point_of_a_turned_shape_lies_in_its_bounding_box(
            rx in -3.0..3.0f64, ry in -3.0..3.0f64, rz in -3.0..3.0f64,
            u in -1.0..1.0f64, v in -1.0..1.0f64, w in -1.0..1.0f64,
        ) {
            let rotation = UnitQuaternion::new(Vector3::new(rx, ry, rz));
            let pose = Isometry3::from_parts(Vector3::new(0.4, -0.1, 0.2).into(), rotation);
            for shape in [
                Shape::Box { half_extents: Vector3::new(0.3, 0.02, 0.1) },
                Shape::Cylinder { radius: 0.05, half_height: 0.4 },
                Shape::Sphere { radius: 0.1 },
            ] {
                // A point of the shape (a corner of the box at the extremes; on or in the
                // cylinder; in the sphere's cube, kept if inside it).
                let local = match shape {
                    Shape::Box { half_extents: h } => Point3::new(u * h.x, v * h.y, w * h.z),
                    Shape::Cylinder { radius, half_height } => {
                        let scale = radius / u.hypot(v).max(1.0);
                        Point3::new(u * scale, v * scale, w * half_height)
                    }
                    Shape::Sphere { radius } => Point3::new(u, v, w) * (radius / 3f64.sqrt()),
                };
                let p = pose * local;
                let half = shape.aabb_half_extents(&rotation);
                let offset = (p - pose * Point3::origin()).abs();
                prop_assert!((offset - half).max() <= 1e-12, "{shape:?}: {offset} outside {half}");
            }
        }
    }
}
