//! The simulated Stretch: a [`Robot`] backed by [`Physics`] and the renderer.
//!
//! Commands are checked against the *believed* model's limits (joint range, speed, effort
//! thresholds) and a violation is an error and is logged in [`SimRobot::violations`], so tests can
//! prove a skill never asks for the impossible. Motions run in simulated time at 1 kHz: joints
//! move toward their goals at the commanded speed, the motor model slows them under load, and a
//! guarded joint stops once its filtered effort has stayed past the threshold for 50 ms, like the
//! firmware. The base drives open loop with floor-dependent error: on carpet, rotations fall
//! short by 5-20% and translations slip a few per cent and drift.

use std::time::Duration;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use ajar_core::{BasePose, CameraIntrinsics, Error, JointState, Result, RgbdFrame};
use ajar_robot::BASE_LIMITS;
use ajar_robot::{Configuration, DriverJoint, JointGoal, MoveOutcome, Robot, StretchModel};

use super::bodies::{Collision, Physics, PhysicsParams, Touched};
use super::driver::{DriverBehaviour, DriverMode};
use super::gripper_servo;
use crate::hashing::standard_normal;
use crate::render::{
    base_fits, render_view, Labels, Placement, RenderSettings, SensorNoise, ViewRequest,
};
use crate::scene::{planning_scene, FloorType, Scene};

/// How long a guarded joint's effort must stay past its threshold before it stops (s).
pub(super) const CONTACT_DWELL_S: f64 = 0.05;

/// Gripper servo load the idealised driver reports while a handle is held (percent).
pub(super) const GRIPPER_HOLDING_LOAD_PCT: f64 = gripper_servo::SQUEEZE_LOAD_PCT;

/// Noise of one step's motor current reading, lift and arm (effort_pct, before the filter).
const MOTOR_CURRENT_NOISE_PCT: f64 = 5.0;

/// Noise of one reading of a Dynamixel's present load (percent).
pub(super) const SERVO_LOAD_NOISE_PCT: f64 = 1.0;

/// Contact force on a finger at which the closing gripper servo stalls (N).
pub(super) const GRIPPER_STALL_N: f64 = 40.0;

/// Width of a finger's pad (m): a closing finger catches grips within half the aperture less this.
pub(super) const FINGER_WIDTH_M: f64 = 0.015;

/// Wrist-yaw servo torque that reads as 100 percent load (N m; the dex wrist's yaw servo stalls
/// near 10 N m).
const WRIST_YAW_FULL_SCALE_NM: f64 = 10.0;

/// The simulated robot in its world.
pub struct SimRobot {
    /// The world.
    pub physics: Physics,
    pub(super) scene: Scene,
    pub(super) believed: StretchModel,
    intrinsics: CameraIntrinsics,
    /// Sensor corruption for camera frames.
    pub noise: SensorNoise,
    /// Renderer settings for camera frames.
    pub render_settings: RenderSettings,
    rng: ChaCha8Rng,
    frames: u64,
    seed: u64,
    pub(super) filtered_effort: (f64, f64),
    pub(super) last_velocity: Configuration,
    /// Every command that broke a limit, in order.
    pub violations: Vec<String>,
    /// Simulated time spent in motions (s).
    pub motion_time_s: f64,
    /// The base pose odometry reports: the start pose plus every commanded motion, without the
    /// floor's error.
    pub(super) odometry: BasePose,
    /// How goals end: as stretch_driver ends them (the default), or idealised for comparison.
    pub driver: DriverBehaviour,
    /// The driver's mode; a real driver keeps it from an earlier session. Joint goals are
    /// refused in navigation mode whichever `driver` behaviour is chosen.
    pub mode: DriverMode,
    /// Whether the robot has been homed; an unhomed Stretch moves neither lift nor arm.
    pub homed: bool,
    /// Joint targets the motors still move to (the driver model: a goal reported done within
    /// its tolerance leaves its joints moving on).
    pub(super) targets: Vec<JointGoal>,
    /// The fingers are stopped by something between or against them.
    pub(super) gripper_blocked: bool,
    /// How far a closing finger sweeps for a grip, set when a closing goal is accepted (m).
    pub(super) capture_m: f64,
    /// A base motion still under way after its goal was reported done.
    pub(super) pending_base: Option<BaseDrive>,
}

