//! The ROS 2 Humble messages ajar exchanges with `stretch_driver`, field for field in the order
//! of their `.msg` files (CDR has no field names: order and types are the wire format).
//!
//! Only what stretch_driver's interface (see ARCHITECTURE.md, 'The Stretch and its driver')
//! needs: `sensor_msgs/JointState`, `Image`, `CameraInfo`; `nav_msgs/Odometry`;
//! `std_msgs/String` (the robot description); `std_srvs/Trigger`;
//! `control_msgs/FollowJointTrajectory` (Humble's control_msgs 4.x: component tolerances, no
//! goal priority, no feedback index).

use ros2_client::builtin_interfaces::Time;
use ros2_client::Message;
use serde::de::{SeqAccess, Visitor};
use serde::ser::SerializeTuple;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// `builtin_interfaces/Duration`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct RosDuration {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds, 0..1e9.
    pub nanosec: u32,
}

impl RosDuration {
    /// From seconds (clamped to the representable range, negative = 0).
    pub fn from_secs_f64(s: f64) -> Self {
        let s = s.clamp(0.0, i32::MAX as f64);
        let sec = s.floor();
        Self {
            sec: sec as i32,
            nanosec: (((s - sec) * 1e9).round() as u32).min(999_999_999),
        }
    }

    /// In seconds.
    pub fn as_secs_f64(&self) -> f64 {
        f64::from(self.sec) + f64::from(self.nanosec) * 1e-9
    }
}

/// Seconds of a `builtin_interfaces/Time`.
pub fn time_s(t: &Time) -> f64 {
    t.to_nanos() as f64 * 1e-9
}

/// A `builtin_interfaces/Time` of `s` seconds.
pub fn time_of(s: f64) -> Time {
    Time::from_nanos((s * 1e9).round() as i64)
}

/// `std_msgs/Header`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Stamp.
    pub stamp: Time,
    /// Frame.
    pub frame_id: String,
}

impl Header {
    /// A header stamped `s` seconds in `frame`.
    pub fn at(s: f64, frame: &str) -> Self {
        Self {
            stamp: time_of(s),
            frame_id: frame.into(),
        }
    }
}

/// `sensor_msgs/JointState`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointStateMsg {
    /// Header.
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions (m or rad).
    pub position: Vec<f64>,
    /// Velocities.
    pub velocity: Vec<f64>,
    /// Efforts (stretch_driver: effort_pct for the stepper joints, load % for the servos).
    pub effort: Vec<f64>,
}
impl Message for JointStateMsg {}

/// `sensor_msgs/Image`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImageMsg {
    /// Header.
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// `rgb8`, `16UC1`, ...
    pub encoding: String,
    /// 1 if big-endian.
    pub is_bigendian: u8,
    /// Bytes per row.
    pub step: u32,
    /// Pixels.
    #[serde(with = "serde_bytes")]
    pub data: Vec<u8>,
}
impl Message for ImageMsg {}

/// `sensor_msgs/RegionOfInterest`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RegionOfInterest {
    /// Left.
    pub x_offset: u32,
    /// Top.
    pub y_offset: u32,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// Rectified.
    pub do_rectify: bool,
}

/// A fixed array of `N` doubles (`float64[N]`), which serde's arrays stop at 32 for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Doubles<const N: usize>(pub [f64; N]);

impl<const N: usize> Default for Doubles<N> {
    fn default() -> Self {
        Self([0.0; N])
    }
}

impl<const N: usize> Serialize for Doubles<N> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut t = serializer.serialize_tuple(N)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

impl<'de, const N: usize> Deserialize<'de> for Doubles<N> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Fixed<const N: usize>;
        impl<'de, const N: usize> Visitor<'de> for Fixed<N> {
            type Value = Doubles<N>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "{N} doubles")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Doubles<N>, A::Error> {
                let mut out = [0.0; N];
                for (k, v) in out.iter_mut().enumerate() {
                    *v = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(k, &self))?;
                }
                Ok(Doubles(out))
            }
        }
        deserializer.deserialize_tuple(N, Fixed::<N>)
    }
}

