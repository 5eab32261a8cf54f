//! Procedural surface appearance: wood, laminate, paint, metal, tile, carpet, plaster, plastic,
//! and for dataset views lacquer, glass, display glass, oak, fabric and pictures.
//!
//! Every texture is a function of the point in the solid's own frame (metres), so patterns stick
//! to moving fronts and need no UV maps. Noise is value noise on a hashed integer lattice, cheap
//! enough to evaluate once per pixel.

use crate::scene::MaterialKind;

/// Integer lattice hash to [0, 1).
#[inline]
fn hash(x: i32, y: i32, z: i32) -> f32 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ (z as u32).wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0x00ff_ffff) as f32 / 16_777_216.0
}

/// Smooth 2-D value noise in [0, 1).
#[inline]
pub(super) fn noise2(x: f32, y: f32, seed: i32) -> f32 {
    let (xf, yf) = (x.floor(), y.floor());
    let (ix, iy) = (xf as i32, yf as i32);
    let (tx, ty) = (x - xf, y - yf);
    let (sx, sy) = (tx * tx * (3.0 - 2.0 * tx), ty * ty * (3.0 - 2.0 * ty));
    let a = hash(ix, iy, seed);
    let b = hash(ix + 1, iy, seed);
    let c = hash(ix, iy + 1, seed);
    let d = hash(ix + 1, iy + 1, seed);
    let top = a + (b - a) * sx;
    let bottom = c + (d - c) * sx;
    top + (bottom - top) * sy
}

/// Surface parameters the shader needs at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Surface {
    /// Linear RGB albedo.
    pub(super) albedo: [f32; 3],
    /// Specular strength (0 = matte).
    pub(super) specular: f32,
    /// Blinn-Phong exponent as a power of two: the highlight is (n.h)^(2^shininess_log2).
    pub(super) shininess_log2: u32,
}

