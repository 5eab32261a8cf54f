//! The scene description: a room of cabinets, drawers and clutter, versioned and validated.
//!
//! Frames: the room (`map`) has its origin at a floor corner, x and y along the walls, z up; the
//! room spans `[0, size.x] x [0, size.y] x [0, size.z]`. Each unit (a cabinet, dresser, desk...)
//! has its own frame with the origin at the bottom centre of its front face, x along the outward
//! normal (into the room), z up, and y = z x x, which is the right hand of a person facing the unit.
//! A unit's `pose` places that frame in the room: position of the origin on the floor plan and the
//! yaw of its outward normal.
//!
//! Fronts are placed on the unit's face by `left` (metres from the unit's left edge as seen from the
//! room) and `bottom` (metres above the unit's bottom), with the slot's `width` and `height`; the
//! panel is the slot shrunk by `gap / 2` on every side. A drawer slides out along +x; a door turns
//! about the hinge edge named by `hinge` (left / right as seen from the room, or top / bottom for
//! flaps), opening outward for positive joint values.
//!
//! Files are JSON or TOML with the same fields; unknown fields are errors, and [`Scene::validate`]
//! names the field of any impossible value (`units[2].fronts[0].width: must be positive`).

use std::path::Path;

use serde::{Deserialize, Serialize};

use ajar_core::{Error, Result};

/// The version of this format; files carry it as `schema_version`.
pub const SCHEMA_VERSION: u32 = 1;

/// A room with furniture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// Must equal [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// A name for people.
    pub name: String,
    /// What kind of place this is.
    #[serde(default)]
    pub environment: Environment,
    /// Walls and floor.
    pub room: Room,
    /// Point lights (a dim ambient term lights what they miss).
    #[serde(default)]
    pub lights: Vec<Light>,
    /// Cabinets, drawer stacks, desks, dressers.
    #[serde(default)]
    pub units: Vec<Unit>,
    /// Loose boxes and cylinders on counters and floors.
    #[serde(default)]
    pub clutter: Vec<Clutter>,
}

/// Kinds of places the generator builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Environment {
    /// Base and wall cabinets, drawer stacks, countertops.
    #[default]
    Kitchen,
    /// Filing cabinets and desks with drawers.
    Office,
    /// Dressers and night stands.
    Bedroom,
    /// Sideboards and TV units.
    Lounge,
    /// Storage cabinets and teacher's desks.
    Classroom,
    /// Anything else (imported objects, hand-written scenes).
    Custom,
}

impl Environment {
    /// All generated kinds.
    pub const GENERATED: [Environment; 5] = [
        Environment::Kitchen,
        Environment::Office,
        Environment::Bedroom,
        Environment::Lounge,
        Environment::Classroom,
    ];
}

/// The room's shell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Room {
    /// Extent along x, y and z (m).
    pub size: [f64; 3],
    /// What the floor is; carpet makes the base slip.
    pub floor: FloorType,
    /// Floor surface.
    pub floor_material: Material,
    /// Wall surface.
    pub wall_material: Material,
}

/// Floor types, which change how the base drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FloorType {
    /// Hard and grippy.
    Tile,
    /// Rotations under-shoot and translations slip.
    Carpet,
    /// Hard, a little slippery.
    Wood,
}

/// How a surface looks (and, for depth, how it reflects the projector).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Texture family.
    pub kind: MaterialKind,
    /// Base colour, linear RGB in [0, 1].
    pub color: [f64; 3],
}

/// Texture families of the renderer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialKind {
    /// Grain along the panel.
    Wood,
    /// Fine speckle, uniform colour.
    Laminate,
    /// Flat with slight roughness.
    Paint,
    /// Brushed and shiny: depth drops out on it.
    Metal,
    /// Square tiles with grout lines.
    Tile,
    /// Soft noise.
    Carpet,
    /// Wall plaster.
    Plaster,
    /// Smooth plastic.
    Plastic,
    /// High-gloss lacquer: a flat colour with a sharp, strong highlight (dataset views).
    Lacquer,
    /// Dark glass with a sky-and-room reflection gradient (dataset views).
    Glass,
    /// Open straight grain, coarser than [`MaterialKind::Wood`] (dataset views).
    Oak,
    /// Woven cloth: sofas, beds, curtains (dataset views).
    Fabric,
    /// A painting or print: colour blobs over the base colour (dataset views).
    Picture,
}

