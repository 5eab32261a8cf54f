//! Procedural rooms: kitchens, offices, bedrooms, lounges and classrooms full of real-sized
//! cabinets and drawers.
//!
//! `generate(seed, params)` is a pure function of its arguments (ChaCha8 seeded from `seed`), so
//! the same seed gives the same scene, byte for byte. Units are laid out in runs along the walls
//! and built from a grid of cells (drawer, door hinged left or right, or open), then given
//! handles, joints, springs and materials. Sizes follow real furniture: drawer fronts 0.3-0.9 m
//! wide and 0.1-0.35 m tall, doors 0.3-0.6 m wide and 0.4-0.9 m tall, handles 0.08-0.35 m long
//! with 2-5 cm stand-off.

use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::format::{
    BarOrientation, Clutter, ClutterShape, Countertop, Environment, FloorType, Front, FrontJoint,
    FrontKind, Handle, HandleKind, Hinge, Light, Material, MaterialKind, Recoil, Room, Scene, Unit,
    UnitPose, SCHEMA_VERSION,
};

/// Choices the caller may fix; `None` lets the seed decide.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GenerateParams {
    /// Kind of room.
    pub environment: Option<Environment>,
    /// Floor type.
    pub floor: Option<FloorType>,
    /// Probability that a front has a recoil spring (default 0.75: most real cabinets swing shut).
    pub recoil_probability: Option<f64>,
    /// Also front designs of real furniture the classic generator does not make (bars along a
    /// door's edge, corner knobs, tall pull-outs: see `designs.rs`). Off by default, so the
    /// study's rooms stay as published; detector training views turn it on.
    pub wider_designs: bool,
    /// Fitted kitchens: a wall unit over every base unit, as wide as it, 0.6-0.95 m tall and
    /// often with a row of small doors above it towards the ceiling, as most photographs of
    /// kitchens show them. Off by default (a wall unit over seven base units
    /// in ten, the rooms as published); photo views of datasets turn it on for some kitchens.
    pub fitted_wall_units: bool,
}

/// What a grid cell of a unit holds.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    Drawer,
    Door(Hinge),
    Open,
}

/// One row of a unit's face, bottom to top: its height and its cells with their widths.
type Row = (f64, Vec<(f64, Cell)>);

fn pick<T: Copy>(rng: &mut ChaCha8Rng, items: &[T]) -> T {
    *items.choose(rng).expect("non-empty choice")
}

fn jitter(rng: &mut ChaCha8Rng, rgb: [f64; 3], amount: f64) -> [f64; 3] {
    rgb.map(|c| (c * (1.0 + rng.random_range(-amount..amount))).clamp(0.0, 1.0))
}

/// A colour picked from `palette` and jittered.
fn tint(rng: &mut ChaCha8Rng, palette: &[[f64; 3]], amount: f64) -> [f64; 3] {
    let base = pick(rng, palette);
    jitter(rng, base, amount)
}

fn wood(rng: &mut ChaCha8Rng) -> Material {
    let base = pick(
        rng,
        &[
            [0.55, 0.36, 0.2],
            [0.7, 0.52, 0.32],
            [0.36, 0.22, 0.12],
            [0.8, 0.66, 0.46],
            [0.45, 0.3, 0.2],
        ],
    );
    Material {
        kind: MaterialKind::Wood,
        color: jitter(rng, base, 0.1),
    }
}

fn front_material(rng: &mut ChaCha8Rng) -> Material {
    match rng.random_range(0..10) {
        0..=3 => wood(rng),
        4..=6 => Material {
            kind: MaterialKind::Laminate,
            color: tint(
                rng,
                &[
                    [0.85, 0.85, 0.82],
                    [0.2, 0.22, 0.25],
                    [0.55, 0.6, 0.58],
                    [0.7, 0.66, 0.6],
                    [0.12, 0.12, 0.13],
                ],
                0.06,
            ),
        },
        7..=8 => Material {
            kind: MaterialKind::Paint,
            color: tint(
                rng,
                &[
                    [0.9, 0.9, 0.88],
                    [0.35, 0.45, 0.55],
                    [0.55, 0.62, 0.5],
                    [0.75, 0.7, 0.6],
                    [0.6, 0.25, 0.2],
                ],
                0.08,
            ),
        },
        _ => Material {
            kind: MaterialKind::Metal,
            color: tint(
                rng,
                &[[0.6, 0.62, 0.64], [0.45, 0.47, 0.5], [0.3, 0.4, 0.5]],
                0.05,
            ),
        },
    }
}

