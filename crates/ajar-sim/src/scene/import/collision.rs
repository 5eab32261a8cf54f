//! What an imported carcass is to touch: its collision geometry's triangles cut into a few
//! axis-aligned boxes in the unit frame, a computed decomposition that the physics and the
//! planner (which know boxes, cylinders and spheres) use in place of the hollow box of boards
//! the unit's size would give.
//!
//! How: the triangles' surfaces are sampled at a quarter of a voxel into a grid of `voxel`
//! cubes aligned on the unit frame's origin (so no cell pokes out of the carcass's outer face
//! at x = 0), and the occupied cells merged greedily into boxes: from each free occupied cell,
//! as far as it goes along y, then row by row along z, then slab by slab along x.
//!
//! ```text
//!   a carcass of boards, seen from above     its cells         its boxes
//!     +--------------+                       ##############    [------------]   back
//!     |              |                       #            #    [|          |]   sides
//!     |              |  face (x = 0)         #            #     |          |
//! ```
//!
//! Each surface becomes a shell one or two cells thick, cut back to the triangles' bounds:
//! boards come out up to a voxel thicker than they are, inward. Cells the outside cannot reach
//! (the inside of a leg, of a solid collision box) are filled; the inside of a carcass open at
//! its face is reached through the face and stays free.
//! A grid that would need more than `MAX_COLLISION_BOXES` boxes (each is a static the physics
//! tests every step) is coarsened, doubling the
//! voxel up to three times; past that the carcass keeps its boards (`None`).

use nalgebra::Vector3;

use super::super::format::CollisionBox;
pub(super) use super::super::validate::MAX_COLLISION_BOXES;

/// The finest voxel (m): about a carcass board's thickness.
pub(super) const VOXEL_M: f64 = 0.02;
/// The most cells along one axis: a 4 m object at 2 cm.
const MAX_CELLS_PER_AXIS: usize = 200;
/// The largest cell index a coordinate may have (exact in f64, far inside i64).
const MAX_CELL_INDEX: f64 = 1e15;

/// Boxes covering `triangles` (unit frame), or `None` where even the coarsest grid needs more
/// than `MAX_COLLISION_BOXES` or there is nothing to cover.
pub(super) fn carcass_boxes(triangles: &[[Vector3<f64>; 3]]) -> Option<Vec<CollisionBox>> {
    if triangles.is_empty() {
        return None;
    }
    let mut voxel = VOXEL_M;
    for _ in 0..4 {
        if let Some(boxes) = boxes_at(triangles, voxel) {
            if boxes.len() <= MAX_COLLISION_BOXES {
                return Some(boxes);
            }
        }
        voxel *= 2.0;
    }
    None
}

/// The grid's cells, indexed `(ix, iy, iz)`, over a range of whole cells.
struct Grid {
    /// Index of the first cell along each axis (cells are `[i voxel, (i + 1) voxel]`).
    first: [i64; 3],
    n: [usize; 3],
    occupied: Vec<bool>,
}

impl Grid {
    fn at(&self, i: [usize; 3]) -> usize {
        (i[2] * self.n[1] + i[1]) * self.n[0] + i[0]
    }
}

/// The cell index holding coordinate `x`; a point on a cell boundary goes to the cell below it,
/// so a face at x = 0 fills cells that end at 0.
fn cell(x: f64, voxel: f64) -> i64 {
    ((x / voxel) - 1e-6).floor() as i64
}

