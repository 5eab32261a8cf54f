//! The ROS path on loopback, in one process: the simulated Stretch served as stretch_driver,
//! driven by `RosRobot`; and a driver that publishes bad messages, which `RosRobot` refuses and
//! answers by stopping the robot.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use ajar_robot::{DriverJoint, JointGoal, MoveOutcome, Robot};
use ajar_ros::interface::*;
use ajar_ros::msgs::*;
use ajar_ros::{serve, DriverSettings, RosRobot, RosSettings};
use ros2_client::{MessageTypeName, Name};

/// Domains per test, so that tests running at once do not hear each other.
fn settings(domain_id: u16) -> RosSettings {
    RosSettings {
        domain_id,
        connect_timeout: Duration::from_secs(30),
        ..RosSettings::default()
    }
}

/// The pushing benchmark's simulated Stretch served as stretch_driver on `domain`, starting in
/// position mode or not, until the returned flag is set; the thread returns the driver's report
/// and the final joints.
fn simulated_driver(
    domain: u16,
    start_in_position_mode: bool,
) -> (
    Arc<AtomicBool>,
    std::thread::JoinHandle<(ajar_ros::DriverReport, ajar_robot::Configuration)>,
) {
    let stop = Arc::new(AtomicBool::new(false));
    let driver_stop = stop.clone();
    let driver = std::thread::spawn(move || {
        let (mut robot, _) = ajar_sim::pushing_benchmark(0).unwrap();
        let settings = DriverSettings {
            domain_id: domain,
            max_duration: Some(Duration::from_secs(120)),
            start_in_position_mode,
            ..DriverSettings::default()
        };
        let report = serve(&mut robot, &settings, &driver_stop).unwrap();
        (report, robot.physics.joints)
    });
    (stop, driver)
}

#[test]
fn the_simulated_stretch_moves_senses_and_feels_contact_over_dds() {
    let domain = 41;
    let (stop, driver) = simulated_driver(domain, true);
    let mut robot = RosRobot::connect(settings(domain)).unwrap();
    let state = robot.joint_state().unwrap();
    let lift = state.position_of("joint_lift").unwrap();
    assert!(state.position_of("joint_arm").is_some());
    let frame = robot.camera_frame().unwrap();
    assert_eq!(
        (frame.intrinsics.width, frame.intrinsics.height),
        (640, 480)
    );
    assert!(frame.depth_mm.iter().any(|&d| d > 0));
    // A lift motion arrives, runs and is reported.
    let outcome = robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Lift, lift + 0.05)],
            Duration::from_secs(10),
        )
        .unwrap();
    assert_eq!(outcome, MoveOutcome::Reached);
    let lift_now = |robot: &mut RosRobot| {
        robot
            .joint_state()
            .unwrap()
            .position_of("joint_lift")
            .unwrap()
    };
    // As stretch_driver: done within the lift's 15 mm tolerance, and the lift goes on.
    let done_at = lift_now(&mut robot);
    let at_the_goals_end = robot.camera_frame().unwrap().stamp_s;
    assert!(
        (done_at - (lift + 0.05)).abs() < 0.016,
        "{lift} -> {done_at}"
    );
    robot.wait(Duration::from_secs(1)).unwrap();
    let after = lift_now(&mut robot);
    assert!((after - (lift + 0.05)).abs() < 0.005, "{lift} -> {after}");
    // A frame now shows the lift where it went on to, not where the goal's end left it: the
    // camera keeps streaming while joints settle (a frame from a goal's end once placed the
    // map's view of the gripper centimetres off, cli_ros seed 8).
    // The driver renders at its own pace: on a starved machine the next frame may take longer
    // than the second of settling, so wait for it (bounded), but it must come.
    let mut settled = robot.camera_frame().unwrap().stamp_s;
    for _ in 0..50 {
        if settled > at_the_goals_end {
            break;
        }
        robot.wait(Duration::from_millis(200)).unwrap();
        settled = robot.camera_frame().unwrap().stamp_s;
    }
    assert!(
        settled > at_the_goals_end,
        "no frame after the goal's end ({at_the_goals_end} s) within 11 s of settling: the last was taken at {settled} s"
    );
    // The arm pushes the drawer's panel: a guarded extension ends in contact (code 100).
    let arm = robot
        .joint_state()
        .unwrap()
        .position_of("joint_arm")
        .unwrap();
    let outcome = robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Arm, arm + 0.2).guarded(40.0)],
            Duration::from_secs(10),
        )
        .unwrap();
    assert!(
        matches!(&outcome, MoveOutcome::Contact { joint, effort_pct } if joint == "joint_arm" && *effort_pct > 20.0),
        "{outcome:?}"
    );
    // The base turns in position mode; odometry follows.
    let before = robot.base_odometry().unwrap();
    robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Arm, 0.0)],
            Duration::from_secs(10),
        )
        .unwrap();
    assert_eq!(
        robot.rotate_base(0.1, Duration::from_secs(10)).unwrap(),
        MoveOutcome::Reached
    );
    // Done within 6 degrees at once; the turn itself takes a moment.
    robot.wait(Duration::from_secs(2)).unwrap();
    let turned = robot.base_odometry().unwrap();
    assert!(
        (turned.yaw - before.yaw - 0.1).abs() < 0.02,
        "{before:?} -> {turned:?}"
    );
    // Outside the limits, nothing is sent.
    let e = robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Lift, 1.5)],
            Duration::from_secs(10),
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("outside its limits"), "{e}");
    assert!(robot.translate_base(5.0, Duration::from_secs(10)).is_err());
    // So are speeds and contact thresholds the motors do not take.
    let too_fast = JointGoal {
        velocity: Some(5.0),
        ..JointGoal::to(DriverJoint::Arm, 0.1)
    };
    let too_hard = JointGoal::to(DriverJoint::Arm, 0.1).guarded(120.0);
    let no_guard = JointGoal::to(DriverJoint::WristYaw, 0.0).guarded(20.0);
    for bad in [too_fast, too_hard, no_guard] {
        let e = robot
            .move_joints(&[bad], Duration::from_secs(10))
            .unwrap_err()
            .to_string();
        assert!(e.contains("not sent"), "{bad:?}: {e}");
    }
    // Stowing is a service that moves the arm.
    robot.stow().unwrap();
    // A frame after the motion shows the world after it.
    let later = robot.camera_frame().unwrap();
    assert!(later.stamp_s > frame.stamp_s);
    robot.stop().unwrap();
    stop.store(true, Ordering::SeqCst);
    let (report, _) = driver.join().unwrap();
    assert_eq!(report.motion_goals, 4, "{:?}", report.log);
    // Triggers are asked again until answered, so a call may arrive twice.
    assert!(report.service_calls.get(STOP).is_some_and(|&n| n >= 1));
    assert!(report
        .service_calls
        .get(POSITION_MODE)
        .is_some_and(|&n| n >= 1));
    // Stowing moves the robot: asked once, never queued twice.
    assert_eq!(report.service_calls.get(STOW), Some(&1));
}

