//! The network: a trunk (MobileNetV2 with ImageNet weights, see [`crate::mobilenet`], or the
//! original small ResNet of basic blocks with group normalisation), a feature pyramid (from
//! C2 or C3 up to C5, P6 pooled from P5), the RPN head shared across levels, and the RoI heads:
//! box/class, mask, handle keypoint heatmap and handle orientation.
//!
//! ```text
//! image ─ trunk ─ C2/4 ─ C3/8 ─ C4/16 ─ C5/32
//!                  │       │       │       │
//!                 (P2) ◄── P3 ◄─── P4 ◄─── P5 ─ P6 (avg pool)      top-down, nearest x2
//!   RPN: 3x3 conv on every level → objectness (A) + box deltas (4A) per cell
//!   RoIAlign 7x7  → FC → FC ─┬─ class (1 + 3), box deltas (3 x 4)
//!                            └─ orientation (3 x 4: none, knob, vertical, horizontal)
//!   RoIAlign 14x14 → convs → deconv x2 → mask logits (3 x 28 x 28)
//!   RoIAlign 14x14 → convs → deconv x2 → handle heatmap (28 x 28, softmax over cells)
//! ```
//! Shapes only; the geometry (anchors, boxes, RoIAlign) lives in `targets` and `roi`.

use burn::module::Module;
use burn::nn::conv::{Conv2d, Conv2dConfig, ConvTranspose2d, ConvTranspose2dConfig};
use burn::nn::{GroupNorm, GroupNormConfig, Linear, LinearConfig, PaddingConfig2d};
use burn::tensor::activation::relu;
use burn::tensor::module::avg_pool2d;
use burn::tensor::ops::AvgPoolOptions;
use burn::tensor::{Device, Tensor};

use crate::config::{Backbone, DetectorConfig, CLASSES, MASK_POOL, ORIENTATIONS};
use crate::mobilenet::{MobileNetV2, TAP_CHANNELS};

fn conv(input: usize, output: usize, kernel: usize, stride: usize, device: &Device) -> Conv2d {
    let pad = kernel / 2;
    Conv2dConfig::new([input, output], [kernel, kernel])
        .with_stride([stride, stride])
        .with_padding(PaddingConfig2d::Explicit(pad, pad, pad, pad))
        .init(device)
}

fn norm(groups: usize, channels: usize, device: &Device) -> GroupNorm {
    GroupNormConfig::new(groups, channels).init(device)
}

/// conv-norm-relu.
#[derive(Module, Debug)]
pub(crate) struct ConvNorm {
    conv: Conv2d,
    norm: GroupNorm,
}

impl ConvNorm {
    fn new(c: &DetectorConfig, i: usize, o: usize, k: usize, s: usize, device: &Device) -> Self {
        Self {
            conv: conv(i, o, k, s, device),
            norm: norm(c.norm_groups, o, device),
        }
    }

    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        relu(self.norm.forward(self.conv.forward(x)))
    }
}

/// A ResNet basic block: two 3x3 convolutions and a shortcut (1x1 when the shape changes).
#[derive(Module, Debug)]
pub(crate) struct BasicBlock {
    conv1: Conv2d,
    norm1: GroupNorm,
    conv2: Conv2d,
    norm2: GroupNorm,
    shortcut: Option<Conv2d>,
    shortcut_norm: Option<GroupNorm>,
}

impl BasicBlock {
    fn new(c: &DetectorConfig, input: usize, output: usize, stride: usize, d: &Device) -> Self {
        let reshape = stride != 1 || input != output;
        Self {
            conv1: conv(input, output, 3, stride, d),
            norm1: norm(c.norm_groups, output, d),
            conv2: conv(output, output, 3, 1, d),
            norm2: norm(c.norm_groups, output, d),
            shortcut: reshape.then(|| conv(input, output, 1, stride, d)),
            shortcut_norm: reshape.then(|| norm(c.norm_groups, output, d)),
        }
    }

    fn forward(&self, x: Tensor<4>) -> Tensor<4> {
        let y = relu(self.norm1.forward(self.conv1.forward(x.clone())));
        let y = self.norm2.forward(self.conv2.forward(y));
        let skip = match (&self.shortcut, &self.shortcut_norm) {
            (Some(conv), Some(norm)) => norm.forward(conv.forward(x)),
            _ => x,
        };
        relu(y + skip)
    }
}

/// The FPN levels the heads read, from the lowest (P2 or P3) to P6.
pub struct Pyramid {
    /// `[batch, fpn_channels, h, w]` per level.
    pub levels: Vec<Tensor<4>>,
}

