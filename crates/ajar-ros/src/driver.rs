//! stretch_driver's interface served from any [`Robot`]: joint states, odometry, colour, depth
//! and camera info published; FollowJointTrajectory goals (joints with contact thresholds, base
//! translate and rotate in position mode) run on the robot; the mode, stop, home and stow
//! services answered. `ajar sim-driver` serves the simulator this way, so the ROS path runs
//! without a robot, and other ROS tools can be tested against ajar's simulator.
//!
//! One thread does everything in turn: a goal runs to its end before the next message is read
//! (the simulator runs faster than real time, so a motion takes milliseconds of wall time).
//! Camera frames are rendered only when the robot has moved since the last one, at most every
//! `camera_period`, so a client waiting for a frame newer than its last motion gets one.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use ros2_client::action::{ActionServer, GetResultResponse, SendGoalResponse};
use ros2_client::action_msgs::{GoalInfo, GoalStatus, GoalStatusArray, GoalStatusEnum};
use ros2_client::{MessageTypeName, Node, Publisher, Server};
use serde::Serialize;

use ajar_core::{Error, Result};
use ajar_robot::{DriverJoint, JointGoal, MoveOutcome, Robot};

use crate::interface::*;
use crate::msgs::*;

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
    let (_context, mut node) = join(settings.domain_id, "stretch_driver")?;
    let ends = endpoints(&mut node)?;
    if let Some(urdf) = &settings.robot_description {
        ends.description
            .publish(StringMsg { data: urdf.clone() })
            .map_err(|e| ros_error(&format!("publishing {ROBOT_DESCRIPTION}"), format!("{e:?}")))?;
    }
    let start = Instant::now();
    let mut report = DriverReport::default();
    let mut last_activity = Instant::now();
    let mut last_state = Instant::now() - settings.state_period;
    let mut last_frame: Option<Instant> = None;
    let mut moved = true;
    let mut cached: Option<(ImageMsg, ImageMsg, CameraInfoMsg)> = None;
    let mut position_mode = false;
    // Finished goals whose result nobody has asked for yet (few: one goal runs at a time).
    let mut results: Vec<(
        ros2_client::action_msgs::GoalId,
        GoalStatusEnum,
        FollowJointTrajectoryResult,
    )> = Vec::new();
    let mut waiting: Vec<(ros2_client::RmwRequestId, ros2_client::action_msgs::GoalId)> =
        Vec::new();
    let mut statuses: Vec<GoalStatus> = Vec::new();
    let publish_state = |robot: &mut R| -> Result<()> {
        let state = robot.joint_state()?;
        ends.joint_states
            .publish(joint_state_msg(&driver_joint_state(&state)))
            .map_err(|e| ros_error(&format!("publishing {JOINT_STATES}"), format!("{e:?}")))?;
        let pose = robot.base_odometry()?;
        ends.odometry
            .publish(odometry_msg(&pose, state.stamp_s))
            .map_err(|e| ros_error(&format!("publishing {ODOMETRY}"), format!("{e:?}")))?;
        Ok(())
    };
    loop {
        if stop.load(Ordering::SeqCst) {
            report.ended = "stopped (signal)".into();
            break;
        }
        if settings.max_duration.is_some_and(|d| start.elapsed() > d) {
            report.ended = "reached --max-seconds".into();
            break;
        }
        if settings
            .idle_exit
            .is_some_and(|d| last_activity.elapsed() > d)
        {
            report.ended = "idle".into();
            break;
        }
        let mut busy = false;
        // Goals: validate, accept, run to the end, keep the result for its request.
        while let Some((request, sent)) = ends
            .trajectory
            .receive_goal()
            .map_err(|e| ros_error(&format!("reading {TRAJECTORY_ACTION} goals"), e))?
        {
            busy = true;
            last_activity = Instant::now();
            let stamp = ros2_client::builtin_interfaces::Time::now();
            let command = command_from_goal(&sent.goal).and_then(|c| match c {
                Command::Translate(_) | Command::Rotate(_) if !position_mode => {
                    Err(Error::invalid(
                        TRAJECTORY_ACTION,
                        "base motions need position mode (call /switch_to_position_mode)",
                    ))
                }
                c => Ok(c),
            });
            let accepted = command.is_ok();
            ends.trajectory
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
                    report.rejected_goals += 1;
                    report.log.push(format!("rejected: {e}"));
                    continue;
                }
            };
            report.motion_goals += 1;
            let timeout = goal_timeout(&sent.goal).unwrap_or(settings.default_timeout);
            let outcome = match &command {
                Command::Joints(goals) => robot.move_joints(goals, timeout),
                Command::Translate(d) => robot.translate_base(*d, timeout),
                Command::Rotate(a) => robot.rotate_base(*a, timeout),
            };
            moved = true;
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
                        error_code: error_code::INVALID_GOAL,
                        error_string: e.to_string(),
                    },
                ),
            };
            report.log.push(format!(
                "{} -> {}",
                command.describe(),
                match &outcome {
                    Ok(o) => format!("{o:?}"),
                    Err(e) => format!("error: {e}"),
                }
            ));
            // The state after the motion goes out before the result does.
            publish_state(robot)?;
            last_state = Instant::now();
            statuses.retain(|s| s.goal_info.goal_id != sent.goal_id);
            statuses.push(GoalStatus {
                goal_info: GoalInfo {
                    goal_id: sent.goal_id,
                    stamp,
                },
                status,
            });
            let _ = ends.trajectory.send_goal_statuses(GoalStatusArray {
                status_list: statuses.clone(),
            });
            results.push((sent.goal_id, status, result));
        }
        while let Some((request, asked)) = ends
            .trajectory
            .receive_result_request()
            .map_err(|e| ros_error(&format!("reading {TRAJECTORY_ACTION} result requests"), e))?
        {
            busy = true;
            waiting.push((request, asked.goal_id));
        }
        let mut still = Vec::new();
        for (request, goal_id) in waiting.drain(..) {
            match results.iter().position(|(id, _, _)| *id == goal_id) {
                Some(k) => {
                    let (_, status, result) = results.remove(k);
                    ends.trajectory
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
        waiting = still;
        // Services.
        for (service, server) in &ends.services {
            while let Some((request, _)) = server
                .receive_request()
                .map_err(|e| ros_error(&format!("reading {service}"), e))?
            {
                busy = true;
                last_activity = Instant::now();
                *report.service_calls.entry(service.to_string()).or_default() += 1;
                let answer = match *service {
                    STOP => robot.stop().map(|()| "stopped".to_string()),
                    POSITION_MODE => {
                        position_mode = true;
                        Ok("in position mode".into())
                    }
                    NAVIGATION_MODE => {
                        position_mode = false;
                        Ok("in navigation mode".into())
                    }
                    HOME => Ok("homed (the simulated robot is always calibrated)".into()),
                    _ => {
                        moved = true;
                        robot
                            .move_joints(&stow_goals(), settings.default_timeout)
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
        if last_state.elapsed() >= settings.state_period {
            publish_state(robot)?;
            last_state = Instant::now();
        }
        // A new frame when the robot has moved; otherwise the last one again now and then, for
        // subscribers that joined after it went out (a stale one never follows a motion).
        let due = last_frame.is_none_or(|t| t.elapsed() >= settings.camera_period);
        if moved && due {
            let frame = robot.camera_frame()?;
            let (color, depth) = image_msgs(&frame);
            let info = camera_info_msg(&frame.intrinsics, frame.stamp_s);
            cached = Some((color, depth, info));
            report.frames += 1;
            moved = false;
        }
        if !moved && (due || last_frame.is_none()) {
            if let Some((color, depth, info)) = &cached {
                let publish = |p: &Publisher<ImageMsg>, m: &ImageMsg, topic: &str| {
                    p.publish(m.clone())
                        .map_err(|e| ros_error(&format!("publishing {topic}"), format!("{e:?}")))
                };
                ends.color_info.publish(info.clone()).map_err(|e| {
                    ros_error(&format!("publishing {COLOR_INFO}"), format!("{e:?}"))
                })?;
                ends.depth_info.publish(info.clone()).map_err(|e| {
                    ros_error(&format!("publishing {DEPTH_INFO}"), format!("{e:?}"))
                })?;
                publish(&ends.color, color, COLOR_IMAGE)?;
                publish(&ends.depth, depth, DEPTH_IMAGE)?;
                last_frame = Some(Instant::now());
            }
        }
        if !busy {
            std::thread::sleep(Duration::from_micros(500));
        }
    }
    report.wall_s = start.elapsed().as_secs_f64();
    Ok(report)
}
