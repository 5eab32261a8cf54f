//! The physics the opening skill depends on: contact effort and guarded moves, recoil, friction
//! grasps that hold or slip, and fronts that never sleep through a push.

use std::time::Duration;

use ajar_core::BasePose;
use ajar_robot::{Configuration, DriverJoint, JointGoal, MoveOutcome, Robot, StretchModel};
use ajar_sim::{
    d435_intrinsics, front_truths, BarOrientation, DriverBehaviour, Environment, FloorType, Front,
    FrontJoint, FrontKind, Handle, HandleKind, Hinge, Material, MaterialKind, Recoil, Room, Scene,
    SimRobot, SimRobotSetup, Unit, UnitPose, SCHEMA_VERSION,
};
use nalgebra::{Point3, Vector3};
use rand::SeedableRng;

fn material(kind: MaterialKind) -> Material {
    Material {
        kind,
        color: [0.6, 0.5, 0.4],
    }
}

/// A room with one base unit against the wall y = 0: a drawer on top (horizontal bar) and a
/// left-hinged door below (vertical bar).
fn test_scene(drawer_spring: Option<f64>, drawer_friction: f64) -> Scene {
    let handle = |orientation| Handle {
        kind: HandleKind::Bar,
        orientation,
        length: 0.2,
        diameter: 0.012,
        standoff: 0.035,
        u: 0.5,
        v: 0.5,
        material: material(MaterialKind::Metal),
    };
    let drawer = Front {
        id: "unit/drawer".into(),
        kind: FrontKind::Drawer,
        hinge: None,
        left: 0.0,
        bottom: 0.55,
        width: 0.5,
        height: 0.2,
        gap: 0.004,
        thickness: 0.02,
        material: material(MaterialKind::Paint),
        handle: Some(handle(BarOrientation::Horizontal)),
        joint: FrontJoint {
            lower: 0.0,
            upper: 0.4,
            initial: 0.0,
            damping: 4.0,
            friction: drawer_friction,
            recoil: drawer_spring.map(|stiffness| Recoil {
                stiffness,
                rest: 0.0,
            }),
            mass: 2.0,
        },
        drawer_depth: Some(0.45),
        panel: None,
        visuals: Vec::new(),
    };
    let door = Front {
        id: "unit/door".into(),
        kind: FrontKind::Door,
        hinge: Some(Hinge::Left),
        left: 0.0,
        bottom: 0.1,
        width: 0.5,
        height: 0.45,
        gap: 0.004,
        thickness: 0.02,
        material: material(MaterialKind::Paint),
        handle: Some(Handle {
            u: 0.85,
            ..handle(BarOrientation::Vertical)
        }),
        joint: FrontJoint {
            lower: 0.0,
            upper: 1.9,
            initial: 0.0,
            damping: 0.5,
            friction: 0.1,
            recoil: Some(Recoil {
                stiffness: 2.0,
                rest: 0.0,
            }),
            mass: 3.0,
        },
        drawer_depth: None,
        panel: None,
        visuals: Vec::new(),
    };
    Scene {
        schema_version: SCHEMA_VERSION,
        name: "physics test".into(),
        environment: Environment::Custom,
        room: Room {
            size: [4.0, 4.0, 2.6],
            floor: FloorType::Tile,
            floor_material: material(MaterialKind::Tile),
            wall_material: material(MaterialKind::Plaster),
        },
        lights: vec![],
        units: vec![Unit {
            id: "unit".into(),
            pose: UnitPose {
                x: 2.0,
                y: 0.55,
                yaw: std::f64::consts::FRAC_PI_2,
            },
            width: 0.5,
            depth: 0.55,
            height: 0.78,
            elevation: 0.0,
            carcass_material: material(MaterialKind::Wood),
            plinth: 0.05,
            countertop: None,
            fronts: vec![drawer, door],
            stiles: Vec::new(),
            collision: Vec::new(),
            visuals: Vec::new(),
        }],
        clutter: vec![],
    }
}

