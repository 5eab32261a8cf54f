//! [`RosRobot`]: ajar's [`Robot`] on a Stretch running `stretch_driver`, over DDS.
//!
//! Every call is synchronous and bounded: it drains the subscriptions it needs, sends at most one
//! goal or request, and polls for the answer until a deadline. A motion that outlives its
//! timeout, a joint state or camera frame older than [`RosSettings::stale_after`], a Ctrl-C
//! (see [`RosRobot::interrupt_flag`]) or any error calls `/stop_the_robot` and returns an error
//! with the reason, so the skill ends its attempt there.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use ros2_client::action::ActionClient;
use ros2_client::action_msgs::GoalStatusEnum;
use ros2_client::{Client, Context, MessageTypeName, Node, Subscription};

use ajar_core::{BasePose, Error, JointState, Result, RgbdFrame};
use ajar_robot::{JointGoal, MoveOutcome, Robot, StretchModel};

use crate::interface::{
    base_pose_from_msg, frame_from_msgs, goal_msg, join, joint_state_from_msg, name,
    outcome_from_result, ros_error, service_mapping, trajectory_action_type, trigger_client,
    Command, ACTION_CLIENT_QOS, CAMERA_QOS, COLOR_IMAGE, COLOR_INFO, DEPTH_IMAGE, HOME, IS_HOMED,
    JOINT_STATES, JOINT_STATE_QOS, LATCHED_QOS, ODOMETRY, POSITION_MODE, ROBOT_DESCRIPTION, STOP,
    STOW, TRAJECTORY_ACTION,
};
use crate::msgs::{
    error_code, time_s, BoolMsg, CameraInfoMsg, FollowJointTrajectoryFeedback,
    FollowJointTrajectoryGoal, FollowJointTrajectoryResult, ImageMsg, JointStateMsg, OdometryMsg,
    StringMsg, TriggerRequest, TriggerResponse,
};
use crate::resume;

/// The trajectory action's client.
type TrajectoryClient = ActionClient<
    FollowJointTrajectoryGoal,
    FollowJointTrajectoryResult,
    FollowJointTrajectoryFeedback,
>;

/// Bounds of the connection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RosSettings {
    /// ROS domain (`ROS_DOMAIN_ID`).
    pub domain_id: u16,
    /// Sensor data older than this (wall clock, since it arrived) is an error that stops the
    /// robot.
    pub stale_after: Duration,
    /// How long to wait for the driver's first messages.
    pub connect_timeout: Duration,
    /// How long to wait for a goal to be accepted or a service to answer.
    pub answer_timeout: Duration,
    /// Motions allowed; off for a dry run (every motion call is then an error, and nothing is
    /// sent).
    pub motion: bool,
}

impl Default for RosSettings {
    fn default() -> Self {
        Self {
            domain_id: std::env::var("ROS_DOMAIN_ID")
                .ok()
                .and_then(|d| d.parse().ok())
                .unwrap_or(0),
            stale_after: Duration::from_millis(500),
            connect_timeout: Duration::from_secs(20),
            answer_timeout: Duration::from_secs(5),
            motion: true,
        }
    }
}

/// The last message of a topic and when it arrived.
struct Latest<T> {
    message: Option<(T, Instant)>,
}

impl<T: serde::de::DeserializeOwned + 'static> Latest<T> {
    fn new() -> Self {
        Self { message: None }
    }

    /// Takes everything waiting; keeps the newest.
    fn drain(&mut self, subscription: &Subscription<T>, topic: &str) -> Result<()> {
        loop {
            match subscription.take() {
                Ok(Some((m, _))) => self.message = Some((m, Instant::now())),
                Ok(None) => return Ok(()),
                Err(e) => return Err(Error::invalid(topic, format!("cannot read: {e}"))),
            }
        }
    }
}

