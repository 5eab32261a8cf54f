//! The detector's shape: the trunk (MobileNetV2 with ImageNet weights, or the original small
//! ResNet), input scale, FPN levels, anchors and the sizes of the RoI heads. A config travels
//! inside every weights file, so a model always loads with the shape it was trained with.
//!
//! A config that names no `backbone` is the original ResNet design on P3-P6 (every weights
//! file written before MobileNetV2 came), so those files still load; `DetectorConfig::default()`
//! is the MobileNetV2 design on P2-P6.

use serde::{Deserialize, Serialize};

use ajar_core::{Error, Result};

/// The widest layer a config may ask for (channels or features); the shipped models use at
/// most 1,280.
pub const MAX_WIDTH: usize = 4096;
/// The most blocks in a stage, or convolutions in the mask head.
pub const MAX_DEPTH: usize = 64;
/// The most proposals, RoIs or detections per image.
pub const MAX_ROIS: usize = 10_000;
/// The most anchor ratios per location.
pub const MAX_ANCHOR_RATIOS: usize = 16;

/// The trunk under the feature pyramid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Backbone {
    /// A small ResNet of basic blocks with group normalisation (`widths`, `blocks`), trained
    /// from scratch: the design of the first shipped model, kept for comparison.
    Resnet,
    /// MobileNetV2 1.0 ([`crate::mobilenet`]), initialised from ImageNet weights.
    MobilenetV2,
}

impl Backbone {
    /// Per-channel mean and spread of [0, 1] pixel values that normalise the input: the
    /// published MobileNetV2 wants `pixel / 127.5 - 1`.
    pub fn input_normalisation(self) -> crate::input::Normalisation {
        let (mean, spread) = match self {
            Self::Resnet => (0.45, 0.25),
            Self::MobilenetV2 => (0.5, 0.5),
        };
        crate::input::Normalisation { mean, spread }
    }
}

/// Everything that fixes the network's shape and its pre- and post-processing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DetectorConfig {
    /// The trunk.
    pub backbone: Backbone,
    /// The image is scaled so that its longer side is this many pixels (the network input is
    /// then padded to a multiple of 32). 320 = half of a 640x480 frame.
    pub input_long_side: usize,
    /// ResNet only: channels of the stem (stride 2) and of the four stages (strides 4, 8, 16,
    /// 32).
    pub widths: [usize; 5],
    /// ResNet only: basic blocks in each of the four stages.
    pub blocks: [usize; 4],
    /// The finest pyramid level: 2 (P2 from C2, stride 4, for small fronts) or 3 (P3, stride
    /// 8). The pyramid runs from it to P5, and P6 is pooled from P5.
    pub fpn_lowest_level: usize,
    /// Channels of every FPN level.
    pub fpn_channels: usize,
    /// Groups of every group normalisation.
    pub norm_groups: usize,
    /// Anchor side (input pixels) at each level from the lowest to P6; each level has one size.
    pub anchor_sizes: Vec<f32>,
    /// Anchor aspect ratios (height / width), the same at every level.
    pub anchor_ratios: Vec<f32>,
    /// Width of the two fully connected layers of the box head (shared with the orientation
    /// head).
    pub box_head_width: usize,
    /// Channels of the convolutions in the mask and keypoint heads.
    pub mask_head_channels: usize,
    /// Convolutions in each of the mask and keypoint heads before the upsampling.
    pub mask_head_convs: usize,
    /// Proposals kept after NMS at inference.
    pub test_proposals: usize,
    /// Proposals kept after NMS while training.
    pub train_proposals: usize,
    /// RoIs sampled per image for the box head while training.
    pub rois_per_image: usize,
    /// Foreground RoIs per image that train the mask, keypoint and orientation heads.
    pub mask_rois_per_image: usize,
    /// A detection is kept above this class score (the authors use 0.2).
    pub score_threshold: f32,
    /// The robot acts only on detections at least this sure (metrics see everything above
    /// `score_threshold`): a false front near the image centre would otherwise become the target.
    pub accept_score: f32,
    /// Class-wise NMS of final detections.
    pub detection_nms: f32,
    /// At most this many detections per image.
    pub max_detections: usize,
    /// Mirror test-time augmentation ([`crate::mirror_tta`]): detect the mirrored image too and
    /// average each detection with its mirror twin (keypoint, box, scores): about twice the
    /// time, steadier keypoints. The key keeps its first name, `flip_test`, in config files and
    /// weights.
    pub flip_test: bool,
    /// Re-type each door by where its handle keypoint sits across its box, by the rule that
    /// types box-only real labels ([`crate::kind_from_handle`]): in the right 30% the hinge is
    /// on the left, in the left 30% on the right (a door turns about the edge away from its
    /// handle); a handle in the middle keeps the classifier's side. Off in models
    /// trained before it came; `ajar model set --hinge-from-handle on` turns it on.
    pub hinge_from_handle: bool,
    /// NMS across classes after the class-wise one: a front has one articulation type, so of
    /// two boxes of different types overlapping this much only the better stays.
    pub agnostic_nms: f32,
}