/// A robot whose grasp centre sits `gap` metres in front of `target` (room frame, on a front
/// facing +y) with the arm out `arm` and the fingers open, wrist rolled for a horizontal bar.
fn robot_reaching(scene: Scene, target: Point3<f64>, gap: f64, arm: f64, roll: f64) -> SimRobot {
    let model = StretchModel::builtin();
    let mut joints = Configuration {
        arm,
        gripper: 0.3,
        wrist_roll: roll,
        ..Default::default()
    };
    // The arm points along base -y; facing a front whose normal is +y means base yaw 0.
    let at_zero_lift = model.grasp_center(&joints).translation.vector;
    joints.lift = target.z - at_zero_lift.z;
    let base = BasePose::new(
        target.x - at_zero_lift.x,
        target.y + gap - at_zero_lift.y,
        0.0,
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let intrinsics = d435_intrinsics(&mut rng);
    let mut robot = SimRobot::new(SimRobotSetup {
        scene,
        true_model: model.clone(),
        believed_model: model,
        intrinsics,
        base_in_room: base,
        joints,
        seed: 1,
    });
    // These tests are of the physics, so each command runs to its end; how stretch_driver ends
    // goals early or late has its own tests (driver_model.rs).
    robot.driver = DriverBehaviour::Ideal;
    robot
}

fn handle_point(scene: &Scene, front: usize) -> Point3<f64> {
    front_truths(scene, &[])[front].handle_room
}

#[test]
fn pushing_a_closed_drawer_raises_the_arm_effort_and_a_guarded_move_stops() {
    let scene = test_scene(None, 2.0);
    // Aim 4 cm to the side of the drawer handle, at the panel's face height.
    let mut panel = handle_point(&scene, 0);
    panel.x += 0.15;
    panel.y -= 0.035; // the handle's stand-off: aim at the face itself
    let mut robot = robot_reaching(scene, panel, 0.03, 0.2, std::f64::consts::FRAC_PI_2);
    let before = robot.joint_state().unwrap();
    let outcome = robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Arm, 0.35).guarded(40.0)],
            Duration::from_secs(5),
        )
        .unwrap();
    let MoveOutcome::Contact { joint, effort_pct } = outcome else {
        panic!("expected a contact, got {outcome:?}");
    };
    assert_eq!(joint, "joint_arm");
    assert!(effort_pct > 40.0, "{effort_pct}");
    let arm = robot.physics.joints.arm;
    let travelled = arm - before.position_of("joint_arm").unwrap();
    assert!(
        travelled > 0.02 && travelled < 0.06,
        "the arm moved {travelled} m"
    );
    assert!(
        robot.physics.state[0].q.abs() < 1e-9,
        "a closed drawer cannot be pushed in"
    );
    assert!(robot.violations.is_empty());
}

#[test]
fn free_motion_stays_below_the_contact_threshold() {
    let scene = test_scene(None, 2.0);
    let mut far = handle_point(&scene, 0);
    far.x += 0.15;
    let mut robot = robot_reaching(scene, far, 0.5, 0.0, 0.0);
    let outcome = robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Arm, 0.3).guarded(40.0)],
            Duration::from_secs(5),
        )
        .unwrap();
    assert_eq!(outcome, MoveOutcome::Reached);
    assert!(robot.efforts_pct().1.abs() < 15.0);
}

#[test]
fn joint_efforts_are_measured_with_noise_and_the_offsets_of_gravity_and_cable_drag() {
    // At rest in an empty room: the lift holds the arm up (about 20 effort_pct), the arm's
    // cable chain pulls harder the further it is out, and no two readings are the same.
    let mut scene = test_scene(None, 2.0);
    scene.units.clear();
    let mut robot = robot_at(scene, BasePose::new(2.0, 2.0, 0.0));
    let at_rest = |robot: &mut SimRobot, arm: f64| {
        robot
            .move_joints(
                &[JointGoal::to(DriverJoint::Arm, arm)],
                Duration::from_secs(10),
            )
            .unwrap();
        robot.wait(Duration::from_millis(200)).unwrap();
        let mut readings = Vec::new();
        for _ in 0..50 {
            robot.wait(Duration::from_millis(20)).unwrap();
            let state = robot.joint_state().unwrap();
            readings.push((
                state.effort_of("joint_lift").unwrap(),
                state.effort_of("joint_arm").unwrap(),
            ));
        }
        readings
    };
    let mean = |r: &[(f64, f64)], pick: fn(&(f64, f64)) -> f64| {
        r.iter().map(pick).sum::<f64>() / r.len() as f64
    };
    let sd = |r: &[(f64, f64)], pick: fn(&(f64, f64)) -> f64| {
        let m = mean(r, pick);
        (r.iter().map(|x| (pick(x) - m).powi(2)).sum::<f64>() / r.len() as f64).sqrt()
    };
    let retracted = at_rest(&mut robot, 0.0);
    let extended = at_rest(&mut robot, 0.5);
    let lift = mean(&retracted, |x| x.0);
    assert!((15.0..25.0).contains(&lift), "lift holding the arm: {lift}");
    let drag = mean(&extended, |x| x.1) - mean(&retracted, |x| x.1);
    assert!((1.0..4.0).contains(&drag), "cable drag at 0.5 m: {drag}");
    for (name, spread) in [
        ("lift", sd(&retracted, |x| x.0)),
        ("arm", sd(&retracted, |x| x.1)),
    ] {
        assert!(
            (0.3..3.0).contains(&spread),
            "{name} effort spread {spread}"
        );
    }
}

