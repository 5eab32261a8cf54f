//! Collision primitives: the robot's link shapes and the planning scene are lists of these.
//!
//! A [`Shape`] is centred on its own origin (boxes by half extents, cylinders along their local z
//! with a half height); a [`Primitive`] places a shape in a frame with `frame_from_shape`.

use nalgebra::{Isometry3, Vector3};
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
}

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
