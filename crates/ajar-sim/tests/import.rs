//! Importing a PartNet-Mobility style cabinet from URDF.

use std::path::PathBuf;

use ajar_core::ArticulationKind;
use ajar_sim::{sample_view, BarOrientation, FrontKind, Hinge, Scene};

fn cabinet() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/cabinet/cabinet.urdf")
}

/// The test cabinet with `edit` applied (it must change the text), written as `name` into a
/// folder of its own beside the cabinet's mesh; returns the file and the folder to remove.
fn cabinet_variant(name: &str, edit: impl Fn(&str) -> String) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("ajar-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        cabinet().with_file_name("handle.obj"),
        dir.join("handle.obj"),
    )
    .unwrap();
    let text = std::fs::read_to_string(cabinet()).unwrap();
    let edited = edit(&text);
    assert_ne!(edited, text, "{name}: the edit changed nothing");
    let path = dir.join(format!("{name}.urdf"));
    std::fs::write(&path, edited).unwrap();
    (path, dir)
}

#[test]
fn a_urdf_cabinet_becomes_a_unit_with_a_door_and_a_drawer() {
    let scene = Scene::load(&cabinet()).unwrap();
    let unit = &scene.units[0];
    assert!(
        (unit.width - 0.6).abs() < 1e-6
            && (unit.depth - 0.5).abs() < 1e-6
            && (unit.height - 0.8).abs() < 1e-6
    );
    let door = unit
        .fronts
        .iter()
        .find(|f| f.kind == FrontKind::Door)
        .unwrap();
    let drawer = unit
        .fronts
        .iter()
        .find(|f| f.kind == FrontKind::Drawer)
        .unwrap();
    // The body faces -x; a viewer there looking toward +x has -y on the right, where the hinge is.
    assert_eq!(door.hinge, Some(Hinge::Right));
    // The file opens toward negative angles; the import flips them to ajar's positive opening.
    assert!((door.joint.upper - 1.8).abs() < 1e-9 && door.joint.lower == 0.0);
    assert!((door.joint.damping - 0.3).abs() < 1e-12);
    let door_handle = door.handle.unwrap();
    assert_eq!(door_handle.orientation, BarOrientation::Vertical);
    assert!(
        door_handle.u < 0.2,
        "the door handle sits near the free (left) edge: u = {}",
        door_handle.u
    );
    assert!((drawer.joint.upper - 0.35).abs() < 1e-9);
    assert!((drawer.joint.mass - 1.5).abs() < 1e-12);
    let drawer_handle = drawer.handle.unwrap();
    assert_eq!(drawer_handle.orientation, BarOrientation::Horizontal);
    assert!(
        (drawer_handle.length - 0.2).abs() < 1e-6,
        "mesh bounds give the bar's length"
    );
    assert!((drawer.bottom + drawer.height / 2.0 - 0.68).abs() < 1e-6);
}

#[test]
fn an_imported_cabinet_renders_with_labels() {
    let scene = Scene::load(&cabinet()).unwrap();
    let (view, _) = sample_view(&scene, 4).unwrap();
    let kinds: Vec<ArticulationKind> = view.labels.objects.iter().map(|o| o.kind).collect();
    assert!(!kinds.is_empty());
    assert!(
        kinds
            .iter()
            .all(|k| matches!(k, ArticulationKind::RightHinged | ArticulationKind::Drawer)),
        "{kinds:?}"
    );
}