/// A base motion in progress: true (forward, turn) speeds, the believed ones odometry
/// integrates, and the steps left.
#[derive(Debug, Clone, Copy)]
pub(super) struct BaseDrive {
    pub(super) forward: f64,
    pub(super) turn: f64,
    pub(super) believed: (f64, f64),
    pub(super) steps_left: usize,
}

/// Everything a [`SimRobot`] starts from: the world, the two robot models, the camera, where the
/// robot stands and how it holds itself, and the seed of its randomness.
#[derive(Debug, Clone)]
pub struct SimRobotSetup {
    /// The world the robot stands in (its fronts start at their initial joint values).
    pub scene: Scene,
    /// The model the simulation moves and renders with (the nominal model plus any calibration
    /// error): what the robot really is.
    pub true_model: StretchModel,
    /// The model the skill plans with: commands are checked against its limits.
    pub believed_model: StretchModel,
    /// The head camera's intrinsics for every frame.
    pub intrinsics: CameraIntrinsics,
    /// Where the base starts (room frame).
    pub base_in_room: BasePose,
    /// The joints the robot starts holding.
    pub joints: Configuration,
    /// Seeds the floor's odometry error and each camera frame's sensor noise.
    pub seed: u64,
}

impl SimRobot {
    /// A robot standing at `setup.base_in_room` holding `setup.joints`, simulated with
    /// `setup.true_model` while the skill believes `setup.believed_model`.
    pub fn new(setup: SimRobotSetup) -> SimRobot {
        let SimRobotSetup {
            scene,
            true_model,
            believed_model: believed,
            intrinsics,
            base_in_room: base,
            joints,
            seed,
        } = setup;
        let physics = Physics::new(&scene, true_model, base, joints, PhysicsParams::default());
        SimRobot {
            physics,
            scene,
            believed,
            intrinsics,
            noise: SensorNoise::REALISTIC,
            render_settings: RenderSettings::default(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x726f_626f),
            frames: 0,
            seed,
            filtered_effort: (0.0, 0.0),
            last_velocity: Configuration::default(),
            violations: Vec::new(),
            motion_time_s: 0.0,
            odometry: BasePose::default(),
            driver: DriverBehaviour::default(),
            mode: DriverMode::default(),
            homed: true,
            targets: Vec::new(),
            gripper_blocked: false,
            capture_m: 0.01,
            pending_base: None,
        }
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Ground-truth labels of what the head camera sees now (the "gt2d" detector).
    pub fn current_labels(&self) -> Labels {
        let placement = Placement {
            base: self.physics.base,
            joints: self.physics.joints,
        };
        render_view(ViewRequest {
            scene: &self.scene,
            front_joints: &self.physics.front_positions(),
            placement: &placement,
            true_model: &self.physics.model,
            intrinsics: &self.intrinsics,
            noise: &SensorNoise::NONE,
            settings: &self.render_settings,
            noise_seed: 0,
            target_front: None,
        })
        .labels
    }

    /// The planning scene near the robot in its current (true) base frame: the simulator's
    /// geometry, as a map or a scan would give it.
    pub fn planning_scene_in_base(&self, radius: f64) -> Vec<ajar_core::Primitive> {
        let room_from_base = self.physics.base.world_from_base();
        let centre = nalgebra::Point3::new(self.physics.base.x, self.physics.base.y, 0.5);
        planning_scene(
            &self.scene,
            &self.physics.front_positions(),
            &centre,
            radius,
        )
        .into_iter()
        .map(|p| ajar_core::Primitive {
            frame_from_shape: room_from_base.inverse() * p.frame_from_shape,
            ..p
        })
        .collect()
    }

    /// The id of front `i` (scene order).
    fn front_id(&self, i: usize) -> String {
        self.scene
            .fronts()
            .nth(i)
            .map_or_else(|| format!("front {i}"), |(_, f)| f.id.clone())
    }

    /// Why the base cannot stand where it now is (a wall, a low unit, an open front in its
    /// footprint, recorded as a collision of the base; or its body pressing anything, which the
    /// physics recorded); `None` when it fits.
    pub(super) fn base_blocked(&mut self) -> Option<String> {
        let base = self.physics.base;
        let touched = match base_fits(&self.scene, &base) {
            Err(why) => Some((why, Touched::Fixed)),
            Ok(()) => {
                // The footprint disc as `base_fits` takes it: 12 cm behind base_link.
                let centre = base.world_from_base() * nalgebra::Point3::new(-0.12, 0.0, 0.0);
                self.physics
                    .open_front_under(&centre, crate::render::FOOTPRINT_RADIUS - 0.1)
                    .map(|i| {
                        (
                            format!("the base would hit the open {}", self.front_id(i)),
                            Touched::Front(i),
                        )
                    })
            }
        };
        let Some((why, touched)) = touched else {
            // The body pressing something the footprint check does not know (a box on the
            // floor, a wall cabinet at head height): the wheels stall against it, as
            // stretch_body's base stops a motion past its contact threshold. The physics has
            // recorded the press as the link's collision.
            let links = self.physics.model.tree().links();
            let body = &self.physics.body_spheres;
            return self
                .physics
                .pressing
                .iter()
                .find(|(link, _)| body.iter().any(|s| s.link == *link))
                .map(|&(link, touched)| {
                    let what = match touched {
                        Touched::Front(i) => self.front_id(i),
                        Touched::Fixed => "fixed geometry".to_string(),
                    };
                    format!("its {} pressed {what}", links[link].name)
                });
        };
        // The base's spheres may have pressed the same thing on the way (the physics records
        // that as a collision of base_link): one event, one collision.
        let now = self.physics.time_s;
        let pressed = self
            .physics
            .collisions
            .iter()
            .rev()
            .any(|c| now - c.time_s < 1.0 && c.touched == touched && c.link == "base_link");
        if pressed {
            return Some(why);
        }
        self.physics.collisions.push(Collision {
            time_s: self.physics.time_s,
            link: "base".into(),
            touched,
            force_n: 0.0,
        });
        Some(why)
    }

    /// The true base pose in the room (ground truth; a real robot only has odometry).
    pub fn true_base(&self) -> BasePose {
        self.physics.base
    }

    pub(super) fn reject(&mut self, what: String) -> Error {
        self.violations.push(what.clone());
        Error::invalid("robot command", what)
    }

    pub(super) fn check_goal(&mut self, goal: &JointGoal) -> Result<()> {
        let info = self.believed.joint(goal.joint).clone();
        if !info.present {
            return Err(self.reject(format!("{} does not exist on this robot", info.name)));
        }
        if !goal.position.is_finite() || !info.limits.contains(goal.position) {
            return Err(self.reject(format!(
                "{} goal {} is outside [{}, {}]",
                info.name, goal.position, info.limits.lower, info.limits.upper
            )));
        }
        if let Some(v) = goal.velocity {
            if !v.is_finite() || v <= 0.0 || v > info.motion.max_velocity + 1e-9 {
                return Err(self.reject(format!(
                    "{} speed {v} is outside (0, {}]",
                    info.name, info.motion.max_velocity
                )));
            }
        }
        if let Some((lo, hi)) = goal.contact_effort_pct {
            let Some(limits) = info.motion.contact_effort_pct else {
                return Err(self.reject(format!("{} has no guarded mode", info.name)));
            };
            let (max_lo, max_hi) = limits.max;
            if !(lo.is_finite() && hi.is_finite())
                || lo < max_lo - 1e-9
                || hi > max_hi + 1e-9
                || lo >= hi
            {
                return Err(self.reject(format!(
                    "{} contact thresholds ({lo}, {hi}) exceed ({max_lo}, {max_hi})",
                    info.name
                )));
            }
        }
        Ok(())
    }

    pub(super) fn step(&mut self, velocity: &Configuration, base: (f64, f64)) {
        let (lift_v, arm_v) = self.physics.step(velocity, base);
        let (lift_e, arm_e) = self.physics.efforts_pct(lift_v, arm_v);
        // The motor currents are measured: each step's reading carries noise the effort filter
        // then smooths (to about 1 effort_pct at rest).
        let reading = self.reading_index();
        let lift_e =
            lift_e + MOTOR_CURRENT_NOISE_PCT * standard_normal(self.seed ^ 0x6c69, reading);
        let arm_e = arm_e + MOTOR_CURRENT_NOISE_PCT * standard_normal(self.seed ^ 0x6172, reading);
        let alpha = (self.physics.params.dt / self.physics.params.effort_filter_s).min(1.0);
        self.filtered_effort.0 += (lift_e - self.filtered_effort.0) * alpha;
        self.filtered_effort.1 += (arm_e - self.filtered_effort.1) * alpha;
        self.last_velocity = *velocity;
        self.last_velocity.lift = lift_v;
        self.last_velocity.arm = arm_v;
        self.motion_time_s += self.physics.params.dt;
    }

    /// The gripper servo's load (percent). Idealised: +35 while a handle is held, else 0. As a
    /// Stretch reports it ([`gripper_servo`]): the servo's signed load from what stops its
    /// fingers, negative while squeezing, with noise; the same on a handle, a panel or nothing.
    fn gripper_load_pct(&self) -> f64 {
        match self.driver {
            DriverBehaviour::Ideal if self.physics.grasp.is_some() => GRIPPER_HOLDING_LOAD_PCT,
            DriverBehaviour::Ideal => 0.0,
            DriverBehaviour::StretchDriver => {
                let position = self.physics.joints.gripper;
                let target = self
                    .targets
                    .iter()
                    .find(|g| g.joint == DriverJoint::Gripper)
                    .map_or(position, |g| g.position);
                gripper_servo::load_pct(
                    self.gripper_blocked,
                    target,
                    position,
                    self.physics.loads.finger_n,
                    self.seed ^ 0x6772_6970,
                    self.reading_index(),
                )
            }
        }
    }

    /// The time step's index, which keys the sensors' noise (the same step reads the same).
    fn reading_index(&self) -> u64 {
        (self.physics.time_s / self.physics.params.dt).round() as u64
    }

    /// Filtered (lift, arm) efforts, effort_pct.
    pub fn efforts_pct(&self) -> (f64, f64) {
        self.filtered_effort
    }

    /// Drives the true base at `drive`'s (forward, turn) for its steps; odometry integrates the
    /// commanded `believed` (forward, turn) instead, as wheel encoders would on a slipping floor.
    fn drive_base(&mut self, drive: BaseDrive, timeout: Duration) -> Result<MoveOutcome> {
        match self.driver {
            DriverBehaviour::StretchDriver => self.drive_base_as_driver(drive, timeout),
            DriverBehaviour::Ideal => self.drive_base_ideally(drive, timeout),
        }
    }

    /// One step of wheel odometry at the believed (forward, turn) speeds (midpoint heading).
    pub(super) fn integrate_odometry(&mut self, believed: (f64, f64)) {
        let dt = self.physics.params.dt;
        let o = &mut self.odometry;
        let yaw = o.yaw + 0.5 * believed.1 * dt;
        o.x += believed.0 * yaw.cos() * dt;
        o.y += believed.0 * yaw.sin() * dt;
        o.yaw += believed.1 * dt;
    }

    fn drive_base_ideally(&mut self, drive: BaseDrive, timeout: Duration) -> Result<MoveOutcome> {
        let BaseDrive {
            forward,
            turn,
            believed,
            steps_left: steps,
        } = drive;
        let limit = (timeout.as_secs_f64() / self.physics.params.dt) as usize;
        let still = Configuration::default();
        for k in 0..steps {
            if k >= limit {
                return Ok(MoveOutcome::Timeout);
            }
            let before = self.physics.base;
            self.step(&still, (forward, turn));
            self.integrate_odometry(believed);
            if let Some(why) = self.base_blocked() {
                self.physics.base = before;
                return Ok(MoveOutcome::Contact {
                    joint: format!("base ({why})"),
                    effort_pct: 100.0,
                });
            }
        }
        Ok(MoveOutcome::Reached)
    }

    pub(super) fn floor_error(&mut self, rotation: bool) -> (f64, f64) {
        let rng = &mut self.rng;
        match (self.scene.room.floor, rotation) {
            (FloorType::Carpet, true) => (1.0 - rng.random_range(0.05..0.2), 0.0),
            (FloorType::Carpet, false) => (
                1.0 - rng.random_range(0.01..0.05),
                rng.random_range(-0.03..0.03),
            ),
            (FloorType::Wood, true) => (1.0 - rng.random_range(0.0..0.03), 0.0),
            (FloorType::Wood, false) => (
                1.0 - rng.random_range(0.0..0.02),
                rng.random_range(-0.01..0.01),
            ),
            (FloorType::Tile, true) => (1.0 - rng.random_range(0.0..0.015), 0.0),
            (FloorType::Tile, false) => (
                1.0 - rng.random_range(0.0..0.01),
                rng.random_range(-0.005..0.005),
            ),
        }
    }
}

impl Robot for SimRobot {
    fn joint_state(&mut self) -> Result<JointState> {
        let q = self.physics.joints;
        let v = self.last_velocity;
        let mut state = JointState {
            stamp_s: self.physics.time_s,
            ..Default::default()
        };
        for joint in DriverJoint::ALL {
            if !self.believed.joint(joint).present {
                continue;
            }
            state.name.push(joint.name().to_string());
            state.position.push(q.get(joint));
            state.velocity.push(v.get(joint));
            state.effort.push(match joint {
                DriverJoint::Lift => self.filtered_effort.0,
                DriverJoint::Arm => self.filtered_effort.1,
                DriverJoint::Gripper => self.gripper_load_pct(),
                DriverJoint::WristYaw => {
                    100.0 * self.physics.loads.wrist_yaw_nm / WRIST_YAW_FULL_SCALE_NM
                        + SERVO_LOAD_NOISE_PCT
                            * standard_normal(self.seed ^ 0x0079_6177, self.reading_index())
                }
                _ => 0.0,
            });
        }
        Ok(state)
    }

