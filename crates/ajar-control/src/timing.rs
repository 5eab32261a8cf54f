//! Where an attempt spends its time, step by step, on two clocks: the wall clock (computing
//! included: perception, planning, and in the simulator the physics) and the robot's own clock
//! (simulated motion time in the simulator; absent on a backend without one).

use std::time::Instant;

use serde::{Deserialize, Serialize};

use ajar_robot::Robot;

/// The steps of an attempt, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Step {
    /// The first look: capture, detect, lift.
    Perceive,
    /// The first plan (which also chooses where to stand).
    Plan,
    /// Driving to the navigation target, arm in.
    Navigate,
    /// Looking again and replanning, driving closer where the plan asks.
    LookAgain,
    /// Base to the first waypoint, wrist set, arm a little short.
    PreGrasp,
    /// The last centimetres by touch (or straight to the plan without it).
    Touch,
    /// Closing the gripper, regrasping when it met nothing.
    Grasp,
    /// Replanning from the held handle and pulling through the waypoints.
    Pull,
}

/// Time spent in one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepTime {
    /// The step.
    pub step: Step,
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// Seconds on the robot's clock, where it has one.
    pub robot_s: Option<f64>,
}

/// Times the step under way and starts the next.
pub(crate) struct Stopwatch {
    step: Step,
    wall: Instant,
    robot: Option<f64>,
}

impl Stopwatch {
    pub(crate) fn start<R: Robot>(robot: &mut R, step: Step) -> Self {
        Self {
            step,
            wall: Instant::now(),
            robot: robot.clock_s(),
        }
    }

    /// Ends the current step (recording it in `times`) and starts `next`.
    pub(crate) fn next<R: Robot>(&mut self, robot: &mut R, next: Step, times: &mut Vec<StepTime>) {
        let now = robot.clock_s();
        times.push(StepTime {
            step: self.step,
            wall_s: self.wall.elapsed().as_secs_f64(),
            robot_s: match (self.robot, now) {
                (Some(a), Some(b)) => Some(b - a),
                _ => None,
            },
        });
        *self = Self {
            step: next,
            wall: Instant::now(),
            robot: now,
        };
    }

    /// Ends the current step.
    pub(crate) fn finish<R: Robot>(mut self, robot: &mut R, times: &mut Vec<StepTime>) {
        let step = self.step;
        self.next(robot, step, times);
    }
}
