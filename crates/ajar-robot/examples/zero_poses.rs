fn main() {
    let m = ajar_robot::StretchModel::builtin();
    let q = ajar_robot::Configuration::default();
    for (n, p) in m.link_poses(&q) {
        let t = p.translation.vector;
        let (r, pi, y) = p.rotation.euler_angles();
        println!(
            "{n:32} {:8.4} {:8.4} {:8.4}   rpy {:6.3} {:6.3} {:6.3}",
            t.x, t.y, t.z, r, pi, y
        );
    }
}
