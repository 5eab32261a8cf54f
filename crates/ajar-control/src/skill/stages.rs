//! The stages of one attempt, in the order [`Skill::run`] runs them. Each takes what the stages
//! before it produced, records what a report needs on the attempt, and starts its own step on
//! the attempt's clock.
//!
//! Frames: the first look's target is in the base frame where the robot started; the stance is
//! in that frame too. From the look again on, everything is in the base frame where the robot
//! stood after navigating ("here"): the plan, the seen target, and the pre-grasp base pose.

use std::time::Duration;

use nalgebra::{Point3, UnitQuaternion, Vector3};

use ajar_core::{Articulation, BasePose, Error, Primitive, RgbdFrame};
use ajar_perception::Lifted;
use ajar_planning::{plan, Plan, PlanSettings, WaypointResult};
use ajar_robot::{Configuration, DriverJoint, JointGoal, MoveOutcome, Robot};

use super::motion::{arm_goals, holding, increments, lerp, relative};
use super::MapRecord;
use super::{Skill, Stage, StageFailure};
use crate::comply::{load_pct, PullCompliance};
use crate::contact::{correct_by_touch, TouchMotion};
use crate::look::{head_at, perceive, Sighting};
use crate::navigate::navigate;
use crate::settle::{move_joints_arrived, rotate_base_arrived, settle, translate_base_arrived};
use crate::timing::Step;

type StageResult<T> = std::result::Result<T, StageFailure>;

fn fail<T>(stage: Stage, reason: impl Into<String>) -> StageResult<T> {
    Err(StageFailure::new(stage, reason))
}

/// A failure of `stage` for `reason`, the error `e` had; the robot's when the robot or its
/// driver failed (a lost driver mid-drive is not a navigation failure).
fn fail_by<T>(e: &Error, stage: Stage, reason: impl Into<String>) -> StageResult<T> {
    fail(if e.is_robot() { Stage::Robot } else { stage }, reason)
}

/// The first reason a waypoint of `plan` was not reached (empty when none says).
fn first_failure(plan: &Plan) -> String {
    plan.waypoints
        .iter()
        .find_map(|w| w.reason.clone())
        .unwrap_or_default()
}

/// Why a plan falls short: how many waypoints a robot could execute and the first failure.
fn short_plan(plan: &Plan) -> String {
    format!(
        "only the first {} of {} waypoints reachable (first failure: {})",
        plan.executable_count,
        plan.waypoints.len(),
        first_failure(plan)
    )
}

/// What looking again produced: the target as seen from where the robot stands after
/// navigating, and the plan's waypoints from there (both in that base frame).
#[derive(Debug, Clone)]
pub struct Approach {
    /// The target as last seen.
    pub seen: Articulation,
    /// The plan's waypoints (at least the 7 of a successful plan).
    pub waypoints: Vec<WaypointResult>,
}

/// Where the pre-grasp left the robot, and how touch is to close the last gap.
#[derive(Debug, Clone, Copy)]
pub struct PreGrasp {
    /// The base pose of the first waypoint (frame where the robot stood after navigating).
    pub base: BasePose,
    /// The first waypoint's joint values.
    pub q: Configuration,
    /// How touch closes the gap: by the arm, or by a small base turn.
    pub motion: TouchMotion,
    /// Distance from the base's centre to the grasp centre (m, at least 0.1): the lever of a
    /// base turn.
    pub lever_m: f64,
    /// The base turn that stands for the approach gap (rad).
    pub gap_turn_rad: f64,
    /// Where the arm was stopped short of the handle (m).
    pub arm_short_m: f64,
    /// The arm's upper limit (m).
    pub arm_upper_m: f64,
    /// The wrist yaw's load here, in free air before touching (percent): what the pull's
    /// compliance aims back at.
    pub free_wrist_load_pct: f64,
}

