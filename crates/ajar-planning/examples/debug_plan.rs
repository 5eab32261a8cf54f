use ajar_planning::{benchset, plan, PlanSettings};
use ajar_robot::StretchModel;
fn main() {
    let model = StretchModel::builtin();
    {
        let case = benchset::case(3);
        let col =
            ajar_planning::collision::CollisionModel::new(&model, &case.scene, &case.articulation);
        let base = ajar_core::BasePose::new(0.8, -0.7, 0.2);
        let q = ajar_robot::Configuration {
            lift: 0.3,
            arm: 0.1,
            ..Default::default()
        };
        let t = std::time::Instant::now();
        for _ in 0..1000 {
            std::hint::black_box(col.check(&model, &base, &q, 0.1, 0.02, None));
        }
        println!(
            "spheres {} check {:.1} us",
            col.sphere_count(),
            t.elapsed().as_secs_f64() * 1e3
        );
    }
    let seeds: Vec<u64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    for seed in seeds {
        let case = benchset::case(seed);
        let mut settings = PlanSettings::default();
        settings.search = false;
        let t = std::time::Instant::now();
        let p = plan(&model, &case.articulation, &case.scene, &settings).unwrap();
        println!(
            "seed {seed} {:?} {:?} h={:.2} r={:?}: reached {} in {:.3} ms nav {:?}",
            case.articulation.kind,
            case.articulation.handle_orientation,
            case.articulation.handle_position.z,
            case.articulation.radius,
            p.reached_count,
            t.elapsed().as_secs_f64() * 1e3,
            p.navigation_target
        );
        for w in &p.waypoints {
            println!("   reached {} pos {:.4} yaw {:.3} q lift {:.3} arm {:.3} yaw {:.2} base ({:.2},{:.2},{:.2}) {:?}", w.reached, w.position_residual_m, w.yaw_residual_rad, w.q.joint_lift, w.q.joint_arm, w.q.joint_wrist_yaw, w.q.base_x, w.q.base_y, w.q.base_yaw, w.reason);
        }
    }
}

#[allow(dead_code)]
fn unused() {}