fn handle_material(rng: &mut ChaCha8Rng) -> Material {
    match rng.random_range(0..4) {
        0 | 1 => Material {
            kind: MaterialKind::Metal,
            color: tint(
                rng,
                &[[0.75, 0.75, 0.77], [0.6, 0.5, 0.3], [0.4, 0.4, 0.42]],
                0.05,
            ),
        },
        2 => Material {
            kind: MaterialKind::Plastic,
            color: tint(rng, &[[0.08, 0.08, 0.08], [0.85, 0.85, 0.85]], 0.05),
        },
        _ => Material {
            kind: MaterialKind::Paint,
            color: tint(rng, &[[0.1, 0.1, 0.1], [0.7, 0.7, 0.7]], 0.05),
        },
    }
}

/// One unit's face to fill with fronts: its size, its rows of cells and how its fronts behave.
struct FrontRows<'a> {
    /// The unit's id, the prefix of its fronts' ids.
    unit_id: &'a str,
    /// Width of the unit's face (m); the rows are centred on it.
    face_width_m: f64,
    /// Depth of the unit (m), which bounds its drawers' depth.
    unit_depth_m: f64,
    /// Height of the bottom row's lower edge above the unit's bottom (m).
    first_bottom_m: f64,
    /// Rows of (height m, cells of (width m, cell)), bottom row first.
    rows: &'a [Row],
    /// Probability that a front springs back (has a recoil).
    recoil_probability: f64,
    /// Whether the unit hangs on the wall (its door handles sit low).
    wall_unit: bool,
}

