//! Furnishings among the distractors (`furniture.rs`): kitchen appliances, beds, sofas,
//! tables with chairs, bookcases, radiators, bins and boxes, in their item frames.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::furniture::{mat, Parts};
use super::randomise::{fabric, metal, paint, wood_any};
use crate::scene::{Material, MaterialKind};

pub(super) fn appliance_material(rng: &mut ChaCha8Rng) -> Material {
    match rng.random_range(0..3) {
        0 => mat(MaterialKind::Metal, [0.7, 0.71, 0.72]),
        1 => mat(MaterialKind::Lacquer, [0.9, 0.9, 0.89]),
        _ => mat(MaterialKind::Lacquer, [0.06, 0.06, 0.07]),
    }
}

pub(super) fn fridge(rng: &mut ChaCha8Rng) -> Parts {
    let w = if rng.random_bool(0.25) {
        rng.random_range(0.85..0.95)
    } else {
        rng.random_range(0.55..0.7)
    };
    let (d, h) = (rng.random_range(0.6..0.72), rng.random_range(1.7..1.95));
    let mut p = Parts::new("fridge", w, d + 0.08);
    let body = appliance_material(rng);
    p.block([d / 2.0, 0.0, h / 2.0], [d, w, h], body);
    let handle = if rng.random_bool(0.5) {
        metal(rng)
    } else {
        body
    };
    let split = rng.random_range(0.55..0.7) * h;
    let double = w > 0.8;
    for (z0, z1) in [(0.02, split - 0.01), (split + 0.01, h - 0.01)] {
        let leaves: &[(f64, f64)] = if double {
            &[(-1.0, 0.5), (1.0, 0.5)]
        } else {
            &[(1.0, 1.0)]
        };
        for &(side, share) in leaves {
            let lw = w * share - 0.01;
            let yc = if double { side * w / 4.0 } else { 0.0 };
            p.block([d + 0.02, yc, (z0 + z1) / 2.0], [0.04, lw, z1 - z0], body);
            let y = yc - side * (lw / 2.0 - 0.05);
            let (a, b) = (z0 + 0.1, (z1 - 0.1).min(z0 + 0.9));
            p.rod([d + 0.07, y, a], [d + 0.07, y, b], 0.012, handle);
            for z in [a + 0.03, b - 0.03] {
                p.rod([d + 0.04, y, z], [d + 0.07, y, z], 0.008, handle);
            }
        }
    }
    p
}

pub(super) fn appliance(rng: &mut ChaCha8Rng) -> Parts {
    let (w, d, h) = (
        rng.random_range(0.58..0.62),
        0.6,
        rng.random_range(0.82..0.88),
    );
    let mut p = Parts::new("appliance", w + 0.02, d + 0.06);
    p.low = true;
    let body = appliance_material(rng);
    p.block([d / 2.0, 0.0, h / 2.0], [d, w, h], body);
    // A control strip on top, the door below.
    p.block(
        [d + 0.015, 0.0, h - 0.06],
        [0.03, w, 0.1],
        if rng.random_bool(0.5) {
            paint([0.05; 3])
        } else {
            body
        },
    );
    p.block(
        [d + 0.015, 0.0, (h - 0.12) / 2.0 + 0.08],
        [0.03, w - 0.01, h - 0.2],
        body,
    );
    if rng.random_bool(0.5) {
        // An oven: a dark window in the door.
        p.block(
            [d + 0.031, 0.0, (h - 0.12) / 2.0 + 0.05],
            [0.002, w * 0.7, (h - 0.2) * 0.5],
            mat(MaterialKind::Glass, [0.12; 3]),
        );
    }
    let handle = metal(rng);
    let zh = h - 0.17;
    p.rod(
        [d + 0.06, -w * 0.4, zh],
        [d + 0.06, w * 0.4, zh],
        0.011,
        handle,
    );
    for y in [-w * 0.37, w * 0.37] {
        p.rod([d + 0.03, y, zh], [d + 0.06, y, zh], 0.007, handle);
    }
    if rng.random_bool(0.6) {
        // Under a worktop.
        p.block(
            [d / 2.0 + 0.01, 0.0, h + 0.015],
            [d + 0.04, w + 0.02, 0.03],
            wood_any(rng),
        );
    }
    p
}

