//! `ajar joint-states`: joint states heard on ROS 2, checked as `ajar run` checks them.

use std::time::Duration;

use anyhow::Result;

use ajar_robot::Robot;
use ajar_ros::{RosRobot, RosSettings};

/// What `ajar joint-states` was asked.
#[derive(clap::Args)]
pub(crate) struct JointStatesArgs {
    /// ROS domain, 0 to 232 (default: $ROS_DOMAIN_ID, else 0).
    #[arg(long, value_parser = crate::common::ros_domain)]
    domain: Option<u16>,
    /// How many.
    #[arg(long, default_value_t = 1)]
    count: usize,
}

/// Reads `count` joint states from the driver, checked as `ajar run` checks them, as JSON lines:
/// a quick look at whether ajar hears a robot (or any ROS 2 node publishing as it does).
pub(crate) fn run(args: JointStatesArgs) -> Result<String> {
    let JointStatesArgs { domain, count } = args;
    let mut settings = RosSettings {
        motion: false,
        ..RosSettings::default()
    };
    if let Some(d) = domain {
        settings.domain_id = d;
    }
    let mut robot = RosRobot::connect(settings)?;
    let mut text = String::new();
    for _ in 0..count.max(1) {
        let state = robot.joint_state()?;
        text += &serde_json::to_string(&state)?;
        text.push('\n');
        std::thread::sleep(Duration::from_millis(50));
    }
    Ok(text)
}
