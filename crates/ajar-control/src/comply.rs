//! A wrist that gives: wrist-yaw compliance while the hand pulls a handle.
//!
//! The pull follows a circle (or line) planned from perception's estimate. When the estimate is
//! off, say the hinge 3 cm from where it is, the planned hand path leaves the handle's true arc
//! sideways: across the fingers, the direction in which they squeeze and cannot slide. A real
//! front does not move that way, so the error builds up as a force across the grip (and a load
//! on every joint) until the handle is wrenched out along the fingers. Seen from the wrist:
//!
//! ```text
//!        wrist yaw axis
//!             o----------[fingers]=|=   <- the bar, held across the fingers (y)
//!             |<---- lever L ---->|
//!   a force F across the fingers at the bar is a torque L * F on the wrist yaw servo
//! ```
//!
//! So the wrist-yaw load measures the across-grip force, and turning the wrist yaw moves the
//! grip across by about L * angle: the one joint whose motion relieves the force it reports.
//! [`JointCompliance`] turns the wrist, increment by increment, until its load is back near the
//! load it read in free air before the hand touched the front (what it carries holding nothing).
//!
//! Load conventions differ (a Dynamixel reports the torque it exerts, a simulator may report the
//! torque it suffers), so the compliance does not assume a sign: right after the grasp it probes,
//! turning the wrist a little and reading how the load answers ([`JointCompliance::calibrate`]);
//! every correction divides by that measured slope. A grip that does not answer (a loose hold, a
//! load the servo does not report) leaves the compliance off, and the pull runs as planned.
//!
//! Bounded: each increment's correction and the total offset are capped, and the wrist never
//! leaves its joint limits.

use serde::Serialize;

use ajar_core::Result;
use ajar_robot::{Configuration, DriverJoint, JointGoal, Robot, StretchModel};

use crate::settle::{move_joints_arrived, SettleSettings};

/// How one joint gives way to its load (a probe, then bounded corrections).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GiveSettings {
    /// The probe's motion right after the grasp (rad or m).
    pub probe: f64,
    /// A grip whose load changes less than this per unit of motion does not answer (percent
    /// per rad or per m): this joint does not give.
    pub min_slope: f64,
    /// Load changes smaller than this are left alone (percent).
    pub deadband_pct: f64,
    /// Share of the load's error corrected at each increment (0-1).
    pub gain: f64,
    /// Most correction per increment (rad or m).
    pub max_step: f64,
    /// Most offset from the plan (rad or m).
    pub max_offset: f64,
    /// Corrections at most, after the probe and before the pull, to relieve the load the
    /// grasp left.
    pub relieve_steps: usize,
}

/// Knobs of the compliance during the pull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComplianceSettings {
    /// Give way to the loads across the grip (off: the pull follows the plan).
    pub enabled: bool,
    /// The wrist yaw, against a force across the fingers.
    pub wrist_yaw: GiveSettings,
}

impl Default for ComplianceSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            wrist_yaw: GiveSettings {
                probe: 0.03,
                min_slope: 100.0,
                deadband_pct: 10.0,
                gain: 0.6,
                max_step: 0.05,
                max_offset: 0.4,
                relieve_steps: 8,
            },
        }
    }
}

/// A joint's load as joint states report it (percent), 0 when the state does not carry it.
pub fn load_pct(robot: &mut impl Robot, joint: DriverJoint) -> Result<f64> {
    Ok(robot.joint_state()?.effort_of(joint.name()).unwrap_or(0.0))
}

/// The offset from the plan of one joint that keeps its load near the free load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointCompliance {
    /// The joint that gives.
    joint: DriverJoint,
    /// Its load with nothing held (percent).
    free_pct: f64,
    /// How the load answers its motion (percent per rad or m, signed: the probe's measurement).
    slope: f64,
    /// The offset added to the plan now (rad or m).
    offset: f64,
    /// The largest offset so far (rad or m, its size).
    max_offset: f64,
    settings: GiveSettings,
}

impl JointCompliance {
    /// Probes the grip with `joint`: moves it by the settings' probe (toward the middle of its
    /// range) and reads how its load answers; then moves it until the load the grasp left is
    /// relieved (at most `relieve_steps` corrections). `free_pct` is the joint's load read in
    /// free air before touching. `None` when the joint is absent, or the grip does not answer
    /// (the joint is then put back).
    pub fn calibrate(
        robot: &mut impl Robot,
        model: &StretchModel,
        joint: DriverJoint,
        free_pct: f64,
        settings: &GiveSettings,
        timeout: std::time::Duration,
        settle: &SettleSettings,
    ) -> Result<Option<Self>> {
        if !model.joint(joint).present {
            return Ok(None);
        }
        let state = robot.joint_state()?;
        let Some(start) = state.position_of(joint.name()) else {
            return Ok(None);
        };
        let limits = model.joint(joint).limits;
        let toward_middle = if start > 0.5 * (limits.lower + limits.upper) {
            -1.0
        } else {
            1.0
        };
        let probe = toward_middle * settings.probe;
        let go = |robot: &mut _, to: f64| {
            move_joints_arrived(
                robot,
                &[JointGoal::to(joint, limits.clamp(to))],
                timeout,
                settle,
            )
        };
        let held_pct = load_pct(robot, joint)?;
        go(robot, start + probe)?;
        let probed_pct = load_pct(robot, joint)?;
        let slope = (probed_pct - held_pct) / probe;
        if !slope.is_finite() || slope.abs() < settings.min_slope {
            go(robot, start)?;
            return Ok(None);
        }
        let mut compliance = Self {
            joint,
            free_pct,
            slope,
            offset: probe,
            max_offset: probe.abs(),
            settings: *settings,
        };
        // Before pulling, give way to what the grasp itself loaded the joint with (a handle
        // caught off the fingers' middle presses them sideways): a pull started under that load
        // drags the handle along the fingers from its first centimetre.
        for _ in 0..settings.relieve_steps {
            let load = load_pct(robot, joint)?;
            if (load - free_pct).abs() <= settings.deadband_pct {
                break;
            }
            let offset = compliance.update(load);
            go(robot, start + offset)?;
        }
        Ok(Some(compliance))
    }