impl Default for DetectorConfig {
    fn default() -> Self {
        Self {
            backbone: Backbone::MobilenetV2,
            input_long_side: 384,
            widths: [16, 32, 64, 96, 128],
            blocks: [1, 1, 1, 1],
            fpn_lowest_level: 2,
            fpn_channels: 64,
            norm_groups: 8,
            anchor_sizes: vec![16.0, 32.0, 64.0, 128.0, 256.0],
            anchor_ratios: vec![0.33, 0.6, 1.0, 1.7, 3.0],
            box_head_width: 256,
            mask_head_channels: 48,
            mask_head_convs: 2,
            // Detectron2 keeps 1,000; 100 cost the MobileNetV2 candidates 2 points of held-out
            // mask AP50 and 6 of paper31 (fronts the RPN ranks low in clutter).
            test_proposals: 300,
            train_proposals: 300,
            rois_per_image: 64,
            mask_rois_per_image: 8,
            score_threshold: 0.2,
            accept_score: 0.7,
            detection_nms: 0.5,
            // A whole kitchen wall holds 30 fronts and more.
            max_detections: 100,
            agnostic_nms: 0.7,
            flip_test: true,
            hinge_from_handle: false,
        }
    }
}

/// RoIAlign output of the box and orientation heads.
pub(crate) const BOX_POOL: usize = 7;
/// RoIAlign output of the mask and keypoint heads; they predict at twice this.
pub(crate) const MASK_POOL: usize = 14;
/// Side of the predicted masks and keypoint heatmaps.
pub(crate) const MASK_SIDE: usize = 2 * MASK_POOL;
/// Foreground classes: drawer, left-hinged, right-hinged (see `ajar_core::FRONT_CATEGORIES`);
/// the box head has one more, background, at index 0.
pub(crate) const CLASSES: usize = 3;
/// Handle orientations the orientation head tells apart: none, knob, vertical, horizontal (the
/// authors' order).
pub(crate) const ORIENTATIONS: usize = 4;

impl DetectorConfig {
    /// Reads a config from TOML or JSON text (by the file's extension); `source` names it in
    /// errors. Missing fields take their defaults.
    pub fn parse(text: &str, source: &str) -> Result<Self> {
        Self::parse_over(text, source, &Self::default())
    }

    /// Like [`DetectorConfig::parse`], with the missing fields taken from `base`.
    pub fn parse_over(text: &str, source: &str, base: &Self) -> Result<Self> {
        let bad = |e: String| Error::invalid(source, e);
        let given: serde_json::Value = if source.ends_with(".json") {
            serde_json::from_str(text).map_err(|e| bad(e.to_string()))?
        } else {
            toml::from_str(text).map_err(|e| bad(e.to_string()))?
        };
        let serde_json::Value::Object(given) = given else {
            return Err(bad("is not a table of settings".into()));
        };
        let mut merged = serde_json::to_value(base).map_err(|e| bad(e.to_string()))?;
        if let Some(map) = merged.as_object_mut() {
            map.extend(given);
        }
        let config: Self = serde_json::from_value(merged).map_err(|e| bad(e.to_string()))?;
        config.validate(source)?;
        Ok(config)
    }