#[test]
fn a_released_door_with_a_recoil_spring_swings_shut() {
    let scene = test_scene(None, 2.0);
    let far = Point3::new(3.5, 3.0, 0.5);
    let mut robot = robot_reaching(scene, far, 0.0, 0.0, 0.0);
    robot.physics.state[1].q = 1.0;
    robot
        .move_joints(
            &[JointGoal::to(DriverJoint::HeadPan, 0.0)],
            Duration::from_millis(10),
        )
        .unwrap();
    let mut t = 0.0;
    while t < 6.0 {
        robot.physics.step(&Configuration::default(), (0.0, 0.0));
        t += robot.physics.params.dt;
    }
    assert!(
        robot.physics.state[1].q < 0.05,
        "door still at {}",
        robot.physics.state[1].q
    );
}

/// Grasps the drawer handle with the grasp centre `depth_offset` metres off the bar along the
/// approach (0 = centred in the pads), then pulls the arm in by 0.12 m against a 200 N/m spring
/// (20 N at 0.1 m). Returns (grasp held at the end, drawer opening).
fn grasp_and_pull(depth_offset: f64) -> (bool, f64) {
    let scene = test_scene(Some(200.0), 0.5);
    let handle = handle_point(&scene, 0);
    let mut robot = robot_reaching(
        scene,
        handle,
        depth_offset,
        0.25,
        std::f64::consts::FRAC_PI_2,
    );
    let close = robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Gripper, -0.25)],
            Duration::from_secs(3),
        )
        .unwrap();
    assert_eq!(close, MoveOutcome::Reached);
    assert!(
        robot.physics.grasp.is_some(),
        "the gripper closed on nothing"
    );
    let pull = JointGoal {
        velocity: Some(0.05),
        ..JointGoal::to(DriverJoint::Arm, 0.13)
    };
    robot.move_joints(&[pull], Duration::from_secs(6)).unwrap();
    let held = robot.physics.grasp.is_some();
    // Let a lost drawer spring back.
    robot
        .move_joints(
            &[JointGoal::to(DriverJoint::HeadPan, 0.1)],
            Duration::from_secs(2),
        )
        .unwrap();
    (held, robot.physics.state[0].q)
}

#[test]
fn a_centred_grasp_holds_a_20_newton_pull_and_an_off_centre_one_slips() {
    let (held, opening) = grasp_and_pull(0.0);
    assert!(held, "the centred grasp was lost");
    assert!(
        opening > 0.09,
        "the centred grasp opened the drawer only {opening} m"
    );
    let (held, opening) = grasp_and_pull(0.014);
    assert!(!held, "the shallow grasp held a 20 N pull");
    assert!(
        opening < 0.05,
        "the drawer stayed open {opening} m after the grasp was lost"
    );
}

#[test]
fn no_front_sleeps_through_a_slow_push() {
    // An open drawer pushed closed at 1 cm/s moves as soon as the fingers touch it.
    let scene = test_scene(None, 0.5);
    let mut panel = handle_point(&scene, 0);
    panel.x += 0.15;
    panel.y -= 0.035;
    panel.y += 0.1; // the drawer starts 10 cm open
    let mut robot = robot_reaching(scene, panel, 0.01, 0.2, std::f64::consts::FRAC_PI_2);
    robot.physics.state[0].q = 0.1;
    let push = JointGoal {
        velocity: Some(0.01),
        ..JointGoal::to(DriverJoint::Arm, 0.25)
    };
    robot.move_joints(&[push], Duration::from_secs(6)).unwrap();
    let q = robot.physics.state[0].q;
    assert!(q < 0.07, "the drawer did not follow the push: {q}");
    let _ = Vector3::<f64>::zeros();
}