/// Builds a unit's fronts from `face`'s rows of cells (bottom row first), drawing every random
/// choice from `rng`.
fn fronts_from_rows(rng: &mut ChaCha8Rng, face: &FrontRows<'_>) -> Vec<Front> {
    let &FrontRows {
        unit_id,
        face_width_m: width,
        unit_depth_m: depth,
        first_bottom_m: first_bottom,
        rows,
        recoil_probability: recoil_p,
        wall_unit,
    } = face;
    let material = front_material(rng);
    let handle_style = match rng.random_range(0..10) {
        0..=6 => HandleKind::Bar,
        7 => HandleKind::Knob,
        8 => HandleKind::BailPull,
        _ => HandleKind::EdgePull,
    };
    let handle_mat = handle_material(rng);
    let diameter = rng.random_range(0.01..0.016);
    let standoff = rng.random_range(0.025..0.05);
    let thickness = rng.random_range(0.016..0.022);
    let door_bars_vertical = rng.random_bool(0.75);
    let mut fronts = Vec::new();
    let mut bottom = first_bottom;
    for (row_height, cells) in rows {
        let total: f64 = cells.iter().map(|(w, _)| w).sum();
        let mut left = (width - total) / 2.0;
        for &(cell_width, cell) in cells {
            let index = fronts.len();
            let (kind, hinge) = match cell {
                Cell::Drawer => (FrontKind::Drawer, None),
                Cell::Door(h) => (FrontKind::Door, Some(h)),
                Cell::Open => {
                    left += cell_width;
                    continue;
                }
            };
            let is_drawer = kind == FrontKind::Drawer;
            let orientation = if handle_style == HandleKind::Knob {
                BarOrientation::Horizontal
            } else if is_drawer {
                if rng.random_bool(0.92) {
                    BarOrientation::Horizontal
                } else {
                    BarOrientation::Vertical
                }
            } else if door_bars_vertical {
                BarOrientation::Vertical
            } else {
                BarOrientation::Horizontal
            };
            let span = match orientation {
                BarOrientation::Horizontal => cell_width,
                BarOrientation::Vertical => *row_height,
            };
            let length = match handle_style {
                HandleKind::Knob => diameter * 2.2,
                _ => (rng.random_range(0.08..0.35f64)).min(0.7 * span).max(0.08),
            };
            let (u, v): (f64, f64) = match (kind, hinge) {
                (FrontKind::Drawer, _) => (
                    0.5,
                    if handle_style == HandleKind::EdgePull {
                        0.93
                    } else {
                        rng.random_range(0.5..0.75)
                    },
                ),
                (_, Some(Hinge::Left)) => (0.88, door_handle_v(wall_unit, *row_height)),
                (_, Some(Hinge::Right)) => (0.12, door_handle_v(wall_unit, *row_height)),
                _ => (0.5, 0.85),
            };
            let margin_u = match orientation {
                BarOrientation::Horizontal => length / 2.0 / cell_width + 0.02,
                BarOrientation::Vertical => 0.04,
            };
            let margin_v = match orientation {
                BarOrientation::Vertical => length / 2.0 / row_height + 0.02,
                BarOrientation::Horizontal => 0.05,
            };
            let u = u.clamp(margin_u.min(0.5), (1.0 - margin_u).max(0.5));
            let v = v.clamp(margin_v.min(0.5), (1.0 - margin_v).max(0.5));
            let recoil = random_recoil(rng, is_drawer, recoil_p);
            let drawer_depth = is_drawer.then(|| (depth - 0.05).clamp(0.2, 0.55));
            fronts.push(Front {
                id: format!(
                    "{unit_id}/{}_{index}",
                    if is_drawer { "drawer" } else { "door" }
                ),
                kind,
                hinge,
                left,
                bottom,
                width: cell_width,
                height: *row_height,
                gap: 0.004,
                thickness,
                material,
                handle: Some(Handle {
                    kind: handle_style,
                    orientation,
                    length,
                    diameter,
                    standoff,
                    u,
                    v,
                    material: handle_mat,
                }),
                joint: FrontJoint {
                    lower: 0.0,
                    upper: match drawer_depth {
                        Some(d) => d * 0.85,
                        None => rng.random_range(1.6..2.0),
                    },
                    initial: 0.0,
                    damping: if is_drawer {
                        rng.random_range(2.0..8.0)
                    } else {
                        rng.random_range(0.3..1.0)
                    },
                    friction: if is_drawer {
                        rng.random_range(1.0..4.0)
                    } else {
                        rng.random_range(0.1..0.4)
                    },
                    recoil,
                    mass: if is_drawer {
                        rng.random_range(1.0..4.0)
                    } else {
                        rng.random_range(1.5..4.0)
                    },
                },
                drawer_depth,
                panel: None,
                visuals: Vec::new(),
            });
            left += cell_width;
        }
        bottom += row_height;
    }
    fronts
}

fn door_handle_v(wall_unit: bool, height: f64) -> f64 {
    // Handles sit within easy reach: near the top of floor units, the bottom of wall units.
    if wall_unit {
        0.15
    } else if height > 0.7 {
        0.75
    } else {
        0.8
    }
}

/// Splits `width` into `n` equal cells of `cell`.
fn equal(width: f64, n: usize, cell: Cell) -> Vec<(f64, Cell)> {
    vec![(width / n as f64, cell); n]
}

/// Doors for a face `width` wide: one door (hinged left or right) up to 0.6 m, else a pair.
fn doors(rng: &mut ChaCha8Rng, width: f64) -> Vec<(f64, Cell)> {
    if width <= 0.6 {
        vec![(width, Cell::Door(pick(rng, &[Hinge::Left, Hinge::Right])))]
    } else {
        let half = width / 2.0;
        vec![
            (half, Cell::Door(Hinge::Left)),
            (half, Cell::Door(Hinge::Right)),
        ]
    }
}

