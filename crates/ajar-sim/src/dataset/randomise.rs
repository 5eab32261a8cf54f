//! Domain randomisation of dataset views: what a [`DatasetLook`] changes so that simulated
//! training views cover what real rooms look like.
//!
//! A look is drawn from the dataset view's seed ([`DatasetLook::draw`]) and touches only that
//! view: it re-draws the scene's materials from wider palettes (dark fronts, white on white,
//! lacquer, glass, oak, brushed steel), frames fronts as shaker, raised or glass panels
//! ([`crate::FramedPanel`] on the view's copy of the scene, so they move with the front and
//! belong to its mask), replaces the lights by
//! several of random colour temperature and brightness plus daylight from windows, turns on the
//! main light's shadows, adds distractors (`distractors.rs`), and picks camera effects
//! ([`CameraEffects`]). [`DatasetLook::PLAIN`] changes nothing. The study renders
//! through the same generator and renderer with their defaults, which none of this alters.

use rand::seq::IndexedRandom;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::render::CameraEffects;
use crate::scene::fitted_rail;
use crate::scene::{
    FramedPanel, FrontKind, FrontTruth, GlazingBars, Light, Material, MaterialKind, PanelStyle,
    Scene,
};

/// Where a dataset view looks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Aim {
    /// Near a front with a handle, 0.8-2.5 m away (as the study's first look).
    Front,
    /// Close to a front with a handle, 0.45-0.9 m away, the head aimed at the handle: the look
    /// again after navigating, where the front fills the frame.
    Close,
    /// At a front from anywhere in the room, 0.8-4 m away, the head aimed loosely.
    Room,
    /// At a distractor or a bare wall: views with no front, or fronts only at the edge.
    Away,
    /// Up at a wall unit's front (its handle above the arm's reach), 1-3 m away, the head
    /// tilted to it. Real kitchens put wall cabinets over the counter, handles by their bottom
    /// edge; the other aims choose fronts within reach and leave those cabinets, if at all, at
    /// the top of the image. Rooms without wall units fall back to [`Aim::Front`].
    Up,
    /// A photograph of the room rather than a head-camera view: a landscape lens of 61-77
    /// degrees from 1.8 m to the far side of the room, held about level at a run of fronts
    /// (`photos.rs`). Never drawn by [`DatasetLook::draw`]; a dataset asks for a share of them
    /// (`ajar dataset --photos`).
    Photo,
}

/// What randomisation a dataset view gets. Every field off is [`DatasetLook::PLAIN`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DatasetLook {
    /// Seed of every draw the look makes (materials, distractors, lights).
    pub seed: u64,
    /// Where the view looks.
    pub aim: Aim,
    /// Whether distractors stand in the room.
    pub distractors: bool,
    /// Whether materials are re-drawn from the wide palettes.
    pub restyle: bool,
    /// Whether the room is generated with the wider front designs (edge bars, corner knobs,
    /// tall pull-outs: [`crate::GenerateParams::wider_designs`]).
    pub wider_designs: bool,
    /// Whether kitchens are fitted, a wall unit over every base unit
    /// ([`crate::GenerateParams::fitted_wall_units`]; only photo views turn it on).
    pub fitted_wall_units: bool,
    /// Probability that a unit's fronts get panels (shaker, raised, glass).
    pub panels: f64,
    /// Probability that a front is left ajar (a few degrees or centimetres open).
    pub ajar: f64,
    /// Whether the lights are replaced by random ones.
    pub lights: bool,
    /// Whether the main light casts shadows.
    pub shadows: bool,
    /// Ambient light (the renderer's default is 0.28).
    pub ambient: f32,
    /// Range of the auto-exposure draw.
    pub exposure: (f32, f32),
    /// The camera's image pipeline.
    pub camera: CameraEffects,
}

