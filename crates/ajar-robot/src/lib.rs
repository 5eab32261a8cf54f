//! The Hello Robot Stretch RE2 with the dex wrist, as a kinematic model.
//!
//! What it is for: everything in ajar that plans, perceives or simulates asks this crate where the
//! robot's links are. It provides
//!
//! * a generic [`KinematicTree`] (links, fixed / revolute / continuous / prismatic joints) built
//!   from the built-in Stretch model or from any URDF (the official nominal files, a real robot's
//!   calibrated `stretch.urdf`), with errors that name the file and the fault;
//! * [`StretchModel`]: the driver's view of that tree (`joint_arm` spread evenly over the four
//!   telescoping segments, as stretch_driver does), position, velocity and effort limits,
//!   collision primitives per link, and fast compiled chains for the grasp centre (FK plus the
//!   whole-body Jacobian over base translation, base rotation, lift, arm and the three wrist
//!   joints) and for the head camera;
//! * a [`Calibration`] overlay that turns a nominal model into a calibrated one.
//!
//! * the [`Robot`] trait that every backend (the simulator, ROS 2) implements.
//!
//! What it is not: a planner, a simulator or a driver; this crate never talks to hardware itself.

mod bench;
mod builtin;
mod calibration;
mod chain;
mod limits;
mod robot;
mod stretch;
mod tree;
mod urdf;

pub use bench::{time_kinematics, KinematicsTimes};
pub use builtin::BUILTIN_NAME;
pub use calibration::Calibration;
pub use limits::{BaseLimits, ContactEffort, MotionLimits, BASE_LIMITS};
pub use robot::{JointGoal, MoveOutcome, Robot};
pub use stretch::{
    CollisionSphere, Configuration, DriverJoint, DriverJointInfo, StretchModel, WholeBodyJacobian,
    GRIPPER_LINKS, WHOLE_BODY_DOFS,
};
pub use tree::{Joint, JointKind, KinematicTree, Link, LinkShape, PositionLimits, MAX_LINKS};
pub use urdf::{parse_urdf, read_urdf_file, write_urdf};