/// Objectness `[batch, A, h, w]` and box deltas `[batch, 4A, h, w]` per level.
pub struct RpnOutput {
    /// Per level.
    pub objectness: Vec<Tensor<4>>,
    /// Per level.
    pub deltas: Vec<Tensor<4>>,
}

/// The whole network's parameters.
#[derive(Module, Debug)]
pub struct Network {
    /// ResNet trunk only (named as in the first shipped model's file).
    stem: Option<ConvNorm>,
    /// ResNet trunk only: four stages (empty for MobileNetV2).
    stages: Vec<Vec<BasicBlock>>,
    /// MobileNetV2 trunk only.
    mobilenet: Option<MobileNetV2>,
    lateral: Vec<Conv2d>,
    smooth: Vec<Conv2d>,
    rpn_conv: Conv2d,
    rpn_objectness: Conv2d,
    rpn_deltas: Conv2d,
    box_fc1: Linear,
    box_fc2: Linear,
    box_class: Linear,
    box_deltas: Linear,
    orientation_fc: Linear,
    orientation: Linear,
    mask_convs: Vec<ConvNorm>,
    mask_up: ConvTranspose2d,
    mask_logits: Conv2d,
    keypoint_convs: Vec<ConvNorm>,
    keypoint_up: ConvTranspose2d,
    keypoint_logits: Conv2d,
}

fn upsample2(x: Tensor<4>) -> Tensor<4> {
    let [b, c, h, w] = x.dims();
    x.reshape([b, c, h, 1, w, 1])
        .expand([b, c, h, 2, w, 2])
        .reshape([b, c, 2 * h, 2 * w])
}

impl Network {
    /// A freshly initialised network of `config`'s shape.
    pub fn new(config: &DetectorConfig, device: &Device) -> Self {
        let c = config;
        let w = c.widths;
        let mut stages = Vec::new();
        let resnet = c.backbone == Backbone::Resnet;
        for stage in 0..if resnet { 4 } else { 0 } {
            let mut blocks = Vec::new();
            for block in 0..c.blocks[stage] {
                let (input, stride) = if block == 0 {
                    (w[stage], 2)
                } else {
                    (w[stage + 1], 1)
                };
                blocks.push(BasicBlock::new(c, input, w[stage + 1], stride, device));
            }
            stages.push(blocks);
        }
        let f = c.fpn_channels;
        let a = c.anchors_per_cell();
        let pooled = f * crate::config::BOX_POOL * crate::config::BOX_POOL;
        let m = c.mask_head_channels;
        let head_convs = |device: &Device| {
            (0..c.mask_head_convs)
                .map(|i| ConvNorm::new(c, if i == 0 { f } else { m }, m, 3, 1, device))
                .collect::<Vec<_>>()
        };
        let up = |device: &Device| {
            ConvTranspose2dConfig::new([m, m], [2, 2])
                .with_stride([2, 2])
                .init(device)
        };
        // Channels of C2..C5, and the taps the pyramid reads.
        let taps: [usize; 4] = match c.backbone {
            Backbone::Resnet => [w[1], w[2], w[3], w[4]],
            Backbone::MobilenetV2 => TAP_CHANNELS,
        };
        let first = c.fpn_lowest_level - 2;
        Self {
            stem: resnet.then(|| ConvNorm::new(c, 3, w[0], 3, 2, device)),
            stages,
            mobilenet: (!resnet).then(|| MobileNetV2::new(device)),
            lateral: taps[first..]
                .iter()
                .map(|&channels| conv(channels, f, 1, 1, device))
                .collect(),
            smooth: taps[first..]
                .iter()
                .map(|_| conv(f, f, 3, 1, device))
                .collect(),
            rpn_conv: conv(f, f, 3, 1, device),
            rpn_objectness: conv(f, a, 1, 1, device),
            rpn_deltas: conv(f, 4 * a, 1, 1, device),
            box_fc1: LinearConfig::new(pooled, c.box_head_width).init(device),
            box_fc2: LinearConfig::new(c.box_head_width, c.box_head_width).init(device),
            box_class: LinearConfig::new(c.box_head_width, CLASSES + 1).init(device),
            box_deltas: LinearConfig::new(c.box_head_width, 4 * CLASSES).init(device),
            orientation_fc: LinearConfig::new(c.box_head_width, c.box_head_width).init(device),
            orientation: LinearConfig::new(c.box_head_width, ORIENTATIONS * CLASSES).init(device),
            mask_convs: head_convs(device),
            mask_up: up(device),
            mask_logits: conv(m, CLASSES, 1, 1, device),
            keypoint_convs: head_convs(device),
            keypoint_up: up(device),
            keypoint_logits: conv(m, 1, 1, 1, device),
        }
    }