/// A point light.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// Position in the room (m).
    pub position: [f64; 3],
    /// Brightness: irradiance 1 m away, relative (1 = well lit).
    pub intensity: f64,
    /// Colour, linear RGB.
    #[serde(default = "white")]
    pub color: [f64; 3],
}

fn white() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}

/// Where a unit stands: its front-face bottom centre on the floor plan and its outward yaw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitPose {
    /// Room x (m).
    pub x: f64,
    /// Room y (m).
    pub y: f64,
    /// Yaw of the outward normal (rad, from room x).
    pub yaw: f64,
}

/// A piece of furniture: a carcass box and its fronts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Unit {
    /// Unique id, e.g. `base_2`.
    pub id: String,
    /// Placement.
    pub pose: UnitPose,
    /// Width along the face (m).
    pub width: f64,
    /// Depth behind the face (m).
    pub depth: f64,
    /// Height of the carcass (m).
    pub height: f64,
    /// Height of the carcass bottom above the floor (0 for floor units, ~1.4 m for wall cabinets).
    #[serde(default)]
    pub elevation: f64,
    /// Carcass surface.
    pub carcass_material: Material,
    /// Recessed plinth height under a floor unit (m, 0 for none).
    #[serde(default)]
    pub plinth: f64,
    /// A worktop on top.
    #[serde(default)]
    pub countertop: Option<Countertop>,
    /// Drawers and doors.
    #[serde(default)]
    pub fronts: Vec<Front>,
}

/// A worktop slab on a unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Countertop {
    /// Slab thickness (m).
    pub thickness: f64,
    /// How far it overhangs the face (m).
    pub overhang: f64,
    /// Surface.
    pub material: Material,
}

/// How a front moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrontKind {
    /// Slides out.
    Drawer,
    /// Turns about a hinge.
    Door,
}

/// Which edge a door turns about, as seen from the room.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Hinge {
    /// Vertical axis on the left edge.
    Left,
    /// Vertical axis on the right edge.
    Right,
    /// Horizontal axis on the top edge (flap swings up).
    Top,
    /// Horizontal axis on the bottom edge (flap swings down).
    Bottom,
}

/// A drawer front or a door.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Front {
    /// Unique id within the scene, e.g. `base_2/door_0`.
    pub id: String,
    /// Drawer or door.
    pub kind: FrontKind,
    /// For doors: the hinge edge. Drawers have none.
    #[serde(default)]
    pub hinge: Option<Hinge>,
    /// Slot's left edge, from the unit's left edge as seen from the room (m).
    pub left: f64,
    /// Slot's bottom edge, above the unit's bottom (m).
    pub bottom: f64,
    /// Slot width (m).
    pub width: f64,
    /// Slot height (m).
    pub height: f64,
    /// Clearance around the panel (m).
    #[serde(default = "default_gap")]
    pub gap: f64,
    /// Panel thickness (m).
    pub thickness: f64,
    /// Panel surface.
    pub material: Material,
    /// The handle, if any.
    #[serde(default)]
    pub handle: Option<Handle>,
    /// Joint range, start value, damping, friction and recoil.
    pub joint: FrontJoint,
    /// For drawers: depth of the tray behind the front (m).
    #[serde(default)]
    pub drawer_depth: Option<f64>,
}

fn default_gap() -> f64 {
    0.004
}

