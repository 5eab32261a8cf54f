//! The names of stretch_driver's topics, services and action, and of the joints it publishes.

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
/// Whether the robot is homed (std_msgs/Bool, published with the joint states).
pub const IS_HOMED: &str = "/is_homed";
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
