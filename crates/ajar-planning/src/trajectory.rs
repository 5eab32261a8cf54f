//! End-effector waypoints that open a front, as the authors define them.
//!
//! The handle frame H has its origin at the handle, +y along the outward normal (made
//! horizontal), +x to the left of a person facing the front, z up. Waypoints in H:
//!
//! * drawer: (0, 0.035 k, 0) for k = 0..9, straight out, constant gripper orientation;
//! * left-hinged door (hinge at x = +r): x = r sin a + r, y = r cos a for a from 3 pi/2 to 2 pi in
//!   10 degree steps, i.e. the handle's path as the door opens by theta = a - 3 pi/2, with the
//!   gripper turning with the door (its approach stays along the door's inward normal);
//! * right-hinged: mirrored (hinge at x = -r).
//!
//! When the articulation carries a measured hinge axis, doors turn the handle about that axis
//! instead (the same arc when the axis lies on the handle's line, and the right one when the
//! handle stands off the face).
//!
//! The gripper's roll is pi/2 for a horizontal handle and 0 for a vertical one; its pitch is 0.

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use ajar_core::{Articulation, ArticulationKind, Error, HandleOrientation, Result};

/// Settings of the waypoint generator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrajectorySettings {
    /// Number of waypoints (the first is the grasp).
    pub waypoints: usize,
    /// Total pull of a drawer (m).
    pub drawer_pull_m: f64,
    /// Total opening of a door (rad).
    pub door_arc_rad: f64,
}

impl Default for TrajectorySettings {
    fn default() -> Self {
        Self {
            waypoints: 10,
            drawer_pull_m: 0.315,
            door_arc_rad: std::f64::consts::FRAC_PI_2,
        }
    }
}

/// One gripper target, in the start frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EeTarget {
    /// Grasp-centre position.
    pub position: Point3<f64>,
    /// Horizontal unit direction the gripper points (into the front).
    pub approach: Vector3<f64>,
    /// Wrist roll (rad).
    pub roll: f64,
    /// How open the front is at this waypoint (m or rad).
    pub opening: f64,
}

/// `S_from_handle` for an articulation expressed in the start frame.
pub(crate) fn handle_frame(articulation: &Articulation) -> Result<Isometry3<f64>> {
    let n = articulation.surface_normal.into_inner();
    let out = Vector3::new(n.x, n.y, 0.0);
    if out.norm() < 0.2 {
        return Err(Error::invalid(
            "articulation.normal",
            "the front faces up or down; only upright fronts can be opened",
        ));
    }
    let y = out.normalize();
    let x = y.cross(&Vector3::z());
    let rotation = Rotation3::from_basis_unchecked(&[x, y, Vector3::z()]);
    Ok(Isometry3::from_parts(
        Translation3::from(articulation.handle_position.coords),
        UnitQuaternion::from_rotation_matrix(&rotation),
    ))
}

/// The wrist roll for a handle orientation.
pub(crate) fn roll_for(orientation: HandleOrientation) -> f64 {
    match orientation {
        HandleOrientation::Horizontal => std::f64::consts::FRAC_PI_2,
        HandleOrientation::Vertical | HandleOrientation::Knob => 0.0,
    }
}