/// The joint of a front (m for drawers, rad for doors).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrontJoint {
    /// Closed position, normally 0.
    #[serde(default)]
    pub lower: f64,
    /// Fully open position.
    pub upper: f64,
    /// Position at the start of a simulation.
    #[serde(default)]
    pub initial: f64,
    /// Viscous damping (N s/m or N m s/rad).
    #[serde(default = "default_damping")]
    pub damping: f64,
    /// Coulomb friction (N or N m).
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// A spring that pulls the front back toward `rest` (soft-close hinges, self-closing slides).
    #[serde(default)]
    pub recoil: Option<Recoil>,
    /// Mass of the moving part (kg).
    #[serde(default = "default_mass")]
    pub mass: f64,
}

fn default_damping() -> f64 {
    2.0
}
fn default_friction() -> f64 {
    0.5
}
fn default_mass() -> f64 {
    2.0
}

/// A return spring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Recoil {
    /// N/m or N m/rad.
    pub stiffness: f64,
    /// Joint position the spring pulls toward.
    #[serde(default)]
    pub rest: f64,
}

/// Handle shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HandleKind {
    /// A straight bar on two posts.
    Bar,
    /// A round knob on a post.
    Knob,
    /// A bent wire pull (a bar with thin posts).
    BailPull,
    /// A lip along the panel's edge.
    EdgePull,
}

/// How a bar lies on the front.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BarOrientation {
    /// Along the panel's width.
    Horizontal,
    /// Along the panel's height.
    Vertical,
}

/// A handle on a front.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Handle {
    /// Shape.
    pub kind: HandleKind,
    /// Orientation (ignored for knobs).
    pub orientation: BarOrientation,
    /// Length of the grip (m; a knob's is its diameter).
    pub length: f64,
    /// Diameter of the grip (m).
    pub diameter: f64,
    /// Clearance between the panel and the grip's axis (m).
    pub standoff: f64,
    /// Centre across the panel, 0 = left edge, 1 = right edge (seen from the room).
    pub u: f64,
    /// Centre up the panel, 0 = bottom edge, 1 = top edge.
    pub v: f64,
    /// Surface.
    pub material: Material,
}

/// A loose object.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clutter {
    /// Box or cylinder.
    pub shape: ClutterShape,
    /// Centre of the bottom face in the room (m).
    pub position: [f64; 3],
    /// Yaw (rad).
    #[serde(default)]
    pub yaw: f64,
    /// Box: x, y, z extent; cylinder: diameter, diameter, height (m).
    pub size: [f64; 3],
    /// Surface.
    pub material: Material,
}

/// Clutter shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClutterShape {
    /// A box.
    Box,
    /// An upright cylinder.
    Cylinder,
}