pub(super) fn bed(rng: &mut ChaCha8Rng) -> Parts {
    let w = if rng.random_bool(0.5) {
        rng.random_range(0.9..1.0)
    } else {
        rng.random_range(1.35..1.8)
    };
    let (length, base) = (rng.random_range(1.95..2.1), rng.random_range(0.25..0.45));
    let mut p = Parts::new("bed", w + 0.06, length + 0.04);
    p.low = true;
    let frame = if rng.random_bool(0.6) {
        wood_any(rng)
    } else {
        paint([rng.random_range(0.1..0.9); 3])
    };
    p.block(
        [length / 2.0, 0.0, base / 2.0],
        [length, w + 0.04, base],
        frame,
    );
    p.block(
        [length / 2.0, 0.0, base + 0.1],
        [length - 0.06, w - 0.02, 0.2],
        fabric(rng),
    );
    p.block(
        [length * 0.62, 0.0, base + 0.21],
        [length * 0.72, w + 0.02, 0.05],
        fabric(rng),
    );
    p.block(
        [0.03, 0.0, 0.5],
        [0.05, w + 0.06, rng.random_range(0.9..1.3)],
        frame,
    );
    if rng.random_bool(0.7) {
        let board = rng.random_range(base + 0.15..0.95);
        p.block([length, 0.0, board / 2.0], [0.04, w + 0.06, board], frame);
    }
    p
}

pub(super) fn sofa(rng: &mut ChaCha8Rng) -> Parts {
    let (w, d) = (rng.random_range(1.4..2.4), rng.random_range(0.8..1.0));
    let (seat, back) = (rng.random_range(0.38..0.46), rng.random_range(0.75..0.95));
    let cloth = fabric(rng);
    let mut p = Parts::new("sofa", w, d);
    p.low = true;
    p.block([d / 2.0, 0.0, seat / 2.0], [d, w - 0.3, seat], cloth);
    p.block([0.1, 0.0, back / 2.0], [0.2, w - 0.3, back], cloth);
    for side in [-1.0, 1.0] {
        p.block(
            [d / 2.0, side * (w / 2.0 - 0.075), 0.3],
            [d, 0.15, 0.6],
            cloth,
        );
    }
    let n = if w > 1.8 { 3 } else { 2 };
    let cw = (w - 0.3) / n as f64;
    for k in 0..n {
        let y = -(w - 0.3) / 2.0 + (k as f64 + 0.5) * cw;
        p.block([0.25, y, seat + 0.2], [0.14, cw - 0.02, 0.38], cloth);
    }
    p
}

/// A chair standing at `x, y` facing `facing` (+1: into the room, -1: toward the wall).
fn chair(p: &mut Parts, rng: &mut ChaCha8Rng, x: f64, y: f64, facing: f64, m: Material) {
    let yaw = if facing > 0.0 {
        0.0
    } else {
        std::f64::consts::PI
    };
    p.frame = Isometry3::from_parts(
        Translation3::new(x, y, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
    );
    let (s, seat) = (rng.random_range(0.4..0.48), rng.random_range(0.43..0.47));
    p.block([0.0, 0.0, seat], [s, s, 0.03], m);
    for (dx, dy) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
        p.block(
            [dx * (s / 2.0 - 0.02), dy * (s / 2.0 - 0.02), seat / 2.0],
            [0.03, 0.03, seat],
            m,
        );
    }
    let back = rng.random_range(0.35..0.5);
    // The back stands at the chair's rear (-x).
    if rng.random_bool(0.5) {
        p.block(
            [-s / 2.0 + 0.015, 0.0, seat + back / 2.0],
            [0.025, s, back],
            m,
        );
    } else {
        for dy in [-1.0, 1.0] {
            p.block(
                [-s / 2.0 + 0.015, dy * (s / 2.0 - 0.02), seat + back / 2.0],
                [0.03, 0.03, back],
                m,
            );
        }
        for k in 0..rng.random_range(1..4) {
            let z = seat + back * (1.0 - 0.25 * k as f64) - 0.04;
            p.block([-s / 2.0 + 0.015, 0.0, z], [0.02, s, 0.06], m);
        }
    }
    p.frame = Isometry3::identity();
}

pub(super) fn table(rng: &mut ChaCha8Rng) -> Parts {
    let (w, d) = (rng.random_range(0.8..1.6), rng.random_range(0.6..0.9));
    let mut p = Parts::new("table", w, d + 0.55);
    p.low = true;
    let top = if rng.random_bool(0.6) {
        wood_any(rng)
    } else {
        paint([rng.random_range(0.1..0.95); 3])
    };
    p.block([d / 2.0, 0.0, 0.735], [d, w, 0.03], top);
    for (x, y) in [(0.04, -1.0), (0.04, 1.0), (d - 0.04, -1.0), (d - 0.04, 1.0)] {
        p.block([x, y * (w / 2.0 - 0.04), 0.36], [0.04, 0.04, 0.72], top);
    }
    let m = if rng.random_bool(0.5) {
        top
    } else {
        wood_any(rng)
    };
    let n = ((w / 0.55) as usize).clamp(1, 3);
    for k in 0..n {
        let y = -w / 2.0 + (k as f64 + 0.5) * w / n as f64;
        // Chairs pulled out a little, facing the wall: their backs face the room.
        chair(&mut p, rng, d + 0.1, y, -1.0, m);
    }
    p
}

