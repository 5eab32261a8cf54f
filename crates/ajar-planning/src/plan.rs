//! The whole planning stage: articulation and scene in, navigation target and trajectory out.

use std::time::Instant;

use nalgebra::{Point3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use ajar_core::{
    Articulation, ArticulationKind, BasePose, Error, HandleOrientation, HingeAxis, Primitive,
    Result,
};
use ajar_robot::{Configuration, StretchModel};

use crate::baseline::{self, BaselineSettings};
use crate::collision::{Clearance, CollisionModel};
use crate::navigation;
use crate::seqik::{Problem, SeqIkSettings, Vars};
use crate::trajectory::{end_effector_targets, EeTarget, TrajectorySettings};

/// A hinge axis in an articulation file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisFile {
    /// A point on the axis (m).
    pub point: [f64; 3],
    /// Its direction.
    pub direction: [f64; 3],
}

/// The articulation file `ajar plan` reads (base frame = base_link where the robot stands now).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArticulationFile {
    /// `drawer`, `left_hinged` or `right_hinged`.
    pub kind: ArticulationKind,
    /// Handle grasp point (m).
    pub handle_base: [f64; 3],
    /// Outward normal of the front.
    pub normal_base: [f64; 3],
    /// `horizontal` or `vertical` (or `knob`).
    pub handle_orientation: HandleOrientation,
    /// Hinge axis, `null` for drawers.
    #[serde(default)]
    pub axis_base: Option<AxisFile>,
    /// Handle-to-axis distance (m), `null` for drawers.
    #[serde(default)]
    pub radius: Option<f64>,
}

fn finite3(field: &str, v: &[f64; 3]) -> Result<()> {
    if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
        return Err(Error::invalid(
            field,
            format!("{bad} is not a finite number"),
        ));
    }
    Ok(())
}

impl ArticulationFile {
    /// Parses and validates JSON; `source` names the file in errors.
    pub fn from_json(text: &str, source: &str) -> Result<Articulation> {
        let file: ArticulationFile =
            serde_json::from_str(text).map_err(|e| Error::invalid(source, e.to_string()))?;
        file.to_articulation().map_err(|e| e.within(source))
    }

    /// Checks the fields and builds the articulation.
    pub fn to_articulation(&self) -> Result<Articulation> {
        finite3("handle_base", &self.handle_base)?;
        finite3("normal_base", &self.normal_base)?;
        let normal = Vector3::from(self.normal_base);
        if normal.norm() < 1e-6 {
            return Err(Error::invalid("normal_base", "is the zero vector"));
        }
        let hinged = matches!(
            self.kind,
            ArticulationKind::LeftHinged | ArticulationKind::RightHinged
        );
        let hinge_axis = match (&self.axis_base, hinged) {
            (Some(axis), _) => {
                finite3("axis_base.point", &axis.point)?;
                finite3("axis_base.direction", &axis.direction)?;
                let d = Vector3::from(axis.direction);
                if d.norm() < 1e-6 {
                    return Err(Error::invalid("axis_base.direction", "is the zero vector"));
                }
                Some(HingeAxis {
                    point: Point3::from(axis.point),
                    direction: Unit::new_normalize(d),
                })
            }
            (None, true) => return Err(Error::invalid("axis_base", "a door needs its hinge axis")),
            (None, false) => None,
        };
        if hinged {
            match self.radius {
                Some(r) if r.is_finite() && r > 0.0 => {}
                Some(r) => {
                    return Err(Error::invalid(
                        "radius",
                        format!("must be a positive distance, got {r}"),
                    ))
                }
                None => return Err(Error::invalid("radius", "a door needs a radius")),
            }
        }
        let articulation = Articulation {
            frame: "base_link".into(),
            kind: self.kind,
            handle_position: Point3::from(self.handle_base),
            handle_orientation: self.handle_orientation,
            surface_normal: Unit::new_normalize(normal),
            hinge_axis,
            radius: self.radius,
        };
        articulation.validate("articulation")?;
        Ok(articulation)
    }
}

/// Which SeqIK. Plan files, study records and the command line name them `ajar` and
/// `baseline`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum Solver {
    /// Ours ([`crate::seqik`]): the 4-D task on the whole body with smoothness and collision
    /// terms, a retry from a fresh guess at the first waypoint, and a search of nearby base
    /// poses when the table's falls short.
    #[serde(rename = "ajar")]
    #[cfg_attr(feature = "clap", value(name = "ajar"))]
    SeqIkCollisionAware,
    /// The authors' recipe ([`crate::baseline`]): 6-D damped least squares, no collision terms.
    Baseline,
}

