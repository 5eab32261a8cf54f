//! Drawing for overlays: anti-aliasing is not needed for reading results, clarity is.

use font8x8::UnicodeFonts;

use crate::RgbImage;

/// A line of `thickness` pixels from (x0, y0) to (x1, y1).
pub fn draw_line(
    img: &mut RgbImage,
    (x0, y0): (f64, f64),
    (x1, y1): (f64, f64),
    rgb: [u8; 3],
    thickness: usize,
) {
    if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
        return;
    }
    let steps = ((x1 - x0).abs().max((y1 - y0).abs()).ceil() as usize).clamp(1, 20_000);
    let r = thickness as i64 / 2;
    for s in 0..=steps {
        let t = s as f64 / steps as f64;
        let (x, y) = (
            (x0 + (x1 - x0) * t).round() as i64,
            (y0 + (y1 - y0) * t).round() as i64,
        );
        for dy in -r..=r {
            for dx in -r..=r {
                img.put(x + dx, y + dy, rgb);
            }
        }
    }
}

/// A closed polygon outline.
pub fn draw_polygon(img: &mut RgbImage, points: &[(f64, f64)], rgb: [u8; 3], thickness: usize) {
    for i in 0..points.len() {
        draw_line(
            img,
            points[i],
            points[(i + 1) % points.len()],
            rgb,
            thickness,
        );
    }
}

/// A filled disc.
pub fn draw_disc(img: &mut RgbImage, (cx, cy): (f64, f64), radius: f64, rgb: [u8; 3]) {
    if !(cx.is_finite() && cy.is_finite()) {
        return;
    }
    let r = radius.ceil() as i64;
    let (x0, y0) = (cx.round() as i64, cy.round() as i64);
    for dy in -r..=r {
        for dx in -r..=r {
            if ((dx * dx + dy * dy) as f64) <= radius * radius {
                img.put(x0 + dx, y0 + dy, rgb);
            }
        }
    }
}

/// Tints the pixels where `mask` is true toward `rgb` by `alpha` (0..1).
pub fn blend_mask(img: &mut RgbImage, mask: &[bool], rgb: [u8; 3], alpha: f32) {
    for (i, &on) in mask.iter().enumerate().take(img.width * img.height) {
        if on {
            for (value, &target) in img.data[3 * i..3 * i + 3].iter_mut().zip(&rgb) {
                let old = *value as f32;
                *value = (old + (target as f32 - old) * alpha).round() as u8;
            }
        }
    }
}

/// Width in pixels of `text` at `scale`.
pub fn text_width(text: &str, scale: usize) -> usize {
    text.chars().count() * 8 * scale
}

/// Writes `text` with its top-left corner at (x, y) on a dark backing box, 8x8 glyphs x `scale`.
pub fn draw_text(img: &mut RgbImage, x: i64, y: i64, text: &str, rgb: [u8; 3], scale: usize) {
    let s = scale.max(1) as i64;
    let width = text_width(text, scale) as i64;
    for dy in -1..8 * s + 1 {
        for dx in -1..width + 1 {
            img.put(x + dx, y + dy, [20, 20, 20]);
        }
    }
    for (k, ch) in text.chars().enumerate() {
        let glyph = font8x8::BASIC_FONTS
            .get(ch)
            .or_else(|| font8x8::BASIC_FONTS.get('?'))
            .unwrap_or([0; 8]);
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) != 0 {
                    for sy in 0..s {
                        for sx in 0..s {
                            img.put(
                                x + (k as i64 * 8 + col) * s + sx,
                                y + row as i64 * s + sy,
                                rgb,
                            );
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drawing_stays_inside_and_marks_pixels() {
        let mut img = RgbImage::new(20, 10);
        draw_line(&mut img, (-5.0, -5.0), (30.0, 30.0), [255, 0, 0], 3);
        draw_disc(&mut img, (18.0, 8.0), 1.0, [0, 255, 0]);
        draw_text(&mut img, 0, 0, "ab", [255, 255, 255], 1);
        draw_line(&mut img, (f64::NAN, 0.0), (1.0, 1.0), [1, 1, 1], 1);
        assert_eq!(img.get(18, 8), [0, 255, 0]);
        assert!(img.data.contains(&255));
        let mut mask = vec![false; 200];
        mask[0] = true;
        blend_mask(&mut img, &mask, [0, 0, 255], 1.0);
        assert_eq!(img.get(0, 0), [0, 0, 255]);
    }
}