    fn camera_frame(&mut self) -> Result<RgbdFrame> {
        let placement = Placement {
            base: self.physics.base,
            joints: self.physics.joints,
        };
        self.frames += 1;
        let view = render_view(ViewRequest {
            scene: &self.scene,
            front_joints: &self.physics.front_positions(),
            placement: &placement,
            true_model: &self.physics.model,
            intrinsics: &self.intrinsics,
            noise: &self.noise,
            settings: &self.render_settings,
            noise_seed: self.seed.wrapping_mul(1_000_003).wrapping_add(self.frames),
            target_front: None,
        });
        RgbdFrame::new(
            view.rgb,
            view.depth_mm,
            self.intrinsics.clone(),
            self.physics.time_s,
        )
    }

    fn move_joints(&mut self, goals: &[JointGoal], timeout: Duration) -> Result<MoveOutcome> {
        if self.mode == DriverMode::Navigation {
            return Err(Error::Infeasible {
                what: "a joint goal".into(),
                why: "the driver is in navigation mode and refuses joint goals (-100)".into(),
            });
        }
        match self.driver {
            DriverBehaviour::StretchDriver => self.move_joints_as_driver(goals, timeout),
            DriverBehaviour::Ideal => self.move_joints_ideally(goals, timeout),
        }
    }

