//! An imported object placed in a room: against a wall of a plain room (`ajar scene show`), or
//! of a generated room with its furniture removed (`dir:` suites, dataset views), its fronts
//! sprung as the generator's are.

use std::path::Path;

use rand::SeedableRng;

use ajar_core::{Error, Result};

use super::super::format::{
    Environment, FloorType, FrontKind, Light, Material, MaterialKind, Room, Scene, UnitPose,
    SCHEMA_VERSION,
};
use super::{import_urdf_unit_noted, import_urdf_unit_with, UrdfImport};
/// A scene holding one imported object against the wall y = 0 of a plain room.
pub fn scene_with_urdf_object(path: &Path) -> Result<Scene> {
    scene_with_urdf_object_with(path, &UrdfImport::default())
}

/// [`scene_with_urdf_object`] with the file's up axis and scale given.
pub fn scene_with_urdf_object_with(path: &Path, how: &UrdfImport) -> Result<Scene> {
    scene_with_urdf_object_noted(path, how).map(|(scene, _)| scene)
}

/// [`scene_with_urdf_object_with`], and what the import guessed
/// ([`import_urdf_unit_noted`]).
pub fn scene_with_urdf_object_noted(path: &Path, how: &UrdfImport) -> Result<(Scene, Vec<String>)> {
    let id = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("object")
        .to_string();
    let (mut unit, guessed) = import_urdf_unit_noted(
        path,
        &id,
        UnitPose {
            x: 2.0,
            y: 0.0,
            yaw: std::f64::consts::FRAC_PI_2,
        },
        how,
    )?;
    unit.pose.y = unit.depth;
    let width = unit.width.max(1.0);
    let scene = Scene {
        schema_version: SCHEMA_VERSION,
        name: format!("imported {id}"),
        environment: Environment::Custom,
        room: Room {
            size: [4.0 + width, 4.5, 2.7],
            floor: FloorType::Tile,
            floor_material: Material {
                kind: MaterialKind::Tile,
                color: [0.75, 0.73, 0.7],
            },
            wall_material: Material {
                kind: MaterialKind::Plaster,
                color: [0.9, 0.9, 0.88],
            },
        },
        lights: vec![
            Light {
                position: [1.5, 2.0, 2.55],
                intensity: 3.5,
                color: [1.0, 0.97, 0.92],
            },
            Light {
                position: [3.0, 3.0, 2.55],
                intensity: 3.0,
                color: [1.0, 0.97, 0.92],
            },
        ],
        units: vec![unit],
        clutter: vec![],
    };
    scene
        .validate()
        .map_err(|e| e.within(&format!("{} as a scene", path.display())))?;
    Ok((scene, guessed))
}

/// The random stream of imported fronts' recoil springs, apart from the room's own draws.
const IMPORTED_RECOIL_STREAM: u64 = 0x7265_636f_696c;

/// A URDF object against the wall y = 0 of the room generated from `seed` (its furniture and
/// clutter removed; its size, floor, walls and lights kept), read as its `NAME.import.toml`
/// says (up axis, scale), its fronts sprung as the generator's are (URDF gives no spring): how
/// `dir:` suites and dataset views with imported objects place one.
pub fn urdf_in_generated_room(path: &Path, seed: u64) -> Result<Scene> {
    let id = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("object")
        .to_string();
    let mut scene = super::super::generate(seed, &super::super::GenerateParams::default());
    let how = UrdfImport::beside(path)?;
    let mut unit = import_urdf_unit_with(
        path,
        &id,
        UnitPose {
            x: scene.room.size[0] / 2.0,
            y: 0.0,
            yaw: std::f64::consts::FRAC_PI_2,
        },
        &how,
    )?;
    unit.pose.y = unit.depth;
    // URDF's <dynamics> has damping and friction but no spring: the room's seed draws each
    // front's recoil as the generator does for its own fronts (`--no-recoil` removes it later).
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ IMPORTED_RECOIL_STREAM);
    for front in &mut unit.fronts {
        if front.joint.recoil.is_none() {
            front.joint.recoil = super::super::random_recoil(
                &mut rng,
                front.kind == FrontKind::Drawer,
                super::super::RECOIL_PROBABILITY,
            );
        }
    }
    if unit.width > scene.room.size[0] - 0.2 {
        return Err(Error::invalid(
            path.display().to_string(),
            format!(
                "the object is {:.2} m wide, wider than the generated room ({:.2} m)",
                unit.width, scene.room.size[0]
            ),
        ));
    }
    scene.units = vec![unit];
    scene.clutter.clear();
    scene.environment = Environment::Custom;
    scene.name = format!("{id} in generated room {seed}");
    scene.validate().map_err(|e| {
        e.within(&format!(
            "{} placed in generated room {seed}",
            path.display()
        ))
    })?;
    Ok(scene)
}
