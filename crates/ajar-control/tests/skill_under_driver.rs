//! The skill's answers to stretch_driver's behaviour, on the simulated Stretch with the driver
//! model (`DriverBehaviour::StretchDriver`): each test shows the awkward behaviour with a bare
//! command, then the skill coping with it.

use std::time::Duration;

use ajar_control::{
    correct_by_touch, head_at, load_pct, navigate, rotate_base_arrived, settle,
    translate_base_arrived, ComplianceSettings, CorrectionSettings, NavigationSettings, PreGrasp,
    PullCompliance, SettleSettings, Skill, SkillSettings, Stage, TouchMotion,
};
use ajar_core::{BasePose, HandleOrientation, Primitive, RgbdFrame};
use ajar_perception::Detection;
use ajar_planning::{WaypointResult, WholeBodyQ};
use ajar_robot::{Configuration, DriverJoint, JointGoal, MoveOutcome, Robot, StretchModel};
use ajar_sim::{
    front_truths, generate, pushing_benchmark, reaching_pose, DriverBehaviour, Environment,
    FloorType, FrontKind, GenerateParams, SimRobot, SimRobotSetup,
};
use nalgebra::Point3;
use rand::SeedableRng;

fn nothing_seen(_: &mut SimRobot, _: &RgbdFrame) -> ajar_core::Result<Vec<Detection>> {
    Ok(Vec::new())
}

fn no_obstacles(_: &mut SimRobot) -> ajar_core::Result<Vec<Primitive>> {
    Ok(Vec::new())
}

fn robot_at(scene: ajar_sim::Scene, base: BasePose, joints: Configuration, seed: u64) -> SimRobot {
    let model = StretchModel::builtin();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut robot = SimRobot::new(SimRobotSetup {
        scene,
        true_model: model.clone(),
        believed_model: model,
        intrinsics: ajar_sim::d435_intrinsics(&mut rng),
        base_in_room: base,
        joints,
        seed,
    });
    robot.driver = DriverBehaviour::StretchDriver;
    robot
}

/// A robot on tile in the middle of an empty room.
fn empty_room() -> SimRobot {
    let mut scene = generate(
        4,
        &GenerateParams {
            floor: Some(FloorType::Tile),
            ..Default::default()
        },
    );
    scene.units.clear();
    scene.clutter.clear();
    let start = BasePose::new(
        scene.room.size[0] / 2.0 - 0.8,
        scene.room.size[1] / 2.0,
        0.0,
    );
    let joints = Configuration {
        lift: 0.4,
        ..Default::default()
    };
    robot_at(scene, start, joints, 4)
}

fn position(robot: &mut SimRobot, joint: DriverJoint) -> f64 {
    robot
        .joint_state()
        .unwrap()
        .position_of(joint.name())
        .unwrap()
}

#[test]
fn a_one_and_a_half_metre_drive_arrives_in_pieces_each_inside_ten_seconds() {
    // One 1.5 m goal outlasts the driver's fixed 10 s at the base's speed.
    let mut robot = empty_room();
    let outcome = robot.translate_base(1.5, Duration::from_secs(60)).unwrap();
    assert_eq!(outcome, MoveOutcome::Timeout);

    let mut robot = empty_room();
    let start = robot.true_base();
    navigate(
        &mut robot,
        &BasePose::new(1.5, 0.0, 0.0),
        &NavigationSettings::default(),
    )
    .expect("three pieces of 0.5 m");
    let end = robot.true_base();
    let driven = (end.x - start.x).hypot(end.y - start.y);
    assert!((driven - 1.5).abs() < 0.03, "drove {driven} m");
    assert!(robot.violations.is_empty(), "{:?}", robot.violations);
}