/// `n` drawer rows filling `height`, each 0.1-0.35 m tall.
fn drawer_rows(height: f64, columns: &[(f64, Cell)]) -> Vec<Row> {
    let n = (height / 0.3).ceil().max((height / 0.35).ceil()).max(1.0) as usize;
    let n = n.max((height / 0.35).ceil() as usize);
    let row = (height / n as f64).clamp(0.1, 0.35);
    vec![(row, columns.to_vec()); n]
}

struct Layout {
    id_prefix: &'static str,
    width: f64,
    depth: f64,
    height: f64,
    elevation: f64,
    plinth: f64,
    countertop: bool,
    rows: Vec<Row>,
}

fn kitchen_base(rng: &mut ChaCha8Rng) -> Layout {
    let width: f64 = pick(rng, &[0.4, 0.45, 0.5, 0.6, 0.8, 0.9]);
    let height = rng.random_range(0.86..0.9);
    let plinth = 0.1;
    let face = height - plinth - 0.01;
    let rows = match rng.random_range(0..3) {
        0 => drawer_rows(face, &[(width, Cell::Drawer)]),
        1 => {
            let top = rng.random_range(0.14..0.2);
            vec![
                (face - top, doors(rng, width)),
                (top, vec![(width, Cell::Drawer)]),
            ]
        }
        _ => vec![(face, doors(rng, width))],
    };
    // A door taller than 0.9 m is split by a drawer on top.
    let rows = fix_door_heights(rows, width);
    Layout {
        id_prefix: "base",
        width,
        depth: rng.random_range(0.56..0.62),
        height,
        elevation: 0.0,
        plinth,
        countertop: true,
        rows,
    }
}

fn fix_door_heights(rows: Vec<Row>, width: f64) -> Vec<Row> {
    rows.into_iter()
        .flat_map(|(h, cells)| {
            let has_door = cells.iter().any(|(_, c)| matches!(c, Cell::Door(_)));
            if has_door && h > 0.9 {
                let top = h - 0.9;
                vec![(0.9, cells), (top.max(0.1), vec![(width, Cell::Drawer)])]
            } else if has_door && h < 0.4 {
                vec![(h, vec![(width, Cell::Drawer)])]
            } else {
                vec![(h, cells)]
            }
        })
        .collect()
}

fn kitchen_wall(rng: &mut ChaCha8Rng) -> Layout {
    let width: f64 = pick(rng, &[0.4, 0.5, 0.6, 0.8]);
    let height = rng.random_range(0.6..0.75);
    let rows = vec![(height - 0.01, doors(rng, width))];
    Layout {
        id_prefix: "wall",
        width,
        depth: rng.random_range(0.3..0.36),
        height,
        elevation: rng.random_range(1.4..1.5),
        plinth: 0.0,
        countertop: false,
        rows,
    }
}

/// A fitted kitchen's wall unit over a base unit `width` wide in a room `ceiling` high: doors
/// 0.6-0.95 m tall hung at 1.4-1.5 m, and in half of them a row of small doors above, up to
/// 5 cm under the ceiling.
fn fitted_wall(rng: &mut ChaCha8Rng, width: f64, ceiling: f64) -> Layout {
    let elevation = rng.random_range(1.4..1.5);
    let lower = rng.random_range(0.6..0.95);
    let mut rows = vec![(lower - 0.01, doors(rng, width))];
    let above = ceiling - 0.05 - elevation - lower;
    if above > 0.3 && rng.random_bool(0.5) {
        rows.push((rng.random_range(0.29..above.min(0.5)), doors(rng, width)));
    }
    Layout {
        id_prefix: "wall",
        width,
        depth: rng.random_range(0.3..0.36),
        height: rows.iter().map(|(h, _)| h).sum::<f64>() + 0.01,
        elevation,
        plinth: 0.0,
        countertop: false,
        rows,
    }
}

fn filing_cabinet(rng: &mut ChaCha8Rng) -> Layout {
    let width = rng.random_range(0.4..0.5);
    let n = rng.random_range(2..5usize);
    let row = rng.random_range(0.26..0.33);
    Layout {
        id_prefix: "filing",
        width,
        depth: rng.random_range(0.55..0.62),
        height: n as f64 * row + 0.05,
        elevation: 0.0,
        plinth: 0.03,
        countertop: false,
        rows: vec![(row, vec![(width, Cell::Drawer)]); n],
    }
}