impl DatasetLook {
    /// No randomisation: the dataset view as it was before domain randomisation.
    pub const PLAIN: DatasetLook = DatasetLook {
        seed: 0,
        aim: Aim::Front,
        distractors: false,
        restyle: false,
        wider_designs: false,
        fitted_wall_units: false,
        panels: 0.0,
        ajar: 0.0,
        lights: false,
        shadows: false,
        ambient: 0.28,
        exposure: (0.7, 1.35),
        camera: CameraEffects::NONE,
    };

    /// The look of dataset view `seed`: most views randomised, one in ten plain.
    pub fn draw(seed: u64) -> DatasetLook {
        use rand::SeedableRng;
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6c6f_6f6b);
        if rng.random_bool(0.1) {
            return DatasetLook {
                seed,
                ..DatasetLook::PLAIN
            };
        }
        let look = DatasetLook {
            seed,
            aim: match rng.random_range(0..20) {
                0..=9 => Aim::Front,
                10..=11 => Aim::Close,
                12..=17 => Aim::Room,
                _ => Aim::Away,
            },
            distractors: rng.random_bool(0.9),
            restyle: rng.random_bool(0.8),
            // Not a draw: the designs pass draws per unit from a stream of its own.
            wider_designs: true,
            fitted_wall_units: false,
            panels: if rng.random_bool(0.5) {
                rng.random_range(0.3..1.0)
            } else {
                0.0
            },
            ajar: if rng.random_bool(0.25) {
                rng.random_range(0.1..0.4)
            } else {
                0.0
            },
            lights: rng.random_bool(0.85),
            shadows: rng.random_bool(0.7),
            ambient: rng.random_range(0.12..0.4),
            exposure: (0.55, 1.5),
            camera: CameraEffects::random(&mut rng),
        };
        // Drawn last, so every other field is what it was before this aim existed.
        let up = rng.random_bool(UP_SHARE);
        match look.aim {
            Aim::Front | Aim::Room if up => DatasetLook {
                aim: Aim::Up,
                ..look
            },
            _ => look,
        }
    }
}

/// Share of the [`Aim::Front`] and [`Aim::Room`] looks turned to [`Aim::Up`] (about a fifth of
/// all views; in the rooms without wall units, four in five of the generator's, they fall back).
const UP_SHARE: f64 = 0.3;

/// A material of `kind` and `color`.
fn mat(kind: MaterialKind, color: [f64; 3]) -> Material {
    Material { kind, color }
}

fn jitter(rng: &mut ChaCha8Rng, rgb: [f64; 3], amount: f64) -> [f64; 3] {
    rgb.map(|c| (c * (1.0 + rng.random_range(-amount..amount))).clamp(0.0, 1.0))
}

/// Flat paint of `color`.
pub(super) fn paint(color: [f64; 3]) -> Material {
    mat(MaterialKind::Paint, color)
}

/// A wood of any species, grain and stain (pale maple to dark walnut).
pub(super) fn wood_any(rng: &mut ChaCha8Rng) -> Material {
    const WOODS: [[f64; 3]; 8] = [
        [0.55, 0.36, 0.2],
        [0.7, 0.52, 0.32],
        [0.36, 0.22, 0.12],
        [0.8, 0.66, 0.46],
        [0.45, 0.3, 0.2],
        [0.25, 0.15, 0.09],
        [0.62, 0.3, 0.18],
        [0.85, 0.8, 0.7],
    ];
    let kind = if rng.random_bool(0.5) {
        MaterialKind::Oak
    } else {
        MaterialKind::Wood
    };
    let base = *WOODS.choose(rng).unwrap_or(&WOODS[0]);
    mat(kind, jitter(rng, base, 0.12))
}

/// Brushed steel, chrome, brass or black metal.
pub(super) fn metal(rng: &mut ChaCha8Rng) -> Material {
    const METALS: [[f64; 3]; 5] = [
        [0.75, 0.75, 0.77],
        [0.6, 0.5, 0.3],
        [0.4, 0.4, 0.42],
        [0.1, 0.1, 0.11],
        [0.9, 0.9, 0.92],
    ];
    let base = *METALS.choose(rng).unwrap_or(&METALS[0]);
    mat(MaterialKind::Metal, jitter(rng, base, 0.05))
}