/// The waypoints that open `articulation` (start frame).
pub fn end_effector_targets(
    articulation: &Articulation,
    settings: &TrajectorySettings,
) -> Result<Vec<EeTarget>> {
    articulation.validate("articulation")?;
    if settings.waypoints < 2 {
        return Err(Error::invalid(
            "trajectory.waypoints",
            "at least 2 are needed",
        ));
    }
    let s_from_h = handle_frame(articulation)?;
    let inward = s_from_h.rotation * -Vector3::y();
    let roll = roll_for(articulation.handle_orientation);
    let n = settings.waypoints;
    let step = |k: usize| k as f64 / (n - 1) as f64;
    let targets = match articulation.kind {
        ArticulationKind::Drawer => (0..n)
            .map(|k| {
                let pull = settings.drawer_pull_m * step(k);
                EeTarget {
                    position: s_from_h * Point3::new(0.0, pull, 0.0),
                    approach: inward,
                    roll,
                    opening: pull,
                }
            })
            .collect(),
        ArticulationKind::LeftHinged | ArticulationKind::RightHinged
            if articulation.hinge_axis.is_some() =>
        {
            // With a measured axis, turn the handle about it: the sense is the one that carries
            // the handle outward. This keeps the handle's stand-off from the face, which the
            // authors' construction (hinge on the handle's line at x = +-r) ignores.
            let axis = articulation.hinge_axis.expect("checked above");
            let offset = articulation.handle_position - axis.point;
            let normal = articulation.surface_normal.into_inner();
            let sense = if axis.direction.cross(&offset).dot(&normal) >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let direction = nalgebra::Unit::new_normalize(axis.direction.into_inner() * sense);
            (0..n)
                .map(|k| {
                    let theta = settings.door_arc_rad * step(k);
                    let turn = UnitQuaternion::from_axis_angle(&direction, theta);
                    EeTarget {
                        position: axis.point + turn * offset,
                        approach: turn * inward,
                        roll,
                        opening: theta,
                    }
                })
                .collect()
        }
        ArticulationKind::LeftHinged | ArticulationKind::RightHinged => {
            let r = articulation
                .radius
                .filter(|r| r.is_finite() && *r > 0.0)
                .ok_or_else(|| {
                    Error::invalid("articulation.radius", "a door needs a positive radius")
                })?;
            // Left-hinged doors turn clockwise seen from above (about -z), right-hinged ones
            // counter-clockwise; `side` is +1 for left.
            let side = if articulation.kind == ArticulationKind::LeftHinged {
                1.0
            } else {
                -1.0
            };
            (0..n)
                .map(|k| {
                    let theta = settings.door_arc_rad * step(k);
                    let a = 1.5 * std::f64::consts::PI + theta;
                    let local = Point3::new(side * (r * a.sin() + r), r * a.cos(), 0.0);
                    let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -side * theta);
                    EeTarget {
                        position: s_from_h * local,
                        approach: turn * inward,
                        roll,
                        opening: theta,
                    }
                })
                .collect()
        }
        ArticulationKind::TopHinged | ArticulationKind::BottomHinged => {
            return Err(Error::Infeasible {
                what: format!("opening a {:?} front", articulation.kind).to_lowercase(),
                why: "top- and bottom-hinged flaps are not supported yet".into(),
            })
        }
    };
    Ok(targets)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use ajar_core::HingeAxis;

    pub(crate) fn door(kind: ArticulationKind) -> Articulation {
        // A front facing -x of the start frame (the robot looks at it along +x), 1.5 m ahead.
        let side = if kind == ArticulationKind::LeftHinged {
            1.0
        } else {
            -1.0
        };
        Articulation {
            frame: "base_link".into(),
            kind,
            handle_position: Point3::new(1.5, 0.0, 0.8),
            handle_orientation: HandleOrientation::Vertical,
            surface_normal: -Vector3::x_axis(),
            // Facing the front (looking along +x) the viewer's left is +y.
            hinge_axis: Some(HingeAxis {
                point: Point3::new(1.5, side * 0.4, 0.0),
                direction: Vector3::z_axis(),
            }),
            radius: Some(0.4),
        }
    }

    #[test]
    fn drawer_waypoints_go_straight_out() {
        let mut drawer = door(ArticulationKind::LeftHinged);
        drawer.kind = ArticulationKind::Drawer;
        let t = end_effector_targets(&drawer, &TrajectorySettings::default()).unwrap();
        assert_eq!(t.len(), 10);
        assert!((t[9].position - t[0].position - Vector3::new(-0.315, 0.0, 0.0)).norm() < 1e-12);
        assert!((t[1].position - t[0].position).norm() - 0.035 < 1e-12);
        assert!(t.iter().all(|w| (w.approach - Vector3::x()).norm() < 1e-12));
    }

    #[test]
    fn door_waypoints_follow_the_arc_about_the_hinge() {
        for kind in [ArticulationKind::LeftHinged, ArticulationKind::RightHinged] {
            let art = door(kind);
            let t = end_effector_targets(&art, &TrajectorySettings::default()).unwrap();
            let s_from_h = handle_frame(&art).unwrap();
            let side = if kind == ArticulationKind::LeftHinged {
                1.0
            } else {
                -1.0
            };
            let hinge = s_from_h * Point3::new(side * 0.4, 0.0, 0.0);
            for w in &t {
                assert!(((w.position - hinge).norm() - 0.4).abs() < 1e-12);
                // The approach stays perpendicular to the door, i.e. along the radius.
                let radial = (w.position - hinge).normalize();
                assert!(w.approach.dot(&radial).abs() < 1e-12, "{kind:?}");
            }
            // Fully open, the handle stands out from the wall by the radius.
            let out = (t[9].position - t[0].position).dot(&(s_from_h.rotation * Vector3::y()));
            assert!((out - 0.4).abs() < 1e-12);
            assert_eq!(t[0].position, art.handle_position);
        }
    }

    #[test]
    fn flaps_and_doors_without_radius_are_refused() {
        let mut flap = door(ArticulationKind::LeftHinged);
        flap.kind = ArticulationKind::TopHinged;
        assert!(end_effector_targets(&flap, &TrajectorySettings::default())
            .unwrap_err()
            .to_string()
            .contains("not supported"));
        let mut no_radius = door(ArticulationKind::RightHinged);
        no_radius.radius = None;
        assert!(
            end_effector_targets(&no_radius, &TrajectorySettings::default())
                .unwrap_err()
                .to_string()
                .contains("radius")
        );
    }
}
