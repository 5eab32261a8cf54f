//! SeqIK, ours: whole-body inverse kinematics through the waypoints, one after another.
//!
//! Variables per waypoint, relative to a reference base pose (x0, y0, yaw0): base rotation `phi`,
//! then base translation `d` along the new heading, lift, arm, wrist yaw and wrist pitch. The
//! reference is the navigation pose for the first waypoint and the previous waypoint's base after
//! that, so every base step is one a differential drive makes directly (turn, then drive
//! straight) and executes between waypoints as planned; roll is
//! held at the handle's value and pitch is pulled to level, tilting only when a handle lies
//! below (or above) what a level gripper can reach. The task is what the Stretch can
//! meet: grasp-centre position (3) and gripper yaw (1). Each waypoint is a Levenberg-Marquardt
//! solve warm-started from the previous one, minimising
//!
//!   |p* - p(v)|^2 + (w_yaw (yaw* - yaw(v)))^2 + sum_i s_i (v_i - v_prev,i)^2 + collision terms,
//!
//! with joints clamped to their limits after every step. The smoothness weights s_i make the
//! redundant DoF (base vs arm) move as little as possible between waypoints. After converging the
//! pose is checked against the scene (the front at this waypoint's opening); spheres closer than
//! the margin become extra residuals `w_c (margin - distance)`, whose gradients come from finite
//! differences of the sphere centres, and the solve repeats (at most a few rounds). Everything is
//! bounded: iterations per solve, rounds per waypoint.

use nalgebra::{SMatrix, SVector, Vector3};

use ajar_core::BasePose;
use ajar_robot::{Configuration, DriverJoint, StretchModel};

use crate::collision::{Clearance, CollisionModel};
use crate::navigation::wrap;
use crate::trajectory::EeTarget;

/// Tuning of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeqIkSettings {
    /// LM iterations per solve.
    pub max_iterations: usize,
    /// Metres of position error one radian of yaw error counts as.
    pub yaw_weight: f64,
    /// Smoothness weights for (d, phi, lift, arm, wrist yaw, wrist pitch).
    pub smoothness: [f64; 6],
    /// Weight pulling the wrist pitch to level (it tilts only when a handle is out of level reach).
    pub level: f64,
    /// Clearance the solver keeps from the scene (m).
    pub margin: f64,
    /// Collision-avoidance rounds per waypoint.
    pub collision_rounds: usize,
    /// Weight of a collision residual.
    pub collision_weight: f64,
    /// Keep the base where navigation put it (arm-only planning, an ablation): `d` and `phi`
    /// are pinned at 0.
    pub base_fixed: bool,
    /// Largest base (drive m, turn rad) between two waypoints.
    pub max_base_step: (f64, f64),
    /// Arm extension kept in reserve at the first waypoint, for touch to find a front that is
    /// further than perceived (m).
    pub touch_reserve_m: f64,
    /// Gripper angle the fingers are checked at: closed on a handle bar (-0.1 rad puts the
    /// fingertips ~3 cm apart; 0 rad would be ~7 cm).
    pub gripper_rad: f64,
}

impl Default for SeqIkSettings {
    fn default() -> Self {
        Self {
            max_iterations: 40,
            yaw_weight: 0.3,
            smoothness: [2e-6, 2e-6, 5e-7, 2e-7, 1e-7, 1e-7],
            level: 1e-4,
            margin: 0.01,
            collision_rounds: 3,
            collision_weight: 3.0,
            base_fixed: false,
            max_base_step: (0.3, 0.7),
            touch_reserve_m: 0.08,
            gripper_rad: -0.1,
        }
    }
}

/// The variables of one waypoint.
pub(crate) type Vars = SVector<f64, 6>;

/// A solved waypoint.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Solution {
    /// Variables (d, phi, lift, arm, wrist yaw, wrist pitch).
    pub vars: Vars,
    /// Base pose (start frame).
    pub base: BasePose,
    /// Joint configuration.
    pub q: Configuration,
    /// Grasp-centre position error (m).
    pub position_residual: f64,
    /// Gripper yaw error (rad).
    pub yaw_residual: f64,
    /// Closest approach to the scene within the margin, if any.
    pub clearance: Option<Clearance>,
    /// A joint pinned at a limit, if any.
    pub at_limit: Option<&'static str>,
    /// LM iterations used.
    pub iterations: usize,
}

/// Fixed context of a plan.
pub(crate) struct Problem<'a> {
    /// The believed robot.
    pub model: &'a StretchModel,
    /// The scene.
    pub collision: &'a CollisionModel,
    /// The base pose the variables are relative to: the navigation pose for the first waypoint,
    /// the previous waypoint's base after it.
    pub nav: BasePose,
    /// Whether `nav` is the previous waypoint's base (steps are then bounded tighter).
    pub chained: bool,
    /// Solver settings.
    pub settings: SeqIkSettings,
}

