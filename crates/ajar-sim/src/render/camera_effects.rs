//! What a real colour camera and its image pipeline do to a picture, for dataset views: per-channel
//! gain (white balance), vignetting, defocus blur, sensor noise and JPEG block compression.
//!
//! The effects touch the colour image only; depth is the depth sensor's and stays as it was. Every
//! random draw is a hash of (seed, pixel), so the same seed gives the same bytes whatever the
//! thread count.

use rand::Rng;
use rayon::prelude::*;

/// One camera's image-pipeline effects; [`CameraEffects::NONE`] leaves the image as it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraEffects {
    /// Gain per channel on the 8-bit values (white balance and sensor response).
    pub gain: [f32; 3],
    /// Brightness lost in the image corners (0 = none, 0.4 = corners at 60%).
    pub vignetting: f32,
    /// Gaussian defocus blur, standard deviation in pixels (0 = sharp).
    pub blur_sigma: f32,
    /// Sensor noise in 8-bit levels: a constant floor plus shot noise growing with brightness.
    pub noise_sigma: f32,
    /// JPEG quality (1-100) of a compression round trip, `None` for none.
    pub jpeg_quality: Option<u8>,
}

impl CameraEffects {
    /// No effect at all.
    pub const NONE: CameraEffects = CameraEffects {
        gain: [1.0; 3],
        vignetting: 0.0,
        blur_sigma: 0.0,
        noise_sigma: 0.0,
        jpeg_quality: None,
    };

    /// Effects of a random camera: mostly mild, sometimes strong.
    pub fn random(rng: &mut impl Rng) -> CameraEffects {
        let warm = rng.random_range(-0.12..0.12f32);
        let tint = rng.random_range(-0.05..0.05f32);
        CameraEffects {
            gain: [1.0 + warm, 1.0 + tint, 1.0 - warm].map(|g| g * rng.random_range(0.9..1.1)),
            vignetting: if rng.random_bool(0.6) {
                rng.random_range(0.05..0.45)
            } else {
                0.0
            },
            blur_sigma: match rng.random_range(0..10) {
                0..=4 => 0.0,
                5..=8 => rng.random_range(0.4..1.0),
                _ => rng.random_range(1.0..2.2),
            },
            noise_sigma: rng.random_range(0.0..6.0),
            jpeg_quality: rng
                .random_bool(0.6)
                .then(|| rng.random_range(25..95u32) as u8),
        }
    }

    /// Applies the effects to a row-major RGB8 image `width` x `height`, in place.
    pub fn apply(&self, rgb: &mut [u8], width: usize, height: usize, seed: u64) {
        if *self == CameraEffects::NONE || rgb.len() != width * height * 3 {
            return;
        }
        let mut image: Vec<f32> = rgb.iter().map(|&c| c as f32).collect();
        let (cx, cy) = ((width as f32 - 1.0) / 2.0, (height as f32 - 1.0) / 2.0);
        let r2_corner = cx * cx + cy * cy;
        image
            .par_chunks_mut(width * 3)
            .enumerate()
            .for_each(|(v, row)| {
                for (u, pixel) in row.chunks_exact_mut(3).enumerate() {
                    let (dx, dy) = (u as f32 - cx, v as f32 - cy);
                    let fall = 1.0 - self.vignetting * ((dx * dx + dy * dy) / r2_corner).powi(2);
                    for (c, value) in pixel.iter_mut().enumerate() {
                        *value *= self.gain[c] * fall;
                    }
                }
            });
        if self.blur_sigma > 0.05 {
            blur(&mut image, width, height, self.blur_sigma);
        }
        if self.noise_sigma > 0.0 {
            image
                .par_chunks_mut(width * 3)
                .enumerate()
                .for_each(|(v, row)| {
                    for (i, value) in row.iter_mut().enumerate() {
                        let n = normal(seed, (v * width * 3 + i) as u64);
                        let sigma = self.noise_sigma * (0.5 + value.max(0.0) / 255.0);
                        *value += sigma * n;
                    }
                });
        }
        if let Some(quality) = self.jpeg_quality {
            jpeg_round_trip(&mut image, width, quality);
        }
        for (out, value) in rgb.iter_mut().zip(&image) {
            *out = (value + 0.5).clamp(0.0, 255.0) as u8;
        }
    }
}

