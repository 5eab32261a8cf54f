//! The scene: what the simulated world is made of, and everything that makes one.
//!
//! * `format.rs` — the scene description itself (a room of cabinets, drawers and clutter,
//!   versioned; JSON or TOML), with its frames documented; `validate.rs` checks every value and
//!   names the field of a wrong one.
//! * `generate.rs` — procedural rooms from a seed (kitchens, offices, bedrooms, lounges,
//!   classrooms), byte for byte the same for the same seed; `designs.rs` — the wider front
//!   designs of real furniture it adds when asked.
//! * `import/` — a URDF articulated object (PartNet-Mobility style) read as a unit of the
//!   format, from its links' bounding boxes (`urdf_boxes.rs`), its joints (`opening.rs`) and its
//!   visuals as triangles (`visuals.rs`, mesh files read by `mesh_file.rs`, primitives cut by
//!   `tessellate.rs`); `load.rs` reads a scene file of any of these kinds.
//! * `geometry.rs` — a scene at given front joint values as solids (boxes, cylinders, spheres in
//!   the room frame) and the ground truth of every front: what the renderer draws, the physics
//!   touches and the planner avoids; `panels.rs` the rails and fills of framed fronts (shaker,
//!   raised, glass).
//!
//! Dependencies run one way: the format depends on nothing here; generation, import and
//! geometry build on the format; loading builds on the format and the importer.
//!
//! Not here: how a scene looks on camera ([`crate::render`]), how it moves when pushed
//! ([`crate::physics`]), and the distractors and restyling that only detector training views get
//! ([`crate::dataset`]): those never change the scene itself.

mod designs;
mod format;
mod generate;
mod geometry;
mod import;
mod load;
mod mesh_file;
mod panels;
mod tessellate;
mod urdf_boxes;
mod urdf_files;
mod validate;

pub use self::format::{
    BarOrientation, Clutter, ClutterShape, CollisionBox, Countertop, Environment, FloorType,
    FramedPanel, Front, FrontJoint, FrontKind, GlazingBars, Handle, HandleKind, Hinge, Light,
    Material, MaterialKind, PanelStyle, Recoil, Room, Scene, Stile, Texture, Unit, UnitPose,
    VisualMesh, SCHEMA_VERSION,
};
pub use self::generate::{
    generate, generated_environment, random_recoil, GenerateParams, RECOIL_PROBABILITY,
};
pub use self::geometry::{
    articulation_kind, front_truths, initial_joints, planning_scene, room_from_panel,
    room_from_unit, solids, visible_solids, FrontTruth, Part, Solid,
};
pub(crate) use self::geometry::{front_parts, handle_grip};
pub use self::import::{
    import_urdf_unit, import_urdf_unit_noted, import_urdf_unit_with, scene_with_urdf_object,
    scene_with_urdf_object_noted, scene_with_urdf_object_with, urdf_in_generated_room, UpAxis,
    UrdfImport,
};
pub(crate) use self::panels::fitted_rail;
pub(crate) use self::tessellate::{tessellate, Triangle};
pub use self::validate::{
    MAX_CLUTTER, MAX_COLLISION_BOXES, MAX_FRONTS, MAX_LIGHTS, MAX_ROOM_SIDE_M, MAX_TEXTURE_SIDE,
    MAX_UNITS, MAX_VISUAL_TRIANGLES,
};
