//! FK to the grasp centre plus the whole-body Jacobian, and the camera pose, for the built-in
//! model and a URDF-loaded one (the official dex-wrist file when ../shared is present, else the
//! built-in model written to URDF and read back).
// criterion_group! defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

use std::hint::black_box;
use std::path::PathBuf;

use ajar_core::BasePose;
use ajar_robot::{Configuration, StretchModel};
use criterion::{criterion_group, criterion_main, Criterion};

fn configurations() -> Vec<(BasePose, Configuration)> {
    (0..256)
        .map(|i| {
            let s = i as f64 / 256.0;
            (
                BasePose::new(s, -s, 3.0 * s),
                Configuration {
                    lift: 1.1 * s,
                    arm: 0.52 * (1.0 - s),
                    wrist_yaw: -1.75 + 5.75 * s,
                    wrist_pitch: -1.57 + 2.1 * s,
                    wrist_roll: -3.0 + 6.0 * s,
                    ..Default::default()
                },
            )
        })
        .collect()
}

fn urdf_model() -> (StretchModel, &'static str) {
    let official = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/robots/stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_dex_wrist.urdf");
    match StretchModel::from_urdf_file(&official) {
        Ok(model) => (model, "official-urdf"),
        Err(_) => {
            let text = ajar_robot::write_urdf(StretchModel::builtin().tree());
            let model =
                StretchModel::from_urdf_str(&text, "built-in export").expect("export reads back");
            (model, "exported-urdf")
        }
    }
}

fn kinematics(c: &mut Criterion) {
    let configs = configurations();
    let (urdf, urdf_name) = urdf_model();
    for (name, model) in [("builtin", StretchModel::builtin()), (urdf_name, urdf)] {
        let mut i = 0;
        c.bench_function(&format!("fk_jacobian/{name}"), |b| {
            b.iter(|| {
                let (base, q) = &configs[i & 255];
                i += 1;
                black_box(model.grasp_center_whole_body(black_box(base), black_box(q)))
            })
        });
        let mut i = 0;
        c.bench_function(&format!("camera_pose/{name}"), |b| {
            b.iter(|| {
                let (_, q) = &configs[i & 255];
                i += 1;
                black_box(model.base_from_camera(black_box(q.wrist_roll), black_box(q.wrist_pitch)))
            })
        });
    }
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