#[test]
fn commands_outside_the_limits_are_refused_and_logged() {
    let scene = test_scene(None, 2.0);
    let mut robot = robot_reaching(scene, Point3::new(3.0, 3.0, 0.5), 0.0, 0.0, 0.0);
    for goal in [
        JointGoal::to(DriverJoint::Lift, 1.5),
        JointGoal {
            velocity: Some(2.0),
            ..JointGoal::to(DriverJoint::Arm, 0.1)
        },
        JointGoal::to(DriverJoint::Arm, 0.1).guarded(120.0),
        JointGoal::to(DriverJoint::WristYaw, 0.1).guarded(30.0),
    ] {
        assert!(robot.move_joints(&[goal], Duration::from_secs(1)).is_err());
    }
    assert_eq!(robot.violations.len(), 4);
    assert!(robot
        .translate_base(f64::NAN, Duration::from_secs(1))
        .is_err());
}

#[test]
fn carpet_makes_rotations_fall_short() {
    let mut shortfalls = Vec::new();
    for floor in [FloorType::Tile, FloorType::Carpet] {
        let mut scene = test_scene(None, 2.0);
        scene.room.floor = floor;
        let mut robot = robot_reaching(scene, Point3::new(2.0, 2.6, 0.5), 0.0, 0.0, 0.0);
        let start = robot.true_base().yaw;
        robot.rotate_base(1.0, Duration::from_secs(30)).unwrap();
        shortfalls.push(1.0 - (robot.true_base().yaw - start));
        // Odometry believes the command was carried out in full.
        assert!((robot.base_odometry().unwrap().yaw - 1.0).abs() < 0.01);
    }
    assert!(shortfalls[0] < 0.02, "tile {}", shortfalls[0]);
    assert!(shortfalls[1] > 0.04, "carpet {}", shortfalls[1]);
}

/// A robot on the floor at `base`, arm in and raised, nothing in its hand.
fn robot_at(scene: Scene, base: BasePose) -> SimRobot {
    let model = StretchModel::builtin();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut robot = SimRobot::new(SimRobotSetup {
        scene,
        true_model: model.clone(),
        believed_model: model,
        intrinsics: d435_intrinsics(&mut rng),
        base_in_room: base,
        joints: Configuration {
            lift: 0.9,
            ..Default::default()
        },
        seed: 1,
    });
    robot.driver = DriverBehaviour::Ideal;
    robot
}

#[test]
fn the_base_driving_into_an_open_door_is_stopped_and_the_collision_recorded() {
    // The door (hinged on its left seen from the room, at x = 2.25) stands open at 86 degrees,
    // its panel across the path of a base driving along +x, 55 cm in front of the unit, the
    // hand raised above the units.
    let open_door = |initial: f64| {
        let mut scene = test_scene(None, 1.0);
        let door = &mut scene.units[0].fronts[1];
        door.joint.recoil = None;
        door.joint.initial = initial;
        scene
    };
    let start = BasePose::new(1.4, 1.1, 0.0);
    let mut shut = robot_at(open_door(0.0), start);
    let outcome = shut.translate_base(1.0, Duration::from_secs(30)).unwrap();
    assert_eq!(
        outcome,
        MoveOutcome::Reached,
        "the path is clear with the door shut"
    );
    assert!(
        shut.physics.collisions.is_empty(),
        "{:?}",
        shut.physics.collisions
    );

    let mut robot = robot_at(open_door(1.5), start);
    let outcome = robot.translate_base(1.0, Duration::from_secs(30)).unwrap();
    let MoveOutcome::Contact { joint, .. } = &outcome else {
        panic!("the base drove through the open door: {outcome:?}");
    };
    assert!(joint.contains("open unit/door"), "{joint}");
    let travelled = robot.true_base().x - start.x;
    assert!(
        (0.3..0.9).contains(&travelled),
        "stopped after {travelled} m"
    );
    // One collision, of the base: its footprint stopped it, or its body pressed the panel first
    // (the physics' base_link).
    let base_hits: Vec<_> = robot
        .physics
        .collisions
        .iter()
        .filter(|c| c.link == "base" || c.link == "base_link")
        .collect();
    assert_eq!(base_hits.len(), 1, "{:?}", robot.physics.collisions);
    assert_eq!(base_hits[0].touched, ajar_sim::Touched::Front(1));
}