    /// Reads the config stored in a weights file: one without a `backbone` was written before
    /// MobileNetV2 came and is completed from the original ResNet design.
    pub fn parse_stored(text: &str, source: &str) -> Result<Self> {
        let names_backbone = serde_json::from_str::<serde_json::Value>(text)
            .ok()
            .is_some_and(|v| v.get("backbone").is_some());
        let base = if names_backbone {
            Self::default()
        } else {
            Self::resnet()
        };
        Self::parse_over(text, source, &base)
    }

    /// Checks that the numbers make a network of a size this machine can hold; `source` names
    /// the config in errors.
    pub fn validate(&self, source: &str) -> Result<()> {
        let fault = |what: String| Err(Error::invalid(source, what));
        if !(64..=2048).contains(&self.input_long_side) {
            return fault(format!(
                "input_long_side {} is outside 64..=2048",
                self.input_long_side
            ));
        }
        if self.widths.contains(&0) || self.fpn_channels == 0 || self.box_head_width == 0 {
            return fault("widths, fpn_channels and box_head_width must be positive".into());
        }
        if self.mask_head_channels == 0 || self.mask_head_convs == 0 {
            return fault("mask_head_channels and mask_head_convs must be positive".into());
        }
        if self.blocks.contains(&0) {
            return fault("every stage needs at least one block".into());
        }
        // Upper bounds, checked before anything is built: a config asking for widths of 10^8
        // would otherwise allocate hundreds of GB before a tensor shape is compared.
        for (name, value, max) in [
            (
                "widths",
                self.widths.iter().copied().max().unwrap_or(0),
                MAX_WIDTH,
            ),
            ("fpn_channels", self.fpn_channels, MAX_WIDTH),
            ("box_head_width", self.box_head_width, MAX_WIDTH),
            ("mask_head_channels", self.mask_head_channels, MAX_WIDTH),
            ("mask_head_convs", self.mask_head_convs, MAX_DEPTH),
            (
                "blocks",
                self.blocks.iter().copied().max().unwrap_or(0),
                MAX_DEPTH,
            ),
            ("test_proposals", self.test_proposals, MAX_ROIS),
            ("train_proposals", self.train_proposals, MAX_ROIS),
            ("rois_per_image", self.rois_per_image, MAX_ROIS),
            ("mask_rois_per_image", self.mask_rois_per_image, MAX_ROIS),
            ("max_detections", self.max_detections, MAX_ROIS),
            ("anchor_ratios", self.anchor_ratios.len(), MAX_ANCHOR_RATIOS),
        ] {
            if value > max {
                return fault(format!("{name}: {value} is more than the {max} allowed"));
            }
        }
        if !(2..=3).contains(&self.fpn_lowest_level) {
            return fault(format!(
                "fpn_lowest_level {} is neither 2 nor 3",
                self.fpn_lowest_level
            ));
        }
        if self.anchor_sizes.len() != self.levels() {
            return fault(format!(
                "anchor_sizes has {} sizes; levels P{} to P6 need {}",
                self.anchor_sizes.len(),
                self.fpn_lowest_level,
                self.levels()
            ));
        }
        let groups = self.norm_groups;
        let divides = |c: usize| groups > 0 && c.is_multiple_of(groups);
        if !self.widths.iter().all(|&w| divides(w))
            || !divides(self.fpn_channels)
            || !divides(self.mask_head_channels)
        {
            return fault(format!(
                "norm_groups {groups} must divide every width, fpn_channels and mask_head_channels"
            ));
        }
        if self.anchor_ratios.is_empty()
            || self
                .anchor_ratios
                .iter()
                .chain(self.anchor_sizes.iter())
                .any(|&v| !(v.is_finite() && v > 0.0))
        {
            return fault("anchor sizes and ratios must be positive and finite".into());
        }
        if self.test_proposals == 0
            || self.train_proposals == 0
            || self.rois_per_image == 0
            || self.mask_rois_per_image == 0
            || self.max_detections == 0
        {
            return fault("proposal, RoI and detection counts must be positive".into());
        }
        if !(0.0..1.0).contains(&self.score_threshold)
            || !(0.0..=1.0).contains(&self.detection_nms)
            || !(0.0..=1.0).contains(&self.agnostic_nms)
            || !(0.0..=1.0).contains(&self.accept_score)
        {
            return fault(
                "score_threshold must be in [0, 1); accept_score, detection_nms and agnostic_nms in [0, 1]"
                    .into(),
            );
        }
        Ok(())
    }

