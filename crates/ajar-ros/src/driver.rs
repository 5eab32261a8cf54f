//! stretch_driver's interface served from any [`Robot`]: joint states, odometry, colour, depth
//! and camera info published; FollowJointTrajectory goals (joints with contact thresholds, base
//! translate and rotate in position mode) run on the robot; the mode, stop, home and stow
//! services answered. `ajar sim-driver` serves the simulator this way, so the ROS path runs
//! without a robot, and other ROS tools can be tested against ajar's simulator.
//!
//! One thread does everything in turn: a goal runs to its end before the next message is read
//! (the simulator runs faster than real time, so a motion takes milliseconds of wall time).
//! Camera frames are rendered only when the robot has moved since the last one (a goal ran, or
//! a joint or the base is elsewhere than at the last frame: joints settle after a goal ends),
//! at most every `camera_period`, so a client waiting for a frame newer than its last motion
//! gets one of the robot at rest. Rendering shares the machine with the client (a real camera
//! has its own hardware), so a new frame also waits twice as long as the last one took to
//! render: rendering takes at most a third of the driver's time, which matters in a debug build
//! on two cores, where a frame takes a large part of a second.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ros2_client::action::{ActionServer, GetResultResponse, SendGoalRequest, SendGoalResponse};
use ros2_client::action_msgs::{GoalId, GoalInfo, GoalStatus, GoalStatusArray, GoalStatusEnum};
use ros2_client::{Context, MessageTypeName, Node, Publisher, RmwRequestId, Server};
use serde::Serialize;

use ajar_core::{Error, Result};
use ajar_robot::{DriverJoint, JointGoal, MoveOutcome, Robot};

use crate::interface::{
    camera_info_msg, command_from_goal, driver_joint_state, goal_timeout, image_msgs, join,
    joint_state_msg, name, odometry_msg, result_msg, ros_error, service_mapping,
    trajectory_action_type, trigger_server, Command, ACTION_SERVER_QOS, CAMERA_QOS, COLOR_IMAGE,
    COLOR_INFO, DEPTH_IMAGE, DEPTH_INFO, HOME, IS_HOMED, JOINT_STATES, JOINT_STATE_QOS,
    LATCHED_QOS, NAVIGATION_MODE, ODOMETRY, POSITION_MODE, ROBOT_DESCRIPTION, STOP, STOW,
    TRAJECTORY_ACTION,
};
use crate::msgs::{
    error_code, BoolMsg, CameraInfoMsg, FollowJointTrajectoryFeedback, FollowJointTrajectoryGoal,
    FollowJointTrajectoryResult, ImageMsg, JointStateMsg, OdometryMsg, StringMsg, TriggerRequest,
    TriggerResponse,
};
use crate::resume;

/// How the driver runs.
#[derive(Debug, Clone)]
pub struct DriverSettings {
    /// ROS domain.
    pub domain_id: u16,
    /// Joint states and odometry every this often.
    pub state_period: Duration,
    /// Camera frames at most this often.
    pub camera_period: Duration,
    /// Timeout of a goal that carries none.
    pub default_timeout: Duration,
    /// Stop serving after this long without a goal or a service call (`None`: never).
    pub idle_exit: Option<Duration>,
    /// Stop serving after this long in all (`None`: never).
    pub max_duration: Option<Duration>,
    /// Published latched on `/robot_description`.
    pub robot_description: Option<String>,
    /// Start in position mode, as stretch_driver does unless told otherwise; off: in navigation
    /// mode (a driver left so by an earlier session), where joint goals abort with -100 until
    /// `/switch_to_position_mode`.
    pub start_in_position_mode: bool,
}

impl Default for DriverSettings {
    fn default() -> Self {
        Self {
            domain_id: 0,
            state_period: Duration::from_millis(20),
            camera_period: Duration::from_millis(100),
            default_timeout: Duration::from_secs(30),
            idle_exit: None,
            max_duration: None,
            start_in_position_mode: true,
            robot_description: None,
        }
    }
}

