//! The simulated world ajar is developed and evaluated in.
//!
//! What it is for: scene descriptions of rooms full of cabinets and drawers (hand-written, generated
//! from a seed, or imported from URDF), the solid geometry and ground truth of every front at any
//! joint value, an RGB-D renderer of the Stretch's head camera with the D435's noise and holes, and
//! the labels perception trains and is scored on. It produces data; perception never imports it.
//!
//! What it is not: a general-purpose simulator or a renderer for people. Textures are procedural
//! (an imported mesh may carry its own image), shading is Lambert plus a highlight, and what
//! touches is boxes, cylinders and spheres (imported meshes are drawn, and their collision
//! geometry cut into boxes).
//!
//! The code lives in four folders, each described in its `mod.rs`, and everything public is
//! re-exported here, so users write `ajar_sim::Scene`, `ajar_sim::sample_view`:
//!
//! * `scene/` — the scene format, validation and loading, procedural generation, URDF import,
//!   and a scene's solids and ground truth at any joint values;
//! * `render/` — the rasteriser, the D435 as a sensor, camera effects, labels, and one view of a
//!   scene from the placed robot;
//! * `physics/` — fronts on their joints, contacts, the grasp and the motor model, and the
//!   simulated Stretch ([`SimRobot`]) that drives them;
//! * `dataset/` — detector training views with their domain randomisation and distractors.
//!
//! Dependencies run one way: `scene` <- `render` <- `physics`, and `dataset` uses `scene` and
//! `render`.

mod dataset;
mod hashing;
mod physics;
mod render;
mod scene;

// The scene: format, generation, import, geometry and ground truth.
pub use scene::{
    articulation_kind, front_truths, generate, generated_environment, import_urdf_unit,
    import_urdf_unit_noted, import_urdf_unit_with, initial_joints, planning_scene, random_recoil,
    room_from_panel, room_from_unit, scene_with_urdf_object, scene_with_urdf_object_noted,
    scene_with_urdf_object_with, solids, urdf_in_generated_room, visible_solids, BarOrientation,
    Clutter, ClutterShape, CollisionBox, Countertop, Environment, FloorType, FramedPanel, Front,
    FrontJoint, FrontKind, FrontTruth, GenerateParams, GlazingBars, Handle, HandleKind, Hinge,
    Light, Material, MaterialKind, PanelStyle, Part, Recoil, Room, Scene, Solid, Stile, Texture,
    Unit, UnitPose, UpAxis, UrdfImport, VisualMesh, MAX_CLUTTER, MAX_COLLISION_BOXES, MAX_FRONTS,
    MAX_LIGHTS, MAX_ROOM_SIDE_M, MAX_TEXTURE_SIDE, MAX_UNITS, MAX_VISUAL_TRIANGLES,
    RECOIL_PROBABILITY, SCHEMA_VERSION,
};

// The camera: rendering, the sensor, labels and views.
pub use render::{
    base_fits, capture, d435_intrinsics, depth_picture, handle_height_range, overlay,
    photo_intrinsics, place_facing, random_calibration_error, render, render_view,
    render_view_with, sample_view, sample_view_with, travel_posture, AxisLabel, CameraEffects,
    Labels, ObjectLabel, Placement, RenderSettings, Rendered, SensorNoise, View, ViewOptions,
    ViewRequest, FOOTPRINT_RADIUS, MIN_VISIBLE_PIXELS, NO_SOLID,
};

// Physics and the simulated robot.
pub use physics::{
    default_contact_effort_pct, goal_tolerance, pushing_benchmark, reaching_pose, Collision,
    DriverBehaviour, DriverMode, FrontState, Grasp, JointLoads, Physics, PhysicsParams, SimRobot,
    SimRobotSetup, Touched, EFFORT_FULL_SCALE_A, FINGER_RANGE_RAD, GOAL_TIME_LIMIT_S,
};

// Detector training data.
pub use dataset::{
    dataset_view, dataset_view_among, dataset_view_with, write_dataset, write_dataset_among, Aim,
    DatasetLook, DatasetParams, EVALUATION_SEEDS_FROM, OBJECT_VIEW_EVERY,
};
