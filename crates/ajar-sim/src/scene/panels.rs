//! The rails and fills of a framed front ([`FramedPanel`]), in the front's panel frame, and a
//! unit's stiles in its unit frame.
//!
//! The panel frame has its origin at the centre of the panel's outer face, x out of the face, y
//! along its width and z along its height. The four rails lie on that face (x in `[0, proud]`),
//! `rail` wide, around the whole panel; a raised centre board stands `0.8 proud` out inside them,
//! 1.5 cm clear of the rails; a glass sheet 2 mm thick fills the frame just proud of the panel,
//! and glazing bars, where the panel has them, stand on the glass between its panes.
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

use super::format::{FramedPanel, GlazingBars, Material, MaterialKind, PanelStyle, Stile, Unit};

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
        PanelStyle::Glass => {
            let (glass_w, glass_h) = (w - 2.0 * rail, h - 2.0 * rail);
            add(
                [0.001, 0.0, 0.0],
                [0.002, glass_w + 0.004, glass_h + 0.004],
                panel.glass.unwrap_or(DEFAULT_GLASS),
            );
            if let Some(bars) = &panel.glazing_bars {
                for (centre, extent) in glazing_bar_boxes(bars, proud, glass_w, glass_h) {
                    add(centre, extent, material);
                }
            }
        }
    }
    pieces
}

/// The boxes (centre, extent) of `bars` across a `glass_w x glass_h` opening in the panel frame:
/// full-height bars between the columns, full-width bars between the rows, standing 0.7 of
/// `proud` out (behind the rails' face, in front of the glass). Empty where a pane would be under
/// 3 cm across.
fn glazing_bar_boxes(
    bars: &GlazingBars,
    proud: f64,
    glass_w: f64,
    glass_h: f64,
) -> Vec<([f64; 3], [f64; 3])> {
    let (columns, rows) = (bars.columns.max(1), bars.rows.max(1));
    let pane =
        |span: f64, panes: u32| (span - f64::from(panes - 1) * bars.width) / f64::from(panes);
    if pane(glass_w, columns) < 0.03 || pane(glass_h, rows) < 0.03 {
        return Vec::new();
    }
    let depth = 0.7 * proud;
    let x = 0.002 + depth / 2.0;
    let offset =
        |span: f64, panes: u32, k: u32| -span / 2.0 + span * f64::from(k) / f64::from(panes);
    let vertical = (1..columns).map(|k| {
        (
            [x, offset(glass_w, columns, k), 0.0],
            [depth, bars.width, glass_h],
        )
    });
    let horizontal = (1..rows).map(|k| {
        (
            [x, 0.0, offset(glass_h, rows, k)],
            [depth, glass_w, bars.width],
        )
    });
    vertical.chain(horizontal).collect()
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
            glazing_bars: None,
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

    #[test]
    fn glazing_bars_stand_equally_spaced_across_the_glass() {
        let size = Vector3::new(0.018, 0.45, 0.7);
        let panel = FramedPanel {
            glazing_bars: Some(GlazingBars {
                columns: 3,
                rows: 2,
                width: 0.02,
            }),
            ..framed(PanelStyle::Glass)
        };
        let pieces = framed_panel_pieces(&panel, &size, paint());
        // Rails, glass, two bars between three columns and one between two rows.
        assert_eq!(pieces.len(), 4 + 1 + 2 + 1);
        let (glass_w, glass_h) = (size.y - 2.0 * 0.06, size.z - 2.0 * 0.06);
        let mut column_edges = vec![-glass_w / 2.0, glass_w / 2.0];
        for (shape, pose, material) in &pieces[5..] {
            assert_eq!(
                material.kind,
                MaterialKind::Paint,
                "bars are the front's own"
            );
            let Shape::Box { half_extents } = shape else {
                panic!("boxes only");
            };
            let c = pose.translation.vector;
            // In front of the glass, behind the rails' face, inside the opening.
            assert!(c.x - half_extents.x >= 0.002 - 1e-9 && c.x + half_extents.x < 0.01);
            assert!(c.y.abs() + half_extents.y <= glass_w / 2.0 + 1e-9);
            assert!(c.z.abs() + half_extents.z <= glass_h / 2.0 + 1e-9);
            if half_extents.z > half_extents.y {
                column_edges.push(c.y);
            } else {
                assert!(c.z.abs() < 1e-9, "one row bar, at mid-height");
            }
        }
        column_edges.sort_by(f64::total_cmp);
        let widths: Vec<f64> = column_edges.windows(2).map(|e| e[1] - e[0]).collect();
        for w in &widths {
            assert!((w - glass_w / 3.0).abs() < 1e-9, "{widths:?}");
        }
    }

    #[test]
    fn glazing_bars_that_leave_panes_too_small_are_not_drawn() {
        // 6 columns across 10 cm of glass leave panes under 3 cm: one sheet, no bars.
        let size = Vector3::new(0.018, 0.22, 0.7);
        let panel = FramedPanel {
            glazing_bars: Some(GlazingBars {
                columns: 6,
                rows: 1,
                width: 0.02,
            }),
            ..framed(PanelStyle::Glass)
        };
        assert_eq!(framed_panel_pieces(&panel, &size, paint()).len(), 5);
    }
}