/// What the driver did.
#[derive(Debug, Clone, Default, Serialize)]
pub struct DriverReport {
    /// Motion goals accepted and run.
    pub motion_goals: usize,
    /// Goals refused (malformed, or a base motion outside position mode).
    pub rejected_goals: usize,
    /// Service calls by service.
    pub service_calls: BTreeMap<String, usize>,
    /// Camera frames rendered.
    pub frames: usize,
    /// Each goal: what it asked and how it ended.
    pub log: Vec<String>,
    /// Times the process was stopped and continued, each served by a new DDS participant.
    pub reconnections: usize,
    /// Why serving stopped.
    pub ended: String,
    /// Wall time served (s).
    pub wall_s: f64,
}

type TriggerServer = Server<TriggerRequest, TriggerResponse>;

struct Endpoints {
    joint_states: Publisher<JointStateMsg>,
    odometry: Publisher<OdometryMsg>,
    color: Publisher<ImageMsg>,
    depth: Publisher<ImageMsg>,
    color_info: Publisher<CameraInfoMsg>,
    depth_info: Publisher<CameraInfoMsg>,
    description: Publisher<StringMsg>,
    is_homed: Publisher<BoolMsg>,
    trajectory: ActionServer<
        FollowJointTrajectoryGoal,
        FollowJointTrajectoryResult,
        FollowJointTrajectoryFeedback,
    >,
    services: Vec<(&'static str, TriggerServer)>,
}

fn endpoints(node: &mut Node) -> Result<Endpoints> {
    let topic = |node: &mut Node, full: &str, package: &str, ty: &str, qos| {
        node.create_topic(&name(full)?, MessageTypeName::new(package, ty), qos)
            .map_err(|e| ros_error(&format!("the topic {full}"), e))
    };
    macro_rules! publisher {
        ($full:expr, $package:expr, $ty:expr, $qos:expr) => {{
            let t = topic(node, $full, $package, $ty, $qos)?;
            node.create_publisher(&t, None)
                .map_err(|e| ros_error(&format!("publishing {}", $full), e))?
        }};
    }
    let joint_states = publisher!(JOINT_STATES, "sensor_msgs", "JointState", &JOINT_STATE_QOS);
    let odometry = publisher!(ODOMETRY, "nav_msgs", "Odometry", &JOINT_STATE_QOS);
    let color = publisher!(COLOR_IMAGE, "sensor_msgs", "Image", &CAMERA_QOS);
    let depth = publisher!(DEPTH_IMAGE, "sensor_msgs", "Image", &CAMERA_QOS);
    let color_info = publisher!(COLOR_INFO, "sensor_msgs", "CameraInfo", &CAMERA_QOS);
    let depth_info = publisher!(DEPTH_INFO, "sensor_msgs", "CameraInfo", &CAMERA_QOS);
    let description = publisher!(ROBOT_DESCRIPTION, "std_msgs", "String", &LATCHED_QOS);
    let is_homed = publisher!(IS_HOMED, "std_msgs", "Bool", &JOINT_STATE_QOS);
    let trajectory = node
        .create_action_server(
            service_mapping(),
            &name(TRAJECTORY_ACTION)?,
            &trajectory_action_type(),
            ACTION_SERVER_QOS,
        )
        .map_err(|e| ros_error(&format!("the action server {TRAJECTORY_ACTION}"), e))?;
    let mut services = Vec::new();
    for full in [STOP, POSITION_MODE, NAVIGATION_MODE, HOME, STOW] {
        services.push((full, trigger_server(node, full)?));
    }
    Ok(Endpoints {
        joint_states,
        odometry,
        color,
        depth,
        color_info,
        depth_info,
        description,
        is_homed,
        trajectory,
        services,
    })
}

/// The arm stowed, as stretch_driver's `/stow_the_robot` leaves it.
fn stow_goals() -> Vec<JointGoal> {
    vec![
        JointGoal::to(DriverJoint::Arm, 0.0),
        JointGoal::to(DriverJoint::Lift, 0.2),
        JointGoal::to(DriverJoint::WristYaw, 3.0),
        JointGoal::to(DriverJoint::WristPitch, -0.5),
        JointGoal::to(DriverJoint::WristRoll, 0.0),
    ]
}

/// Serves `robot` until `stop` is set, or an idle or total limit passes.
pub fn serve<R: Robot>(
    robot: &mut R,
    settings: &DriverSettings,
    stop: &AtomicBool,
) -> Result<DriverReport> {
    let mut continues_seen = resume::watch();
    let (mut participant, ends) = connect(settings)?;
    let start = Instant::now();
    let mut serving = Serving::new(ends, settings);
    // Between goals the robot's time passes with the wall's: a goal reported done within its
    // tolerance leaves the motors running (the driver model), and they go on while idle. The
    // loop's own work (rendering, publishing) is not counted; time is handed over in pieces of
    // at least 20 ms so that a simulated robot's steps are not rounded away.
    let mut owed = Duration::ZERO;
    let mut last_tick = Instant::now();
    loop {
        if let Some(ended) = serving.end_reason(stop, start) {
            serving.report.ended = ended.into();
            break;
        }
        let continues = resume::continues();
        if continues != continues_seen {
            // Stopped and continued: RustDDS's threads ended on the EINTR (see `resume`), so
            // the old participant hears nothing; clients find the new one by discovery.
            continues_seen = continues;
            let (new_participant, new_ends) = connect(settings)?;
            // The old endpoints go first, then the participant they were made on.
            serving.ends = new_ends;
            drop(std::mem::replace(&mut participant, new_participant));
            // Requests of the old participant's clients cannot be answered on the new one.
            serving.waiting.clear();
            serving.report.reconnections += 1;
            serving
                .report
                .log
                .push("continued after a stop: a new DDS participant serves".into());
        }
        owed += last_tick.elapsed();
        if owed >= IDLE_TIME_PIECE {
            robot.wait(owed)?;
            owed = Duration::ZERO;
        }
        let mut busy = serving.run_goals(robot)?;
        busy |= serving.answer_result_requests()?;
        busy |= serving.answer_services(robot)?;
        if serving.last_state.elapsed() >= settings.state_period {
            serving.publish_state(robot)?;
            serving.last_state = Instant::now();
        }
        serving.publish_camera(robot)?;
        last_tick = Instant::now();
        if !busy {
            std::thread::sleep(Duration::from_micros(500));
        }
    }
    let mut report = serving.report;
    report.wall_s = start.elapsed().as_secs_f64();
    Ok(report)
}

/// What the camera's view depends on: every joint position and the base's odometry.
fn state_signature<R: Robot>(robot: &mut R) -> Result<Vec<f64>> {
    let mut state = robot.joint_state()?.position;
    let odometry = robot.base_odometry()?;
    state.extend([odometry.x, odometry.y, odometry.yaw]);
    Ok(state)
}

/// Joins the graph as `stretch_driver` and opens its endpoints, publishing the URDF if there is
/// one. The context and node are returned to be kept alive beside the endpoints.
fn connect(settings: &DriverSettings) -> Result<((Context, Node), Endpoints)> {
    let (context, mut node) = join(settings.domain_id, "stretch_driver")?;
    let ends = endpoints(&mut node)?;
    if let Some(urdf) = &settings.robot_description {
        ends.description
            .publish(StringMsg { data: urdf.clone() })
            .map_err(|e| ros_error(&format!("publishing {ROBOT_DESCRIPTION}"), format!("{e:?}")))?;
    }
    Ok(((context, node), ends))
}

/// How long after `/stop_the_robot` goals are rejected.
const REJECT_AFTER_STOP: Duration = Duration::from_millis(200);

/// The least time handed to the robot at once while idle.
const IDLE_TIME_PIECE: Duration = Duration::from_millis(20);

/// A goal that has ended: its id, final status and result.
type FinishedGoal = (GoalId, GoalStatusEnum, FollowJointTrajectoryResult);

/// What the driver keeps from one round of its loop to the next.
struct Serving<'s> {
    ends: Endpoints,
    settings: &'s DriverSettings,
    report: DriverReport,
    last_activity: Instant,
    /// When `/stop_the_robot` was last called: a goal soon after it is rejected.
    last_stop: Option<Instant>,
    last_state: Instant,
    last_frame: Option<Instant>,
    /// Whether the robot may have moved since the last rendered frame.
    moved: bool,
    /// Joint positions and odometry when the last frame was rendered.
    rendered_state: Option<Vec<f64>>,
    /// The last rendered frame, as published.
    cached: Option<(ImageMsg, ImageMsg, CameraInfoMsg)>,
    /// When the last frame was rendered, and how long that took.
    last_render: Option<(Instant, Duration)>,
    position_mode: bool,
    /// Finished goals whose result nobody has asked for yet (few: one goal runs at a time).
    results: Vec<FinishedGoal>,
    /// Result requests whose goal has no result yet.
    waiting: Vec<(RmwRequestId, GoalId)>,
    statuses: Vec<GoalStatus>,
}