/// A stand-in stretch_driver that publishes `joint_state` and `camera` as given and counts
/// `/stop_the_robot` calls: real DDS, wrong content.
fn bad_driver(
    domain_id: u16,
    joint_state: JointStateMsg,
    camera: Option<(ImageMsg, ImageMsg, Option<CameraInfoMsg>)>,
    stop: Arc<AtomicBool>,
) -> std::thread::JoinHandle<usize> {
    std::thread::spawn(move || {
        let (_context, mut node) = join(domain_id, "bad_driver").unwrap();
        let topic = |node: &mut ros2_client::Node, full: &str, ty: &str, qos| {
            node.create_topic(
                &Name::parse(full).unwrap(),
                MessageTypeName::new("sensor_msgs", ty),
                qos,
            )
            .unwrap()
        };
        let t = topic(&mut node, JOINT_STATES, "JointState", &JOINT_STATE_QOS);
        let joints = node.create_publisher::<JointStateMsg>(&t, None).unwrap();
        let t = topic(&mut node, COLOR_IMAGE, "Image", &CAMERA_QOS);
        let color = node.create_publisher::<ImageMsg>(&t, None).unwrap();
        let t = topic(&mut node, DEPTH_IMAGE, "Image", &CAMERA_QOS);
        let depth = node.create_publisher::<ImageMsg>(&t, None).unwrap();
        let t = topic(&mut node, COLOR_INFO, "CameraInfo", &CAMERA_QOS);
        let info = node.create_publisher::<CameraInfoMsg>(&t, None).unwrap();
        let stops = trigger_server(&mut node, STOP).unwrap();
        let mut calls = 0;
        while !stop.load(Ordering::SeqCst) {
            joints.publish(joint_state.clone()).unwrap();
            if let Some((c, d, i)) = &camera {
                color.publish(c.clone()).unwrap();
                depth.publish(d.clone()).unwrap();
                if let Some(i) = i {
                    info.publish(i.clone()).unwrap();
                }
            }
            while let Ok(Some((id, _))) = stops.receive_request() {
                calls += 1;
                stops
                    .send_response(
                        id,
                        TriggerResponse {
                            success: true,
                            message: "stopped".into(),
                        },
                    )
                    .unwrap();
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        calls
    })
}

fn good_state() -> JointStateMsg {
    JointStateMsg {
        header: Header::at(1.0, "base_link"),
        name: vec!["joint_lift".into(), "wrist_extension".into()],
        position: vec![0.5, 0.1],
        velocity: vec![],
        effort: vec![0.0, 0.0],
    }
}

fn camera(width: u32, height: u32, info: bool) -> (ImageMsg, ImageMsg, Option<CameraInfoMsg>) {
    let k = ajar_core::CameraIntrinsics::pinhole(640, 480, 615.0, 615.0, 320.0, 240.0);
    let frame = ajar_core::RgbdFrame::new(
        vec![100; 3 * 640 * 480],
        vec![1500; 640 * 480],
        k.clone(),
        1.0,
    )
    .unwrap();
    let (mut color, depth) = image_msgs(&frame);
    if (width, height) != (640, 480) {
        color.width = width;
        color.height = height;
        color.step = 3 * width;
        color.data = vec![100; (3 * width * height) as usize];
    }
    (color, depth, info.then(|| camera_info_msg(&k, 1.0)))
}

fn refused(
    domain: u16,
    state: JointStateMsg,
    cam: Option<(ImageMsg, ImageMsg, Option<CameraInfoMsg>)>,
    says: &[&str],
) {
    let stop = Arc::new(AtomicBool::new(false));
    let driver = bad_driver(domain, state, cam.clone(), stop.clone());
    let mut robot = RosRobot::connect(settings(domain)).unwrap();
    let e = if cam.is_some() {
        robot.camera_frame().unwrap_err()
    } else {
        robot.joint_state().unwrap_err()
    }
    .to_string();
    for s in says {
        assert!(e.contains(s), "{e} should say {s}");
    }
    // Give the stop request time to be answered, then end the stand-in.
    std::thread::sleep(Duration::from_millis(300));
    stop.store(true, Ordering::SeqCst);
    assert!(
        driver.join().unwrap() >= 1,
        "the robot was not stopped after: {e}"
    );
}

#[test]
fn unknown_joints_and_nan_positions_are_refused_and_stop_the_robot() {
    let mut unknown = good_state();
    unknown.name[1] = "joint_elbow".into();
    refused(42, unknown, None, &[JOINT_STATES, "joint_elbow"]);
    let mut nan = good_state();
    nan.position[0] = f64::NAN;
    refused(43, nan, None, &[JOINT_STATES, "NaN"]);
}

#[test]
fn a_frame_of_the_wrong_size_or_without_camera_info_is_refused_and_stops_the_robot() {
    refused(
        44,
        good_state(),
        Some(camera(320, 240, true)),
        &[COLOR_IMAGE, "320x240"],
    );
    refused(
        45,
        good_state(),
        Some(camera(640, 480, false)),
        &[COLOR_INFO, "camera_info"],
    );
}

#[test]
fn a_driver_left_in_navigation_mode_refuses_joint_goals_until_prepare() {
    let domain = 47;
    let (stop, driver) = simulated_driver(domain, false);
    let mut robot = RosRobot::connect(settings(domain)).unwrap();
    let tilt = robot
        .joint_state()
        .unwrap()
        .position_of("joint_head_tilt")
        .unwrap();
    let look = [JointGoal::to(DriverJoint::HeadTilt, tilt - 0.1)];
    let err = robot
        .move_joints(&look, Duration::from_secs(10))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("navigation mode") && err.contains("-100"),
        "{err}"
    );
    let mut robot = RosRobot::connect(settings(domain)).unwrap();
    robot.prepare().unwrap();
    assert_eq!(
        robot.move_joints(&look, Duration::from_secs(10)).unwrap(),
        MoveOutcome::Reached
    );
    stop.store(true, Ordering::SeqCst);
    let (report, _) = driver.join().unwrap();
    assert!(report.motion_goals >= 2, "{report:?}");
}

#[test]
fn a_goal_right_after_a_stop_waits_out_the_drivers_refusal() {
    let domain = 48;
    let (stop, driver) = simulated_driver(domain, true);
    let mut robot = RosRobot::connect(settings(domain)).unwrap();
    robot.prepare().unwrap();
    assert_eq!(
        robot.is_homed(),
        Some(true),
        "the driver publishes /is_homed"
    );
    let tilt = robot
        .joint_state()
        .unwrap()
        .position_of("joint_head_tilt")
        .unwrap();
    // The driver rejects a goal within 0.2 s of /stop_the_robot; the client lets that pass.
    robot.stop().unwrap();
    let look = [JointGoal::to(DriverJoint::HeadTilt, tilt - 0.1)];
    assert_eq!(
        robot.move_joints(&look, Duration::from_secs(10)).unwrap(),
        MoveOutcome::Reached
    );
    stop.store(true, Ordering::SeqCst);
    let (report, _) = driver.join().unwrap();
    assert_eq!(report.rejected_goals, 0, "{report:?}");
    assert_eq!(report.service_calls.get(STOP), Some(&1), "{report:?}");
}