impl Solver {
    /// The name `ajar plan` and the plan picture print: `Ajar` or `Baseline`.
    pub fn title(self) -> &'static str {
        match self {
            Solver::SeqIkCollisionAware => "Ajar",
            Solver::Baseline => "Baseline",
        }
    }
}

/// Settings of a plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSettings {
    /// Waypoints.
    pub trajectory: TrajectorySettings,
    /// Solver.
    pub solver: Solver,
    /// Ours.
    pub seqik: SeqIkSettings,
    /// The baseline's.
    pub baseline: BaselineSettings,
    /// Search nearby base poses when the table's falls short (ours only; the authors did not).
    pub search: bool,
    /// Plan from this base pose instead of the table's (no search): for replanning where the
    /// robot already stands.
    pub fixed_navigation: Option<BasePose>,
}

impl Default for PlanSettings {
    fn default() -> Self {
        Self {
            trajectory: TrajectorySettings::default(),
            solver: Solver::SeqIkCollisionAware,
            seqik: SeqIkSettings::default(),
            baseline: BaselineSettings::default(),
            search: true,
            fixed_navigation: None,
        }
    }
}

/// Whole-body joint values of a waypoint; the base pose is in the start frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WholeBodyQ {
    /// Base x (m).
    pub base_x: f64,
    /// Base y (m).
    pub base_y: f64,
    /// Base yaw (rad).
    pub base_yaw: f64,
    /// Lift (m).
    pub joint_lift: f64,
    /// Arm (m).
    pub joint_arm: f64,
    /// Wrist yaw (rad).
    pub joint_wrist_yaw: f64,
    /// Wrist pitch (rad).
    pub joint_wrist_pitch: f64,
    /// Wrist roll (rad).
    pub joint_wrist_roll: f64,
}

impl WholeBodyQ {
    fn new(base: &BasePose, q: &Configuration) -> Self {
        Self {
            base_x: base.x,
            base_y: base.y,
            base_yaw: base.yaw,
            joint_lift: q.lift,
            joint_arm: q.arm,
            joint_wrist_yaw: q.wrist_yaw,
            joint_wrist_pitch: q.wrist_pitch,
            joint_wrist_roll: q.wrist_roll,
        }
    }

    /// The base pose.
    pub fn base(&self) -> BasePose {
        BasePose::new(self.base_x, self.base_y, self.base_yaw)
    }

    /// The joint configuration (gripper and head at 0).
    pub fn configuration(&self) -> Configuration {
        Configuration {
            lift: self.joint_lift,
            arm: self.joint_arm,
            wrist_yaw: self.joint_wrist_yaw,
            wrist_pitch: self.joint_wrist_pitch,
            wrist_roll: self.joint_wrist_roll,
            ..Default::default()
        }
    }
}

/// One waypoint of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WaypointResult {
    /// The grasp-centre target (start frame).
    pub target_base: [f64; 3],
    /// Within 5 mm and 3 degrees, inside the limits and clear of the scene.
    pub reached: bool,
    /// A robot is sent it: `reached` for ajar's solver, and for the authors' as they ran it
    /// (`BaselineSettings::as_released`) whatever their solver returned inside the joint
    /// limits. Plans written before this field read as sent nothing.
    #[serde(default)]
    pub executable: bool,
    /// The solution.
    pub q: WholeBodyQ,
    /// Grasp-centre position error (m).
    pub position_residual_m: f64,
    /// Gripper yaw error (rad).
    pub yaw_residual_rad: f64,
    /// No robot sphere intersects the scene.
    pub collision_free: bool,
    /// Smallest clearance within the margin (m), if any.
    pub clearance_m: Option<f64>,
    /// Why not reached (`joint limit: ...`, `collision: ...`, `unreachable: ...`), or null.
    pub reason: Option<String>,
    /// How open the front is here (m or rad).
    pub opening: f64,
}