    /// Anchors per location.
    pub fn anchors_per_cell(&self) -> usize {
        self.anchor_ratios.len()
    }

    /// Pyramid levels, from the lowest to P6.
    pub fn levels(&self) -> usize {
        7 - self.fpn_lowest_level
    }

    /// Input pixels per cell of each pyramid level, from the lowest to P6.
    pub fn strides(&self) -> Vec<f32> {
        (self.fpn_lowest_level..=6)
            .map(|k| (1u32 << k) as f32)
            .collect()
    }

    /// The original ResNet design (P3-P6, 320 px): what a config naming no backbone means.
    pub fn resnet() -> Self {
        Self {
            backbone: Backbone::Resnet,
            input_long_side: 320,
            fpn_lowest_level: 3,
            anchor_sizes: vec![32.0, 64.0, 128.0, 256.0],
            // As the shipped ResNet was trained and measured (300 proposals: held-out randomised
            // sim 0.683 against 0.682, target_ok 79.9% against 80.6%).
            test_proposals: 100,
            max_detections: 20,
            ..Self::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_round_trips_through_toml() {
        let config = DetectorConfig::default();
        config.validate("default").unwrap();
        let text = toml::to_string(&config).unwrap();
        assert_eq!(DetectorConfig::parse(&text, "c.toml").unwrap(), config);
    }

    #[test]
    fn a_config_without_a_backbone_is_the_original_resnet() {
        let text = serde_json::to_string(&DetectorConfig::resnet()).unwrap();
        let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
        let map = value.as_object_mut().unwrap();
        map.remove("backbone");
        map.remove("fpn_lowest_level");
        let config = DetectorConfig::parse_stored(&value.to_string(), "old.json").unwrap();
        assert_eq!(config, DetectorConfig::resnet());
        assert_eq!(config.strides(), vec![8.0, 16.0, 32.0, 64.0]);
        assert_eq!(
            DetectorConfig::default().strides(),
            vec![4.0, 8.0, 16.0, 32.0, 64.0]
        );
        let partial = DetectorConfig::parse("norm_groups = 4", "c.toml").unwrap();
        assert_eq!(partial.backbone, Backbone::MobilenetV2);
        let err = DetectorConfig::parse("anchor_sizes = [32.0]", "c.toml").unwrap_err();
        assert!(err.to_string().contains("need 5"), "{err}");
    }

    #[test]
    fn bad_configs_name_the_fault() {
        let err = DetectorConfig::parse("norm_groups = 7", "c.toml").unwrap_err();
        assert!(err.to_string().contains("norm_groups 7"), "{err}");
        let err = DetectorConfig::parse("widht = 3", "c.toml").unwrap_err();
        assert!(err.to_string().contains("c.toml"), "{err}");
        let err = DetectorConfig::parse(r#"{"input_long_side": 10}"#, "c.json").unwrap_err();
        assert!(err.to_string().contains("input_long_side 10"), "{err}");
    }
}
