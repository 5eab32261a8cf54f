//! The network: a ResNet trunk of basic blocks with group normalisation, a feature pyramid
//! (P3-P5 from the last three stages, P6 pooled from P5), the RPN head shared across levels,
//! and the RoI heads: box/class, mask, handle keypoint heatmap and handle orientation.
//!
//! ```text
//! image ─ stem/2 ─ C2/4 ─ C3/8 ─ C4/16 ─ C5/32
//!                          │       │       │
//!                          P3 ◄─── P4 ◄─── P5 ─ P6 (avg pool)      top-down, nearest x2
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

use crate::config::{DetectorConfig, CLASSES, MASK_POOL, ORIENTATIONS};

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
pub struct ConvNorm {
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
pub struct BasicBlock {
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

/// The FPN levels the heads read: P3, P4, P5, P6 (strides 8, 16, 32, 64).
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
    stem: ConvNorm,
    stages: Vec<Vec<BasicBlock>>,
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
        for stage in 0..4 {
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
        Self {
            stem: ConvNorm::new(c, 3, w[0], 3, 2, device),
            stages,
            lateral: (2..5).map(|i| conv(w[i], f, 1, 1, device)).collect(),
            smooth: (0..3).map(|_| conv(f, f, 3, 1, device)).collect(),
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

    /// Trunk and pyramid of a `[batch, 3, h, w]` image tensor (h and w multiples of 32).
    pub fn pyramid(&self, image: Tensor<4>) -> Pyramid {
        let mut x = self.stem.forward(image);
        let mut trunk = Vec::new();
        for stage in &self.stages {
            for block in stage {
                x = block.forward(x);
            }
            trunk.push(x.clone());
        }
        // trunk = [C2, C3, C4, C5]; laterals of C3..C5.
        let lateral: Vec<Tensor<4>> = (0..3)
            .map(|i| self.lateral[i].forward(trunk[i + 1].clone()))
            .collect();
        let p5 = lateral[2].clone();
        let p4 = lateral[1].clone() + upsample2(p5.clone());
        let p3 = lateral[0].clone() + upsample2(p4.clone());
        let p3 = self.smooth[0].forward(p3);
        let p4 = self.smooth[1].forward(p4);
        let p5 = self.smooth[2].forward(p5);
        let p6 = avg_pool2d(
            p5.clone(),
            AvgPoolOptions {
                kernel_size: [2, 2],
                stride: [2, 2],
                padding: [(0, 0), (0, 0)],
                count_include_pad: true,
                ceil_mode: false,
            },
        );
        Pyramid {
            levels: vec![p3, p4, p5, p6],
        }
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