/// `sensor_msgs/CameraInfo`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraInfoMsg {
    /// Header.
    pub header: Header,
    /// Rows.
    pub height: u32,
    /// Columns.
    pub width: u32,
    /// `plumb_bob`, `rational_polynomial`, ...
    pub distortion_model: String,
    /// Distortion coefficients.
    pub d: Vec<f64>,
    /// Intrinsic matrix, row-major.
    pub k: Doubles<9>,
    /// Rectification.
    pub r: Doubles<9>,
    /// Projection, 3x4 row-major.
    pub p: Doubles<12>,
    /// Binning.
    pub binning_x: u32,
    /// Binning.
    pub binning_y: u32,
    /// Region of interest.
    pub roi: RegionOfInterest,
}
impl Message for CameraInfoMsg {}

/// `geometry_msgs/Point` (and `Vector3`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Xyz {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `geometry_msgs/Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// `geometry_msgs/Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position.
    pub position: Xyz,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `geometry_msgs/PoseWithCovariance`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// Pose.
    pub pose: Pose,
    /// 6x6 covariance.
    pub covariance: Doubles<36>,
}

/// `geometry_msgs/Twist`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity.
    pub linear: Xyz,
    /// Angular velocity.
    pub angular: Xyz,
}

/// `geometry_msgs/TwistWithCovariance`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// Twist.
    pub twist: Twist,
    /// 6x6 covariance.
    pub covariance: Doubles<36>,
}

/// `nav_msgs/Odometry`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OdometryMsg {
    /// Header (frame `odom`).
    pub header: Header,
    /// `base_link`.
    pub child_frame_id: String,
    /// Pose in `odom`.
    pub pose: PoseWithCovariance,
    /// Twist in `base_link`.
    pub twist: TwistWithCovariance,
}
impl Message for OdometryMsg {}

/// `std_msgs/String`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StringMsg {
    /// The text.
    pub data: String,
}
impl Message for StringMsg {}

/// `std_msgs/Bool`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BoolMsg {
    /// The value.
    pub data: bool,
}
impl Message for BoolMsg {}

/// `std_srvs/Trigger` request (an empty message carries one dummy byte in ROS 2).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TriggerRequest {
    /// ROS 2's placeholder member of an empty message.
    pub structure_needs_at_least_one_member: u8,
}
impl Message for TriggerRequest {}

/// `std_srvs/Trigger` response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TriggerResponse {
    /// Whether it worked.
    pub success: bool,
    /// What happened.
    pub message: String,
}
impl Message for TriggerResponse {}

/// `trajectory_msgs/JointTrajectoryPoint`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointTrajectoryPoint {
    /// Positions, one per joint name.
    pub positions: Vec<f64>,
    /// Velocities (empty or one per joint).
    pub velocities: Vec<f64>,
    /// Accelerations (empty or one per joint).
    pub accelerations: Vec<f64>,
    /// stretch_driver: the contact threshold per joint (effort_pct), empty for none.
    pub effort: Vec<f64>,
    /// When the point should be reached.
    pub time_from_start: RosDuration,
}

/// `trajectory_msgs/JointTrajectory`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectory {
    /// Header.
    pub header: Header,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// Points.
    pub points: Vec<JointTrajectoryPoint>,
}

/// `geometry_msgs/Transform`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Transform {
    /// Translation.
    pub translation: Xyz,
    /// Rotation.
    pub rotation: Quaternion,
}

/// `trajectory_msgs/MultiDOFJointTrajectoryPoint`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MultiDofPoint {
    /// Transforms.
    pub transforms: Vec<Transform>,
    /// Velocities.
    pub velocities: Vec<Twist>,
    /// Accelerations.
    pub accelerations: Vec<Twist>,
    /// Time from start.
    pub time_from_start: RosDuration,
}

