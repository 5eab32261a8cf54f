//! Physics of the world the robot acts on, and the simulated Stretch that acts in it.
//!
//! * `bodies.rs` — the bodies: fronts on their joints, the robot as collision spheres (the arm
//!   and gripper; the base, laser, mast, lift carriage and head), the fixed geometry they touch, the grasp on a handle, and the motor model's efforts
//!   ([`Physics`]).
//! * `step.rs` — one integration step of that world, in named phases.
//! * `driver.rs` — how stretch_driver ends goals (tolerances checked at once, a fixed 10 s,
//!   default contact thresholds, modes, homing, the signed gripper load), which the simulated
//!   Stretch follows by default.
//! * `sim_robot.rs` — [`SimRobot`]: ajar's `Robot` trait backed by the physics and the renderer,
//!   with the believed model's limits checked on every command.
//!
//! Why not a general rigid-body engine: everything that moves here is either a 1-DoF front or a
//! position-controlled robot joint, and the quantities the pipeline reads are efforts and grasp
//! forces. So each front is integrated in its own joint coordinate (semi-implicit Euler with
//! spring, viscous damping, Coulomb stiction/friction and inelastic limits), and contacts are
//! penalty springs between spheres that cover the robot and the boxes and cylinders of the scene.
//! A contact force F at point p acts on a front as the generalised force `F . axis` (drawer) or
//! `((p - a) x F) . axis` (door), and on the robot as `F . axis_lift` and `F . axis_arm` (from
//! the arm's spheres; of the rest of the body only the lift carriage's, along the lift), which
//! the motor model turns into stall and `effort_pct`. The base does not yield: a door swung into
//! it stops there. A broad phase on axis-aligned boxes keeps each sphere to the few shapes near
//! it. Nothing sleeps, every
//! body is stepped every step, and the result is a pure function of the inputs.
//!
//! The grasp is a spring between a point fixed in the gripper and a point fixed on the handle,
//! capped by what friction holds: `mu x squeeze x quality`, where quality falls for a shallow grasp
//! (the bar near the fingertips) and near the bar's ends. Past the cap the bar slides in the
//! fingers; once it slides out of them, the grasp is lost and a sprung front swings back.
//!
//! Not here: the scene's geometry ([`crate::scene`]) and the camera ([`crate::render`]), which
//! the simulated robot only calls.

mod bodies;
mod driver;
mod gripper_servo;
mod sim_robot;
mod step;

pub use self::bodies::{
    Collision, FrontState, Grasp, JointLoads, Physics, PhysicsParams, Touched, EFFORT_FULL_SCALE_A,
};
pub use self::driver::{
    default_contact_effort_pct, goal_tolerance, DriverBehaviour, DriverMode, FINGER_RANGE_RAD,
    GOAL_TIME_LIMIT_S,
};
pub use self::sim_robot::{pushing_benchmark, reaching_pose, SimRobot, SimRobotSetup};
