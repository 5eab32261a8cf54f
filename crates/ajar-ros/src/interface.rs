//! stretch_driver's interface as ajar uses it (DESIGN.md §2): names, QoS, and the conversions
//! between ROS messages and ajar's types, each checking what it reads.
//!
//! Both sides use these: [`crate::RosRobot`] (ajar driving a robot) and [`crate::driver`] (a
//! robot served as stretch_driver), so the two cannot drift apart.

use ajar_core::{
    BasePose, CameraIntrinsics, DistortionModel, Error, JointState, Result, RgbdFrame,
};
use ajar_robot::{DriverJoint, JointGoal, MoveOutcome};
use ros2_client::action::{ActionClientQosPolicies, ActionServerQosPolicies};
use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{
    ActionTypeName, Client, Context, ContextOptions, Name, Node, NodeName, NodeOptions, QosProfile,
    Server, ServiceMapping, ServiceTypeName,
};

use crate::msgs::*;

/// Joint states (`sensor_msgs/JointState`).
pub const JOINT_STATES: &str = "/stretch/joint_states";
/// Wheel odometry (`nav_msgs/Odometry`).
pub const ODOMETRY: &str = "/odom";
/// Colour image (`sensor_msgs/Image`, rgb8).
pub const COLOR_IMAGE: &str = "/camera/color/image_raw";
/// Colour intrinsics (`sensor_msgs/CameraInfo`).
pub const COLOR_INFO: &str = "/camera/color/camera_info";
/// Depth aligned to colour (`sensor_msgs/Image`, 16UC1 millimetres).
pub const DEPTH_IMAGE: &str = "/camera/aligned_depth_to_color/image_raw";
/// Its intrinsics.
pub const DEPTH_INFO: &str = "/camera/aligned_depth_to_color/camera_info";
/// The robot's URDF (`std_msgs/String`, latched), its calibrated model on a real robot.
pub const ROBOT_DESCRIPTION: &str = "/robot_description";
/// `control_msgs/action/FollowJointTrajectory`.
pub const TRAJECTORY_ACTION: &str = "/stretch_controller/follow_joint_trajectory";
/// `std_srvs/Trigger` services.
pub const STOP: &str = "/stop_the_robot";
/// Position mode (base moves by `translate_mobile_base` / `rotate_mobile_base`).
pub const POSITION_MODE: &str = "/switch_to_position_mode";
/// Navigation mode (base by velocity on `/stretch/cmd_vel`).
pub const NAVIGATION_MODE: &str = "/switch_to_navigation_mode";
/// Home the joints.
pub const HOME: &str = "/home_the_robot";
/// Stow the arm.
pub const STOW: &str = "/stow_the_robot";
/// The incremental base joints of a trajectory in position mode.
pub const TRANSLATE_BASE: &str = "translate_mobile_base";
/// See [`TRANSLATE_BASE`].
pub const ROTATE_BASE: &str = "rotate_mobile_base";

/// Joint names stretch_driver publishes that ajar reads or knowingly ignores; any other name in a
/// joint state is an error (a different robot, or a driver ajar does not know).
pub const KNOWN_JOINTS: [&str; 17] = [
    "joint_lift",
    "joint_arm",
    "wrist_extension",
    "joint_arm_l0",
    "joint_arm_l1",
    "joint_arm_l2",
    "joint_arm_l3",
    "joint_wrist_yaw",
    "joint_wrist_pitch",
    "joint_wrist_roll",
    "joint_gripper_finger_left",
    "joint_gripper_finger_right",
    "gripper_aperture",
    "joint_head_pan",
    "joint_head_tilt",
    "joint_left_wheel",
    "joint_right_wheel",
];

/// The QoS stretch_driver publishes joint states with (`create_publisher(JointState,
/// 'joint_states', 1)`): reliable, volatile, the last one.
pub const JOINT_STATE_QOS: QosProfile = QosProfile::publisher_default()
    .reliability_reliable(WhenFull::DEFAULT)
    .durability(Durability::Volatile)
    .history(History::KeepLast { depth: 1 });
/// Images and camera info: reliable, volatile, the last two.
pub const CAMERA_QOS: QosProfile = QosProfile::publisher_default()
    .reliability_reliable(WhenFull::DEFAULT)
    .durability(Durability::Volatile)
    .history(History::KeepLast { depth: 2 });
/// The robot description: latched (transient local), as robot_state_publisher does.
pub const LATCHED_QOS: QosProfile = QosProfile::publisher_default()
    .reliability_reliable(WhenFull::DEFAULT)
    .durability(Durability::TransientLocal)
    .history(History::KeepLast { depth: 1 });
