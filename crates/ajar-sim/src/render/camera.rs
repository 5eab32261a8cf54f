//! The head camera as a sensor: D435i intrinsics with per-unit jitter, and what the sensor does to
//! the clean render (depth noise growing with distance, holes, colour noise, exposure).
//!
//! Depth noise follows the stereo error model: sigma(z) = z^2 sigma_d / (f B) with subpixel
//! disparity error sigma_d = 0.08 px, f = 615 px and baseline B = 0.05 m, i.e. about 6 mm at 1.5 m
//! and 16 mm at 2.5 m. Holes appear (i) at depth edges, where one stereo view is occluded, (ii) in
//! blobs on dark or shiny surfaces, (iii) as sparse random dropout, and (iv) outside the sensor's
//! range (0.28 m to 6 m). Of the edge pixels that survive, some fly: they read a depth between
//! the two surfaces. Beside the per-pixel noise, a smooth error correlated over ~24 px makes
//! planes read wavy, and each unit carries its own depth scale error (a bias that grows with
//! distance, [`SensorNoise::d435_unit`]). Every random draw is a hash of (seed, pixel), so results are identical
//! for the same seed whatever the thread count.

use rand::Rng;

use ajar_core::CameraIntrinsics;

use super::raster::{Rendered, NO_SOLID};
use super::texture::{loses_depth, noise2};
use crate::hashing::{mix, uniform};
use crate::scene::Solid;

/// Raw colour image width of the head D435i.
const WIDTH: u32 = 640;
/// Raw colour image height of the head D435i.
const HEIGHT: u32 = 480;

/// Intrinsics of one simulated D435i: fx = fy ~ 615 px and the principal point near the centre,
/// jittered per camera unit.
pub fn d435_intrinsics(rng: &mut impl Rng) -> CameraIntrinsics {
    let f = 615.0 + rng.random_range(-6.0..6.0);
    CameraIntrinsics::pinhole(
        WIDTH,
        HEIGHT,
        f,
        f + rng.random_range(-1.0..1.0),
        319.5 + rng.random_range(-4.0..4.0),
        239.5 + rng.random_range(-4.0..4.0),
    )
}

/// Intrinsics of a photographer's camera as a photo view uses it ([`crate::Aim::Photo`]): a
/// pinhole of 480 x 640 raw pixels, so that the upright image the head camera's quarter turn
/// makes of it is landscape, 640 x 480, and a focal length of 400-540 px, 61-77 degrees across
/// (phone main cameras and stock photos of rooms: 24-28 mm equivalent, about 65-75 degrees
/// across a 4:3 frame).
pub fn photo_intrinsics(rng: &mut impl Rng) -> CameraIntrinsics {
    let f = rng.random_range(400.0..540.0);
    CameraIntrinsics::pinhole(
        HEIGHT,
        WIDTH,
        f,
        f,
        239.5 + rng.random_range(-4.0..4.0),
        319.5 + rng.random_range(-4.0..4.0),
    )
}

/// How strongly the sensor corrupts the clean render (1 = like a real D435i, 0 = perfect).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    /// Scales the depth noise sigma.
    pub depth_noise: f64,
    /// Scales every hole probability.
    pub holes: f64,
    /// Colour noise standard deviation in 8-bit levels.
    pub colour_sigma: f64,
    /// Scales the share of depth-edge pixels that read between the two surfaces (flying
    /// pixels: the stereo match window straddles the edge).
    pub flying_pixels: f64,
    /// The unit's depth scale error (fraction: 0.004 reads 0.4% far at every range), which
    /// grows the bias with distance; a D435's is within about 1% at 2 m (Intel's spec allows 2%).
    pub depth_scale_error: f64,
}

impl SensorNoise {
    /// A realistic D435i.
    pub const REALISTIC: SensorNoise = SensorNoise {
        depth_noise: 1.0,
        holes: 1.0,
        colour_sigma: 2.5,
        flying_pixels: 1.0,
        depth_scale_error: 0.0,
    };
    /// A perfect sensor (clean depth and colour).
    pub const NONE: SensorNoise = SensorNoise {
        depth_noise: 0.0,
        holes: 0.0,
        colour_sigma: 0.0,
        flying_pixels: 0.0,
        depth_scale_error: 0.0,
    };

    /// A realistic D435i unit: [`SensorNoise::REALISTIC`] with its own depth scale error
    /// drawn from `seed` (uniform within +-0.6%).
    pub fn d435_unit(seed: u64) -> SensorNoise {
        SensorNoise {
            depth_scale_error: 0.006 * (2.0 * uniform(seed ^ 0x6269_6173, 0) - 1.0),
            ..SensorNoise::REALISTIC
        }
    }
}

/// Share of surviving depth-edge pixels that fly (read between the two surfaces).
const FLYING_SHARE: f64 = 0.3;

/// Size of the spatially correlated depth error against the per-pixel one (at its peaks).
const CORRELATED_SHARE: f64 = 0.8;

/// Standard deviation of D435 depth at `z` metres.
pub(super) fn depth_sigma_m(z: f64) -> f64 {
    z * z * 0.08 / (615.0 * 0.05)
}

/// 65,536 standard normal values (Box-Muller on a fixed sequence), indexed by 16 bits of a hash.
fn gaussian_table() -> &'static [f32; 65536] {
    static TABLE: std::sync::OnceLock<Box<[f32; 65536]>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut table = Box::new([0f32; 65536]);
        for (i, entry) in table.iter_mut().enumerate() {
            let u1 = uniform(0x6761_7573, 2 * i as u64).max(1e-12);
            let u2 = uniform(0x6761_7573, 2 * i as u64 + 1);
            *entry = ((-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()) as f32;
        }
        table
    })
}