/// Appearance at `p` (solid frame, metres). `grain` orders the local axes: `grain[0]` runs along
/// the wood grain / brushing, `grain[1]` and `grain[2]` across it; `pattern_seed` decorrelates
/// solids of the same material.
pub(super) fn surface(
    kind: MaterialKind,
    color: [f32; 3],
    p: [f32; 3],
    grain: [usize; 3],
    pattern_seed: i32,
) -> Surface {
    let along = p[grain[0]];
    let (a, b) = (p[grain[1]], p[grain[2]]);
    let scale = |f: f32| [color[0] * f, color[1] * f, color[2] * f];
    match kind {
        MaterialKind::Wood => {
            // Rings: distance from an off-panel pith, wobbled along the grain.
            let wobble = noise2(along * 3.0, a * 2.0, pattern_seed) * 0.02;
            let ring = ((a + 0.7).hypot(b * 0.2 + 0.9) + wobble) * 55.0;
            let ring = (ring - ring.floor() - 0.5).abs() * 2.0;
            let streak = noise2(along * 2.0, a * 120.0, pattern_seed + 1);
            let f = 0.78 + 0.22 * ring + 0.12 * (streak - 0.5);
            Surface {
                albedo: scale(f),
                specular: 0.05,
                shininess_log2: 4,
            }
        }
        MaterialKind::Laminate => Surface {
            albedo: scale(0.96 + 0.06 * noise2(along * 300.0, a * 300.0 + b * 300.0, pattern_seed)),
            specular: 0.12,
            shininess_log2: 5,
        },
        MaterialKind::Paint => Surface {
            albedo: scale(0.97 + 0.05 * noise2(along * 40.0, (a + b) * 40.0, pattern_seed)),
            specular: 0.06,
            shininess_log2: 4,
        },
        MaterialKind::Metal => {
            let brushed = noise2(along * 8.0, (a + b) * 400.0, pattern_seed);
            Surface {
                albedo: scale(0.8 + 0.25 * brushed),
                specular: 0.9,
                shininess_log2: 6,
            }
        }
        MaterialKind::Plastic => Surface {
            albedo: scale(1.0),
            specular: 0.3,
            shininess_log2: 5,
        },
        MaterialKind::Tile => {
            // 0.3 m tiles on the local x-y plane with 6 mm grout.
            let (x, y) = (p[0] / 0.3, p[1] / 0.3);
            let (fx, fy) = (x - x.floor(), y - y.floor());
            let grout = fx < 0.02 || fy < 0.02;
            let tint = 0.92 + 0.1 * hash(x.floor() as i32, y.floor() as i32, pattern_seed);
            Surface {
                albedo: if grout { scale(0.55) } else { scale(tint) },
                specular: if grout { 0.0 } else { 0.25 },
                shininess_log2: 6,
            }
        }
        MaterialKind::Carpet => {
            let n = 0.6 * noise2(p[0] * 150.0, p[1] * 150.0, pattern_seed)
                + 0.4 * noise2(p[0] * 9.0, p[1] * 9.0, pattern_seed + 3);
            Surface {
                albedo: scale(0.8 + 0.35 * n),
                specular: 0.0,
                shininess_log2: 0,
            }
        }
        MaterialKind::Plaster => Surface {
            albedo: scale(0.94 + 0.08 * noise2(along * 6.0, (a + b) * 6.0, pattern_seed)),
            specular: 0.0,
            shininess_log2: 0,
        },
        MaterialKind::Lacquer => Surface {
            albedo: scale(0.98 + 0.02 * noise2(along * 20.0, (a + b) * 20.0, pattern_seed)),
            specular: 0.7,
            shininess_log2: 7,
        },
        MaterialKind::Glass => {
            // A dim reflection: brighter toward the top (sky, ceiling lights) with soft streaks.
            let streak = noise2(along * 1.5 + a * 3.0, b * 0.5, pattern_seed);
            let f = 0.35 + 0.25 * (p[2] * 1.5).clamp(-0.5, 0.5) + 0.3 * streak;
            Surface {
                albedo: scale(f.clamp(0.05, 1.0)),
                specular: 1.0,
                shininess_log2: 7,
            }
        }
        MaterialKind::DisplayGlass => display_glass(color, p[1], p[2], pattern_seed),
        MaterialKind::Oak => {
            // Straight open grain: stripes across the grain axis, wobbled, with dark pores.
            let wobble = noise2(along * 1.2, a * 4.0, pattern_seed) * 0.6;
            let stripe = ((a * 90.0 + wobble * 6.0).sin() * 0.5 + 0.5).powi(3);
            let pores = noise2(along * 60.0, a * 400.0, pattern_seed + 5);
            let f = 0.82 + 0.16 * stripe - 0.12 * (pores - 0.5).max(0.0);
            Surface {
                albedo: scale(f.clamp(0.0, 1.0)),
                specular: 0.08,
                shininess_log2: 4,
            }
        }
        MaterialKind::Fabric => {
            let weave = ((along * 900.0).sin() * (a * 900.0 + b * 900.0).sin()) * 0.5 + 0.5;
            let folds = noise2(along * 4.0, (a + b) * 4.0, pattern_seed);
            Surface {
                albedo: scale((0.78 + 0.1 * weave + 0.2 * folds).min(1.0)),
                specular: 0.0,
                shininess_log2: 0,
            }
        }
        MaterialKind::Picture => {
            // Three overlapping colour fields: a cheap stand-in for a painting or photograph.
            let n = |k: i32, f: f32| noise2(along * f, (a + b) * f, pattern_seed * 7 + k);
            let (r, g, bl) = (n(0, 6.0), n(1, 9.0), n(2, 14.0));
            let detail = 0.8 + 0.2 * n(3, 60.0);
            Surface {
                albedo: [
                    (color[0] * 0.4 + 0.6 * r) * detail,
                    (color[1] * 0.4 + 0.6 * g) * detail,
                    (color[2] * 0.4 + 0.6 * bl) * detail,
                ],
                specular: 0.15,
                shininess_log2: 6,
            }
        }
    }
}

