//! The robot's own map (`ajar_perception::WorldMap`) against the truth it never sees: how much of
//! a generated kitchen's visible surface it covers, and whether the planner keeps the arm off a
//! box it knows of only from depth.

use ajar_core::{distance_to_point, CameraIntrinsics, Primitive, Shape};
use ajar_eval::{prepare, Condition, DemoEpisode};
use ajar_perception::{MapSettings, WorldMap};
use ajar_planning::{plan, PlanSettings};
use ajar_robot::{Robot, StretchModel};
use nalgebra::{Isometry3, Point3, Vector3};

/// Distance from `p` to the nearest primitive.
fn nearest(boxes: &[Primitive], p: &Point3<f64>) -> f64 {
    boxes
        .iter()
        .map(|b| distance_to_point(&b.shape, &b.frame_from_shape, p).0)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_map_of_a_generated_kitchen_covers_what_the_camera_saw_within_3_cm() {
    // Seed 27's kitchen, realistic depth noise, no calibration error: the map is
    // judged on sensing, not on a head calibrated off.
    let demo = DemoEpisode::of_seed(27).unwrap();
    let condition = Condition {
        calibration_error: 0.0,
        ..Condition::default()
    };
    let mut world = prepare(&demo.run(), &condition).unwrap();
    let model = world.believed.clone();
    let robot = &mut world.robot;
    let state = robot.joint_state().unwrap();
    let q = model
        .configuration_from_joint_state(&state, "joint state")
        .unwrap();
    let odom_from_base = robot.base_odometry().unwrap().world_from_base();
    let odom_from_camera = odom_from_base * model.base_from_camera(q.head_pan, q.head_tilt);
    let frame = robot.camera_frame().unwrap();
    let mut map = WorldMap::new(MapSettings::default());
    map.integrate(&frame.depth_mm, &frame.intrinsics, &odom_from_camera, &[])
        .unwrap();
    let boxes = map.primitives_in(&odom_from_base.inverse(), 3.0, None);
    assert!(!boxes.is_empty());

    // The truth of what was seen: the same view without sensor noise.
    robot.noise = ajar_sim::SensorNoise::NONE;
    let truth = robot.camera_frame().unwrap();
    let k = &truth.intrinsics;
    let base_from_odom = odom_from_base.inverse();
    let (mut seen, mut covered) = (0usize, 0usize);
    for v in (0..k.height as usize).step_by(4) {
        for u in (0..k.width as usize).step_by(4) {
            let d = truth.depth_mm[v * k.width as usize + u];
            if d == 0 || d > 3300 {
                continue;
            }
            let p = odom_from_camera * k.unproject(u as f64 + 0.5, v as f64 + 0.5, d as f64 / 1e3);
            // Obstacles only: not the floor, and out of the robot's own footprint.
            let in_base = base_from_odom * p;
            if p.z < 0.1 || in_base.x.hypot(in_base.y) < 0.4 {
                continue;
            }
            seen += 1;
            covered += usize::from(nearest(&boxes, &(base_from_odom * p)) <= 0.03);
        }
    }
    let share = covered as f64 / seen.max(1) as f64;
    eprintln!(
        "covered {covered} of {seen} seen points ({:.1}%), {} boxes",
        100.0 * share,
        boxes.len()
    );
    assert!(seen > 2000, "only {seen} surface points seen");
    assert!(
        share >= 0.95,
        "the map covers {:.1}% of {seen} seen surface points within 3 cm ({} boxes)",
        100.0 * share,
        boxes.len()
    );
}

/// Depth (mm) of an axis-aligned box (`lo`..`hi`, base frame) seen from `base_from_camera`.
fn render_box(
    k: &CameraIntrinsics,
    base_from_camera: &Isometry3<f64>,
    lo: &Point3<f64>,
    hi: &Point3<f64>,
) -> Vec<u16> {
    let origin = base_from_camera.translation.vector;
    let mut depth = vec![0u16; (k.width * k.height) as usize];
    for v in 0..k.height as usize {
        for u in 0..k.width as usize {
            let ray_camera = k.unproject(u as f64 + 0.5, v as f64 + 0.5, 1.0).coords;
            let ray = base_from_camera.rotation * ray_camera;
            // Slab test: where the ray enters the box.
            let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
            for a in 0..3 {
                let (o, r) = (origin[a], ray[a]);
                if r.abs() < 1e-12 {
                    if o < lo[a] || o > hi[a] {
                        t1 = -1.0;
                    }
                    continue;
                }
                let (ta, tb) = ((lo[a] - o) / r, (hi[a] - o) / r);
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            }
            if t1 >= t0 && t0 > 0.0 {
                // Along the ray with unit optical z: t is the depth.
                depth[v * k.width as usize + u] = (t0 * 1000.0).round() as u16;
            }
        }
    }
    depth
}

#[test]
fn a_box_seen_only_in_depth_keeps_the_arm_off_it_which_an_empty_scene_does_not() {
    let model = StretchModel::builtin();
    let settings = PlanSettings::default();
    // A benchmark target planned with no scene; the box goes where the arm then passes.
    let case = ajar_planning::bench_cases(100, 10)
        .into_iter()
        .find(|c| {
            plan(&model, &c.articulation, &[], &settings)
                .map(|p| p.success())
                .unwrap_or(false)
        })
        .expect("a benchmark case plans without a scene");
    let blind = plan(&model, &case.articulation, &[], &settings).unwrap();
    let middle = &blind.waypoints[blind.waypoints.len() / 2];
    let arm = model
        .collision_shapes(&middle.q.configuration())
        .into_iter()
        .find(|p| p.name.starts_with("link_arm_l0"))
        .expect("the arm has a collision shape");
    let centre = middle.q.base().world_from_base() * (arm.frame_from_shape * Point3::origin());
    let half = Vector3::repeat(0.06);
    let (lo, hi) = (centre - half, centre + half);
    let box_shape = Shape::Box { half_extents: half };
    let truth = Isometry3::translation(centre.x, centre.y, centre.z);
    let hits = |p: &ajar_planning::Plan| {
        p.waypoints.iter().take(p.executable_count).any(|w| {
            model.collision_spheres(&[], true).iter().any(|s| {
                let poses = model
                    .tree()
                    .link_poses(&model.tree_positions(&w.q.configuration()))
                    .unwrap();
                let c = w.q.base().world_from_base() * (poses[s.link] * s.centre);
                distance_to_point(&box_shape, &truth, &c).0 < s.radius
            })
        })
    };
    assert!(hits(&blind), "the box was placed on the arm's path");

    // The head looks at the box from the start; the box exists only in that depth image.
    let k = CameraIntrinsics::pinhole(320, 240, 300.0, 300.0, 160.0, 120.0);
    let (pan, tilt) = (0..80)
        .map(|i| -2.0 + 0.05 * i as f64)
        .flat_map(|pan| (0..32).map(move |j| (pan, -1.2 + 0.05 * j as f64)))
        .min_by(|a, b| {
            let off = |(pan, tilt): (f64, f64)| {
                let c = model.base_from_camera(pan, tilt).inverse() * centre;
                if c.z <= 0.0 {
                    return f64::INFINITY;
                }
                (c.x / c.z).hypot(c.y / c.z)
            };
            off(*a).total_cmp(&off(*b))
        })
        .unwrap();
    let base_from_camera = model.base_from_camera(pan, tilt);
    let depth = render_box(&k, &base_from_camera, &lo, &hi);
    assert!(depth.iter().filter(|&&d| d > 0).count() > 200);
    let mut map = WorldMap::new(MapSettings {
        stride_px: 1,
        ..MapSettings::default()
    });
    map.integrate(&depth, &k, &base_from_camera, &[]).unwrap();
    let scene = map.primitives_in(&Isometry3::identity(), 3.0, None);
    let seeing = plan(&model, &case.articulation, &scene, &settings).unwrap();
    eprintln!(
        "against the map: {} of {} waypoints executable, {} boxes",
        seeing.executable_count,
        seeing.waypoints.len(),
        scene.len()
    );
    assert!(!hits(&seeing), "the plan against the map runs into the box");
}

/// The official URDF of an RE2 with the standard gripper, if `../shared` is beside the checkout.
fn standard_gripper_model() -> Option<StretchModel> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "../../../shared/robots/stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_gripper.urdf",
    );
    path.is_file()
        .then(|| StretchModel::from_urdf_file(&path).unwrap())
}

