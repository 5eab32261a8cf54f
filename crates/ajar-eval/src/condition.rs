//! The conditions a study runs under: what the world is like (floor, calibration error, sensor
//! noise, recoil), which system runs (perception source, planner, touch correction, whole body,
//! looking again) and which errors are injected into perception. Every field is recorded in
//! `summary.json`; everything random under a condition is drawn from the episode's seed.

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use ajar_control::{InjectedError, SkillSettings};
use ajar_planning::Solver;
use ajar_sim::{DriverBehaviour, FloorType, MaterialKind, Scene};

/// Where the 2-D detections come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum Perception {
    /// The simulator's labels of what the camera sees (masks, handle keypoints, orientations),
    /// lifted to 3-D by the real geometry.
    Gt2d,
    /// The learned detector on the camera's colour image, lifted by the same geometry.
    Model,
}

/// What the planner is told about the world around the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum PlanningScene {
    /// The attempt's own map from every look's depth, odometry and joint states (what a robot
    /// can know), with the target front as perception saw it.
    Perceived,
    /// The simulator's exact geometry in the true base frame, every front at its true opening
    /// (an ablation: no robot has it).
    Truth,
    /// Nothing: the planner checks only the robot against itself.
    None,
}

/// The floor every episode drives on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum FloorChoice {
    /// Tile everywhere.
    Tile,
    /// Carpet everywhere (base turns under-shoot, drives slip).
    Carpet,
    /// Whatever each room was generated with (tile, wood or carpet).
    Mixed,
}

/// Parses a list of lengths in metres (`0,0.05,0.1`), each finite and at most 1 m in size.
pub fn parse_lengths(flag: &str, text: &str) -> Result<Vec<f64>> {
    let values = text
        .split(',')
        .map(|t| {
            let v: f64 = t
                .trim()
                .parse()
                .with_context(|| format!("{flag}: {t:?} is not a number of metres"))?;
            if !v.is_finite() || v.abs() > 1.0 {
                bail!("{flag}: {v} m is not a plausible error (at most 1 m)");
            }
            Ok(v)
        })
        .collect::<Result<Vec<f64>>>()?;
    if values.is_empty() {
        bail!("{flag}: give at least one value");
    }
    Ok(values)
}

/// One evaluation condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// The floor.
    pub floor: FloorChoice,
    /// Calibration error level: 1 = a typical uncalibrated Stretch (~3 degrees head pan, ~1.7
    /// degrees mast tilt, ~9 mm at the arm mount), 0 = perfect; the direction is the seed's.
    pub calibration_error: f64,
    /// Depth noise level: scales the depth noise and the holes of a D435i (1 = realistic).
    pub depth_noise: f64,
    /// Fronts keep the recoil springs they were generated with (most swing shut); off: none.
    pub recoil: bool,
    /// Detections: the simulator's labels or the learned detector.
    pub perception: Perception,
    /// The detector's weights, for `model` (`shipped` for the embedded model).
    pub model: Option<String>,
    /// SeqIK: ajar's or the authors' recipe.
    pub planner: Solver,
    /// Close the last centimetres by touch.
    pub contact_correction: bool,
    /// Plan with the base as a joint; off: the base stays where it navigated to.
    pub whole_body: bool,
    /// Look again after navigating and replan from what is seen (off: trust odometry).
    pub look_again: bool,
    /// Let the wrist give way to the load across the grip during the pull. Records written
    /// before it existed lack it: they ran without.
    #[serde(default)]
    pub wrist_compliance: bool,
    /// Radius errors injected into doors (m); each episode runs once per value.
    pub radius_error_m: Vec<f64>,
    /// Handle position errors injected (m, in a direction drawn from the episode's seed); each
    /// episode runs once per value.
    pub handle_error_m: Vec<f64>,
    /// How the simulated driver ends goals: as stretch_driver does (the default), or `ideal`
    /// for comparison. Records written before the driver model lack it: they ran ideal.
    #[serde(default = "records_before_the_driver_model")]
    pub driver: DriverBehaviour,
    /// What the planner is told about the world. Records written before the robot had its own
    /// map lack it: they planned against the simulator's truth.
    #[serde(default = "records_before_the_map")]
    pub scene: PlanningScene,
}

