//! Types for fronts labelled only as "a front": read from where the handle sits on the box.
//!
//! Box-only datasets of real photographs (DoorDetect) say where a cabinet front and its handle
//! are, but not whether the front is a drawer or a door, nor where a door's hinge is. The
//! furniture itself nearly always says it: a door's handle sits on the edge that swings, away
//! from the hinge, and a drawer's handle sits in the middle of a front wider than tall.
//!
//! With `r` the handle's horizontal place across the front's box (0 = left edge, 1 = right):
//!
//! ```text
//!   r > 0.7, and not a horizontal bar on a wide front   -> left_hinged  (hinge on the far side)
//!   r < 0.3, and not a horizontal bar on a wide front   -> right_hinged
//!   0.3 <= r <= 0.7 on a front at least as wide as tall -> drawer
//!   anything else (a tall front with a centred handle)  -> stays a front of unknown type
//! ```
//!
//! The thresholds were fixed before any measurement. On the hand-labelled types of
//! `../shared/real-dev` (195 fronts, used here only to check the rule, never to tune it) the rule
//! gives the labelled type for 185, a wrong one for 4 (drawers with an off-centre knob taken for
//! right-hinged doors) and leaves 6 unknown. A front without a handle keeps its unknown type.
//!
//! Not for: fronts already typed (they are never changed), or anything needing the image.

use std::collections::BTreeMap;

use serde::Serialize;

use ajar_core::{ArticulationKind, CocoDataset, HandleOrientation, FRONT_OF_UNKNOWN_TYPE};

/// Handle place across the box beyond which (or below one minus it) the front is a door.
const DOOR_EDGE: f64 = 0.7;

/// What [`infer_kinds_from_handles`] did.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct KindInference {
    /// Fronts of unknown type given a type, by the type's category name.
    pub typed: BTreeMap<String, usize>,
    /// Fronts of unknown type with a handle whose place says nothing (left unknown).
    pub undecided: usize,
    /// Fronts of unknown type without a handle (left unknown).
    pub without_handle: usize,
}

/// The type a front's box and handle point say, or `None` where they do not say.
pub fn kind_from_handle(
    bbox: [f64; 4],
    handle_u: f64,
    orientation: Option<HandleOrientation>,
) -> Option<ArticulationKind> {
    let [x, _, w, h] = bbox;
    if !(w > 0.0 && h > 0.0 && handle_u.is_finite()) {
        return None;
    }
    let r = (handle_u - x) / w;
    let wide = w >= h;
    // A horizontal bar near one end of a wide front is as likely an off-centre drawer pull as
    // a door's: say nothing.
    let door_like = !(wide && orientation == Some(HandleOrientation::Horizontal));
    if r > DOOR_EDGE && door_like {
        Some(ArticulationKind::LeftHinged)
    } else if r < 1.0 - DOOR_EDGE && door_like {
        Some(ArticulationKind::RightHinged)
    } else if (1.0 - DOOR_EDGE..=DOOR_EDGE).contains(&r) && wide {
        Some(ArticulationKind::Drawer)
    } else {
        None
    }
}

/// Gives every front of unknown type that has a handle the type [`kind_from_handle`] reads.
pub fn infer_kinds_from_handles(dataset: &mut CocoDataset) -> KindInference {
    let mut report = KindInference::default();
    for a in dataset
        .annotations
        .iter_mut()
        .filter(|a| a.category_id == FRONT_OF_UNKNOWN_TYPE)
    {
        let Some([u, _]) = a.handle() else {
            report.without_handle += 1;
            continue;
        };
        match kind_from_handle(a.bbox, u, a.handle_orientation) {
            Some(kind) => {
                // Every articulation type has a category (checked by the test below).
                if let Some(id) = ajar_core::category_id(kind) {
                    a.category_id = id;
                    *report
                        .typed
                        .entry(ajar_core::category_name(kind).into())
                        .or_default() += 1;
                }
            }
            None => report.undecided += 1,
        }
    }
    // The dataset's category list must name the types now used.
    dataset.categories = super::categories_used(&dataset.annotations);
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use ArticulationKind::*;
    use HandleOrientation::*;

    #[test]
    fn the_handle_side_says_the_hinge_and_a_centred_handle_on_a_wide_front_a_drawer() {
        let tall = [100.0, 50.0, 40.0, 80.0];
        let wide = [100.0, 50.0, 80.0, 30.0];
        assert_eq!(
            kind_from_handle(tall, 136.0, Some(Vertical)),
            Some(LeftHinged)
        );
        assert_eq!(kind_from_handle(tall, 104.0, Some(Knob)), Some(RightHinged));
        // A horizontal bar at the corner of a tall door still marks the swinging edge.
        assert_eq!(
            kind_from_handle(tall, 104.0, Some(Horizontal)),
            Some(RightHinged)
        );
        assert_eq!(
            kind_from_handle(wide, 140.0, Some(Horizontal)),
            Some(Drawer)
        );
        assert_eq!(kind_from_handle(wide, 140.0, Some(Knob)), Some(Drawer));
        // Unsure: a tall front with a centred handle, a bar at the end of a wide front.
        assert_eq!(kind_from_handle(tall, 120.0, Some(Vertical)), None);
        assert_eq!(kind_from_handle(wide, 175.0, Some(Horizontal)), None);
        assert_eq!(kind_from_handle([0.0, 0.0, 0.0, 10.0], 0.0, None), None);
    }

    #[test]
    fn only_fronts_of_unknown_type_with_a_handle_are_typed() {
        let front = |id: u64, category_id: u32, keypoints: [f64; 3]| ajar_core::CocoAnnotation {
            id,
            image_id: 1,
            category_id,
            segmentation: None,
            area: 3200.0,
            bbox: [100.0, 50.0, 40.0, 80.0],
            iscrowd: 0,
            keypoints,
            num_keypoints: u32::from(keypoints[2] > 0.0),
            handle_orientation: Some(Vertical),
            truth: None,
            front: None,
        };
        let mut dataset = CocoDataset {
            info: ajar_core::CocoInfo {
                version: ajar_core::DATASET_VERSION.into(),
                description: "test".into(),
            },
            images: vec![],
            annotations: vec![
                front(1, FRONT_OF_UNKNOWN_TYPE, [136.0, 90.0, 2.0]),
                front(2, FRONT_OF_UNKNOWN_TYPE, [0.0, 0.0, 0.0]),
                front(3, FRONT_OF_UNKNOWN_TYPE, [120.0, 90.0, 2.0]),
                // Labelled by hand as right-hinged: kept, whatever its handle says.
                front(4, 3, [136.0, 90.0, 2.0]),
            ],
            categories: ajar_core::extra_categories(),
        };
        let report = infer_kinds_from_handles(&mut dataset);
        let ids: Vec<u32> = dataset.annotations.iter().map(|a| a.category_id).collect();
        assert_eq!(
            ids,
            vec![2, FRONT_OF_UNKNOWN_TYPE, FRONT_OF_UNKNOWN_TYPE, 3]
        );
        assert_eq!(report.typed.get("left_hinged"), Some(&1));
        assert_eq!((report.undecided, report.without_handle), (1, 1));
        let names: Vec<&str> = dataset.categories.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, vec!["left_hinged", "right_hinged", "front"]);
        for kind in [Drawer, LeftHinged, RightHinged] {
            assert!(ajar_core::category_id(kind).is_some());
        }
    }
}