/// Services and the action's services and feedback: ROS 2's default (reliable, volatile, 10).
pub const SERVICE_QOS: QosProfile = QosProfile::publisher_default()
    .reliability_reliable(WhenFull::DEFAULT)
    .durability(Durability::Volatile)
    .history(History::KeepLast { depth: 10 });

/// An error of the ROS layer: what was being done and why it failed.
pub fn ros_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Infeasible {
        what: what.to_string(),
        why: e.to_string(),
    }
}

/// A ROS name from its full text.
pub fn name(full: &str) -> Result<Name> {
    Name::parse(full).map_err(|e| ros_error(&format!("the ROS name {full}"), format!("{e:?}")))
}

/// Joins the ROS graph of `domain_id` as node `/node_name` (no rosout).
pub fn join(domain_id: u16, node_name: &str) -> Result<(Context, Node)> {
    let context = Context::with_options(ContextOptions::new().domain_id(domain_id))
        .map_err(|e| ros_error("creating the ROS 2 context", e))?;
    let node = context
        .new_node(
            NodeName::new("/", node_name)
                .map_err(|e| ros_error("naming the node", format!("{e:?}")))?,
            NodeOptions::new().enable_rosout(false),
        )
        .map_err(|e| ros_error(&format!("creating the node /{node_name}"), e))?;
    Ok((context, node))
}

/// How services and actions are laid on DDS topics, which differs between ROS 2 middlewares:
/// Cyclone DDS (`RMW_IMPLEMENTATION=rmw_cyclonedds_cpp`) has its own; Fast DDS, Humble's
/// default and what Hello Robot ships, the enhanced one.
pub fn service_mapping() -> ServiceMapping {
    service_mapping_for(std::env::var("RMW_IMPLEMENTATION").ok().as_deref())
}

fn service_mapping_for(rmw: Option<&str>) -> ServiceMapping {
    match rmw {
        Some(r) if r.contains("cyclonedds") => ServiceMapping::Cyclone,
        _ => ServiceMapping::Enhanced,
    }
}

/// `std_srvs/Trigger` at `service`.
pub fn trigger_server(
    node: &mut Node,
    service: &str,
) -> Result<Server<TriggerRequest, TriggerResponse>> {
    node.create_server(
        service_mapping(),
        &name(service)?,
        &ServiceTypeName::new("std_srvs", "Trigger"),
        SERVICE_QOS,
        SERVICE_QOS,
    )
    .map_err(|e| ros_error(&format!("the service {service}"), e))
}

/// A client of `std_srvs/Trigger` at `service`.
pub fn trigger_client(
    node: &mut Node,
    service: &str,
) -> Result<Client<TriggerRequest, TriggerResponse>> {
    node.create_client(
        service_mapping(),
        &name(service)?,
        &ServiceTypeName::new("std_srvs", "Trigger"),
        SERVICE_QOS,
        SERVICE_QOS,
    )
    .map_err(|e| ros_error(&format!("the service client {service}"), e))
}

/// The trajectory action's type.
pub fn trajectory_action_type() -> ActionTypeName {
    ActionTypeName::new("control_msgs", "FollowJointTrajectory")
}

/// QoS of the action server's parts (status latched, as ROS clients ask).
pub const ACTION_SERVER_QOS: ActionServerQosPolicies = ActionServerQosPolicies {
    goal_service: SERVICE_QOS,
    result_service: SERVICE_QOS,
    cancel_service: SERVICE_QOS,
    feedback_publisher: SERVICE_QOS,
    status_publisher: LATCHED_QOS,
};

/// QoS of the action client's parts.
pub const ACTION_CLIENT_QOS: ActionClientQosPolicies = ActionClientQosPolicies {
    goal_service: SERVICE_QOS,
    result_service: SERVICE_QOS,
    cancel_service: SERVICE_QOS,
    feedback_subscription: SERVICE_QOS,
    status_subscription: LATCHED_QOS,
};

fn finite(input: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(Error::invalid(input, format!("value {k} is {}", values[k]))),
        None => Ok(()),
    }
}

