//! Errors injected into what perception reports, for studies of how much error the rest of the
//! skill tolerates (the paper's radius-error experiment, and its handle-position twin).
//!
//! Geometry, in the handle frame (origin at the handle, +y out of the front along its normal,
//! z up, +x to the left when facing the front):
//!
//! ```text
//!            hinge axis (door)         a radius error e moves the axis e farther from the
//!   x <----------- o                   handle along the line handle -> axis (e < 0: nearer)
//!                  |<---- r ---->| handle
//! ```
//!
//! A handle-position error moves the whole estimate rigidly (handle and hinge axis together), as
//! a registration error would: the front is believed to be somewhere else, unchanged in shape.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use ajar_core::Articulation;

/// What to add to every sighting of the target.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InjectedError {
    /// Added to a door's radius (m); the hinge axis moves with it. No effect on drawers.
    pub radius_m: f64,
    /// Added to the handle position, in the handle frame (x left, y out, z up) (m).
    pub handle_offset_m: Vector3<f64>,
}

/// The smallest radius an injected error may leave (m): a hinge at the handle is no door.
pub const MIN_RADIUS_M: f64 = 0.02;

impl InjectedError {
    /// Whether it changes nothing.
    pub fn is_zero(&self) -> bool {
        self.radius_m == 0.0 && self.handle_offset_m == Vector3::zeros()
    }

    /// `articulation` with the error added. `up` is the world's up in the articulation's frame.
    pub fn apply(&self, articulation: &Articulation, up: &Unit<Vector3<f64>>) -> Articulation {
        let mut a = articulation.clone();
        if self.is_zero() {
            return a;
        }
        let frame_from_handle = handle_frame(&a.surface_normal, up);
        let shift = frame_from_handle * self.handle_offset_m;
        a.handle_position += shift;
        if let Some(axis) = a.hinge_axis.as_mut() {
            axis.point += shift;
        }
        if let (Some(axis), Some(radius)) = (a.hinge_axis.as_mut(), a.radius) {
            let new_radius = (radius + self.radius_m).max(MIN_RADIUS_M);
            // Along the axis' perpendicular from the handle: where the axis lies, seen from it.
            let to_handle = a.handle_position - axis.point;
            let across = to_handle - axis.direction.into_inner() * to_handle.dot(&axis.direction);
            if let Some(out) = Unit::try_new(across, 1e-9) {
                axis.point = a.handle_position
                    - out.into_inner() * new_radius
                    - axis.direction.into_inner() * to_handle.dot(&axis.direction);
                a.radius = Some(new_radius);
            }
        }
        a
    }
}

/// The handle frame's axes (x left, y out, z up) in the articulation's frame.
fn handle_frame(normal: &Unit<Vector3<f64>>, up: &Unit<Vector3<f64>>) -> Rotation3<f64> {
    let y = normal.into_inner();
    let z = Unit::try_new(up.into_inner() - y * up.dot(&y), 1e-9)
        .map(Unit::into_inner)
        .unwrap_or_else(|| y.cross(&Vector3::x()).normalize());
    let x = y.cross(&z);
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ajar_core::{ArticulationKind, HandleOrientation, HingeAxis};
    use nalgebra::Point3;
    use proptest::prelude::*;

    /// A left-hinged door 1 m in front of the robot, facing it, hinge 0.4 m to the robot's left.
    fn door(radius: f64) -> Articulation {
        Articulation {
            frame: "base_link".into(),
            kind: ArticulationKind::LeftHinged,
            handle_position: Point3::new(1.0, 0.0, 0.8),
            handle_orientation: HandleOrientation::Vertical,
            surface_normal: -Vector3::x_axis(),
            hinge_axis: Some(HingeAxis {
                point: Point3::new(1.0, radius, 0.0),
                direction: Vector3::z_axis(),
            }),
            radius: Some(radius),
        }
    }

    fn distance_to_axis(a: &Articulation) -> f64 {
        let axis = a.hinge_axis.unwrap();
        let d = a.handle_position - axis.point;
        (d - axis.direction.into_inner() * d.dot(&axis.direction)).norm()
    }

    #[test]
    fn the_handle_frame_has_x_to_the_left_of_a_viewer_facing_the_front() {
        let r = handle_frame(&-Vector3::x_axis(), &Vector3::z_axis());
        assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-12);
        assert!((r * Vector3::y() + Vector3::x()).norm() < 1e-12);
        assert!((r * Vector3::z() - Vector3::z()).norm() < 1e-12);
    }

    #[test]
    fn a_drawer_ignores_a_radius_error() {
        let drawer = Articulation {
            kind: ArticulationKind::Drawer,
            hinge_axis: None,
            radius: None,
            ..door(0.4)
        };
        let error = InjectedError {
            radius_m: 0.1,
            ..Default::default()
        };
        assert_eq!(error.apply(&drawer, &Vector3::z_axis()), drawer);
    }

    proptest! {
        #[test]
        fn radius_errors_move_the_axis_and_keep_the_handle(
            radius in 0.2..0.7f64, error in -0.15..0.15f64
        ) {
            let a = door(radius);
            let e = InjectedError { radius_m: error, ..Default::default() };
            let b = e.apply(&a, &Vector3::z_axis());
            prop_assert_eq!(b.handle_position, a.handle_position);
            let expected = (radius + error).max(MIN_RADIUS_M);
            prop_assert!((b.radius.unwrap() - expected).abs() < 1e-12);
            prop_assert!((distance_to_axis(&b) - expected).abs() < 1e-9);
            prop_assert!(b.validate("injected").is_ok());
            // The axis stays on the same side of the handle (left-hinged: robot's left).
            prop_assert!(b.hinge_axis.unwrap().point.y > 0.0);
        }

        #[test]
        fn handle_errors_move_the_front_rigidly(
            x in -0.1..0.1f64, y in -0.1..0.1f64, z in -0.1..0.1f64, radius in 0.2..0.7f64
        ) {
            let a = door(radius);
            let e = InjectedError { radius_m: 0.0, handle_offset_m: Vector3::new(x, y, z) };
            let b = e.apply(&a, &Vector3::z_axis());
            let moved = b.handle_position - a.handle_position;
            prop_assert!((moved.norm() - Vector3::new(x, y, z).norm()).abs() < 1e-12);
            // x is to the robot's left (+y of base_link), y out of the front (toward the robot).
            prop_assert!((moved - Vector3::new(-y, x, z)).norm() < 1e-12);
            prop_assert!((distance_to_axis(&b) - radius).abs() < 1e-9);
        }
    }
}
