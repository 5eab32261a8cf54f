//! Binary instance masks in COCO's run-length encoding.
//!
//! COCO RLE walks the mask column by column (Fortran order: down each column, then to the next
//! column to the right) and stores alternating run lengths, starting with a run of zeros (which may
//! be empty). This module writes and reads the uncompressed form `{"size": [h, w], "counts": [..]}`
//! that pycocotools accepts as `iscrowd` RLE, and also reads the compressed string form that
//! pycocotools writes.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// A COCO RLE mask.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CocoRle {
    /// `[height, width]`.
    pub size: [usize; 2],
    /// Run lengths, or pycocotools' compressed string.
    pub counts: RleCounts,
}

/// The two spellings of COCO run lengths.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum RleCounts {
    /// Plain run lengths.
    Runs(Vec<u32>),
    /// pycocotools' LEB128-like string.
    Compressed(String),
}

/// Encodes a row-major mask of `width` x `height`.
pub fn encode_rle(mask: &[bool], width: usize, height: usize) -> CocoRle {
    let mut counts = Vec::new();
    let mut current = false;
    let mut run = 0u32;
    for x in 0..width {
        for y in 0..height {
            let value = mask[y * width + x];
            if value != current {
                counts.push(run);
                run = 0;
                current = value;
            }
            run += 1;
        }
    }
    counts.push(run);
    CocoRle {
        size: [height, width],
        counts: RleCounts::Runs(counts),
    }
}

/// Decodes pycocotools' compressed counts string.
fn decompress(text: &str, input: &str) -> Result<Vec<u32>> {
    let bytes = text.as_bytes();
    let mut counts: Vec<u32> = Vec::new();
    let mut p = 0;
    while p < bytes.len() {
        let mut x: i64 = 0;
        let mut k = 0;
        loop {
            let Some(&b) = bytes.get(p) else {
                return Err(Error::invalid(input, "compressed RLE ends inside a number"));
            };
            if !(48..48 + 64).contains(&b) {
                return Err(Error::invalid(
                    input,
                    format!("byte {b} is not valid in a compressed RLE"),
                ));
            }
            let c = (b - 48) as i64;
            x |= (c & 0x1f) << (5 * k);
            let more = c & 0x20 != 0;
            p += 1;
            k += 1;
            if !more {
                if c & 0x10 != 0 {
                    x |= -1i64 << (5 * k);
                }
                break;
            }
            if k > 12 {
                return Err(Error::invalid(input, "compressed RLE number too long"));
            }
        }
        if counts.len() > 2 {
            x += counts[counts.len() - 2] as i64;
        }
        let value = u32::try_from(x)
            .map_err(|_| Error::invalid(input, "compressed RLE has a negative run"))?;
        counts.push(value);
    }
    Ok(counts)
}

/// The largest image (and so mask) side ajar reads, in pixels: a 8192x8192 RGB image is 200 MB
/// decoded; a header claiming more is refused before anything is allocated.
pub const MAX_IMAGE_SIDE: usize = 8192;

/// The most mask pixels one file may decode to at once (its masks times their size): 1 GB of
/// masks. 1,000 detections on a 640x480 frame are 0.3 G; on an 8192x8192 one, 16 fit.
pub const MAX_MASK_PIXELS: usize = 1 << 30;

/// The runs of `rle`, checked: its sides within [`MAX_IMAGE_SIDE`], and the runs covering
/// the mask exactly. Returns the runs with the mask's width and height.
fn checked_runs(rle: &CocoRle, input: &str) -> Result<(Vec<u32>, usize, usize)> {
    let [height, width] = rle.size;
    if width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
        return Err(Error::invalid(
            input,
            format!(
                "the mask is {width}x{height}, over the limit of {MAX_IMAGE_SIDE} px on a side"
            ),
        ));
    }
    let counts = match &rle.counts {
        RleCounts::Runs(runs) => runs.clone(),
        RleCounts::Compressed(text) => decompress(text, input)?,
    };
    let total: u64 = counts.iter().map(|&c| c as u64).sum();
    if total != (width * height) as u64 {
        return Err(Error::invalid(
            input,
            format!(
                "runs cover {total} pixels, the {width}x{height} mask has {}",
                width * height
            ),
        ));
    }
    Ok((counts, width, height))
}

