//! Imported objects drawn from their own meshes (issue 19, fault 3 and 9): the example objects
//! of `docs/examples/objects`, one per convention (ROS package with OBJ and MTL, PartNet-Mobility
//! y-up with per-part OBJs, plain primitives).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use ajar_core::ArticulationKind;
use ajar_sim::{
    sample_view, scene_with_urdf_object_with, solids, FrontKind, Part, Scene, UrdfImport,
};

fn example(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs/examples/objects")
        .join(relative)
}

fn kitchen_cabinet() -> PathBuf {
    example("kitchen_cabinet_description/urdf/kitchen_cabinet.urdf")
}

/// The example read as its `NAME.import.toml` says (up axis, scale), as `dir:` suites read it.
fn load(path: &Path) -> Scene {
    let how = UrdfImport::beside(path).unwrap();
    scene_with_urdf_object_with(path, &how).unwrap()
}

#[test]
fn a_ros_packages_obj_meshes_are_drawn_as_triangles_in_their_mtl_colours() {
    let scene = load(&kitchen_cabinet());
    let unit = &scene.units[0];
    assert_eq!(unit.fronts.len(), 2);
    assert!(!unit.visuals.is_empty());
    let (view, _) = sample_view(&scene, 3).unwrap();
    // Every pixel of the cabinet comes from a mesh: the boxes it was measured by are not drawn.
    let mut colours_on_doors = Vec::new();
    let mut handle_pixels = 0;
    let mut cabinet_pixels = 0;
    for &id in &view.rendered.solid {
        let Some(solid) = view.solids.get(id as usize) else {
            continue;
        };
        if let Part::Carcass(_) | Part::Front(_) | Part::Handle(_) = solid.part {
            cabinet_pixels += 1;
            assert!(solid.mesh.is_some(), "{:?} drawn as a box", solid.part);
            match solid.part {
                Part::Front(_) if !colours_on_doors.contains(&solid.material.color) => {
                    colours_on_doors.push(solid.material.color)
                }
                Part::Handle(_) => handle_pixels += 1,
                _ => {}
            }
        }
    }
    assert!(cabinet_pixels > 20_000, "{cabinet_pixels}");
    // The raised panel's two MTL colours (sage_paint, sage_dark), not the default cream.
    colours_on_doors.sort_by(|a, b| a[0].total_cmp(&b[0]));
    assert_eq!(
        colours_on_doors,
        vec![[0.26, 0.35, 0.27], [0.32, 0.42, 0.33]]
    );
    assert!(handle_pixels > 30, "the D-pulls: {handle_pixels} pixels");
    // The labels follow the meshes: both doors are seen, as the pair they are.
    let mut kinds: Vec<ArticulationKind> = view.labels.objects.iter().map(|o| o.kind).collect();
    kinds.sort_by_key(|k| format!("{k:?}"));
    assert_eq!(
        kinds,
        vec![ArticulationKind::LeftHinged, ArticulationKind::RightHinged]
    );
    // The physics and the planner keep the boxes.
    assert!(solids(&scene, &[]).iter().all(|s| s.mesh.is_none()));
}

#[test]
fn an_open_door_carries_its_mesh_with_it() {
    let scene = load(&kitchen_cabinet());
    let shut = ajar_sim::visible_solids(&scene, &[0.0, 0.0]);
    let open = ajar_sim::visible_solids(&scene, &[1.2, 0.0]);
    let door = |all: &[ajar_sim::Solid]| {
        all.iter()
            .find(|s| s.part == Part::Front(0) && s.mesh.is_some())
            .map(|s| s.room_from_shape)
            .unwrap()
    };
    let turned = (door(&shut).rotation.inverse() * door(&open).rotation).angle();
    assert!((turned - 1.2).abs() < 1e-9, "{turned}");
    // The carcass stays where it was.
    let carcass = |all: &[ajar_sim::Solid]| {
        all.iter()
            .find(|s| s.part == Part::Carcass(0))
            .map(|s| s.room_from_shape)
            .unwrap()
    };
    assert_eq!(carcass(&shut), carcass(&open));
}

#[test]
fn a_partnet_layout_read_y_up_and_scaled_by_its_import_toml_gives_drawers_with_knobs() {
    let path = example("partnet_dresser/mobility.urdf");
    let scene = load(&path);
    let unit = &scene.units[0];
    assert!((unit.height - 0.85).abs() < 1e-3, "{}", unit.height);
    assert_eq!(unit.fronts.len(), 3);
    for front in &unit.fronts {
        assert_eq!(front.kind, FrontKind::Drawer);
        // Panel, tray and knob meshes; the knob's (named handle-N) labels the handle.
        assert!(front.visuals.iter().any(|m| m.handle));
        assert!(front.visuals.iter().any(|m| !m.handle));
        let handle = front.handle.unwrap();
        assert!(handle.length < 0.05, "a knob: {}", handle.length);
    }
    // Read as z-up the same file stands on its back: its drawers would slide upward.
    let as_z = scene_with_urdf_object_with(&path, &UrdfImport::default());
    assert!(as_z.map_or(true, |s| s.units[0].height < 0.6));
}