/// A point (base frame) the head of `robot` must pan about a radian to look at, and the pan
/// and tilt that look at it.
fn a_look_a_radian_aside(robot: &mut SimRobot, model: &StretchModel) -> (Point3<f64>, f64, f64) {
    let pan_before = position(robot, DriverJoint::HeadPan);
    let target = Point3::new(0.6, 0.0, 1.0)
        + nalgebra::Vector3::new((pan_before + 1.0).cos(), (pan_before + 1.0).sin(), 0.0) * 1.5;
    let (pan, tilt) = model.head_angles_to_look_at(&target);
    assert!((pan - pan_before).abs() > 0.5, "{pan} vs {pan_before}");
    (target, pan, tilt)
}

#[test]
fn a_frame_after_a_head_look_is_taken_with_the_head_where_it_was_sent() {
    let model = StretchModel::builtin();
    let mut robot = empty_room();
    let (target, pan, tilt) = a_look_a_radian_aside(&mut robot, &model);

    // A bare head goal is "done" within 0.15 rad of pan, before the head arrives.
    robot
        .move_joints(
            &[
                JointGoal::to(DriverJoint::HeadPan, pan),
                JointGoal::to(DriverJoint::HeadTilt, tilt),
            ],
            Duration::from_secs(10),
        )
        .unwrap();
    let early = position(&mut robot, DriverJoint::HeadPan);
    assert!(
        (early - pan).abs() > 0.05,
        "the bare goal should end before the head arrives ({early} vs {pan})"
    );

    // The skill's look waits for the head (and all else) to stop.
    let mut robot = empty_room();
    head_at(&mut robot, &model, &target, &SettleSettings::default()).unwrap();
    let pan_now = position(&mut robot, DriverJoint::HeadPan);
    let tilt_now = position(&mut robot, DriverJoint::HeadTilt);
    assert!((pan_now - pan).abs() < 0.01, "pan {pan_now} vs {pan}");
    assert!((tilt_now - tilt).abs() < 0.01, "tilt {tilt_now} vs {tilt}");
    // At rest: a second wait ends after its first polls.
    let again = settle(&mut robot, &SettleSettings::default()).unwrap();
    assert!(again.at_rest && again.waited_s <= 0.11, "{again:?}");
}

/// A driver whose machine is busy: joint states come every `period_s` of the robot's clock
/// (stretch_driver publishes at 15-30 Hz; a loaded computer, or `ajar sim-driver` rendering in
/// a debug build, publishes less often), and every read between them returns the last one.
struct BusyDriver {
    robot: SimRobot,
    period_s: f64,
    last: Option<ajar_core::JointState>,
}

impl Robot for BusyDriver {
    fn joint_state(&mut self) -> ajar_core::Result<ajar_core::JointState> {
        let now = self.robot.clock_s().unwrap_or(0.0);
        match &self.last {
            Some(last) if now - last.stamp_s < self.period_s => Ok(last.clone()),
            _ => {
                let state = self.robot.joint_state()?;
                self.last = Some(state.clone());
                Ok(state)
            }
        }
    }
    fn camera_frame(&mut self) -> ajar_core::Result<RgbdFrame> {
        self.robot.camera_frame()
    }
    fn move_joints(
        &mut self,
        goals: &[JointGoal],
        timeout: Duration,
    ) -> ajar_core::Result<MoveOutcome> {
        self.robot.move_joints(goals, timeout)
    }
    fn translate_base(&mut self, d: f64, timeout: Duration) -> ajar_core::Result<MoveOutcome> {
        self.robot.translate_base(d, timeout)
    }
    fn rotate_base(&mut self, a: f64, timeout: Duration) -> ajar_core::Result<MoveOutcome> {
        self.robot.rotate_base(a, timeout)
    }
    fn base_odometry(&mut self) -> ajar_core::Result<BasePose> {
        self.robot.base_odometry()
    }
    fn stop(&mut self) -> ajar_core::Result<()> {
        self.robot.stop()
    }
    fn wait(&mut self, duration: Duration) -> ajar_core::Result<()> {
        self.robot.wait(duration)
    }
    fn clock_s(&mut self) -> Option<f64> {
        self.robot.clock_s()
    }
}