/// Upholstery or curtain cloth of a random colour.
pub(super) fn fabric(rng: &mut ChaCha8Rng) -> Material {
    mat(MaterialKind::Fabric, random_colour(rng))
}

/// A colour from anywhere: a third greys, the rest hues of random saturation and value.
fn random_colour(rng: &mut ChaCha8Rng) -> [f64; 3] {
    let value = rng.random_range(0.05..0.95f64);
    if rng.random_bool(0.33) {
        return [value; 3];
    }
    let (hue, saturation) = (rng.random_range(0.0..6.0f64), rng.random_range(0.1..0.7));
    let f = |n: f64| {
        let k = (n + hue) % 6.0;
        value * (1.0 - saturation * (k.min(4.0 - k).clamp(0.0, 1.0)))
    };
    [f(5.0), f(3.0), f(1.0)]
}

/// Linear RGB of a light of colour temperature `k` (kelvin, 2,000-10,000), red and blue about a
/// green of 1.
pub(super) fn kelvin(k: f64) -> [f64; 3] {
    const TABLE: [(f64, [f64; 3]); 6] = [
        (2000.0, [1.0, 0.55, 0.2]),
        (2700.0, [1.0, 0.72, 0.45]),
        (3500.0, [1.0, 0.83, 0.64]),
        (4500.0, [1.0, 0.92, 0.82]),
        (5500.0, [1.0, 0.98, 0.95]),
        (7500.0, [0.86, 0.92, 1.0]),
    ];
    let k = k.clamp(TABLE[0].0, TABLE[5].0);
    let i = TABLE.iter().position(|t| t.0 >= k).unwrap_or(5).max(1);
    let ((k0, a), (k1, b)) = (TABLE[i - 1], TABLE[i]);
    let t = (k - k0) / (k1 - k0);
    [0, 1, 2].map(|c| a[c] + (b[c] - a[c]) * t)
}

/// A front (or carcass) material from the wide palettes.
fn front_material(rng: &mut ChaCha8Rng) -> Material {
    match rng.random_range(0..20) {
        0..=5 => wood_any(rng),
        6..=8 => mat(MaterialKind::Laminate, random_colour(rng)),
        9..=12 => paint(random_colour(rng)),
        // Whites and near-whites, the commonest real front.
        13..=14 => mat(
            *[
                MaterialKind::Paint,
                MaterialKind::Laminate,
                MaterialKind::Lacquer,
            ]
            .choose(rng)
            .unwrap_or(&MaterialKind::Paint),
            [rng.random_range(0.82..0.96); 3],
        ),
        15..=16 => mat(MaterialKind::Lacquer, random_colour(rng)),
        // Dark fronts.
        17 => mat(MaterialKind::Laminate, [rng.random_range(0.02..0.08); 3]),
        18 => metal(rng),
        _ => mat(MaterialKind::Glass, [rng.random_range(0.1..0.5); 3]),
    }
}