/// A Stretch RE2 driven through `stretch_driver`.
pub struct RosRobot {
    settings: RosSettings,
    // Kept alive: dropping the node or the context ends the participant.
    _context: Context,
    _node: Node,
    joint_states: Subscription<JointStateMsg>,
    odometry: Subscription<OdometryMsg>,
    color: Subscription<ImageMsg>,
    depth: Subscription<ImageMsg>,
    color_info: Subscription<CameraInfoMsg>,
    description: Subscription<StringMsg>,
    homed: Subscription<BoolMsg>,
    trajectory: TrajectoryClient,
    stop_service: Client<TriggerRequest, TriggerResponse>,
    position_mode: Client<TriggerRequest, TriggerResponse>,
    home_service: Client<TriggerRequest, TriggerResponse>,
    stow_service: Client<TriggerRequest, TriggerResponse>,
    latest_joints: Latest<JointStateMsg>,
    latest_odometry: Latest<OdometryMsg>,
    latest_color: Latest<ImageMsg>,
    latest_depth: Latest<ImageMsg>,
    latest_info: Latest<CameraInfoMsg>,
    latest_description: Latest<StringMsg>,
    latest_homed: Latest<BoolMsg>,
    in_position_mode: bool,
    /// When the last motion ended (wall): frames must be newer.
    last_motion_end: Option<Instant>,
    /// The robot's stamp on the first joint state after that motion (s): frames must be taken
    /// no earlier.
    last_motion_end_stamp_s: Option<f64>,
    interrupted: Arc<AtomicBool>,
    /// Goals are checked against this model's joint limits before they are sent.
    model: StretchModel,
    /// The built-in model, whose ranges bound any URDF's.
    builtin: StretchModel,
    /// Goals sent, for the record.
    pub goals_sent: usize,
    /// A fault has stopped the robot since the last goal: a second stop (the skill's, as it
    /// ends the attempt) would only wait again on a driver that may be gone.
    stopped_by_fault: bool,
    /// When a stop was last asked for: the driver may reject a goal sent within 0.2 s of it.
    last_stop: Option<Instant>,
    /// The process's continues-after-a-stop count when it connected: one more means its DDS
    /// participant has gone deaf (see `resume`).
    continues_at_connect: u64,
}

/// The longest base translation one command may ask for (m).
pub(crate) const MAX_TRANSLATION_M: f64 = 2.0;
/// The largest base rotation one command may ask for (rad).
pub(crate) const MAX_ROTATION_RAD: f64 = std::f64::consts::PI;

/// How long a fault waits for the driver to confirm the stop before the attempt ends anyway:
/// a live driver answers in milliseconds; a dead one never does.
const FAULT_STOP_WAIT: Duration = Duration::from_millis(500);

/// How long the stop of a process continued after a stop waits: it goes from a new participant,
/// which must first be discovered by the driver.
const CONTINUED_STOP_WAIT: Duration = Duration::from_secs(3);

/// How often an idempotent service call (stop, mode switch) is sent again while unanswered: a
/// request sent before the service is discovered is lost, and a fault's stop has only
/// [`FAULT_STOP_WAIT`] to arrive.
const RESEND_EVERY: Duration = Duration::from_millis(100);

/// How long after a stop the next goal waits: stretch_driver may reject one within 0.2 s.
const AFTER_STOP_WAIT: Duration = Duration::from_millis(250);

/// How long `prepare` waits for the first `/is_homed` (the driver publishes it with the joint
/// states, at 15-30 Hz).
const HOMED_WAIT: Duration = Duration::from_millis(500);