/// Decodes to a row-major mask, checking that the runs fill the image exactly.
pub fn decode_rle(rle: &CocoRle, input: &str) -> Result<Vec<bool>> {
    let (counts, width, height) = checked_runs(rle, input)?;
    let mut mask = vec![false; width * height];
    // Runs go down the columns (COCO's column-major order) and alternate background,
    // foreground; only foreground runs are written, a column piece at a time.
    let mut index = 0usize;
    for (k, &run) in counts.iter().enumerate() {
        let run = run as usize;
        if k % 2 == 1 {
            let mut left = run;
            let mut at = index;
            while left > 0 {
                let (x, y0) = (at / height, at % height);
                let piece = left.min(height - y0);
                for y in y0..y0 + piece {
                    mask[y * width + x] = true;
                }
                at += piece;
                left -= piece;
            }
        }
        index += run;
    }
    Ok(mask)
}

/// The foreground pixels of `rle` (the mask's area), with the checks of [`decode_rle`] but
/// without decoding the mask.
pub fn rle_area(rle: &CocoRle, input: &str) -> Result<usize> {
    let (counts, _, _) = checked_runs(rle, input)?;
    Ok(counts.iter().skip(1).step_by(2).map(|&c| c as usize).sum())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_mask_past_the_side_limit_is_refused_before_it_is_allocated() {
        let rle = CocoRle {
            size: [100_000, 100_000],
            counts: RleCounts::Runs(vec![4_000_000_000, 4_000_000_000, 2_000_000_000]),
        };
        let err = decode_rle(&rle, "labels.json").unwrap_err().to_string();
        assert!(err.contains("labels.json") && err.contains("8192"), "{err}");
    }

    #[test]
    fn known_encoding_is_column_major_starting_with_zeros() {
        // 2 x 3 (h = 2, w = 3), row-major:
        // 1 0 0
        // 1 1 0
        // Column by column: 1 1 | 0 1 | 0 0 -> runs 0 zeros, 2 ones, 1 zero, 1 one, 2 zeros.
        let mask = [true, false, false, true, true, false];
        let rle = encode_rle(&mask, 3, 2);
        assert_eq!(rle.size, [2, 3]);
        assert_eq!(rle.counts, RleCounts::Runs(vec![0, 2, 1, 1, 2]));
        assert_eq!(decode_rle(&rle, "m").unwrap(), mask);
    }

    #[test]
    fn compressed_strings_from_pycocotools_decode() {
        // pycocotools' string for runs [0, 2, 1, 1, 2]: runs after the second are stored as the
        // difference to the run two before (1 - 2 = -1 -> 'O'), five bits per character.
        let rle = CocoRle {
            size: [2, 3],
            counts: RleCounts::Compressed("021O1".into()),
        };
        assert_eq!(
            decode_rle(&rle, "m").unwrap(),
            [true, false, false, true, true, false]
        );
        let bad = CocoRle {
            size: [2, 3],
            counts: RleCounts::Runs(vec![1, 2]),
        };
        assert!(decode_rle(&bad, "labels.json")
            .unwrap_err()
            .to_string()
            .contains("cover 3 pixels"));
        assert!(rle_area(&bad, "labels.json")
            .unwrap_err()
            .to_string()
            .contains("cover 3 pixels"));
    }

    proptest! {
        #[test]
        fn rle_round_trips(bits in proptest::collection::vec(proptest::bool::ANY, 1..200), width in 1usize..20) {
            let height = bits.len().div_ceil(width);
            let mut mask = bits.clone();
            mask.resize(width * height, false);
            let rle = encode_rle(&mask, width, height);
            prop_assert_eq!(rle_area(&rle, "m").unwrap(), mask.iter().filter(|&&m| m).count());
            prop_assert_eq!(decode_rle(&rle, "m").unwrap(), mask);
        }
    }
}
