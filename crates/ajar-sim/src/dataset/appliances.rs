//! Appliances among the distractors (`furniture.rs`) that look like a hinged front with a
//! handle and are not one: front-loading washers and dryers (on their own or stacked) and
//! microwaves on a worktop, in their item frames. Sizes follow the common 60 cm laundry
//! appliances and 45-60 cm countertop microwaves.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::furnishings::appliance_material;
use super::furniture::{mat, Parts};
use super::randomise::{metal, paint};
use crate::scene::{Material, MaterialKind};

/// A front-loading washer or dryer, in 30% of cases a dryer stacked on a washer.
///
/// ```text
///   +----------------+   control strip: a detergent drawer, a dial, a display
///   | [==]  o  [..]  |
///   |----------------|
///   |     .----.     |   the porthole: a ring proud of the front and its glass,
///   |    (      )    |   centred a little below mid-height
///   |     '----'     |
///   +----------------+
/// ```
pub(super) fn washer(rng: &mut ChaCha8Rng) -> Parts {
    let (w, d, h) = (
        rng.random_range(0.595..0.6),
        rng.random_range(0.55..0.65),
        rng.random_range(0.82..0.86),
    );
    let stacked = rng.random_bool(0.3);
    let mut p = Parts::new(if stacked { "washer-dryer" } else { "washer" }, w, d + 0.06);
    p.low = !stacked;
    let body = if rng.random_bool(0.7) {
        mat(MaterialKind::Lacquer, [rng.random_range(0.86..0.95); 3])
    } else {
        appliance_material(rng)
    };
    for level in 0..if stacked { 2 } else { 1 } {
        laundry_unit(&mut p, rng, [w, d, h], level as f64 * h, body);
    }
    p
}

/// One washer or dryer of `size` (width, depth, height) standing at height `z0`.
fn laundry_unit(p: &mut Parts, rng: &mut ChaCha8Rng, size: [f64; 3], z0: f64, body: Material) {
    let [w, d, h] = size;
    p.block([d / 2.0, 0.0, z0 + h / 2.0], [d, w, h], body);
    // Control strip with a detergent drawer on the left, a dial and a display.
    let strip = h * 0.14;
    let zs = z0 + h - strip / 2.0 - 0.01;
    let strip_material = if rng.random_bool(0.4) {
        paint([rng.random_range(0.1..0.6); 3])
    } else {
        body
    };
    p.block([d + 0.01, 0.0, zs], [0.02, w - 0.01, strip], strip_material);
    p.block(
        [d + 0.022, -w * 0.3, zs],
        [0.006, w * 0.3, strip * 0.7],
        body,
    );
    let dial = rng.random_range(0.025..0.035);
    let yd = w * rng.random_range(0.05..0.25);
    p.rod([d + 0.02, yd, zs], [d + 0.045, yd, zs], dial, metal(rng));
    p.block(
        [d + 0.021, w * 0.33, zs],
        [0.004, w * 0.16, strip * 0.45],
        mat(MaterialKind::Glass, [0.05, 0.08, 0.07]),
    );
    // The porthole: a ring (chrome, white or grey) and its glass, proud of the front.
    let radius = rng.random_range(0.19..0.24f64).min(w * 0.42);
    let zc = z0 + (h - strip) * rng.random_range(0.46..0.52);
    let ring = match rng.random_range(0..3) {
        0 => metal(rng),
        1 => body,
        _ => paint([rng.random_range(0.2..0.6); 3]),
    };
    p.rod([d, 0.0, zc], [d + 0.04, 0.0, zc], radius, ring);
    let glass = mat(MaterialKind::Glass, [rng.random_range(0.08..0.35); 3]);
    p.rod(
        [d + 0.04, 0.0, zc],
        [d + 0.05, 0.0, zc],
        radius * rng.random_range(0.7..0.8),
        glass,
    );
    // A kick strip at the foot.
    p.block([d + 0.005, 0.0, z0 + 0.04], [0.01, w - 0.02, 0.08], body);
}

/// A countertop microwave: a door with a dark window on the left, a keypad on the right, a
/// vertical bar handle on the door's free edge in half of them (the others open by a button).
/// It stands at z = 0 of its frame; the caller raises it onto a worktop.
pub(super) fn microwave(rng: &mut ChaCha8Rng) -> Parts {
    let (w, d, h) = (
        rng.random_range(0.45..0.6),
        rng.random_range(0.33..0.42),
        rng.random_range(0.26..0.34),
    );
    let mut p = Parts::new("microwave", w, d + 0.07);
    let body = appliance_material(rng);
    p.block([d / 2.0, 0.0, h / 2.0], [d, w, h], body);
    let door_w = w * rng.random_range(0.68..0.76);
    let door_y = -w / 2.0 + door_w / 2.0 + 0.01;
    let door = if rng.random_bool(0.5) {
        body
    } else {
        paint([rng.random_range(0.03..0.12); 3])
    };
    p.block(
        [d + 0.01, door_y, h / 2.0],
        [0.02, door_w - 0.01, h - 0.03],
        door,
    );
    p.block(
        [d + 0.021, door_y - door_w * 0.05, h / 2.0],
        [0.002, door_w * 0.7, h * 0.62],
        mat(MaterialKind::Glass, [rng.random_range(0.05..0.2); 3]),
    );
    // The keypad: a display and a grid of keys.
    let pad_y = door_y + door_w / 2.0 + (w - door_w) / 2.0 - 0.01;
    let pad_w = w - door_w - 0.03;
    p.block(
        [d + 0.011, pad_y, h * 0.78],
        [0.002, pad_w * 0.8, h * 0.12],
        mat(MaterialKind::Glass, [0.05, 0.09, 0.07]),
    );
    let key = paint([rng.random_range(0.5..0.9); 3]);
    for row in 0..4 {
        for column in 0..3 {
            let y = pad_y + (column as f64 - 1.0) * pad_w * 0.28;
            let z = h * (0.6 - 0.1 * row as f64);
            p.block([d + 0.011, y, z], [0.003, pad_w * 0.2, h * 0.06], key);
        }
    }
    if rng.random_bool(0.5) {
        let y = door_y + door_w / 2.0 - 0.035;
        let handle = metal(rng);
        p.rod([d + 0.05, y, h * 0.2], [d + 0.05, y, h * 0.8], 0.01, handle);
        for z in [h * 0.25, h * 0.75] {
            p.rod([d + 0.02, y, z], [d + 0.05, y, z], 0.007, handle);
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn laundry_and_microwaves_stand_in_their_extent_with_a_front_proud_of_the_body() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut stacked = 0;
        for _ in 0..50 {
            for parts in [washer(&mut rng), microwave(&mut rng)] {
                assert!(parts.bottom.abs() < 1e-9, "{} floats", parts.name);
                for (shape, pose, _) in &parts.pieces {
                    let c = pose.translation.vector;
                    let half = shape.aabb_half_extents(&pose.rotation);
                    let (lo, hi) = (c - half, c + half);
                    let inside = lo.x >= -1e-9
                        && hi.x <= parts.depth + 1e-9
                        && hi.y.abs().max(lo.y.abs()) <= parts.width / 2.0 + 1e-9
                        && lo.z >= parts.bottom - 1e-9
                        && hi.z <= parts.top + 1e-9;
                    assert!(inside, "{}: a piece {lo:?}..{hi:?} outside", parts.name);
                }
                if parts.name == "washer-dryer" {
                    stacked += 1;
                    assert!(parts.top > 1.6 && !parts.low);
                }
            }
        }
        assert!((5..30).contains(&stacked), "{stacked} of 50 stacked");
    }
}