/// What a record without a scene planned against: the simulator's truth, the only one there was.
fn records_before_the_map() -> PlanningScene {
    PlanningScene::Truth
}

/// What a record without a driver ran under: the idealised driver, the only one there was.
fn records_before_the_driver_model() -> DriverBehaviour {
    DriverBehaviour::Ideal
}

impl Default for Condition {
    /// ajar as shipped, in the simulator's realistic world.
    fn default() -> Self {
        Self {
            floor: FloorChoice::Mixed,
            calibration_error: 1.0,
            depth_noise: 1.0,
            recoil: true,
            perception: Perception::Model,
            model: Some("shipped".into()),
            planner: Solver::SeqIkCollisionAware,
            contact_correction: true,
            whole_body: true,
            look_again: true,
            wrist_compliance: true,
            radius_error_m: vec![0.0],
            handle_error_m: vec![0.0],
            driver: DriverBehaviour::StretchDriver,
            scene: PlanningScene::Perceived,
        }
    }
}

/// One value of each injected error: a point of the sweep an episode runs at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Injection {
    /// Radius error (m).
    pub radius_error_m: f64,
    /// Handle position error (m).
    pub handle_error_m: f64,
}

impl Condition {
    /// Checks the levels.
    pub fn validate(&self) -> Result<()> {
        for (flag, v) in [
            ("--calibration-error", self.calibration_error),
            ("--depth-noise", self.depth_noise),
        ] {
            if !v.is_finite() || !(0.0..=10.0).contains(&v) {
                bail!("{flag}: level {v} is outside 0..10 (1 = realistic)");
            }
        }
        if self.radius_error_m.is_empty() || self.handle_error_m.is_empty() {
            bail!("the condition needs at least one injected value of each error (0 for none)");
        }
        if self.handle_error_m.iter().any(|&e| e < 0.0) {
            bail!("--handle-error: a distance, must not be negative");
        }
        for (flag, list) in [
            ("--radius-error", &self.radius_error_m),
            ("--handle-error", &self.handle_error_m),
        ] {
            // Episode ids carry the value to 0.1 mm: two closer would share an id.
            for (i, v) in list.iter().enumerate() {
                if list[..i].iter().any(|w| (w - v).abs() < 1e-4) {
                    bail!("{flag}: {v} is in the list twice (values must differ by 0.1 mm)");
                }
            }
        }
        Ok(())
    }

    /// Every combination of the injected errors, radius-major.
    pub fn injections(&self) -> Vec<Injection> {
        let mut out = Vec::new();
        for &radius_error_m in &self.radius_error_m {
            for &handle_error_m in &self.handle_error_m {
                out.push(Injection {
                    radius_error_m,
                    handle_error_m,
                });
            }
        }
        out
    }

    /// The skill's settings under this condition, with `injected` added to perception.
    pub fn skill_settings(&self, injected: InjectedError) -> SkillSettings {
        let mut settings = SkillSettings {
            contact_correction: self.contact_correction,
            injected,
            ..SkillSettings::default()
        };
        settings.planning.solver = self.planner;
        settings.planning.seqik.base_fixed = !self.whole_body;
        if !self.look_again {
            settings.max_looks = 0;
        }
        settings.compliance.enabled = self.wrist_compliance;
        if self.scene != PlanningScene::Perceived {
            settings.map = None;
        }
        settings
    }

    /// The world under this condition: the floor replaced (its colour kept), recoil springs
    /// removed when off.
    pub fn apply_to_scene(&self, scene: &mut Scene) {
        let floor = match self.floor {
            FloorChoice::Tile => Some((FloorType::Tile, MaterialKind::Tile)),
            FloorChoice::Carpet => Some((FloorType::Carpet, MaterialKind::Carpet)),
            FloorChoice::Mixed => None,
        };
        if let Some((floor, material)) = floor {
            scene.room.floor = floor;
            scene.room.floor_material.kind = material;
        }
        if !self.recoil {
            for unit in &mut scene.units {
                for front in &mut unit.fronts {
                    front.joint.recoil = None;
                }
            }
        }
    }