impl<'s> Serving<'s> {
    fn new(ends: Endpoints, settings: &'s DriverSettings) -> Self {
        Self {
            ends,
            settings,
            report: DriverReport::default(),
            last_activity: Instant::now(),
            last_stop: None,
            last_state: Instant::now() - settings.state_period,
            last_frame: None,
            moved: true,
            rendered_state: None,
            cached: None,
            last_render: None,
            position_mode: settings.start_in_position_mode,
            results: Vec::new(),
            waiting: Vec::new(),
            statuses: Vec::new(),
        }
    }

    /// Why serving should stop now, if it should.
    fn end_reason(&self, stop: &AtomicBool, start: Instant) -> Option<&'static str> {
        if stop.load(Ordering::SeqCst) {
            return Some("stopped (signal)");
        }
        if self
            .settings
            .max_duration
            .is_some_and(|d| start.elapsed() > d)
        {
            return Some("reached --max-seconds");
        }
        if self
            .settings
            .idle_exit
            .is_some_and(|d| self.last_activity.elapsed() > d)
        {
            return Some("idle");
        }
        None
    }

    /// Joint states and odometry, now.
    fn publish_state<R: Robot>(&self, robot: &mut R) -> Result<()> {
        let state = robot.joint_state()?;
        self.ends
            .joint_states
            .publish(joint_state_msg(&driver_joint_state(&state)))
            .map_err(|e| ros_error(&format!("publishing {JOINT_STATES}"), format!("{e:?}")))?;
        let pose = robot.base_odometry()?;
        self.ends
            .odometry
            .publish(odometry_msg(&pose, state.stamp_s))
            .map_err(|e| ros_error(&format!("publishing {ODOMETRY}"), format!("{e:?}")))?;
        // stretch_driver publishes /is_homed at its state rate; a robot that cannot say is homed.
        let homed = robot.is_homed().unwrap_or(true);
        self.ends
            .is_homed
            .publish(BoolMsg { data: homed })
            .map_err(|e| ros_error(&format!("publishing {IS_HOMED}"), format!("{e:?}")))?;
        Ok(())
    }

    /// Goals: validate, accept, run to the end, keep the result for its request. Returns whether
    /// any goal came.
    fn run_goals<R: Robot>(&mut self, robot: &mut R) -> Result<bool> {
        let mut busy = false;
        while let Some((request, sent)) = self
            .ends
            .trajectory
            .receive_goal()
            .map_err(|e| ros_error(&format!("reading {TRAJECTORY_ACTION} goals"), e))?
        {
            busy = true;
            self.last_activity = Instant::now();
            self.run_goal(robot, request, sent)?;
        }
        Ok(busy)
    }

    /// One goal: answered (accepted or refused), then, if accepted, run and its status sent.
    fn run_goal<R: Robot>(
        &mut self,
        robot: &mut R,
        request: RmwRequestId,
        sent: SendGoalRequest<FollowJointTrajectoryGoal>,
    ) -> Result<()> {
        let stamp = ros2_client::builtin_interfaces::Time::now();
        let position_mode = self.position_mode;
        let just_stopped = self
            .last_stop
            .is_some_and(|t| t.elapsed() < REJECT_AFTER_STOP);
        let command = command_from_goal(&sent.goal).and_then(|c| match c {
            // stretch_driver's trajectory server may refuse a goal that comes within 0.2 s of
            // /stop_the_robot (issue 17's reading of stretch_core); a client must wait.
            _ if just_stopped => Err(Error::invalid(
                TRAJECTORY_ACTION,
                "a goal within 0.2 s of /stop_the_robot is rejected",
            )),
            Command::Translate(_) | Command::Rotate(_) if !position_mode => Err(Error::invalid(
                TRAJECTORY_ACTION,
                "base motions need position mode (call /switch_to_position_mode)",
            )),
            c => Ok(c),
        });
        let accepted = command.is_ok();
        self.ends
            .trajectory
            .send_goal_response(request, SendGoalResponse { accepted, stamp })
            .map_err(|e| {
                ros_error(
                    &format!("answering a {TRAJECTORY_ACTION} goal"),
                    format!("{e:?}"),
                )
            })?;
        let command = match command {
            Ok(c) => c,
            Err(e) => {
                self.report.rejected_goals += 1;
                self.report.log.push(format!("rejected: {e}"));
                return Ok(());
            }
        };
        self.report.motion_goals += 1;
        let timeout = goal_timeout(&sent.goal).unwrap_or(self.settings.default_timeout);
        // stretch_driver aborts joint goals in navigation mode (-100).
        let refused_in_navigation = matches!(command, Command::Joints(_)) && !self.position_mode;
        let outcome = match &command {
            Command::Joints(_) if refused_in_navigation => Err(Error::invalid(
                TRAJECTORY_ACTION,
                "in navigation mode, joint goals are refused (call /switch_to_position_mode)",
            )),
            Command::Joints(goals) => robot.move_joints(goals, timeout),
            Command::Translate(d) => robot.translate_base(*d, timeout),
            Command::Rotate(a) => robot.rotate_base(*a, timeout),
        };
        self.moved = true;
        let (status, result) = match &outcome {
            Ok(o) => (
                if *o == MoveOutcome::Reached {
                    GoalStatusEnum::Succeeded
                } else {
                    GoalStatusEnum::Aborted
                },
                result_msg(o),
            ),
            Err(e) => (
                GoalStatusEnum::Aborted,
                FollowJointTrajectoryResult {
                    error_code: if refused_in_navigation {
                        error_code::WRONG_MODE
                    } else {
                        error_code::INVALID_GOAL
                    },
                    error_string: e.to_string(),
                },
            ),
        };
        self.report.log.push(format!(
            "{} -> {}",
            command.describe(),
            match &outcome {
                Ok(o) => format!("{o:?}"),
                Err(e) => format!("error: {e}"),
            }
        ));
        // The state after the motion goes out before the result does.
        self.publish_state(robot)?;
        self.last_state = Instant::now();
        self.statuses
            .retain(|s| s.goal_info.goal_id != sent.goal_id);
        self.statuses.push(GoalStatus {
            goal_info: GoalInfo {
                goal_id: sent.goal_id,
                stamp,
            },
            status,
        });
        let _ = self.ends.trajectory.send_goal_statuses(GoalStatusArray {
            status_list: self.statuses.clone(),
        });
        self.results.push((sent.goal_id, status, result));
        Ok(())
    }

    /// Result requests: each answered once its goal has finished. Returns whether any came.
    fn answer_result_requests(&mut self) -> Result<bool> {
        let mut busy = false;
        while let Some((request, asked)) =
            self.ends.trajectory.receive_result_request().map_err(|e| {
                ros_error(&format!("reading {TRAJECTORY_ACTION} result requests"), e)
            })?
        {
            busy = true;
            self.waiting.push((request, asked.goal_id));
        }
        let mut still = Vec::new();
        for (request, goal_id) in self.waiting.drain(..) {
            match self.results.iter().position(|(id, _, _)| *id == goal_id) {
                Some(k) => {
                    let (_, status, result) = self.results.remove(k);
                    self.ends
                        .trajectory
                        .send_result(request, GetResultResponse { status, result })
                        .map_err(|e| {
                            ros_error(
                                &format!("answering a {TRAJECTORY_ACTION} result"),
                                format!("{e:?}"),
                            )
                        })?
                }
                None => still.push((request, goal_id)),
            }
        }
        self.waiting = still;
        Ok(busy)
    }

    /// The `std_srvs/Trigger` services: modes, stop, home and stow. Returns whether any call came.
    fn answer_services<R: Robot>(&mut self, robot: &mut R) -> Result<bool> {
        let mut busy = false;
        for (service, server) in &self.ends.services {
            loop {
                // A request that cannot be read (another middleware's service mapping, a
                // truncated sample) is logged and dropped, as a ROS 2 server does; serving goes
                // on. The rest of this service's queue waits for the next pass.
                let request = match server.receive_request() {
                    Ok(Some((request, _))) => request,
                    Ok(None) => break,
                    Err(e) => {
                        self.report.log.push(format!(
                            "{service}: dropped a request that could not be read: {e}"
                        ));
                        break;
                    }
                };
                busy = true;
                self.last_activity = Instant::now();
                *self
                    .report
                    .service_calls
                    .entry(service.to_string())
                    .or_default() += 1;
                let answer = match *service {
                    STOP => {
                        self.last_stop = Some(Instant::now());
                        robot.stop().map(|()| "stopped".to_string())
                    }
                    POSITION_MODE => {
                        self.position_mode = true;
                        Ok("in position mode".into())
                    }
                    NAVIGATION_MODE => {
                        self.position_mode = false;
                        Ok("in navigation mode".into())
                    }
                    HOME => robot.home().map(|()| "homed".to_string()),
                    _ => {
                        self.moved = true;
                        robot
                            .move_joints(&stow_goals(), self.settings.default_timeout)
                            .map(|o| format!("stowed: {o:?}"))
                    }
                };
                let response = match answer {
                    Ok(message) => TriggerResponse {
                        success: true,
                        message,
                    },
                    Err(e) => TriggerResponse {
                        success: false,
                        message: e.to_string(),
                    },
                };
                server
                    .send_response(request, response)
                    .map_err(|e| ros_error(&format!("answering {service}"), format!("{e:?}")))?;
            }
        }
        Ok(busy)
    }

    /// A new frame when the robot has moved; otherwise the last one again now and then, for
    /// subscribers that joined after it went out (a stale one never follows a motion).
    fn publish_camera<R: Robot>(&mut self, robot: &mut R) -> Result<()> {
        let period = self.settings.camera_period;
        let due = self.last_frame.is_none_or(|t| t.elapsed() >= period);
        let render_due = self
            .last_render
            .is_none_or(|(t, took)| t.elapsed() >= period.max(2 * took));
        if render_due && !self.moved {
            // Joints go on settling after a goal has ended (the simulator's time passes while
            // idle): a frame from the goal's end would show the head where it no longer is.
            self.moved = self.rendered_state.as_ref() != Some(&state_signature(robot)?);
        }
        if self.moved && render_due {
            self.rendered_state = Some(state_signature(robot)?);
            let rendering = Instant::now();
            let frame = robot.camera_frame()?;
            self.last_render = Some((rendering, rendering.elapsed()));
            let (color, depth) = image_msgs(&frame);
            let info = camera_info_msg(&frame.intrinsics, frame.stamp_s);
            self.cached = Some((color, depth, info));
            self.report.frames += 1;
            self.moved = false;
        }
        if !self.moved && (due || self.last_frame.is_none()) {
            if let Some((color, depth, info)) = &self.cached {
                let publish = |p: &Publisher<ImageMsg>, m: &ImageMsg, topic: &str| {
                    p.publish(m.clone())
                        .map_err(|e| ros_error(&format!("publishing {topic}"), format!("{e:?}")))
                };
                self.ends.color_info.publish(info.clone()).map_err(|e| {
                    ros_error(&format!("publishing {COLOR_INFO}"), format!("{e:?}"))
                })?;
                self.ends.depth_info.publish(info.clone()).map_err(|e| {
                    ros_error(&format!("publishing {DEPTH_INFO}"), format!("{e:?}"))
                })?;
                publish(&self.ends.color, color, COLOR_IMAGE)?;
                publish(&self.ends.depth, depth, DEPTH_IMAGE)?;
                self.last_frame = Some(Instant::now());
            }
        }
        Ok(())
    }
}
