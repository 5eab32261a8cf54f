//! MobileNetV2 1.0 (Sandler et al. 2018) as the detector's trunk, exactly as the ImageNet
//! weights in `pretrained/mobilenetv2` define it, so that the detector starts from features
//! learned on real photographs.
//!
//! ```text
//! x = pixel / 127.5 - 1
//! stem      3x3/2 conv, 32, ReLU6                                  stride 2
//! blocks.0  3x3 depthwise, ReLU6; 1x1 project to 16                 stride 2
//! blocks.1-2    inverted residual t=6, 24 ch   (first /2)  → C2     stride 4
//! blocks.3-5    t=6, 32 ch   (first /2)                    → C3     stride 8
//! blocks.6-12   t=6, 64 ch (first /2), then 96 ch          → C4     stride 16
//! blocks.13-16  t=6, 160 ch (first /2), then 320 ch        → C5     stride 32
//! head      1x1 conv, 1280, ReLU6;  classifier: global mean → linear 1001
//! inverted residual: 1x1 expand (ReLU6) → 3x3 depthwise at the block's stride (ReLU6)
//!                    → 1x1 project (linear); + input where stride 1 and channels in = out
//! ```
//!
//! Batch normalisation is folded into every convolution's bias in the published file, so
//! there is no normalisation layer here. Padding is TensorFlow's "SAME": a 3x3 stride-1 conv
//! pads 1 on every side; a 3x3 stride-2 conv pads `max((ceil(n/2) - 1) * 2 + 3 - n, 0)` per
//! axis, the smaller half before (for even sizes: nothing on top and left, one row and column
//! on the bottom and right). Symmetric padding would shift every feature by half a pixel.
//!
//! Not here: the pyramid and heads on top of the taps (`network`), loading the file
//! (`weights::load_backbone`).

use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig};
use burn::nn::{Linear, LinearConfig, PaddingConfig2d};
use burn::tensor::ops::PadMode;
use burn::tensor::{Device, Tensor};

/// `(expansion, output channels, stride)` of blocks 0-16.
const BLOCKS: [(usize, usize, usize); 17] = [
    (1, 16, 1),
    (6, 24, 2),
    (6, 24, 1),
    (6, 32, 2),
    (6, 32, 1),
    (6, 32, 1),
    (6, 64, 2),
    (6, 64, 1),
    (6, 64, 1),
    (6, 64, 1),
    (6, 96, 1),
    (6, 96, 1),
    (6, 96, 1),
    (6, 160, 2),
    (6, 160, 1),
    (6, 160, 1),
    (6, 320, 1),
];

/// Channels of the stem.
const STEM: usize = 32;

/// The blocks whose outputs are C2, C3, C4 and C5.
const TAPS: [usize; 4] = [2, 5, 12, 16];

/// Channels of C2, C3, C4 and C5.
pub(crate) const TAP_CHANNELS: [usize; 4] = [24, 32, 96, 320];

/// Channels of the head convolution (the classifier's input).
pub(crate) const HEAD_CHANNELS: usize = 1280;

/// ImageNet classes of the classifier (index 0 = background).
pub(crate) const CLASSIFIER_CLASSES: usize = 1001;

fn relu6(x: Tensor<4>) -> Tensor<4> {
    x.clamp(0.0, 6.0)
}

/// A 3x3 convolution (dense or depthwise) with TensorFlow "SAME" padding at its stride.
#[derive(Module, Debug)]
pub(crate) struct SameConv3x3 {
    conv: Conv2d,
    stride: usize,
}

/// `(before, after)` padding of one axis of size `n` for a 3x3 kernel at `stride`.
fn same_padding(n: usize, stride: usize) -> (usize, usize) {
    let out = n.div_ceil(stride);
    let total = ((out.max(1) - 1) * stride + 3).saturating_sub(n);
    (total / 2, total - total / 2)
}

impl SameConv3x3 {
    fn new(input: usize, output: usize, stride: usize, groups: usize, device: &Device) -> Self {
        Self {
            conv: Conv2dConfig::new([input, output], [3, 3])
                .with_stride([stride, stride])
                .with_groups(groups)
                .with_padding(PaddingConfig2d::Valid)
                .init(device),
            stride,
        }
    }

    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let [_, _, h, w] = x.dims();
        let (top, bottom) = same_padding(h, self.stride);
        let (left, right) = same_padding(w, self.stride);
        self.conv
            .forward(x.pad((left, right, top, bottom), PadMode::Constant(0.0)))
    }
}

fn pointwise(input: usize, output: usize, device: &Device) -> Conv2d {
    Conv2dConfig::new([input, output], [1, 1]).init(device)
}

