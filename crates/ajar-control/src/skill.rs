//! One attempt at opening a front: perceive, plan, navigate, look again, pre-grasp, touch, grasp,
//! pull. Written against [`Robot`], with perception's 2-D detections and the planning scene coming
//! from the caller (the simulator's ground truth today, the learned detector and a map later).

use std::time::Duration;

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use ajar_core::{Articulation, BasePose, Primitive, Result, RgbdFrame};
use ajar_perception::{Detection, Lifted};
use ajar_planning::{plan, Plan, PlanSettings};
use ajar_robot::{Configuration, DriverJoint, JointGoal, MoveOutcome, Robot, StretchModel};

use crate::contact::{correct_by_touch, CorrectionSettings, TouchMotion};
use crate::inject::InjectedError;
use crate::look::{head_at, perceive, Sighting};
use crate::navigate::{navigate, NavigationSettings};
use crate::timing::{Step, StepTime, Stopwatch};

/// Where an attempt failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// No usable detection or lifting failed.
    Perception,
    /// No plan reaching 7 of 10 waypoints.
    Planning,
    /// The base could not get there.
    Navigation,
    /// Touch found nothing.
    Contact,
    /// The gripper closed on nothing.
    Grasp,
    /// The handle was lost or the front stopped following.
    Pull,
    /// The robot refused or failed a command (a driver error; in the simulator, a command
    /// outside the joint, velocity or effort limits).
    Robot,
}

/// Knobs of the skill.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkillSettings {
    /// Navigation bounds.
    pub navigation: NavigationSettings,
    /// Touch bounds.
    pub correction: CorrectionSettings,
    /// Correct by touch (off for the ablation).
    pub contact_correction: bool,
    /// How far short of the planned grasp the arm stops before touching (m).
    pub approach_gap_m: f64,
    /// How far the hand eases back off the front after touching it, before closing (m).
    pub back_off_m: f64,
    /// Closes tried before the grasp fails.
    pub grasp_tries: usize,
    /// Gripper angle when open / closed (rad).
    pub gripper_open: f64,
    /// Gripper angle commanded to close.
    pub gripper_closed: f64,
    /// Gripper load that means a handle is held (percent).
    pub holding_load_pct: f64,
    /// Timeout of a joint motion (s).
    pub motion_timeout_s: f64,
    /// Looks (and replans) at most this often before the pre-grasp; 0 trusts odometry and the
    /// first sighting, as the authors did.
    pub max_looks: usize,
    /// Drive to the first waypoint and look again when it lies farther than this (m) ...
    pub look_again_beyond_m: f64,
    /// ... or turned more than this (rad).
    pub look_again_beyond_rad: f64,
    /// How far the hand moves per increment of the pull (m).
    pub pull_increment_m: f64,
    /// Planning (solver, arm-only ablation); navigation is fixed by the skill where it replans.
    pub planning: PlanSettings,
    /// Added to every sighting of the target (zero but in studies of error tolerance).
    pub injected: InjectedError,
}

impl Default for SkillSettings {
    fn default() -> Self {
        Self {
            navigation: NavigationSettings::default(),
            correction: CorrectionSettings::default(),
            contact_correction: true,
            approach_gap_m: 0.03,
            back_off_m: 0.01,
            grasp_tries: 3,
            gripper_open: 0.3,
            gripper_closed: -0.25,
            holding_load_pct: 10.0,
            motion_timeout_s: 20.0,
            pull_increment_m: 0.01,
            max_looks: 3,
            look_again_beyond_m: 0.05,
            look_again_beyond_rad: 0.1,
            planning: PlanSettings::default(),
            injected: InjectedError::default(),
        }
    }
}