/// The mean difference in red between vertically neighbouring pixels that both see a drawer
/// front, and how many such pairs a view from seed 3 has.
fn mean_vertical_step_on_fronts(scene: &Scene) -> (f64, u64) {
    let (view, _) = sample_view(scene, 3).unwrap();
    let width = view.rendered.width;
    let on_front = |i: usize| {
        view.solids
            .get(view.rendered.solid[i] as usize)
            .is_some_and(|s| matches!(s.part, Part::Front(_)))
    };
    let (mut steps, mut pairs) = (0u64, 0u64);
    for i in 0..view.rendered.solid.len() - width {
        if on_front(i) && on_front(i + width) {
            let (a, b) = (view.rendered.rgb[i * 3], view.rendered.rgb[(i + width) * 3]);
            steps += u64::from(a.abs_diff(b));
            pairs += 1;
        }
    }
    (steps as f64 / pairs.max(1) as f64, pairs)
}

#[test]
fn a_partnet_texture_named_by_the_mtl_is_painted_on_the_drawer_fronts() {
    let scene = load(&example("partnet_dresser/mobility.urdf"));
    for front in &scene.units[0].fronts {
        let textured: Vec<_> = front
            .visuals
            .iter()
            .filter(|m| m.texture.is_some())
            .collect();
        assert_eq!(
            textured.len(),
            1,
            "{}: the front's walnut_light face",
            front.id
        );
        let mesh = textured[0];
        assert_eq!(mesh.uvs.len(), mesh.triangles.len());
        let texture = mesh.texture.as_ref().unwrap();
        assert_eq!((texture.width, texture.height), (64, 64));
        assert!(texture.source.ends_with("images/texture_0.png"));
    }
    // One image, read once, shared by the three fronts' meshes.
    let textures: Vec<_> = scene.units[0]
        .fronts
        .iter()
        .flat_map(|f| &f.visuals)
        .filter_map(|m| m.texture.clone())
        .collect();
    assert_eq!(textures.len(), 3);
    assert!(textures.iter().all(|t| Arc::ptr_eq(t, &textures[0])));
    // On camera the fronts show the grain, lines across the drawer: pixels differ from the one
    // below them far more than where the same fronts are drawn in their flat MTL colour.
    let mut flat = scene.clone();
    for front in &mut flat.units[0].fronts {
        for mesh in &mut front.visuals {
            *mesh = Arc::new(ajar_sim::VisualMesh {
                texture: None,
                uvs: Vec::new(),
                ..(**mesh).clone()
            });
        }
    }
    let (textured, textured_pairs) = mean_vertical_step_on_fronts(&scene);
    let (untextured, flat_pairs) = mean_vertical_step_on_fronts(&flat);
    assert!(textured_pairs > 5_000 && flat_pairs > 5_000);
    assert!(
        textured > 2.0 * untextured,
        "mean step {textured:.2} textured, {untextured:.2} flat"
    );
    // The scene keeps the image through a file round trip.
    let back = Scene::from_json_str(&scene.to_json(), "dresser.json").unwrap();
    assert_eq!(back, scene);
}

#[test]
fn plain_primitives_are_drawn_as_the_file_gives_them() {
    let scene = load(&example("cupboard.urdf"));
    let unit = &scene.units[0];
    // Five boards for the carcass; a door's panel and its cylinder knob; a drawer's panel and
    // its bar (a cylinder: 16 sides and two caps, not a box's 12 triangles).
    assert_eq!(unit.visuals.len(), 5);
    let knob = unit.fronts[0].visuals.iter().find(|m| m.handle).unwrap();
    assert!(knob.triangles.len() > 12, "{}", knob.triangles.len());
    assert_eq!(knob.material.color, [0.08, 0.08, 0.08]);
    let (view, _) = sample_view(&scene, 1).unwrap();
    assert!(!view.labels.objects.is_empty());
}

#[test]
fn a_scene_file_with_meshes_round_trips_and_a_broken_mesh_is_named() {
    let scene = load(&kitchen_cabinet());
    let json = scene.to_json();
    assert_eq!(Scene::from_json_str(&json, "kitchen.json").unwrap(), scene);
    let mut broken = scene.clone();
    let mesh = Arc::make_mut(&mut broken.units[0].fronts[1].visuals[0]);
    mesh.triangles[3][1] = mesh.vertices.len() as u32;
    let err = broken.validate().unwrap_err().to_string();
    assert!(
        err.contains("units[0].fronts[1].visuals[0].triangles[3]") && err.contains("past the"),
        "{err}"
    );
    let mut infinite = scene;
    Arc::make_mut(&mut infinite.units[0].visuals[0]).vertices[0][2] = f32::NAN;
    let err = infinite.validate().unwrap_err().to_string();
    assert!(err.contains("units[0].visuals[0].vertices[0]"), "{err}");
}