/// A hash of (seed, index) to 64 bits, salted for the camera's effects.
#[inline]
fn mix(seed: u64, index: u64) -> u64 {
    crate::hashing::mix(seed ^ 0x63_616d, index)
}

/// A roughly standard normal draw: the sum of four uniforms, centred and scaled.
#[inline]
fn normal(seed: u64, index: u64) -> f32 {
    let h = mix(seed, index);
    let sum: u32 = (0..4).map(|k| ((h >> (16 * k)) & 0xffff) as u32).sum();
    (sum as f32 / 65_535.0 - 2.0) * 3f32.sqrt()
}

/// Separable Gaussian blur of an RGB f32 image, edges clamped.
fn blur(image: &mut [f32], width: usize, height: usize, sigma: f32) {
    let radius = (3.0 * sigma).ceil() as i64;
    let kernel: Vec<f32> = (-radius..=radius)
        .map(|k| (-(k * k) as f32 / (2.0 * sigma * sigma)).exp())
        .collect();
    let total: f32 = kernel.iter().sum();
    let kernel: Vec<f32> = kernel.iter().map(|k| k / total).collect();
    let pass = |src: &[f32], dst: &mut [f32], horizontal: bool| {
        dst.par_chunks_mut(width * 3)
            .enumerate()
            .for_each(|(v, row)| {
                for u in 0..width {
                    let mut acc = [0f32; 3];
                    for (j, w) in kernel.iter().enumerate() {
                        let d = j as i64 - radius;
                        let (x, y) = if horizontal {
                            ((u as i64 + d).clamp(0, width as i64 - 1) as usize, v)
                        } else {
                            (u, (v as i64 + d).clamp(0, height as i64 - 1) as usize)
                        };
                        let at = (y * width + x) * 3;
                        for c in 0..3 {
                            acc[c] += w * src[at + c];
                        }
                    }
                    row[u * 3..u * 3 + 3].copy_from_slice(&acc);
                }
            });
    };
    let mut tmp = vec![0f32; image.len()];
    pass(image, &mut tmp, true);
    pass(&tmp, image, false);
}

/// The JPEG standard's luminance quantisation table (Annex K).
const LUMA_Q: [u16; 64] = [
    16, 11, 10, 16, 24, 40, 51, 61, 12, 12, 14, 19, 26, 58, 60, 55, 14, 13, 16, 24, 40, 57, 69, 56,
    14, 17, 22, 29, 51, 87, 80, 62, 18, 22, 37, 56, 68, 109, 103, 77, 24, 35, 55, 64, 81, 104, 113,
    92, 49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99,
];

/// The JPEG standard's chrominance quantisation table (Annex K).
const CHROMA_Q: [u16; 64] = [
    17, 18, 24, 47, 99, 99, 99, 99, 18, 21, 26, 66, 99, 99, 99, 99, 24, 26, 56, 99, 99, 99, 99, 99,
    47, 66, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99,
    99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99, 99,
];

/// A table scaled to `quality` as libjpeg does.
fn scaled(table: &[u16; 64], quality: u8) -> [f32; 64] {
    let q = quality.clamp(1, 100) as u32;
    let s = if q < 50 { 5000 / q } else { 200 - 2 * q };
    table.map(|t| ((t as u32 * s + 50) / 100).clamp(1, 255) as f32)
}

/// 8-point DCT-II basis: `basis[k][n]`.
fn dct_basis() -> [[f32; 8]; 8] {
    let mut b = [[0f32; 8]; 8];
    for (k, row) in b.iter_mut().enumerate() {
        let scale = if k == 0 { (0.125f32).sqrt() } else { 0.5 };
        for (n, value) in row.iter_mut().enumerate() {
            *value = scale * ((std::f32::consts::PI / 8.0) * (n as f32 + 0.5) * k as f32).cos();
        }
    }
    b
}

