//! The detector end to end on rendered views: training reduces the loss, weights files round
//! trip and bad ones are refused with the fault named, inference is deterministic, and the
//! shipped model finds fronts in a held-out view.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ajar_detector::dataset_samples;
use ajar_detector::Detector;
use ajar_detector::{DetectorConfig, Device};
use burn::optim::{AdamWConfig, GradientsParams};

/// A network small enough to train a few steps in a test.
fn tiny() -> DetectorConfig {
    DetectorConfig {
        input_long_side: 160,
        widths: [8, 8, 16, 16, 16],
        fpn_channels: 16,
        norm_groups: 4,
        box_head_width: 32,
        mask_head_channels: 8,
        mask_head_convs: 1,
        rois_per_image: 32,
        ..DetectorConfig::resnet()
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ajar-detector-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn rendered_dataset(name: &str, n: usize, seed: u64) -> PathBuf {
    let dir = temp_dir(name);
    ajar_sim::write_dataset(n, seed, &dir, &|| {}).unwrap();
    dir
}

#[test]
fn training_steps_reduce_the_loss_on_a_tiny_batch() {
    let data = rendered_dataset("train", 2, 40);
    let device = Device::flex().autodiff();
    device.seed(3);
    let mut detector = Detector::new(tiny(), &device);
    let batch = dataset_samples(&data, &detector, 2, None, 0.0, 0).unwrap();
    assert!(batch.iter().any(|s| !s.instances.is_empty()));
    let mut optimizer = AdamWConfig::new().init();
    let mut first = None;
    let mut last = f32::NAN;
    for step in 0..25 {
        // The same sampling seed each step: only the weights change the loss.
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(9);
        let (loss, parts) = detector.losses(&batch, &device, &mut rng);
        assert!(parts.total().is_finite(), "step {step}: {parts:?}");
        first.get_or_insert(parts.total());
        last = parts.total();
        let grads = GradientsParams::from_grads(loss.backward(), &detector.network);
        detector.network = optimizer.step(2e-3, detector.network, grads);
    }
    let first = first.unwrap();
    assert!(last < 0.8 * first, "loss {first} -> {last}");
    let _ = std::fs::remove_dir_all(&data);
}

#[test]
fn zoomed_out_samples_show_every_front_smaller_and_whole() {
    let data = rendered_dataset("zoom", 3, 40);
    let detector = Detector::new(tiny(), &Device::flex());
    let plain = dataset_samples(&data, &detector, 3, None, 0.0, 0).unwrap();
    let zoom = ajar_detector::Augmentation {
        zoom_out: 1.0,
        zoom_out_smallest: 0.4,
    };
    let width = |b: &[f32; 4]| b[2] - b[0];
    let mut fronts = 0;
    for seed in 0..4 {
        let zoomed = dataset_samples(&data, &detector, 3, Some(zoom), 0.0, seed).unwrap();
        for (p, z) in plain.iter().zip(&zoomed) {
            assert_eq!(p.canvas, z.canvas);
            // Smaller than the canvas, so nothing is cropped away: every front stays.
            assert_eq!(p.instances.len(), z.instances.len());
            let ratios: Vec<f32> = p
                .instances
                .iter()
                .zip(&z.instances)
                .map(|(p, z)| width(&z.bbox) / width(&p.bbox))
                .collect();
            for r in &ratios {
                assert!((0.39..0.81).contains(r), "front scaled by {r}");
                assert!(
                    (r - ratios[0]).abs() < 1e-3,
                    "one scale per image: {ratios:?}"
                );
            }
            fronts += ratios.len();
            // The canvas around the smaller image (at most 0.8 x 0.8 of it) is padding, zero
            // after normalisation.
            let padding = z.input.iter().filter(|&&v| v == 0.0).count();
            assert!(
                padding as f32 >= 0.3 * z.input.len() as f32,
                "{padding} padded values"
            );
        }
    }
    assert!(fronts > 0);
    let _ = std::fs::remove_dir_all(&data);
}

/// Sets every front's `visible_fraction` in a rendered dataset (`None`: as photos and older
/// datasets have it).
fn set_visible_fraction(dir: &Path, visible: Option<f64>) {
    let path = dir.join("annotations.json");
    let mut dataset: ajar_core::CocoDataset =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for a in &mut dataset.annotations {
        a.truth.as_mut().unwrap().visible_fraction = visible;
    }
    std::fs::write(&path, serde_json::to_string(&dataset).unwrap()).unwrap();
}

#[test]
fn fronts_mostly_hidden_are_left_out_at_min_visible_fraction() {
    let data = rendered_dataset("visible", 4, 40);
    let detector = Detector::new(tiny(), &Device::flex());
    let fronts = |min_visible: f64| -> usize {
        dataset_samples(&data, &detector, 4, None, min_visible, 0)
            .unwrap()
            .iter()
            .map(|s| s.instances.len())
            .sum()
    };
    // The renderer writes each front's share in view.
    let dataset: ajar_core::CocoDataset =
        serde_json::from_str(&std::fs::read_to_string(data.join("annotations.json")).unwrap())
            .unwrap();
    let shares: Vec<f64> = dataset
        .annotations
        .iter()
        .map(|a| a.truth.as_ref().unwrap().visible_fraction.unwrap())
        .collect();
    assert!(shares.iter().all(|v| *v > 0.0 && *v <= 1.0), "{shares:?}");
    let all = fronts(0.0);
    assert!(all > 0);
    let counts: Vec<usize> = [0.25, 0.5, 0.75, 1.0].map(fronts).to_vec();
    assert!(
        counts.windows(2).all(|c| c[1] <= c[0]) && counts[0] <= all,
        "a higher bar keeps fewer: {all} {counts:?}"
    );
    // Every front under the bar goes, every one over it stays, and fronts without the figure
    // (photos) always stay.
    set_visible_fraction(&data, Some(0.4));
    assert_eq!((fronts(0.5), fronts(0.4)), (0, all));
    set_visible_fraction(&data, None);
    assert_eq!(fronts(1.0), all);
    let _ = std::fs::remove_dir_all(&data);
}

/// Rewrites a rendered dataset as a real photo with boxes gives it: fronts of unknown type,
/// no masks, truth, orientation, seed or depth, and a hard negative on the first image.
fn as_box_only_photos(dir: &Path) {
    use ajar_core::{CocoDataset, FRONT_OF_UNKNOWN_TYPE, NOT_A_FRONT};
    let path = dir.join("annotations.json");
    let mut dataset: CocoDataset =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for a in &mut dataset.annotations {
        a.category_id = FRONT_OF_UNKNOWN_TYPE;
        a.segmentation = None;
        a.area = a.bbox[2] * a.bbox[3];
        a.truth = None;
        a.front = None;
        a.handle_orientation = None;
    }
    for image in &mut dataset.images {
        (image.seed, image.depth_file, image.intrinsics) = (None, None, None);
    }
    let mut negative = dataset.annotations[0].clone();
    negative.id = 999_999;
    negative.image_id = dataset.images[0].id;
    negative.category_id = NOT_A_FRONT;
    negative.bbox = [5.0, 5.0, 60.0, 150.0];
    negative.area = 9000.0;
    negative.keypoints = [0.0; 3];
    negative.num_keypoints = 0;
    dataset.annotations.push(negative);
    dataset.categories.extend(ajar_core::extra_categories());
    ajar_core::validate_dataset(&dataset, "box-only").unwrap();
    std::fs::write(&path, serde_json::to_string(&dataset).unwrap()).unwrap();
}

#[test]
fn box_only_fronts_of_unknown_type_train_only_what_they_have() {
    let data = rendered_dataset("boxes", 2, 40);
    as_box_only_photos(&data);
    let device = Device::flex().autodiff();
    device.seed(3);
    let mut detector = Detector::new(tiny(), &device);
    let batch = dataset_samples(&data, &detector, 2, None, 0.0, 0).unwrap();
    assert_eq!(
        batch[0].negatives.len(),
        1,
        "the hard negative is kept as such"
    );
    let instances: Vec<_> = batch.iter().flat_map(|s| &s.instances).collect();
    assert!(!instances.is_empty());
    assert!(instances
        .iter()
        .all(|i| i.class.is_none() && i.mask.is_none() && i.orientation.is_none()));
    let mut optimizer = AdamWConfig::new().init();
    let mut first = None;
    let mut last = f32::NAN;
    for step in 0..20 {
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(9);
        let (loss, parts) = detector.losses(&batch, &device, &mut rng);
        assert!(parts.total().is_finite(), "step {step}: {parts:?}");
        // Nothing to learn a mask or an orientation from: those parts stay exactly zero.
        assert_eq!((parts.mask, parts.orientation), (0.0, 0.0), "{parts:?}");
        first.get_or_insert(parts.class + parts.rpn_class);
        last = parts.class + parts.rpn_class;
        let grads = GradientsParams::from_grads(loss.backward(), &detector.network);
        detector.network = optimizer.step(2e-3, detector.network, grads);
    }
    let first = first.unwrap();
    assert!(last < 0.8 * first, "front-or-not loss {first} -> {last}");
    let _ = std::fs::remove_dir_all(&data);
}

fn saved_tiny(dir: &Path) -> (PathBuf, Detector, Device) {
    let device = Device::flex();
    device.seed(5);
    let detector = Detector::new(tiny(), &device);
    let path = dir.join("tiny.safetensors");
    ajar_detector::save_weights(&detector, &path, &BTreeMap::new()).unwrap();
    (path, detector, device)
}

#[test]
fn weights_round_trip_and_inference_is_deterministic() {
    let dir = temp_dir("roundtrip");
    let (path, detector, device) = saved_tiny(&dir);
    let loaded = ajar_detector::load_weights(&path, &device).unwrap();
    assert_eq!(loaded.config, detector.config);
    let view = ajar_sim::dataset_view(41).unwrap();
    let (w, h) = (
        view.intrinsics.width as usize,
        view.intrinsics.height as usize,
    );
    let rgb = ajar_image::upright(&view.rgb, w, h, 3);
    // An untrained network's detections are noise, but the same noise every time, and the
    // same from the original and the reloaded weights.
    let a = detector.detect(&rgb, h, w, &device);
    let b = detector.detect(&rgb, h, w, &device);
    let c = loaded.detect(&rgb, h, w, &device);
    assert_eq!(a, b);
    assert_eq!(a, c);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Both models find the same in a simulated view.
fn assert_same_detections(a: &Detector, b: &Detector, device: &Device) {
    let view = ajar_sim::dataset_view(41).unwrap();
    let (w, h) = (
        view.intrinsics.width as usize,
        view.intrinsics.height as usize,
    );
    let rgb = ajar_image::upright(&view.rgb, w, h, 3);
    assert_eq!(a.detect(&rgb, h, w, device), b.detect(&rgb, h, w, device));
}

#[test]
fn the_accept_score_is_rewritten_and_nothing_else() {
    let dir = temp_dir("accept");
    let (path, detector, device) = saved_tiny(&dir);
    let out = dir.join("accept.safetensors");
    let config = ajar_detector::set_accept_score(&path, &out, 0.55).unwrap();
    assert_eq!(config.accept_score, 0.55);
    let loaded = ajar_detector::load_weights(&out, &device).unwrap();
    assert_eq!(
        loaded.config,
        DetectorConfig {
            accept_score: 0.55,
            ..detector.config.clone()
        }
    );
    assert_same_detections(&detector, &loaded, &device);
    for bad in [0.1, 1.5, f32::NAN] {
        let err = ajar_detector::set_accept_score(&path, &out, bad).unwrap_err();
        assert!(err.to_string().contains("accept score"), "{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn post_processing_is_switched_and_nothing_else() {
    let dir = temp_dir("mirror");
    let (path, detector, device) = saved_tiny(&dir);
    let out = dir.join("mirror.safetensors");
    let flipped = !detector.config.flip_test;
    let switch = |mirror_test| ajar_detector::Switches {
        mirror_test: Some(mirror_test),
        hinge_from_handle: Some(true),
        test_proposals: Some(detector.config.test_proposals + 7),
        max_detections: Some(detector.config.max_detections + 3),
        input_long_side: Some(detector.config.input_long_side + 32),
    };
    let config = ajar_detector::set_switches(&path, &out, switch(flipped)).unwrap();
    assert_eq!(config.flip_test, flipped);
    let loaded = ajar_detector::load_weights(&out, &device).unwrap();
    assert_eq!(
        loaded.config,
        DetectorConfig {
            flip_test: flipped,
            hinge_from_handle: true,
            test_proposals: detector.config.test_proposals + 7,
            max_detections: detector.config.max_detections + 3,
            input_long_side: detector.config.input_long_side + 32,
            ..detector.config.clone()
        }
    );
    // Counts out of bounds are refused, naming the key.
    let zero = ajar_detector::Switches {
        test_proposals: Some(0),
        ..Default::default()
    };
    let e = ajar_detector::set_switches(&path, &dir.join("zero.safetensors"), zero)
        .unwrap_err()
        .to_string();
    assert!(e.contains("proposal"), "{e}");
    let many = ajar_detector::Switches {
        max_detections: Some(ajar_detector::MAX_ROIS + 1),
        ..Default::default()
    };
    let e = ajar_detector::set_switches(&path, &dir.join("many.safetensors"), many)
        .unwrap_err()
        .to_string();
    assert!(e.contains("max_detections"), "{e}");
    let tiny_input = ajar_detector::Switches {
        input_long_side: Some(10),
        ..Default::default()
    };
    let e = ajar_detector::set_switches(&path, &dir.join("tiny.safetensors"), tiny_input)
        .unwrap_err()
        .to_string();
    assert!(e.contains("input_long_side 10"), "{e}");
    // Switched back, it detects exactly as the original.
    let back = dir.join("back.safetensors");
    let undo = ajar_detector::Switches {
        mirror_test: Some(!flipped),
        hinge_from_handle: Some(false),
        test_proposals: Some(detector.config.test_proposals),
        max_detections: Some(detector.config.max_detections),
        input_long_side: Some(detector.config.input_long_side),
    };
    ajar_detector::set_switches(&out, &back, undo).unwrap();
    let restored = ajar_detector::load_weights(&back, &device).unwrap();
    assert_same_detections(&detector, &restored, &device);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_weights_files_are_refused_with_the_fault_named() {
    let dir = temp_dir("bad");
    let (path, _, device) = saved_tiny(&dir);
    let bytes = std::fs::read(&path).unwrap();
    let refuse = |bytes: Vec<u8>| {
        ajar_detector::load_weights_bytes(bytes, "w.safetensors", &device)
            .unwrap_err()
            .to_string()
    };
    let e = refuse(bytes[..bytes.len() - 100].to_vec());
    assert!(
        e.contains("w.safetensors") && e.contains("truncated"),
        "{e}"
    );
    let e = refuse(bytes[..5].to_vec());
    assert!(e.contains("truncated"), "{e}");
    let e = refuse(b"\x10\x00\x00\x00\x00\x00\x00\x00not json at all!".to_vec());
    assert!(e.contains("not a safetensors file"), "{e}");
    let mut flipped = bytes.clone();
    flipped[20] ^= 0xff;
    let e = refuse(flipped);
    assert!(e.contains("w.safetensors"), "{e}");
    // A header naming another network shape: the tensor that does not fit is named.
    let header_len = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    let header = std::str::from_utf8(&bytes[8..8 + header_len]).unwrap();
    let other = header.replace("\\\"fpn_channels\\\":16", "\\\"fpn_channels\\\":32");
    assert_ne!(other, header, "the config is in the header");
    let mut changed = Vec::new();
    let padded = format!("{other:<header_len$}");
    changed.extend_from_slice(&(padded.len() as u64).to_le_bytes());
    changed.extend_from_slice(padded.as_bytes());
    changed.extend_from_slice(&bytes[8 + header_len..]);
    let e = refuse(changed);
    assert!(e.contains("tensor") && e.contains("wants"), "{e}");
    // A file without our format tag.
    let foreign = header.replace("ajar_format", "other_thing");
    let mut changed = Vec::new();
    changed.extend_from_slice(&(foreign.len() as u64).to_le_bytes());
    changed.extend_from_slice(foreign.as_bytes());
    changed.extend_from_slice(&bytes[8 + header_len..]);
    let e = refuse(changed);
    assert!(e.contains("not an ajar detector"), "{e}");
    // A config asking for layers of 10^8 channels: refused before anything is built.
    let huge = header.replace("\\\"fpn_channels\\\":16", "\\\"fpn_channels\\\":100000000");
    assert_ne!(huge, header);
    let mut changed = Vec::new();
    changed.extend_from_slice(&(huge.len() as u64).to_le_bytes());
    changed.extend_from_slice(huge.as_bytes());
    changed.extend_from_slice(&bytes[8 + header_len..]);
    let e = refuse(changed);
    assert!(e.contains("fpn_channels") && e.contains("more than"), "{e}");
    // NaN in the data of a tensor: a diverged model, refused by name.
    let mut poisoned = bytes.clone();
    poisoned[8 + header_len..8 + header_len + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let e = refuse(poisoned);
    assert!(e.contains("NaN") && e.contains("tensor"), "{e}");
    let e = ajar_detector::load_weights(&dir.join("missing.safetensors"), &device)
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.safetensors"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn training_refuses_bad_settings_and_outputs_before_a_step_and_keeps_an_earlier_model() {
    let dir = temp_dir("train-guards");
    let (good, _, _) = saved_tiny(&dir);
    let before = std::fs::read(&good).unwrap();
    let data = rendered_dataset("train-guards-data", 1, 42);
    let train = |settings: &ajar_detector::TrainSettings, out: &Path| {
        ajar_detector::train(
            &[ajar_detector::TrainData {
                dir: data.clone(),
                weight: 1.0,
            }],
            out,
            tiny(),
            settings,
            ajar_detector::Start::Fresh,
            |_| {},
        )
        .unwrap_err()
        .to_string()
    };
    let base = ajar_detector::TrainSettings {
        steps: 1,
        batch: 1,
        augment: false,
        ..Default::default()
    };
    for (bad, says) in [
        (
            ajar_detector::TrainSettings {
                learning_rate: f64::NAN,
                ..base.clone()
            },
            "learning_rate",
        ),
        (
            ajar_detector::TrainSettings {
                batch: 100_000_000,
                ..base.clone()
            },
            "batch",
        ),
        (
            ajar_detector::TrainSettings {
                checkpoint_minutes: 0.0,
                ..base.clone()
            },
            "checkpoint_minutes",
        ),
        (
            ajar_detector::TrainSettings {
                zoom_out: 1.5,
                ..base.clone()
            },
            "zoom_out 1.5 is a share",
        ),
        (
            ajar_detector::TrainSettings {
                zoom_out_smallest: 0.9,
                ..base.clone()
            },
            "zoom_out_smallest",
        ),
    ] {
        let e = train(&bad, &good);
        assert!(e.contains(says), "{e}");
        assert_eq!(
            std::fs::read(&good).unwrap(),
            before,
            "the earlier model is kept"
        );
    }
    // A folder as --out: refused up front, and nothing (no .partial) left beside it.
    let e = train(&base, &dir);
    assert!(e.contains("is a folder"), "{e}");
    let stray: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".partial"))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
    // An output in a folder that does not exist yet: created, and the run writes its model.
    let nested = dir.join("new").join("model.safetensors");
    ajar_detector::train(
        &[ajar_detector::TrainData {
            dir: data.clone(),
            weight: 1.0,
        }],
        &nested,
        tiny(),
        &base,
        ajar_detector::Start::Fresh,
        |_| {},
    )
    .unwrap();
    assert!(nested.is_file());
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&data);
}

/// The model card (`models/README.md`) describes the files as they are: the shipped model is the
/// MobileNetV2 detector with 300 proposals, 100 detections, no mirror pass and accept score 0.7,
/// under the 30 MB; the ResNet kept for comparison keeps the 100 and 20 it was measured
/// with.
#[test]
fn the_shipped_and_comparison_models_are_what_the_card_says() {
    let config_of = |bytes: &[u8], source: &str| {
        let header = ajar_detector::read_weights_header(bytes, source).unwrap();
        DetectorConfig::parse_stored(
            &header.metadata["ajar_config"],
            &format!("{source}: ajar_config.json"),
        )
        .unwrap()
    };
    let shipped = config_of(ajar_detector::SHIPPED_WEIGHTS, "shipped");
    assert_eq!(shipped.backbone, ajar_detector::Backbone::MobilenetV2);
    assert_eq!(shipped.input_long_side, 384);
    assert_eq!((shipped.test_proposals, shipped.max_detections), (300, 100));
    assert!(!shipped.flip_test && !shipped.hinge_from_handle);
    assert_eq!(shipped.accept_score, 0.7);
    assert!(ajar_detector::SHIPPED_WEIGHTS.len() <= 30_000_000);

    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/ajar-detector-resnet.safetensors");
    let resnet = config_of(&std::fs::read(&path).unwrap(), "resnet");
    assert_eq!(resnet.backbone, ajar_detector::Backbone::Resnet);
    assert_eq!((resnet.test_proposals, resnet.max_detections), (100, 20));
    assert!(resnet.flip_test);
    // A detector loads from it, as `--model` would.
    ajar_detector::from_file(&path).unwrap();
}

#[test]
fn an_average_of_models_is_their_tensor_mean_and_mismatched_members_are_refused() {
    let dir = temp_dir("soup");
    let (a_path, a, device) = saved_tiny(&dir);
    device.seed(6);
    let b = Detector::new(tiny(), &device);
    let b_path = dir.join("tiny-b.safetensors");
    ajar_detector::save_weights(&b, &b_path, &BTreeMap::new()).unwrap();
    let soup = dir.join("soup.safetensors");
    let config = ajar_detector::average_weights(&[a_path.clone(), b_path.clone()], &soup).unwrap();
    assert_eq!(config, a.config);
    let read = |p: &Path| std::fs::read(p).unwrap();
    let (a_bytes, b_bytes, soup_bytes) = (read(&a_path), read(&b_path), read(&soup));
    let tensors = |bytes: &[u8]| -> BTreeMap<String, Vec<f32>> {
        let st = safetensors::SafeTensors::deserialize(bytes).unwrap();
        st.tensors()
            .into_iter()
            .map(|(name, t)| {
                let values = t
                    .data()
                    .chunks_exact(4)
                    .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                    .collect();
                (name, values)
            })
            .collect()
    };
    let (ta, tb, ts) = (tensors(&a_bytes), tensors(&b_bytes), tensors(&soup_bytes));
    assert_eq!(ts.len(), ta.len());
    let mut differing = 0;
    for (name, mean) in &ts {
        for ((m, x), y) in mean.iter().zip(&ta[name]).zip(&tb[name]) {
            assert!(
                (m - 0.5 * (x + y)).abs() <= 1e-6 * (1.0 + x.abs() + y.abs()),
                "{name}"
            );
            differing += usize::from(x != y);
        }
    }
    assert!(
        differing > 1000,
        "the two seeds gave nearly the same weights"
    );
    // The soup loads as a model, records its members, and is no checkpoint to resume.
    let header = ajar_detector::read_weights_header(&soup_bytes, "soup").unwrap();
    let record = &header.metadata["ajar_soup"];
    assert!(record.contains("tiny.safetensors") && record.contains("tiny-b.safetensors"));
    assert!(!header.metadata.contains_key("ajar_train_log"));
    ajar_detector::load_weights(&soup, &device).unwrap();
    // A model averaged with itself detects exactly as it does.
    let same = dir.join("same.safetensors");
    ajar_detector::average_weights(&[a_path.clone(), a_path.clone()], &same).unwrap();
    assert_same_detections(
        &a,
        &ajar_detector::load_weights(&same, &device).unwrap(),
        &device,
    );
    // One model, or members of other configs, are refused naming the fault.
    let e = ajar_detector::average_weights(std::slice::from_ref(&a_path), &same)
        .unwrap_err()
        .to_string();
    assert!(e.contains("1 models given"), "{e}");
    let switched = dir.join("switched.safetensors");
    let mirror = ajar_detector::Switches {
        mirror_test: Some(!a.config.flip_test),
        ..Default::default()
    };
    ajar_detector::set_switches(&b_path, &switched, mirror).unwrap();
    let e = ajar_detector::average_weights(&[a_path.clone(), switched.clone()], &same)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("switched.safetensors") && e.contains("flip_test"),
        "{e}"
    );
    let missing = dir.join("missing.safetensors");
    let e = ajar_detector::average_weights(&[a_path, missing], &same)
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.safetensors"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
