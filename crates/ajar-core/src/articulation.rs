//! What perception tells planning about an articulated object: how it moves and where to hold it.
//!
//! A drawer slides along its front's outward normal. A hinged door turns about a vertical hinge
//! axis on its left or right edge (seen from the front); the handle then travels on a circle of
//! `radius` about that axis. Everything is expressed in one named frame (`frame`), usually the
//! camera optical frame straight out of perception or `base_link` after the robot model moved it.

use nalgebra::{Isometry3, Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// How the front moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArticulationKind {
    /// Prismatic: pulls straight out.
    Drawer,
    /// Revolute about a vertical axis on the left edge (seen from the front).
    LeftHinged,
    /// Revolute about a vertical axis on the right edge (seen from the front).
    RightHinged,
    /// Revolute about a horizontal axis on the top edge (a flap that swings up).
    TopHinged,
    /// Revolute about a horizontal axis on the bottom edge (a flap that swings down).
    BottomHinged,
}

impl ArticulationKind {
    /// Whether the front turns about a hinge.
    pub fn is_hinged(self) -> bool {
        !matches!(self, ArticulationKind::Drawer)
    }
}

/// Orientation of the handle on the front.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HandleOrientation {
    /// A bar lying horizontally.
    Horizontal,
    /// A bar standing vertically.
    Vertical,
    /// A round knob (no preferred direction).
    Knob,
}

/// A line in space: the hinge axis of a door.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HingeAxis {
    /// A point on the axis.
    pub point: Point3<f64>,
    /// Unit direction of the axis.
    pub direction: Unit<Vector3<f64>>,
}

/// An articulated front as estimated by perception.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Articulation {
    /// The frame all geometry is expressed in, e.g. `camera_color_optical_frame` or `base_link`.
    pub frame: String,
    /// How the front moves.
    pub kind: ArticulationKind,
    /// Grasp point on the handle.
    pub handle_position: Point3<f64>,
    /// Orientation of the handle.
    pub handle_orientation: HandleOrientation,
    /// Outward unit normal of the front (pointing away from the cabinet, toward the viewer).
    pub surface_normal: Unit<Vector3<f64>>,
    /// Hinge axis for hinged fronts, `None` for drawers.
    pub hinge_axis: Option<HingeAxis>,
    /// Distance from the handle to the hinge axis (m), `None` for drawers.
    pub radius: Option<f64>,
}

impl Articulation {
    /// Checks finiteness, unit vectors and that hinged fronts carry an axis and a radius.
    pub fn validate(&self, input: &str) -> Result<()> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !finite(self.handle_position.coords.as_slice()) {
            return Err(Error::invalid(
                format!("{input}.handle_position"),
                "not finite",
            ));
        }
        if !finite(self.surface_normal.as_slice())
            || (self.surface_normal.norm() - 1.0).abs() > 1e-6
        {
            return Err(Error::invalid(
                format!("{input}.surface_normal"),
                "not a finite unit vector",
            ));
        }
        if self.kind.is_hinged() {
            let axis = self.hinge_axis.ok_or_else(|| {
                Error::invalid(
                    format!("{input}.hinge_axis"),
                    "a hinged front needs a hinge axis",
                )
            })?;
            if !finite(axis.point.coords.as_slice()) || !finite(axis.direction.as_slice()) {
                return Err(Error::invalid(format!("{input}.hinge_axis"), "not finite"));
            }
            match self.radius {
                Some(r) if r.is_finite() && r > 0.0 => {}
                Some(r) => {
                    return Err(Error::invalid(
                        format!("{input}.radius"),
                        format!("must be a positive distance, got {r}"),
                    ))
                }
                None => {
                    return Err(Error::invalid(
                        format!("{input}.radius"),
                        "a hinged front needs a radius",
                    ))
                }
            }
        }
        Ok(())
    }

    /// The same articulation expressed in another frame: `to_from_self` maps points in
    /// `self.frame` to points in `to_frame`.
    pub fn transformed(&self, to_from_self: &Isometry3<f64>, to_frame: &str) -> Articulation {
        Articulation {
            frame: to_frame.to_string(),
            kind: self.kind,
            handle_position: to_from_self * self.handle_position,
            handle_orientation: self.handle_orientation,
            surface_normal: to_from_self.rotation * self.surface_normal,
            hinge_axis: self.hinge_axis.map(|axis| HingeAxis {
                point: to_from_self * axis.point,
                direction: to_from_self.rotation * axis.direction,
            }),
            radius: self.radius,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn door() -> Articulation {
        Articulation {
            frame: "base_link".into(),
            kind: ArticulationKind::LeftHinged,
            handle_position: Point3::new(1.0, 0.2, 0.8),
            handle_orientation: HandleOrientation::Vertical,
            surface_normal: -Vector3::x_axis(),
            hinge_axis: Some(HingeAxis {
                point: Point3::new(1.0, 0.6, 0.0),
                direction: Vector3::z_axis(),
            }),
            radius: Some(0.4),
        }
    }

    #[test]
    fn validation_requires_axis_and_radius_for_doors() {
        door().validate("a").unwrap();
        let mut no_radius = door();
        no_radius.radius = None;
        assert!(no_radius
            .validate("a")
            .unwrap_err()
            .to_string()
            .contains("a.radius"));
        let mut negative = door();
        negative.radius = Some(-0.1);
        assert!(negative.validate("a").is_err());
        let mut no_axis = door();
        no_axis.hinge_axis = None;
        assert!(no_axis
            .validate("a")
            .unwrap_err()
            .to_string()
            .contains("hinge_axis"));
    }

    #[test]
    fn transform_keeps_radius_and_moves_geometry() {
        let shift = Isometry3::translation(0.0, 0.0, 1.0);
        let moved = door().transformed(&shift, "world");
        assert_eq!(moved.frame, "world");
        assert!((moved.handle_position.z - 1.8).abs() < 1e-12);
        assert_eq!(moved.radius, Some(0.4));
        let axis = moved.hinge_axis.unwrap();
        let dist = (moved.handle_position - axis.point).xy().norm();
        assert!((dist - 0.4).abs() < 1e-12);
    }
}
