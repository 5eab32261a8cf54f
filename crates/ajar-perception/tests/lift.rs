//! Lifting synthetic fronts of known geometry: errors for bad input, hinge sides under mirroring.

use ajar_core::{ArticulationKind, CameraIntrinsics, HandleOrientation};
use ajar_perception::{lift_paper_recipe, lift_plane_quad, Detection, LiftSettings};
use nalgebra::{Point3, Vector3};

const W: usize = 320;
const H: usize = 240;

fn camera() -> CameraIntrinsics {
    CameraIntrinsics::pinhole(W as u32, H as u32, 300.0, 300.0, 159.5, 119.5)
}

/// An upright camera (image y down = world down) looking at a 0.4 x 0.6 m door 1.4 m away,
/// turned 20 degrees, with a handle standing 3.5 cm proud `handle_side` metres right of centre.
/// Returns depth (mm), the front's mask, the handle pixel, the true handle point and normal.
struct Synthetic(Vec<u16>, Vec<bool>, [f64; 2], Point3<f64>, Vector3<f64>);

fn scene(handle_side: f64) -> Synthetic {
    let k = camera();
    let yaw = 20f64.to_radians();
    let normal = Vector3::new(yaw.sin(), 0.0, -yaw.cos()); // toward the camera
    let up = Vector3::new(0.0, -1.0, 0.0);
    let right = (-normal).cross(&up); // viewer's right
    let centre = Point3::new(0.0, 0.0, 1.4);
    let handle = centre + right * handle_side + up * 0.1 + normal * 0.035;
    let mut depth = vec![0u16; W * H];
    let mut mask = vec![false; W * H];
    for v in 0..H {
        for u in 0..W {
            let ray = Vector3::new((u as f64 - k.cx) / k.fx, (v as f64 - k.cy) / k.fy, 1.0);
            let t = normal.dot(&centre.coords) / normal.dot(&ray);
            let p = ray * t;
            let (s, h) = (
                (p - centre.coords).dot(&right),
                (p - centre.coords).dot(&up),
            );
            let on_front = s.abs() < 0.2 && h.abs() < 0.3;
            // The handle: a 12 mm bar, 12 cm tall, in front of the face.
            let rel = p - (handle.coords - normal * 0.035);
            let on_handle = rel.dot(&right).abs() < 0.006 && rel.dot(&up).abs() < 0.06;
            let z = if on_handle {
                // Its visible surface: a bar's radius in front of its axis.
                normal.dot(&(handle.coords + normal * 0.006)) / normal.dot(&ray)
            } else if on_front {
                t
            } else {
                2.5
            };
            depth[v * W + u] = (z * 1000.0).round() as u16;
            mask[v * W + u] = on_front || on_handle;
        }
    }
    let px = k.project(&handle).unwrap();
    Synthetic(depth, mask, [px.x, px.y], handle, normal)
}

fn detection(kind: ArticulationKind, mask: Vec<bool>, handle_px: [f64; 2]) -> Detection {
    Detection {
        kind,
        mask,
        handle_px,
        handle_orientation: HandleOrientation::Vertical,
        score: 1.0,
        id: None,
    }
}

fn settings() -> LiftSettings {
    LiftSettings {
        up_camera: Some(-Vector3::y()),
        ..LiftSettings::default()
    }
}

#[test]
fn a_synthetic_door_is_lifted_exactly_by_ours() {
    let Synthetic(depth, mask, px, handle, normal) = scene(0.16);
    let d = detection(ArticulationKind::LeftHinged, mask, px);
    let lifted = lift_plane_quad(&[&depth], &camera(), &d, &settings()).unwrap();
    let a = &lifted.articulation;
    assert!(
        (a.handle_position - handle).norm() < 0.005,
        "{:?} vs {handle:?}",
        a.handle_position
    );
    assert!(a.surface_normal.dot(&normal) > 0.9995);
    // Left-hinged: the axis on the viewer's left edge, 0.36 m from the handle (to 1 cm).
    let r = a.radius.unwrap();
    assert!((r - 0.36).abs() < 0.01, "radius {r}");
    let authors = lift_paper_recipe(&[&depth], &camera(), &d, &settings()).unwrap();
    assert!(authors.articulation.radius.is_some());
}