/// What happened.
#[derive(Debug, Clone, Serialize)]
pub struct Attempt {
    /// Waypoints executed (of the plan's).
    pub waypoints_executed: usize,
    /// Where it failed, if it did.
    pub stage: Option<Stage>,
    /// Why.
    pub reason: Option<String>,
    /// The id of the detection chosen as the target (the one nearest the image centre), when
    /// the detector names its detections.
    pub target_detection: Option<String>,
    /// What the first look lifted (camera frame of the first frame), for overlays.
    #[serde(skip)]
    pub first_detections: Vec<Lifted>,
    /// Which of those was taken as the target.
    #[serde(skip)]
    pub first_target: Option<usize>,
    /// The target as first perceived (start base frame).
    #[serde(skip)]
    pub articulation: Option<Articulation>,
    /// The target as last seen before the pre-grasp, which the pull was planned from (base
    /// frame where the robot then stood).
    #[serde(skip)]
    pub planned_from: Option<Articulation>,
    /// The plan executed (frame where the robot stood after navigating).
    pub plan: Option<Plan>,
    /// Camera frames: before navigation, after navigation, pre-grasp, mid-pull, after the pull.
    #[serde(skip)]
    pub frames: Vec<(String, RgbdFrame)>,
    /// How touch closed the last gap (chosen from where the gripper points at pre-grasp).
    pub touch_motion: Option<TouchMotion>,
    /// Contact correction found contact after this much extension (m).
    pub contact_extension_m: Option<f64>,
    /// ... and this much base turn (rad).
    pub contact_turn_rad: Option<f64>,
    /// Looks before the pre-grasp (1 = once after navigating, 0 = none).
    pub looks: usize,
    /// Closes of the gripper it took to hold the handle.
    pub grasp_tries: usize,
    /// How far the target had moved when seen again after navigating (m).
    pub look_again_shift_m: Option<f64>,
    /// Time spent in each step reached, in order.
    pub timings: Vec<StepTime>,
}

impl Attempt {
    fn fail(&mut self, stage: Stage, reason: impl Into<String>) -> Result<()> {
        self.stage = Some(stage);
        self.reason = Some(reason.into());
        Ok(())
    }
}

/// The base motion between two whole-body poses (both in one frame), as a navigation target in
/// the first one's base frame.
fn relative(from: &BasePose, to: &BasePose) -> BasePose {
    let p = from.world_from_base().inverse() * Point3::new(to.x, to.y, 0.0);
    BasePose::new(p.x, p.y, to.yaw - from.yaw)
}

fn holding<R: Robot>(robot: &mut R, settings: &SkillSettings) -> Result<bool> {
    let state = robot.joint_state()?;
    Ok(state.effort_of(DriverJoint::Gripper.name()).unwrap_or(0.0) >= settings.holding_load_pct)
}

/// Joint values a fraction `t` of the way from `a` to `b` (arm, lift and wrist).
fn lerp(a: &Configuration, b: &Configuration, t: f64) -> Configuration {
    let mix = |x: f64, y: f64| x + (y - x) * t;
    Configuration {
        lift: mix(a.lift, b.lift),
        arm: mix(a.arm, b.arm),
        wrist_yaw: mix(a.wrist_yaw, b.wrist_yaw),
        wrist_pitch: mix(a.wrist_pitch, b.wrist_pitch),
        wrist_roll: mix(a.wrist_roll, b.wrist_roll),
        ..*b
    }
}

/// Increments that move the hand about `size_m` each between two waypoints (1 to 12): base
/// turns count at the arm's reach (~0.6 m), wrist turns at the gripper's (~0.25 m).
fn increments(step: &BasePose, a: &Configuration, b: &Configuration, size_m: f64) -> usize {
    let travel = [
        step.x.hypot(step.y),
        step.yaw.abs() * 0.6,
        (b.lift - a.lift).abs(),
        (b.arm - a.arm).abs(),
        (b.wrist_yaw - a.wrist_yaw).abs() * 0.25,
        (b.wrist_pitch - a.wrist_pitch).abs() * 0.25,
    ]
    .into_iter()
    .fold(0.0, f64::max);
    ((travel / size_m.max(1e-3)).ceil() as usize).clamp(1, 12)
}

