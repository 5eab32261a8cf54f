//! Loopback latency of the ROS path: from a joint state leaving the driver to the command ajar
//! sends in answer arriving there (`cargo run --release -p ajar-ros --example latency`).
//!
//! A minimal driver (raw ros2-client: joint states at 100 Hz, a FollowJointTrajectory server that
//! answers at once) numbers each joint state; `RosRobot` waits for a new joint state and sends a
//! goal whose head pan target carries that number; the driver times the goal's arrival against
//! the number's publication. Prints the median and the 99th percentile ([`ajar_core::stats`]).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use ajar_core::{median, quantile};
use ajar_robot::{DriverJoint, JointGoal, Robot};
use ajar_ros::interface::{
    join, trajectory_action_type, trigger_server, ACTION_SERVER_QOS, JOINT_STATES, JOINT_STATE_QOS,
    STOP, TRAJECTORY_ACTION,
};
use ajar_ros::msgs::{
    FollowJointTrajectoryFeedback, FollowJointTrajectoryGoal, FollowJointTrajectoryResult, Header,
    JointStateMsg, TriggerResponse,
};
use ajar_ros::{RosRobot, RosSettings};
use ros2_client::action::{GetResultResponse, SendGoalResponse};
use ros2_client::action_msgs::GoalStatusEnum;
use ros2_client::{MessageTypeName, Name, ServiceMapping};

const DOMAIN: u16 = 90;
const SAMPLES: usize = 300;

fn main() {
    let stop = Arc::new(AtomicBool::new(false));
    let published: Arc<Mutex<Vec<Instant>>> = Arc::new(Mutex::new(Vec::new()));
    let latencies: Arc<Mutex<Vec<f64>>> = Arc::new(Mutex::new(Vec::new()));
    let driver = {
        let (stop, published, latencies) = (stop.clone(), published.clone(), latencies.clone());
        std::thread::spawn(move || {
            let (_context, mut node) = join(DOMAIN, "latency_driver").unwrap();
            let t = node
                .create_topic(
                    &Name::parse(JOINT_STATES).unwrap(),
                    MessageTypeName::new("sensor_msgs", "JointState"),
                    &JOINT_STATE_QOS,
                )
                .unwrap();
            let joints = node.create_publisher::<JointStateMsg>(&t, None).unwrap();
            let server = node
                .create_action_server::<FollowJointTrajectoryGoal, FollowJointTrajectoryResult, FollowJointTrajectoryFeedback>(
                    ServiceMapping::Enhanced,
                    &Name::parse(TRAJECTORY_ACTION).unwrap(),
                    &trajectory_action_type(),
                    ACTION_SERVER_QOS,
                )
                .unwrap();
            let stops = trigger_server(&mut node, STOP).unwrap();
            let mut done = Vec::new();
            let mut last = Instant::now() - Duration::from_secs(1);
            while !stop.load(Ordering::SeqCst) {
                if last.elapsed() >= Duration::from_millis(10) {
                    let n = {
                        let mut p = published.lock().unwrap();
                        p.push(Instant::now());
                        p.len() - 1
                    };
                    joints
                        .publish(JointStateMsg {
                            header: Header::at(n as f64, "base_link"),
                            name: vec!["joint_head_pan".into()],
                            position: vec![0.0],
                            velocity: vec![],
                            effort: vec![],
                        })
                        .unwrap();
                    last = Instant::now();
                }
                while let Ok(Some((request, goal))) = server.receive_goal() {
                    let arrived = Instant::now();
                    let n = (goal.goal.trajectory.points[0].positions[0] * 1e6).round() as usize;
                    if let Some(t) = published.lock().unwrap().get(n) {
                        latencies
                            .lock()
                            .unwrap()
                            .push((arrived - *t).as_secs_f64() * 1e3);
                    }
                    server
                        .send_goal_response(
                            request,
                            SendGoalResponse {
                                accepted: true,
                                stamp: ros2_client::builtin_interfaces::Time::now(),
                            },
                        )
                        .unwrap();
                    done.push(goal.goal_id);
                }
                while let Ok(Some((request, asked))) = server.receive_result_request() {
                    let _ = done
                        .iter()
                        .position(|g| *g == asked.goal_id)
                        .map(|k| done.remove(k));
                    server
                        .send_result(
                            request,
                            GetResultResponse {
                                status: GoalStatusEnum::Succeeded,
                                result: FollowJointTrajectoryResult {
                                    error_code: 0,
                                    error_string: String::new(),
                                },
                            },
                        )
                        .unwrap();
                }
                while let Ok(Some((id, _))) = stops.receive_request() {
                    let _ = stops.send_response(
                        id,
                        TriggerResponse {
                            success: true,
                            message: String::new(),
                        },
                    );
                }
                std::thread::sleep(Duration::from_micros(100));
            }
        })
    };
    let mut robot = RosRobot::connect(RosSettings {
        domain_id: DOMAIN,
        ..RosSettings::default()
    })
    .unwrap();
    let mut seen = -1.0;
    for _ in 0..SAMPLES {
        // Wait for a joint state not yet answered, and answer it at once.
        let stamp = loop {
            let s = robot.joint_state().unwrap().stamp_s;
            if s > seen {
                break s;
            }
            std::thread::sleep(Duration::from_micros(50));
        };
        seen = stamp;
        robot
            .move_joints(
                &[JointGoal::to(DriverJoint::HeadPan, stamp * 1e-6)],
                Duration::from_secs(5),
            )
            .unwrap();
    }
    stop.store(true, Ordering::SeqCst);
    driver.join().unwrap();
    let l = latencies.lock().unwrap().clone();
    let at = |q: f64| quantile(&l, q).unwrap_or(f64::NAN);
    println!(
        "joint state out -> command in, loopback, {} samples: median {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        l.len(),
        median(&l).unwrap_or(f64::NAN),
        at(0.99),
        at(1.0)
    );
}