#[test]
fn a_look_through_a_busy_driver_waits_for_joint_states_that_show_the_head_at_rest() {
    let model = StretchModel::builtin();
    let mut robot = empty_room();
    let (target, pan, _) = a_look_a_radian_aside(&mut robot, &model);
    // Joint states every 0.3 s: two 50 ms polls often read the same one, which shows no motion
    // though the head is still turning.
    let mut busy = BusyDriver {
        robot,
        period_s: 0.3,
        last: None,
    };
    head_at(&mut busy, &model, &target, &SettleSettings::default()).unwrap();
    let pan_now = position(&mut busy.robot, DriverJoint::HeadPan);
    assert!((pan_now - pan).abs() < 0.01, "pan {pan_now} vs {pan}");
}

/// The first generated kitchen (seeds `seeds`) with a floor front of `kind` whose handle runs
/// `orientation`, the open gripper (rolled by `wrist_roll`) placed at the handle moved `off_m`
/// along the panel, where `accept` takes the robot there.
fn at_a_floor_handle(
    kind: FrontKind,
    orientation: HandleOrientation,
    wrist_roll: f64,
    off_m: f64,
    seeds: std::ops::Range<u64>,
    accept: impl Fn(&mut SimRobot) -> bool,
) -> Option<(SimRobot, Configuration)> {
    for seed in seeds {
        let scene = generate(
            seed,
            &GenerateParams {
                environment: Some(Environment::Kitchen),
                ..Default::default()
            },
        );
        let truths = front_truths(&scene, &[]);
        let Some((index, _)) = scene.fronts().enumerate().find(|(i, (u, f))| {
            f.kind == kind
                && u.elevation == 0.0
                && truths[*i].handle_orientation == Some(orientation)
        }) else {
            continue;
        };
        let truth = &truths[index];
        let model = StretchModel::builtin();
        let joints = Configuration {
            arm: 0.25,
            gripper: 0.2,
            wrist_roll,
            ..Default::default()
        };
        let side = nalgebra::Vector3::z().cross(&truth.normal_room).normalize();
        let aim = truth.handle_room + side * off_m;
        let (base, q) = reaching_pose(&model, &joints, &aim, &truth.normal_room, 0.0);
        if ajar_sim::base_fits(&scene, &base).is_err()
            || !model.joint(DriverJoint::Lift).limits.contains(q.lift)
        {
            continue;
        }
        let mut robot = robot_at(scene, base, q, seed);
        if accept(&mut robot) {
            return Some((robot, q));
        }
    }
    None
}

/// The gripper open around the handle of a floor drawer in a generated kitchen.
fn around_a_handle() -> (SimRobot, Configuration) {
    at_a_floor_handle(
        FrontKind::Drawer,
        HandleOrientation::Horizontal,
        std::f64::consts::FRAC_PI_2,
        0.0,
        3..60,
        |_| true,
    )
    .expect("no kitchen with a reachable drawer handle")
}

fn pre_grasp_at(q: Configuration, model: &StretchModel) -> PreGrasp {
    PreGrasp {
        base: BasePose::default(),
        q,
        motion: TouchMotion::Extend,
        lever_m: 0.5,
        gap_turn_rad: 0.06,
        arm_short_m: q.arm,
        arm_upper_m: model.joint(DriverJoint::Arm).limits.upper,
        free_wrist_load_pct: 0.0,
    }
}

#[test]
fn fingers_closing_on_a_handle_never_finish_their_goal_and_the_grasp_holds() {
    // A bare close: the fingers stop on the handle short of the command, the goal runs out its
    // 10 s (-4, a timeout), and the servo reads a signed (negative) load.
    let (mut robot, _) = around_a_handle();
    let t0 = robot.clock_s().unwrap();
    let outcome = close_gripper(&mut robot);
    assert_eq!(outcome, MoveOutcome::Timeout);
    assert!((robot.clock_s().unwrap() - t0 - 10.0).abs() < 0.05);
    let load = gripper_load(&mut robot);
    assert!(load <= -10.0, "squeezing reads negative: {load}");

    // The skill's grasp takes that timeout as closed and judges the hold by the load's size.
    let (mut robot, q) = around_a_handle();
    let model = robot.physics.model.clone();
    let settings = SkillSettings::default();
    let (mut detect, mut scene) = (nothing_seen, no_obstacles);
    let mut skill = Skill::new(&mut robot, &model, &mut detect, &mut scene, &settings);
    skill
        .grasp(&pre_grasp_at(q, &model))
        .expect("the handle is between the fingers");
    assert_eq!(skill.attempt().grasp_tries, 1);
    assert!(robot.physics.grasp.is_some());
}