impl<R: Robot> Skill<'_, R> {
    fn timeout(&self) -> Duration {
        Duration::from_secs_f64(self.settings.motion_timeout_s)
    }

    /// Moves joints and lets the robot come to rest: the driver may report the goal done while
    /// the joints are still a tolerance away and moving.
    fn move_settled(&mut self, goals: &[JointGoal]) -> StageResult<MoveOutcome> {
        let outcome = self.robot.move_joints(goals, self.timeout())?;
        settle(self.robot, &self.settings.settle)?;
        Ok(outcome)
    }

    /// Moves joints and waits only until they are there (no wait when they already are): for
    /// the pull's increments, where a sprung front tugs on the grip while the hand stands still.
    fn move_arrived(&mut self, goals: &[JointGoal]) -> StageResult<MoveOutcome> {
        let timeout = self.timeout();
        Ok(move_joints_arrived(
            self.robot,
            goals,
            timeout,
            &self.settings.settle,
        )?)
    }

    /// A frame from the camera once the robot is at rest.
    fn settled_frame(&mut self) -> StageResult<RgbdFrame> {
        settle(self.robot, &self.settings.settle)?;
        Ok(self.robot.camera_frame()?)
    }

    fn start_step(&mut self, step: Step) {
        self.watch.next(self.robot, step, &mut self.attempt.timings);
    }

    /// Takes a look's depth into the attempt's map (when it keeps one), with `target` the front
    /// chosen in it.
    fn add_look(&mut self, frame: &RgbdFrame, target: Option<&Lifted>) -> StageResult<()> {
        if let Some(mapping) = self.mapping.as_mut() {
            mapping.add_look(self.robot, self.model, frame, target)?;
        }
        Ok(())
    }

    /// The planning scene in the robot's current base frame: the caller's, and the attempt's
    /// own map with the target front moved by `target_shift` (odometry frame).
    fn planning_scene(&mut self, target_shift: Vector3<f64>) -> StageResult<Vec<Primitive>> {
        let mut scene = (self.scene)(self.robot)?;
        if let Some(mapping) = self.mapping.as_ref() {
            let mapped = mapping.primitives(self.robot, target_shift)?;
            let (looks, voxels) = mapping.size();
            self.attempt.map = Some(MapRecord {
                looks,
                voxels,
                boxes: mapped.len(),
            });
            scene.extend(mapped);
        }
        Ok(scene)
    }

    /// Keeps `plan` and the `scene` it was planned against as the attempt's.
    fn keep_plan(&mut self, plan: Plan, scene: Vec<Primitive>) {
        self.attempt.plan = Some(plan);
        self.attempt.planned_against = scene;
    }

    /// Stage 1: perceive from where the robot stands; the target in the start base frame.
    pub fn perceive(&mut self) -> StageResult<Articulation> {
        let Sighting {
            target,
            frame,
            id,
            lifted,
            chosen,
        } = match perceive(
            self.robot,
            self.model,
            self.detect,
            None,
            &self.settings.injected,
        ) {
            Ok(x) => x,
            Err(e) => return fail_by(&e, Stage::Perception, e.to_string()),
        };
        self.add_look(&frame, lifted.get(chosen))?;
        self.attempt
            .frames
            .push(("before navigation".into(), frame));
        self.attempt.target_detection = id;
        self.attempt.first_detections = lifted;
        self.attempt.first_target = Some(chosen);
        self.attempt.articulation = Some(target.clone());
        Ok(target)
    }

    /// Stage 2: plan, to know where to stand; the stance in the start base frame.
    pub fn choose_stance(&mut self, target: &Articulation) -> StageResult<BasePose> {
        self.start_step(Step::Plan);
        let scene = self.planning_scene(Vector3::zeros())?;
        match plan(self.model, target, &scene, &self.settings.planning) {
            Ok(p) if p.success() => Ok(p.navigation_target),
            Ok(p) => {
                let why = short_plan(&p);
                // Kept for the report: where it tried to stand and what fell short.
                self.keep_plan(p, scene);
                fail(Stage::Planning, why)
            }
            Err(e) => fail(Stage::Planning, e.to_string()),
        }
    }

    /// Stage 3: drive to the stance, arm in and gripper open.
    pub fn navigate(&mut self, stance: &BasePose) -> StageResult<()> {
        self.start_step(Step::Navigate);
        self.move_settled(&[
            JointGoal::to(DriverJoint::Arm, 0.0),
            JointGoal::to(DriverJoint::Gripper, self.settings.gripper_open),
        ])?;
        if let Err(e) = navigate(self.robot, stance, &self.settings.navigation) {
            return fail_by(&e, Stage::Navigation, e.to_string());
        }
        Ok(())
    }

    /// Stage 4: look again where the handle should be (the first sighting carried to the
    /// stance) and replan from where the robot stands. When that plan still drives the base far
    /// to its first waypoint (odometry drifts most over long drives), drive there and look once
    /// more, at most `max_looks` times.
    pub fn look_again(
        &mut self,
        target: &Articulation,
        stance: &BasePose,
    ) -> StageResult<Approach> {
        self.start_step(Step::LookAgain);
        let settings = self.settings;
        let mut expected = target.transformed(&stance.world_from_base().inverse(), "base_link");
        let mut looks = 0;
        let (seen, plan_here, scene) = loop {
            looks += 1;
            head_at(
                self.robot,
                self.model,
                &expected.handle_position,
                &settings.settle,
            )?;
            let seen = if settings.max_looks == 0 {
                // The authors' way: trust odometry and the first sighting.
                let frame = self.robot.camera_frame()?;
                self.add_look(&frame, None)?;
                self.attempt.frames.push(("after navigation".into(), frame));
                expected.clone()
            } else {
                self.sight_expected(&expected, looks == 1)?
            };
            let (plan_here, scene) = self.plan_from_here(&seen)?;
            let first = plan_here.waypoints[0].q.base();
            let far = first.x.hypot(first.y) > settings.look_again_beyond_m
                || first.yaw.abs() > settings.look_again_beyond_rad;
            if !far || looks >= settings.max_looks {
                self.attempt.looks = looks.min(settings.max_looks);
                break (seen, plan_here, scene);
            }
            if let Err(e) = navigate(self.robot, &first, &settings.navigation) {
                return fail_by(&e, Stage::Navigation, format!("to the pre-grasp pose: {e}"));
            }
            expected = seen.transformed(&first.world_from_base().inverse(), "base_link");
            // Heights do not drift: the next look is matched against the first sighting's
            // handle height, so one look that settled on the front above or below is not
            // followed by the next.
            expected.handle_position.z = target.handle_position.z;
        };
        let waypoints = plan_here.waypoints.clone();
        self.keep_plan(plan_here, scene);
        self.attempt.planned_from = Some(seen.clone());
        Ok(Approach { seen, waypoints })
    }

    /// One look of stage 4: the target most like `expected`; the first look's frame and shift
    /// are recorded.
    fn sight_expected(
        &mut self,
        expected: &Articulation,
        first_look: bool,
    ) -> StageResult<Articulation> {
        let (seen, frame) = match perceive(
            self.robot,
            self.model,
            self.detect,
            Some(expected),
            &self.settings.injected,
        ) {
            Ok(x) => {
                self.add_look(&x.frame, x.lifted.get(x.chosen))?;
                (x.target, x.frame)
            }
            Err(e) => return fail_by(&e, Stage::Perception, format!("after navigating: {e}")),
        };
        if first_look {
            self.attempt.frames.push(("after navigation".into(), frame));
            self.attempt.look_again_shift_m =
                Some((seen.handle_position - expected.handle_position).norm());
        }
        Ok(seen)
    }

    /// The plan of stage 4: from where the robot stands, or, where that does not work (carpet,
    /// a moved target), from a base pose searched anew.
    fn plan_from_here(&mut self, seen: &Articulation) -> StageResult<(Plan, Vec<Primitive>)> {
        let here = PlanSettings {
            fixed_navigation: Some(BasePose::default()),
            ..self.settings.planning
        };
        let scene = self.planning_scene(Vector3::zeros())?;
        let planned = plan(self.model, seen, &scene, &here).and_then(|p| {
            if p.success() {
                Ok(p)
            } else {
                plan(self.model, seen, &scene, &self.settings.planning)
            }
        });
        let plan_here = match planned {
            Ok(p) => p,
            Err(e) => return fail(Stage::Planning, format!("after navigating: {e}")),
        };
        if plan_here.success() {
            return Ok((plan_here, scene));
        }
        let why = format!(
            "after navigating only the first {} waypoints reachable (first failure: {})",
            plan_here.executable_count,
            first_failure(&plan_here)
        );
        self.keep_plan(plan_here, scene);
        fail(Stage::Planning, why)
    }

    /// Stage 5: base to the first waypoint's pose, wrist set, arm a little short of the handle:
    /// by the arm when it points at the front, by a small base turn when it runs along it.
    pub fn pre_grasp(&mut self, waypoints: &[WaypointResult]) -> StageResult<PreGrasp> {
        self.start_step(Step::PreGrasp);
        let (settings, model, timeout) = (self.settings, self.model, self.timeout());
        let Some(w0) = waypoints.first() else {
            return fail(Stage::Planning, "the plan has no waypoints");
        };
        let start = BasePose::default();
        if let Err(e) = navigate(
            self.robot,
            &relative(&start, &w0.q.base()),
            &settings.navigation,
        ) {
            return fail_by(&e, Stage::Navigation, format!("to the pre-grasp pose: {e}"));
        }
        let q0 = w0.q.configuration();
        self.move_settled(&arm_goals(model, &q0))?;
        let arm_upper_m = model.joint(DriverJoint::Arm).limits.upper;
        let motion = TouchMotion::for_approach(model, &q0);
        self.attempt.touch_motion = Some(motion);
        let lever_m = model
            .grasp_center(&q0)
            .translation
            .vector
            .xy()
            .norm()
            .max(0.1);
        let gap_turn_rad = settings.approach_gap_m / lever_m;
        let arm_short_m = match motion {
            TouchMotion::Extend => (q0.arm - settings.approach_gap_m).max(0.0),
            TouchMotion::Turn { sense } => {
                rotate_base_arrived(self.robot, -sense * gap_turn_rad, timeout, &settings.settle)?;
                q0.arm
            }
        };
        self.move_settled(&[JointGoal::to(DriverJoint::Arm, arm_short_m)
            .guarded(settings.correction.contact_effort_pct)])?;
        let frame = self.settled_frame()?;
        self.attempt.frames.push(("pre-grasp".into(), frame));
        let free_wrist_load_pct = load_pct(self.robot, DriverJoint::WristYaw)?;
        Ok(PreGrasp {
            free_wrist_load_pct,
            base: w0.q.base(),
            q: q0,
            motion,
            lever_m,
            gap_turn_rad,
            arm_short_m,
            arm_upper_m,
        })
    }

    /// Stage 6: the last centimetres by touch (or straight to the plan for the ablation).
    pub fn touch(&mut self, pre: &PreGrasp) -> StageResult<()> {
        self.start_step(Step::Touch);
        let (settings, timeout) = (self.settings, self.timeout());
        if settings.contact_correction {
            match correct_by_touch(
                self.robot,
                pre.motion,
                pre.arm_upper_m,
                &settings.correction,
            ) {
                Ok(report) => {
                    self.attempt.contact_extension_m = Some(report.extended_m);
                    self.attempt.contact_turn_rad = Some(report.turned_rad);
                }
                Err(e) => return fail_by(&e, Stage::Contact, e.to_string()),
            }
        } else {
            match pre.motion {
                TouchMotion::Extend => {
                    self.move_settled(&[JointGoal::to(DriverJoint::Arm, pre.q.arm)])?
                }
                TouchMotion::Turn { sense } => rotate_base_arrived(
                    self.robot,
                    sense * pre.gap_turn_rad,
                    timeout,
                    &settings.settle,
                )?,
            };
        }
        Ok(())
    }

    /// Stage 7: ease off the panel (fingers pressed on it stall as they close), close, and if
    /// the fingers met nothing, open, ease off a little more and try again (bounded by
    /// `grasp_tries`).
    pub fn grasp(&mut self, pre: &PreGrasp) -> StageResult<()> {
        self.start_step(Step::Grasp);
        let settings = self.settings;
        for try_ in 1..=settings.grasp_tries {
            if settings.contact_correction || try_ > 1 {
                self.ease_back(pre, settings.back_off_m)?;
            }
            // Fingers stopped by a handle never reach the closed command, so on stretch_driver
            // this goal ends after its fixed 10 s with -4 (a timeout): that is "closed" too.
            // Whether something is held is judged from the servo's load and the fingers.
            self.move_settled(&[JointGoal::to(DriverJoint::Gripper, settings.gripper_closed)])?;
            // A finger stalled on the panel loads the servo as a held handle does (a real one
            // reads its torque, whatever stops it). Eased back a little, a held handle comes
            // along and keeps the load; a stalled finger comes free and closes on, onto the
            // handle or onto nothing.
            if holding(self.robot, self.model, settings)? {
                self.ease_back(pre, settings.tug_m)?;
            }
            if holding(self.robot, self.model, settings)? {
                self.attempt.grasp_tries = try_;
                self.attempt.waypoints_executed = 1;
                return Ok(());
            }
            self.move_settled(&[JointGoal::to(DriverJoint::Gripper, settings.gripper_open)])?;
        }
        self.attempt.grasp_tries = settings.grasp_tries;
        fail(
            Stage::Grasp,
            format!(
                "the gripper closed on nothing ({} tries)",
                settings.grasp_tries
            ),
        )
    }

    /// Moves the hand `back_m` back along its approach (the arm in, or the base turned back) and
    /// lets the robot come to rest.
    fn ease_back(&mut self, pre: &PreGrasp, back_m: f64) -> StageResult<()> {
        let (settings, timeout) = (self.settings, self.timeout());
        match pre.motion {
            TouchMotion::Extend => {
                let here = self
                    .robot
                    .joint_state()?
                    .position_of(DriverJoint::Arm.name())
                    .unwrap_or(pre.arm_short_m);
                self.move_settled(&[JointGoal::to(DriverJoint::Arm, (here - back_m).max(0.0))])?;
            }
            TouchMotion::Turn { sense } => {
                rotate_base_arrived(
                    self.robot,
                    -sense * back_m / pre.lever_m,
                    timeout,
                    &settings.settle,
                )?;
                settle(self.robot, &settings.settle)?;
            }
        }
        Ok(())
    }

    /// Stage 8: replan from where the hand actually holds the handle (touch moved it by
    /// centimetres): the handle is where the grasp centre is now, and the hinge moves with it.
    /// A replan that fails or reaches fewer waypoints keeps the plan from before the touch.
    pub fn replan_from_grasp(
        &mut self,
        approach: &Approach,
        pre: &PreGrasp,
    ) -> StageResult<Vec<WaypointResult>> {
        self.start_step(Step::Pull);
        let model = self.model;
        let state = self.robot.joint_state()?;
        let q_now = model.configuration_from_joint_state(&state, "joint state")?;
        let held = pre.base.world_from_base()
            * Point3::from(model.grasp_center(&q_now).translation.vector);
        let shift = held - approach.seen.handle_position;
        let mut measured = approach.seen.clone();
        measured.handle_position = held;
        if let Some(axis) = measured.hinge_axis.as_mut() {
            axis.point += shift;
        }
        let from_here = PlanSettings {
            fixed_navigation: Some(pre.base),
            ..self.settings.planning
        };
        let before = self.attempt.plan.as_ref().map_or(0, |p| p.executable_count);
        // The scene in the frame where the robot stood after navigating ("here"), where it now
        // stands at `pre.base`; the target front where the hand found its handle.
        let odom_yaw = self.robot.base_odometry()?.yaw;
        let odom_from_here =
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), odom_yaw - pre.base.yaw);
        let here_from_base = pre.base.world_from_base();
        let scene: Vec<Primitive> = self
            .planning_scene(odom_from_here * shift)?
            .into_iter()
            .map(|p| Primitive {
                frame_from_shape: here_from_base * p.frame_from_shape,
                ..p
            })
            .collect();
        Ok(match plan(model, &measured, &scene, &from_here) {
            Ok(replanned) if replanned.executable_count >= before => {
                let w = replanned.waypoints.clone();
                self.keep_plan(replanned, scene);
                w
            }
            _ => approach.waypoints.clone(),
        })
    }

    /// Stage 9: pull through the waypoints after the first, starting with the base at the
    /// pre-grasp's. Between two waypoints the base (turn, drive straight) and the joints move
    /// together in small increments, so the hand stays near the planned path instead of
    /// swinging out while one joint moves after the other. The handle must stay held and the
    /// front must follow. The wrist gives way to the load across the grip
    /// ([`PullCompliance`]), measured against the pre-grasp's free load.
    pub fn pull(&mut self, waypoints: &[WaypointResult], pre: &PreGrasp) -> StageResult<()> {
        let (settings, model, timeout) = (self.settings, self.model, self.timeout());
        let arm_upper = model.joint(DriverJoint::Arm).limits.upper;
        let mut current = pre.base;
        let mut compliance = PullCompliance::calibrate(
            self.robot,
            model,
            pre.free_wrist_load_pct,
            &settings.compliance,
            timeout,
            &settings.settle,
        )?;
        self.attempt.compliance = compliance.records();
        let state = self.robot.joint_state()?;
        // Where the plan has the joints now (without the probes' offsets).
        let mut q_from =
            compliance.remove(&model.configuration_from_joint_state(&state, "joint state")?);
        for (k, w) in waypoints.iter().enumerate().skip(1) {
            if !w.executable {
                return fail(
                    Stage::Pull,
                    format!("waypoint {k} was not reachable in the plan"),
                );
            }
            let step = relative(&current, &w.q.base());
            let mut q_to = w.q.configuration();
            q_to.arm = q_to.arm.clamp(0.0, arm_upper);
            q_to.gripper = q_from.gripper;
            // The planner's base steps turn, then drive along the new heading; a step that is
            // not one (the authors' solver pins x, y) needs the full rotate-drive-rotate.
            let (sin, cos) = step.yaw.sin_cos();
            let drive_m = step.x * cos + step.y * sin;
            let straight = (step.y * cos - step.x * sin).abs() <= 0.01;
            if !straight {
                if let Err(e) = navigate(self.robot, &step, &settings.navigation) {
                    return fail_by(&e, Stage::Pull, format!("base motion to waypoint {k}: {e}"));
                }
            }
            let n = increments(&step, &q_from, &q_to, settings.pull_increment_m);
            let mut outcome = MoveOutcome::Reached;
            for i in 1..=n {
                if straight {
                    self.drive_increment(k, (step.yaw, drive_m), n, timeout)?;
                }
                let q = compliance.apply(&lerp(&q_from, &q_to, i as f64 / n as f64), model);
                let mut goals = arm_goals(model, &q);
                goals.push(JointGoal::to(DriverJoint::Arm, q.arm));
                // Each increment starts from where the last one ended, not from where the
                // driver said "done" a tolerance short of it.
                outcome = self.move_arrived(&goals)?;
                // An unguarded goal still carries the driver's default contact thresholds: a
                // contact is the arm or lift stopped by something, not a step done.
                if let MoveOutcome::Contact { joint, effort_pct } = &outcome {
                    return fail(
                        Stage::Pull,
                        format!(
                            "{joint} met a contact ({effort_pct:.0}% effort) on the way to \
                             waypoint {k}"
                        ),
                    );
                }
                if !holding(self.robot, self.model, settings)? {
                    return fail(
                        Stage::Pull,
                        format!("the handle slipped out at waypoint {k}"),
                    );
                }
                if outcome == MoveOutcome::Timeout {
                    break;
                }
                compliance.update(self.robot)?;
                self.attempt.compliance = compliance.records();
            }
            current = w.q.base();
            q_from = q_to;
            if outcome == MoveOutcome::Timeout {
                return fail(
                    Stage::Pull,
                    format!("the front stopped following at waypoint {k}"),
                );
            }
            self.attempt.waypoints_executed = k + 1;
            if k == waypoints.len() / 2 {
                let frame = self.settled_frame()?;
                self.attempt.frames.push(("during the pull".into(), frame));
            }
        }
        let frame = self.settled_frame()?;
        self.attempt.frames.push(("after the pull".into(), frame));
        Ok(())
    }

    /// One of `n` increments of a straight pull step's base motion toward waypoint `k`: a
    /// share of the step's turn `yaw_rad`, then of its drive `drive_m` (each skipped when the
    /// whole step's is negligible).
    fn drive_increment(
        &mut self,
        k: usize,
        (yaw_rad, drive_m): (f64, f64),
        n: usize,
        timeout: Duration,
    ) -> StageResult<()> {
        let rest = self.settings.settle;
        if yaw_rad.abs() > 1e-5 {
            let moved = rotate_base_arrived(self.robot, yaw_rad / n as f64, timeout, &rest)?;
            base_piece_done(k, moved)?;
        }
        if drive_m.abs() > 1e-4 {
            let moved = translate_base_arrived(self.robot, drive_m / n as f64, timeout, &rest)?;
            base_piece_done(k, moved)?;
        }
        Ok(())
    }
}

/// How a piece of base motion toward waypoint `k` ended (it was let finish: a new base goal
/// replaces one still under way, and the driver calls a turn done within 6 degrees).
fn base_piece_done(k: usize, moved: MoveOutcome) -> StageResult<()> {
    match moved {
        MoveOutcome::Reached => Ok(()),
        other => fail(
            Stage::Pull,
            format!("base motion to waypoint {k}: the base stopped: {other:?}"),
        ),
    }
}
