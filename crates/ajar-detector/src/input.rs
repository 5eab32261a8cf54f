//! From an upright RGB image of any size to the network's input tensor, and back.
//!
//! The image is scaled (area-averaged bilinear samples) so that its longer side is the
//! configured `input_long_side`, optionally mirrored, placed at an offset on a canvas whose
//! sides are multiples of 32 (zeros elsewhere) and normalised. [`ViewTransform`] records that
//! map, so boxes, keypoints and masks travel between image pixels and network-input pixels.

/// `input = mirror(image) * scale + offset`, in continuous pixel coordinates (pixel `i` covers
/// `[i, i + 1)`); `mirror(x) = width - x` when `flip`, else `x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewTransform {
    /// Input pixels per image pixel.
    pub scale: f32,
    /// Where the image's origin lands on the canvas (input pixels).
    pub offset: [f32; 2],
    /// Mirrored left-right before scaling.
    pub flip: bool,
    /// The image's width (for the mirror).
    pub image_width: f32,
}

impl ViewTransform {
    /// Image pixel to input pixel.
    pub fn to_input(self, [x, y]: [f32; 2]) -> [f32; 2] {
        let x = if self.flip { self.image_width - x } else { x };
        [
            x * self.scale + self.offset[0],
            y * self.scale + self.offset[1],
        ]
    }

    /// Input pixel to image pixel.
    pub fn to_image(self, [x, y]: [f32; 2]) -> [f32; 2] {
        let (x, y) = (
            (x - self.offset[0]) / self.scale,
            (y - self.offset[1]) / self.scale,
        );
        [if self.flip { self.image_width - x } else { x }, y]
    }

    /// An image box `[x0, y0, x1, y1]` on the input canvas (corners re-sorted after a flip).
    pub fn box_to_input(&self, b: [f32; 4]) -> [f32; 4] {
        sorted_box(self.to_input([b[0], b[1]]), self.to_input([b[2], b[3]]))
    }

    /// An input box back in image pixels.
    pub fn box_to_image(&self, b: [f32; 4]) -> [f32; 4] {
        sorted_box(self.to_image([b[0], b[1]]), self.to_image([b[2], b[3]]))
    }
}

/// The box with corners `a` and `c`, in whichever order.
fn sorted_box(a: [f32; 2], c: [f32; 2]) -> [f32; 4] {
    [
        a[0].min(c[0]),
        a[1].min(c[1]),
        a[0].max(c[0]),
        a[1].max(c[1]),
    ]
}

/// Rounds up to a multiple of 32.
pub(crate) fn canvas_side(v: usize) -> usize {
    v.div_ceil(32) * 32
}

/// The scale that brings a `width x height` image's longer side to `long_side`.
pub(crate) fn fit_scale(width: usize, height: usize, long_side: usize) -> f32 {
    long_side as f32 / width.max(height) as f32
}

/// How [0, 1] pixel values become the network's input: `(value - mean) / spread`, the same for
/// every channel (see [`crate::config::Backbone::input_normalisation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normalisation {
    /// Subtracted.
    pub mean: f32,
    /// Divides.
    pub spread: f32,
}

/// Colour changes applied while sampling (identity: gain 1, bias 0, saturation 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ColourJitter {
    /// Multiplies every channel.
    pub gain: f32,
    /// Added to every channel (0-1 units).
    pub bias: f32,
    /// 0 grey, 1 unchanged.
    pub saturation: f32,
}

impl Default for ColourJitter {
    fn default() -> Self {
        Self {
            gain: 1.0,
            bias: 0.0,
            saturation: 1.0,
        }
    }
}