#[test]
fn an_object_whose_visuals_cannot_be_read_is_drawn_as_its_boxes_and_says_so() {
    // A visual mesh that is broken (here a truncated COLLADA file; a missing file does the
    // same): the object still imports from its collision geometry.
    let dir = std::env::temp_dir().join(format!("ajar-dae-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("body.dae"), "<COLLADA><library_geometries>").unwrap();
    let urdf = dir.join("dae_cabinet.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="dae_cabinet">
  <link name="body">
    <visual><geometry><mesh filename="body.dae"/></geometry></visual>
    <collision><origin xyz="-0.25 0 0.4"/><geometry><box size="0.5 0.6 0.8"/></geometry></collision>
  </link>
  <link name="drawer">
    <visual><origin xyz="0.01 0 0"/><geometry><box size="0.02 0.56 0.18"/></geometry></visual>
    <visual name="handle"><origin xyz="0.035 0 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.006" length="0.2"/></geometry></visual>
  </link>
  <joint name="slide" type="prismatic"><origin xyz="0 0 0.6"/><parent link="body"/>
    <child link="drawer"/><axis xyz="1 0 0"/><limit lower="0" upper="0.3" effort="1" velocity="1"/></joint>
</robot>"#,
    )
    .unwrap();
    let (scene, guessed) =
        ajar_sim::scene_with_urdf_object_noted(&urdf, &UrdfImport::default()).unwrap();
    let unit = &scene.units[0];
    assert!(unit.visuals.is_empty() && unit.fronts.iter().all(|f| f.visuals.is_empty()));
    assert_eq!(unit.fronts.len(), 1);
    assert!(
        guessed
            .iter()
            .any(|g| g.contains("not drawn") && g.contains("body.dae")),
        "{guessed:?}"
    );
    std::fs::remove_dir_all(dir).ok();
}

/// Whether room point `p` lies inside one of `unit`'s carcass solids (the physics' statics).
fn in_carcass(scene: &Scene, p: nalgebra::Point3<f64>) -> bool {
    solids(scene, &[]).iter().any(|s| {
        let (Part::Carcass(_), ajar_core::Shape::Box { half_extents }) = (s.part, s.shape) else {
            return false;
        };
        let local = s.room_from_shape.inverse() * p;
        (0..3).all(|k| local[k].abs() <= half_extents[k])
    })
}

#[test]
fn the_carcass_touches_as_its_collision_geometry_says() {
    // A side table of primitives: a top on four legs with a drawer under the top. Its bounding
    // box made a hollow box of boards, with a bottom board on the floor between the legs.
    let urdf = r#"<?xml version="1.0"?>
<robot name="side_table">
  <link name="base"/>
  <link name="frame">
    <collision><origin xyz="-0.25 0 0.71"/><geometry><box size="0.5 0.6 0.03"/></geometry></collision>
    <collision><origin xyz="-0.03 -0.27 0.35"/><geometry><box size="0.04 0.04 0.7"/></geometry></collision>
    <collision><origin xyz="-0.03 0.27 0.35"/><geometry><box size="0.04 0.04 0.7"/></geometry></collision>
    <collision><origin xyz="-0.47 -0.27 0.35"/><geometry><box size="0.04 0.04 0.7"/></geometry></collision>
    <collision><origin xyz="-0.47 0.27 0.35"/><geometry><box size="0.04 0.04 0.7"/></geometry></collision>
  </link>
  <joint name="fixed" type="fixed"><parent link="base"/><child link="frame"/></joint>
  <link name="drawer">
    <collision><origin xyz="0.01 0 0.6"/><geometry><box size="0.02 0.5 0.14"/></geometry></collision>
    <collision><origin xyz="0.035 0 0.6"/><geometry><box size="0.03 0.12 0.02"/></geometry></collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="frame"/><child link="drawer"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="10"/>
  </joint>
</robot>
"#;
    let dir = std::env::temp_dir().join(format!("ajar-side-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("side_table.urdf");
    std::fs::write(&path, urdf).unwrap();
    let scene = scene_with_urdf_object_with(&path, &UrdfImport::default()).unwrap();
    let unit = &scene.units[0];
    assert!(
        (1..=60).contains(&unit.collision.len()),
        "{} boxes",
        unit.collision.len()
    );
    let frame = ajar_sim::room_from_unit(unit);
    // (outward, right, up) in the unit frame, about its face's bottom centre.
    let at = |x: f64, y: f64, z: f64| frame * nalgebra::Point3::new(x, y, z);
    // Legs and top are solid to the robot; the floor between the legs is free.
    assert!(in_carcass(&scene, at(-0.03, -0.27, 0.3)), "a front leg");
    assert!(in_carcass(&scene, at(-0.25, 0.0, 0.71)), "the top");
    assert!(
        !in_carcass(&scene, at(-0.25, 0.0, 0.01)),
        "a bottom board on the floor"
    );
    assert!(
        !in_carcass(&scene, at(-0.25, -0.29, 0.3)),
        "a side board between the legs"
    );
    // Nothing of the carcass stands in front of its face, where the drawer is.
    assert!(!in_carcass(&scene, at(0.01, 0.0, 0.6)));
    // A scene file keeps the boxes.
    let back = Scene::from_json_str(&scene.to_json(), "side_table.json").unwrap();
    assert_eq!(back.units[0].collision, unit.collision);
    std::fs::remove_dir_all(dir).ok();
}