/// A joint state message as ajar's [`JointState`], after checking it: known names, one position
/// per name, velocities and efforts empty or one per name, everything finite.
pub fn joint_state_from_msg(msg: &JointStateMsg) -> Result<JointState> {
    let input = JOINT_STATES;
    if let Some(unknown) = msg
        .name
        .iter()
        .find(|n| !KNOWN_JOINTS.contains(&n.as_str()))
    {
        return Err(Error::invalid(
            input,
            format!(
                "unknown joint {unknown:?} (a Stretch RE2's driver publishes {KNOWN_JOINTS:?})"
            ),
        ));
    }
    let n = msg.name.len();
    if msg.position.len() != n {
        return Err(Error::invalid(
            input,
            format!("{n} names but {} positions", msg.position.len()),
        ));
    }
    for (field, values) in [("velocity", &msg.velocity), ("effort", &msg.effort)] {
        if !values.is_empty() && values.len() != n {
            return Err(Error::invalid(
                input,
                format!("{n} names but {} {field} values", values.len()),
            ));
        }
    }
    finite(&format!("{input}.position"), &msg.position)?;
    finite(&format!("{input}.velocity"), &msg.velocity)?;
    finite(&format!("{input}.effort"), &msg.effort)?;
    let mut state = JointState {
        stamp_s: time_s(&msg.header.stamp),
        name: msg.name.clone(),
        position: msg.position.clone(),
        velocity: msg.velocity.clone(),
        effort: msg.effort.clone(),
    };
    // stretch_driver publishes the telescoping arm as `wrist_extension` (and its four links),
    // never as the `joint_arm` its trajectory goals take: add it under that name.
    if state.position_of(ARM_JOINT).is_none() {
        if let Some(k) = state.name.iter().position(|n| n == ARM_EXTENSION) {
            state.name.push(ARM_JOINT.into());
            state.position.push(state.position[k]);
            if let Some(&v) = state.velocity.get(k) {
                state.velocity.push(v);
            }
            if let Some(&e) = state.effort.get(k) {
                state.effort.push(e);
            }
        }
    }
    Ok(state)
}

/// The telescoping arm's name in trajectory goals.
const ARM_JOINT: &str = "joint_arm";
/// ... and in stretch_driver's joint states (the sum of `joint_arm_l0..l3`).
const ARM_EXTENSION: &str = "wrist_extension";

/// A joint state as stretch_driver publishes it: the arm as `wrist_extension` and its four
/// links `joint_arm_l0..l3` (a quarter each), not as `joint_arm`.
pub fn driver_joint_state(state: &JointState) -> JointState {
    let mut out = JointState {
        stamp_s: state.stamp_s,
        ..JointState::default()
    };
    for (k, name) in state.name.iter().enumerate() {
        let position = state.position[k];
        let velocity = state.velocity.get(k).copied();
        let effort = state.effort.get(k).copied();
        let mut push = |name: &str, share: f64| {
            out.name.push(name.to_string());
            out.position.push(position * share);
            out.velocity.extend(velocity.map(|v| v * share));
            out.effort.extend(effort);
        };
        if name == ARM_JOINT {
            push(ARM_EXTENSION, 1.0);
            for link in [
                "joint_arm_l0",
                "joint_arm_l1",
                "joint_arm_l2",
                "joint_arm_l3",
            ] {
                push(link, 0.25);
            }
        } else {
            push(name, 1.0);
        }
    }
    out
}

/// ajar's joint state as a message.
pub fn joint_state_msg(state: &JointState) -> JointStateMsg {
    JointStateMsg {
        header: Header::at(state.stamp_s, "base_link"),
        name: state.name.clone(),
        position: state.position.clone(),
        velocity: state.velocity.clone(),
        effort: state.effort.clone(),
    }
}

/// Camera info as ajar's intrinsics, checked.
pub fn intrinsics_from_msg(msg: &CameraInfoMsg, input: &str) -> Result<CameraIntrinsics> {
    let k = &msg.k.0;
    let distortion_model = match msg.distortion_model.as_str() {
        "plumb_bob" | "" => DistortionModel::PlumbBob,
        "rational_polynomial" => DistortionModel::RationalPolynomial,
        "equidistant" => DistortionModel::Equidistant,
        other => {
            return Err(Error::invalid(
                input,
                format!("unknown distortion model {other:?}"),
            ))
        }
    };
    let intrinsics = CameraIntrinsics {
        width: msg.width,
        height: msg.height,
        fx: k[0],
        fy: k[4],
        cx: k[2],
        cy: k[5],
        distortion: msg.d.clone(),
        distortion_model,
    };
    intrinsics.validate(input)?;
    Ok(intrinsics)
}

/// Intrinsics as camera info (frame `camera_color_optical_frame`).
pub fn camera_info_msg(k: &CameraIntrinsics, stamp_s: f64) -> CameraInfoMsg {
    CameraInfoMsg {
        header: Header::at(stamp_s, "camera_color_optical_frame"),
        height: k.height,
        width: k.width,
        distortion_model: match k.distortion_model {
            DistortionModel::PlumbBob => "plumb_bob",
            DistortionModel::RationalPolynomial => "rational_polynomial",
            DistortionModel::Equidistant => "equidistant",
        }
        .into(),
        d: k.distortion.clone(),
        k: Doubles([k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0]),
        r: Doubles([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]),
        p: Doubles([
            k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0,
        ]),
        binning_x: 0,
        binning_y: 0,
        roi: RegionOfInterest::default(),
    }
}