/// A plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    /// Where the base should stand first (start frame).
    pub navigation_target: BasePose,
    /// Whether the authors' table pose was kept.
    pub table_target_used: bool,
    /// Base poses tried.
    pub base_poses_tried: usize,
    /// Solver used.
    pub solver: Solver,
    /// Waypoints.
    pub waypoints: Vec<WaypointResult>,
    /// How many were reached.
    pub reached_count: usize,
    /// How many were reached before the first that was not: the waypoints a robot can execute,
    /// since it must pass through each in turn.
    pub executable_count: usize,
    /// Wall time of the whole plan (ms).
    pub plan_ms: f64,
}

impl Plan {
    /// The paper's success criterion: at least 7 of 10 waypoints reached (and so collision-free),
    /// counted as the robot executes them: the first 7 in a row.
    pub fn success(&self) -> bool {
        self.executable_count >= 7
    }
}

/// Position and yaw tolerances of a reached waypoint.
pub const POSITION_TOLERANCE_M: f64 = 0.005;
/// Yaw tolerance (rad), 3 degrees.
pub const YAW_TOLERANCE_RAD: f64 = 3.0 * std::f64::consts::PI / 180.0;

fn judge(
    position: f64,
    yaw: f64,
    clearance: &Option<Clearance>,
    at_limit: Option<&str>,
) -> (bool, bool, Option<String>) {
    let collision_free = clearance.as_ref().is_none_or(|c| c.distance >= 0.0);
    let close = position < POSITION_TOLERANCE_M && yaw < YAW_TOLERANCE_RAD;
    let reason = if !collision_free {
        clearance.as_ref().map(|c| {
            format!(
                "collision: {} with {} ({:.1} cm)",
                c.link,
                c.obstacle,
                c.distance * 100.0
            )
        })
    } else if close {
        None
    } else if let Some(joint) = at_limit {
        Some(format!(
            "joint limit: {joint} (residual {:.1} cm, {:.1} deg)",
            position * 100.0,
            yaw.to_degrees()
        ))
    } else {
        let near = clearance.as_ref().map_or(String::new(), |c| {
            format!(
                "; {} within {:.1} cm of {}",
                c.link,
                c.distance * 100.0,
                c.obstacle
            )
        });
        Some(format!(
            "unreachable: residual {:.1} cm, {:.1} deg{near}",
            position * 100.0,
            yaw.to_degrees()
        ))
    };
    (close && collision_free, collision_free, reason)
}

/// One waypoint as a solver left it, before it is judged.
struct SolvedWaypoint<'a> {
    /// The waypoint aimed at (start frame).
    target: &'a EeTarget,
    /// The base pose solved for (start frame).
    base: &'a BasePose,
    /// The joints solved for.
    q: &'a Configuration,
    /// Grasp-centre position error (m).
    position_residual_m: f64,
    /// Gripper yaw error (rad).
    yaw_residual_rad: f64,
    /// The closest robot-scene pair within the margin, if any.
    clearance: &'a Option<Clearance>,
    /// A joint the solution is pinned at a limit by, if any.
    at_limit: Option<&'a str>,
}

/// Judges one solved waypoint and packs it for the report.
fn waypoint_result(solved: SolvedWaypoint<'_>) -> WaypointResult {
    let SolvedWaypoint {
        target,
        base,
        q,
        position_residual_m: position,
        yaw_residual_rad: yaw,
        clearance,
        at_limit,
    } = solved;
    let (reached, collision_free, reason) = judge(position, yaw, clearance, at_limit);
    WaypointResult {
        target_base: [target.position.x, target.position.y, target.position.z],
        reached,
        executable: reached,
        q: WholeBodyQ::new(base, q),
        position_residual_m: position,
        yaw_residual_rad: yaw,
        collision_free,
        clearance_m: clearance.as_ref().map(|c| c.distance),
        reason,
        opening: target.opening,
    }
}

/// Waypoints a robot is sent, before the first it is not.
fn executable(waypoints: &[WaypointResult]) -> usize {
    waypoints.iter().take_while(|w| w.executable).count()
}