pub(super) fn bookcase(rng: &mut ChaCha8Rng) -> Parts {
    let (w, d, h) = (
        rng.random_range(0.6..1.2),
        rng.random_range(0.28..0.4),
        rng.random_range(0.8..2.0),
    );
    let mut p = Parts::new("bookcase", w, d);
    p.low = h < 1.2;
    let m = if rng.random_bool(0.5) {
        wood_any(rng)
    } else {
        paint([rng.random_range(0.1..0.95); 3])
    };
    let b = 0.018;
    p.block([d / 2.0, -(w - b) / 2.0, h / 2.0], [d, b, h], m);
    p.block([d / 2.0, (w - b) / 2.0, h / 2.0], [d, b, h], m);
    p.block([0.005, 0.0, h / 2.0], [0.01, w, h], m);
    let shelves = ((h / 0.35) as usize).max(2);
    let pitch = (h - b) / shelves as f64;
    for k in 0..=shelves {
        p.block(
            [d / 2.0, 0.0, b / 2.0 + k as f64 * pitch],
            [d, w - 2.0 * b, b],
            m,
        );
        if k == shelves || rng.random_bool(0.2) {
            continue;
        }
        // Books, leaning on each other.
        let mut y = -w / 2.0 + b + rng.random_range(0.0..0.1);
        while y < w / 2.0 - b - 0.06 {
            let t = rng.random_range(0.015..0.05f64);
            let bh = rng.random_range(0.15..(pitch - 0.04).max(0.16));
            let colour = [0, 1, 2].map(|_| rng.random_range(0.05..0.8));
            let bd = rng.random_range(0.14..(d - 0.03).max(0.15));
            p.block(
                [
                    d - bd / 2.0 - 0.02,
                    y + t / 2.0,
                    b + k as f64 * pitch + bh / 2.0,
                ],
                [bd, t, bh],
                paint(colour),
            );
            y += t + if rng.random_bool(0.1) {
                rng.random_range(0.05..0.2)
            } else {
                0.002
            };
        }
    }
    p
}

pub(super) fn radiator(rng: &mut ChaCha8Rng, w: f64) -> Parts {
    let h = rng.random_range(0.4..0.7);
    let mut p = Parts::new("radiator", w, 0.12);
    p.low = true;
    let m = paint([rng.random_range(0.85..0.97); 3]);
    let z0 = 0.12;
    let fins = (w / 0.05) as usize;
    for k in 0..fins {
        let y = -w / 2.0 + (k as f64 + 0.5) * w / fins as f64;
        p.block([0.07, y, z0 + h / 2.0], [0.08, 0.03, h], m);
    }
    p.block([0.05, 0.0, z0 + h / 2.0], [0.04, w, h], m);
    p
}

pub(super) fn bin(rng: &mut ChaCha8Rng) -> Parts {
    let mut p = Parts::new("bin", 0.6, 0.5);
    p.low = true;
    if rng.random_bool(0.5) {
        let (r, h) = (rng.random_range(0.12..0.2), rng.random_range(0.35..0.7));
        let m = if rng.random_bool(0.5) {
            metal(rng)
        } else {
            paint([0, 1, 2].map(|_| rng.random_range(0.05..0.9)))
        };
        p.rod([0.25, 0.0, 0.0], [0.25, 0.0, h], r, m);
    } else {
        // Stacked cardboard boxes.
        let mut z = 0.0;
        for _ in 0..rng.random_range(1..4) {
            let s = [
                rng.random_range(0.3..0.5),
                rng.random_range(0.3..0.55),
                rng.random_range(0.2..0.45),
            ];
            let brown = [0.55, 0.4, 0.25].map(|c: f64| c * rng.random_range(0.85..1.15));
            p.block(
                [0.26, rng.random_range(-0.03..0.03), z + s[2] / 2.0],
                s,
                mat(MaterialKind::Paint, brown),
            );
            z += s[2];
        }
    }
    p
}
