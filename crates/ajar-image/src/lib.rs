//! Images for ajar: PNG files, colour JPEGs ([`read_image_rgb8`] reads either), rotation between
//! the Stretch's raw and upright views, and drawing.
//!
//! The Stretch's head camera is mounted rolled by 90 degrees, so its raw frames (what the driver
//! publishes and what the simulator writes) have the world's up pointing to the image's left.
//! [`upright`] turns a raw W x H image into the H x W picture a person expects; [`raw_from_upright`]
//! maps pixel coordinates back. The drawing functions work on [`RgbImage`] and are enough for
//! overlays: lines, polygons, discs, translucent masks and 8x8 bitmap text.
//!
//! Not for: image processing (filters, resampling), writing JPEG, or formats other than PNG and
//! JPEG.

mod draw;
mod png_io;
mod read;

pub use draw::{blend_mask, draw_disc, draw_line, draw_polygon, draw_text, text_width};
pub use png_io::{read_png_gray16, read_png_rgb8, write_png_gray16, write_png_rgb8};
pub use read::{image_size, read_image_rgb8, MAX_SIDE};

/// A row-major RGB8 image.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbImage {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// `3 * width * height` bytes.
    pub data: Vec<u8>,
}

impl RgbImage {
    /// A black image.
    pub fn new(width: usize, height: usize) -> Self {
        Self {
            width,
            height,
            data: vec![0; 3 * width * height],
        }
    }

    /// Wraps a buffer; `None` if its length does not match.
    pub fn from_raw(width: usize, height: usize, data: Vec<u8>) -> Option<Self> {
        (data.len() == 3 * width * height).then_some(Self {
            width,
            height,
            data,
        })
    }

    /// Sets a pixel, ignoring coordinates outside the image.
    #[inline]
    pub fn put(&mut self, x: i64, y: i64, rgb: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let i = 3 * (y as usize * self.width + x as usize);
            self.data[i..i + 3].copy_from_slice(&rgb);
        }
    }

    /// Writes the image as an 8-bit RGB PNG.
    pub fn write_png(&self, path: &std::path::Path) -> ajar_core::Result<()> {
        write_png_rgb8(path, self.width, self.height, &self.data)
    }

    /// Reads a pixel.
    pub fn get(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.width + x);
        [self.data[i], self.data[i + 1], self.data[i + 2]]
    }
}

/// Rotates a raw Stretch head-camera image (W x H, up = image left) to upright (H x W), i.e. 90
/// degrees clockwise: upright (x', y') = (H - 1 - y, x).
pub fn upright<T: Copy + Default>(
    raw: &[T],
    width: usize,
    height: usize,
    channels: usize,
) -> Vec<T> {
    let mut out = vec![T::default(); raw.len()];
    for y in 0..height {
        for x in 0..width {
            let (ux, uy) = (height - 1 - y, x);
            let src = channels * (y * width + x);
            let dst = channels * (uy * height + ux);
            out[dst..dst + channels].copy_from_slice(&raw[src..src + channels]);
        }
    }
    out
}

/// Upright pixel coordinates of a raw pixel (raw image of `raw_height` rows).
pub fn upright_from_raw(x: f64, y: f64, raw_height: usize) -> (f64, f64) {
    (raw_height as f64 - 1.0 - y, x)
}

/// Raw pixel coordinates of an upright pixel (raw image of `raw_height` rows).
pub fn raw_from_upright(x: f64, y: f64, raw_height: usize) -> (f64, f64) {
    (y, raw_height as f64 - 1.0 - x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn upright_rotates_clockwise_and_coordinates_round_trip() {
        // Raw 3 x 2: values are x + 10 y.
        let raw: Vec<u8> = vec![0, 1, 2, 10, 11, 12];
        let up = upright(&raw, 3, 2, 1);
        // Upright is 2 wide, 3 tall; the raw image's left column (up in the world) becomes the top row.
        assert_eq!(up, vec![10, 0, 11, 1, 12, 2]);
        for (x, y) in [(0.0, 0.0), (2.0, 1.0), (1.5, 0.25)] {
            let (ux, uy) = upright_from_raw(x, y, 2);
            assert_eq!(raw_from_upright(ux, uy, 2), (x, y));
        }
        let (ux, uy) = upright_from_raw(2.0, 1.0, 2);
        assert_eq!(up[uy as usize * 2 + ux as usize], 12);
    }
}
