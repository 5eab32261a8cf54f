//! End-to-end checks of rendered views against their own labels and intrinsics, and of
//! determinism.

use ajar_core::decode_rle;
use ajar_core::median;
use ajar_sim::{generate, sample_view, GenerateParams};

#[test]
fn the_same_seed_gives_the_same_scene_and_pixels() {
    for seed in [3u64, 8] {
        let scene = generate(seed, &GenerateParams::default());
        let again = generate(seed, &GenerateParams::default());
        assert_eq!(scene.to_json(), again.to_json());
        let (a, _) = sample_view(&scene, seed).unwrap();
        let (b, _) = sample_view(&again, seed).unwrap();
        assert!(
            a.rgb == b.rgb && a.depth_mm == b.depth_mm,
            "seed {seed}: pixels differ"
        );
        assert_eq!(
            serde_json::to_string(&a.labels).unwrap(),
            serde_json::to_string(&b.labels).unwrap()
        );
    }
}

#[test]
fn labels_agree_with_depth_intrinsics_and_masks() {
    let mut handles_checked = 0;
    for seed in 0..12u64 {
        let scene = generate(seed, &GenerateParams::default());
        let (view, _) = sample_view(&scene, seed).unwrap();
        let (w, h) = (view.rendered.width, view.rendered.height);
        assert!(view.labels.target.is_some());
        assert!(
            !view.labels.objects.is_empty(),
            "seed {seed}: nothing labelled"
        );
        for object in &view.labels.objects {
            // Projection of the 3-D handle lands on the 2-D keypoint.
            let [x, y, z] = object.handle_camera;
            let k = &view.intrinsics;
            let (u, v) = (k.fx * x / z + k.cx, k.fy * y / z + k.cy);
            assert!((u - object.handle_px[0]).hypot(v - object.handle_px[1]) < 1.0);
            let mask = decode_rle(&object.mask_rle, &object.id).unwrap();
            assert_eq!(mask.len(), w * h);
            assert!(mask.iter().filter(|&&m| m).count() >= 50);
            assert!(object.visible_fraction > 0.0 && object.visible_fraction <= 1.0);
            // Where the handle is seen, the rendered depth at the keypoint is the handle's
            // surface: within 1 cm of the grip axis (diameters are at most 16 mm).
            if object.handle_visible {
                let (pu, pv) = (
                    object.handle_px[0].round() as usize,
                    object.handle_px[1].round() as usize,
                );
                let depth = view.rendered.depth_m[pv * w + pu] as f64;
                assert!(
                    (depth - z).abs() < 0.01,
                    "seed {seed} {}: depth {depth} vs {z}",
                    object.id
                );
                assert!(mask[pv * w + pu], "the handle belongs to its front's mask");
                handles_checked += 1;
            }
            // A closed front seen from the room faces the camera.
            assert!(
                object.normal_camera[2] < 0.0,
                "{}: normal {:?}",
                object.id,
                object.normal_camera
            );
            match object.kind {
                ajar_core::ArticulationKind::Drawer => {
                    assert!(object.axis_camera.is_none() && object.radius.is_none())
                }
                _ => {
                    let r = object.radius.unwrap();
                    assert!(r > 0.1 && r < 0.7, "{}: radius {r}", object.id);
                }
            }
        }
        // Sensor depth stays near the clean depth where valid, with some holes.
        let errors: Vec<f64> = view
            .depth_mm
            .iter()
            .zip(&view.rendered.depth_m)
            .filter(|(d, _)| **d > 0)
            .map(|(d, t)| (*d as f64 / 1000.0 - *t as f64).abs())
            .collect();
        let median_error = median(&errors).unwrap_or(f64::NAN);
        assert!(median_error < 0.01, "median depth error {median_error}");
        let holes = view.depth_mm.iter().filter(|&&d| d == 0).count() as f64 / (w * h) as f64;
        assert!(
            holes > 0.001 && holes < 0.3,
            "seed {seed}: hole fraction {holes}"
        );
    }
    assert!(
        handles_checked >= 12,
        "only {handles_checked} visible handles"
    );
}
