//! How an imported front opens, read from its joint: a drawer (a slide along the face's outward
//! normal; one along the face is a sliding door and refused) or a door hinged by where its axis
//! lies, its range turned to ajar's convention (0 closed, positive outward), and what the file
//! left to a default or gave beyond what the unit can hold.

use ajar_core::{Error, Result};

use super::super::format::{FrontKind, Hinge};
use super::super::urdf_boxes::Aabb;
use super::{UnitFrame, UrdfObject};

/// The most a drawer's slide may lean from the face's outward normal (its cosine): a prismatic
/// joint farther off runs along the face, a sliding door, which the skill cannot open.
const MIN_DRAWER_AXIS_COS: f64 = 0.8;

/// How a front opens, read from its joint.
pub(super) struct Opening {
    pub(super) kind: FrontKind,
    pub(super) hinge: Option<Hinge>,
    pub(super) drawer_depth: Option<f64>,
    /// How far it opens on ajar's convention (positive opens outward, from the closed pose).
    pub(super) upper: f64,
    /// What the file did not say and was taken by default, or said and was cut.
    pub(super) guessed: Vec<String>,
}

/// A prismatic joint along the outward normal is a drawer (one along the face, a sliding door, is
/// refused), any other a door hinged by where its axis lies; the limits are flipped where a
/// small positive motion would carry the panel inward.
pub(super) fn opening(
    object: &UrdfObject,
    frame: &UnitFrame,
    joint: &ajar_robot::Joint,
    panel: &Aabb,
) -> Result<Opening> {
    let (outward, right) = (&frame.outward, &frame.right);
    // Which way opens: a small positive motion must carry the panel outward.
    let root_from_parent = object.poses[joint.parent];
    let axis_root = (root_from_parent * joint.origin).rotation * joint.axis.into_inner();
    if joint.kind == ajar_robot::JointKind::Prismatic
        && axis_root.normalize().dot(outward).abs() < MIN_DRAWER_AXIS_COS
    {
        let degrees = axis_root
            .normalize()
            .dot(outward)
            .abs()
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees();
        return Err(Error::invalid(
            &object.source,
            format!(
                "joint {:?} slides {degrees:.0} degrees off the front's outward normal: a sliding \
                 door (or a slide along the face), which ajar does not open; it is not imported \
                 as a drawer (a drawer's slide is within {:.0} degrees of the normal)",
                joint.name,
                MIN_DRAWER_AXIS_COS.acos().to_degrees()
            ),
        ));
    }
    let axis_point = (root_from_parent * joint.origin).translation.vector * object.scale;
    let panel_centre = panel.centre();
    let outward_motion = match joint.kind {
        ajar_robot::JointKind::Prismatic => axis_root.dot(outward),
        _ => axis_root.cross(&(panel_centre - axis_point)).dot(outward),
    };
    let flip = outward_motion < 0.0;
    // A slide's travel is a length, scaled with the object.
    let length_scale = match joint.kind {
        ajar_robot::JointKind::Prismatic => object.scale,
        _ => 1.0,
    };
    let mut guessed = Vec::new();
    let name = &joint.name;
    let upper = match joint.limits {
        Some(limits) => {
            // On ajar's convention: outward positive.
            let (lower, upper) = if flip {
                (-limits.upper, -limits.lower)
            } else {
                (limits.lower, limits.upper)
            };
            if lower < -1e-9 {
                guessed.push(format!(
                    "joint {name:?}: its range [{}, {}] also moves {:.3} past closed, inward; \
                     imported from closed (0) outward",
                    limits.lower, limits.upper, -lower
                ));
            }
            upper * length_scale
        }
        // A continuous joint turns either way: it opens a quarter turn outward, whichever sign
        // that is (the documented default; a file that means more gives limits).
        None => {
            guessed.push(format!(
                "joint {name:?} has no limits (continuous): taken to open a quarter turn outward"
            ));
            CONTINUOUS_DOOR_OPENING_RAD
        }
    };
    // The imported front opens from 0 (closed) to `upper`; motion past closed is dropped.
    let upper = upper.max(0.0);
    let (kind, hinge, drawer_depth, upper) = match joint.kind {
        ajar_robot::JointKind::Prismatic => {
            let d = (frame.depth - 0.02).max(0.05);
            if upper > d {
                guessed.push(format!(
                    "joint {name:?} slides {upper:.2} m, more than the carcass holds: cut to its \
                     depth, {d:.2} m"
                ));
            }
            (FrontKind::Drawer, None, Some(d), upper.min(d))
        }
        _ => {
            let hinge = if axis_root.z.abs() > 0.7 {
                if (axis_point - panel_centre).dot(right) < 0.0 {
                    Hinge::Left
                } else {
                    Hinge::Right
                }
            } else if axis_point.z > panel_centre.z {
                Hinge::Top
            } else {
                Hinge::Bottom
            };
            if upper > std::f64::consts::PI {
                guessed.push(format!(
                    "joint {name:?} turns {:.0} degrees: cut to 180",
                    upper.to_degrees()
                ));
            }
            (
                FrontKind::Door,
                Some(hinge),
                None,
                upper.min(std::f64::consts::PI),
            )
        }
    };
    Ok(Opening {
        kind,
        hinge,
        drawer_depth,
        upper,
        guessed,
    })
}

/// How far a door on a `continuous` joint (no limits) is taken to open: a quarter turn.
const CONTINUOUS_DOOR_OPENING_RAD: f64 = std::f64::consts::FRAC_PI_2;

/// The least a front must open to be imported: 3 degrees for a door, 1 cm for a drawer.
pub(super) const MIN_DOOR_OPENING_RAD: f64 = 0.05;
/// See [`MIN_DOOR_OPENING_RAD`].
pub(super) const MIN_DRAWER_TRAVEL_M: f64 = 0.01;