/// Four independent standard normal draws from one hash of (seed, index).
#[inline]
fn gaussians(table: &[f32; 65536], seed: u64, index: u64) -> [f32; 4] {
    let h = mix(seed, index);
    [0, 1, 2, 3].map(|k| table[((h >> (16 * k)) & 0xffff) as usize])
}

/// One standard normal draw from (seed, index).
#[inline]
fn fast_gaussian(seed: u64, index: u64) -> f64 {
    gaussians(gaussian_table(), seed, index)[0] as f64
}

/// What the camera delivers: colour and depth in millimetres (0 = no reading).
pub fn capture(
    rendered: &Rendered,
    solids: &[Solid],
    noise: &SensorNoise,
    seed: u64,
) -> (Vec<u8>, Vec<u16>) {
    use rayon::prelude::*;
    let (w, h) = (rendered.width, rendered.height);
    let mut depth_mm = vec![0u16; w * h];
    let hole_seed = seed ^ 0x5151;
    let solid_loss: Vec<f64> = solids
        .iter()
        .map(|s| loses_depth(s.material.kind, s.material.color))
        .collect();
    let depth_at = |x: usize, y: usize| rendered.depth_m[y * w + x] as f64;
    depth_mm.par_chunks_mut(w).enumerate().for_each(|(v, row)| {
        for (u, out) in row.iter_mut().enumerate() {
            let i = v * w + u;
            let z = rendered.depth_m[i] as f64;
            if z <= 0.0 || !(0.28..=6.0).contains(&z) {
                continue;
            }
            let index = i as u64;
            // Depth edges: a 4-neighbour more than 4 cm away (or empty); the first such
            // neighbour's depth, when it has one.
            let mut neighbour_jump = false;
            let mut across_edge = None;
            if noise.holes > 0.0 || noise.flying_pixels > 0.0 {
                let neighbours = [
                    (u + 1 < w).then(|| depth_at(u + 1, v)),
                    (u > 0).then(|| depth_at(u - 1, v)),
                    (v + 1 < h).then(|| depth_at(u, v + 1)),
                    (v > 0).then(|| depth_at(u, v - 1)),
                ];
                for zn in neighbours.into_iter().flatten() {
                    if zn <= 0.0 || (zn - z).abs() > 0.04 {
                        neighbour_jump = true;
                        if zn > 0.0 && across_edge.is_none() {
                            across_edge = Some(zn);
                        }
                    }
                }
            }
            if noise.holes > 0.0 {
                let mut p_hole = 0.002;
                if neighbour_jump {
                    p_hole += 0.55;
                }
                let id = rendered.solid[i];
                if id != NO_SOLID {
                    let loss = solid_loss[id as usize];
                    if loss > 0.0 {
                        // Blobs, not salt: coherent noise over ~12 px cells.
                        let blob =
                            noise2(u as f32 / 12.0, v as f32 / 12.0, (seed as i32) ^ id as i32)
                                as f64;
                        if blob < loss * 1.4 {
                            p_hole += 0.9;
                        }
                    }
                }
                if uniform(hole_seed, index) < (p_hole * noise.holes).min(1.0) {
                    continue;
                }
            }
            // A flying pixel: the match window straddles the edge and reads in between.
            let z = match across_edge {
                Some(zn) if uniform(seed ^ 0xf1f1, index) < FLYING_SHARE * noise.flying_pixels => {
                    z + (zn - z) * uniform(seed ^ 0xf2f2, index)
                }
                _ => z,
            };
            // Stereo errors are correlated over the matcher's window and beyond (planes read
            // wavy): a smooth field over ~24 px cells beside the per-pixel noise.
            let smooth =
                2.0 * noise2(u as f32 / 24.0, v as f32 / 24.0, (seed as i32) ^ 0x7761) as f64 - 1.0;
            let error = fast_gaussian(seed, index) + CORRELATED_SHARE * smooth;
            let noisy =
                z * (1.0 + noise.depth_scale_error) + noise.depth_noise * depth_sigma_m(z) * error;
            *out = (noisy * 1000.0 + 0.5).clamp(1.0, 65535.0) as u16;
        }
    });
    let mut rgb = rendered.rgb.clone();
    if noise.colour_sigma > 0.0 {
        let colour_seed = seed ^ 0xc010;
        let sigma = noise.colour_sigma as f32;
        let table = gaussian_table();
        rgb.par_chunks_mut(3 * w).enumerate().for_each(|(v, row)| {
            for (u, pixel) in row.chunks_exact_mut(3).enumerate() {
                let n = gaussians(table, colour_seed, (v * w + u) as u64);
                for (c, value) in pixel.iter_mut().enumerate() {
                    *value = (*value as f32 + sigma * n[c] + 0.5).clamp(0.0, 255.0) as u8;
                }
            }
        });
    }
    (rgb, depth_mm)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_draws_have_unit_variance() {
        let n = 20_000;
        let draws: Vec<f64> = (0..n).map(|i| fast_gaussian(9, i)).collect();
        let mean = draws.iter().sum::<f64>() / n as f64;
        let var = draws.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
    }

    #[test]
    fn sigma_grows_with_distance() {
        assert!((depth_sigma_m(1.5) - 0.00585).abs() < 2e-4);
        assert!(depth_sigma_m(2.5) > 2.5 * depth_sigma_m(1.5));
    }
}