fn arm_goals(q: &Configuration) -> Vec<JointGoal> {
    vec![
        JointGoal::to(DriverJoint::Lift, q.lift),
        JointGoal::to(DriverJoint::WristYaw, q.wrist_yaw),
        JointGoal::to(DriverJoint::WristPitch, q.wrist_pitch),
        JointGoal::to(DriverJoint::WristRoll, q.wrist_roll),
    ]
}

/// The planning scene in the frame where the robot stood after navigating, given that it now
/// stands at `current` in that frame.
fn scene_in<R: Robot>(
    robot: &mut R,
    scene: &mut dyn FnMut(&mut R) -> Result<Vec<Primitive>>,
    current: &BasePose,
) -> Result<Vec<Primitive>> {
    let frame_from_base = current.world_from_base();
    Ok(scene(robot)?
        .into_iter()
        .map(|p| Primitive {
            frame_from_shape: frame_from_base * p.frame_from_shape,
            ..p
        })
        .collect())
}

/// One attempt. `detect` returns the 2-D detections in a camera frame just taken (raw pixels); `scene` the
/// planning scene in the robot's current base frame. A failing stage ends the attempt with its
/// stage and reason; so does an error from the robot (stage `robot`), keeping what was done.
pub fn open_front<R: Robot>(
    robot: &mut R,
    model: &StretchModel,
    detect: &mut dyn FnMut(&mut R, &RgbdFrame) -> Result<Vec<Detection>>,
    scene: &mut dyn FnMut(&mut R) -> Result<Vec<Primitive>>,
    settings: &SkillSettings,
) -> Attempt {
    let mut attempt = Attempt {
        waypoints_executed: 0,
        stage: None,
        reason: None,
        target_detection: None,
        first_detections: Vec::new(),
        first_target: None,
        articulation: None,
        planned_from: None,
        plan: None,
        frames: Vec::new(),
        touch_motion: None,
        contact_extension_m: None,
        contact_turn_rad: None,
        look_again_shift_m: None,
        looks: 0,
        grasp_tries: 0,
        timings: Vec::new(),
    };
    let mut watch = Stopwatch::start(robot, Step::Perceive);
    let result = run_stages(
        robot,
        model,
        detect,
        scene,
        settings,
        &mut attempt,
        &mut watch,
    );
    watch.finish(robot, &mut attempt.timings);
    if let Err(e) = result {
        attempt.stage = Some(Stage::Robot);
        attempt.reason = Some(e.to_string());
        // Leave the robot still; a second error here has nothing left to report to.
        let _ = robot.stop();
    }
    attempt
}

