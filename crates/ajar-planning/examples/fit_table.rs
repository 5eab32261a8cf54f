//! Refits the base-pose table for doors, the authors' way (data-driven): for each door type, the
//! handle-frame offset whose plans reach all ten waypoints in a row most often, on seeded cases
//! outside the benchmark set (seeds 100,000+).
//!
//! `cargo run --release -p ajar-planning --example fit_table` (about a minute on two cores).

use ajar_core::ArticulationKind;
use ajar_planning::{plan, PlanSettings};
use ajar_robot::StretchModel;

fn main() -> ajar_core::Result<()> {
    let model = StretchModel::builtin();
    let cases = ajar_planning::bench_cases(100_000, 240);
    for kind in [ArticulationKind::LeftHinged, ArticulationKind::RightHinged] {
        let doors: Vec<_> = cases
            .iter()
            .filter(|c| c.articulation.kind == kind)
            .collect();
        // A grid around the authors' offset, 0.1 m apart.
        let (lateral0, out0) = ajar_planning::authors_table_offset(kind)?;
        let mut scored = Vec::new();
        for lateral in (-4..=6).map(|k| lateral0 + k as f64 * 0.1) {
            for out in (-1..=5).map(|k| out0 + k as f64 * 0.1) {
                let mut all_ten = 0;
                for case in &doors {
                    let nav = ajar_planning::base_pose_at(&case.articulation, lateral, out, 0.0)?;
                    let settings = PlanSettings {
                        fixed_navigation: Some(nav),
                        ..PlanSettings::default()
                    };
                    let p = plan(&model, &case.articulation, &case.scene, &settings)?;
                    all_ten += usize::from(p.executable_count == p.waypoints.len());
                }
                scored.push((all_ten, lateral, out));
            }
        }
        scored.sort_by_key(|s| std::cmp::Reverse(s.0));
        let authors = scored
            .iter()
            .find(|s| (s.1 - lateral0).abs() < 1e-9 && (s.2 - out0).abs() < 1e-9)
            .map_or(0, |s| s.0);
        println!(
            "{kind:?}: {} cases; best (all ten, lateral, out): {:?}; the authors' ({lateral0}, {out0}): {authors}",
            doors.len(),
            &scored[..5.min(scored.len())]
        );
    }
    Ok(())
}