    fn translate_base(&mut self, distance_m: f64, timeout: Duration) -> Result<MoveOutcome> {
        self.translate(distance_m, timeout)
    }

    fn rotate_base(&mut self, angle_rad: f64, timeout: Duration) -> Result<MoveOutcome> {
        self.rotate(angle_rad, timeout)
    }

    fn base_odometry(&mut self) -> Result<BasePose> {
        Ok(self.odometry)
    }

    fn stop(&mut self) -> Result<()> {
        // stretch_driver's /stop_the_robot halts the motors; the targets are gone with it.
        self.last_velocity = Configuration::default();
        self.targets.clear();
        self.pending_base = None;
        Ok(())
    }

    fn is_homed(&mut self) -> Option<bool> {
        Some(self.homed)
    }

    fn home(&mut self) -> Result<()> {
        // The simulated encoders need no search for their ends: homing only marks them found.
        self.homed = true;
        Ok(())
    }

    fn prepare(&mut self) -> Result<()> {
        self.mode = DriverMode::Position;
        if !self.homed {
            return Err(Error::Infeasible {
                what: "preparing the robot".into(),
                why: "it is not homed (/is_homed is false): lift and arm would not move; home \
                      it first (/home_the_robot)"
                    .into(),
            });
        }
        Ok(())
    }