fn desk(rng: &mut ChaCha8Rng) -> Layout {
    let width = rng.random_range(1.2..1.6);
    let pedestal = rng.random_range(0.38..0.45);
    let height = 0.74;
    let rows = drawer_rows(height - 0.06, &[(pedestal, Cell::Drawer)])
        .into_iter()
        .map(|(h, mut cells)| {
            cells.insert(0, (width - pedestal - 0.02, Cell::Open));
            (h, cells)
        })
        .collect();
    Layout {
        id_prefix: "desk",
        width,
        depth: rng.random_range(0.6..0.75),
        height,
        elevation: 0.0,
        plinth: 0.0,
        countertop: true,
        rows,
    }
}

fn dresser(rng: &mut ChaCha8Rng) -> Layout {
    let columns = if rng.random_bool(0.4) { 2 } else { 1 };
    let width = rng.random_range(0.7..0.9) * columns as f64;
    let height = rng.random_range(0.8..1.2);
    Layout {
        id_prefix: "dresser",
        width,
        depth: rng.random_range(0.45..0.55),
        height,
        elevation: 0.0,
        plinth: 0.06,
        countertop: false,
        rows: drawer_rows(height - 0.1, &equal(width - 0.02, columns, Cell::Drawer)),
    }
}

fn night_stand(rng: &mut ChaCha8Rng) -> Layout {
    let width = rng.random_range(0.4..0.5);
    let height = rng.random_range(0.5..0.65);
    let rows = if rng.random_bool(0.5) {
        drawer_rows(height - 0.08, &[(width - 0.02, Cell::Drawer)])
    } else {
        vec![
            ((height - 0.08 - 0.15).max(0.4), doors(rng, width - 0.02)),
            (0.15, vec![(width - 0.02, Cell::Drawer)]),
        ]
    };
    Layout {
        id_prefix: "nightstand",
        width,
        depth: rng.random_range(0.38..0.45),
        height: height.max(0.65),
        elevation: 0.0,
        plinth: 0.05,
        countertop: false,
        rows,
    }
}

fn sideboard(rng: &mut ChaCha8Rng) -> Layout {
    let bays = rng.random_range(2..4usize);
    let bay = rng.random_range(0.4..0.55);
    let width = bays as f64 * bay + 0.04;
    let height = rng.random_range(0.72..0.86);
    let door_h = height - 0.08 - 0.16;
    let mut cells = Vec::new();
    for k in 0..bays {
        let hinge = if k % 2 == 0 {
            Hinge::Left
        } else {
            Hinge::Right
        };
        cells.push((bay, Cell::Door(hinge)));
    }
    Layout {
        id_prefix: "sideboard",
        width,
        depth: rng.random_range(0.42..0.5),
        height,
        elevation: 0.0,
        plinth: 0.06,
        countertop: false,
        rows: vec![
            (door_h.max(0.4), cells),
            (0.16, equal(width - 0.04, bays, Cell::Drawer)),
        ],
    }
}

fn tall_storage(rng: &mut ChaCha8Rng) -> Layout {
    let width = rng.random_range(0.8..1.0);
    let lower = rng.random_range(0.8..0.9);
    let upper = rng.random_range(0.8..0.9);
    Layout {
        id_prefix: "storage",
        width,
        depth: rng.random_range(0.4..0.5),
        height: lower + upper + 0.08,
        elevation: 0.0,
        plinth: 0.05,
        countertop: false,
        rows: vec![
            (lower, doors(rng, width - 0.02)),
            (upper, doors(rng, width - 0.02)),
        ],
    }
}