/// A bare close of the gripper (to -0.25 rad, the skill's command), its goal's outcome.
fn close_gripper(robot: &mut SimRobot) -> MoveOutcome {
    robot
        .move_joints(
            &[JointGoal::to(DriverJoint::Gripper, -0.25)],
            Duration::from_secs(20),
        )
        .unwrap()
}

fn gripper_load(robot: &mut SimRobot) -> f64 {
    robot
        .joint_state()
        .unwrap()
        .effort_of(DriverJoint::Gripper.name())
        .unwrap()
}

#[test]
fn fingers_closed_on_nothing_squeeze_each_other_and_only_their_position_tells() {
    // In free air the fingers close until their tips meet, then squeeze each other: the goal
    // never completes and the servo reads the load it reads on a handle. Where they stopped
    // (where the model's fingertips meet, not short of it) is what says nothing is held.
    let mut robot = empty_room();
    let model = robot.physics.model.clone();
    let open = JointGoal::to(DriverJoint::Gripper, 0.2);
    robot.move_joints(&[open], Duration::from_secs(10)).unwrap();
    let free = gripper_load(&mut robot);
    assert!(
        free.abs() < 5.0,
        "open and at rest the servo reads little: {free}"
    );
    let outcome = close_gripper(&mut robot);
    assert_eq!(outcome, MoveOutcome::Timeout);
    let squeeze = gripper_load(&mut robot);
    assert!(
        squeeze <= -25.0,
        "the fingers squeeze each other: {squeeze}"
    );
    let meet = model.fingers_meet_rad().unwrap();
    let stopped = position(&mut robot, DriverJoint::Gripper);
    assert!(
        (stopped - meet).abs() < 0.01,
        "stopped at {stopped}, tips meet at {meet}"
    );
    // Two readings are not the same number: the load is measured, with noise.
    robot.wait(Duration::from_millis(100)).unwrap();
    assert_ne!(gripper_load(&mut robot), squeeze);
    // The skill's grasp is not fooled: it closes, sees the fingers closed and fails.
    let mut robot = empty_room();
    let q = robot.physics.joints;
    let settings = SkillSettings {
        grasp_tries: 1,
        ..SkillSettings::default()
    };
    let (mut detect, mut scene) = (nothing_seen, no_obstacles);
    let mut skill = Skill::new(&mut robot, &model, &mut detect, &mut scene, &settings);
    let failure = skill.grasp(&pre_grasp_at(q, &model)).unwrap_err();
    assert_eq!(failure.stage, Stage::Grasp, "{failure}");
}

#[test]
fn a_grasp_slid_off_the_end_of_its_bar_shows_in_the_fingers() {
    // Held, the fingers stop short on the bar and squeeze. The base then drives along the
    // front, sliding the hand along the bar past its end: the fingers close on to where their
    // tips meet. The load squeezes on (on each other now); the position falls to closed.
    let (mut robot, _) = around_a_handle();
    let model = robot.physics.model.clone();
    close_gripper(&mut robot);
    assert!(robot.physics.grasp.is_some());
    let meet = model.fingers_meet_rad().unwrap();
    let held_at = position(&mut robot, DriverJoint::Gripper);
    assert!(
        held_at > meet + 0.02,
        "held open by the bar: {held_at} vs {meet}"
    );
    let held_load = gripper_load(&mut robot);
    assert!(held_load <= -25.0, "{held_load}");
    let _ = robot.translate_base(0.4, Duration::from_secs(10)).unwrap();
    robot.wait(Duration::from_secs(1)).unwrap();
    assert!(robot.physics.grasp.is_none(), "the hand slid off the bar");
    let after = position(&mut robot, DriverJoint::Gripper);
    assert!((after - meet).abs() < 0.01, "closed on: {after} vs {meet}");
}

