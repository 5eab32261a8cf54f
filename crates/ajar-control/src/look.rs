//! Looking: lift every detection in the current frame and pick the target, then or again later.
//!
//! The first look takes the detection nearest the image centre (the head was aimed at the
//! target); later looks take the detection most like what was seen before, moved into the current
//! base frame, so a double door's twin a hand's width away is not taken for it. An injected
//! error (for studies) is added to every sighting before the choice, so each look sees the same
//! wrong front.

use std::time::Duration;

use nalgebra::{Point3, Vector3};

use ajar_core::{Articulation, Error, Result, RgbdFrame};
use ajar_perception::{keypoint_inside, lift_plane_quad, Detection, LiftSettings, Lifted};
use ajar_robot::{DriverJoint, JointGoal, Robot, StretchModel};

use crate::inject::InjectedError;
use crate::settle::{settle, SettleSettings};

/// What one look found.
pub struct Sighting {
    /// The target, in base_link.
    pub target: Articulation,
    /// The frame it was seen in.
    pub frame: RgbdFrame,
    /// The target's detection id, when the detector names detections.
    pub id: Option<String>,
    /// Every detection that lifted (camera frame), the target among them at `chosen`.
    pub lifted: Vec<Lifted>,
    /// Which of `lifted` is the target.
    pub chosen: usize,
}

/// Lifts every detection and picks the target: the one nearest the image centre (where the head
/// points), or the one most like `expected`.
pub fn perceive<R: Robot>(
    robot: &mut R,
    model: &StretchModel,
    detect: &mut dyn FnMut(&mut R, &RgbdFrame) -> Result<Vec<Detection>>,
    expected: Option<&Articulation>,
    injected: &InjectedError,
) -> Result<Sighting> {
    let frame = robot.camera_frame()?;
    let state = robot.joint_state()?;
    let q = model.configuration_from_joint_state(&state, "joint state")?;
    let base_from_camera = model.base_from_camera(q.head_pan, q.head_tilt);
    let up = base_from_camera.inverse().rotation * Vector3::z();
    let k = &frame.intrinsics;
    let (w, h) = (k.width as usize, k.height as usize);
    let detections: Vec<Detection> = detect(robot, &frame)?
        .into_iter()
        .filter(|d| keypoint_inside(d, w, h))
        .collect();
    let settings = LiftSettings {
        up_camera: Some(up),
        ..LiftSettings::default()
    };
    let mut best: Option<(f64, Articulation, Option<String>, usize)> = None;
    let mut all = Vec::new();
    for d in &detections {
        let Ok(lifted) = lift_plane_quad(&[&frame.depth_mm], k, d, &settings) else {
            continue;
        };
        let a = injected.apply(
            &lifted
                .articulation
                .transformed(&base_from_camera, "base_link"),
            &Vector3::z_axis(),
        );
        all.push(lifted);
        let score = match expected {
            Some(e) => resemblance(e, &a),
            None => (d.handle_px[0] - k.cx).hypot(d.handle_px[1] - k.cy) / k.fx,
        };
        if best.as_ref().is_none_or(|(s, _, _, _)| score < *s) {
            best = Some((score, a, d.id.clone(), all.len() - 1));
        }
    }
    let (_, target, id, chosen) = best.ok_or_else(|| Error::Infeasible {
        what: "perceiving the target".into(),
        why: format!("none of {} detections could be lifted", detections.len()),
    })?;
    Ok(Sighting {
        target,
        frame,
        id,
        lifted: all,
        chosen,
    })
}

/// How unlike a new sighting is to the expected target (m): the handle's distance across the
/// floor plus [`HEIGHT_WEIGHT`] times its height difference, plus the distance between hinge
/// axes for doors, plus 0.3 m for another articulation type. Beside a double door's twin (its
/// handle a hand's width away, its hinge at the far side) odometry drift alone could make the
/// twin's handle the nearer one.
fn resemblance(expected: &Articulation, seen: &Articulation) -> f64 {
    let offset = seen.handle_position - expected.handle_position;
    let handle = offset.xy().norm() + HEIGHT_WEIGHT * offset.z.abs();
    let hinge = match (&expected.hinge_axis, &seen.hinge_axis) {
        (Some(a), Some(b)) => (b.point - a.point).xy().norm(),
        _ => 0.0,
    };
    let kind = if seen.kind == expected.kind { 0.0 } else { 0.3 };
    handle + hinge + kind
}

/// How much more a handle's height difference counts than its offset across the floor. The
/// base drifts in the floor plane (carpet slip moved paper31's handles up to 0.37 m between
/// looks) but never up or down, so a handle at another height is another front (the drawer
/// above a door) or a poor keypoint, rarely the target moved.
const HEIGHT_WEIGHT: f64 = 3.0;

/// Turns the head to look at a point of the base frame, and waits until it (and everything
/// else) has stopped: the driver reports a head goal done within 0.52 rad of tilt, before the
/// camera points where it should.
pub fn head_at<R: Robot>(
    robot: &mut R,
    model: &StretchModel,
    target_base: &Point3<f64>,
    rest: &SettleSettings,
) -> Result<()> {
    let (pan, tilt) = model.head_angles_to_look_at(target_base);
    robot.move_joints(
        &[
            JointGoal::to(DriverJoint::HeadPan, pan),
            JointGoal::to(DriverJoint::HeadTilt, tilt),
        ],
        Duration::from_secs(10),
    )?;
    // At rest, not merely arrived: the frame and the joint state it is lifted with are read
    // one after the other, and must see the same head.
    settle(robot, rest)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ajar_core::{ArticulationKind, HandleOrientation};

    fn drawer_at(x: f64, y: f64, z: f64) -> Articulation {
        Articulation {
            frame: "base_link".into(),
            kind: ArticulationKind::Drawer,
            handle_position: Point3::new(x, y, z),
            handle_orientation: HandleOrientation::Horizontal,
            surface_normal: Vector3::x_axis(),
            hinge_axis: None,
            radius: None,
        }
    }

    #[test]
    fn a_handle_carried_across_the_floor_is_more_alike_than_the_front_above() {
        // Carpet slip carried the target 25 cm sideways; the drawer above it is 12 cm higher
        // and right where the target was expected.
        let expected = drawer_at(0.0, -0.85, 0.45);
        let drifted = drawer_at(0.25, -0.85, 0.46);
        let above = drawer_at(0.0, -0.85, 0.57);
        assert!(resemblance(&expected, &drifted) < resemblance(&expected, &above));
        // Handles at one height are compared by their distance alone.
        let near = drawer_at(0.05, -0.85, 0.45);
        assert!(resemblance(&expected, &near) < resemblance(&expected, &drifted));
        assert!((resemblance(&expected, &near) - 0.05).abs() < 1e-12);
    }
}