fn layouts_for(rng: &mut ChaCha8Rng, environment: Environment, run_length: f64) -> Vec<Layout> {
    let mut out = Vec::new();
    let mut used = 0.0;
    while used < run_length {
        let layout = match environment {
            Environment::Kitchen | Environment::Custom => kitchen_base(rng),
            Environment::Office => {
                if rng.random_bool(0.5) {
                    filing_cabinet(rng)
                } else {
                    desk(rng)
                }
            }
            Environment::Bedroom => {
                if rng.random_bool(0.5) {
                    dresser(rng)
                } else {
                    night_stand(rng)
                }
            }
            Environment::Lounge => sideboard(rng),
            Environment::Classroom => {
                if rng.random_bool(0.5) {
                    tall_storage(rng)
                } else {
                    filing_cabinet(rng)
                }
            }
        };
        if used + layout.width > run_length {
            break;
        }
        used += layout.width
            + if environment == Environment::Kitchen {
                0.0
            } else {
                rng.random_range(0.05..0.4)
            };
        out.push(layout);
    }
    out
}

/// The kind of room [`generate`] makes from `seed`, without building it (the first draw).
pub fn generated_environment(seed: u64, params: &GenerateParams) -> Environment {
    draw_environment(&mut ChaCha8Rng::seed_from_u64(seed), params)
}

fn draw_environment(rng: &mut ChaCha8Rng, params: &GenerateParams) -> Environment {
    params
        .environment
        .unwrap_or_else(|| pick(rng, &Environment::GENERATED))
}

/// A scene from a seed.
pub fn generate(seed: u64, params: &GenerateParams) -> Scene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let environment = draw_environment(&mut rng, params);
    let floor = params.floor.unwrap_or_else(|| {
        pick(
            &mut rng,
            &[FloorType::Tile, FloorType::Carpet, FloorType::Wood],
        )
    });
    let recoil_p = params
        .recoil_probability
        .unwrap_or(RECOIL_PROBABILITY)
        .clamp(0.0, 1.0);
    let size = [
        rng.random_range(3.8..6.0),
        rng.random_range(3.4..5.0),
        rng.random_range(2.5..2.9),
    ];
    let floor_material = match floor {
        FloorType::Tile => Material {
            kind: MaterialKind::Tile,
            color: tint(
                &mut rng,
                &[[0.8, 0.78, 0.74], [0.55, 0.55, 0.55], [0.7, 0.62, 0.52]],
                0.05,
            ),
        },
        FloorType::Carpet => Material {
            kind: MaterialKind::Carpet,
            color: tint(
                &mut rng,
                &[[0.35, 0.35, 0.4], [0.5, 0.42, 0.35], [0.3, 0.38, 0.45]],
                0.08,
            ),
        },
        FloorType::Wood => wood(&mut rng),
    };
    let wall_material = Material {
        kind: MaterialKind::Plaster,
        color: tint(
            &mut rng,
            &[
                [0.92, 0.9, 0.86],
                [0.85, 0.88, 0.9],
                [0.9, 0.85, 0.75],
                [0.75, 0.8, 0.72],
            ],
            0.03,
        ),
    };
    let lights = (0..rng.random_range(1..4))
        .map(|_| Light {
            position: [
                rng.random_range(0.8..size[0] - 0.8),
                rng.random_range(1.0..size[1] - 0.5),
                size[2] - 0.15,
            ],
            intensity: rng.random_range(2.0..4.5),
            color: jitter(&mut rng, [1.0, 0.96, 0.9], 0.05),
        })
        .collect();

    let mut units = Vec::new();
    let mut clutter = Vec::new();
    // The main run stands against the wall at y = 0, facing +y.
    let run_start = rng.random_range(0.2..0.6);
    let run_length = size[0] - run_start - 0.2;
    let layouts = layouts_for(&mut rng, environment, run_length);
    let mut x = run_start;
    for (k, layout) in layouts.into_iter().enumerate() {
        let id = format!("{}_{k}", layout.id_prefix);
        let gap_after = if environment == Environment::Kitchen {
            0.0
        } else {
            rng.random_range(0.05..0.3)
        };
        let centre_x = x + layout.width / 2.0;
        x += layout.width + gap_after;
        let unit = build_unit(&mut rng, &id, centre_x, &layout, recoil_p, false);
        if let Some(top) = unit.countertop {
            for _ in 0..rng.random_range(0..3) {
                let s = [
                    rng.random_range(0.06..0.25),
                    rng.random_range(0.06..0.2),
                    rng.random_range(0.05..0.3),
                ];
                clutter.push(Clutter {
                    shape: if rng.random_bool(0.5) {
                        ClutterShape::Box
                    } else {
                        ClutterShape::Cylinder
                    },
                    position: [
                        centre_x + rng.random_range(-0.3..0.3) * layout.width,
                        rng.random_range(0.15..(layout.depth - 0.15).max(0.16)),
                        layout.height + top.thickness,
                    ],
                    yaw: rng.random_range(-3.0..3.0),
                    size: s,
                    material: front_material(&mut rng),
                });
            }
        }
        units.push(unit);
        // Kitchens get a wall cabinet above most base units (fitted: above all, as wide).
        let wall = if environment != Environment::Kitchen {
            None
        } else if params.fitted_wall_units {
            Some(fitted_wall(&mut rng, layout.width, size[2]))
        } else if rng.random_bool(0.7) {
            Some(kitchen_wall(&mut rng)).filter(|wall| wall.width <= layout.width + 1e-9)
        } else {
            None
        };
        if let Some(wall) = wall {
            let wall_id = format!("wall_{k}");
            units.push(build_unit(
                &mut rng, &wall_id, centre_x, &wall, recoil_p, true,
            ));
        }
    }
    let mut scene = Scene {
        schema_version: SCHEMA_VERSION,
        name: format!("{environment:?} {seed}").to_lowercase(),
        environment,
        room: Room {
            size,
            floor,
            floor_material,
            wall_material,
        },
        lights,
        units,
        clutter,
    };
    if params.wider_designs {
        super::designs::widen(&mut scene, seed, recoil_p);
    }
    scene
}

