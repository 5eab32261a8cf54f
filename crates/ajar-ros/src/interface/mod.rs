//! stretch_driver's interface as ajar uses it (see ARCHITECTURE.md, 'The Stretch and its
//! driver'): names, QoS, and the conversions between ROS messages and ajar's types, each
//! checking what it reads.
//!
//! Both sides use these: [`crate::RosRobot`] (ajar driving a robot) and [`crate::driver`] (a
//! robot served as stretch_driver), so the two cannot drift apart.
//!
//! By concept: the topic, service and action names (`names`), their QoS (`qos`), joining the
//! graph and creating service endpoints (`graph`), and the checked conversions for joint states
//! (`joint_state`), camera images and info (`camera`), odometry (`odometry`) and trajectory
//! goals and results (`trajectory`).

mod camera;
mod graph;
mod joint_state;
mod names;
mod odometry;
mod qos;
mod trajectory;

pub use camera::{camera_info_msg, frame_from_msgs, image_msgs, intrinsics_from_msg};
pub use graph::{
    join, name, ros_error, service_mapping, trajectory_action_type, trigger_client, trigger_server,
};
pub use joint_state::{driver_joint_state, joint_state_from_msg, joint_state_msg};
pub use names::{
    COLOR_IMAGE, COLOR_INFO, DEPTH_IMAGE, DEPTH_INFO, HOME, IS_HOMED, JOINT_STATES, KNOWN_JOINTS,
    NAVIGATION_MODE, ODOMETRY, POSITION_MODE, ROBOT_DESCRIPTION, ROTATE_BASE, STOP, STOW,
    TRAJECTORY_ACTION, TRANSLATE_BASE,
};
pub use odometry::{base_pose_from_msg, odometry_msg};
pub use qos::{
    ACTION_CLIENT_QOS, ACTION_SERVER_QOS, CAMERA_QOS, JOINT_STATE_QOS, LATCHED_QOS, SERVICE_QOS,
};
pub use trajectory::{
    command_from_goal, goal_msg, goal_timeout, outcome_from_result, result_msg, Command,
};

use ajar_core::{Error, Result};

/// Errors naming the first value of `values` that is not finite, within `input`.
fn finite(input: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(k) => Err(Error::invalid(input, format!("value {k} is {}", values[k]))),
        None => Ok(()),
    }
}
