//! 2-D detections and the file they come in.
//!
//! The detections file is the simulator's `labels.json` or a detector's output in the same
//! shape: `{"objects": [{"kind", "handle_px": [u, v], "handle_orientation", "mask_rle", "score"?},
//! ...]}`. Other fields (the simulator's ground truth) are ignored here.

use serde::Deserialize;

use ajar_core::{decode_rle, CocoRle};
use ajar_core::{ArticulationKind, Error, HandleOrientation, Result};

/// One detected front, in raw image pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Articulation type.
    pub kind: ArticulationKind,
    /// Row-major instance mask of the image size.
    pub mask: Vec<bool>,
    /// Handle keypoint (u, v).
    pub handle_px: [f64; 2],
    /// Handle orientation.
    pub handle_orientation: HandleOrientation,
    /// Confidence in [0, 1] (1 for ground truth).
    pub score: f64,
    /// An id carried through from the file, if any.
    pub id: Option<String>,
}

#[derive(Deserialize)]
struct Entry {
    #[serde(default)]
    id: Option<String>,
    kind: ArticulationKind,
    handle_px: [f64; 2],
    handle_orientation: HandleOrientation,
    mask_rle: CocoRle,
    #[serde(default)]
    score: Option<f64>,
}

#[derive(Deserialize)]
struct File {
    objects: Vec<Entry>,
}

/// Whether the handle keypoint lies inside a `width` x `height` image (the authors skip
/// detections whose keypoint does not; so does `ajar perceive`, and lifting refuses them).
pub fn keypoint_inside(detection: &Detection, width: usize, height: usize) -> bool {
    let [u, v] = detection.handle_px;
    u >= 0.0 && v >= 0.0 && u <= width as f64 - 1.0 && v <= height as f64 - 1.0
}

/// The most detections a labels or detections file may hold for one frame.
pub const MAX_DETECTIONS: usize = 1_000;

/// Reads detections for a `width` x `height` image; `source` names the file in errors. A
/// keypoint outside the image is kept (see [`keypoint_inside`]); a mask of the wrong size, a
/// broken RLE or a score outside [0, 1] is an error.
pub fn read_detections(
    text: &str,
    width: usize,
    height: usize,
    source: &str,
) -> Result<Vec<Detection>> {
    let file: File =
        serde_json::from_str(text).map_err(|e| Error::invalid(source, e.to_string()))?;
    // Each detection decodes to a full-frame mask (300 KB at 640x480): 20,000 of them would
    // take 6 GB. A frame holds tens of fronts; past this cap a file is broken.
    if file.objects.len() > MAX_DETECTIONS {
        return Err(Error::invalid(
            source,
            format!(
                "{} objects, more than the {MAX_DETECTIONS} a frame's detections may have",
                file.objects.len()
            ),
        ));
    }
    if file.objects.len().saturating_mul(width * height) > ajar_core::MAX_MASK_PIXELS {
        return Err(Error::invalid(
            source,
            format!(
                "{} full-frame masks of {width}x{height} px, more than the {} mask pixels a file may decode to",
                file.objects.len(),
                ajar_core::MAX_MASK_PIXELS
            ),
        ));
    }
    let mut out = Vec::with_capacity(file.objects.len());
    for (i, entry) in file.objects.into_iter().enumerate() {
        let at = format!("{source}: objects[{i}]");
        if entry.mask_rle.size != [height, width] {
            return Err(Error::invalid(
                format!("{at}.mask_rle"),
                format!(
                    "mask is {}x{}, the image is {width}x{height}",
                    entry.mask_rle.size[1], entry.mask_rle.size[0]
                ),
            ));
        }
        let mask = decode_rle(&entry.mask_rle, &format!("{at}.mask_rle"))?;
        let [u, v] = entry.handle_px;
        if !(u.is_finite() && v.is_finite()) {
            return Err(Error::invalid(
                format!("{at}.handle_px"),
                format!("({u}, {v}) is not a finite pixel"),
            ));
        }
        let score = entry.score.unwrap_or(1.0);
        if !(0.0..=1.0).contains(&score) {
            return Err(Error::invalid(
                format!("{at}.score"),
                format!("{score} is not in [0, 1]"),
            ));
        }
        out.push(Detection {
            kind: entry.kind,
            mask,
            handle_px: entry.handle_px,
            handle_orientation: entry.handle_orientation,
            score,
            id: entry.id,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_that_would_decode_past_the_memory_budget_are_refused_before_decoding() {
        let side = ajar_core::MAX_IMAGE_SIDE;
        let entry = format!(
            r#"{{"kind": "drawer", "handle_px": [1, 1], "handle_orientation": "horizontal",
                "mask_rle": {{"size": [{side}, {side}], "counts": [{}]}}}}"#,
            side * side
        );
        let objects = vec![entry; 17].join(",");
        let text = format!(r#"{{"objects": [{objects}]}}"#);
        let err = read_detections(&text, side, side, "big.json")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("big.json") && err.contains("mask pixels"),
            "{err}"
        );
        // Under the budget they decode (smaller frames, to keep the test quick).
        let text = format!(r#"{{"objects": [{}]}}"#, vec![entry_of(256); 17].join(","));
        assert_eq!(
            read_detections(&text, 256, 256, "ok.json").unwrap().len(),
            17
        );
    }

    fn entry_of(side: usize) -> String {
        format!(
            r#"{{"kind": "drawer", "handle_px": [1, 1], "handle_orientation": "horizontal",
                "mask_rle": {{"size": [{side}, {side}], "counts": [{}, 1]}}}}"#,
            side * side - 1
        )
    }
}