fn run_stages<R: Robot>(
    robot: &mut R,
    model: &StretchModel,
    detect: &mut dyn FnMut(&mut R, &RgbdFrame) -> Result<Vec<Detection>>,
    scene: &mut dyn FnMut(&mut R) -> Result<Vec<Primitive>>,
    settings: &SkillSettings,
    attempt: &mut Attempt,
    watch: &mut Stopwatch,
) -> Result<()> {
    let timeout = Duration::from_secs_f64(settings.motion_timeout_s);
    // 1. Perceive from where the robot stands.
    let Sighting {
        target: articulation,
        frame,
        id,
        lifted,
        chosen,
    } = match perceive(robot, model, detect, None, &settings.injected) {
        Ok(x) => x,
        Err(e) => return attempt.fail(Stage::Perception, e.to_string()),
    };
    attempt.frames.push(("before navigation".into(), frame));
    attempt.target_detection = id;
    attempt.first_detections = lifted;
    attempt.first_target = Some(chosen);
    attempt.articulation = Some(articulation.clone());
    // 2. Plan, to know where to stand.
    watch.next(robot, Step::Plan, &mut attempt.timings);
    let first = match plan(model, &articulation, &scene(robot)?, &settings.planning) {
        Ok(p) if p.success() => p,
        Ok(p) => {
            let why = format!(
                "only the first {} of {} waypoints reachable (first failure: {})",
                p.executable_count,
                p.waypoints.len(),
                p.waypoints
                    .iter()
                    .find_map(|w| w.reason.clone())
                    .unwrap_or_default()
            );
            // Kept for the report: where it tried to stand and what fell short.
            attempt.plan = Some(p);
            return attempt.fail(Stage::Planning, why);
        }
        Err(e) => return attempt.fail(Stage::Planning, e.to_string()),
    };
    // 3. Drive there, arm in.
    watch.next(robot, Step::Navigate, &mut attempt.timings);
    robot.move_joints(
        &[
            JointGoal::to(DriverJoint::Arm, 0.0),
            JointGoal::to(DriverJoint::Gripper, settings.gripper_open),
        ],
        timeout,
    )?;
    let nav = first.navigation_target;
    if let Err(e) = navigate(robot, &nav, &settings.navigation) {
        return attempt.fail(Stage::Navigation, e.to_string());
    }
    // 4. Look again where the handle should be and replan from where the robot stands. When
    //    that plan still drives the base far to its first waypoint (odometry drifts most over
    //    long drives), drive there and look once more.
    watch.next(robot, Step::LookAgain, &mut attempt.timings);
    let mut expected = articulation.transformed(&nav.world_from_base().inverse(), "base_link");
    let mut looks = 0;
    let (seen, plan_here) = loop {
        looks += 1;
        head_at(robot, model, &expected.handle_position)?;
        let seen = if settings.max_looks == 0 {
            // The authors' way: trust odometry and the first sighting.
            attempt
                .frames
                .push(("after navigation".into(), robot.camera_frame()?));
            expected.clone()
        } else {
            let (seen, frame) =
                match perceive(robot, model, detect, Some(&expected), &settings.injected) {
                    Ok(x) => (x.target, x.frame),
                    Err(e) => {
                        return attempt.fail(Stage::Perception, format!("after navigating: {e}"))
                    }
                };
            if looks == 1 {
                attempt.frames.push(("after navigation".into(), frame));
                attempt.look_again_shift_m =
                    Some((seen.handle_position - expected.handle_position).norm());
            }
            seen
        };
        let here = PlanSettings {
            fixed_navigation: Some(BasePose::default()),
            ..settings.planning
        };
        let mut plan_here = match plan(model, &seen, &scene(robot)?, &here) {
            Ok(p) => p,
            Err(e) => return attempt.fail(Stage::Planning, format!("after navigating: {e}")),
        };
        if !plan_here.success() {
            // Where we ended up does not work (carpet, a moved target): search for a pose.
            plan_here = match plan(model, &seen, &scene(robot)?, &settings.planning) {
                Ok(p) => p,
                Err(e) => return attempt.fail(Stage::Planning, format!("after navigating: {e}")),
            };
            if !plan_here.success() {
                let why = format!(
                    "after navigating only the first {} waypoints reachable (first failure: {})",
                    plan_here.executable_count,
                    plan_here
                        .waypoints
                        .iter()
                        .find_map(|w| w.reason.clone())
                        .unwrap_or_default()
                );
                attempt.plan = Some(plan_here);
                return attempt.fail(Stage::Planning, why);
            }
        }
        let first = plan_here.waypoints[0].q.base();
        let far = first.x.hypot(first.y) > settings.look_again_beyond_m
            || first.yaw.abs() > settings.look_again_beyond_rad;
        if !far || looks >= settings.max_looks {
            attempt.looks = looks.min(settings.max_looks);
            break (seen, plan_here);
        }
        if let Err(e) = navigate(robot, &first, &settings.navigation) {
            return attempt.fail(Stage::Navigation, format!("to the pre-grasp pose: {e}"));
        }
        expected = seen.transformed(&first.world_from_base().inverse(), "base_link");
    };
    let waypoints = plan_here.waypoints.clone();
    attempt.plan = Some(plan_here);
    attempt.planned_from = Some(seen.clone());
    // 5. Pre-grasp: base to the first waypoint's pose, wrist set, arm a little short.
    watch.next(robot, Step::PreGrasp, &mut attempt.timings);
    let mut current = BasePose::default();
    let w0 = &waypoints[0];
    if let Err(e) = navigate(
        robot,
        &relative(&current, &w0.q.base()),
        &settings.navigation,
    ) {
        return attempt.fail(Stage::Navigation, format!("to the pre-grasp pose: {e}"));
    }
    current = w0.q.base();
    let q0 = w0.q.configuration();
    robot.move_joints(&arm_goals(&q0), timeout)?;
    let arm_upper = model.joint(DriverJoint::Arm).limits.upper;
    // Stop short of the handle along the approach: by the arm when it points at the front, by a
    // small base turn when it runs along it.
    let motion = TouchMotion::for_approach(model, &q0);
    attempt.touch_motion = Some(motion);
    let lever = model
        .grasp_center(&q0)
        .translation
        .vector
        .xy()
        .norm()
        .max(0.1);
    let gap_turn = settings.approach_gap_m / lever;
    let short = match motion {
        TouchMotion::Extend => (q0.arm - settings.approach_gap_m).max(0.0),
        TouchMotion::Turn { sense } => {
            robot.rotate_base(-sense * gap_turn, timeout)?;
            q0.arm
        }
    };
    robot.move_joints(
        &[JointGoal::to(DriverJoint::Arm, short).guarded(settings.correction.contact_effort_pct)],
        timeout,
    )?;
    attempt
        .frames
        .push(("pre-grasp".into(), robot.camera_frame()?));
    // 6. The last centimetres by touch (or straight to the plan for the ablation).
    watch.next(robot, Step::Touch, &mut attempt.timings);
    if settings.contact_correction {
        match correct_by_touch(robot, motion, arm_upper, &settings.correction) {
            Ok(report) => {
                attempt.contact_extension_m = Some(report.extended_m);
                attempt.contact_turn_rad = Some(report.turned_rad);
            }
            Err(e) => return attempt.fail(Stage::Contact, e.to_string()),
        }
    } else {
        match motion {
            TouchMotion::Extend => {
                robot.move_joints(&[JointGoal::to(DriverJoint::Arm, q0.arm)], timeout)?
            }
            TouchMotion::Turn { sense } => robot.rotate_base(sense * gap_turn, timeout)?,
        };
    }
    // 7. Grasp: ease off the panel (fingers pressed on it stall as they close), close, and if
    //    the fingers met nothing, open, ease off a little more and try again (bounded).
    watch.next(robot, Step::Grasp, &mut attempt.timings);
    let mut held = false;
    for try_ in 1..=settings.grasp_tries {
        if settings.contact_correction || try_ > 1 {
            let back = settings.back_off_m;
            match motion {
                TouchMotion::Extend => {
                    let here = robot
                        .joint_state()?
                        .position_of(DriverJoint::Arm.name())
                        .unwrap_or(short);
                    robot.move_joints(
                        &[JointGoal::to(DriverJoint::Arm, (here - back).max(0.0))],
                        timeout,
                    )?
                }
                TouchMotion::Turn { sense } => robot.rotate_base(-sense * back / lever, timeout)?,
            };
        }
        robot.move_joints(
            &[JointGoal::to(DriverJoint::Gripper, settings.gripper_closed)],
            timeout,
        )?;
        if holding(robot, settings)? {
            held = true;
            attempt.grasp_tries = try_;
            break;
        }
        robot.move_joints(
            &[JointGoal::to(DriverJoint::Gripper, settings.gripper_open)],
            timeout,
        )?;
    }
    if !held {
        attempt.grasp_tries = settings.grasp_tries;
        return attempt.fail(
            Stage::Grasp,
            format!(
                "the gripper closed on nothing ({} tries)",
                settings.grasp_tries
            ),
        );
    }
    attempt.waypoints_executed = 1;
    // 8. Replan from where the hand actually holds the handle (touch moved it by centimetres):
    //    the handle is where the grasp centre is now, and the hinge moves with it.
    watch.next(robot, Step::Pull, &mut attempt.timings);
    let state = robot.joint_state()?;
    let q_now = model.configuration_from_joint_state(&state, "joint state")?;
    let held =
        current.world_from_base() * Point3::from(model.grasp_center(&q_now).translation.vector);
    let shift = held - seen.handle_position;
    let mut measured = seen.clone();
    measured.handle_position = held;
    if let Some(axis) = measured.hinge_axis.as_mut() {
        axis.point += shift;
    }
    let from_here = PlanSettings {
        fixed_navigation: Some(current),
        ..settings.planning
    };
    // A replan that fails or reaches fewer waypoints keeps the plan from before the touch.
    let before = attempt.plan.as_ref().map_or(0, |p| p.executable_count);
    let waypoints = match plan(
        model,
        &measured,
        &scene_in(robot, scene, &current)?,
        &from_here,
    ) {
        Ok(replanned) if replanned.executable_count >= before => {
            let w = replanned.waypoints.clone();
            attempt.plan = Some(replanned);
            w
        }
        _ => waypoints,
    };
    // 9. Pull through the remaining waypoints. Between two waypoints the base (turn, drive
    //    straight) and the joints move together in small increments, so the hand stays near the
    //    planned path instead of swinging out while one joint moves after the other.
    let state = robot.joint_state()?;
    let mut q_from = model.configuration_from_joint_state(&state, "joint state")?;
    for (k, w) in waypoints.iter().enumerate().skip(1) {
        if !w.reached {
            return attempt.fail(
                Stage::Pull,
                format!("waypoint {k} was not reachable in the plan"),
            );
        }
        let step = relative(&current, &w.q.base());
        let mut q_to = w.q.configuration();
        q_to.arm = q_to.arm.clamp(0.0, arm_upper);
        q_to.gripper = q_from.gripper;
        // The planner's base steps turn, then drive along the new heading; a step that is not
        // one (the authors' solver pins x, y) needs the full rotate-drive-rotate.
        let (sin, cos) = step.yaw.sin_cos();
        let drive_m = step.x * cos + step.y * sin;
        let straight = (step.y * cos - step.x * sin).abs() <= 0.01;
        if !straight {
            if let Err(e) = navigate(robot, &step, &settings.navigation) {
                return attempt.fail(Stage::Pull, format!("base motion to waypoint {k}: {e}"));
            }
        }
        let n = increments(&step, &q_from, &q_to, settings.pull_increment_m);
        let mut outcome = MoveOutcome::Reached;
        for i in 1..=n {
            if straight {
                let drive = [
                    (step.yaw.abs() > 1e-5)
                        .then(|| robot.rotate_base(step.yaw / n as f64, timeout)),
                    (drive_m.abs() > 1e-4)
                        .then(|| robot.translate_base(drive_m / n as f64, timeout)),
                ];
                for moved in drive.into_iter().flatten() {
                    match moved? {
                        MoveOutcome::Reached => {}
                        other => {
                            return attempt.fail(
                                Stage::Pull,
                                format!("base motion to waypoint {k}: the base stopped: {other:?}"),
                            )
                        }
                    }
                }
            }
            let q = lerp(&q_from, &q_to, i as f64 / n as f64);
            let mut goals = arm_goals(&q);
            goals.push(JointGoal::to(DriverJoint::Arm, q.arm));
            outcome = robot.move_joints(&goals, timeout)?;
            if !holding(robot, settings)? {
                return attempt.fail(
                    Stage::Pull,
                    format!("the handle slipped out at waypoint {k}"),
                );
            }
            if outcome == MoveOutcome::Timeout {
                break;
            }
        }
        current = w.q.base();
        q_from = q_to;
        if outcome == MoveOutcome::Timeout {
            return attempt.fail(
                Stage::Pull,
                format!("the front stopped following at waypoint {k}"),
            );
        }
        attempt.waypoints_executed = k + 1;
        if k == waypoints.len() / 2 {
            attempt
                .frames
                .push(("during the pull".into(), robot.camera_frame()?));
        }
    }
    attempt
        .frames
        .push(("after the pull".into(), robot.camera_frame()?));
    Ok(())
}
