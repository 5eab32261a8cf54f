//! Mutation fuzzing of every parser a user's file reaches (issue 20): a valid input of each
//! format is damaged at random (bytes flipped, cut, duplicated, inserted, numbers swapped for
//! extreme ones) and fed to the parser, which must return (an answer or an error), never panic,
//! and never take unbounded time or memory. A proptest equivalent of `cargo fuzz` that runs in
//! CI's `cargo test` in bounded time: 1,000 cases per parser by default (set the
//! environment variable `AJAR_FUZZ_CASES` for a longer run). A crash proptest finds is shrunk to
//! a small input and printed; it then belongs in a test of its own.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("AJAR_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000)
}

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// One damage to a byte string.
#[derive(Debug, Clone)]
enum Edit {
    Flip { at: usize, bit: u8 },
    Cut { at: usize },
    Drop { at: usize, len: usize },
    Duplicate { at: usize, len: usize },
    Insert { at: usize, bytes: Vec<u8> },
}

/// Tokens that break parsers in interesting ways: extremes, non-numbers, structure.
const TOKENS: &[&str] = &[
    "1e308",
    "-1e308",
    "NaN",
    "nan",
    "inf",
    "-0",
    "0",
    "-1",
    "4294967296",
    "1e-320",
    "18446744073709551616",
    "null",
    "[]",
    "{}",
    "\"\"",
    ",",
    "]",
    "}",
    "\"",
    "<",
    "/>",
    "=",
];

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Edit::Flip { at, bit }),
        any::<usize>().prop_map(|at| Edit::Cut { at }),
        (any::<usize>(), 1usize..64).prop_map(|(at, len)| Edit::Drop { at, len }),
        (any::<usize>(), 1usize..64).prop_map(|(at, len)| Edit::Duplicate { at, len }),
        (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..8))
            .prop_map(|(at, bytes)| Edit::Insert { at, bytes }),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(at, k)| Edit::Insert {
            at,
            bytes: TOKENS[k].as_bytes().to_vec()
        }),
    ]
}

fn damaged(valid: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut bytes = valid.to_vec();
    for e in edits {
        if bytes.is_empty() {
            break;
        }
        let n = bytes.len();
        match e {
            Edit::Flip { at, bit } => bytes[at % n] ^= 1 << bit,
            Edit::Cut { at } => bytes.truncate(at % n),
            Edit::Drop { at, len } => {
                let start = at % n;
                bytes.drain(start..(start + len).min(n));
            }
            Edit::Duplicate { at, len } => {
                let start = at % n;
                let piece = bytes[start..(start + len).min(n)].to_vec();
                bytes.splice(start..start, piece);
            }
            Edit::Insert { at, bytes: new } => {
                let start = at % (n + 1);
                bytes.splice(start..start, new.iter().copied());
            }
        }
    }
    bytes
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    proptest::collection::vec(edit(), 1..6)
}

fn temp() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("ajar-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    })
}