#[test]
fn an_unguarded_pull_step_stopped_by_a_panel_fails_the_pull_and_says_so() {
    // The arm 3 cm from a closed drawer's panel; the "pull" drives it 10 cm into the panel.
    let (mut robot, _) = pushing_benchmark(3).unwrap();
    robot.driver = DriverBehaviour::StretchDriver;
    let model = robot.physics.model.clone();
    let waypoint = |q: &Configuration, arm: f64| WaypointResult {
        target_base: [0.0; 3],
        reached: true,
        executable: true,
        q: WholeBodyQ {
            base_x: 0.0,
            base_y: 0.0,
            base_yaw: 0.0,
            joint_lift: q.lift,
            joint_arm: arm,
            joint_wrist_yaw: q.wrist_yaw,
            joint_wrist_pitch: q.wrist_pitch,
            joint_wrist_roll: q.wrist_roll,
        },
        position_residual_m: 0.0,
        yaw_residual_rad: 0.0,
        collision_free: true,
        clearance_m: None,
        reason: None,
        opening: 0.0,
    };
    // Touch the panel first: the pull's first increment then pushes on it.
    let upper = model.joint(DriverJoint::Arm).limits.upper;
    correct_by_touch(
        &mut robot,
        TouchMotion::Extend,
        upper,
        &CorrectionSettings::default(),
    )
    .expect("the panel is 3 cm away");
    let q = model
        .configuration_from_joint_state(&robot.joint_state().unwrap(), "joint state")
        .unwrap();
    let settings = SkillSettings::default();
    let (mut detect, mut scene) = (nothing_seen, no_obstacles);
    let mut skill = Skill::new(&mut robot, &model, &mut detect, &mut scene, &settings);
    let failure = skill
        .pull(
            &[waypoint(&q, q.arm), waypoint(&q, q.arm + 0.10)],
            &pre_grasp_at(q, &model),
        )
        .unwrap_err();
    assert_eq!(failure.stage, Stage::Pull, "{failure}");
    assert!(
        failure.reason.contains("joint_arm met a contact"),
        "{failure}"
    );
}

/// The arm touching a closed drawer's panel beside its handle, under the driver model.
fn pressed_on_a_panel() -> (SimRobot, Configuration) {
    let (mut robot, _) = pushing_benchmark(3).unwrap();
    robot.driver = DriverBehaviour::StretchDriver;
    let model = robot.physics.model.clone();
    let upper = model.joint(DriverJoint::Arm).limits.upper;
    correct_by_touch(
        &mut robot,
        TouchMotion::Extend,
        upper,
        &CorrectionSettings::default(),
    )
    .expect("the panel is 3 cm away");
    let q = model
        .configuration_from_joint_state(&robot.joint_state().unwrap(), "joint state")
        .unwrap();
    (robot, q)
}

#[test]
fn fingers_stalled_on_a_panel_read_a_load_and_the_grasp_is_not_fooled_by_it() {
    // Eased off too little to clear the touch's press, the closing fingers stall on the panel:
    // their servo reads a load as if it held a handle, with the fingers stopped short.
    let pressed = SkillSettings {
        back_off_m: 0.005,
        tug_m: 0.0,
        grasp_tries: 1,
        ..SkillSettings::default()
    };
    let (mut robot, q) = pressed_on_a_panel();
    let model = robot.physics.model.clone();
    let (mut detect, mut scene) = (nothing_seen, no_obstacles);
    let mut skill = Skill::new(&mut robot, &model, &mut detect, &mut scene, &pressed);
    skill
        .grasp(&pre_grasp_at(q, &model))
        .expect("without the tug, the stall passes for a hold");
    assert!(robot.physics.grasp.is_none(), "nothing is held");

    // With the tug the hand eases back 5 mm more after closing: the fingers come free, close
    // on, and the grasp sees they hold nothing.
    let tugging = SkillSettings {
        tug_m: SkillSettings::default().tug_m,
        ..pressed
    };
    let (mut robot, q) = pressed_on_a_panel();
    let mut skill = Skill::new(&mut robot, &model, &mut detect, &mut scene, &tugging);
    let failure = skill.grasp(&pre_grasp_at(q, &model)).unwrap_err();
    assert_eq!(failure.stage, Stage::Grasp, "{failure}");
    assert!(robot.physics.grasp.is_none());
}