fn check_image(msg: &ImageMsg, input: &str, bytes_per_pixel: usize) -> Result<()> {
    let row = msg.width as usize * bytes_per_pixel;
    if (msg.step as usize) < row {
        return Err(Error::invalid(
            input,
            format!(
                "step {} is shorter than a row of {} pixels",
                msg.step, msg.width
            ),
        ));
    }
    if msg.data.len() != msg.step as usize * msg.height as usize {
        return Err(Error::invalid(
            input,
            format!(
                "{} bytes of data for {} rows of {} bytes",
                msg.data.len(),
                msg.height,
                msg.step
            ),
        ));
    }
    Ok(())
}

/// Colour, aligned depth and the colour camera's info as one frame, after checking that they
/// agree: encodings `rgb8` (or `bgr8`) and `16UC1`, and the images the size the info says.
pub fn frame_from_msgs(
    color: &ImageMsg,
    depth: &ImageMsg,
    info: &CameraInfoMsg,
) -> Result<RgbdFrame> {
    let intrinsics = intrinsics_from_msg(info, COLOR_INFO)?;
    for (msg, topic) in [(color, COLOR_IMAGE), (depth, DEPTH_IMAGE)] {
        if msg.width != intrinsics.width || msg.height != intrinsics.height {
            return Err(Error::invalid(
                topic,
                format!(
                    "a {}x{} image, but {COLOR_INFO} says {}x{}",
                    msg.width, msg.height, intrinsics.width, intrinsics.height
                ),
            ));
        }
    }
    let (w, h) = (color.width as usize, color.height as usize);
    let swap = match color.encoding.as_str() {
        "rgb8" => false,
        "bgr8" => true,
        other => {
            return Err(Error::invalid(
                COLOR_IMAGE,
                format!("encoding {other:?}; ajar reads rgb8 or bgr8"),
            ))
        }
    };
    check_image(color, COLOR_IMAGE, 3)?;
    let mut rgb = Vec::with_capacity(3 * w * h);
    for row in color.data.chunks_exact(color.step as usize) {
        for px in row[..3 * w].chunks_exact(3) {
            if swap {
                rgb.extend_from_slice(&[px[2], px[1], px[0]]);
            } else {
                rgb.extend_from_slice(px);
            }
        }
    }
    if depth.encoding != "16UC1" && depth.encoding != "mono16" {
        return Err(Error::invalid(
            DEPTH_IMAGE,
            format!(
                "encoding {:?}; ajar reads 16UC1 millimetres",
                depth.encoding
            ),
        ));
    }
    check_image(depth, DEPTH_IMAGE, 2)?;
    let mut depth_mm = Vec::with_capacity(w * h);
    for row in depth.data.chunks_exact(depth.step as usize) {
        for px in row[..2 * w].chunks_exact(2) {
            let v = [px[0], px[1]];
            depth_mm.push(if depth.is_bigendian != 0 {
                u16::from_be_bytes(v)
            } else {
                u16::from_le_bytes(v)
            });
        }
    }
    RgbdFrame::new(rgb, depth_mm, intrinsics, time_s(&color.header.stamp))
}

/// A frame as colour and depth images.
pub fn image_msgs(frame: &RgbdFrame) -> (ImageMsg, ImageMsg) {
    let k = &frame.intrinsics;
    let color = ImageMsg {
        header: Header::at(frame.stamp_s, "camera_color_optical_frame"),
        height: k.height,
        width: k.width,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: 3 * k.width,
        data: frame.rgb.clone(),
    };
    let depth = ImageMsg {
        header: Header::at(frame.stamp_s, "camera_color_optical_frame"),
        height: k.height,
        width: k.width,
        encoding: "16UC1".into(),
        is_bigendian: 0,
        step: 2 * k.width,
        data: frame
            .depth_mm
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect(),
    };
    (color, depth)
}

/// Odometry as a base pose (x, y, yaw about z), checked finite.
pub fn base_pose_from_msg(msg: &OdometryMsg) -> Result<BasePose> {
    let p = msg.pose.pose.position;
    let q = msg.pose.pose.orientation;
    finite(ODOMETRY, &[p.x, p.y, q.x, q.y, q.z, q.w])?;
    let yaw = (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z));
    Ok(BasePose::new(p.x, p.y, yaw))
}