    fn wait(&mut self, duration: Duration) -> Result<()> {
        let steps = (duration.as_secs_f64() / self.physics.params.dt).round() as usize;
        for _ in 0..steps {
            self.advance();
        }
        Ok(())
    }

    fn clock_s(&mut self) -> Option<f64> {
        Some(self.physics.time_s)
    }
}

impl SimRobot {
    fn move_joints_ideally(
        &mut self,
        goals: &[JointGoal],
        timeout: Duration,
    ) -> Result<MoveOutcome> {
        self.targets.clear();
        for goal in goals {
            self.check_goal(goal)?;
        }
        let dt = self.physics.params.dt;
        let limit = (timeout.as_secs_f64() / dt).ceil() as usize;
        let closing = goals.iter().any(|g| {
            g.joint == DriverJoint::Gripper && g.position < self.physics.joints.gripper - 1e-6
        });
        let opening = goals.iter().any(|g| {
            g.joint == DriverJoint::Gripper && g.position > self.physics.joints.gripper + 1e-6
        });
        if opening {
            self.physics.release();
        }
        // A closing finger sweeps across half the aperture it starts from, less its own width.
        let capture_m = (self.physics.gripper_aperture() / 2.0 - FINGER_WIDTH_M).max(0.01);
        let mut active: Vec<JointGoal> = goals.to_vec();
        let mut dwell = vec![0.0f64; active.len()];
        for _ in 0..limit {
            let mut velocity = Configuration::default();
            let mut all_there = true;
            for goal in &active {
                let info = self.believed.joint(goal.joint);
                let speed = goal.velocity.unwrap_or(info.motion.default_velocity);
                let error = goal.position - self.physics.joints.get(goal.joint);
                if error.abs() > 1e-5 {
                    all_there = false;
                }
                velocity.set(goal.joint, (error / dt).clamp(-speed, speed));
            }
            if all_there {
                return Ok(MoveOutcome::Reached);
            }
            self.step(&velocity, (0.0, 0.0));
            if closing && self.physics.grasp.is_none() {
                if let Some((grasp, diameter)) = self.physics.grasp_candidate(capture_m) {
                    if self.physics.gripper_aperture() <= diameter + 0.002 {
                        // The fingers close on the grip and stop there.
                        self.physics.grasp = Some(grasp);
                        active.retain(|g| g.joint != DriverJoint::Gripper);
                    }
                }
                // A finger pressing on a panel (or anything but the grip) stalls the servo.
                if self.physics.grasp.is_none() && self.physics.loads.finger_n > GRIPPER_STALL_N {
                    active.retain(|g| g.joint != DriverJoint::Gripper);
                }
            }
            if let Some(contact) = self.contact(&active, &mut dwell) {
                return Ok(contact);
            }
        }
        Ok(MoveOutcome::Timeout)
    }