    /// The offset to add to the plan's value of the joint now (rad or m).
    pub fn offset(&self) -> f64 {
        self.offset
    }

    /// Takes the load read after an increment and returns the new offset: a step that would
    /// bring the load `gain` of the way back to the free load, capped.
    pub fn update(&mut self, load_pct: f64) -> f64 {
        let s = &self.settings;
        let error = load_pct - self.free_pct;
        if error.is_finite() && error.abs() > s.deadband_pct {
            let step = (-s.gain * error / self.slope).clamp(-s.max_step, s.max_step);
            self.offset = (self.offset + step).clamp(-s.max_offset, s.max_offset);
            self.max_offset = self.max_offset.max(self.offset.abs());
        }
        self.offset
    }
}

/// What one joint's compliance did in a pull (for the attempt's record).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GiveRecord {
    /// The joint.
    pub joint: String,
    /// How its load answered the probe (percent per rad or m).
    pub slope: f64,
    /// The largest offset from the plan it took (rad or m).
    pub max_offset: f64,
}

/// The joints that give during a pull: the wrist yaw, when its load answered the probe. (The
/// lift was tried too, against the climb of a retracting arm on a tilted mast: on paper31 it
/// changed nothing, so only the wrist gives.)
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PullCompliance {
    wrist_yaw: Option<JointCompliance>,
}

impl PullCompliance {
    /// Probes the grip with the wrist yaw (see [`JointCompliance::calibrate`]), whose load in
    /// free air before touching was `free_wrist_load_pct`; none when `settings` say off.
    pub fn calibrate(
        robot: &mut impl Robot,
        model: &StretchModel,
        free_wrist_load_pct: f64,
        settings: &ComplianceSettings,
        timeout: std::time::Duration,
        settle: &SettleSettings,
    ) -> Result<Self> {
        if !settings.enabled {
            return Ok(Self::default());
        }
        Ok(Self {
            wrist_yaw: JointCompliance::calibrate(
                robot,
                model,
                DriverJoint::WristYaw,
                free_wrist_load_pct,
                &settings.wrist_yaw,
                timeout,
                settle,
            )?,
        })
    }

    /// `q` (the plan's) with the offset added, inside the joint's limits.
    pub fn apply(&self, q: &Configuration, model: &StretchModel) -> Configuration {
        let mut q = *q;
        if let Some(c) = &self.wrist_yaw {
            let limits = model.joint(c.joint).limits;
            q.set(c.joint, limits.clamp(q.get(c.joint) + c.offset()));
        }
        q
    }

    /// `q` (measured) with the offset taken away: where the plan has it.
    pub fn remove(&self, q: &Configuration) -> Configuration {
        let mut q = *q;
        if let Some(c) = &self.wrist_yaw {
            q.set(c.joint, q.get(c.joint) - c.offset());
        }
        q
    }

    /// Reads the load after an increment and updates the offset.
    pub fn update(&mut self, robot: &mut impl Robot) -> Result<()> {
        if let Some(c) = self.wrist_yaw.as_mut() {
            c.update(load_pct(robot, c.joint)?);
        }
        Ok(())
    }

    /// What each joint did so far.
    pub fn records(&self) -> Vec<GiveRecord> {
        self.wrist_yaw
            .iter()
            .map(|c| GiveRecord {
                joint: c.joint.name().to_string(),
                slope: c.slope,
                max_offset: c.max_offset,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn compliance(slope: f64) -> JointCompliance {
        JointCompliance {
            joint: DriverJoint::WristYaw,
            free_pct: 5.0,
            slope,
            offset: 0.0,
            max_offset: 0.0,
            settings: ComplianceSettings::default().wrist_yaw,
        }
    }

    #[test]
    fn a_load_past_the_deadband_turns_the_wrist_against_it_whatever_the_sign_convention() {
        // Load rises with wrist yaw: a load above the free load asks for less yaw ...
        let mut rising = compliance(1000.0);
        let offset = rising.update(5.0 + 50.0);
        assert!((offset - (-0.6 * 50.0 / 1000.0)).abs() < 1e-12);
        // ... and the same load under the opposite convention asks for more.
        let mut falling = compliance(-1000.0);
        assert!((falling.update(5.0 + 50.0) - 0.03).abs() < 1e-12);
    }

    #[test]
    fn small_loads_are_left_alone_and_large_ones_capped() {
        let mut c = compliance(1000.0);
        assert_eq!(c.update(5.0 + 9.0), 0.0);
        assert_eq!(c.update(f64::NAN), 0.0);
        let s = ComplianceSettings::default().wrist_yaw;
        assert_eq!(c.update(5.0 + 1e6), -s.max_step);
        for _ in 0..100 {
            c.update(5.0 + 1e6);
        }
        assert_eq!(c.offset(), -s.max_offset);
    }
}