struct Limits {
    lower: Vars,
    upper: Vars,
}

fn limits(model: &StretchModel, base_step: (f64, f64), arm_reserve: f64) -> Limits {
    let l = |j: DriverJoint| model.joint(j).limits;
    let (lift, arm, yaw, pitch) = (
        l(DriverJoint::Lift),
        l(DriverJoint::Arm),
        l(DriverJoint::WristYaw),
        l(DriverJoint::WristPitch),
    );
    let (d, phi) = base_step;
    Limits {
        lower: Vars::from([-d, -phi, lift.lower, arm.lower, yaw.lower, pitch.lower]),
        upper: Vars::from([
            d,
            phi,
            lift.upper,
            (arm.upper - arm_reserve).max(arm.lower),
            yaw.upper,
            pitch.upper,
        ]),
    }
}

impl Problem<'_> {
    /// Bounds of the base's (drive, turn) from `nav`: none when it is fixed, a short step between
    /// waypoints (a pull never swings the base round), wide to reach the first waypoint.
    fn arm_reserve(&self) -> f64 {
        if self.chained {
            0.0
        } else {
            self.settings.touch_reserve_m
        }
    }

    fn base_step(&self) -> (f64, f64) {
        match (self.settings.base_fixed, self.chained) {
            (true, _) => (0.0, 0.0),
            (false, true) => (self.settings.max_base_step.0, self.settings.max_base_step.1),
            (false, false) => (1.5, 1.2),
        }
    }

    /// Base pose and configuration of a variable vector for a target.
    pub(crate) fn pose(&self, v: &Vars, roll: f64) -> (BasePose, Configuration) {
        // Turn first, then drive along the new heading.
        let yaw = self.nav.yaw + v[1];
        let (s, c) = yaw.sin_cos();
        let base = BasePose::new(self.nav.x + v[0] * c, self.nav.y + v[0] * s, yaw);
        let q = Configuration {
            lift: v[2],
            arm: v[3],
            wrist_yaw: v[4],
            wrist_pitch: v[5],
            wrist_roll: roll,
            gripper: self.settings.gripper_rad,
            ..Default::default()
        };
        (base, q)
    }

    /// A first guess for the first waypoint: base at the navigation pose, lift at the target's
    /// height, arm half out.
    pub(crate) fn initial_guess(&self, target: &EeTarget) -> Vars {
        let zero = Configuration {
            wrist_roll: target.roll,
            ..Default::default()
        };
        let lift = target.position.z - self.model.grasp_center(&zero).translation.z;
        let lim = limits(self.model, self.base_step(), self.arm_reserve());
        Vars::from([0.0, 0.0, lift, 0.25, 0.0, 0.0])
            .sup(&lim.lower)
            .inf(&lim.upper)
    }

    /// Task residual (position, weighted yaw) and its 4 x 6 Jacobian.
    fn task(&self, v: &Vars, target: &EeTarget) -> (SVector<f64, 4>, SMatrix<f64, 4, 6>) {
        let (base, q) = self.pose(v, target.roll);
        let (pose, j) = self.model.grasp_center_whole_body(&base, &q);
        let p = pose.translation.vector;
        let approach = pose.rotation * Vector3::x();
        let yaw_error =
            wrap(target.approach.y.atan2(target.approach.x) - approach.y.atan2(approach.x));
        let w = self.settings.yaw_weight;
        let e = SVector::<f64, 4>::new(
            target.position.x - p.x,
            target.position.y - p.y,
            target.position.z - p.z,
            w * yaw_error,
        );
        let (s, c) = (self.nav.yaw + v[1]).sin_cos();
        let mut jac = SMatrix::<f64, 4, 6>::zeros();
        // d drives along the heading after the turn phi; turning also swings that drive.
        jac[(0, 0)] = c;
        jac[(1, 0)] = s;
        for (col, source) in [(1, 1), (2, 2), (3, 3), (4, 4), (5, 5)] {
            for row in 0..3 {
                jac[(row, col)] = j[(row, source)];
            }
            jac[(3, col)] = w * j[(5, source)];
        }
        jac[(0, 1)] -= v[0] * s;
        jac[(1, 1)] += v[0] * c;
        (e, jac)
    }

    /// Collision rows: for each near pair, residual `w (margin - distance)` and its gradient with
    /// respect to the variables (finite differences of the sphere centre along the normal).
    fn collision_rows(&self, v: &Vars, roll: f64, near: &[Clearance]) -> Vec<(f64, Vars)> {
        if near.is_empty() {
            return Vec::new();
        }
        let (base, q) = self.pose(v, roll);
        let centres = self.collision.sphere_centres(self.model, &base, &q);
        let h = 1e-5;
        let mut moved = Vec::with_capacity(6);
        for k in 0..6 {
            let mut dv = *v;
            dv[k] += h;
            let (b, q) = self.pose(&dv, roll);
            moved.push(self.collision.sphere_centres(self.model, &b, &q));
        }
        let w = self.settings.collision_weight;
        near.iter()
            .map(|c| {
                let mut gradient = Vars::zeros();
                for k in 0..6 {
                    gradient[k] = (moved[k][c.sphere] - centres[c.sphere]).dot(&c.normal) / h;
                }
                (w * (self.settings.margin - c.distance), gradient * w)
            })
            .collect()
    }

    /// Solves one waypoint from `start`, staying near `previous` (smoothness).
    pub(crate) fn solve(&self, target: &EeTarget, start: &Vars, previous: &Vars) -> Solution {
        let lim = limits(self.model, self.base_step(), self.arm_reserve());
        let smooth = Vars::from(self.settings.smoothness);
        let mut v = start.sup(&lim.lower).inf(&lim.upper);
        let mut iterations = 0;
        let mut near: Vec<Clearance> = Vec::new();
        let mut clearance = None;
        for round in 0..=self.settings.collision_rounds {
            let rows = self.collision_rows(&v, target.roll, &near);
            // The rows are linearised where they were made.
            let v_rows = v;
            let shortfall = |v: &Vars, r: f64, grad: &Vars| (r - grad.dot(&(v - v_rows))).max(0.0);
            let cost = |v: &Vars, e: &SVector<f64, 4>| {
                let d = v - previous;
                e.norm_squared()
                    + d.component_mul(&d).dot(&smooth)
                    + self.settings.level * v[5] * v[5]
                    + rows
                        .iter()
                        .map(|(r, g)| shortfall(v, *r, g).powi(2))
                        .sum::<f64>()
            };
            let mut lambda = 1e-3;
            for _ in 0..self.settings.max_iterations {
                iterations += 1;
                let (e, j) = self.task(&v, target);
                let mut h = j.transpose() * j;
                let mut g = j.transpose() * e - smooth.component_mul(&(v - previous));
                h[(5, 5)] += self.settings.level;
                g[5] -= self.settings.level * v[5];
                for (r, grad) in &rows {
                    let r_now = shortfall(&v, *r, grad);
                    if r_now > 0.0 {
                        h += grad * grad.transpose();
                        g += grad * r_now;
                    }
                }
                let current = cost(&v, &e);
                let mut accepted = false;
                for _ in 0..6 {
                    let mut damped = h;
                    for k in 0..6 {
                        damped[(k, k)] += lambda * (1.0 + h[(k, k)]) + smooth[k];
                    }
                    let Some(step) = damped.cholesky().map(|c| c.solve(&g)) else {
                        lambda *= 4.0;
                        continue;
                    };
                    let candidate = (v + step).sup(&lim.lower).inf(&lim.upper);
                    let (e_new, _) = self.task(&candidate, target);
                    if cost(&candidate, &e_new) <= current {
                        v = candidate;
                        lambda = (lambda / 3.0).max(1e-9);
                        accepted = true;
                        break;
                    }
                    lambda *= 4.0;
                }
                let (e, _) = self.task(&v, target);
                if !accepted || (e.norm() < 1e-5 && rows.is_empty()) {
                    break;
                }
            }
            let (base, q) = self.pose(&v, target.roll);
            near.clear();
            clearance = self.collision.check(
                self.model,
                &base,
                &q,
                target.opening,
                self.settings.margin,
                Some(&mut near),
            );
            near.sort_by(|a, b| a.distance.total_cmp(&b.distance));
            near.truncate(8);
            if clearance.is_none() || round == self.settings.collision_rounds {
                break;
            }
        }
        let (e, _) = self.task(&v, target);
        let (base, q) = self.pose(&v, target.roll);
        let names = ajar_robot::WHOLE_BODY_DOFS;
        // A joint without range (a wrist pitch the robot lacks: lower = upper) is always at
        // its bounds and never the reason a waypoint falls short.
        let at_limit = (2..6)
            .filter(|&k| lim.upper[k] - lim.lower[k] > 1e-9)
            .find(|&k| (v[k] - lim.lower[k]).abs() < 1e-9 || (v[k] - lim.upper[k]).abs() < 1e-9)
            .map(|k| {
                // The first waypoint's arm stops short of its reach by the touch reserve: say
                // so, or an arm at 0.44 m reads as a limit it is not.
                let reserved =
                    k == 3 && self.arm_reserve() > 0.0 && (v[k] - lim.upper[k]).abs() < 1e-9;
                if reserved {
                    "joint_arm, less the extension kept for touch"
                } else {
                    names[k]
                }
            });
        Solution {
            vars: v,
            base,
            q,
            position_residual: Vector3::new(e[0], e[1], e[2]).norm(),
            yaw_residual: (e[3] / self.settings.yaw_weight).abs(),
            clearance,
            at_limit,
            iterations,
        }
    }
}