/// Re-draws the materials of `scene`: fronts, carcasses, handles, worktops, walls and floor.
pub(super) fn restyle(scene: &mut Scene, rng: &mut ChaCha8Rng) {
    let white_on_white = rng.random_bool(0.15);
    let white = |rng: &mut ChaCha8Rng| paint([rng.random_range(0.85..0.96); 3]);
    scene.room.wall_material = if white_on_white || rng.random_bool(0.3) {
        mat(MaterialKind::Plaster, [rng.random_range(0.85..0.96); 3])
    } else {
        mat(
            *[MaterialKind::Plaster, MaterialKind::Paint]
                .choose(rng)
                .unwrap_or(&MaterialKind::Plaster),
            random_colour(rng).map(|c| 0.3 + 0.7 * c),
        )
    };
    let floor = &mut scene.room.floor_material;
    floor.color = match floor.kind {
        MaterialKind::Wood | MaterialKind::Oak => {
            *floor = wood_any(rng);
            floor.color
        }
        _ => random_colour(rng).map(|c| 0.15 + 0.75 * c),
    };
    for unit in &mut scene.units {
        let front = if white_on_white {
            mat(MaterialKind::Paint, [rng.random_range(0.86..0.95); 3])
        } else {
            front_material(rng)
        };
        unit.carcass_material = match rng.random_range(0..3) {
            0 => front,
            1 => white(rng),
            _ => front_material(rng),
        };
        let handle = match rng.random_range(0..5) {
            0 => front,
            1 => mat(MaterialKind::Plastic, [rng.random_range(0.02..0.9); 3]),
            _ => metal(rng),
        };
        if let Some(top) = &mut unit.countertop {
            top.material = match rng.random_range(0..4) {
                0 => wood_any(rng),
                1 => mat(MaterialKind::Lacquer, random_colour(rng)),
                _ => mat(MaterialKind::Laminate, random_colour(rng)),
            };
        }
        for f in &mut unit.fronts {
            f.material = front;
            if let Some(h) = &mut f.handle {
                h.material = handle;
            }
        }
    }
}

/// Random lights for `scene`: one to four ceiling or lamp lights of random colour temperature
/// and brightness, then `extra` (windows' daylight). The first light is the main one (shadows).
pub(super) fn random_lights(scene: &Scene, rng: &mut ChaCha8Rng, extra: &[Light]) -> Vec<Light> {
    let [sx, sy, sz] = scene.room.size;
    let warm = rng.random_range(2400.0..6500.0);
    let mut lights: Vec<Light> = (0..rng.random_range(1..5))
        .map(|k| Light {
            position: [
                rng.random_range(0.3..sx - 0.3),
                rng.random_range(0.3..sy - 0.3),
                if k > 0 && rng.random_bool(0.3) {
                    rng.random_range(0.6..1.8)
                } else {
                    sz - rng.random_range(0.05..0.4)
                },
            ],
            intensity: rng.random_range(0.8..5.5) / if k > 0 { 2.0 } else { 1.0 },
            color: kelvin(warm + rng.random_range(-500.0..500.0)),
        })
        .collect();
    let daylight = extra.iter().take(2).copied();
    if rng.random_bool(0.3) && !extra.is_empty() {
        // Daylight as the main light.
        lights.splice(0..0, daylight);
    } else {
        lights.extend(daylight);
    }
    lights
}

/// Frames on fronts (shaker, raised, glass: [`FramedPanel`]), one style per unit with
/// `probability`, set on the scene's fronts so they move with them and belong to their masks.
/// `truths` are the fronts' truths at the view's joints (their panel sizes decide what fits).
/// How glass looks (panes, lit from inside) is drawn from `glass_rng`, so that views without
/// glass draw what they drew before glazing bars came.
pub(super) fn frame_fronts(
    scene: &mut Scene,
    truths: &[FrontTruth],
    probability: f64,
    rng: &mut ChaCha8Rng,
    glass_rng: &mut ChaCha8Rng,
) {
    // (unit, front) of each front in `Scene::fronts` order.
    let slots: Vec<(usize, usize)> = scene
        .units
        .iter()
        .enumerate()
        .flat_map(|(u, unit)| (0..unit.fronts.len()).map(move |k| (u, k)))
        .collect();
    let mut unit_style = None;
    let mut last_unit = None;
    for truth in truths {
        let Some(&(u, k)) = slots.get(truth.index) else {
            continue;
        };
        if last_unit != Some(u) {
            last_unit = Some(u);
            // One style per unit: 0 = plain, 1 = shaker, 2 = raised, 3 = glass (doors).
            unit_style = rng.random_bool(probability).then(|| {
                (
                    rng.random_range(1..4u32),
                    rng.random_range(0.045..0.09f64),
                    rng.random_range(0.005..0.012f64),
                )
            });
        }
        let Some((style, rail, proud)) = unit_style else {
            continue;
        };
        let (w, h) = (truth.panel_size.y, truth.panel_size.z);
        // A frame that does not fit draws nothing more (as the frame would not be drawn).
        if fitted_rail(rail, w, h).is_none() {
            continue;
        }
        let front = &mut scene.units[u].fronts[k];
        let (style, glass, glazing_bars) = match style {
            2 => (PanelStyle::Raised, None, None),
            3 if front.kind == FrontKind::Door && h > 0.4 => {
                let dim = mat(MaterialKind::Glass, [rng.random_range(0.15..0.6); 3]);
                let (glass, bars) = glass_look(dim, glass_rng);
                (PanelStyle::Glass, Some(glass), bars)
            }
            _ => (PanelStyle::Shaker, None, None),
        };
        front.panel = Some(FramedPanel {
            style,
            rail,
            proud,
            glass,
            glazing_bars,
        });
    }
}