#[test]
fn the_robots_own_arm_and_gripper_stay_out_of_its_map_under_the_heads_calibration_error() {
    use ajar_robot::{DriverJoint, JointGoal};
    use std::time::Duration;
    // Seed 8's room and calibration error, with the built-in model and the standard-gripper
    // URDF: the arm in, the gripper open as after navigating, the head looking down at the
    // gripper and the base from several angles. No box of the map may lie on or beside the
    // robot. (Without the body's pointing margin, the steep looks left 3 to 5 boxes on the
    // base and beside the gripper: the head's few degrees of error put them outside the
    // spheres.)
    let mut models = vec![StretchModel::builtin()];
    models.extend(standard_gripper_model());
    let demo = DemoEpisode::of_seed(8).unwrap();
    let mut worst = (0usize, String::new());
    for believed in models {
        let mut world =
            ajar_eval::prepare_with_model(&demo.run(), &Condition::default(), believed).unwrap();
        let model = world.believed.clone();
        let robot = &mut world.robot;
        let wait = Duration::from_secs(20);
        let settle = ajar_control::SettleSettings::default();
        ajar_control::move_joints_arrived(
            robot,
            &[
                JointGoal::to(DriverJoint::Lift, 0.4),
                JointGoal::to(DriverJoint::Arm, 0.0),
                JointGoal::to(DriverJoint::WristYaw, 0.0),
                JointGoal::to(DriverJoint::Gripper, 0.2),
            ],
            wait,
            &settle,
        )
        .unwrap();
        for pan in [-1.3, -1.6, -1.9] {
            for tilt in [-0.7, -0.87, -1.1] {
                ajar_control::move_joints_arrived(
                    robot,
                    &[
                        JointGoal::to(DriverJoint::HeadPan, pan),
                        JointGoal::to(DriverJoint::HeadTilt, tilt),
                    ],
                    wait,
                    &settle,
                )
                .unwrap();
                let frame = robot.camera_frame().unwrap();
                let state = robot.joint_state().unwrap();
                let q = model
                    .configuration_from_joint_state(&state, "joint state")
                    .unwrap();
                let odom_from_base = robot.base_odometry().unwrap().world_from_base();
                let odom_from_camera =
                    odom_from_base * model.base_from_camera(q.head_pan, q.head_tilt);
                let body = ajar_control::body_spheres(&model, &q, &odom_from_base).unwrap();
                let mut map = WorldMap::new(MapSettings::default());
                let update = map
                    .integrate(&frame.depth_mm, &frame.intrinsics, &odom_from_camera, &body)
                    .unwrap();
                let robot_shapes = model.collision_shapes(&q);
                let on_robot: Vec<String> = map
                    .primitives_in(&odom_from_base.inverse(), 3.0, None)
                    .iter()
                    .filter(|b| {
                        let centre = Point3::from(b.frame_from_shape.translation.vector);
                        nearest(&robot_shapes, &centre) < 0.06
                    })
                    .map(|b| b.name.clone())
                    .collect();
                let view = format!(
                    "{} pan {pan} tilt {tilt}: {} points on the robot, boxes beside it {on_robot:?}",
                    model.source(),
                    update.on_robot
                );
                eprintln!("{view}");
                if on_robot.len() >= worst.0 {
                    worst = (on_robot.len(), view);
                }
            }
        }
    }
    assert_eq!(worst.0, 0, "{}", worst.1);
}