/// A JPEG round trip without the entropy coding: YCbCr, 8 x 8 DCT, quantisation, inverse.
/// Blocks are aligned to the raw image, so they stay aligned after a quarter turn of a 640 x 480
/// frame.
fn jpeg_round_trip(image: &mut [f32], width: usize, quality: u8) {
    let tables = [scaled(&LUMA_Q, quality), scaled(&CHROMA_Q, quality)];
    let basis = dct_basis();
    image.par_chunks_mut(width * 3 * 8).for_each(|strip| {
        let rows = strip.len() / (width * 3);
        for bx in (0..width).step_by(8) {
            let cols = (width - bx).min(8);
            // Y, Cb, Cr planes of the block (edges repeat the last pixel).
            let mut planes = [[0f32; 64]; 3];
            for y in 0..8 {
                for x in 0..8 {
                    let at = ((y.min(rows - 1)) * width + bx + x.min(cols - 1)) * 3;
                    let (r, g, b) = (strip[at], strip[at + 1], strip[at + 2]);
                    planes[0][y * 8 + x] = 0.299 * r + 0.587 * g + 0.114 * b - 128.0;
                    planes[1][y * 8 + x] = -0.168_736 * r - 0.331_264 * g + 0.5 * b;
                    planes[2][y * 8 + x] = 0.5 * r - 0.418_688 * g - 0.081_312 * b;
                }
            }
            for (p, plane) in planes.iter_mut().enumerate() {
                let table = &tables[p.min(1)];
                let coefficients = transform(plane, &basis, false);
                let quantised: [f32; 64] =
                    std::array::from_fn(|i| (coefficients[i] / table[i]).round() * table[i]);
                *plane = transform(&quantised, &basis, true);
            }
            for y in 0..rows.min(8) {
                for x in 0..cols {
                    let i = y * 8 + x;
                    let (l, cb, cr) = (planes[0][i] + 128.0, planes[1][i], planes[2][i]);
                    let at = (y * width + bx + x) * 3;
                    strip[at] = l + 1.402 * cr;
                    strip[at + 1] = l - 0.344_136 * cb - 0.714_136 * cr;
                    strip[at + 2] = l + 1.772 * cb;
                }
            }
        }
    });
}

/// The 2-D DCT of an 8 x 8 block (`inverse`: its inverse), row-major.
fn transform(block: &[f32; 64], basis: &[[f32; 8]; 8], inverse: bool) -> [f32; 64] {
    let b = |k: usize, n: usize| if inverse { basis[n][k] } else { basis[k][n] };
    let mut rows = [0f32; 64];
    for y in 0..8 {
        for k in 0..8 {
            rows[y * 8 + k] = (0..8).map(|n| b(k, n) * block[y * 8 + n]).sum();
        }
    }
    let mut out = [0f32; 64];
    for x in 0..8 {
        for k in 0..8 {
            out[k * 8 + x] = (0..8).map(|n| b(k, n) * rows[n * 8 + x]).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn test_image(width: usize, height: usize) -> Vec<u8> {
        (0..width * height * 3)
            .map(|i| ((i / 3 % width) * 255 / width) as u8 ^ ((i % 3) as u8 * 40))
            .collect()
    }

    #[test]
    fn no_effects_leave_the_image_alone_and_effects_are_deterministic() {
        let (w, h) = (64, 48);
        let original = test_image(w, h);
        let mut same = original.clone();
        CameraEffects::NONE.apply(&mut same, w, h, 3);
        assert_eq!(same, original);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let effects = CameraEffects {
            jpeg_quality: Some(40),
            blur_sigma: 1.0,
            noise_sigma: 3.0,
            ..CameraEffects::random(&mut rng)
        };
        let (mut a, mut b) = (original.clone(), original.clone());
        effects.apply(&mut a, w, h, 9);
        effects.apply(&mut b, w, h, 9);
        assert_eq!(a, b);
        assert_ne!(a, original);
        // Changed, not destroyed: the mean level stays close.
        let mean = |x: &[u8]| x.iter().map(|&c| c as f64).sum::<f64>() / x.len() as f64;
        assert!((mean(&a) - mean(&original)).abs() < 25.0);
    }

    #[test]
    fn a_high_quality_jpeg_round_trip_is_nearly_lossless() {
        let (w, h) = (40, 24);
        let original: Vec<f32> = test_image(w, h).iter().map(|&c| c as f32).collect();
        let mut image = original.clone();
        jpeg_round_trip(&mut image, w, 100);
        let worst = image
            .iter()
            .zip(&original)
            .map(|(a, b)| (a - b).abs())
            .fold(0f32, f32::max);
        assert!(worst < 6.0, "{worst}");
        let mut rough = original.clone();
        jpeg_round_trip(&mut rough, w, 10);
        let error: f32 = rough
            .iter()
            .zip(&original)
            .map(|(a, b)| (a - b).abs())
            .sum();
        assert!(error / original.len() as f32 > 1.0);
    }
}