/// How a glass door looks: in 40% of doors lit from inside (a warm cream, as a display
/// cabinet's light shows through), else unlit; lit doors and half the unlit ones show the
/// cabinet's inside (shelves and things on them, [`MaterialKind::DisplayGlass`]; unlit, in a dim
/// grey or wood tone), the other unlit ones `dim` glass that shows only a reflection. In half
/// of them the glass is divided into panes by glazing bars (2-3 columns and up to 4 rows, or 1
/// column of 2-4 rows), as a cottage or shaker kitchen's glazed wall units are.
fn glass_look(dim: Material, rng: &mut ChaCha8Rng) -> (Material, Option<GlazingBars>) {
    let glass = if rng.random_bool(0.4) {
        let r = rng.random_range(0.7..0.95);
        mat(
            MaterialKind::DisplayGlass,
            [
                r,
                r * rng.random_range(0.85..0.95),
                r * rng.random_range(0.6..0.85),
            ],
        )
    } else if rng.random_bool(0.5) {
        let r = rng.random_range(0.3..0.6);
        let warmth = rng.random_range(0.7..1.0);
        mat(
            MaterialKind::DisplayGlass,
            [r, r * (0.5 + 0.5 * warmth), r * warmth * 0.8],
        )
    } else {
        dim
    };
    let bars = rng.random_bool(0.5).then(|| {
        let columns = rng.random_range(1..=3u32);
        let rows = if columns == 1 {
            rng.random_range(2..=4u32)
        } else {
            rng.random_range(1..=4u32)
        };
        GlazingBars {
            columns,
            rows,
            width: rng.random_range(0.015..0.03),
        }
    });
    (glass, bars)
}