impl Scene {
    /// Reads a scene from a `.json` or `.toml` file and validates it; a `.urdf` file is imported
    /// as one articulated object in a plain room (see [`crate::import`]).
    pub fn load(path: &Path) -> Result<Scene> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let source = path.display().to_string();
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => Scene::from_json_str(&text, &source),
            Some("toml") => Scene::from_toml_str(&text, &source),
            Some("urdf") => crate::import::scene_with_urdf_object(path),
            other => Err(Error::invalid(
                source,
                format!("unknown scene file type {other:?}; expected .json, .toml or .urdf"),
            )),
        }
    }

    /// Parses and validates JSON; `source` names the input in errors.
    pub fn from_json_str(text: &str, source: &str) -> Result<Scene> {
        let scene: Scene =
            serde_json::from_str(text).map_err(|e| Error::invalid(source, e.to_string()))?;
        scene.validate().map_err(|e| e.within(source))?;
        Ok(scene)
    }

    /// Parses and validates TOML; `source` names the input in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<Scene> {
        let scene: Scene =
            toml::from_str(text).map_err(|e| Error::invalid(source, e.to_string()))?;
        scene.validate().map_err(|e| e.within(source))?;
        Ok(scene)
    }

    /// Pretty JSON, the canonical form (the generator's bytes).
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("scenes serialise");
        text.push('\n');
        text
    }

    /// TOML form.
    pub fn to_toml(&self) -> Result<String> {
        toml::to_string_pretty(self)
            .map_err(|e| Error::invalid("scene", format!("cannot write TOML: {e}")))
    }

    /// All fronts with their unit, in scene order.
    pub fn fronts(&self) -> impl Iterator<Item = (&Unit, &Front)> {
        self.units
            .iter()
            .flat_map(|u| u.fronts.iter().map(move |f| (u, f)))
    }

    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<()> {
        if self.schema_version != SCHEMA_VERSION {
            return Err(Error::invalid(
                "schema_version",
                format!(
                    "is {}, this ajar reads version {SCHEMA_VERSION}",
                    self.schema_version
                ),
            ));
        }
        let room = &self.room;
        positive_all("room.size", &room.size)?;
        color("room.floor_material.color", &room.floor_material.color)?;
        color("room.wall_material.color", &room.wall_material.color)?;
        for (i, light) in self.lights.iter().enumerate() {
            finite_all(&format!("lights[{i}].position"), &light.position)?;
            non_negative(&format!("lights[{i}].intensity"), light.intensity)?;
            color(&format!("lights[{i}].color"), &light.color)?;
        }
        let mut ids: Vec<&str> = Vec::new();
        for (i, unit) in self.units.iter().enumerate() {
            let at = format!("units[{i}]");
            unique(&mut ids, &unit.id, &format!("{at}.id"))?;
            finite_all(
                &format!("{at}.pose"),
                &[unit.pose.x, unit.pose.y, unit.pose.yaw],
            )?;
            positive(&format!("{at}.width"), unit.width)?;
            positive(&format!("{at}.depth"), unit.depth)?;
            positive(&format!("{at}.height"), unit.height)?;
            non_negative(&format!("{at}.elevation"), unit.elevation)?;
            non_negative(&format!("{at}.plinth"), unit.plinth)?;
            if unit.plinth >= unit.height {
                return Err(Error::invalid(
                    format!("{at}.plinth"),
                    "must be lower than the unit",
                ));
            }
            color(
                &format!("{at}.carcass_material.color"),
                &unit.carcass_material.color,
            )?;
            if let Some(top) = &unit.countertop {
                positive(&format!("{at}.countertop.thickness"), top.thickness)?;
                non_negative(&format!("{at}.countertop.overhang"), top.overhang)?;
                color(
                    &format!("{at}.countertop.material.color"),
                    &top.material.color,
                )?;
            }
            for (k, front) in unit.fronts.iter().enumerate() {
                let at = format!("{at}.fronts[{k}]");
                unique(&mut ids, &front.id, &format!("{at}.id"))?;
                validate_front(unit, front, &at)?;
            }
        }
        for (i, item) in self.clutter.iter().enumerate() {
            finite_all(&format!("clutter[{i}].position"), &item.position)?;
            finite_all(&format!("clutter[{i}].yaw"), &[item.yaw])?;
            positive_all(&format!("clutter[{i}].size"), &item.size)?;
            color(
                &format!("clutter[{i}].material.color"),
                &item.material.color,
            )?;
        }
        Ok(())
    }
}