/// The fingers closed on a floor door's vertical handle caught `off_m` from their middle
/// (across the fingers), under the driver model.
fn holding_a_door_handle_off_centre(off_m: f64) -> SimRobot {
    let close_on_it = |robot: &mut SimRobot| {
        robot
            .move_joints(
                &[JointGoal::to(DriverJoint::Gripper, -0.25)],
                Duration::from_secs(20),
            )
            .unwrap();
        robot.physics.grasp.is_some()
    };
    at_a_floor_handle(
        FrontKind::Door,
        HandleOrientation::Vertical,
        0.0,
        off_m,
        3..80,
        close_on_it,
    )
    .expect("no kitchen with a door handle to catch")
    .0
}

#[test]
fn a_handle_caught_off_the_fingers_middle_loads_the_wrist_and_the_compliance_relieves_it() {
    let mut robot = holding_a_door_handle_off_centre(0.03);
    let model = robot.physics.model.clone();
    let loaded = load_pct(&mut robot, DriverJoint::WristYaw).unwrap();
    let settings = ComplianceSettings::default();
    assert!(
        loaded.abs() > 3.0 * settings.wrist_yaw.deadband_pct,
        "the catch pushes the fingers sideways: {loaded}%"
    );
    let compliance = PullCompliance::calibrate(
        &mut robot,
        &model,
        0.0,
        &settings,
        Duration::from_secs(10),
        &SettleSettings::default(),
    )
    .unwrap();
    let record = &compliance.records()[0];
    assert_eq!(record.joint, "joint_wrist_yaw");
    assert!(
        record.slope.abs() >= settings.wrist_yaw.min_slope,
        "{record:?}"
    );
    let relieved = load_pct(&mut robot, DriverJoint::WristYaw).unwrap();
    assert!(
        relieved.abs() <= 2.0 * settings.wrist_yaw.deadband_pct
            && relieved.abs() < loaded.abs() / 4.0,
        "{loaded}% -> {relieved}%"
    );
    assert!(robot.physics.grasp.is_some(), "still held");

    // Off, nothing moves and the load stays.
    let mut robot = holding_a_door_handle_off_centre(0.03);
    let off = ComplianceSettings {
        enabled: false,
        ..settings
    };
    let none = PullCompliance::calibrate(
        &mut robot,
        &model,
        0.0,
        &off,
        Duration::from_secs(10),
        &SettleSettings::default(),
    )
    .unwrap();
    assert!(none.records().is_empty());
    let still = load_pct(&mut robot, DriverJoint::WristYaw).unwrap();
    assert!((still - loaded).abs() < 1.0, "{loaded}% vs {still}%");
}

#[test]
fn a_turn_inside_the_arrival_tolerance_is_let_run_before_the_next_base_goal() {
    // A pull increment's turn of a fifth of a degree, then its drive: the driver calls the turn
    // done at once (6 degrees), and a new base goal replaces what is left of it.
    let settings = SettleSettings::default();
    let turn = 0.4 * settings.base_arrived_rad;
    let timeout = Duration::from_secs(10);
    let mut robot = empty_room();
    let start = robot.base_odometry().unwrap();
    rotate_base_arrived(&mut robot, turn, timeout, &settings).unwrap();
    translate_base_arrived(&mut robot, 0.01, timeout, &settings).unwrap();
    settle(&mut robot, &settings).unwrap();
    let turned = robot.base_odometry().unwrap().yaw - start.yaw;
    assert!((turned - turn).abs() < 0.1 * turn, "{turned} of {turn} rad");
}
