//! ajar on a real Stretch RE2: [`RosRobot`], a [`ajar_robot::Robot`] that drives Hello Robot's
//! ROS 2 driver (`stretch_driver`, Humble) over DDS in pure Rust (ros2-client on RustDDS; no ROS
//! installation needed to build or run), and [`driver::serve`], the same interface served from
//! any `Robot`, which `ajar sim-driver` uses to put the simulator on the ROS graph.
//!
//! The interface (see ARCHITECTURE.md, 'The Stretch and its driver'): joint states with efforts
//! on `/stretch/joint_states`; `FollowJointTrajectory` goals on
//! `/stretch_controller/follow_joint_trajectory` for lift, arm, wrist, head and gripper, with
//! per-joint contact thresholds in the point's `effort` (a contact ends the goal with error code
//! 100), and the base by `translate_mobile_base` / `rotate_mobile_base` in position mode; the
//! `std_srvs/Trigger` services for modes, stop, home and stow; colour, aligned depth and camera
//! info from the head camera; `/odom`; the URDF on `/robot_description`.
//!
//! Not here: the skill (`ajar-control` runs on any `Robot`), perception, or the simulator.

mod client;
mod driver;
pub mod interface;
pub mod msgs;
mod resume;

pub use client::{RosRobot, RosSettings};
pub use driver::{serve, DriverReport, DriverSettings};
pub use interface::ROBOT_DESCRIPTION;
