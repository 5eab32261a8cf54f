//! The distractor items of `distractors.rs`, built from boxes and cylinders in their item
//! frame (origin on the floor at the wall, x into the room, y along the wall centred on the
//! item, z up). Sizes follow real furniture and fittings.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use ajar_core::Shape;

use super::appliances::washer;
use super::furnishings::{appliance, bed, bin, bookcase, fridge, radiator, sofa, table};
use super::randomise::{fabric, kelvin, metal, paint, wood_any};
use crate::scene::{Material, MaterialKind};

/// Kinds of distractor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    /// A framed picture, mirror, TV or canvas on the wall.
    Picture,
    /// A window with its daylight, maybe curtains and a radiator.
    Window,
    /// A room door with a lever handle.
    Door,
    /// A fridge with its door bars.
    Fridge,
    /// A dishwasher or oven under a worktop.
    Appliance,
    /// A front-loading washer or dryer, or the two stacked.
    Washer,
    /// A bed with head- and footboard, head to the wall.
    Bed,
    /// A sofa.
    Sofa,
    /// A table with chairs, backs to the room.
    Table,
    /// An open bookcase with books.
    Bookcase,
    /// A radiator.
    Radiator,
    /// A bin or stacked boxes.
    Bin,
    /// Floor-length curtains.
    Curtain,
}

/// An item's pieces and extent in its item frame.
pub(super) struct Parts {
    /// What it is.
    pub(super) name: &'static str,
    /// Shapes, their poses in the item frame, materials.
    pub(super) pieces: Vec<(Shape, Isometry3<f64>, Material)>,
    /// Extent along the wall (m), centred on y = 0.
    pub(super) width: f64,
    /// Extent into the room (m).
    pub(super) depth: f64,
    /// Lowest and highest point (m).
    pub(super) bottom: f64,
    /// Highest point (m).
    pub(super) top: f64,
    /// Whether it is low enough for a picture above it.
    pub(super) low: bool,
    /// Whether it hangs on the wall (the robot may stand in front of it).
    pub(super) on_wall: bool,
    /// A light it brings: position (item frame), intensity, colour.
    pub(super) light: Option<([f64; 3], f64, [f64; 3])>,
    /// Applied to pieces as they are added.
    pub(crate) frame: Isometry3<f64>,
}

impl Parts {
    pub(crate) fn new(name: &'static str, width: f64, depth: f64) -> Self {
        Self {
            name,
            pieces: Vec::new(),
            width,
            depth,
            bottom: f64::INFINITY,
            top: f64::NEG_INFINITY,
            low: false,
            on_wall: false,
            light: None,
            frame: Isometry3::identity(),
        }
    }

    /// A box centred at `c` of extent `size`.
    pub(crate) fn block(&mut self, c: [f64; 3], size: [f64; 3], material: Material) {
        let pose = self.frame * Isometry3::translation(c[0], c[1], c[2]);
        let z = pose.translation.vector.z;
        self.bottom = self.bottom.min(z - size[2] / 2.0);
        self.top = self.top.max(z + size[2] / 2.0);
        let half_extents = Vector3::from(size) / 2.0;
        self.pieces
            .push((Shape::Box { half_extents }, pose, material));
    }

    /// A cylinder of `radius` from `a` to `b`.
    pub(crate) fn rod(&mut self, a: [f64; 3], b: [f64; 3], radius: f64, material: Material) {
        let (a, b) = (Vector3::from(a), Vector3::from(b));
        let d = b - a;
        let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &d).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
        });
        let pose = self.frame * Isometry3::from_parts(Translation3::from((a + b) / 2.0), rotation);
        let z = pose.translation.vector.z;
        self.bottom = self.bottom.min(z - d.norm() / 2.0);
        self.top = self.top.max(z + d.norm() / 2.0);
        let shape = Shape::Cylinder {
            radius,
            half_height: d.norm() / 2.0,
        };
        self.pieces.push((shape, pose, material));
    }

    /// Moves everything up by `dz`.
    pub(super) fn raise(&mut self, dz: f64) {
        for (_, pose, _) in &mut self.pieces {
            pose.translation.vector.z += dz;
        }
        self.bottom += dz;
        self.top += dz;
        if let Some((p, _, _)) = &mut self.light {
            p[2] += dz;
        }
    }

    /// A rectangular frame of bars `bar` wide and `deep` deep around an `opening` (width,
    /// height) centred at `at` = (x, z) in the wall plane.
    fn frame_around(&mut self, at: [f64; 2], opening: [f64; 2], bar: f64, deep: f64, m: Material) {
        let ([x, zc], [w, h]) = (at, opening);
        let ow = w + 2.0 * bar;
        self.block([x, 0.0, zc + (h + bar) / 2.0], [deep, ow, bar], m);
        self.block([x, 0.0, zc - (h + bar) / 2.0], [deep, ow, bar], m);
        self.block([x, -(w + bar) / 2.0, zc], [deep, bar, h], m);
        self.block([x, (w + bar) / 2.0, zc], [deep, bar, h], m);
    }
}