/// A base pose as odometry.
pub fn odometry_msg(pose: &BasePose, stamp_s: f64) -> OdometryMsg {
    let (s, c) = (pose.yaw / 2.0).sin_cos();
    OdometryMsg {
        header: Header::at(stamp_s, "odom"),
        child_frame_id: "base_link".into(),
        pose: PoseWithCovariance {
            pose: Pose {
                position: Xyz {
                    x: pose.x,
                    y: pose.y,
                    z: 0.0,
                },
                orientation: Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: s,
                    w: c,
                },
            },
            covariance: Doubles::default(),
        },
        twist: TwistWithCovariance::default(),
    }
}

/// What a trajectory goal asks of the robot.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Move these joints together.
    Joints(Vec<JointGoal>),
    /// Drive the base straight by this many metres (position mode).
    Translate(f64),
    /// Turn the base by this many radians (position mode).
    Rotate(f64),
}

impl Command {
    /// One line saying what it asks of the robot, for logs and errors.
    pub fn describe(&self) -> String {
        match self {
            Command::Joints(goals) => goals
                .iter()
                .map(|g| format!("{} -> {:.4}", g.joint.name(), g.position))
                .collect::<Vec<_>>()
                .join(", "),
            Command::Translate(d) => format!("translate the base {d:.3} m"),
            Command::Rotate(a) => format!("rotate the base {a:.4} rad"),
        }
    }
}

fn empty_trajectory(
    joint_names: Vec<String>,
    point: JointTrajectoryPoint,
) -> FollowJointTrajectoryGoal {
    FollowJointTrajectoryGoal {
        trajectory: JointTrajectory {
            header: Header::at(0.0, ""),
            joint_names,
            points: vec![point],
        },
        multi_dof_trajectory: MultiDofTrajectory {
            header: Header::at(0.0, ""),
            joint_names: vec![],
            points: vec![],
        },
        path_tolerance: vec![],
        component_path_tolerance: vec![],
        goal_tolerance: vec![],
        component_goal_tolerance: vec![],
        goal_time_tolerance: RosDuration::default(),
    }
}

/// A command as a one-point trajectory goal: positions; velocities when any joint has one;
/// per joint the contact threshold (effort_pct) when any joint is guarded; the
/// motion's timeout as the goal time tolerance (the point is due at once, so that is how long
/// the driver may take).
pub fn goal_msg(command: &Command, timeout: std::time::Duration) -> FollowJointTrajectoryGoal {
    let mut goal = match command {
        Command::Joints(goals) => {
            // A point's velocities and efforts are all-or-none: the joints given none take
            // their default speed, and, in a guarded goal, the largest threshold their motor
            // takes in either direction (0 would read as contact at once; servos have no guarded
            // mode and ignore it). A guarded joint's pair is symmetric (`RosRobot` checks).
            let velocities = if goals.iter().any(|g| g.velocity.is_some()) {
                goals
                    .iter()
                    .map(|g| {
                        g.velocity
                            .unwrap_or(g.joint.motion_limits().default_velocity)
                    })
                    .collect()
            } else {
                vec![]
            };
            let effort = if goals.iter().any(|g| g.contact_effort_pct.is_some()) {
                goals
                    .iter()
                    .map(|g| {
                        match (
                            g.contact_effort_pct,
                            g.joint.motion_limits().contact_effort_pct,
                        ) {
                            (Some((lo, hi)), _) => lo.abs().min(hi),
                            (None, Some(contact)) => contact.max.1.max(-contact.max.0),
                            (None, None) => 0.0,
                        }
                    })
                    .collect()
            } else {
                vec![]
            };
            empty_trajectory(
                goals.iter().map(|g| g.joint.name().to_string()).collect(),
                JointTrajectoryPoint {
                    positions: goals.iter().map(|g| g.position).collect(),
                    velocities,
                    accelerations: vec![],
                    effort,
                    time_from_start: RosDuration::default(),
                },
            )
        }
        Command::Translate(d) | Command::Rotate(d) => empty_trajectory(
            vec![match command {
                Command::Translate(_) => TRANSLATE_BASE,
                _ => ROTATE_BASE,
            }
            .to_string()],
            JointTrajectoryPoint {
                positions: vec![*d],
                ..JointTrajectoryPoint::default()
            },
        ),
    };
    goal.goal_time_tolerance = RosDuration::from_secs_f64(timeout.as_secs_f64());
    goal
}

/// The timeout a goal carries (its goal time tolerance), `None` when it carries none.
pub fn goal_timeout(goal: &FollowJointTrajectoryGoal) -> Option<std::time::Duration> {
    let s = goal.goal_time_tolerance.as_secs_f64();
    (s > 0.0).then(|| std::time::Duration::from_secs_f64(s))
}

