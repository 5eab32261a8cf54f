//! Pictures for a person of one look and one plan: the colour image with what perception lifted
//! drawn on it ([`draw_lifted`]), and a plan drawn from above and from the side against its
//! scene ([`draw_plan`]). `ajar perceive`, `ajar plan`, `ajar demo` and `ajar run` write them.
//!
//! Not here: the study's plots (`plots`, SVG) and the episode strips (`frames`).

use nalgebra::{Isometry3, Point2, Point3, Vector3};

use ajar_core::{ArticulationKind, CameraIntrinsics, Primitive, Shape};
use ajar_image::{
    draw_disc, draw_line, draw_polygon, draw_text, upright, upright_from_raw, RgbImage,
};
use ajar_perception::Lifted;
use ajar_planning::Plan;
use ajar_robot::StretchModel;

/// The colour image `rgb` (`w` x `h`, raw orientation), upright, with each lifted front's
/// corners, normal, handle and hinge axis.
pub fn draw_lifted(
    rgb: &[u8],
    w: usize,
    h: usize,
    k: &CameraIntrinsics,
    lifted: &[Lifted],
) -> RgbImage {
    let mut img = RgbImage::from_raw(h, w, upright(rgb, w, h, 3)).expect("sizes match");
    let project = |p: &Point3<f64>| {
        let px = k.project(p).unwrap_or(Point2::new(f64::NAN, f64::NAN));
        upright_from_raw(px.x, px.y, h)
    };
    for l in lifted {
        let a = &l.articulation;
        let colour = match a.kind {
            ArticulationKind::Drawer => [60, 180, 75],
            ArticulationKind::LeftHinged => [0, 130, 200],
            _ => [245, 130, 48],
        };
        draw_polygon(
            &mut img,
            &l.corners.iter().map(project).collect::<Vec<_>>(),
            colour,
            2,
        );
        let tip = a.handle_position + a.surface_normal.into_inner() * 0.15;
        draw_line(
            &mut img,
            project(&a.handle_position),
            project(&tip),
            [255, 255, 0],
            2,
        );
        if let Some(axis) = a.hinge_axis {
            let top = axis.point + axis.direction.into_inner() * 0.8;
            draw_line(
                &mut img,
                project(&axis.point),
                project(&top),
                [230, 25, 75],
                3,
            );
        }
        draw_disc(&mut img, project(&a.handle_position), 5.0, [255, 255, 255]);
        draw_disc(&mut img, project(&a.handle_position), 3.0, colour);
        let (x, y) = project(&l.corners[0]);
        if x.is_finite() && y.is_finite() {
            draw_text(
                &mut img,
                x.max(0.0) as i64 + 3,
                y.max(0.0) as i64 + 3,
                &format!("{:?} {:.2}", a.kind, l.score).to_lowercase(),
                [255, 255, 255],
                1,
            );
        }
    }
    img
}

/// The 12 edges of a box primitive, projected by `project`.
fn draw_box(
    img: &mut RgbImage,
    pose: &Isometry3<f64>,
    half: &Vector3<f64>,
    project: &dyn Fn(&Point3<f64>) -> (f64, f64),
    colour: [u8; 3],
) {
    let corner = |i: usize| {
        let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
        pose * Point3::new(s(1) * half.x, s(2) * half.y, s(4) * half.z)
    };
    for a in 0..8usize {
        for bit in [1usize, 2, 4] {
            let b = a | bit;
            if b != a {
                draw_line(img, project(&corner(a)), project(&corner(b)), colour, 1);
            }
        }
    }
}

/// Top-down (left) and side (right) views of the robot at the first, middle and last waypoints
/// against the scene, with every waypoint's target.
pub fn draw_plan(model: &StretchModel, result: &Plan, scene: &[Primitive]) -> RgbImage {
    let (w, h) = (1200usize, 600usize);
    let mut img = RgbImage::new(w, h);
    img.data.iter_mut().for_each(|c| *c = 245);
    let targets: Vec<Point3<f64>> = result
        .waypoints
        .iter()
        .map(|wp| Point3::from(wp.target_base))
        .collect();
    let nav = result.navigation_target;
    let middle = (targets.iter().fold(Vector3::zeros(), |a, p| a + p.coords)
        / targets.len().max(1) as f64
        + Vector3::new(nav.x, nav.y, 0.0))
        / 2.0;
    let scale = 260.0; // pixels per metre
    let top = move |p: &Point3<f64>| {
        (
            300.0 + (p.x - middle.x) * scale,
            300.0 - (p.y - middle.y) * scale,
        )
    };
    // Side view: look along the base's heading at the navigation target (the arm reaches sideways).
    let across = Vector3::new(-nav.yaw.sin(), nav.yaw.cos(), 0.0);
    let side = move |p: &Point3<f64>| {
        (
            900.0 - (p.coords - middle).dot(&across) * scale,
            560.0 - p.z * scale * 0.75,
        )
    };
    for primitive in scene
        .iter()
        .filter(|p| p.name != "floor" && p.name != "wall")
    {
        if let Shape::Box { half_extents } = primitive.shape {
            let colour = if primitive.name.starts_with("target") {
                [200, 80, 60]
            } else {
                [150, 150, 150]
            };
            draw_box(
                &mut img,
                &primitive.frame_from_shape,
                &half_extents,
                &top,
                colour,
            );
            draw_box(
                &mut img,
                &primitive.frame_from_shape,
                &half_extents,
                &side,
                colour,
            );
        }
    }
    draw_line(&mut img, (600.0, 0.0), (600.0, h as f64), [0, 0, 0], 1);
    let n = result.waypoints.len();
    for (k, wp) in result.waypoints.iter().enumerate() {
        if k == 0 || k == n / 2 || k + 1 == n {
            let colour = match (wp.reached, k) {
                (false, _) => [220, 40, 40],
                (true, 0) => [20, 120, 40],
                (true, k) if k + 1 == n => [30, 90, 200],
                _ => [120, 170, 120],
            };
            let s_from_base = wp.q.base().world_from_base();
            for p in model.collision_shapes(&wp.q.configuration()) {
                if let Shape::Box { half_extents } = p.shape {
                    let pose = s_from_base * p.frame_from_shape;
                    draw_box(&mut img, &pose, &half_extents, &top, colour);
                    draw_box(&mut img, &pose, &half_extents, &side, colour);
                }
            }
        }
        let t = Point3::from(wp.target_base);
        let marker = if wp.reached {
            [30, 30, 200]
        } else {
            [220, 40, 40]
        };
        draw_disc(&mut img, top(&t), 3.0, marker);
        draw_disc(&mut img, side(&t), 3.0, marker);
    }
    let start = Point3::new(nav.x, nav.y, 0.0);
    let heading = Point3::new(
        nav.x + 0.3 * nav.yaw.cos(),
        nav.y + 0.3 * nav.yaw.sin(),
        0.0,
    );
    draw_line(&mut img, top(&start), top(&heading), [0, 0, 0], 2);
    draw_text(
        &mut img,
        8,
        8,
        &format!(
            "top view: {} of {} reached ({}); first green, middle pale, last blue",
            result.reached_count,
            n,
            result.solver.title()
        ),
        [255, 255, 255],
        1,
    );
    draw_text(
        &mut img,
        608,
        8,
        "side view, looking along the base's heading",
        [255, 255, 255],
        1,
    );
    img
}