/// Joint values with some fronts left ajar (each with `probability`): doors a few degrees,
/// drawers a few centimetres, within their ranges.
pub(super) fn ajar_joints(
    scene: &Scene,
    joints: &[f64],
    probability: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    scene
        .fronts()
        .zip(joints)
        .map(|((_, front), &q)| {
            if probability <= 0.0 || !rng.random_bool(probability.min(1.0)) {
                return q;
            }
            let open = match front.kind {
                FrontKind::Door => rng.random_range(0.04..0.5),
                FrontKind::Drawer => rng.random_range(0.01..0.15),
            };
            (q + open).clamp(front.joint.lower, front.joint.upper)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{front_truths, generate, initial_joints, solids, GenerateParams, Part};
    use rand::SeedableRng;

    #[test]
    fn looks_are_deterministic_and_varied() {
        assert_eq!(DatasetLook::draw(7), DatasetLook::draw(7));
        let looks: Vec<DatasetLook> = (0..200).map(DatasetLook::draw).collect();
        for aim in [Aim::Front, Aim::Close, Aim::Room, Aim::Away, Aim::Up] {
            assert!(
                looks.iter().filter(|l| l.aim == aim).count() >= 10,
                "{aim:?}"
            );
        }
        assert!(looks.iter().any(|l| l.camera == CameraEffects::NONE));
        assert!(looks.iter().filter(|l| l.shadows).count() > 60);
    }

    #[test]
    fn restyled_scenes_stay_valid_and_panels_belong_to_their_fronts() {
        for seed in 0..30u64 {
            let mut scene = generate(seed, &GenerateParams::default());
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            restyle(&mut scene, &mut rng);
            scene
                .validate()
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            let joints = ajar_joints(&scene, &initial_joints(&scene), 0.5, &mut rng);
            let mut ajar = scene.clone();
            let fronts = ajar.units.iter_mut().flat_map(|u| u.fronts.iter_mut());
            for (f, q) in fronts.zip(&joints) {
                f.joint.initial = *q;
            }
            ajar.validate()
                .unwrap_or_else(|e| panic!("seed {seed}: ajar {e}"));
            let truths = front_truths(&scene, &joints);
            let mut glass_rng = ChaCha8Rng::seed_from_u64(seed + 1);
            frame_fronts(&mut scene, &truths, 1.0, &mut rng, &mut glass_rng);
            scene
                .validate()
                .unwrap_or_else(|e| panic!("seed {seed}: framed {e}"));
            let framed: Vec<usize> = scene
                .fronts()
                .enumerate()
                .filter(|(_, (_, f))| f.panel.is_some())
                .map(|(i, _)| i)
                .collect();
            assert!(!framed.is_empty(), "seed {seed}: no front framed");
            for solid in solids(&scene, &joints) {
                let Part::Front(i) = solid.part else {
                    continue;
                };
                if !framed.contains(&i) {
                    continue;
                }
                // On the front's face or behind it (panel, tray), never beside it.
                let local = truths[i].room_from_panel.inverse() * solid.room_from_shape;
                let c = local.translation.vector;
                let size = truths[i].panel_size;
                assert!(c.x < 0.013, "{c:?}");
                assert!(
                    c.y.abs() <= size.y / 2.0 && c.z.abs() <= size.z / 2.0 + 0.02,
                    "{c:?}"
                );
            }
        }
        assert!((kelvin(2700.0)[2] - 0.45).abs() < 1e-9 && kelvin(9000.0)[2] == 1.0);
    }

    #[test]
    fn glass_doors_are_lit_or_dim_whole_or_in_panes() {
        let dim = mat(MaterialKind::Glass, [0.3; 3]);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let looks: Vec<_> = (0..400).map(|_| glass_look(dim, &mut rng)).collect();
        let shows_inside = |g: &Material| g.kind == MaterialKind::DisplayGlass;
        let lit = looks
            .iter()
            .filter(|(g, _)| shows_inside(g) && g.color[0] >= 0.7)
            .count();
        let inside = looks.iter().filter(|(g, _)| shows_inside(g)).count();
        let barred = looks.iter().filter(|(_, b)| b.is_some()).count();
        assert!((120..200).contains(&lit), "{lit} of 400 lit");
        assert!(
            (200..280).contains(&inside),
            "{inside} of 400 show the inside"
        );
        assert!((160..240).contains(&barred), "{barred} of 400 in panes");
        for (glass, bars) in &looks {
            // Insides are warm or neutral: red over green over blue; plain glass is `dim`.
            if shows_inside(glass) {
                assert!(glass.color[0] >= glass.color[1] && glass.color[1] >= glass.color[2]);
            } else {
                assert_eq!(*glass, dim);
            }
            if let Some(bars) = bars {
                assert!(bars.columns * bars.rows > 1, "{bars:?} is one pane");
                assert!((1..=3).contains(&bars.columns) && (1..=4).contains(&bars.rows));
            }
        }
    }
}