fn validate_front(unit: &Unit, front: &Front, at: &str) -> Result<()> {
    for (name, value) in [
        ("left", front.left),
        ("bottom", front.bottom),
        ("gap", front.gap),
    ] {
        non_negative(&format!("{at}.{name}"), value)?;
    }
    for (name, value) in [
        ("width", front.width),
        ("height", front.height),
        ("thickness", front.thickness),
    ] {
        positive(&format!("{at}.{name}"), value)?;
    }
    if front.left + front.width > unit.width + 1e-9 {
        return Err(Error::invalid(
            format!("{at}.width"),
            format!(
                "left + width = {} runs past the unit's width {}",
                front.left + front.width,
                unit.width
            ),
        ));
    }
    if front.bottom + front.height > unit.height + 1e-9 {
        return Err(Error::invalid(
            format!("{at}.height"),
            format!(
                "bottom + height = {} runs past the unit's height {}",
                front.bottom + front.height,
                unit.height
            ),
        ));
    }
    if 2.0 * front.gap >= front.width.min(front.height) {
        return Err(Error::invalid(format!("{at}.gap"), "leaves no panel"));
    }
    color(&format!("{at}.material.color"), &front.material.color)?;
    match (front.kind, front.hinge, front.drawer_depth) {
        (FrontKind::Door, None, _) => {
            return Err(Error::invalid(
                format!("{at}.hinge"),
                "a door needs a hinge",
            ))
        }
        (FrontKind::Drawer, Some(_), _) => {
            return Err(Error::invalid(
                format!("{at}.hinge"),
                "a drawer has no hinge",
            ))
        }
        (FrontKind::Drawer, None, Some(depth)) => {
            positive(&format!("{at}.drawer_depth"), depth)?;
            if depth > unit.depth {
                return Err(Error::invalid(
                    format!("{at}.drawer_depth"),
                    format!("{depth} is deeper than the unit ({})", unit.depth),
                ));
            }
        }
        (FrontKind::Drawer, None, None) => {
            return Err(Error::invalid(
                format!("{at}.drawer_depth"),
                "a drawer needs a depth",
            ))
        }
        (FrontKind::Door, Some(_), Some(_)) => {
            return Err(Error::invalid(
                format!("{at}.drawer_depth"),
                "only drawers have a depth",
            ))
        }
        (FrontKind::Door, Some(_), None) => {}
    }
    let joint = &front.joint;
    let j = format!("{at}.joint");
    finite_all(&j, &[joint.lower, joint.upper, joint.initial])?;
    if joint.lower > joint.upper {
        return Err(Error::invalid(format!("{j}.upper"), "is below lower"));
    }
    if joint.initial < joint.lower || joint.initial > joint.upper {
        return Err(Error::invalid(
            format!("{j}.initial"),
            "lies outside [lower, upper]",
        ));
    }
    if front.kind == FrontKind::Door && joint.upper > std::f64::consts::PI {
        return Err(Error::invalid(
            format!("{j}.upper"),
            "a door cannot open more than pi rad",
        ));
    }
    if let Some(depth) = front.drawer_depth {
        if joint.upper > depth {
            return Err(Error::invalid(
                format!("{j}.upper"),
                "a drawer cannot slide out further than its depth",
            ));
        }
    }
    non_negative(&format!("{j}.damping"), joint.damping)?;
    non_negative(&format!("{j}.friction"), joint.friction)?;
    positive(&format!("{j}.mass"), joint.mass)?;
    if let Some(recoil) = joint.recoil {
        non_negative(&format!("{j}.recoil.stiffness"), recoil.stiffness)?;
        finite_all(&format!("{j}.recoil.rest"), &[recoil.rest])?;
    }
    if let Some(handle) = &front.handle {
        let h = format!("{at}.handle");
        for (name, value) in [
            ("length", handle.length),
            ("diameter", handle.diameter),
            ("standoff", handle.standoff),
        ] {
            positive(&format!("{h}.{name}"), value)?;
        }
        for (name, value) in [("u", handle.u), ("v", handle.v)] {
            if !(0.0..=1.0).contains(&value) {
                return Err(Error::invalid(
                    format!("{h}.{name}"),
                    format!("{value} must lie in [0, 1]"),
                ));
            }
        }
        color(&format!("{h}.material.color"), &handle.material.color)?;
    }
    Ok(())
}

fn finite_all(field: &str, values: &[f64]) -> Result<()> {
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(field, format!("{v} is not a finite number")));
    }
    Ok(())
}

fn positive(field: &str, value: f64) -> Result<()> {
    finite_all(field, &[value])?;
    if value <= 0.0 {
        return Err(Error::invalid(
            field,
            format!("must be positive, got {value}"),
        ));
    }
    Ok(())
}

