//! The rails and fills of a framed front ([`FramedPanel`]), in the front's panel frame, and a
//! unit's stiles in its unit frame.
//!
//! The panel frame has its origin at the centre of the panel's outer face, x out of the face, y
//! along its width and z along its height. The four rails lie on that face (x in `[0, proud]`),
//! `rail` wide, around the whole panel; a raised centre board stands `0.8 proud` out inside them,
//! 1.5 cm clear of the rails; a glass sheet 2 mm thick fills the frame just proud of the panel.
//!
//! ```text
//!        y ->
//!   z  +----------------+   top rail
//!   ^  | +------------+ |
//!   |  | |   centre   | |   stiles (the two vertical rails)
//!      | +------------+ |
//!      +----------------+   bottom rail
//! ```
//!
//! A frame whose rails would leave less than 5 cm x 3 cm inside is not drawn (the panel stays
//! flat): narrow drawer fronts carry no frame.

use nalgebra::{Isometry3, Vector3};

use ajar_core::Shape;

use super::format::{FramedPanel, Material, MaterialKind, PanelStyle, Stile, Unit};

/// The glass of a glass panel that names none: dark, as glass over a dim cabinet looks.
const DEFAULT_GLASS: Material = Material {
    kind: MaterialKind::Glass,
    color: [0.3, 0.3, 0.3],
};

/// The boxes of `panel` on a panel of `size` (thickness, width, height) in `material`, in the
/// panel frame; empty where the frame would not fit.
pub(crate) fn framed_panel_pieces(
    panel: &FramedPanel,
    size: &Vector3<f64>,
    material: Material,
) -> Vec<(Shape, Isometry3<f64>, Material)> {
    let (w, h) = (size.y, size.z);
    let Some(rail) = fitted_rail(panel.rail, w, h) else {
        return Vec::new();
    };
    let proud = panel.proud;
    let mut pieces = Vec::new();
    let mut add = |centre: [f64; 3], extent: [f64; 3], material: Material| {
        pieces.push((
            Shape::Box {
                half_extents: Vector3::from(extent) / 2.0,
            },
            Isometry3::translation(centre[0], centre[1], centre[2]),
            material,
        ))
    };
    add(
        [proud / 2.0, 0.0, (h - rail) / 2.0],
        [proud, w, rail],
        material,
    );
    add(
        [proud / 2.0, 0.0, -(h - rail) / 2.0],
        [proud, w, rail],
        material,
    );
    add(
        [proud / 2.0, -(w - rail) / 2.0, 0.0],
        [proud, rail, h - 2.0 * rail],
        material,
    );
    add(
        [proud / 2.0, (w - rail) / 2.0, 0.0],
        [proud, rail, h - 2.0 * rail],
        material,
    );
    let (inner_w, inner_h) = (w - 2.0 * rail - 0.03, h - 2.0 * rail - 0.03);
    match panel.style {
        PanelStyle::Shaker => {}
        PanelStyle::Raised => {
            if inner_w > 0.04 && inner_h > 0.04 {
                add(
                    [proud * 0.4, 0.0, 0.0],
                    [proud * 0.8, inner_w, inner_h],
                    material,
                );
            }
        }
        PanelStyle::Glass => add(
            [0.001, 0.0, 0.0],
            [0.002, w - 2.0 * rail + 0.004, h - 2.0 * rail + 0.004],
            panel.glass.unwrap_or(DEFAULT_GLASS),
        ),
    }
    pieces
}

/// The rail width a frame of `rail` takes on a `width x height` panel (at most 22% of its
/// shorter side), or `None` where the rails would leave less than 5 cm x 3 cm inside.
pub(crate) fn fitted_rail(rail: f64, width: f64, height: f64) -> Option<f64> {
    let rail = rail.min(0.22 * width.min(height));
    (width - 2.0 * rail >= 0.05 && height - 2.0 * rail >= 0.03).then_some(rail)
}

/// A stile's box in its unit's frame: flush with the carcass's open face (x in `[-0.018, 0]`),
/// so doors that open outward never sweep through it.
pub(crate) fn stile_box(unit: &Unit, stile: &Stile, board: f64) -> (Shape, Isometry3<f64>) {
    let centre = Vector3::new(
        -board / 2.0,
        -unit.width / 2.0 + stile.left + stile.width / 2.0,
        stile.bottom + stile.height / 2.0,
    );
    (
        Shape::Box {
            half_extents: Vector3::new(board, stile.width, stile.height) / 2.0,
        },
        Isometry3::translation(centre.x, centre.y, centre.z),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn framed(style: PanelStyle) -> FramedPanel {
        FramedPanel {
            style,
            rail: 0.06,
            proud: 0.01,
            glass: None,
        }
    }

    fn paint() -> Material {
        Material {
            kind: MaterialKind::Paint,
            color: [0.8, 0.8, 0.8],
        }
    }

    #[test]
    fn rails_ring_the_face_and_fills_stay_inside() {
        let size = Vector3::new(0.018, 0.45, 0.7);
        for (style, fills) in [
            (PanelStyle::Shaker, 0),
            (PanelStyle::Raised, 1),
            (PanelStyle::Glass, 1),
        ] {
            let pieces = framed_panel_pieces(&framed(style), &size, paint());
            assert_eq!(pieces.len(), 4 + fills, "{style:?}");
            for (shape, pose, _) in &pieces {
                let Shape::Box { half_extents } = shape else {
                    panic!("boxes only");
                };
                let c = pose.translation.vector;
                // On the outer face, within the panel's outline.
                assert!(c.x - half_extents.x >= -1e-9 && c.x + half_extents.x <= 0.01 + 1e-9);
                assert!((c.y.abs() + half_extents.y) <= size.y / 2.0 + 0.003);
                assert!((c.z.abs() + half_extents.z) <= size.z / 2.0 + 0.003);
            }
        }
        let glass = framed_panel_pieces(&framed(PanelStyle::Glass), &size, paint());
        assert_eq!(glass[4].2.kind, MaterialKind::Glass);
    }

    #[test]
    fn a_front_too_small_for_its_frame_stays_flat() {
        // A strip of a front: rails of 22% of its height leave under 3 cm inside.
        let drawer = Vector3::new(0.018, 0.3, 0.05);
        let panel = FramedPanel {
            rail: 0.2,
            ..framed(PanelStyle::Raised)
        };
        assert!(framed_panel_pieces(&panel, &drawer, paint()).is_empty());
    }
}
