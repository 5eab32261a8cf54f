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
//! (in `validate.rs`) names the field of any impossible value
//! (`units[2].fronts[0].width: must be positive`). Reading a file of any kind, URDF included, is
//! [`Scene::load`] (in `load.rs`), so this format knows nothing of the importer.

use std::sync::Arc;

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
    /// Glass over a cabinet's inside: shelves and what stands on them (plates, jars, mugs,
    /// books) seen through it under a faint reflection; the colour is the inside's tone, warm
    /// where a display light is on (dataset views).
    DisplayGlass,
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
    /// Fixed boards in the face between fronts (centre stiles of door pairs): carcass.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stiles: Vec<Stile>,
    /// What the carcass is to touch where it came from a file: boxes (in the unit frame)
    /// computed from its collision geometry, in place of the hollow box of boards that
    /// `width`, `depth` and `height` give. Empty for generated units.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub collision: Vec<CollisionBox>,
    /// What the carcass looks like where it came from a file (in the unit frame): drawn in
    /// place of the carcass's boxes, which the physics and the planner keep. Empty for
    /// generated units.
    #[serde(default, skip_serializing_if = "Vec::is_empty", with = "shared_meshes")]
    pub visuals: Vec<Arc<VisualMesh>>,
}

/// A fixed upright board in a unit's face, flush with the fronts' slots (a door pair's centre
/// stile), placed like a front's slot: `left` and `bottom` from the unit's left edge and bottom,
/// `width` and `height` (m). It belongs to the carcass: it neither moves nor has a handle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stile {
    /// Left edge, from the unit's left edge as seen from the room (m).
    pub left: f64,
    /// Bottom edge, above the unit's bottom (m).
    pub bottom: f64,
    /// Width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
}

/// An axis-aligned box in a unit's frame (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionBox {
    /// Centre.
    pub centre: [f64; 3],
    /// Extent along x, y and z.
    pub size: [f64; 3],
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
    /// A frame on the panel's face (shaker, raised or glass panel); `None` for a flat slab.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub panel: Option<FramedPanel>,
    /// What the front looks like where it came from a file (in its panel frame at q = 0): drawn
    /// in place of its panel, tray and handle boxes, which the physics and the planner keep.
    #[serde(default, skip_serializing_if = "Vec::is_empty", with = "shared_meshes")]
    pub visuals: Vec<Arc<VisualMesh>>,
}

/// A frame of four rails standing `proud` of a front's panel, `rail` wide, in the front's own
/// material, and what fills it: part of the front (it moves with it and is in its mask).
///
/// ```text
///   +--------------+
///   | +----------+ |   shaker: the centre is the flat panel itself
///   | |          | |   raised: a centre board stands out by 0.8 x proud
///   | |          | |   glass:  a glass sheet fills the frame (`glass`, else dark glass),
///   | |          | |           whole or in panes ([`GlazingBars`])
///   | +----------+ |
///   +--------------+   <- rails `rail` wide
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FramedPanel {
    /// What fills the frame.
    pub style: PanelStyle,
    /// Rail width (m).
    pub rail: f64,
    /// How far the rails stand out of the panel's face (m).
    pub proud: f64,
    /// The glass of a [`PanelStyle::Glass`] panel.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub glass: Option<Material>,
    /// Bars that divide a [`PanelStyle::Glass`] panel's glass into panes; `None` for one sheet.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub glazing_bars: Option<GlazingBars>,
}

/// Glazing bars across a glass panel, in the front's material: `columns` x `rows` panes inside the
/// rails, bars equally spaced, `width` wide and standing a little less proud than the rails.
///
/// ```text
///   +--------------+
///   | +---+--+---+ |   columns = 3, rows = 2
///   | |   |  |   | |
///   | +---+--+---+ |
///   | |   |  |   | |
///   | +---+--+---+ |
///   +--------------+
/// ```
///
/// Bars that would leave a pane under 3 cm across are not drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GlazingBars {
    /// Panes across the panel's width (1-6).
    pub columns: u32,
    /// Panes up the panel's height (1-6).
    pub rows: u32,
    /// Width of a bar (m, at most 5 cm).
    pub width: f64,
}

/// What fills a [`FramedPanel`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PanelStyle {
    /// Flat centre (a shaker door).
    Shaker,
    /// A raised centre board.
    Raised,
    /// A glass sheet (doors of display cabinets).
    Glass,
}

/// A triangle mesh that stands for a part's boxes on camera: an imported file's own shapes.
/// Shared (`Arc`) because a scene is cloned per episode and its solids rebuilt per frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VisualMesh {
    /// Where it came from, for people (a mesh file, or a URDF primitive's link).
    pub source: String,
    /// Whether its pixels are the front's handle (else its panel, or the carcass).
    #[serde(default)]
    pub handle: bool,
    /// Its surface.
    pub material: Material,
    /// Vertices in the owner's frame (m).
    pub vertices: Vec<[f32; 3]>,
    /// Vertex indices, counter-clockwise seen from outside where the file says so (triangles
    /// are drawn from both sides, since published meshes are often open or wound either way).
    pub triangles: Vec<[u32; 3]>,
    /// Texture coordinates of each triangle's corners (`[0, 0]` at the image's bottom left,
    /// repeating outside `[0, 1]`), where the mesh has a `texture`; else empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub uvs: Vec<[[f32; 2]; 3]>,
    /// The diffuse texture, whose colours take the place of `material.color` (shared by every
    /// mesh the same image is painted on).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "shared_texture"
    )]
    pub texture: Option<Arc<Texture>>,
}

/// An image painted on a mesh: 8-bit sRGB, rows from the top, as read from the file (at most
/// [`crate::MAX_TEXTURE_SIDE`] on a side: larger images are shrunk when imported).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Texture {
    /// The image file it came from, for people.
    pub source: String,
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// `width x height x 3` bytes, row-major from the top row.
    pub rgb: Vec<u8>,
}

/// Serde for `Vec<Arc<VisualMesh>>` (serde's `rc` feature is not enabled workspace-wide).
mod shared_meshes {
    use std::sync::Arc;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::VisualMesh;

    pub(super) fn serialize<S: Serializer>(
        meshes: &[Arc<VisualMesh>],
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        let plain: Vec<&VisualMesh> = meshes.iter().map(|m| m.as_ref()).collect();
        plain.serialize(serializer)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Vec<Arc<VisualMesh>>, D::Error> {
        Ok(Vec::<VisualMesh>::deserialize(deserializer)?
            .into_iter()
            .map(Arc::new)
            .collect())
    }
}

/// Serde for `Option<Arc<Texture>>` (as [`shared_meshes`]).
mod shared_texture {
    use std::sync::Arc;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::Texture;

    pub(super) fn serialize<S: Serializer>(
        texture: &Option<Arc<Texture>>,
        serializer: S,
    ) -> Result<S::Ok, S::Error> {
        texture.as_deref().serialize(serializer)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Option<Arc<Texture>>, D::Error> {
        Ok(Option::<Texture>::deserialize(deserializer)?.map(Arc::new))
    }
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{generate, GenerateParams};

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
}
