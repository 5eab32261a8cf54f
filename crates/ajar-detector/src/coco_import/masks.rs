//! Instance masks from the shapes annotation tools export: polygons rasterised at pixel
//! centres, COCO RLE (uncompressed `counts` lists and pycocotools' compressed strings), or
//! nothing (a box-only label).

use serde_json::Value;

use ajar_core::{decode_rle, CocoRle, RleCounts};
use ajar_core::{Error, Result};

/// Rasterises polygons (`[x0, y0, x1, y1, ...]` each, in pixels, (0, 0) the top-left corner of
/// the top-left pixel) into a row-major `width` x `height` mask: a pixel is set when its centre
/// lies inside some polygon by the even-odd rule (edges half-open, so two polygons sharing an
/// edge do not both take its pixels and a square of side n covers n^2 pixels).
pub(crate) fn rasterise_polygons(polygons: &[Vec<f64>], width: usize, height: usize) -> Vec<bool> {
    let mut mask = vec![false; width * height];
    let mut crossings = Vec::new();
    for poly in polygons {
        let points: Vec<(f64, f64)> = poly.chunks_exact(2).map(|p| (p[0], p[1])).collect();
        if points.len() < 3 {
            continue;
        }
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.1), hi.max(p.1))
            });
        let first = (lo - 0.5).ceil().max(0.0) as usize;
        let last = ((hi - 0.5).floor().max(-1.0) + 1.0).min(height as f64) as usize;
        for y in first..last {
            let yc = y as f64 + 0.5;
            crossings.clear();
            for (i, &(x0, y0)) in points.iter().enumerate() {
                let (x1, y1) = points[(i + 1) % points.len()];
                if (y0 <= yc) != (y1 <= yc) {
                    crossings.push(x0 + (yc - y0) * (x1 - x0) / (y1 - y0));
                }
            }
            crossings.sort_by(f64::total_cmp);
            for pair in crossings.chunks_exact(2) {
                // Pixels whose centre x + 0.5 lies in [a, b).
                let a = (pair[0] - 0.5).ceil().max(0.0);
                let b = (pair[1] - 0.5).ceil().min(width as f64);
                if b > a {
                    let row = y * width;
                    for m in &mut mask[row + a as usize..row + b as usize] {
                        *m = true;
                    }
                }
            }
        }
    }
    mask
}

/// An instance mask from a foreign `segmentation`; `Ok(None)` for box only.
pub(super) fn segmentation_mask(
    value: &Value,
    width: usize,
    height: usize,
    at: &dyn Fn(String) -> Error,
) -> Result<Option<Vec<bool>>> {
    match value {
        Value::Null => Ok(None),
        Value::Array(items) if items.is_empty() => Ok(None),
        Value::Array(items) => {
            // Polygons: a list of lists; a bare list of numbers is one polygon.
            let polygons: Vec<&Value> = if items.iter().all(Value::is_number) {
                vec![value]
            } else {
                items.iter().collect()
            };
            let mut out = Vec::with_capacity(polygons.len());
            for (p, poly) in polygons.iter().enumerate() {
                let Some(coords) = poly.as_array() else {
                    return Err(at(format!(
                        "segmentation[{p}] is not a list of coordinates"
                    )));
                };
                let coords: Option<Vec<f64>> = coords.iter().map(Value::as_f64).collect();
                let Some(coords) = coords.filter(|c| c.iter().all(|v| v.is_finite())) else {
                    return Err(at(format!("segmentation[{p}] holds a non-number")));
                };
                if coords.len() % 2 != 0 {
                    return Err(at(format!(
                        "segmentation[{p}] has an odd count of coordinates ({})",
                        coords.len()
                    )));
                }
                if coords.len() < 6 {
                    return Err(at(format!(
                        "segmentation[{p}] is a polygon of {} points; a polygon needs at least 3",
                        coords.len() / 2
                    )));
                }
                out.push(coords);
            }
            Ok(Some(rasterise_polygons(&out, width, height)))
        }
        Value::Object(_) => {
            let rle: CocoRle = serde_json::from_value(value.clone())
                .map_err(|e| at(format!("segmentation is not COCO RLE: {e}")))?;
            if rle.size != [height, width] {
                return Err(at(format!(
                    "segmentation size {:?} is not the image's [{height}, {width}]",
                    rle.size
                )));
            }
            if let RleCounts::Runs(runs) = &rle.counts {
                if runs.is_empty() {
                    return Ok(None);
                }
            }
            decode_rle(&rle, "segmentation")
                .map(Some)
                .map_err(|e| at(e.to_string()))
        }
        other => Err(at(format!(
            "segmentation {other} is neither polygons nor RLE"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(mask: &[bool]) -> usize {
        mask.iter().filter(|&&m| m).count()
    }

    #[test]
    fn polygons_rasterise_at_pixel_centres() {
        // An axis-aligned 10 x 10 square covers exactly 100 pixels, those of [10, 20)^2.
        let square = vec![10.0, 10.0, 20.0, 10.0, 20.0, 20.0, 10.0, 20.0];
        let m = rasterise_polygons(std::slice::from_ref(&square), 32, 24);
        assert_eq!(area(&m), 100);
        assert!(m[10 * 32 + 10] && m[19 * 32 + 19] && !m[20 * 32 + 20] && !m[9 * 32 + 10]);
        // The right triangle (0, 0), (10, 0), (0, 10): centres with x + y < 10, i + j <= 8,
        // 1 + 2 + ... + 9 = 45 pixels (the hypotenuse's own centres are outside, half-open).
        let m = rasterise_polygons(&[vec![0.0, 0.0, 10.0, 0.0, 0.0, 10.0]], 16, 16);
        assert_eq!(area(&m), 45);
        assert!(m[8] && !m[9] && m[8 * 16]);
        // Two polygons of one instance join; one hanging off the image is clipped to it.
        let off = vec![28.0, -5.0, 40.0, -5.0, 40.0, 2.0, 28.0, 2.0];
        let m = rasterise_polygons(&[square, off], 32, 24);
        assert_eq!(area(&m), 100 + 4 * 2);
        // A bow tie's crossing parts both count (even-odd over the outline).
        let bow = vec![0.0, 0.0, 4.0, 4.0, 4.0, 0.0, 0.0, 4.0];
        assert_eq!(area(&rasterise_polygons(&[bow], 8, 8)), 8);
    }
}
