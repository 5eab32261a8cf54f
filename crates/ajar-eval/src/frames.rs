//! What an episode's camera saw, written for people: each frame of the attempt (upright, half
//! size), a thumbnail strip (before navigation, pre-grasp, end) for the report, and a page that
//! shows them with the episode's record.

use std::path::Path;

use anyhow::{Context, Result};

use ajar_core::RgbdFrame;
use ajar_image::{draw_text, upright, RgbImage};

use crate::episode::EpisodeRecord;

/// How much of the camera a run keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum FrameKeeping {
    /// Every frame at half size, the strip and a page per episode.
    All,
    /// The strip only.
    Strip,
    /// Nothing (the report shows no thumbnails).
    None,
}

/// The labelled frames of the strip, in order, and what the strip calls them.
pub(crate) const STRIP: [(&str, &str); 3] = [
    ("before navigation", "start"),
    ("pre-grasp", "pre-grasp"),
    ("end", "end"),
];
/// Width of one strip panel (px, upright).
const PANEL_W: usize = 120;

/// A frame upright and shrunk `factor` times by averaging blocks of pixels.
pub(crate) fn shrink(frame: &RgbdFrame, factor: usize) -> RgbImage {
    let (w, h) = (
        frame.intrinsics.width as usize,
        frame.intrinsics.height as usize,
    );
    // Upright: `h` wide, `w` tall.
    let up = upright(&frame.rgb, w, h, 3);
    let (uw, uh) = (h, w);
    let f = factor.max(1);
    let (ow, oh) = (uw / f, uh / f);
    let mut out = RgbImage::new(ow, oh);
    for y in 0..oh {
        for x in 0..ow {
            let mut sum = [0u32; 3];
            for dy in 0..f {
                for dx in 0..f {
                    let i = ((y * f + dy) * uw + x * f + dx) * 3;
                    for c in 0..3 {
                        sum[c] += u32::from(up[i + c]);
                    }
                }
            }
            let n = (f * f) as u32;
            out.put(x as i64, y as i64, sum.map(|s| ((s + n / 2) / n) as u8));
        }
    }
    out
}

fn file_name(label: &str) -> String {
    label.replace([' ', '-'], "_") + ".png"
}

/// Writes `frames` (label, frame) for `record` into `dir` as `keeping` asks.
pub(crate) fn write_episode_frames(
    dir: &Path,
    record: &EpisodeRecord,
    frames: &[(String, RgbdFrame)],
    keeping: FrameKeeping,
) -> Result<()> {
    if keeping == FrameKeeping::None {
        return Ok(());
    }
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let find = |label: &str| frames.iter().find(|(l, _)| l == label).map(|(_, f)| f);
    let panels: Vec<Option<&RgbdFrame>> = STRIP
        .iter()
        .map(|(label, _)| match *label {
            "end" => frames.last().map(|(_, f)| f),
            other => find(other),
        })
        .collect();
    let first = frames.first().map(|(_, f)| f);
    let factor = first.map_or(4, |f| (f.intrinsics.height as usize / PANEL_W).max(1));
    let panel_h = first.map_or(160, |f| f.intrinsics.width as usize / factor);
    let mut strip = RgbImage::new(PANEL_W * STRIP.len(), panel_h);
    for (k, ((_, label), panel)) in STRIP.iter().zip(&panels).enumerate() {
        let x0 = k * PANEL_W;
        match panel {
            Some(frame) => {
                let small = shrink(frame, factor);
                for y in 0..small.height.min(panel_h) {
                    for x in 0..small.width.min(PANEL_W) {
                        strip.put((x0 + x) as i64, y as i64, small.get(x, y));
                    }
                }
            }
            None => {
                for y in 0..panel_h {
                    for x in 0..PANEL_W {
                        strip.put((x0 + x) as i64, y as i64, [90, 90, 90]);
                    }
                }
                draw_text(
                    &mut strip,
                    x0 as i64 + 4,
                    panel_h as i64 / 2,
                    "not reached",
                    [230, 230, 230],
                    1,
                );
            }
        }
        draw_text(&mut strip, x0 as i64 + 2, 2, label, [240, 240, 200], 1);
    }
    let verdict = if record.success { "opened" } else { "failed" };
    let colour = if record.success {
        [140, 240, 140]
    } else {
        [250, 150, 140]
    };
    draw_text(&mut strip, 2, panel_h as i64 - 11, verdict, colour, 1);
    strip.write_png(&dir.join("strip.png"))?;
    if keeping == FrameKeeping::Strip {
        return Ok(());
    }
    let mut figures = String::new();
    for (label, frame) in frames {
        let name = file_name(label);
        shrink(frame, 2).write_png(&dir.join(&name))?;
        figures += &format!(
            "<figure><img src=\"{name}\" width=\"240\"><figcaption>{}</figcaption></figure>",
            crate::report::escape(label)
        );
    }
    let json = serde_json::to_string_pretty(record)?;
    let page = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>{id}</title>\
         <style>body{{font-family:sans-serif;margin:2em}} figure{{display:inline-block;margin:0.4em}} pre{{background:#f4f4f4;padding:1em}}</style></head><body>\
         <p><a href=\"../../report.html\">back to the report</a></p>\
         <h1>{id}: {verdict}</h1><p>{}</p><h2>The head camera</h2>{figures}<h2>The record</h2><pre>{}</pre></body></html>\n",
        crate::report::escape(&crate::report::outcome(record)),
        crate::report::escape(&json),
        id = crate::report::escape(&record.id),
    );
    ajar_core::write_atomic(&dir.join("index.html"), page)?;
    Ok(())
}
