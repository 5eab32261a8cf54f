//! A 10-waypoint whole-body plan with collision checking, ours and the authors' recipe, on the
//! first cases of the benchmark set.

use std::hint::black_box;

use ajar_planning::{benchset, plan, PlanSettings, Solver};
use ajar_robot::StretchModel;
use criterion::{criterion_group, criterion_main, Criterion};

fn planning(c: &mut Criterion) {
    let model = StretchModel::builtin();
    let cases = benchset::cases(0, 64);
    for solver in [Solver::Ajar, Solver::Baseline] {
        let settings = PlanSettings {
            solver,
            ..PlanSettings::default()
        };
        let mut i = 0;
        c.bench_function(&format!("plan/{solver:?}").to_lowercase(), |b| {
            b.iter(|| {
                let case = &cases[i % cases.len()];
                i += 1;
                black_box(
                    plan(&model, &case.articulation, &case.scene, &settings)
                        .expect("benchmark cases are valid"),
                )
            })
        });
    }
}

criterion_group!(benches, planning);
criterion_main!(benches);
