//! The simulated world ajar is developed and evaluated in.
//!
//! What it is for: scene descriptions of rooms full of cabinets and drawers (hand-written, generated
//! from a seed, or imported from URDF), the solid geometry and ground truth of every front at any
//! joint value, an RGB-D renderer of the Stretch's head camera with the D435's noise and holes, and
//! the labels perception trains and is scored on. It produces data; perception never imports it.
//!
//! What it is not: a general-purpose simulator or a renderer for people. Textures are procedural,
//! shading is Lambert plus a highlight, and geometry is boxes, cylinders and spheres.

pub mod camera;
pub mod camera_effects;
pub mod dataset;
pub mod distractors;
pub mod furnishings;
pub mod furniture;
pub mod generate;
pub mod import;
pub mod labels;
pub mod mesh;
pub mod physics;
pub mod randomise;
pub mod render;
pub mod scene;
pub mod shadow;
pub mod sim_robot;
pub mod texture;
pub mod view;
pub mod world;
