//! The MobileNetV2 trunk against the published network's own outputs
//! (`../shared/pretrained/mobilenetv2/testvec_mnv2_cat.safetensors`): C2-C5, the head and the
//! logits of a 224x224 cat and of a 147x200 crop (odd sizes exercise TensorFlow's padding),
//! within 1e-3, and the cat's top-1 class 286. Skipped when `../shared` is absent.

use std::path::PathBuf;

use ajar_detector::load_mobilenet_v2;
use ajar_detector::MobileNetV2Classifier;
use burn::tensor::{Device, Tensor, TensorData};

fn pretrained_dir() -> Option<PathBuf> {
    let dir =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/pretrained/mobilenetv2");
    dir.join("testvec_mnv2_cat.safetensors")
        .is_file()
        .then_some(dir)
}

fn tensor(vectors: &safetensors::SafeTensors, name: &str) -> (Vec<f32>, Vec<usize>) {
    let view = vectors.tensor(name).unwrap();
    assert_eq!(view.dtype(), safetensors::Dtype::F32, "{name}");
    let values = view
        .data()
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    (values, view.shape().to_vec())
}

fn max_abs_diff(got: Vec<f32>, want: &[f32]) -> f32 {
    assert_eq!(got.len(), want.len());
    got.iter()
        .zip(want)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max)
}

fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().convert::<f32>().try_to_vec::<f32>().unwrap()
}

#[test]
fn trunk_head_and_logits_match_the_published_network() {
    let Some(dir) = pretrained_dir() else {
        eprintln!("skipped: ../shared/pretrained/mobilenetv2 absent");
        return;
    };
    let device = Device::flex();
    let mut net = MobileNetV2Classifier::new(&device);
    let applied = load_mobilenet_v2(
        &mut net,
        &dir.join("mobilenetv2_1.0_224_imagenet.safetensors"),
        "trunk.",
    )
    .unwrap();
    assert_eq!(applied, 106, "every tensor of the file applied");
    let bytes = std::fs::read(dir.join("testvec_mnv2_cat.safetensors")).unwrap();
    let vectors = safetensors::SafeTensors::deserialize(&bytes).unwrap();
    for suffix in ["", "_odd"] {
        let (input, shape) = tensor(&vectors, &format!("input{suffix}"));
        let image = Tensor::<4>::from_data(
            TensorData::new(input, [shape[0], shape[1], shape[2], shape[3]]),
            &device,
        );
        let (taps, head, logits) = net.forward(image);
        for (name, got) in ["C2", "C3", "C4", "C5"].iter().zip(taps) {
            let (want, want_shape) = tensor(&vectors, &format!("{name}{suffix}"));
            assert_eq!(got.dims().to_vec(), want_shape, "{name}{suffix}");
            let d = max_abs_diff(values(got), &want);
            assert!(d < 1e-3, "{name}{suffix}: max |difference| {d}");
        }
        let (want, _) = tensor(&vectors, &format!("head{suffix}"));
        let d = max_abs_diff(values(head), &want);
        assert!(d < 1e-3, "head{suffix}: max |difference| {d}");
        let (want, _) = tensor(&vectors, &format!("logits{suffix}"));
        let got = values(logits);
        let top = got
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, _)| i);
        let d = max_abs_diff(got, &want);
        assert!(d < 1e-3, "logits{suffix}: max |difference| {d}");
        if suffix.is_empty() {
            assert_eq!(top, Some(286), "the cat is class 286 (Egyptian cat)");
        }
    }
}

#[test]
fn a_file_that_is_not_mobilenet_is_refused_by_name() {
    let device = Device::flex();
    let mut net = MobileNetV2Classifier::new(&device);
    // The ResNet detector kept for comparison: a safetensors file with other tensors.
    let resnet = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../models/ajar-detector-resnet.safetensors");
    let err = load_mobilenet_v2(&mut net, &resnet, "trunk.").unwrap_err();
    assert!(
        err.to_string().contains("not the published MobileNetV2"),
        "{err}"
    );
    let err = load_mobilenet_v2(
        &mut net,
        &resnet.with_file_name("missing.safetensors"),
        "trunk.",
    )
    .unwrap_err();
    assert!(err.to_string().contains("missing.safetensors"), "{err}");
}
