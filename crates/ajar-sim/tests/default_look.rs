//! The study's views (`ajar eval`, `ajar demo`, `ajar scene render`) must not change when the
//! dataset's randomisation grows: scenes and views rendered with the defaults are pinned here by
//! checksums computed before domain randomisation was added. (The sensor depth's were renewed
//! once, on purpose, when the depth sensor gained flying pixels and correlated noise.)

use ajar_sim::{generate, sample_view, GenerateParams};

/// FNV-1a, 64 bit.
fn fnv(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Checksums of a default scene and its `sample_view`: scene JSON, clean render, sensor colour,
/// sensor depth, labels JSON.
fn checksums(seed: u64) -> [u64; 5] {
    let scene = generate(seed, &GenerateParams::default());
    let (view, _) = sample_view(&scene, seed).expect("a view");
    let depth: Vec<u8> = view.depth_mm.iter().flat_map(|d| d.to_le_bytes()).collect();
    let labels = serde_json::to_string(&view.labels).expect("labels serialise");
    [
        fnv(scene.to_json().as_bytes()),
        fnv(&view.rendered.rgb),
        fnv(&view.rgb),
        fnv(&depth),
        fnv(labels.as_bytes()),
    ]
}

#[test]
fn default_scenes_and_views_are_unchanged() {
    assert_eq!(
        checksums(27),
        [
            0x3febf10232c9375d,
            0x5b488edd42de348b,
            0xa2ac5014d57c62b0,
            0x0276_a8ec_99ae_b86c,
            0xf865a8dc581960c9,
        ]
    );
    assert_eq!(
        checksums(1_000_003),
        [
            0x93b764de918114a2,
            0x7c0edc85af2d6267,
            0x412b7881710789cd,
            0x78ef_dd22_90d1_84b9,
            0x39fb993e0605c7a1,
        ]
    );
}

/// `cargo test -p ajar-sim --test default_look -- --ignored --nocapture`: the time of a
/// 20-view dataset.
#[test]
#[ignore]
fn time_a_twenty_view_dataset() {
    let dir = std::env::temp_dir().join(format!("ajar-dataset-speed-{}", std::process::id()));
    let start = std::time::Instant::now();
    let dataset = ajar_sim::write_dataset(20, 500, &dir, &|| {}).expect("a dataset");
    println!(
        "20 views in {:.2} s ({} annotations)",
        start.elapsed().as_secs_f64(),
        dataset.annotations.len()
    );
    let _ = std::fs::remove_dir_all(dir);
    // The views alone, one after another: without and with domain randomisation.
    use ajar_sim::{dataset_view, dataset_view_with, DatasetLook};
    let start = std::time::Instant::now();
    for seed in 500..520 {
        dataset_view_with(seed, &DatasetLook::PLAIN).expect("a plain view");
    }
    let plain = start.elapsed().as_secs_f64();
    let start = std::time::Instant::now();
    for seed in 500..520 {
        dataset_view(seed).expect("a view");
    }
    let randomised = start.elapsed().as_secs_f64();
    println!("20 views: plain {plain:.2} s, randomised {randomised:.2} s");
}