/// A cabinet's inside seen through its glass door, at `across` (m, along the sheet) and `up`
/// (m) in the sheet's frame: a rasteriser cannot see through glass, so the inside is painted
/// on it.
///
/// ```text
///   |  ##   []  ||| |   <- things on a shelf: hashed widths, heights, colours, some gaps
///   |==================|   <- the shelf's front edge, lit, with its shadow above
///   |   []  ##      || |
///   |==================|
/// ```
///
/// Shelves stand every 0.24-0.38 m (a seed's pitch and phase); each shelf's row is cut into
/// cells 6-14 cm wide, three in four holding a thing 25-85% of the shelf's clear height. Things
/// are shaded as cylinders (dark at their sides), the back panel darkens under each shelf, and
/// a soft streak of reflection lies over all.
fn display_glass(inside: [f32; 3], across: f32, up: f32, seed: i32) -> Surface {
    let pitch = 0.24 + 0.14 * hash(seed, 11, 0);
    let phase = pitch * hash(seed, 12, 0);
    let level = ((up - phase) / pitch).floor();
    let shelf = level as i32;
    // 0 at this shelf's top, 1 under the next shelf.
    let in_height = (up - phase) / pitch - level;
    let tone = |f: f32| [inside[0] * f, inside[1] * f, inside[2] * f];
    let edge = 0.018 / pitch;
    let mut albedo = if in_height < edge {
        // The shelf's front edge catches the light.
        tone(1.15)
    } else {
        let cell_width = 0.06 + 0.08 * hash(seed, shelf, 1);
        let x = across / cell_width + 3.0 * hash(seed, shelf, 2);
        let cell = x.floor() as i32;
        let in_width = x - x.floor();
        let draw = |k: i32| hash(seed * 31 + cell, shelf, k);
        let share = 0.55 + 0.35 * draw(3);
        let height = 0.25 + 0.6 * draw(4);
        let off_centre = (in_width - 0.5).abs() * 2.0;
        let thing = draw(5) < 0.75 && off_centre < share && in_height - edge < height;
        if thing {
            let round = 0.6 + 0.4 * (1.0 - (off_centre / share).powi(2)).max(0.0).sqrt();
            let colour = match (draw(6) * 5.0) as u32 {
                // Plates and bowls, glasses (the inside through them), mugs and jars, books.
                0 | 1 => [0.86, 0.85, 0.82],
                2 => tone(1.25),
                3 => [
                    0.2 + 0.7 * draw(7),
                    0.2 + 0.6 * draw(8),
                    0.15 + 0.6 * draw(9),
                ],
                _ => [
                    0.1 + 0.4 * draw(7),
                    0.08 + 0.3 * draw(8),
                    0.06 + 0.3 * draw(9),
                ],
            };
            colour.map(|c| c * round)
        } else {
            // The back panel, in the shelf above's shadow near its top.
            tone(0.55 + 0.3 * (1.0 - in_height).min(0.8))
        }
    };
    let streak = noise2(across * 2.0 + up * 3.0, across * 0.5, seed + 9);
    for c in &mut albedo {
        *c = (*c * 0.85 + 0.2 * streak * streak).clamp(0.0, 1.0);
    }
    Surface {
        albedo,
        specular: 1.0,
        shininess_log2: 7,
    }
}

/// Whether the D435's active stereo tends to lose this surface (dark or shiny).
pub(super) fn loses_depth(kind: MaterialKind, color: [f64; 3]) -> f64 {
    let luminance = 0.2126 * color[0] + 0.7152 * color[1] + 0.0722 * color[2];
    let shiny = match kind {
        MaterialKind::Metal => 0.35,
        MaterialKind::Glass | MaterialKind::DisplayGlass => 0.45,
        MaterialKind::Lacquer => 0.1,
        MaterialKind::Plastic => 0.05,
        _ => 0.0,
    };
    let dark = if luminance < 0.06 { 0.3 } else { 0.0 };
    f64::min(shiny + dark, 0.6)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_bounded_and_deterministic() {
        for i in 0..1000 {
            let (x, y) = (i as f32 * 0.37, i as f32 * -0.11);
            let n = noise2(x, y, 4);
            assert!((0.0..1.0).contains(&n));
            assert_eq!(n, noise2(x, y, 4));
        }
    }

    #[test]
    fn every_material_stays_in_range() {
        use MaterialKind::*;
        for kind in [
            Wood,
            Laminate,
            Paint,
            Metal,
            Tile,
            Carpet,
            Plaster,
            Plastic,
            Lacquer,
            Glass,
            DisplayGlass,
            Oak,
            Fabric,
            Picture,
        ] {
            for i in 0..200 {
                let p = [i as f32 * 0.013, i as f32 * 0.007, i as f32 * 0.021];
                let s = surface(kind, [0.5, 0.4, 0.3], p, [2, 0, 1], 1);
                assert!(
                    s.albedo.iter().all(|c| (0.0..=1.0).contains(c)),
                    "{kind:?} {s:?}"
                );
            }
        }
    }

    #[test]
    fn display_glass_shows_shelves_and_things_that_differ_by_seed() {
        // A 40 x 80 cm pane sampled every centimetre.
        let pane = |seed| -> Vec<f32> {
            let mut out = Vec::new();
            for i in 0..40 {
                for j in 0..80 {
                    let p = [0.0, -0.2 + i as f32 * 0.01, -0.4 + j as f32 * 0.01];
                    let s = surface(
                        MaterialKind::DisplayGlass,
                        [0.9, 0.8, 0.6],
                        p,
                        [2, 0, 1],
                        seed,
                    );
                    out.push(s.albedo.iter().sum::<f32>() / 3.0);
                }
            }
            out
        };
        let a = pane(3);
        let (lo, hi) = a
            .iter()
            .fold((1f32, 0f32), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        assert!(hi - lo > 0.3, "a flat pane: {lo}..{hi}");
        // Shelf edges: rows of one bright tone across the whole width, at least two in 80 cm.
        let edge_rows = (0..80)
            .filter(|&j| (0..40).all(|i| a[i * 80 + j] > 0.6))
            .count();
        assert!(edge_rows >= 2, "{edge_rows} shelf-edge rows");
        assert_eq!(a, pane(3));
        assert_ne!(a, pane(4));
    }
}