/// A material of `kind` and `color`.
pub(super) fn mat(kind: MaterialKind, color: [f64; 3]) -> Material {
    Material { kind, color }
}

/// The next kind to stand along a wall (`beside_cabinets`: the cabinet run's wall, where
/// kitchen appliances and doors are likelier).
pub(super) fn pick_kind(rng: &mut ChaCha8Rng, beside_cabinets: bool) -> Kind {
    use Kind::*;
    let weights: &[(Kind, u32)] = if beside_cabinets {
        &[
            (Fridge, 4),
            (Appliance, 4),
            (Washer, 2),
            (Door, 3),
            (Bin, 2),
            (Bookcase, 1),
            (Radiator, 1),
        ]
    } else {
        &[
            (Picture, 5),
            (Window, 4),
            (Door, 3),
            (Fridge, 1),
            (Appliance, 1),
            (Washer, 1),
            (Bed, 2),
            (Sofa, 2),
            (Table, 3),
            (Bookcase, 3),
            (Radiator, 1),
            (Bin, 2),
            (Curtain, 1),
        ]
    };
    let total: u32 = weights.iter().map(|w| w.1).sum();
    let mut r = rng.random_range(0..total);
    for &(kind, w) in weights {
        if r < w {
            return kind;
        }
        r -= w;
    }
    Picture
}

/// Builds an item of `kind` for a room `ceiling` metres high.
pub(super) fn build(kind: Kind, rng: &mut ChaCha8Rng, ceiling: f64) -> Parts {
    match kind {
        Kind::Picture => picture(rng),
        Kind::Window => window(rng, ceiling),
        Kind::Door => door(rng),
        Kind::Fridge => fridge(rng),
        Kind::Appliance => appliance(rng),
        Kind::Washer => washer(rng),
        Kind::Bed => bed(rng),
        Kind::Sofa => sofa(rng),
        Kind::Table => table(rng),
        Kind::Bookcase => bookcase(rng),
        Kind::Radiator => {
            let w = rng.random_range(0.6..1.4);
            radiator(rng, w)
        }
        Kind::Bin => bin(rng),
        Kind::Curtain => {
            let w = rng.random_range(0.8..1.8);
            curtain(rng, ceiling, w)
        }
    }
}

fn picture(rng: &mut ChaCha8Rng) -> Parts {
    let (w, h) = (rng.random_range(0.3..1.3), rng.random_range(0.25..0.95));
    let zc = rng.random_range(1.2..1.7f64).max(h / 2.0 + 0.9);
    let mut p = Parts::new("picture", w, 0.05);
    p.on_wall = true;
    match rng.random_range(0..10) {
        // A TV: black glass in a thin black bezel.
        0 | 1 => {
            let (w, h) = (w.max(0.6), w.max(0.6) * 0.56);
            p.width = w + 0.04;
            p.block(
                [0.03, 0.0, zc],
                [0.05, w + 0.02, h + 0.02],
                paint([0.03; 3]),
            );
            p.block(
                [0.056, 0.0, zc],
                [0.002, w, h],
                mat(MaterialKind::Glass, [0.15; 3]),
            );
        }
        // A mirror.
        2 | 3 => {
            let bar = rng.random_range(0.02..0.07);
            p.width = w + 2.0 * bar;
            p.block(
                [0.005, 0.0, zc],
                [0.01, w, h],
                mat(MaterialKind::Glass, [0.85, 0.87, 0.88]),
            );
            p.frame_around([0.015, zc], [w, h], bar, 0.03, frame_material(rng));
        }
        // A canvas without a frame.
        4 => p.block([0.02, 0.0, zc], [0.04, w, h], picture_material(rng)),
        // A framed picture, maybe with a mount.
        _ => {
            let bar = rng.random_range(0.015..0.06);
            p.width = w + 2.0 * bar;
            p.block([0.01, 0.0, zc], [0.02, w, h], picture_material(rng));
            if rng.random_bool(0.5) {
                let m = rng.random_range(0.03..0.1f64).min(w.min(h) / 4.0);
                p.frame_around(
                    [0.021, zc],
                    [w - 2.0 * m, h - 2.0 * m],
                    m,
                    0.002,
                    paint([0.92; 3]),
                );
            }
            p.frame_around([0.015, zc], [w, h], bar, 0.03, frame_material(rng));
        }
    }
    p
}

fn picture_material(rng: &mut ChaCha8Rng) -> Material {
    mat(
        MaterialKind::Picture,
        [0, 1, 2].map(|_| rng.random_range(0.1..0.9)),
    )
}

fn frame_material(rng: &mut ChaCha8Rng) -> Material {
    match rng.random_range(0..4) {
        0 => wood_any(rng),
        1 => metal(rng),
        2 => paint([0.05; 3]),
        _ => paint([rng.random_range(0.6..0.95); 3]),
    }
}