#[test]
fn mirroring_the_image_mirrors_the_hinge_side() {
    let Synthetic(depth, mask, px, _, _) = scene(0.16);
    let flip = |img: &[u16]| -> Vec<u16> {
        (0..W * H)
            .map(|i| img[(i / W) * W + (W - 1 - i % W)])
            .collect()
    };
    let flip_mask = |m: &[bool]| -> Vec<bool> {
        (0..W * H)
            .map(|i| m[(i / W) * W + (W - 1 - i % W)])
            .collect()
    };
    let k = camera();
    let left = lift_plane_quad(
        &[&depth],
        &k,
        &detection(ArticulationKind::LeftHinged, mask.clone(), px),
        &settings(),
    )
    .unwrap();
    let mirrored_px = [(W - 1) as f64 - px[0], px[1]];
    let right = lift_plane_quad(
        &[&flip(&depth)],
        &k,
        &detection(ArticulationKind::RightHinged, flip_mask(&mask), mirrored_px),
        &settings(),
    )
    .unwrap();
    let (la, ra) = (
        left.articulation.hinge_axis.unwrap(),
        right.articulation.hinge_axis.unwrap(),
    );
    // The principal point is the image centre, so mirroring the image mirrors camera x.
    assert!(
        (la.point.x + ra.point.x).abs() < 0.01 && (la.point.z - ra.point.z).abs() < 0.01,
        "{la:?} {ra:?}"
    );
    assert!(la.point.x < 0.0 && ra.point.x > 0.0);
    assert!(!left.hinge_side_corrected && !right.hinge_side_corrected);
    // Told "left-hinged" for the mirrored image, the handle sits on the left edge: corrected.
    let wrong = lift_plane_quad(
        &[&flip(&depth)],
        &k,
        &detection(ArticulationKind::LeftHinged, flip_mask(&mask), mirrored_px),
        &settings(),
    )
    .unwrap();
    assert_eq!(wrong.articulation.kind, ArticulationKind::RightHinged);
    assert!(wrong.hinge_side_corrected);
}

#[test]
fn bad_input_is_named() {
    let Synthetic(depth, mask, px, _, _) = scene(0.16);
    let k = camera();
    let s = settings();
    let err = |r: ajar_core::Result<ajar_perception::Lifted>| r.unwrap_err().to_string();
    assert!(err(lift_plane_quad(
        &[&depth],
        &k,
        &detection(ArticulationKind::Drawer, vec![false; W * H], px),
        &s
    ))
    .contains("empty"));
    let zeros = vec![0u16; W * H];
    assert!(err(lift_plane_quad(
        &[&zeros],
        &k,
        &detection(ArticulationKind::Drawer, mask.clone(), px),
        &s
    ))
    .contains("depth"));
    // 0xFFFF everywhere (a driver's "no return") is no reading, not a front 65.5 m away.
    let no_return = vec![u16::MAX; W * H];
    assert!(err(lift_plane_quad(
        &[&no_return],
        &k,
        &detection(ArticulationKind::Drawer, mask.clone(), px),
        &s
    ))
    .contains("depth"));
    assert!(err(lift_plane_quad(
        &[&depth],
        &k,
        &detection(ArticulationKind::Drawer, mask.clone(), [400.0, 10.0]),
        &s
    ))
    .contains("outside"));
    assert!(err(lift_plane_quad(
        &[&depth[..100]],
        &k,
        &detection(ArticulationKind::Drawer, mask.clone(), px),
        &s
    ))
    .contains("pixels"));
    assert!(err(lift_plane_quad(
        &[],
        &k,
        &detection(ArticulationKind::Drawer, mask, px),
        &s
    ))
    .contains("no depth"));
}

#[test]
fn averaging_depth_frames_is_accepted_and_stable() {
    let Synthetic(depth, mask, px, handle, _) = scene(-0.1);
    let d = detection(ArticulationKind::Drawer, mask, px);
    let two = lift_plane_quad(&[&depth, &depth], &camera(), &d, &settings()).unwrap();
    assert!((two.articulation.handle_position - handle).norm() < 0.005);
    assert!(two.articulation.hinge_axis.is_none());
}