#[test]
fn the_base_driving_into_a_box_on_the_floor_stalls_against_it_and_the_collision_is_recorded() {
    // A 30 cm box on the floor 0.7 m ahead of a base driving along +x, away from the unit.
    let start = BasePose::new(0.8, 2.5, 0.0);
    let with_box = |present: bool| {
        let mut scene = test_scene(None, 1.0);
        if present {
            scene.clutter.push(ajar_sim::Clutter {
                shape: ajar_sim::ClutterShape::Box,
                position: [1.65, 2.5, 0.0],
                yaw: 0.0,
                size: [0.3, 0.3, 0.3],
                material: material(MaterialKind::Wood),
            });
        }
        scene
    };
    let mut clear = robot_at(with_box(false), start);
    let outcome = clear.translate_base(1.0, Duration::from_secs(30)).unwrap();
    assert_eq!(outcome, MoveOutcome::Reached);
    assert!(clear.physics.collisions.is_empty());

    let mut robot = robot_at(with_box(true), start);
    let outcome = robot.translate_base(1.0, Duration::from_secs(30)).unwrap();
    let MoveOutcome::Contact { joint, .. } = &outcome else {
        panic!("the base drove through the box: {outcome:?}");
    };
    assert!(joint.contains("pressed fixed geometry"), "{joint}");
    // Stopped at the box: base_link's front edge (4.5 cm ahead of it) at the box's face (1.5 m).
    let travelled = robot.true_base().x - start.x;
    assert!(
        (0.6..0.68).contains(&travelled),
        "stopped after {travelled} m"
    );
    let hits = &robot.physics.collisions;
    assert_eq!(hits.len(), 1, "{hits:?}");
    assert_eq!(hits[0].touched, ajar_sim::Touched::Fixed);
    assert_eq!(hits[0].link, "base_link");
}

#[test]
fn a_door_swinging_into_the_standing_base_stops_there_and_the_collision_is_recorded() {
    // The door hinged at (2.25, 0.55) is flung open toward the room at 4 rad/s (free, it swings
    // past 90 degrees); a base standing beside its arc (its box from x = 2.02 to 2.35 and y =
    // 0.68 to 1.02) is in its way at about 30 degrees, and the door bounces off it.
    let swinging = || {
        let mut scene = test_scene(None, 1.0);
        scene.units[0].fronts[1].joint.recoil = None;
        scene
    };
    let swing = |robot: &mut SimRobot| {
        robot.physics.state[1].q = 0.05;
        robot.physics.state[1].qd = 4.0;
        let mut widest: f64 = 0.0;
        for _ in 0..2000 {
            robot.physics.step(&Configuration::default(), (0.0, 0.0));
            widest = widest.max(robot.physics.state[1].q);
        }
        widest
    };
    let mut away = robot_at(swinging(), BasePose::new(0.8, 2.5, 0.0));
    let free = swing(&mut away);
    assert!(free > 0.8, "the free door only swung to {free} rad");
    assert!(away.physics.collisions.is_empty());

    let mut robot = robot_at(swinging(), BasePose::new(2.3, 0.85, 0.0));
    let stopped = swing(&mut robot);
    assert!(
        (0.35..0.65).contains(&stopped),
        "the door beside the base swung to {stopped} rad"
    );
    let hits: Vec<_> = robot.physics.collisions.iter().collect();
    assert!(!hits.is_empty(), "no collision recorded");
    assert!(
        hits.iter()
            .all(|c| c.link == "base_link" && c.touched == ajar_sim::Touched::Front(1)),
        "{hits:?}"
    );
}

#[test]
fn the_arm_pressing_a_panel_is_a_collision_and_the_gripper_pressing_it_is_not() {
    let scene = test_scene(None, 1.0);
    let handle = handle_point(&scene, 0);
    // The fingers against the drawer's panel beside its handle: the gripper's work.
    let mut robot = robot_reaching(
        scene.clone(),
        handle + Vector3::new(0.15, 0.0, 0.0),
        0.08,
        0.1,
        0.0,
    );
    let arm = robot.physics.joints.arm;
    robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Arm, arm + 0.1)],
            Duration::from_secs(3),
        )
        .unwrap();
    assert!(
        robot.physics.loads.max_contact_n > 10.0,
        "the fingers never pressed the panel"
    );
    assert!(
        robot.physics.collisions.is_empty(),
        "{:?}",
        robot.physics.collisions
    );
    // The lift driven down onto the carcass's top (it has no countertop): pressed on.
    let top = Point3::new(handle.x + 0.15, handle.y - 0.3, 0.78);
    let mut robot = robot_reaching(scene, top + Vector3::new(0.0, 0.0, 0.12), 0.0, 0.3, 0.0);
    let lift = robot.physics.joints.lift;
    robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Lift, lift - 0.2)],
            Duration::from_secs(3),
        )
        .unwrap();
    assert!(
        robot
            .physics
            .collisions
            .iter()
            .any(|c| c.touched == ajar_sim::Touched::Fixed && c.force_n >= 10.0),
        "the hand came down on the carcass with no collision: {:?}",
        robot.physics.collisions
    );
}