/// Boxes at one voxel size, `None` where the grid would pass [`MAX_CELLS_PER_AXIS`].
fn boxes_at(triangles: &[[Vector3<f64>; 3]], voxel: f64) -> Option<Vec<CollisionBox>> {
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for p in triangles.iter().flatten() {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    // Finite, and near enough to the origin that the cell indices below cannot overflow (a
    // mesh far out, a damaged file's 1e300, would need a grid far past the bound anyway).
    if !(lo
        .iter()
        .chain(hi.iter())
        .all(|x| (x / voxel).abs() < MAX_CELL_INDEX))
    {
        return None;
    }
    // One free cell of margin on every side, so that the outside surrounds the object.
    let first = [0, 1, 2].map(|k| cell(lo[k], voxel) - 1);
    let last = [0, 1, 2].map(|k| cell(hi[k], voxel).max(first[k]) + 1);
    let n = [0, 1, 2].map(|k| (last[k] - first[k] + 1) as usize);
    if n.iter().any(|&m| m > MAX_CELLS_PER_AXIS) {
        return None;
    }
    let mut grid = Grid {
        first,
        n,
        occupied: vec![false; n[0] * n[1] * n[2]],
    };
    for [a, b, c] in triangles {
        let longest = (b - a).norm().max((c - a).norm()).max((c - b).norm());
        let steps = ((longest / (voxel / 4.0)).ceil() as usize).clamp(1, 4 * MAX_CELLS_PER_AXIS);
        for i in 0..=steps {
            for j in 0..=steps - i {
                let p =
                    a + (b - a) * (i as f64 / steps as f64) + (c - a) * (j as f64 / steps as f64);
                let index = [0, 1, 2].map(|k| {
                    (cell(p[k], voxel) - grid.first[k]).clamp(0, grid.n[k] as i64 - 1) as usize
                });
                let at = grid.at(index);
                grid.occupied[at] = true;
            }
        }
    }
    fill_enclosed(&mut grid);
    // Cells reach up to a voxel past the surfaces: cut the boxes back to where the triangles
    // are (the floor under a carcass, the wall behind it stay free).
    let mut boxes = merge(&mut grid, voxel);
    for b in &mut boxes {
        for k in 0..3 {
            let a = (b.centre[k] - b.size[k] / 2.0).max(lo[k]);
            let z = (b.centre[k] + b.size[k] / 2.0).min(hi[k]);
            // A flat surface (a plane of zero thickness) keeps a millimetre.
            let (a, z) = if z - a < 1e-3 {
                (a.min(z), a.min(z) + 1e-3)
            } else {
                (a, z)
            };
            b.centre[k] = (a + z) / 2.0;
            b.size[k] = z - a;
        }
    }
    Some(boxes)
}

/// Marks occupied every free cell that the outside cannot reach through free cells (moving
/// face to face): the inside of a closed surface, such as a leg or a solid collision box. The
/// inside of a carcass open at its face is reached through the face and stays free.
fn fill_enclosed(grid: &mut Grid) {
    let n = grid.n;
    let mut outside = vec![false; grid.occupied.len()];
    let mut queue = Vec::new();
    for z in 0..n[2] {
        for y in 0..n[1] {
            for x in 0..n[0] {
                let border =
                    x == 0 || y == 0 || z == 0 || x + 1 == n[0] || y + 1 == n[1] || z + 1 == n[2];
                let at = grid.at([x, y, z]);
                if border && !grid.occupied[at] {
                    outside[at] = true;
                    queue.push([x, y, z]);
                }
            }
        }
    }
    while let Some(c) = queue.pop() {
        for (k, step) in [(0, -1i64), (0, 1), (1, -1), (1, 1), (2, -1), (2, 1)] {
            let moved = c[k] as i64 + step;
            if moved < 0 || moved >= n[k] as i64 {
                continue;
            }
            let mut next = c;
            next[k] = moved as usize;
            let at = grid.at(next);
            if !grid.occupied[at] && !outside[at] {
                outside[at] = true;
                queue.push(next);
            }
        }
    }
    for (cell, reached) in grid.occupied.iter_mut().zip(&outside) {
        *cell = *cell || !reached;
    }
}

/// Greedy merge of the occupied cells into boxes (consumes the occupancy).
fn merge(grid: &mut Grid, voxel: f64) -> Vec<CollisionBox> {
    let n = grid.n;
    let mut boxes = Vec::new();
    for x in 0..n[0] {
        for z in 0..n[2] {
            for y in 0..n[1] {
                if !grid.occupied[grid.at([x, y, z])] {
                    continue;
                }
                // Along y, then whole rows along z, then whole slabs along x.
                let mut y_end = y + 1;
                while y_end < n[1] && grid.occupied[grid.at([x, y_end, z])] {
                    y_end += 1;
                }
                let row_full = |g: &Grid, x: usize, z: usize| {
                    (y..y_end).all(|yy| g.occupied[g.at([x, yy, z])])
                };
                let mut z_end = z + 1;
                while z_end < n[2] && row_full(grid, x, z_end) {
                    z_end += 1;
                }
                let mut x_end = x + 1;
                while x_end < n[0] && (z..z_end).all(|zz| row_full(grid, x_end, zz)) {
                    x_end += 1;
                }
                for xx in x..x_end {
                    for zz in z..z_end {
                        for yy in y..y_end {
                            let at = grid.at([xx, yy, zz]);
                            grid.occupied[at] = false;
                        }
                    }
                }
                let start = [x, y, z];
                let end = [x_end, y_end, z_end];
                let (centre, size): (Vec<f64>, Vec<f64>) = (0..3)
                    .map(|k| {
                        let a = (grid.first[k] + start[k] as i64) as f64 * voxel;
                        let b = (grid.first[k] + end[k] as i64) as f64 * voxel;
                        ((a + b) / 2.0, b - a)
                    })
                    .unzip();
                boxes.push(CollisionBox {
                    centre: [centre[0], centre[1], centre[2]],
                    size: [size[0], size[1], size[2]],
                });
            }
        }
    }
    boxes
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 12 triangles of an axis-aligned box from `lo` to `hi`.
    fn cuboid(lo: [f64; 3], hi: [f64; 3]) -> Vec<[Vector3<f64>; 3]> {
        let corner = |i: usize| {
            Vector3::new(
                if i & 4 != 0 { hi[0] } else { lo[0] },
                if i & 2 != 0 { hi[1] } else { lo[1] },
                if i & 1 != 0 { hi[2] } else { lo[2] },
            )
        };
        let faces = [
            [0, 1, 3, 2],
            [4, 6, 7, 5],
            [0, 4, 5, 1],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 5, 7, 3],
        ];
        faces
            .iter()
            .flat_map(|f| {
                [
                    [corner(f[0]), corner(f[1]), corner(f[2])],
                    [corner(f[0]), corner(f[2]), corner(f[3])],
                ]
            })
            .collect()
    }

    fn inside(boxes: &[CollisionBox], p: [f64; 3]) -> bool {
        boxes
            .iter()
            .any(|b| (0..3).all(|k| (p[k] - b.centre[k]).abs() < b.size[k] / 2.0))
    }

    #[test]
    fn a_carcass_of_boards_becomes_a_few_boxes_with_its_inside_free() {
        // A 0.6 x 0.4 x 0.8 m carcass, open at its face (x = 0), boards 18 mm.
        let (w, d, h, t) = (0.6, 0.4, 0.8, 0.018);
        let mut triangles = Vec::new();
        triangles.extend(cuboid([-d, -w / 2.0, 0.0], [0.0, -w / 2.0 + t, h]));
        triangles.extend(cuboid([-d, w / 2.0 - t, 0.0], [0.0, w / 2.0, h]));
        triangles.extend(cuboid([-d, -w / 2.0, h - t], [0.0, w / 2.0, h]));
        triangles.extend(cuboid([-d, -w / 2.0, 0.0], [0.0, w / 2.0, t]));
        triangles.extend(cuboid([-d, -w / 2.0, 0.0], [-d + t, w / 2.0, h]));
        let boxes = carcass_boxes(&triangles).unwrap();
        assert!(boxes.len() <= 12, "{} boxes", boxes.len());
        // Every board is covered, the inside and the room in front of the face are free.
        for p in [
            [-0.2, -w / 2.0 + 0.009, 0.4],
            [-0.2, w / 2.0 - 0.009, 0.4],
            [-0.2, 0.0, h - 0.009],
            [-0.2, 0.0, 0.009],
            [-d + 0.009, 0.0, 0.4],
        ] {
            assert!(inside(&boxes, p), "{p:?} not covered");
        }
        assert!(!inside(&boxes, [-0.2, 0.0, 0.4]), "the inside is filled");
        for b in &boxes {
            assert!(
                b.centre[0] + b.size[0] / 2.0 <= 1e-9,
                "{b:?} pokes out of the face"
            );
            assert!(
                b.centre[2] - b.size[2] / 2.0 >= -1e-9,
                "{b:?} under the floor"
            );
            assert!(
                b.centre[1].abs() + b.size[1] / 2.0 <= w / 2.0 + 1e-9,
                "{b:?} beside it"
            );
            // At most a voxel thicker than the boards on either side.
            assert!(b.size.iter().any(|&s| s <= 2.0 * VOXEL_M + 1e-9), "{b:?}");
        }
    }

    #[test]
    fn a_closed_surface_is_solid() {
        // A ROS description's collision as one box for the whole cabinet: solid, one box.
        let boxes = carcass_boxes(&cuboid([-0.56, -0.4, 0.0], [0.0, 0.4, 0.72])).unwrap();
        assert_eq!(boxes.len(), 1, "{boxes:?}");
        assert!(inside(&boxes, [-0.28, 0.0, 0.36]));
        let b = boxes[0];
        for k in 0..3 {
            let expected = [0.56, 0.8, 0.72][k];
            assert!((b.size[k] - expected).abs() < 1e-9, "{b:?}");
        }
    }

    #[test]
    fn a_surface_too_fine_for_the_box_budget_is_coarsened_or_refused() {
        // A tilted plate: a staircase of cells, many boxes at 2 cm.
        let plate = vec![
            [
                Vector3::new(-0.5, -0.5, 0.0),
                Vector3::new(0.0, 0.5, 1.0),
                Vector3::new(0.0, -0.5, 1.0),
            ],
            [
                Vector3::new(-0.5, -0.5, 0.0),
                Vector3::new(-0.5, 0.5, 0.0),
                Vector3::new(0.0, 0.5, 1.0),
            ],
        ];
        let boxes = carcass_boxes(&plate).unwrap();
        assert!(boxes.len() <= MAX_COLLISION_BOXES, "{}", boxes.len());
        assert!(carcass_boxes(&[]).is_none());
    }

    #[test]
    fn a_mesh_at_a_damaged_files_coordinates_is_refused_not_overflowed() {
        // Found by fuzz_parsers: a vertex at 1e300 m overflowed the cell arithmetic.
        for far in [1e300, -1e300, 1e17, f64::NAN] {
            let triangle = [
                Vector3::new(far, 0.0, 0.0),
                Vector3::new(far, 0.1, 0.0),
                Vector3::new(far, 0.0, 0.1),
            ];
            assert!(carcass_boxes(&[triangle]).is_none(), "{far}");
        }
    }
}
