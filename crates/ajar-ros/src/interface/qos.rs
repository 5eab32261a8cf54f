//! The QoS of each kind of endpoint, as stretch_driver and ROS 2's defaults set them.

use ros2_client::action::{ActionClientQosPolicies, ActionServerQosPolicies};
use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::QosProfile;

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
