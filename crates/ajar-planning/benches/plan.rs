//! A 10-waypoint whole-body plan with collision checking from the table's base pose (no search),
//! ours and the authors' recipe, for a drawer and for a door of the benchmark set. `ajar bench
//! plan` reports the distribution over the whole set, search included.
// criterion_group! defines a public function that cannot carry a doc comment.
#![allow(missing_docs)]

use std::hint::black_box;

use ajar_planning::{plan, PlanSettings, Solver};
use ajar_robot::StretchModel;
use criterion::{criterion_group, criterion_main, Criterion};

fn planning(c: &mut Criterion) {
    let model = StretchModel::builtin();
    // Case 0 is a drawer, case 2 a right-hinged door; both reach 10 of 10 from the table pose.
    for (name, seed) in [("drawer", 0u64), ("door", 2)] {
        let case = ajar_planning::bench_case(seed);
        for solver in [Solver::SeqIkCollisionAware, Solver::Baseline] {
            let settings = PlanSettings {
                solver,
                search: false,
                ..PlanSettings::default()
            };
            let id = format!("plan/{name}/{}", solver.title()).to_lowercase();
            c.bench_function(&id, |b| {
                b.iter(|| {
                    black_box(
                        plan(&model, &case.articulation, &case.scene, &settings)
                            .expect("benchmark cases are valid"),
                    )
                })
            });
        }
    }
}

criterion_group!(benches, planning);
criterion_main!(benches);