/// A file of `bytes` under a name unique to this thread and case.
fn file(name: &str, bytes: &[u8]) -> PathBuf {
    let path = temp().join(format!("{:?}-{name}", std::thread::current().id()));
    std::fs::write(&path, bytes).unwrap();
    path
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

struct Samples {
    scene_json: Vec<u8>,
    scene_toml: Vec<u8>,
    urdf: Vec<u8>,
    labels: Vec<u8>,
    articulation: Vec<u8>,
    png_rgb: Vec<u8>,
    png_depth: Vec<u8>,
    coco: Vec<u8>,
    weights_header: Vec<u8>,
    object_urdf: Vec<u8>,
    shard_summary: Vec<u8>,
    shard_episodes: Vec<u8>,
}

fn samples() -> &'static Samples {
    static SAMPLES: OnceLock<Samples> = OnceLock::new();
    SAMPLES.get_or_init(|| {
        let scene = ajar_sim::generate(5, &Default::default());
        let view = ajar_sim::dataset_view(41).unwrap();
        let (w, h) = (
            view.intrinsics.width as usize,
            view.intrinsics.height as usize,
        );
        let rgb = file("sample-rgb.png", &[]);
        ajar_image::write_png_rgb8(&rgb, 32, 24, &view.rgb[..32 * 24 * 3]).unwrap();
        let depth = file("sample-depth.png", &[]);
        ajar_image::write_png_gray16(&depth, 32, 24, &view.depth_mm[..32 * 24]).unwrap();
        let data = temp().join("sample-dataset");
        ajar_sim::write_dataset(1, 7, &data, &|| {}).unwrap();
        let weights = ajar_detector::SHIPPED_WEIGHTS;
        let header_len = u64::from_le_bytes(weights[..8].try_into().unwrap()) as usize;
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        assert_eq!((w, h), (640, 480));
        Samples {
            scene_json: scene.to_json().into_bytes(),
            scene_toml: scene.to_toml().unwrap().into_bytes(),
            urdf: ajar_robot::write_urdf(ajar_robot::StretchModel::builtin().tree()).into_bytes(),
            labels: serde_json::to_vec(&view.labels).unwrap(),
            articulation: std::fs::read(root.join("docs/examples/left_door.json")).unwrap(),
            png_rgb: std::fs::read(&rgb).unwrap(),
            png_depth: std::fs::read(&depth).unwrap(),
            coco: std::fs::read(data.join("annotations.json")).unwrap(),
            // The header and a little data: the part a parser reads before any tensor.
            weights_header: weights[..(8 + header_len + 64).min(weights.len())].to_vec(),
            object_urdf: std::fs::read(
                root.join("crates/ajar-sim/tests/data/cabinet/cabinet.urdf"),
            )
            .unwrap(),
            // A committed run (the study's paper31): one shard holding the whole run.
            shard_summary: std::fs::read(root.join("docs/study/paper31/summary.json")).unwrap(),
            shard_episodes: std::fs::read(root.join("docs/study/paper31/episodes.jsonl")).unwrap(),
        }
    })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn scene_json_and_toml(e in edits()) {
        let s = samples();
        let _ = ajar_sim::Scene::from_json_str(&text(&damaged(&s.scene_json, &e)), "fuzz.json");
        let _ = ajar_sim::Scene::from_toml_str(&text(&damaged(&s.scene_toml, &e)), "fuzz.toml");
    }

    #[test]
    fn robot_urdf(e in edits()) {
        let t = text(&damaged(&samples().urdf, &e));
        let _ = ajar_robot::parse_urdf(&t, "fuzz.urdf");
        let _ = ajar_robot::StretchModel::from_urdf_str(&t, "fuzz.urdf");
    }

    #[test]
    fn object_urdf_import(e in edits()) {
        let s = samples();
        // Beside its mesh, so that the damaged file can still name it.
        let dir = temp().join(format!("{:?}-object", std::thread::current().id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mesh = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../ajar-sim/tests/data/cabinet/handle.obj");
        std::fs::copy(mesh, dir.join("handle.obj")).unwrap();
        let path = dir.join("object.urdf");
        std::fs::write(&path, damaged(&s.object_urdf, &e)).unwrap();
        let _ = ajar_sim::Scene::load(&path);
    }

    #[test]
    fn labels_and_detections(e in edits()) {
        let t = text(&damaged(&samples().labels, &e));
        let _ = ajar_perception::read_detections(&t, 640, 480, "fuzz-labels.json");
    }

    #[test]
    fn articulation(e in edits()) {
        let t = text(&damaged(&samples().articulation, &e));
        if let Ok(a) = ajar_planning::ArticulationFile::from_json(&t, "fuzz-articulation.json") {
            // What parses must plan or fail cleanly.
            let _ = ajar_planning::plan(
                &ajar_robot::StretchModel::builtin(),
                &a,
                &[],
                &ajar_planning::PlanSettings { search: false, ..Default::default() },
            );
        }
    }

    #[test]
    fn png_colour_and_depth(e in edits()) {
        let s = samples();
        let _ = ajar_image::read_image_rgb8(&file("fuzz-rgb.png", &damaged(&s.png_rgb, &e)));
        let _ = ajar_image::read_png_rgb8(&file("fuzz-rgb2.png", &damaged(&s.png_rgb, &e)));
        let _ = ajar_image::read_png_gray16(&file("fuzz-depth.png", &damaged(&s.png_depth, &e)));
    }

    #[test]
    fn coco_annotations(e in edits()) {
        let bytes = damaged(&samples().coco, &e);
        if let Ok(dataset) = serde_json::from_slice::<ajar_core::CocoDataset>(&bytes) {
            let _ = ajar_core::validate_dataset(&dataset, "fuzz-annotations.json");
        }
        let images = temp().join("sample-dataset");
        let map = ajar_detector::CategoryMap::default();
        let _ = ajar_detector::import_coco(&file("fuzz-coco.json", &bytes), &images, &map);
    }

    #[test]
    fn shard_folders_merged(e in edits(), which in 0..3u8) {
        let s = samples();
        let dir = temp().join(format!("{:?}-shard", std::thread::current().id()));
        let out = temp().join(format!("{:?}-merged", std::thread::current().id()));
        let _ = std::fs::remove_dir_all(&out);
        std::fs::create_dir_all(&dir).unwrap();
        let (summary, episodes) = match which {
            0 => (damaged(&s.shard_summary, &e), s.shard_episodes.clone()),
            1 => (s.shard_summary.clone(), damaged(&s.shard_episodes, &e)),
            _ => (damaged(&s.shard_summary, &e), damaged(&s.shard_episodes, &e)),
        };
        std::fs::write(dir.join("summary.json"), summary).unwrap();
        std::fs::write(dir.join("episodes.jsonl"), episodes).unwrap();
        let _ = ajar_eval::merge(std::slice::from_ref(&dir), &out);
    }

    #[test]
    fn weights_header(e in edits()) {
        let _ = ajar_detector::read_weights_header(&damaged(&samples().weights_header, &e), "fuzz.safetensors");
    }
}