    fn translate(&mut self, distance_m: f64, timeout: Duration) -> Result<MoveOutcome> {
        if !distance_m.is_finite() || distance_m.abs() > 5.0 {
            return Err(self.reject(format!("base translation {distance_m} m is not within 5 m")));
        }
        let speed = if self.physics.joints.arm > 0.05 {
            BASE_LIMITS.max_speed_arm_out
        } else {
            BASE_LIMITS.navigation_speed.0
        };
        let (scale, drift_per_m) = self.floor_error(false);
        let duration = distance_m.abs() / speed;
        let forward = distance_m.signum() * speed * scale;
        let drive = BaseDrive {
            forward,
            turn: forward * drift_per_m,
            believed: (distance_m.signum() * speed, 0.0),
            steps_left: (duration / self.physics.params.dt).ceil() as usize,
        };
        self.drive_base(drive, timeout)
    }

    fn rotate(&mut self, angle_rad: f64, timeout: Duration) -> Result<MoveOutcome> {
        if !angle_rad.is_finite() || angle_rad.abs() > 2.0 * std::f64::consts::PI {
            return Err(self.reject(format!("base rotation {angle_rad} rad is more than a turn")));
        }
        let rate = BASE_LIMITS.navigation_speed.1;
        let (scale, _) = self.floor_error(true);
        let duration = angle_rad.abs() / rate;
        let drive = BaseDrive {
            forward: 0.0,
            turn: angle_rad.signum() * rate * scale,
            believed: (0.0, angle_rad.signum() * rate),
            steps_left: (duration / self.physics.params.dt).ceil() as usize,
        };
        self.drive_base(drive, timeout)
    }
}

/// A base pose and lift height that put the grasp centre `gap` metres out along `normal` (a
/// horizontal outward normal in the room) from `target`, with the arm pointing at it: the arm
/// extends along base -y, so the base's yaw is `atan2(-n.x, n.y)`. `joints` gives the arm, wrist
/// and gripper; its lift is replaced.
pub fn reaching_pose(
    model: &StretchModel,
    joints: &Configuration,
    target: &nalgebra::Point3<f64>,
    normal: &nalgebra::Vector3<f64>,
    gap: f64,
) -> (BasePose, Configuration) {
    let yaw = (-normal.x).atan2(normal.y);
    let mut q = *joints;
    q.lift = 0.0;
    let offset = model.grasp_center(&q).translation.vector;
    q.lift = target.z - offset.z;
    let rotated = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), yaw) * offset;
    let n = nalgebra::Vector3::new(normal.x, normal.y, 0.0).normalize();
    let spot = target.coords + n * gap - rotated;
    (BasePose::new(spot.x, spot.y, yaw), q)
}