impl RosRobot {
    /// Joins the ROS graph as node `/ajar` and subscribes to the driver. Fails when the
    /// driver's joint states do not arrive within the connect timeout.
    pub fn connect(settings: RosSettings) -> Result<RosRobot> {
        let continues_at_connect = resume::watch();
        let (context, mut node) = join(settings.domain_id, "ajar")?;
        let topic = |node: &mut Node, full: &str, package: &str, ty: &str, qos| {
            node.create_topic(&name(full)?, MessageTypeName::new(package, ty), qos)
                .map_err(|e| ros_error(&format!("the topic {full}"), e))
        };
        let joint_topic = topic(
            &mut node,
            JOINT_STATES,
            "sensor_msgs",
            "JointState",
            &JOINT_STATE_QOS,
        )?;
        let odom_topic = topic(
            &mut node,
            ODOMETRY,
            "nav_msgs",
            "Odometry",
            &JOINT_STATE_QOS,
        )?;
        let color_topic = topic(&mut node, COLOR_IMAGE, "sensor_msgs", "Image", &CAMERA_QOS)?;
        let depth_topic = topic(&mut node, DEPTH_IMAGE, "sensor_msgs", "Image", &CAMERA_QOS)?;
        let info_topic = topic(
            &mut node,
            COLOR_INFO,
            "sensor_msgs",
            "CameraInfo",
            &CAMERA_QOS,
        )?;
        let description_topic = topic(
            &mut node,
            ROBOT_DESCRIPTION,
            "std_msgs",
            "String",
            &LATCHED_QOS,
        )?;
        let homed_topic = topic(&mut node, IS_HOMED, "std_msgs", "Bool", &JOINT_STATE_QOS)?;
        macro_rules! subscribe {
            ($topic:expr, $full:expr) => {
                node.create_subscription(&$topic, None)
                    .map_err(|e| ros_error(&format!("subscribing to {}", $full), e))?
            };
        }
        let joint_states = subscribe!(joint_topic, JOINT_STATES);
        let odometry = subscribe!(odom_topic, ODOMETRY);
        let color = subscribe!(color_topic, COLOR_IMAGE);
        let depth = subscribe!(depth_topic, DEPTH_IMAGE);
        let color_info = subscribe!(info_topic, COLOR_INFO);
        let description = subscribe!(description_topic, ROBOT_DESCRIPTION);
        let homed = subscribe!(homed_topic, IS_HOMED);
        let trajectory = node
            .create_action_client(
                service_mapping(),
                &name(TRAJECTORY_ACTION)?,
                &trajectory_action_type(),
                ACTION_CLIENT_QOS,
            )
            .map_err(|e| ros_error(&format!("the action client {TRAJECTORY_ACTION}"), e))?;
        let trigger = trigger_client;
        let stop_service = trigger(&mut node, STOP)?;
        let position_mode = trigger(&mut node, POSITION_MODE)?;
        let home_service = trigger(&mut node, HOME)?;
        let stow_service = trigger(&mut node, STOW)?;
        let mut robot = RosRobot {
            settings,
            _context: context,
            _node: node,
            joint_states,
            odometry,
            color,
            depth,
            color_info,
            description,
            homed,
            trajectory,
            stop_service,
            position_mode,
            home_service,
            stow_service,
            latest_joints: Latest::new(),
            latest_odometry: Latest::new(),
            latest_color: Latest::new(),
            latest_depth: Latest::new(),
            latest_info: Latest::new(),
            latest_description: Latest::new(),
            latest_homed: Latest::new(),
            in_position_mode: false,
            last_motion_end: None,
            last_motion_end_stamp_s: None,
            interrupted: Arc::new(AtomicBool::new(false)),
            model: StretchModel::builtin(),
            builtin: StretchModel::builtin(),
            goals_sent: 0,
            stopped_by_fault: false,
            last_stop: None,
            continues_at_connect,
        };
        let deadline = Instant::now() + settings.connect_timeout;
        while robot.latest_joints.message.is_none() {
            robot.pump()?;
            if Instant::now() > deadline {
                return Err(Error::Infeasible {
                    what: "connecting to stretch_driver".into(),
                    why: format!(
                        "no joint states on {JOINT_STATES} within {:.0} s (is the driver running, on ROS_DOMAIN_ID {}?)",
                        settings.connect_timeout.as_secs_f64(),
                        settings.domain_id
                    ),
                });
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        Ok(robot)
    }

    /// Calls `/stop_the_robot` from a node of its own, for when the robot's own connection is
    /// busy or wedged (a second Ctrl-C): waits at most `timeout` for the answer.
    pub fn stop_from_new_node(domain_id: u16, timeout: Duration) -> Result<()> {
        let (_context, mut node) = join(domain_id, "ajar_stop")?;
        let client = trigger_client(&mut node, STOP)?;
        Self::call_trigger(&client, STOP, timeout, true, None)
    }

    /// Checks goals against `model`'s joint limits from now on (the robot's own URDF, once
    /// read; the built-in model until then).
    pub fn set_model(&mut self, model: StretchModel) {
        self.model = model;
    }

    /// Homes the robot (`/home_the_robot`; the joints move).
    pub fn home(&mut self) -> Result<()> {
        self.service_motion(HOME)
    }

    /// Stows the arm (`/stow_the_robot`; the joints move).
    pub fn stow(&mut self) -> Result<()> {
        self.service_motion(STOW)
    }

    fn service_motion(&mut self, service: &str) -> Result<()> {
        self.check_interrupt()?;
        if !self.settings.motion {
            return Err(Error::Infeasible {
                what: format!("calling {service}"),
                why: "a dry run moves nothing".into(),
            });
        }
        let client = if service == HOME {
            &self.home_service
        } else {
            &self.stow_service
        };
        // Homing takes the real robot tens of seconds.
        let answer = Self::call_trigger(
            client,
            service,
            Duration::from_secs(120),
            false,
            Some(&self.interrupted),
        );
        self.last_motion_end = Some(Instant::now());
        match answer {
            Ok(()) => Ok(()),
            Err(e) => self.fail(e),
        }
    }

    /// Refuses a command outside the joint limits or the base's per-command bounds.
    fn check_limits(&self, command: &Command) -> Result<()> {
        let refuse = |why: String| {
            Err(Error::Infeasible {
                what: command.describe(),
                why,
            })
        };
        match command {
            Command::Joints(goals) => {
                for g in goals {
                    // The robot's URDF, within the built-in model's ranges (a URDF without
                    // limits must not lift them).
                    let joint = self.model.joint(g.joint);
                    let builtin = self.builtin.joint(g.joint).limits;
                    let (lower, upper) = (
                        joint.limits.lower.max(builtin.lower),
                        joint.limits.upper.min(builtin.upper),
                    );
                    if !g.position.is_finite() || !(lower..=upper).contains(&g.position) {
                        return refuse(format!(
                            "{} = {} is outside its limits [{lower}, {upper}]: not sent",
                            g.joint.name(),
                            g.position,
                        ));
                    }
                    let motion = g.joint.motion_limits();
                    if let Some(v) = g.velocity {
                        if !v.is_finite() || v <= 0.0 || v > motion.max_velocity {
                            return refuse(format!(
                                "{} at {v} is outside its speeds (0, {}]: not sent",
                                g.joint.name(),
                                motion.max_velocity
                            ));
                        }
                    }
                    if let Some((lo, hi)) = g.contact_effort_pct {
                        let Some(contact) = motion.contact_effort_pct else {
                            return refuse(format!(
                                "{} has no guarded mode: not sent",
                                g.joint.name()
                            ));
                        };
                        // stretch_driver takes one threshold a joint, for both directions.
                        let symmetric = (lo + hi).abs() < 1e-9;
                        if !(lo.is_finite() && hi.is_finite() && symmetric && hi > 0.0)
                            || hi > contact.max.1
                            || lo < contact.max.0
                        {
                            return refuse(format!(
                                "{} contact thresholds ({lo}, {hi}) must be -t, t with 0 < t <= {}: not sent",
                                g.joint.name(),
                                contact.max.1.min(-contact.max.0)
                            ));
                        }
                    }
                }
                Ok(())
            }
            Command::Translate(d) if !d.is_finite() || d.abs() > MAX_TRANSLATION_M => refuse(
                format!("a base translation of {d} m is beyond {MAX_TRANSLATION_M} m: not sent"),
            ),
            Command::Rotate(a) if !a.is_finite() || a.abs() > MAX_ROTATION_RAD => refuse(format!(
                "a base rotation of {a} rad is beyond {MAX_ROTATION_RAD:.2} rad: not sent"
            )),
            _ => Ok(()),
        }
    }

    /// Set it (from a Ctrl-C handler) to stop the robot and end what runs.
    pub fn interrupt_flag(&self) -> Arc<AtomicBool> {
        self.interrupted.clone()
    }

    fn pump(&mut self) -> Result<()> {
        self.latest_joints.drain(&self.joint_states, JOINT_STATES)?;
        self.latest_odometry.drain(&self.odometry, ODOMETRY)?;
        self.latest_color.drain(&self.color, COLOR_IMAGE)?;
        self.latest_depth.drain(&self.depth, DEPTH_IMAGE)?;
        self.latest_info.drain(&self.color_info, COLOR_INFO)?;
        self.latest_homed.drain(&self.homed, IS_HOMED)?;
        self.latest_description
            .drain(&self.description, ROBOT_DESCRIPTION)
    }

    /// The robot's URDF as `/robot_description` published it (its calibrated model), if it
    /// arrived within `wait`.
    pub fn robot_description(&mut self, wait: Duration) -> Result<Option<String>> {
        let deadline = Instant::now() + wait;
        loop {
            self.pump()?;
            if let Some((m, _)) = &self.latest_description.message {
                return Ok(Some(m.data.clone()));
            }
            if Instant::now() > deadline {
                return Ok(None);
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Stops the robot and returns `error` as the robot's fault, saying whether the driver
    /// confirmed the stop. The stop is waited for at most [`FAULT_STOP_WAIT`]: a driver that
    /// has gone (its joint states stopped) will not answer, and the attempt must end now.
    fn fail<T>(&mut self, error: Error) -> Result<T> {
        if error.is_robot() {
            return Err(error);
        }
        // A fault met after a stop of this process (a topic gone stale while it was stopped) is
        // the stop's: the continue may be counted a moment after this thread ran on.
        let error = if self.continued() {
            continued_error(Some(&error))
        } else {
            error
        };
        self.stop_and_report(error)
    }

    /// Stops the robot and returns `error` as the robot's fault (see [`Self::fail`]).
    fn stop_and_report<T>(&mut self, error: Error) -> Result<T> {
        self.stopped_by_fault = true;
        self.last_stop = Some(Instant::now());
        // A participant deafened by a stop of this process cannot reach the driver: a new one can.
        let result = if self.continued() {
            Self::stop_from_new_node(self.settings.domain_id, CONTINUED_STOP_WAIT)
        } else {
            Self::call_trigger(&self.stop_service, STOP, FAULT_STOP_WAIT, true, None)
        };
        let stop = match result {
            Ok(()) => "the driver confirmed the stop".to_string(),
            Err(e) => format!("the stop was NOT confirmed ({e})"),
        };
        Err(Error::Infeasible {
            what: error.to_string(),
            why: stop,
        }
        .of_robot())
    }

    fn check_interrupt(&mut self) -> Result<()> {
        if self.interrupted.load(Ordering::SeqCst) {
            return self.fail(Error::Infeasible {
                what: "the attempt".into(),
                why: "interrupted (Ctrl-C)".into(),
            });
        }
        if self.continued() {
            // The robot ran on unwatched while this process was stopped.
            return self.stop_and_report(continued_error(None));
        }
        Ok(())
    }

    /// Whether this process has been stopped and continued since it connected.
    fn continued(&self) -> bool {
        resume::continues() != self.continues_at_connect
    }

    /// The newest message of `topic` (kept in `latest`), checked fresh and converted; a stale,
    /// missing or malformed one stops the robot.
    fn read_latest<T, U>(
        &mut self,
        topic: &str,
        latest: fn(&Self) -> &Latest<T>,
        convert: fn(&T) -> Result<U>,
    ) -> Result<U> {
        self.check_interrupt()?;
        self.pump()?;
        let arrived = latest(self).message.as_ref().map(|(_, t)| *t);
        self.fresh(topic, arrived)?;
        match latest(self).message.as_ref().map(|(m, _)| convert(m)) {
            Some(Ok(value)) => Ok(value),
            Some(Err(e)) => self.fail(e),
            None => self.fail(Error::invalid(topic, "no message has arrived")),
        }
    }

    fn fresh(&mut self, topic: &str, arrived: Option<Instant>) -> Result<()> {
        let limit = self.settings.stale_after;
        match arrived {
            None => self.fail(Error::invalid(topic, "no message has arrived")),
            Some(t) if t.elapsed() > limit => self.fail(Error::invalid(
                topic,
                format!(
                    "the last message is {:.2} s old (limit {:.2} s)",
                    t.elapsed().as_secs_f64(),
                    limit.as_secs_f64()
                ),
            )),
            Some(_) => Ok(()),
        }
    }

    /// Calls a `Trigger` service and waits at most `timeout` for its answer. `idempotent` ones
    /// (stop, mode switches) are asked again every [`RESEND_EVERY`], since a request sent before the
    /// service was discovered is lost; home and stow, which move the robot, are asked once.
    /// `interrupted` ends the wait (not for the stop, which is what an interrupt calls).
    fn call_trigger(
        client: &Client<TriggerRequest, TriggerResponse>,
        service: &str,
        timeout: Duration,
        idempotent: bool,
        interrupted: Option<&AtomicBool>,
    ) -> Result<()> {
        let send = || {
            client
                .send_request(TriggerRequest::default())
                .map_err(|e| ros_error(&format!("calling {service}"), format!("{e:?}")))
        };
        let mut ids = vec![send()?];
        let mut sent = Instant::now();
        let deadline = Instant::now() + timeout;
        loop {
            if idempotent && sent.elapsed() > RESEND_EVERY {
                ids.push(send()?);
                sent = Instant::now();
            }
            match client.receive_response() {
                Ok(Some((rid, r))) if ids.contains(&rid) => {
                    return if r.success {
                        Ok(())
                    } else {
                        Err(Error::Infeasible {
                            what: format!("calling {service}"),
                            why: format!("the driver refused: {}", r.message),
                        })
                    };
                }
                Ok(_) => {}
                Err(e) => return Err(ros_error(&format!("calling {service}"), e)),
            }
            if Instant::now() > deadline {
                return Err(Error::Infeasible {
                    what: format!("calling {service}"),
                    why: format!("no answer within {:.1} s", timeout.as_secs_f64()),
                });
            }
            if interrupted.is_some_and(|i| i.load(Ordering::SeqCst)) {
                return Err(Error::Infeasible {
                    what: format!("calling {service}"),
                    why: "interrupted (Ctrl-C) before the driver answered".into(),
                });
            }
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    fn call_stop(&mut self) -> Result<()> {
        self.last_stop = Some(Instant::now());
        Self::call_trigger(
            &self.stop_service,
            STOP,
            self.settings.answer_timeout,
            true,
            None,
        )
    }

    /// Calls `/switch_to_position_mode` (base goals and, on a driver left in navigation mode,
    /// every joint goal need it).
    fn switch_to_position_mode(&mut self) -> Result<()> {
        if let Err(e) = Self::call_trigger(
            &self.position_mode,
            POSITION_MODE,
            self.settings.answer_timeout,
            true,
            Some(&self.interrupted),
        ) {
            return self.fail(e);
        }
        self.in_position_mode = true;
        Ok(())
    }

    /// Sends `command` and waits for the driver's answer: the goal's id once accepted, `None`
    /// when rejected; any other end stops the robot.
    fn send_and_await_acceptance(
        &mut self,
        command: &Command,
        timeout: Duration,
    ) -> Result<Option<ros2_client::action_msgs::GoalId>> {
        let (request, goal_id) = match self.trajectory.send_goal(goal_msg(command, timeout)) {
            Ok(x) => x,
            Err(e) => {
                return self.fail(ros_error(
                    &format!("sending {TRAJECTORY_ACTION}"),
                    format!("{e:?}"),
                ))
            }
        };
        self.goals_sent += 1;
        self.stopped_by_fault = false;
        let answer = Instant::now() + self.settings.answer_timeout;
        loop {
            match self.trajectory.receive_goal_response(request) {
                Ok(Some(r)) if r.accepted => return Ok(Some(goal_id)),
                Ok(Some(_)) => return Ok(None),
                Ok(None) => {}
                Err(e) => return self.fail(ros_error(&command.describe(), e)),
            }
            if Instant::now() > answer {
                return self.fail(Error::Infeasible {
                    what: command.describe(),
                    why: format!(
                        "the driver did not accept the goal within {:.1} s",
                        self.settings.answer_timeout.as_secs_f64()
                    ),
                });
            }
            self.check_interrupt()?;
            std::thread::sleep(Duration::from_micros(200));
        }
    }

    /// Sends one goal and waits for its outcome, at most `timeout` plus the answer timeout.
    fn run_command(&mut self, command: Command, timeout: Duration) -> Result<MoveOutcome> {
        self.check_interrupt()?;
        if !self.settings.motion {
            return Err(Error::Infeasible {
                what: command.describe(),
                why: "a dry run moves nothing".into(),
            });
        }
        self.check_limits(&command)?;
        if matches!(command, Command::Translate(_) | Command::Rotate(_)) && !self.in_position_mode {
            self.switch_to_position_mode()?;
        }
        // A goal sent within 0.2 s of a stop may be rejected: let that time pass first.
        if let Some(wait) = self
            .last_stop
            .and_then(|t| AFTER_STOP_WAIT.checked_sub(t.elapsed()))
        {
            std::thread::sleep(wait);
        }
        // A rejected goal is sent once more after the post-stop window: someone else's stop
        // (another node, the runstop) may have just happened. A goal the driver cannot take is
        // rejected again, and that ends the attempt.
        let mut tries = 0;
        let goal_id = loop {
            tries += 1;
            match self.send_and_await_acceptance(&command, timeout)? {
                Some(goal_id) => break goal_id,
                None if tries < 2 => std::thread::sleep(AFTER_STOP_WAIT),
                None => {
                    return self.fail(Error::Infeasible {
                        what: command.describe(),
                        why: "the driver rejected the goal (twice, 0.25 s apart)".into(),
                    })
                }
            }
        };
        let result_request = match self.trajectory.request_result(goal_id) {
            Ok(r) => r,
            Err(e) => return self.fail(ros_error(&command.describe(), format!("{e:?}"))),
        };
        let deadline = Instant::now() + timeout + self.settings.answer_timeout;
        let (status, result) = loop {
            match self.trajectory.receive_result(result_request) {
                Ok(Some(answer)) => break answer,
                Ok(None) => {}
                Err(e) => return self.fail(ros_error(&command.describe(), e)),
            }
            if let Err(e) = self.pump() {
                return self.fail(e);
            }
            let arrived = self.latest_joints.message.as_ref().map(|(_, t)| *t);
            self.fresh(JOINT_STATES, arrived)?;
            if Instant::now() > deadline {
                // The goal may still be running: stop it, and say so if the stop fails.
                self.call_stop()?;
                self.last_motion_end = Some(Instant::now());
                return Ok(MoveOutcome::Timeout);
            }
            self.check_interrupt()?;
            std::thread::sleep(Duration::from_micros(200));
        };
        let end = Instant::now();
        self.last_motion_end = Some(end);
        // The state after the motion: wait for a joint state published after the result.
        let deadline = end + self.settings.stale_after;
        loop {
            self.pump()?;
            if let Some((m, _)) = self
                .latest_joints
                .message
                .as_ref()
                .filter(|(_, t)| *t > end)
            {
                self.last_motion_end_stamp_s = Some(time_s(&m.header.stamp));
                break;
            }
            if Instant::now() > deadline {
                return self.fail(Error::invalid(
                    JOINT_STATES,
                    "no joint state after the motion ended",
                ));
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        // A goal pre-empted or stopped by someone else (a runstop, another node) ends aborted
        // or cancelled with code 0: no motion of ajar's finished, whatever the code says. A
        // contact also ends a goal aborted, with code 100, and the driver's fixed 10 s with -4
        // (a timeout the skill judges, as when fingers close on a handle).
        let ended_by_contact_or_time = matches!(
            result.error_code,
            error_code::CONTACT | error_code::PATH_TOLERANCE_VIOLATED
        );
        if status != GoalStatusEnum::Succeeded && !ended_by_contact_or_time {
            return self.fail(Error::Infeasible {
                what: command.describe(),
                why: format!(
                    "the driver ended the goal {status:?} (error code {}: {})",
                    result.error_code,
                    result.error_string.trim()
                ),
            });
        }
        let state = self
            .latest_joints
            .message
            .as_ref()
            .and_then(|(m, _)| joint_state_from_msg(m).ok());
        match outcome_from_result(&result, &command, |joint| {
            state
                .as_ref()
                .and_then(|s| s.effort_of(joint))
                .unwrap_or(0.0)
        }) {
            Ok(o) => Ok(o),
            Err(e) => self.fail(e),
        }
    }
}

impl Robot for RosRobot {
    fn joint_state(&mut self) -> Result<JointState> {
        self.read_latest(JOINT_STATES, |r| &r.latest_joints, joint_state_from_msg)
    }

    fn camera_frame(&mut self) -> Result<RgbdFrame> {
        self.check_interrupt()?;
        // A frame taken after the last motion ended, colour and depth of one moment. The first
        // frames of a session may take as long as connecting did (large messages, and the
        // camera's publishers found after the driver's).
        let first = self.latest_color.message.is_none() || self.latest_depth.message.is_none();
        let wait = if first {
            self.settings.connect_timeout
        } else {
            self.settings.answer_timeout
        };
        let deadline = Instant::now() + wait;
        loop {
            self.pump()?;
            // Arrived after the motion ended, recently, and taken (by the robot's clock) no
            // earlier than the first joint state after it: a frame taken during the motion
            // that arrives late would place the handle where it no longer is.
            let after = self.last_motion_end;
            let taken_after = self.last_motion_end_stamp_s;
            let limit = self.settings.stale_after;
            // A camera stamping by another clock (hardware time) cannot be compared: seconds
            // apart, only arrival counts.
            let newer = |t: &Instant, stamp_s: f64| {
                after.is_none_or(|a| *t > a)
                    && t.elapsed() <= limit
                    && taken_after.is_none_or(|s| stamp_s >= s || (stamp_s - s).abs() > 5.0)
            };
            if let (Some((c, tc)), Some((d, td))) =
                (&self.latest_color.message, &self.latest_depth.message)
            {
                let (color_s, depth_s) = (time_s(&c.header.stamp), time_s(&d.header.stamp));
                let same_moment = (color_s - depth_s).abs() <= 0.1;
                if newer(tc, color_s) && newer(td, depth_s) && same_moment {
                    match &self.latest_info.message {
                        Some((info, _)) => {
                            let frame = frame_from_msgs(c, d, info);
                            return match frame {
                                Ok(f) => Ok(f),
                                Err(e) => self.fail(e),
                            };
                        }
                        // camera_info's publisher may be found after the images' (DDS
                        // discovery has no order): wait for it until the deadline.
                        None if Instant::now() > deadline => {
                            return self.fail(Error::invalid(
                                COLOR_INFO,
                                "images arrive but no camera_info: ajar needs the intrinsics",
                            ));
                        }
                        None => {}
                    }
                }
            }
            if Instant::now() > deadline {
                let missing = match (&self.latest_color.message, &self.latest_depth.message) {
                    (None, _) => COLOR_IMAGE,
                    (_, None) => DEPTH_IMAGE,
                    _ => "fresh colour and depth of one moment",
                };
                return self.fail(Error::invalid(
                    missing,
                    format!(
                        "nothing new within {:.1} s of the last motion",
                        wait.as_secs_f64()
                    ),
                ));
            }
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    fn move_joints(&mut self, goals: &[JointGoal], timeout: Duration) -> Result<MoveOutcome> {
        self.run_command(Command::Joints(goals.to_vec()), timeout)
    }

    fn translate_base(&mut self, distance_m: f64, timeout: Duration) -> Result<MoveOutcome> {
        self.run_command(Command::Translate(distance_m), timeout)
    }

    fn rotate_base(&mut self, angle_rad: f64, timeout: Duration) -> Result<MoveOutcome> {
        self.run_command(Command::Rotate(angle_rad), timeout)
    }

    fn base_odometry(&mut self) -> Result<BasePose> {
        self.read_latest(ODOMETRY, |r| &r.latest_odometry, base_pose_from_msg)
    }

    fn stop(&mut self) -> Result<()> {
        if self.stopped_by_fault {
            return Ok(());
        }
        self.call_stop()
    }

    fn prepare(&mut self) -> Result<()> {
        // The driver keeps its mode across sessions and refuses joint goals in navigation mode
        // (-100), so the first head look would fail: switch before anything moves.
        self.check_interrupt()?;
        self.switch_to_position_mode()?;
        // An unhomed Stretch accepts lift and arm goals and never moves them: each would time
        // out. stretch_driver says so on /is_homed; a driver that does not publish it is
        // trusted.
        if self.is_homed() == Some(false) {
            return self.fail(Error::Infeasible {
                what: "preparing the robot".into(),
                why: format!(
                    "it is not homed ({IS_HOMED} is false): lift and arm would not move; home it \
                     first (/home_the_robot, or stretch_robot_home.py)"
                ),
            });
        }
        Ok(())
    }

    fn is_homed(&mut self) -> Option<bool> {
        // Published with the joint states: wait a few of their periods for the first one.
        let deadline = Instant::now() + HOMED_WAIT;
        loop {
            if self.pump().is_err() {
                return None;
            }
            if let Some((m, _)) = &self.latest_homed.message {
                return Some(m.data);
            }
            if Instant::now() > deadline {
                return None;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    fn home(&mut self) -> Result<()> {
        RosRobot::home(self)
    }

    fn clock_s(&mut self) -> Option<f64> {
        let _ = self.pump();
        self.latest_joints
            .message
            .as_ref()
            .map(|(m, _)| time_s(&m.header.stamp))
    }
}

/// The fault of an attempt whose process was stopped and continued, with the symptom it was
/// first seen as, if any.
fn continued_error(seen: Option<&Error>) -> Error {
    let why = "this process was stopped (Ctrl-Z or SIGSTOP) and continued: its DDS participant \
               ended with the stop and no longer hears the robot";
    Error::Infeasible {
        what: "the attempt".into(),
        why: match seen {
            Some(e) => format!("{why} (first seen as: {e})"),
            None => why.into(),
        },
    }
}