    /// One line for titles: what differs from the default.
    pub fn describe(&self) -> String {
        let d = Condition::default();
        let mut parts = vec![match self.perception {
            Perception::Gt2d => "ground-truth 2-D detections".to_string(),
            Perception::Model => format!(
                "learned detector ({})",
                self.model.as_deref().unwrap_or("shipped")
            ),
        }];
        if self.floor != d.floor {
            parts.push(format!("floor {:?}", self.floor).to_lowercase());
        }
        if self.calibration_error != d.calibration_error {
            parts.push(format!("calibration error x{}", self.calibration_error));
        }
        if self.depth_noise != d.depth_noise {
            parts.push(format!("depth noise x{}", self.depth_noise));
        }
        if !self.recoil {
            parts.push("no recoil".into());
        }
        if self.driver == DriverBehaviour::Ideal {
            parts.push("an idealised driver".into());
        }
        match self.scene {
            PlanningScene::Perceived => {}
            PlanningScene::Truth => parts.push("the simulator's true map".into()),
            PlanningScene::None => parts.push("no map".into()),
        }
        if self.planner != d.planner {
            parts.push("the authors' SeqIK, its solutions executed as returned".into());
        }
        if !self.contact_correction {
            parts.push("no touch correction".into());
        }
        if !self.whole_body {
            parts.push("base fixed after navigating".into());
        }
        if !self.look_again {
            parts.push("no look again".into());
        }
        if !self.wrist_compliance {
            parts.push("no wrist compliance".into());
        }
        if self.radius_error_m != d.radius_error_m {
            parts.push(format!("radius error {:?} m", self.radius_error_m));
        }
        if self.handle_error_m != d.handle_error_m {
            parts.push(format!("handle error {:?} m", self.handle_error_m));
        }
        parts.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_of_lengths_parse_and_bad_ones_name_the_flag() {
        assert_eq!(
            parse_lengths("--radius-error", "0, 0.05,0.1").unwrap(),
            vec![0.0, 0.05, 0.1]
        );
        let e = parse_lengths("--radius-error", "0,five").unwrap_err();
        assert!(format!("{e:#}").contains("--radius-error"), "{e:#}");
        assert!(parse_lengths("--handle-error", "3").is_err());
        let twice = Condition {
            radius_error_m: vec![0.0, 0.05, 0.05],
            ..Condition::default()
        };
        let e = twice.validate().unwrap_err();
        assert!(format!("{e:#}").contains("--radius-error"), "{e:#}");
    }

    #[test]
    fn injections_cross_both_lists() {
        let c = Condition {
            radius_error_m: vec![0.0, 0.1],
            handle_error_m: vec![0.0, 0.02, 0.04],
            ..Condition::default()
        };
        assert_eq!(c.injections().len(), 6);
        assert_eq!(c.injections()[4].radius_error_m, 0.1);
        assert_eq!(c.injections()[4].handle_error_m, 0.02);
    }

    #[test]
    fn the_floor_and_recoil_change_the_scene_only_as_asked() {
        let scene = ajar_sim::generate(3, &Default::default());
        let mut carpet = scene.clone();
        Condition {
            floor: FloorChoice::Carpet,
            recoil: false,
            ..Condition::default()
        }
        .apply_to_scene(&mut carpet);
        assert_eq!(carpet.room.floor, FloorType::Carpet);
        assert_eq!(
            carpet.room.floor_material.color,
            scene.room.floor_material.color
        );
        assert!(carpet.fronts().all(|(_, f)| f.joint.recoil.is_none()));
        assert_eq!(carpet.units.len(), scene.units.len());
        let mut same = scene.clone();
        Condition::default().apply_to_scene(&mut same);
        assert_eq!(same, scene);
    }
}