#[test]
fn an_imported_object_takes_its_files_colours_by_value_and_by_name() {
    // The carcass by a named material, the door's panel and its bar inline; the drawer none.
    let (path, dir) = cabinet_variant("coloured", |text| {
        text.replace(
            r#"<robot name="test_cabinet">"#,
            r#"<robot name="test_cabinet">
  <material name="oak"><color rgba="0.6 0.45 0.3 1"/></material>"#,
        )
        .replace(
            r#"<geometry><box size="0.5 0.6 0.8"/></geometry></visual>"#,
            r#"<geometry><box size="0.5 0.6 0.8"/></geometry><material name="oak"/></visual>"#,
        )
        .replace(
            r#"<geometry><box size="0.02 0.3 0.5"/></geometry></visual>"#,
            r#"<geometry><box size="0.02 0.3 0.5"/></geometry><material name="blue"><color rgba="0.1 0.2 0.8 1"/></material></visual>"#,
        )
        .replace(
            r#"<geometry><cylinder radius="0.006" length="0.16"/></geometry></visual>"#,
            r#"<geometry><cylinder radius="0.006" length="0.16"/></geometry><material name="brass"><color rgba="0.8 0.6 0.2 1"/></material></visual>"#,
        )
    });
    let scene = Scene::load(&path).unwrap();
    let unit = &scene.units[0];
    assert_eq!(unit.carcass_material.color, [0.6, 0.45, 0.3]);
    let of = |kind: FrontKind| unit.fronts.iter().find(|f| f.kind == kind).unwrap();
    let (door, drawer) = (of(FrontKind::Door), of(FrontKind::Drawer));
    assert_eq!(door.material.color, [0.1, 0.2, 0.8]);
    assert_eq!(
        door.handle.as_ref().unwrap().material.color,
        [0.8, 0.6, 0.2]
    );
    // Nothing said: cream paint and a metal bar, as before.
    assert_eq!(drawer.material.color, [0.8, 0.78, 0.72]);
    assert_eq!(
        drawer.handle.as_ref().unwrap().material.color,
        [0.7, 0.7, 0.72]
    );
    // And the camera sees a blue door: the middle of its labelled face is bluer than red.
    let (view, _) = sample_view(&scene, 4).unwrap();
    let label = view
        .labels
        .objects
        .iter()
        .find(|o| o.kind == ArticulationKind::RightHinged)
        .expect("the door in view");
    let centre = label
        .corners_px
        .iter()
        .fold([0.0, 0.0], |a, c| [a[0] + c[0] / 4.0, a[1] + c[1] / 4.0]);
    let width = view.intrinsics.width as usize;
    let at = (centre[1] as usize * width + centre[0] as usize) * 3;
    let (r, b) = (view.rgb[at], view.rgb[at + 2]);
    assert!(
        b > r + 40,
        "the door's middle reads rgb {:?}",
        &view.rgb[at..at + 3]
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn broken_urdf_objects_name_the_problem() {
    let dir = std::env::temp_dir().join(format!("ajar-import-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(cabinet()).unwrap();
    let missing_mesh = dir.join("missing.urdf");
    std::fs::write(&missing_mesh, &text).unwrap();
    let err = Scene::load(&missing_mesh).unwrap_err().to_string();
    assert!(
        err.contains("handle.obj") && err.contains("drawer"),
        "{err}"
    );
    let no_joints = dir.join("static.urdf");
    std::fs::write(&no_joints, r#"<robot name="s"><link name="a"><visual><geometry><box size="1 1 1"/></geometry></visual></link></robot>"#).unwrap();
    let err = Scene::load(&no_joints).unwrap_err().to_string();
    assert!(
        err.contains("static.urdf") && err.contains("revolute or prismatic"),
        "{err}"
    );
    // A revolute joint without <limit> (urdf-rs reads [0, 0]): a door that cannot open is
    // refused by name, not imported as one opening 0.001 rad.
    for name in ["handle.obj", "cabinet.urdf"] {
        std::fs::copy(cabinet().with_file_name(name), dir.join(name)).unwrap();
    }
    let no_limit = dir.join("no_limit.urdf");
    let without = text.replace(
        r#"<limit lower="-1.8" upper="0" effort="10" velocity="1"/>"#,
        "",
    );
    assert_ne!(without, text);
    std::fs::write(&no_limit, without).unwrap();
    let err = Scene::load(&no_limit).unwrap_err().to_string();
    assert!(
        err.contains("no_limit.urdf") && err.contains("door_hinge") && err.contains("<limit>"),
        "{err}"
    );
    // A chain of 20,000 links: refused at once by count, not walked in quadratic time.
    let links: String = (0..20_000)
        .map(|i| format!(r#"<link name="l{i}"/>"#))
        .collect();
    let joints: String = (1..20_000)
        .map(|i| format!(r#"<joint name="j{i}" type="fixed"><parent link="l{}"/><child link="l{i}"/></joint>"#, i - 1))
        .collect();
    let chain = dir.join("chain.urdf");
    std::fs::write(
        &chain,
        format!(r#"<robot name="c">{links}{joints}</robot>"#),
    )
    .unwrap();
    let err = Scene::load(&chain).unwrap_err().to_string();
    assert!(
        err.contains("chain.urdf") && err.contains("20000 links"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_slide_along_the_face_is_refused_as_a_sliding_door_not_imported_as_a_drawer() {
    // The drawer's slide turned to run along the face (the cabinet faces -x): a sliding door.
    let (path, dir) = cabinet_variant("sliding", |text| {
        text.replace(r#"<axis xyz="-1 0 0"/>"#, r#"<axis xyz="0 -1 0"/>"#)
    });
    let err = Scene::load(&path).unwrap_err().to_string();
    assert!(
        err.contains("sliding.urdf")
            && err.contains("drawer_slide")
            && err.contains("sliding door")
            && err.contains("90 degrees"),
        "{err}"
    );
    // A slide 20 degrees off the normal is still a drawer.
    let (path, dir_2) = cabinet_variant("leaning", |text| {
        text.replace(r#"<axis xyz="-1 0 0"/>"#, r#"<axis xyz="-0.94 -0.342 0"/>"#)
    });
    let scene = Scene::load(&path).unwrap();
    let kinds: Vec<FrontKind> = scene.units[0].fronts.iter().map(|f| f.kind).collect();
    assert!(kinds.contains(&FrontKind::Drawer), "{kinds:?}");
    let _ = std::fs::remove_dir_all(dir);
    let _ = std::fs::remove_dir_all(dir_2);
}

#[test]
fn a_drawers_front_and_handle_come_from_part_names_and_its_back_is_not_taken_for_its_front() {
    // PartNet-Mobility style: the drawer's parts named, its body and its back (as large as its
    // front) listed after the front and the handle.
    let parts = |named: bool| {
        move |text: &str| {
            let name = |n: &str| {
                if named {
                    format!(r#" name="{n}""#)
                } else {
                    String::new()
                }
            };
            text.replace(
                r#"<visual><origin xyz="-0.01 0 0"/><geometry><box size="0.02 0.56 0.18"/></geometry></visual>
    <visual><origin xyz="0 0 0"/><geometry><mesh filename="handle.obj"/></geometry></visual>"#,
                &format!(
                    r#"<visual{}><origin xyz="-0.01 0 0"/><geometry><box size="0.02 0.56 0.18"/></geometry></visual>
    <visual{}><origin xyz="0 0 0"/><geometry><mesh filename="handle.obj"/></geometry></visual>
    <visual{}><origin xyz="0.21 0 -0.02"/><geometry><box size="0.4 0.54 0.14"/></geometry></visual>
    <visual{}><origin xyz="0.42 0 0"/><geometry><box size="0.02 0.56 0.18"/></geometry></visual>"#,
                    name("drawer_front-2"),
                    name("handle-3"),
                    name("drawer_box-1"),
                    name("drawer_back-4")
                ),
            )
        }
    };
    for named in [true, false] {
        let (path, dir) = cabinet_variant(if named { "named" } else { "unnamed" }, parts(named));
        let scene = Scene::load(&path).unwrap();
        let drawer = scene.units[0]
            .fronts
            .iter()
            .find(|f| f.kind == FrontKind::Drawer)
            .unwrap();
        // The front's 2 cm panel, and the 20 cm bar of 1.2 cm, 0.5-1.7 cm out from its face.
        assert!(
            (drawer.thickness - 0.02).abs() < 1e-6,
            "named {named}: {drawer:?}"
        );
        let handle = drawer.handle.as_ref().expect("a handle");
        assert_eq!(handle.orientation, BarOrientation::Horizontal, "{handle:?}");
        assert!(
            (handle.length - 0.2).abs() < 0.01,
            "named {named}: {handle:?}"
        );
        assert!(handle.diameter < 0.015, "named {named}: {handle:?}");
        assert!(
            (0.008..0.014).contains(&handle.standoff),
            "named {named}: {handle:?}"
        );
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn a_ros_package_layout_with_package_uris_and_limits_without_velocity_imports_as_the_plain_file() {
    // urdf/ beside meshes/ under a folder whose package.xml names the package; the drawer's
    // <limit> has no velocity (as in PartNet-Mobility). Fault 1 and fault 2 of issue 19.
    let packaged = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/ros_package/test_cabinet_description/urdf/cabinet.urdf");
    let text = std::fs::read_to_string(&packaged).unwrap();
    assert!(text.contains("package://test_cabinet_description/meshes/handle.obj"));
    assert!(text.contains(r#"<limit lower="0" upper="0.35" effort="10"/>"#));
    // The same object, but for where its meshes were read from.
    let unsourced = |path: &std::path::Path| {
        let mut scene = Scene::load(path).unwrap();
        for front in &mut scene.units[0].fronts {
            for mesh in &mut front.visuals {
                std::sync::Arc::make_mut(mesh).source.clear();
            }
        }
        scene
    };
    let (scene, plain) = (unsourced(&packaged), unsourced(&cabinet()));
    assert_eq!(scene.units[0].fronts, plain.units[0].fronts);
    assert_eq!(scene.units[0].width, plain.units[0].width);
}

/// The test cabinet with its door on a `continuous` joint (no limits), as [`cabinet_variant`].
fn continuous_door(name: &str) -> (PathBuf, PathBuf) {
    cabinet_variant(name, |text| {
        text.replace(
            r#"<joint name="door_hinge" type="revolute">"#,
            r#"<joint name="door_hinge" type="continuous">"#,
        )
        .replace(
            r#"<limit lower="-1.8" upper="0" effort="10" velocity="1"/>"#,
            "",
        )
    })
}

#[test]
fn a_continuous_door_opening_toward_negative_angles_opens_a_quarter_turn() {
    // Issue 19, fault 7: a continuous joint got 0..pi/2, flipped to 0..0 (a door that cannot
    // open). It now opens a quarter turn outward, whichever sign that is.
    let (path, dir) = continuous_door("continuous");
    let scene = Scene::load(&path).unwrap();
    let door = scene.units[0]
        .fronts
        .iter()
        .find(|f| f.kind == FrontKind::Door)
        .unwrap();
    assert_eq!(door.hinge, Some(Hinge::Right));
    assert_eq!(door.joint.lower, 0.0);
    assert!(
        (door.joint.upper - std::f64::consts::FRAC_PI_2).abs() < 1e-9,
        "{}",
        door.joint.upper
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// What importing `path` guessed.
fn guesses(path: &std::path::Path) -> Vec<String> {
    ajar_sim::scene_with_urdf_object_noted(path, &ajar_sim::UrdfImport::default())
        .unwrap()
        .1
}

#[test]
fn what_the_file_left_to_a_default_or_gave_past_what_the_unit_holds_is_reported() {
    // The test cabinet: the drawer's joint has no <dynamics>, the door's link no mass.
    let plain = guesses(&cabinet());
    assert_eq!(plain.len(), 2, "{plain:?}");
    assert!(plain
        .iter()
        .any(|g| g.contains("drawer_slide") && g.contains("<dynamics>")));
    assert!(plain
        .iter()
        .any(|g| g.contains("\"door\"") && g.contains("no mass")));
    // A continuous door: its quarter turn is a default, and said so.
    let (path, dir) = continuous_door("continuous_noted");
    assert!(guesses(&path)
        .iter()
        .any(|g| g.contains("door_hinge") && g.contains("continuous")));
    std::fs::remove_dir_all(&dir).ok();
    // One-sided the other way: the door's range also turns 0.5 rad inward past closed, and the
    // drawer's slides 0.8 m, more than the 0.5 m carcass holds.
    let (path, dir) = cabinet_variant("past_closed", |text| {
        text.replace(r#"lower="-1.8" upper="0""#, r#"lower="-1.8" upper="0.5""#)
            .replace(r#"lower="0" upper="0.35""#, r#"lower="0" upper="0.8""#)
    });
    let noted = guesses(&path);
    assert!(
        noted
            .iter()
            .any(|g| g.contains("door_hinge") && g.contains("0.500 past closed")),
        "{noted:?}"
    );
    assert!(
        noted
            .iter()
            .any(|g| g.contains("drawer_slide") && g.contains("cut to its depth")),
        "{noted:?}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_y_up_file_read_as_y_up_and_a_scaled_read_give_the_objects_real_shape() {
    // Issue 19, fault 8. The test cabinet expressed with +y up (a root link turned -90 degrees
    // about x), read with `UpAxis::Y`, is the plain cabinet again.
    use ajar_sim::{import_urdf_unit, import_urdf_unit_with, UnitPose, UpAxis, UrdfImport};
    let (path, dir) = cabinet_variant("y_up", |text| {
        text.replace(
            r#"<link name="base"/>"#,
            r#"<link name="file_root"/><link name="base"/>
  <joint name="to_y_up" type="fixed"><origin rpy="-1.5707963267948966 0 0"/><parent link="file_root"/><child link="base"/></joint>"#,
        )
    });
    let pose = UnitPose {
        x: 2.0,
        y: 0.5,
        yaw: 0.0,
    };
    let plain = import_urdf_unit(&cabinet(), "c", pose).unwrap();
    // Read as z-up, the y-up file is a different (lying) object.
    let lying = import_urdf_unit(&path, "c", pose);
    assert!(lying.map_or(true, |u| (u.height - plain.height).abs() > 0.05));
    let upright = import_urdf_unit_with(
        &path,
        "c",
        pose,
        &UrdfImport {
            up: UpAxis::Y,
            ..UrdfImport::default()
        },
    )
    .unwrap();
    for (a, b) in [
        (upright.width, plain.width),
        (upright.depth, plain.depth),
        (upright.height, plain.height),
    ] {
        assert!((a - b).abs() < 1e-6, "{a} vs {b}");
    }
    assert_eq!(upright.fronts.len(), plain.fronts.len());
    for (a, b) in upright.fronts.iter().zip(&plain.fronts) {
        assert_eq!((a.kind, a.hinge), (b.kind, b.hinge));
        assert!((a.joint.upper - b.joint.upper).abs() < 1e-6);
        assert!((a.bottom - b.bottom).abs() < 1e-6 && (a.width - b.width).abs() < 1e-6);
    }
    // Twice the size: every length doubles, the door's angle does not.
    let doubled = import_urdf_unit_with(
        &cabinet(),
        "c",
        pose,
        &UrdfImport {
            scale: 2.0,
            ..UrdfImport::default()
        },
    )
    .unwrap();
    assert!((doubled.width - 2.0 * plain.width).abs() < 1e-6);
    assert!((doubled.height - 2.0 * plain.height).abs() < 1e-6);
    let kind =
        |u: &ajar_sim::Unit, k: FrontKind| u.fronts.iter().find(|f| f.kind == k).cloned().unwrap();
    let (d2, d1) = (
        kind(&doubled, FrontKind::Drawer),
        kind(&plain, FrontKind::Drawer),
    );
    assert!(
        (d2.joint.upper - 2.0 * d1.joint.upper).abs() < 1e-6,
        "{} {}",
        d2.joint.upper,
        d1.joint.upper
    );
    let (g2, g1) = (
        kind(&doubled, FrontKind::Door),
        kind(&plain, FrontKind::Door),
    );
    assert!((g2.joint.upper - g1.joint.upper).abs() < 1e-9);
    let bad = import_urdf_unit_with(
        &cabinet(),
        "c",
        pose,
        &UrdfImport {
            scale: 0.0,
            ..UrdfImport::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(bad.contains("--scale"), "{bad}");
    // The file's own y_up.import.toml says how to read it (what a dir: suite of objects in
    // several conventions relies on); a wrong one is named.
    assert_eq!(UrdfImport::beside(&path).unwrap(), UrdfImport::default());
    let sidecar = path.with_extension("import.toml");
    std::fs::write(&sidecar, "# PartNet-Mobility export\nup = \"y\"\n").unwrap();
    let how = UrdfImport::beside(&path).unwrap();
    assert_eq!(how.up, UpAxis::Y);
    let beside = import_urdf_unit_with(&path, "c", pose, &how).unwrap();
    assert_eq!(beside, upright);
    // Mounted as a wall cabinet: its carcass 1.4 m up, everything else as before.
    std::fs::write(&sidecar, "up = \"y\"\nelevation = 1.4\n").unwrap();
    let how = UrdfImport::beside(&path).unwrap();
    let on_the_wall = import_urdf_unit_with(&path, "c", pose, &how).unwrap();
    assert_eq!(on_the_wall.elevation, 1.4);
    assert_eq!(
        ajar_sim::Unit {
            elevation: upright.elevation,
            ..on_the_wall
        },
        upright
    );
    for (text, fault) in [
        ("up = \"x\"", "unknown variant"),
        ("scale = 500.0", "outside"),
        ("elevation = -1.0", "outside 0 to 2.5"),
    ] {
        std::fs::write(&sidecar, text).unwrap();
        let err = UrdfImport::beside(&path).unwrap_err().to_string();
        assert!(
            err.contains("y_up.import.toml") && err.contains(fault),
            "{err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