/// One inverted residual block (block 0 has no expansion).
#[derive(Module, Debug)]
pub(crate) struct InvertedResidual {
    expand: Option<Conv2d>,
    dw: SameConv3x3,
    project: Conv2d,
    residual: bool,
}

impl InvertedResidual {
    fn new(input: usize, (t, output, stride): (usize, usize, usize), device: &Device) -> Self {
        let hidden = input * t;
        Self {
            expand: (t != 1).then(|| pointwise(input, hidden, device)),
            dw: SameConv3x3::new(hidden, hidden, stride, hidden, device),
            project: pointwise(hidden, output, device),
            residual: stride == 1 && input == output,
        }
    }

    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let mut y = x.clone();
        if let Some(expand) = &self.expand {
            y = relu6(expand.forward(y));
        }
        let y = self.project.forward(relu6(self.dw.forward(y)));
        if self.residual {
            y + x
        } else {
            y
        }
    }
}

/// The trunk: stem and blocks 0-16, with the C2-C5 taps. Tensor names match the published
/// file (`stem.weight`, `blocks.1.expand.weight`, ...).
#[derive(Module, Debug)]
pub struct MobileNetV2 {
    stem: SameConv3x3,
    blocks: Vec<InvertedResidual>,
}

impl MobileNetV2 {
    /// A freshly initialised trunk.
    pub fn new(device: &Device) -> Self {
        let mut input = STEM;
        let blocks = BLOCKS
            .iter()
            .map(|&spec| {
                let block = InvertedResidual::new(input, spec, device);
                input = spec.1;
                block
            })
            .collect();
        Self {
            stem: SameConv3x3::new(3, STEM, 2, 1, device),
            blocks,
        }
    }

    /// `[C2, C3, C4, C5]` (strides 4, 8, 16, 32) of a `[batch, 3, h, w]` image normalised as
    /// `pixel / 127.5 - 1`.
    pub fn forward(&self, image: Tensor<4>) -> [Tensor<4>; 4] {
        let mut x = relu6(self.stem.forward(image));
        let mut taps = Vec::with_capacity(4);
        for (i, block) in self.blocks.iter().enumerate() {
            x = block.forward(x);
            if TAPS.contains(&i) {
                taps.push(x.clone());
            }
        }
        let [c2, c3, c4, c5]: [Tensor<4>; 4] = match taps.try_into() {
            Ok(taps) => taps,
            Err(_) => unreachable!("TAPS names four blocks of BLOCKS"),
        };
        [c2, c3, c4, c5]
    }
}

/// The ImageNet classifier on top of the trunk: only to check the trunk against the published
/// network's own outputs (the detector drops it). Names `head.*`, `classifier.*`.
#[derive(Module, Debug)]
pub struct MobileNetV2Classifier {
    /// The trunk (its tensors are named without this prefix in the published file).
    pub trunk: MobileNetV2,
    head: Conv2d,
    classifier: Linear,
}

impl MobileNetV2Classifier {
    /// A freshly initialised classifier.
    pub fn new(device: &Device) -> Self {
        Self {
            trunk: MobileNetV2::new(device),
            head: pointwise(TAP_CHANNELS[3], HEAD_CHANNELS, device),
            classifier: LinearConfig::new(HEAD_CHANNELS, CLASSIFIER_CLASSES).init(device),
        }
    }

    /// The taps, the head's output `[batch, 1280, h/32, w/32]` and the logits `[batch, 1001]`.
    pub fn forward(&self, image: Tensor<4>) -> ([Tensor<4>; 4], Tensor<4>, Tensor<2>) {
        let taps = self.trunk.forward(image);
        let head = relu6(self.head.forward(taps[3].clone()));
        let [b, c, _, _] = head.dims();
        let pooled = head.clone().mean_dim(3).mean_dim(2).reshape([b, c]);
        let logits = self.classifier.forward(pooled);
        (taps, head, logits)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_padding_follows_tensorflow() {
        // Even sizes: nothing before, one after; odd sizes: one on each side; stride 1: one.
        assert_eq!(same_padding(224, 2), (0, 1));
        assert_eq!(same_padding(147, 2), (1, 1));
        assert_eq!(same_padding(200, 1), (1, 1));
        assert_eq!(same_padding(7, 1), (1, 1));
    }

    #[test]
    fn taps_have_the_published_strides_and_channels() {
        let device = Device::flex();
        let net = MobileNetV2::new(&device);
        let taps = net.forward(Tensor::zeros([1, 3, 64, 96], &device));
        let dims: Vec<[usize; 4]> = taps.iter().map(|t| t.dims()).collect();
        assert_eq!(
            dims,
            vec![
                [1, 24, 16, 24],
                [1, 32, 8, 12],
                [1, 96, 4, 6],
                [1, 320, 2, 3]
            ]
        );
    }
}