fn positive_all(field: &str, values: &[f64]) -> Result<()> {
    values.iter().try_for_each(|&v| positive(field, v))
}

fn non_negative(field: &str, value: f64) -> Result<()> {
    finite_all(field, &[value])?;
    if value < 0.0 {
        return Err(Error::invalid(
            field,
            format!("must not be negative, got {value}"),
        ));
    }
    Ok(())
}

fn color(field: &str, rgb: &[f64; 3]) -> Result<()> {
    finite_all(field, rgb)?;
    if rgb.iter().any(|c| !(0.0..=1.0).contains(c)) {
        return Err(Error::invalid(field, format!("{rgb:?} must lie in [0, 1]")));
    }
    Ok(())
}

fn unique<'a>(seen: &mut Vec<&'a str>, id: &'a str, field: &str) -> Result<()> {
    if id.is_empty() {
        return Err(Error::invalid(field, "is empty"));
    }
    if seen.contains(&id) {
        return Err(Error::invalid(field, format!("{id:?} is used twice")));
    }
    seen.push(id);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{generate, GenerateParams};

    fn sample() -> Scene {
        generate(5, &GenerateParams::default())
    }

    #[test]
    fn json_and_toml_round_trip() {
        let scene = sample();
        // Compared without Debug output: a mismatch would print the whole scene twice.
        assert!(
            Scene::from_json_str(&scene.to_json(), "s.json").unwrap() == scene,
            "JSON round trip"
        );
        let toml = scene.to_toml().unwrap();
        assert!(
            Scene::from_toml_str(&toml, "s.toml").unwrap() == scene,
            "TOML round trip"
        );
    }

    #[test]
    fn unknown_fields_and_impossible_values_name_the_field() {
        let json = sample().to_json();
        let unknown = json.replacen("\"depth\":", "\"dept\": 1.0, \"depth\":", 1);
        let err = Scene::from_json_str(&unknown, "kitchen.json")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("kitchen.json") && err.contains("dept"),
            "{err}"
        );

        let mut negative = sample();
        negative.units[1].fronts[0].width = -0.2;
        let err = negative.validate().unwrap_err().to_string();
        assert!(
            err.contains("units[1].fronts[0].width") && err.contains("positive"),
            "{err}"
        );

        let mut nan = sample();
        nan.room.size[1] = f64::NAN;
        assert!(nan
            .validate()
            .unwrap_err()
            .to_string()
            .contains("room.size"));

        let mut handle = sample();
        if let Some(h) = handle.units[0].fronts[0].handle.as_mut() {
            h.u = 1.5;
        }
        assert!(handle
            .validate()
            .unwrap_err()
            .to_string()
            .contains("units[0].fronts[0].handle.u"));

        let mut version = sample();
        version.schema_version = 7;
        assert!(version
            .validate()
            .unwrap_err()
            .to_string()
            .contains("schema_version"));

        let mut door = sample();
        let front = &mut door.units[0].fronts[0];
        front.kind = FrontKind::Door;
        front.hinge = None;
        front.drawer_depth = None;
        assert!(door.validate().unwrap_err().to_string().contains("hinge"));

        let mut duplicate = sample();
        let id = duplicate.units[0].id.clone();
        duplicate.units[1].id = id;
        assert!(duplicate
            .validate()
            .unwrap_err()
            .to_string()
            .contains("used twice"));
    }

    #[test]
    fn loading_names_the_file() {
        let dir = std::env::temp_dir().join(format!("ajar-scene-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.toml");
        std::fs::write(&bad, "schema_version = 1\nname = \"x\"\n").unwrap();
        let err = Scene::load(&bad).unwrap_err().to_string();
        assert!(err.contains("bad.toml") && err.contains("room"), "{err}");
        let err = Scene::load(&dir.join("scene.yaml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("scene.yaml"), "{err}");
        let _ = std::fs::remove_dir_all(dir);
    }
}