fn window(rng: &mut ChaCha8Rng, ceiling: f64) -> Parts {
    let w = rng.random_range(0.7..1.6);
    let sill = rng.random_range(0.75..1.0);
    let h = rng.random_range(1.0..1.5f64).min(ceiling - sill - 0.25);
    let zc = sill + h / 2.0;
    let bar = rng.random_range(0.04..0.08);
    let curtains = rng.random_bool(0.45);
    let mut p = Parts::new(
        "window",
        w + 2.0 * bar + if curtains { 0.5 } else { 0.0 },
        0.25,
    );
    p.on_wall = true;
    let frame = if rng.random_bool(0.6) {
        paint([rng.random_range(0.85..0.97); 3])
    } else {
        wood_any(rng)
    };
    // Daylight through bright glass.
    let sky = [0.75, 0.85, 0.95].map(|c: f64| (c * rng.random_range(0.9..1.1)).min(1.0));
    p.block([0.005, 0.0, zc], [0.01, w, h], paint(sky));
    p.frame_around([0.02, zc], [w, h], bar, 0.05, frame);
    if rng.random_bool(0.7) {
        p.block([0.02, 0.0, zc], [0.04, 0.04, h], frame);
    }
    if rng.random_bool(0.5) {
        p.block([0.02, 0.0, zc + h * 0.15], [0.04, w, 0.04], frame);
    }
    p.block(
        [0.08, 0.0, sill - bar - 0.01],
        [0.16, w + 2.0 * bar + 0.06, 0.03],
        frame,
    );
    if curtains {
        let cloth = fabric(rng);
        for side in [-1.0, 1.0] {
            let y = side * (w / 2.0 + bar + 0.1);
            curtain_panel(&mut p, rng, y, 0.4, sill - 0.3, ceiling - 0.15, cloth);
        }
    }
    p.light = Some((
        [0.5, 0.0, zc + 0.2],
        rng.random_range(2.0..6.0),
        kelvin(rng.random_range(5500.0..7500.0)),
    ));
    p
}

/// Pleats of a curtain `width` wide centred at `y`, from `z0` to `z1`.
fn curtain_panel(
    p: &mut Parts,
    rng: &mut ChaCha8Rng,
    y: f64,
    width: f64,
    z0: f64,
    z1: f64,
    m: Material,
) {
    let n = (width / 0.08).ceil() as usize;
    let pleat = width / n as f64;
    let depth = rng.random_range(0.03..0.06);
    for k in 0..n {
        let x = 0.08 + if k % 2 == 0 { 0.0 } else { depth };
        let yk = y - width / 2.0 + (k as f64 + 0.5) * pleat;
        p.block([x, yk, (z0 + z1) / 2.0], [0.02, pleat * 1.05, z1 - z0], m);
    }
}

fn curtain(rng: &mut ChaCha8Rng, ceiling: f64, width: f64) -> Parts {
    let mut p = Parts::new("curtain", width, 0.15);
    p.on_wall = true;
    let cloth = fabric(rng);
    curtain_panel(&mut p, rng, 0.0, width, 0.02, ceiling - 0.1, cloth);
    p
}

fn door(rng: &mut ChaCha8Rng) -> Parts {
    let (w, h) = (rng.random_range(0.75..0.95), rng.random_range(1.98..2.1));
    let mut p = Parts::new("door", w + 0.16, 0.06);
    let colour = if rng.random_bool(0.6) {
        paint([rng.random_range(0.8..0.97); 3])
    } else {
        wood_any(rng)
    };
    p.block([0.02, 0.0, h / 2.0], [0.04, w, h], colour);
    let trim = if rng.random_bool(0.7) {
        colour
    } else {
        paint([0.9; 3])
    };
    let bar = 0.07;
    p.block(
        [0.01, -(w + bar) / 2.0, h / 2.0],
        [0.02, bar, h + bar],
        trim,
    );
    p.block([0.01, (w + bar) / 2.0, h / 2.0], [0.02, bar, h + bar], trim);
    p.block([0.01, 0.0, h + bar / 2.0], [0.02, w + 2.0 * bar, bar], trim);
    // Raised panels on some doors.
    if rng.random_bool(0.5) {
        let rows = rng.random_range(2..4usize);
        let (pw, ph) = (w * 0.32, (h - 0.3) / rows as f64 - 0.12);
        for r in 0..rows {
            for side in [-1.0, 1.0] {
                let zc = 0.15 + (r as f64 + 0.5) * (h - 0.3) / rows as f64;
                p.block([0.045, side * w * 0.22, zc], [0.01, pw, ph], colour);
            }
        }
    }
    // A lever handle on its rose, 1 m up, by the latch edge.
    let hinge_left = rng.random_bool(0.5);
    let y = if hinge_left {
        w / 2.0 - 0.07
    } else {
        -(w / 2.0 - 0.07)
    };
    let handle = metal(rng);
    p.rod([0.04, y, 1.0], [0.05, y, 1.0], 0.03, handle);
    p.rod([0.05, y, 1.0], [0.1, y, 1.0], 0.009, handle);
    let towards = if hinge_left { -0.13 } else { 0.13 };
    p.rod([0.1, y, 1.0], [0.1, y + towards, 1.0], 0.01, handle);
    if rng.random_bool(0.5) {
        p.rod([0.04, y, 0.92], [0.05, y, 0.92], 0.012, handle);
    }
    p
}