/// Solves every waypoint from one navigation pose.
///
/// With `must_beat`, gives up (returning the waypoints so far) once the executable prefix cannot
/// grow past `must_beat`: the base-pose search only keeps improvements.
fn solve_from(
    model: &StretchModel,
    collision: &CollisionModel,
    targets: &[EeTarget],
    nav: &BasePose,
    settings: &PlanSettings,
    must_beat: Option<usize>,
) -> Vec<WaypointResult> {
    // The executable prefix ends at the first miss; until then it can still grow to all.
    let hopeless = |out: &[WaypointResult]| {
        must_beat.is_some_and(|best| {
            let prefix = executable(out);
            let most = if prefix < out.len() {
                prefix
            } else {
                targets.len()
            };
            most <= best
        })
    };
    let mut out = Vec::with_capacity(targets.len());
    match settings.solver {
        Solver::SeqIkCollisionAware => {
            let mut problem = Problem {
                model,
                collision,
                nav: *nav,
                chained: false,
                settings: settings.seqik,
            };
            let mut previous: Vars = problem.initial_guess(&targets[0]);
            let judged = |solution: &crate::seqik::Solution, target: &EeTarget| {
                waypoint_result(SolvedWaypoint {
                    target,
                    base: &solution.base,
                    q: &solution.q,
                    position_residual_m: solution.position_residual,
                    yaw_residual_rad: solution.yaw_residual,
                    clearance: &solution.clearance,
                    at_limit: solution.at_limit,
                })
            };
            for (k, target) in targets.iter().enumerate() {
                let mut solution = problem.solve(target, &previous, &previous);
                let mut result = judged(&solution, target);
                if !result.reached && k == 0 {
                    // A local minimum (collision rows, a pitched wrist): start once more from
                    // the fresh guess (base where it is, lift at the target, wrist level).
                    let mut fresh = problem.initial_guess(target);
                    fresh[0] = previous[0];
                    fresh[1] = previous[1];
                    let retry = problem.solve(target, &fresh, &previous);
                    let retried = judged(&retry, target);
                    if retried.reached || retried.position_residual_m < result.position_residual_m {
                        (solution, result) = (retry, retried);
                    }
                }
                let reached = result.reached;
                out.push(result);
                // A failed waypoint does not drag the next from a bad start. The next base moves
                // from this one, along its heading and then turning: what a differential drive
                // does between two waypoints, so the base motion executes as planned.
                if reached || k == 0 {
                    problem.nav = solution.base;
                    problem.chained = true;
                    previous = solution.vars;
                    previous[0] = 0.0;
                    previous[1] = 0.0;
                }
                if hopeless(&out) {
                    break;
                }
            }
        }
        Solver::Baseline => {
            let zero = Configuration {
                wrist_roll: targets[0].roll,
                ..Default::default()
            };
            let mut q = zero;
            let lift = model.joint(ajar_robot::DriverJoint::Lift).limits;
            q.lift = (targets[0].position.z - model.grasp_center(&zero).translation.z)
                .clamp(lift.lower, lift.upper);
            let mut base = *nav;
            for target in targets {
                let s = baseline::solve(
                    model,
                    collision,
                    &settings.baseline,
                    target,
                    &base,
                    &q,
                    settings.seqik.margin,
                );
                out.push(waypoint_result(SolvedWaypoint {
                    target,
                    base: &s.base,
                    q: &s.q,
                    position_residual_m: s.position_residual,
                    yaw_residual_rad: s.yaw_residual,
                    clearance: &s.clearance,
                    at_limit: None,
                }));
                base = s.base;
                q = s.q;
            }
            if settings.baseline.as_released {
                // Their released code sent the robot what the solver returned: no residual or
                // collision gate, only the limits a driver refuses beyond.
                for w in &mut out {
                    w.executable = model.check_limits(&w.q.configuration()).is_ok();
                }
            }
        }
    }
    out
}

/// Whether the head can see the handle from a base pose (pan and tilt within limits put it on
/// the optical axis).
fn handle_in_view(model: &StretchModel, nav: &BasePose, handle: &Point3<f64>) -> bool {
    let handle_base = nav.world_from_base().inverse() * handle;
    let (pan, tilt) = model.head_angles_to_look_at(&handle_base);
    let p = model.base_from_camera(pan, tilt).inverse() * handle_base;
    p.z > 0.2 && (p.x / p.z).abs() < 0.05 && (p.y / p.z).abs() < 0.05
}

/// The farthest handle a plan is made for (m, horizontally from where the robot stands): the
/// head camera perceives fronts up to about 4 m, and navigation drives at most 3 m.
pub const MAX_HANDLE_DISTANCE_M: f64 = 4.0;
/// The highest handle a plan is made for (m above the floor): the lift tops out near 1.1 m
/// and the gripper reaches a little above it; anything higher is a misread.
pub const MAX_HANDLE_HEIGHT_M: f64 = 2.0;
/// The range of hinge radii (handle to axis, m) a plan is made for: from a knob beside its
/// hinge to a wardrobe's full-height door.
pub const DOOR_RADIUS_RANGE_M: std::ops::RangeInclusive<f64> = 0.03..=1.5;