/// A trajectory goal as a command, checked: one point, known joints, one position each, finite,
/// the base alone.
pub fn command_from_goal(goal: &FollowJointTrajectoryGoal) -> Result<Command> {
    let input = TRAJECTORY_ACTION;
    let t = &goal.trajectory;
    let [point] = t.points.as_slice() else {
        return Err(Error::invalid(
            input,
            format!(
                "{} points; ajar's driver runs one-point goals",
                t.points.len()
            ),
        ));
    };
    let n = t.joint_names.len();
    if n == 0 || point.positions.len() != n {
        return Err(Error::invalid(
            input,
            format!("{n} joint names but {} positions", point.positions.len()),
        ));
    }
    for (field, values) in [("velocities", &point.velocities), ("effort", &point.effort)] {
        if !values.is_empty() && values.len() != n {
            return Err(Error::invalid(
                input,
                format!("{n} joint names but {} {field}", values.len()),
            ));
        }
    }
    finite(&format!("{input}.positions"), &point.positions)?;
    finite(&format!("{input}.velocities"), &point.velocities)?;
    finite(&format!("{input}.effort"), &point.effort)?;
    let base = t
        .joint_names
        .iter()
        .any(|j| j == TRANSLATE_BASE || j == ROTATE_BASE);
    if base {
        if n != 1 {
            return Err(Error::invalid(
                input,
                "a base motion must be the goal's only joint",
            ));
        }
        return Ok(if t.joint_names[0] == TRANSLATE_BASE {
            Command::Translate(point.positions[0])
        } else {
            Command::Rotate(point.positions[0])
        });
    }
    let goals = t
        .joint_names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let joint = DriverJoint::from_name(name).ok_or_else(|| {
                Error::invalid(input, format!("unknown joint {name:?} in the trajectory"))
            })?;
            // One threshold for both directions, clamped to what the motor takes (as
            // stretch_body does); servos have no guarded mode and ignore it.
            let effort = point.effort.get(k).copied().unwrap_or(0.0);
            let contact_effort_pct = match joint.motion_limits().contact_effort_pct {
                Some(contact) if effort > 0.0 => {
                    Some((-effort.min(-contact.max.0), effort.min(contact.max.1)))
                }
                _ => None,
            };
            Ok(JointGoal {
                joint,
                position: point.positions[k],
                velocity: point.velocities.get(k).copied(),
                contact_effort_pct,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Command::Joints(goals))
}

/// How a motion ended, as a trajectory result: success; 100 for a contact (stretch_driver's
/// code) with the joint and its effort in the text; a limit or a timeout as a goal tolerance
/// violation saying which.
pub fn result_msg(outcome: &MoveOutcome) -> FollowJointTrajectoryResult {
    let (error_code, error_string) = match outcome {
        MoveOutcome::Reached => (error_code::SUCCESSFUL, String::new()),
        MoveOutcome::Contact { joint, effort_pct } => (
            error_code::CONTACT,
            format!("contact: {joint} at effort_pct {effort_pct}"),
        ),
        MoveOutcome::Limit { joint } => (
            error_code::GOAL_TOLERANCE_VIOLATED,
            format!("limit: {joint}"),
        ),
        MoveOutcome::Timeout => (error_code::GOAL_TOLERANCE_VIOLATED, "timeout".to_string()),
    };
    FollowJointTrajectoryResult {
        error_code,
        error_string,
    }
}

/// A trajectory result as a motion's outcome. A contact names its joint and effort when the
/// text says (`contact: JOINT at effort_pct E`, as ajar's driver writes); from stretch_driver's
/// own text the first guarded joint and its last effort stand in. Other failures are errors.
pub fn outcome_from_result(
    result: &FollowJointTrajectoryResult,
    command: &Command,
    last_effort: impl Fn(&str) -> f64,
) -> Result<MoveOutcome> {
    let text = result.error_string.trim();
    match result.error_code {
        error_code::SUCCESSFUL => Ok(MoveOutcome::Reached),
        error_code::CONTACT => {
            if let Some((joint, effort)) = text
                .strip_prefix("contact: ")
                .and_then(|t| t.split_once(" at effort_pct "))
            {
                if let Ok(effort_pct) = effort.trim().parse::<f64>() {
                    return Ok(MoveOutcome::Contact {
                        joint: joint.to_string(),
                        effort_pct,
                    });
                }
            }
            let joint = match command {
                Command::Joints(goals) => goals
                    .iter()
                    .find(|g| g.contact_effort_pct.is_some())
                    .or(goals.first())
                    .map_or("unknown".to_string(), |g| g.joint.name().to_string()),
                _ => "base".to_string(),
            };
            let effort_pct = last_effort(&joint);
            Ok(MoveOutcome::Contact { joint, effort_pct })
        }
        error_code::GOAL_TOLERANCE_VIOLATED if text == "timeout" => Ok(MoveOutcome::Timeout),
        error_code::GOAL_TOLERANCE_VIOLATED if text.starts_with("limit: ") => {
            Ok(MoveOutcome::Limit {
                joint: text["limit: ".len()..].to_string(),
            })
        }
        code => Err(Error::Infeasible {
            what: format!("{TRAJECTORY_ACTION}: {}", command.describe()),
            why: format!("the driver answered error code {code}: {text}"),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> JointStateMsg {
        JointStateMsg {
            header: Header::at(12.5, "base_link"),
            name: vec!["joint_lift".into(), "wrist_extension".into()],
            position: vec![0.5, 0.1],
            velocity: vec![],
            effort: vec![3.0, -2.0],
        }
    }

    #[test]
    fn joint_states_are_checked_and_named_faults_come_back() {
        let s = joint_state_from_msg(&state()).unwrap();
        assert_eq!(s.stamp_s, 12.5);
        assert_eq!(s.position_of("wrist_extension"), Some(0.1));
        let mut bad = state();
        bad.name[1] = "joint_elbow".into();
        let e = joint_state_from_msg(&bad).unwrap_err().to_string();
        assert!(e.contains("joint_elbow") && e.contains(JOINT_STATES), "{e}");
        let mut bad = state();
        bad.position[0] = f64::NAN;
        let e = joint_state_from_msg(&bad).unwrap_err().to_string();
        assert!(e.contains("position") && e.contains("NaN"), "{e}");
        let mut bad = state();
        bad.effort.pop();
        assert!(joint_state_from_msg(&bad).is_err());
    }

    #[test]
    fn commands_survive_the_trajectory_goal() {
        let commands = [
            Command::Joints(vec![
                JointGoal::to(DriverJoint::Lift, 0.6),
                JointGoal::to(DriverJoint::Arm, 0.25),
            ]),
            Command::Joints(vec![JointGoal::to(DriverJoint::Arm, 0.25).guarded(40.0)]),
            Command::Joints(vec![JointGoal {
                velocity: Some(0.05),
                ..JointGoal::to(DriverJoint::WristYaw, 1.2)
            }]),
            Command::Translate(-0.12),
            Command::Rotate(0.3),
        ];
        let timeout = std::time::Duration::from_millis(12_500);
        for c in commands {
            let goal = goal_msg(&c, timeout);
            assert_eq!(command_from_goal(&goal).unwrap(), c);
            assert_eq!(goal_timeout(&goal), Some(timeout));
        }
        let mut goal = goal_msg(&Command::Rotate(0.3), timeout);
        goal.trajectory.joint_names.push("joint_lift".into());
        goal.trajectory.points[0].positions.push(0.2);
        assert!(command_from_goal(&goal).is_err());
        let mut goal = goal_msg(
            &Command::Joints(vec![JointGoal::to(DriverJoint::Lift, 0.6)]),
            timeout,
        );
        goal.trajectory.joint_names[0] = "joint_knee".into();
        let e = command_from_goal(&goal).unwrap_err().to_string();
        assert!(e.contains("joint_knee"), "{e}");
    }

    #[test]
    fn a_point_gives_every_joint_a_speed_and_a_threshold_or_none() {
        // Beside a guarded arm, the lift gets its motor's widest threshold, not 0 (which the
        // driver would read as contact at once), and the wrist its default speed.
        let goal = goal_msg(
            &Command::Joints(vec![
                JointGoal::to(DriverJoint::Lift, 0.6),
                JointGoal {
                    velocity: Some(0.1),
                    ..JointGoal::to(DriverJoint::Arm, 0.25).guarded(40.0)
                },
                JointGoal::to(DriverJoint::WristYaw, 0.5),
            ]),
            std::time::Duration::from_secs(5),
        );
        let point = &goal.trajectory.points[0];
        assert_eq!(point.effort, vec![69.0, 40.0, 0.0]);
        assert_eq!(point.velocities, vec![0.11, 0.1, 1.0]);
        // Read back as the driver would: thresholds clamped to the motor's, none for servos.
        let Command::Joints(goals) = command_from_goal(&goal).unwrap() else {
            panic!("not joints")
        };
        assert_eq!(goals[0].contact_effort_pct, Some((-10.0, 69.0)));
        assert_eq!(goals[1].contact_effort_pct, Some((-40.0, 40.0)));
        assert_eq!(goals[2].contact_effort_pct, None);
    }

    #[test]
    fn the_arm_is_read_from_wrist_extension_and_published_as_the_driver_does() {
        // stretch_driver's names: the arm as wrist_extension and its four links.
        let ours = JointState {
            stamp_s: 1.0,
            name: vec!["joint_lift".into(), "joint_arm".into()],
            position: vec![0.5, 0.2],
            velocity: vec![0.0, 0.04],
            effort: vec![30.0, 12.0],
        };
        let published = driver_joint_state(&ours);
        assert_eq!(
            published.name,
            [
                "joint_lift",
                "wrist_extension",
                "joint_arm_l0",
                "joint_arm_l1",
                "joint_arm_l2",
                "joint_arm_l3"
            ]
        );
        assert_eq!(published.position[1], 0.2);
        assert_eq!(published.position[2], 0.05);
        let read = joint_state_from_msg(&joint_state_msg(&published)).unwrap();
        assert_eq!(read.position_of("joint_arm"), Some(0.2));
        assert_eq!(read.effort_of("joint_arm"), Some(12.0));
        assert_eq!(read.velocity.len(), read.name.len());
        // A state without the arm stays without it (the skill names what it misses).
        let mut no_arm = joint_state_msg(&ours);
        no_arm.name.truncate(1);
        no_arm.position.truncate(1);
        no_arm.velocity.clear();
        no_arm.effort.clear();
        assert_eq!(joint_state_from_msg(&no_arm).unwrap().name, ["joint_lift"]);
    }

    #[test]
    fn services_follow_the_middleware() {
        assert!(matches!(
            service_mapping_for(Some("rmw_cyclonedds_cpp")),
            ServiceMapping::Cyclone
        ));
        for other in [None, Some("rmw_fastrtps_cpp")] {
            assert!(matches!(
                service_mapping_for(other),
                ServiceMapping::Enhanced
            ));
        }
    }

    #[test]
    fn outcomes_survive_the_trajectory_result() {
        let command = Command::Joints(vec![JointGoal::to(DriverJoint::Arm, 0.3).guarded(40.0)]);
        for outcome in [
            MoveOutcome::Reached,
            MoveOutcome::Contact {
                joint: "joint_arm".into(),
                effort_pct: 41.25,
            },
            MoveOutcome::Limit {
                joint: "joint_lift".into(),
            },
            MoveOutcome::Timeout,
        ] {
            let back = outcome_from_result(&result_msg(&outcome), &command, |_| 0.0).unwrap();
            assert_eq!(back, outcome);
        }
        // stretch_driver's own contact text: the guarded joint and its last effort.
        let driver = FollowJointTrajectoryResult {
            error_code: 100,
            error_string: "Contact detected".into(),
        };
        assert_eq!(
            outcome_from_result(&driver, &command, |_| 57.0).unwrap(),
            MoveOutcome::Contact {
                joint: "joint_arm".into(),
                effort_pct: 57.0
            }
        );
        let invalid = FollowJointTrajectoryResult {
            error_code: -2,
            error_string: "bad joints".into(),
        };
        assert!(outcome_from_result(&invalid, &command, |_| 0.0).is_err());
    }

    #[test]
    fn frames_survive_the_images_and_wrong_sizes_are_named() {
        let k = CameraIntrinsics::pinhole(4, 3, 600.0, 600.0, 2.0, 1.5);
        let frame = RgbdFrame::new(
            (0..36).map(|v| v as u8).collect(),
            (0..12).map(|v| 1000 + v).collect(),
            k.clone(),
            3.25,
        )
        .unwrap();
        let (color, depth) = image_msgs(&frame);
        let info = camera_info_msg(&k, 3.25);
        assert_eq!(frame_from_msgs(&color, &depth, &info).unwrap(), frame);
        let mut small = color.clone();
        small.width = 2;
        small.step = 6;
        small.data.truncate(18);
        let e = frame_from_msgs(&small, &depth, &info)
            .unwrap_err()
            .to_string();
        assert!(e.contains(COLOR_IMAGE) && e.contains("2x3"), "{e}");
        let mut bgr = color.clone();
        bgr.encoding = "bgr8".into();
        let swapped = frame_from_msgs(&bgr, &depth, &info).unwrap();
        assert_eq!(&swapped.rgb[..3], &[2, 1, 0]);
        let mut yuv = color;
        yuv.encoding = "yuv422".into();
        assert!(frame_from_msgs(&yuv, &depth, &info).is_err());
    }

    #[test]
    fn odometry_round_trips_a_base_pose() {
        for yaw in [-3.0, -1.0, 0.0, 0.7, 3.1] {
            let pose = BasePose::new(1.5, -0.25, yaw);
            let back = base_pose_from_msg(&odometry_msg(&pose, 0.0)).unwrap();
            assert!((back.x - pose.x).abs() < 1e-12 && (back.yaw - yaw).abs() < 1e-12);
        }
    }
}