/// A front's recoil spring as the generator draws it: with probability `probability`, a spring
/// pulling it shut (drawers 5-20 N/m, doors 0.5-2.5 N m/rad), else none. Imported objects whose
/// file gives no spring (URDF's `<dynamics>` has none) get theirs from here too.
pub fn random_recoil(rng: &mut impl Rng, is_drawer: bool, probability: f64) -> Option<Recoil> {
    rng.random_bool(probability.clamp(0.0, 1.0))
        .then(|| Recoil {
            stiffness: if is_drawer {
                rng.random_range(5.0..20.0)
            } else {
                rng.random_range(0.5..2.5)
            },
            rest: 0.0,
        })
}

/// How often the generator gives a front a recoil spring: most real cabinets swing shut.
pub const RECOIL_PROBABILITY: f64 = 0.75;

fn build_unit(
    rng: &mut ChaCha8Rng,
    id: &str,
    centre_x: f64,
    layout: &Layout,
    recoil_p: f64,
    wall_unit: bool,
) -> Unit {
    let carcass = if rng.random_bool(0.5) {
        wood(rng)
    } else {
        front_material(rng)
    };
    let fronts = fronts_from_rows(
        rng,
        &FrontRows {
            unit_id: id,
            face_width_m: layout.width,
            unit_depth_m: layout.depth,
            first_bottom_m: layout.plinth + 0.005,
            rows: &layout.rows,
            recoil_probability: recoil_p,
            wall_unit,
        },
    );
    Unit {
        id: id.to_string(),
        pose: UnitPose {
            x: centre_x,
            y: layout.depth,
            yaw: std::f64::consts::FRAC_PI_2,
        },
        width: layout.width,
        depth: layout.depth,
        height: layout.height,
        elevation: layout.elevation,
        carcass_material: carcass,
        plinth: layout.plinth,
        countertop: layout.countertop.then(|| Countertop {
            thickness: rng.random_range(0.025..0.04),
            overhang: rng.random_range(0.01..0.03),
            material: if rng.random_bool(0.5) {
                wood(rng)
            } else {
                Material {
                    kind: MaterialKind::Laminate,
                    color: tint(
                        rng,
                        &[[0.9, 0.9, 0.88], [0.2, 0.2, 0.2], [0.6, 0.58, 0.55]],
                        0.05,
                    ),
                }
            },
        }),
        fronts,
        stiles: Vec::new(),
        collision: Vec::new(),
        visuals: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_kitchens_hang_a_wall_unit_as_wide_over_every_base_unit() {
        let fitted = GenerateParams {
            environment: Some(Environment::Kitchen),
            fitted_wall_units: true,
            ..GenerateParams::default()
        };
        let mut top_rows = 0;
        for seed in 0..40u64 {
            let scene = generate(seed, &fitted);
            scene
                .validate()
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            let ceiling = scene.room.size[2];
            let bases: Vec<&Unit> = scene
                .units
                .iter()
                .filter(|u| u.id.starts_with("base_"))
                .collect();
            assert!(!bases.is_empty());
            for base in bases {
                let k = base.id.trim_start_matches("base_");
                let wall = scene
                    .units
                    .iter()
                    .find(|u| u.id == format!("wall_{k}"))
                    .unwrap_or_else(|| panic!("seed {seed}: no wall unit over {}", base.id));
                assert!((wall.width - base.width).abs() < 1e-9);
                assert!((wall.pose.x - base.pose.x).abs() < 1e-9);
                assert!(
                    wall.elevation >= 1.4 && wall.elevation + wall.height <= ceiling - 0.05 + 1e-9
                );
                let rows_of_doors = wall
                    .fronts
                    .iter()
                    .map(|f| (f.height * 100.0).round() as i64)
                    .collect::<std::collections::BTreeSet<_>>()
                    .len();
                if rows_of_doors > 1 {
                    top_rows += 1;
                }
            }
        }
        assert!(top_rows > 10, "{top_rows} wall units with a top row");
    }

    #[test]
    fn generated_scenes_are_valid_deterministic_and_realistic() {
        for seed in 0..200u64 {
            let scene = generate(seed, &GenerateParams::default());
            scene
                .validate()
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            assert_eq!(
                scene.to_json(),
                generate(seed, &GenerateParams::default()).to_json()
            );
            assert!(scene.fronts().count() >= 2, "seed {seed}: too few fronts");
            let params = GenerateParams::default();
            assert_eq!(generated_environment(seed, &params), scene.environment);
            for (_, front) in scene.fronts() {
                let (w, h) = (front.width, front.height);
                match front.kind {
                    FrontKind::Drawer => {
                        assert!(
                            (0.3 - 1e-9..=0.9 + 1e-9).contains(&w),
                            "seed {seed} {}: drawer width {w}",
                            front.id
                        );
                        assert!(
                            (0.1 - 1e-9..=0.35 + 1e-9).contains(&h),
                            "seed {seed} {}: drawer height {h}",
                            front.id
                        );
                    }
                    FrontKind::Door => {
                        assert!(
                            (0.3 - 1e-9..=0.6 + 1e-9).contains(&w),
                            "seed {seed} {}: door width {w}",
                            front.id
                        );
                        assert!(
                            (0.4 - 1e-9..=0.9 + 1e-9).contains(&h),
                            "seed {seed} {}: door height {h}",
                            front.id
                        );
                    }
                }
                let handle = front.handle.unwrap();
                if handle.kind != HandleKind::Knob {
                    assert!(
                        (0.08 - 1e-9..=0.35).contains(&handle.length),
                        "seed {seed}: handle {}",
                        handle.length
                    );
                }
                assert!((0.02..=0.05).contains(&handle.standoff));
            }
        }
    }

    #[test]
    fn every_environment_appears_and_params_are_obeyed() {
        for environment in Environment::GENERATED {
            let scene = generate(
                3,
                &GenerateParams {
                    environment: Some(environment),
                    floor: Some(FloorType::Carpet),
                    recoil_probability: Some(0.0),
                    wider_designs: false,
                    fitted_wall_units: false,
                },
            );
            assert_eq!(scene.environment, environment);
            assert_eq!(scene.room.floor, FloorType::Carpet);
            assert!(scene.fronts().all(|(_, f)| f.joint.recoil.is_none()));
            assert!(scene.fronts().count() >= 2, "{environment:?}");
        }
    }
}