/// `trajectory_msgs/MultiDOFJointTrajectory`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MultiDofTrajectory {
    /// Header.
    pub header: Header,
    /// Joint names.
    pub joint_names: Vec<String>,
    /// Points.
    pub points: Vec<MultiDofPoint>,
}

/// `control_msgs/JointTolerance`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointTolerance {
    /// Joint.
    pub name: String,
    /// Position tolerance.
    pub position: f64,
    /// Velocity tolerance.
    pub velocity: f64,
    /// Acceleration tolerance.
    pub acceleration: f64,
}

/// `control_msgs/JointComponentTolerance`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointComponentTolerance {
    /// Joint.
    pub joint_name: String,
    /// Component (X_AXIS = 1, ...).
    pub component: u16,
    /// Position tolerance.
    pub position: f64,
    /// Velocity tolerance.
    pub velocity: f64,
    /// Acceleration tolerance.
    pub acceleration: f64,
}

/// `control_msgs/FollowJointTrajectory` goal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FollowJointTrajectoryGoal {
    /// The trajectory.
    pub trajectory: JointTrajectory,
    /// Unused by stretch_driver.
    pub multi_dof_trajectory: MultiDofTrajectory,
    /// Path tolerances.
    pub path_tolerance: Vec<JointTolerance>,
    /// Component path tolerances.
    pub component_path_tolerance: Vec<JointComponentTolerance>,
    /// Goal tolerances.
    pub goal_tolerance: Vec<JointTolerance>,
    /// Component goal tolerances.
    pub component_goal_tolerance: Vec<JointComponentTolerance>,
    /// Goal time tolerance.
    pub goal_time_tolerance: RosDuration,
}
impl Message for FollowJointTrajectoryGoal {}

/// `control_msgs/FollowJointTrajectory` result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FollowJointTrajectoryResult {
    /// 0 = success; stretch_driver: 100 = a contact stopped the motion.
    pub error_code: i32,
    /// What happened.
    pub error_string: String,
}
impl Message for FollowJointTrajectoryResult {}

/// `control_msgs/FollowJointTrajectory` feedback.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FollowJointTrajectoryFeedback {
    /// Header.
    pub header: Header,
    /// Joints.
    pub joint_names: Vec<String>,
    /// Desired.
    pub desired: JointTrajectoryPoint,
    /// Actual.
    pub actual: JointTrajectoryPoint,
    /// Error.
    pub error: JointTrajectoryPoint,
    /// Multi-DOF joints.
    pub multi_dof_joint_names: Vec<String>,
    /// Multi-DOF desired.
    pub multi_dof_desired: MultiDofPoint,
    /// Multi-DOF actual.
    pub multi_dof_actual: MultiDofPoint,
    /// Multi-DOF error.
    pub multi_dof_error: MultiDofPoint,
}
impl Message for FollowJointTrajectoryFeedback {}

/// Result codes.
pub mod error_code {
    /// Done.
    pub const SUCCESSFUL: i32 = 0;
    /// A goal that cannot be run.
    pub const INVALID_GOAL: i32 = -1;
    /// Unknown joints.
    pub const INVALID_JOINTS: i32 = -2;
    /// The goal ran out of time: stretch_driver aborts every goal after its fixed 10 s with
    /// this code (`joint_trajectory_server.py`), whatever `goal_time_tolerance` says.
    pub const PATH_TOLERANCE_VIOLATED: i32 = -4;
    /// A joint stopped short at its limit (ajar's sim-driver says which in the text).
    pub const GOAL_TOLERANCE_VIOLATED: i32 = -5;
    /// stretch_driver refuses joint goals in navigation mode with this code.
    pub const WRONG_MODE: i32 = -100;
    /// stretch_driver: a contact stopped the motion.
    pub const CONTACT: i32 = 100;
}