/// The physics benchmark: a generated kitchen with at least 12 fronts and the robot's arm about
/// to push the panel of a closed drawer. Returns the robot and the drawer's index.
pub fn pushing_benchmark(seed: u64) -> Result<(SimRobot, usize)> {
    use crate::render::d435_intrinsics;
    use crate::scene::{front_truths, generate, Environment, FrontKind, GenerateParams};
    for s in seed..seed + 50 {
        let scene = generate(
            s,
            &GenerateParams {
                environment: Some(Environment::Kitchen),
                ..Default::default()
            },
        );
        if scene.fronts().count() < 12 {
            continue;
        }
        let truths = front_truths(&scene, &[]);
        let Some((index, _)) = scene
            .fronts()
            .enumerate()
            .find(|(_, (u, f))| f.kind == FrontKind::Drawer && u.elevation == 0.0)
        else {
            continue;
        };
        let truth = &truths[index];
        // Aim at the panel beside the handle.
        let side = nalgebra::Vector3::z().cross(&truth.normal_room).normalize();
        let target = truth.room_from_panel.translation.vector + side * (truth.panel_size.y * 0.3);
        let model = StretchModel::builtin();
        let joints = Configuration {
            arm: 0.2,
            gripper: 0.3,
            wrist_roll: std::f64::consts::FRAC_PI_2,
            ..Default::default()
        };
        let (base, joints) = reaching_pose(
            &model,
            &joints,
            &nalgebra::Point3::from(target),
            &truth.normal_room,
            0.03,
        );
        if base_fits(&scene, &base).is_err()
            || !model.joint(DriverJoint::Lift).limits.contains(joints.lift)
        {
            continue;
        }
        let mut rng = ChaCha8Rng::seed_from_u64(s);
        let intrinsics = d435_intrinsics(&mut rng);
        return Ok((
            SimRobot::new(SimRobotSetup {
                scene,
                true_model: model.clone(),
                believed_model: model,
                intrinsics,
                base_in_room: base,
                joints,
                seed: s,
            }),
            index,
        ));
    }
    Err(Error::Infeasible {
        what: "building the physics benchmark".into(),
        why: format!("no kitchen with 12 fronts and a reachable drawer from seed {seed}"),
    })
}