    /// The trunk's `[C2, C3, C4, C5]`.
    fn trunk(&self, image: Tensor<4>) -> Vec<Tensor<4>> {
        if let Some(mobilenet) = &self.mobilenet {
            return mobilenet.forward(image).into();
        }
        let mut x = image;
        if let Some(stem) = &self.stem {
            x = stem.forward(x);
        }
        let mut trunk = Vec::new();
        for stage in &self.stages {
            for block in stage {
                x = block.forward(x);
            }
            trunk.push(x.clone());
        }
        trunk
    }

    /// The MobileNetV2 trunk, for loading its published weights; `None` for the ResNet.
    pub fn mobilenet_mut(&mut self) -> Option<&mut MobileNetV2> {
        self.mobilenet.as_mut()
    }

    /// Trunk and pyramid of a `[batch, 3, h, w]` image tensor (h and w multiples of 32).
    pub fn pyramid(&self, image: Tensor<4>) -> Pyramid {
        let trunk = self.trunk(image);
        // The laterals of the last `lateral.len()` taps (C2..C5 or C3..C5), coarsest first
        // for the top-down pass.
        let taps = &trunk[trunk.len() - self.lateral.len()..];
        let mut top_down: Vec<Tensor<4>> = Vec::with_capacity(taps.len());
        for (tap, lateral) in taps.iter().zip(&self.lateral).rev() {
            let l = lateral.forward(tap.clone());
            let merged = match top_down.last() {
                Some(coarser) => l + upsample2(coarser.clone()),
                None => l,
            };
            top_down.push(merged);
        }
        top_down.reverse();
        let mut levels: Vec<Tensor<4>> = top_down
            .into_iter()
            .zip(&self.smooth)
            .map(|(p, smooth)| smooth.forward(p))
            .collect();
        let Some(p5) = levels.last().cloned() else {
            unreachable!("the pyramid has at least one lateral")
        };
        let p6 = avg_pool2d(
            p5,
            AvgPoolOptions {
                kernel_size: [2, 2],
                stride: [2, 2],
                padding: [(0, 0), (0, 0)],
                count_include_pad: true,
                ceil_mode: false,
            },
        );
        levels.push(p6);
        Pyramid { levels }
    }

    /// The RPN head on every level.
    pub fn rpn(&self, pyramid: &Pyramid) -> RpnOutput {
        let mut objectness = Vec::new();
        let mut deltas = Vec::new();
        for level in &pyramid.levels {
            let h = relu(self.rpn_conv.forward(level.clone()));
            objectness.push(self.rpn_objectness.forward(h.clone()));
            deltas.push(self.rpn_deltas.forward(h));
        }
        RpnOutput { objectness, deltas }
    }

    /// Box head on `[n, fpn_channels, 7, 7]` pooled features: class logits `[n, 4]`, deltas
    /// `[n, 12]` and orientation logits `[n, 12]`.
    pub fn box_head(&self, pooled: Tensor<4>) -> (Tensor<2>, Tensor<2>, Tensor<2>) {
        let [n, c, h, w] = pooled.dims();
        let x = pooled.reshape([n, c * h * w]);
        let x = relu(self.box_fc1.forward(x));
        let x = relu(self.box_fc2.forward(x));
        let orientation = self
            .orientation
            .forward(relu(self.orientation_fc.forward(x.clone())));
        (
            self.box_class.forward(x.clone()),
            self.box_deltas.forward(x),
            orientation,
        )
    }

    /// Mask logits `[n, 3, 28, 28]` from `[n, fpn_channels, 14, 14]` pooled features.
    pub fn mask_head(&self, pooled: Tensor<4>) -> Tensor<4> {
        let mut x = pooled;
        for layer in &self.mask_convs {
            x = layer.forward(x);
        }
        self.mask_logits.forward(relu(self.mask_up.forward(x)))
    }

    /// Handle heatmap logits `[n, 28 * 28]` from `[n, fpn_channels, 14, 14]` pooled features.
    pub fn keypoint_head(&self, pooled: Tensor<4>) -> Tensor<2> {
        let mut x = pooled;
        for layer in &self.keypoint_convs {
            x = layer.forward(x);
        }
        let x = self
            .keypoint_logits
            .forward(relu(self.keypoint_up.forward(x)));
        let n = x.dims()[0];
        x.reshape([n, 4 * MASK_POOL * MASK_POOL])
    }
}