/// Refuses an articulation a Stretch cannot be asked to open from here: a handle beyond
/// perception's range or above any reach, a hinge radius no cabinet has. Such values come from a
/// misread or a broken file, and a plan for them (a 999 m drive) would only look like one.
fn check_within_reach(articulation: &Articulation) -> Result<()> {
    let handle = articulation.handle_position;
    let distance = handle.coords.xy().norm();
    if distance > MAX_HANDLE_DISTANCE_M {
        return Err(Error::invalid(
            "articulation.handle_position",
            format!(
                "the handle is {distance:.2} m away, beyond the {MAX_HANDLE_DISTANCE_M} m a plan is made for"
            ),
        ));
    }
    if !(-0.1..=MAX_HANDLE_HEIGHT_M).contains(&handle.z) {
        return Err(Error::invalid(
            "articulation.handle_position",
            format!(
                "the handle is {:.2} m above the floor, outside -0.1 to {MAX_HANDLE_HEIGHT_M} m",
                handle.z
            ),
        ));
    }
    if let Some(radius) = articulation
        .radius
        .filter(|_| articulation.kind.is_hinged())
    {
        if !DOOR_RADIUS_RANGE_M.contains(&radius) {
            return Err(Error::invalid(
                "articulation.radius",
                format!(
                    "{radius} m lies outside the {:.2}-{:.1} m of a cabinet door",
                    DOOR_RADIUS_RANGE_M.start(),
                    DOOR_RADIUS_RANGE_M.end()
                ),
            ));
        }
    }
    Ok(())
}

/// Plans the opening of `articulation` (start frame) among `scene` (start frame).
pub fn plan(
    model: &StretchModel,
    articulation: &Articulation,
    scene: &[Primitive],
    settings: &PlanSettings,
) -> Result<Plan> {
    let start = Instant::now();
    articulation.validate("articulation")?;
    check_within_reach(articulation)?;
    let targets = end_effector_targets(articulation, &settings.trajectory)?;
    let collision = CollisionModel::new(model, scene, articulation);
    let table = match settings.fixed_navigation {
        Some(pose) => pose,
        None if settings.solver == Solver::Baseline => {
            navigation::authors_table_target(articulation)?
        }
        None => navigation::table_target(articulation)?,
    };
    let handle = articulation.handle_position;
    let all = targets.len();
    let score = |waypoints: &[WaypointResult]| executable(waypoints);
    let mut best_nav = table;
    let mut waypoints = solve_from(model, &collision, &targets, &table, settings, None);
    let mut best = if handle_in_view(model, &table, &handle) {
        score(&waypoints)
    } else {
        0
    };
    let mut tried = 1;
    let mut table_used = true;
    if settings.search
        && settings.fixed_navigation.is_none()
        && settings.solver == Solver::SeqIkCollisionAware
        && best < all
    {
        // The table's own pose was just tried.
        let candidates: Vec<BasePose> = navigation::candidates(articulation)?
            .into_iter()
            .filter(|c| *c != table)
            .collect();
        let mut best_waypoints = None;
        let found = navigation::search(&candidates, all, |nav| {
            if !handle_in_view(model, nav, &handle) {
                return 0;
            }
            let w = solve_from(model, &collision, &targets, nav, settings, Some(best));
            let s = score(&w);
            if s > best {
                best = s;
                best_waypoints = Some((*nav, w));
            }
            s
        });
        if let Some((_, _, n)) = found {
            tried += n;
        }
        if let Some((nav, w)) = best_waypoints {
            best_nav = nav;
            waypoints = w;
            table_used = false;
        }
    }
    let reached_count = waypoints.iter().filter(|w| w.reached).count();
    let executable_count = executable(&waypoints);
    Ok(Plan {
        navigation_target: best_nav,
        table_target_used: table_used,
        base_poses_tried: tried,
        solver: settings.solver,
        waypoints,
        reached_count,
        executable_count,
        plan_ms: start.elapsed().as_secs_f64() * 1e3,
    })
}