/// Renders a `width x height` RGB8 image onto a `canvas_w x canvas_h` normalised `3 x h x w`
/// canvas through `view`; canvas pixels outside the image are zero (the mean colour).
pub(crate) fn render_input(
    rgb: &[u8],
    (width, height): (usize, usize),
    view: &ViewTransform,
    (canvas_w, canvas_h): (usize, usize),
    colour: ColourJitter,
    normalisation: Normalisation,
) -> Vec<f32> {
    let Normalisation { mean, spread } = normalisation;
    let plane = canvas_w * canvas_h;
    let mut out = vec![0.0f32; 3 * plane];
    // Samples per axis so that downscaling averages the pixels it covers.
    let taps = (1.0 / view.scale).ceil().max(1.0) as usize;
    let fetch = |x: f32, y: f32, c: usize| -> f32 {
        // Bilinear at continuous coordinates (pixel centres at i + 0.5), clamped to the edge.
        let (fx, fy) = (
            (x - 0.5).clamp(0.0, width as f32 - 1.0),
            (y - 0.5).clamp(0.0, height as f32 - 1.0),
        );
        let (x0, y0) = (fx.floor() as usize, fy.floor() as usize);
        let (x1, y1) = ((x0 + 1).min(width - 1), (y0 + 1).min(height - 1));
        let (lx, ly) = (fx - x0 as f32, fy - y0 as f32);
        let at = |xx: usize, yy: usize| rgb[(yy * width + xx) * 3 + c] as f32;
        (1.0 - ly) * ((1.0 - lx) * at(x0, y0) + lx * at(x1, y0))
            + ly * ((1.0 - lx) * at(x0, y1) + lx * at(x1, y1))
    };
    for row in 0..canvas_h {
        for col in 0..canvas_w {
            let mut sum = [0.0f32; 3];
            let mut inside = false;
            for ty in 0..taps {
                for tx in 0..taps {
                    let px = col as f32 + (tx as f32 + 0.5) / taps as f32;
                    let py = row as f32 + (ty as f32 + 0.5) / taps as f32;
                    let [x, y] = view.to_image([px, py]);
                    if x < 0.0 || y < 0.0 || x >= width as f32 || y >= height as f32 {
                        continue;
                    }
                    inside = true;
                    for (c, s) in sum.iter_mut().enumerate() {
                        *s += fetch(x, y, c);
                    }
                }
            }
            if !inside {
                continue;
            }
            let n = (taps * taps) as f32;
            let v = sum.map(|s| s / n / 255.0);
            let grey = (v[0] + v[1] + v[2]) / 3.0;
            for c in 0..3 {
                let jittered =
                    (grey + (v[c] - grey) * colour.saturation) * colour.gain + colour.bias;
                out[c * plane + row * canvas_w + col] = (jittered.clamp(0.0, 1.0) - mean) / spread;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transforms_invert_each_other() {
        let view = ViewTransform {
            scale: 0.5,
            offset: [3.0, -2.0],
            flip: true,
            image_width: 480.0,
        };
        let p = [100.0, 200.0];
        let q = view.to_image(view.to_input(p));
        assert!((q[0] - p[0]).abs() < 1e-4 && (q[1] - p[1]).abs() < 1e-4);
        assert_eq!(view.to_input([0.0, 0.0]), [243.0, -2.0]);
        let b = view.box_to_input([0.0, 0.0, 10.0, 10.0]);
        assert_eq!(b, [238.0, -2.0, 243.0, 3.0]);
    }

    #[test]
    fn halving_averages_pixels_and_pads_with_zero() {
        // 4x2 image: left half black, right half white.
        let mut rgb = vec![0u8; 4 * 2 * 3];
        for y in 0..2 {
            for x in 2..4 {
                for c in 0..3 {
                    rgb[(y * 4 + x) * 3 + c] = 255;
                }
            }
        }
        let view = ViewTransform {
            scale: 0.5,
            offset: [0.0, 0.0],
            flip: false,
            image_width: 4.0,
        };
        let n = Normalisation {
            mean: 0.45,
            spread: 0.25,
        };
        let out = render_input(&rgb, (4, 2), &view, (3, 2), ColourJitter::default(), n);
        let black = (0.0 - n.mean) / n.spread;
        let white = (1.0 - n.mean) / n.spread;
        assert!((out[0] - black).abs() < 1e-5, "{out:?}");
        assert!((out[1] - white).abs() < 1e-5, "{out:?}");
        // Outside the image (column 2, row 1) stays zero.
        assert_eq!(out[2], 0.0);
        assert_eq!(out[3 + 2], 0.0);
        assert_eq!(canvas_side(240), 256);
        assert_eq!(fit_scale(480, 640, 320), 0.5);
    }
}
