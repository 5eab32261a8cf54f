//! From a scene description and front joint values to solid geometry and ground truth.
//!
//! Everything becomes boxes, cylinders and spheres ([`Solid`]) placed in the room frame: the room's
//! floor and walls, each unit's hollow carcass (sides, top, bottom, back: open at the face so an
//! open door shows the inside), plinths, countertops, fronts with their handles and drawer trays,
//! and clutter. The same list feeds the physics and the planner's scene; the renderer draws it
//! too, with an imported file's own meshes in place of its boxes ([`visible_solids`]).
//!
//! A front's *panel frame* has its origin at the centre of the panel's outer face, x along the
//! outward normal, z up at q = 0, y = z x x. The joint moves it: drawers slide along the unit's x;
//! doors turn about the hinge edge of the outer face, with the axis direction chosen so that a
//! positive angle opens the door toward the room.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Translation3, Unit as NUnit, UnitQuaternion, Vector3};

use ajar_core::{ArticulationKind, HandleOrientation, HingeAxis, Primitive, Shape};

use super::format::{
    BarOrientation, ClutterShape, Front, FrontKind, HandleKind, Hinge, Material, Scene, Unit,
    VisualMesh,
};
use super::panels::{framed_panel_pieces, stile_box};

/// What a solid belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// The floor.
    Floor,
    /// A wall or the ceiling.
    Wall,
    /// A unit's carcass, plinth or countertop (index into `scene.units`).
    Carcass(usize),
    /// A front's panel or drawer tray (index into the scene's fronts, in [`Scene::fronts`] order).
    Front(usize),
    /// A front's handle (same index as its front).
    Handle(usize),
    /// Loose clutter.
    Clutter,
    /// A link of the robot (index into the robot tree's links).
    Robot(usize),
}

impl Part {
    /// The front this solid moves with, if any.
    pub fn front(&self) -> Option<usize> {
        match *self {
            Part::Front(i) | Part::Handle(i) => Some(i),
            _ => None,
        }
    }
}

/// One primitive of the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    /// The primitive.
    pub shape: Shape,
    /// Where it is in the room.
    pub room_from_shape: Isometry3<f64>,
    /// How it looks.
    pub material: Material,
    /// What it belongs to.
    pub part: Part,
    /// Triangles drawn in place of the primitive (in its frame), which then only bounds them:
    /// an imported file's own shapes, on camera only ([`visible_solids`]).
    pub mesh: Option<Arc<VisualMesh>>,
}

/// Ground truth of one front at its current joint value, in the room frame.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontTruth {
    /// Index in [`Scene::fronts`] order.
    pub index: usize,
    /// The front's id.
    pub id: String,
    /// Articulation type.
    pub kind: ArticulationKind,
    /// Handle orientation label (`None` without a handle).
    pub handle_orientation: Option<HandleOrientation>,
    /// Grasp point on the handle's axis (or the panel centre without a handle).
    pub handle_room: Point3<f64>,
    /// Outward normal of the panel.
    pub normal_room: NUnit<Vector3<f64>>,
    /// Hinge axis (opening is positive rotation about `direction`), `None` for drawers.
    pub axis_room: Option<HingeAxis>,
    /// Distance from the handle to the hinge axis, `None` for drawers.
    pub radius: Option<f64>,
    /// Outer-face corners: top-left, top-right, bottom-right, bottom-left as seen from the room.
    pub corners_room: [Point3<f64>; 4],
    /// Joint value (m or rad).
    pub joint: f64,
    /// The panel frame (see the module docs).
    pub room_from_panel: Isometry3<f64>,
    /// Panel size: thickness, width, height.
    pub panel_size: Vector3<f64>,
}

/// `room_from_unit` for a unit.
pub fn room_from_unit(unit: &Unit) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(unit.pose.x, unit.pose.y, unit.elevation),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), unit.pose.yaw),
    )
}

/// Panel size (thickness, width, height) and its centre in the unit frame at q = 0.
fn panel_at_rest(unit: &Unit, front: &Front) -> (Vector3<f64>, Vector3<f64>) {
    let size = Vector3::new(
        front.thickness,
        front.width - front.gap,
        front.height - front.gap,
    );
    let centre = Vector3::new(
        front.thickness,
        -unit.width / 2.0 + front.left + front.width / 2.0,
        front.bottom + front.height / 2.0,
    );
    (size, centre)
}

/// The hinge (point on the outer face's hinge edge, opening direction) in the unit frame.
fn hinge_in_unit(
    front: &Front,
    size: &Vector3<f64>,
    centre: &Vector3<f64>,
) -> Option<(Vector3<f64>, NUnit<Vector3<f64>>)> {
    let (half_w, half_h) = (size.y / 2.0, size.z / 2.0);
    match front.hinge? {
        Hinge::Left => Some((centre - Vector3::new(0.0, half_w, 0.0), -Vector3::z_axis())),
        Hinge::Right => Some((centre + Vector3::new(0.0, half_w, 0.0), Vector3::z_axis())),
        Hinge::Top => Some((centre + Vector3::new(0.0, 0.0, half_h), -Vector3::y_axis())),
        Hinge::Bottom => Some((centre - Vector3::new(0.0, 0.0, half_h), Vector3::y_axis())),
    }
}

/// `unit_from_panel` at joint value `q`.
fn unit_from_panel(
    front: &Front,
    size: &Vector3<f64>,
    centre: &Vector3<f64>,
    q: f64,
) -> Isometry3<f64> {
    match (front.kind, hinge_in_unit(front, size, centre)) {
        (FrontKind::Door, Some((hinge, direction))) => {
            Isometry3::from_parts(
                Translation3::from(hinge),
                UnitQuaternion::from_axis_angle(&direction, q),
            ) * Isometry3::translation(centre.x - hinge.x, centre.y - hinge.y, centre.z - hinge.z)
        }
        _ => Isometry3::translation(centre.x + q, centre.y, centre.z),
    }
}

/// The articulation type of a front.
pub fn articulation_kind(front: &Front) -> ArticulationKind {
    match front.hinge {
        None => ArticulationKind::Drawer,
        Some(Hinge::Left) => ArticulationKind::LeftHinged,
        Some(Hinge::Right) => ArticulationKind::RightHinged,
        Some(Hinge::Top) => ArticulationKind::TopHinged,
        Some(Hinge::Bottom) => ArticulationKind::BottomHinged,
    }
}

/// Handle centre (on the grip's axis) in the panel frame.
fn handle_in_panel(front: &Front, size: &Vector3<f64>) -> Option<Vector3<f64>> {
    let handle = front.handle?;
    let y = (handle.u - 0.5) * size.y;
    let z = (handle.v - 0.5) * size.z;
    Some(Vector3::new(handle.standoff, y, z))
}

/// Ground truth of every front at joint values `q` (one per front, [`Scene::fronts`] order).
pub fn front_truths(scene: &Scene, q: &[f64]) -> Vec<FrontTruth> {
    scene
        .fronts()
        .enumerate()
        .map(|(index, (unit, front))| {
            let joint = q.get(index).copied().unwrap_or(front.joint.initial);
            let (size, centre) = panel_at_rest(unit, front);
            let room_from_unit = room_from_unit(unit);
            let room_from_panel = room_from_unit * unit_from_panel(front, &size, &centre, joint);
            let handle_panel = handle_in_panel(front, &size).unwrap_or_else(Vector3::zeros);
            let handle_room = room_from_panel * Point3::from(handle_panel);
            let corner = |dy: f64, dz: f64| {
                room_from_panel * Point3::new(0.0, dy * size.y / 2.0, dz * size.z / 2.0)
            };
            // Seen from the room the viewer's left is -y.
            let corners_room = [
                corner(-1.0, 1.0),
                corner(1.0, 1.0),
                corner(1.0, -1.0),
                corner(-1.0, -1.0),
            ];
            let axis_room =
                hinge_in_unit(front, &size, &centre).map(|(point, direction)| HingeAxis {
                    point: room_from_unit * Point3::from(point),
                    direction: room_from_unit.rotation * direction,
                });
            let radius = axis_room.map(|axis| {
                let offset = handle_room - axis.point;
                (offset - axis.direction.into_inner() * offset.dot(&axis.direction)).norm()
            });
            let handle_orientation = front.handle.map(|h| match (h.kind, h.orientation) {
                (HandleKind::Knob, _) => HandleOrientation::Knob,
                (_, BarOrientation::Horizontal) => HandleOrientation::Horizontal,
                (_, BarOrientation::Vertical) => HandleOrientation::Vertical,
            });
            FrontTruth {
                index,
                id: front.id.clone(),
                kind: articulation_kind(front),
                handle_orientation,
                handle_room,
                normal_room: NUnit::new_normalize(room_from_panel.rotation * Vector3::x()),
                axis_room,
                radius,
                corners_room,
                joint,
                room_from_panel,
                panel_size: size,
            }
        })
        .collect()
}

/// The initial joint value of every front.
pub fn initial_joints(scene: &Scene) -> Vec<f64> {
    scene.fronts().map(|(_, f)| f.joint.initial).collect()
}

fn cuboid(centre: Vector3<f64>, size: Vector3<f64>) -> (Shape, Isometry3<f64>) {
    (
        Shape::Box {
            half_extents: size / 2.0,
        },
        Isometry3::translation(centre.x, centre.y, centre.z),
    )
}

/// A cylinder of `radius` from `a` to `b`.
fn rod(a: Vector3<f64>, b: Vector3<f64>, radius: f64) -> (Shape, Isometry3<f64>) {
    let d = b - a;
    let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &d).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    });
    let mid = (a + b) / 2.0;
    (
        Shape::Cylinder {
            radius,
            half_height: d.norm() / 2.0,
        },
        Isometry3::from_parts(Translation3::from(mid), rotation),
    )
}

/// Panel thickness of carcass boards (m).
const BOARD: f64 = 0.018;

/// Every solid of the scene with fronts at joint values `q` ([`Scene::fronts`] order; missing
/// values take the front's initial value).
pub fn solids(scene: &Scene, q: &[f64]) -> Vec<Solid> {
    let mut out = Vec::new();
    push_room_shell(&mut out, scene);
    for (u, unit) in scene.units.iter().enumerate() {
        push_carcass(&mut out, u, unit);
    }
    for (index, (unit, front)) in scene.fronts().enumerate() {
        let joint = q.get(index).copied().unwrap_or(front.joint.initial);
        let frame = room_from_panel(unit, front, joint);
        for (shape, panel_from_shape, material, part) in front_parts(unit, front, index) {
            push_solid(&mut out, (shape, panel_from_shape), &frame, material, part);
        }
    }
    push_clutter(&mut out, scene);
    out
}

/// The solids a camera sees: [`solids`], except that a unit or front with [`VisualMesh`]es (an
/// imported file's own shapes) shows those in place of its boxes. The physics and the planner
/// keep the boxes; only the picture, its depth and its labels follow the meshes.
pub fn visible_solids(scene: &Scene, q: &[f64]) -> Vec<Solid> {
    let mut out = solids(scene, q);
    // Which units and fronts (in `Scene::fronts` order) are drawn from meshes, looked up once.
    let unit_meshed: Vec<bool> = scene.units.iter().map(|u| !u.visuals.is_empty()).collect();
    let front_meshed: Vec<bool> = scene.fronts().map(|(_, f)| !f.visuals.is_empty()).collect();
    if !unit_meshed.iter().chain(&front_meshed).any(|&m| m) {
        return out;
    }
    let drawn_as_mesh = |part: &Part| match *part {
        Part::Carcass(u) => unit_meshed.get(u).copied().unwrap_or(false),
        Part::Front(i) | Part::Handle(i) => front_meshed.get(i).copied().unwrap_or(false),
        _ => false,
    };
    out.retain(|s| !drawn_as_mesh(&s.part));
    for (u, unit) in scene.units.iter().enumerate() {
        let frame = room_from_unit(unit);
        out.extend(
            unit.visuals
                .iter()
                .map(|m| mesh_solid(m, &frame, Part::Carcass(u))),
        );
    }
    for (index, (unit, front)) in scene.fronts().enumerate() {
        let joint = q.get(index).copied().unwrap_or(front.joint.initial);
        let frame = room_from_panel(unit, front, joint);
        out.extend(front.visuals.iter().map(|m| {
            let part = if m.handle {
                Part::Handle(index)
            } else {
                Part::Front(index)
            };
            mesh_solid(m, &frame, part)
        }));
    }
    out
}

/// A mesh as a solid at `frame`: its primitive is the box about the frame's origin that holds
/// every vertex (what culling needs).
fn mesh_solid(mesh: &Arc<VisualMesh>, frame: &Isometry3<f64>, part: Part) -> Solid {
    let reach = mesh.vertices.iter().fold(Vector3::repeat(1e-4), |r, v| {
        r.sup(&Vector3::new(v[0].abs(), v[1].abs(), v[2].abs()).cast())
    });
    Solid {
        shape: Shape::Box {
            half_extents: reach,
        },
        room_from_shape: *frame,
        material: mesh.material,
        part,
        mesh: Some(Arc::clone(mesh)),
    }
}

/// Appends a primitive placed at `frame * pose`.
fn push_solid(
    out: &mut Vec<Solid>,
    (shape, pose): (Shape, Isometry3<f64>),
    frame: &Isometry3<f64>,
    material: Material,
    part: Part,
) {
    out.push(Solid {
        shape,
        room_from_shape: frame * pose,
        material,
        part,
        mesh: None,
    })
}

/// The room's floor, ceiling and four walls, each 10 cm thick.
fn push_room_shell(out: &mut Vec<Solid>, scene: &Scene) {
    let [sx, sy, sz] = scene.room.size;
    let wall = 0.1;
    let room = Isometry3::identity();
    let (floor, walls) = (scene.room.floor_material, scene.room.wall_material);
    // Floor, ceiling and the four walls: (centre, size, material, part).
    let shell = [
        (
            [sx / 2.0, sy / 2.0, -0.05],
            [sx + 2.0 * wall, sy + 2.0 * wall, 0.1],
            floor,
            Part::Floor,
        ),
        (
            [sx / 2.0, sy / 2.0, sz + 0.05],
            [sx + 2.0 * wall, sy + 2.0 * wall, 0.1],
            walls,
            Part::Wall,
        ),
        (
            [-wall / 2.0, sy / 2.0, sz / 2.0],
            [wall, sy, sz],
            walls,
            Part::Wall,
        ),
        (
            [sx + wall / 2.0, sy / 2.0, sz / 2.0],
            [wall, sy, sz],
            walls,
            Part::Wall,
        ),
        (
            [sx / 2.0, -wall / 2.0, sz / 2.0],
            [sx, wall, sz],
            walls,
            Part::Wall,
        ),
        (
            [sx / 2.0, sy + wall / 2.0, sz / 2.0],
            [sx, wall, sz],
            walls,
            Part::Wall,
        ),
    ];
    for (centre, size, material, part) in shell {
        push_solid(
            out,
            cuboid(Vector3::from(centre), Vector3::from(size)),
            &room,
            material,
            part,
        );
    }
}

/// Unit `u`'s hollow carcass (sides, top, bottom and back: a box open at the face), its plinth
/// and its countertop; an imported unit's computed collision boxes in place of the boards.
fn push_carcass(out: &mut Vec<Solid>, u: usize, unit: &Unit) {
    let frame = room_from_unit(unit);
    let (w, d, h) = (unit.width, unit.depth, unit.height);
    let m = unit.carcass_material;
    let part = Part::Carcass(u);
    if !unit.collision.is_empty() {
        // An imported carcass: the boxes computed from its file's collision geometry.
        for b in &unit.collision {
            let (centre, size) = (Vector3::from(b.centre), Vector3::from(b.size));
            push_solid(out, cuboid(centre, size), &frame, m, part);
        }
        push_countertop(out, unit, &frame, part);
        return;
    }
    let body_bottom = unit.plinth;
    let body_h = h - body_bottom;
    let zc = body_bottom + body_h / 2.0;
    // Sides, top, bottom and back: a box open at the face.
    push_solid(
        out,
        cuboid(
            Vector3::new(-d / 2.0, -w / 2.0 + BOARD / 2.0, zc),
            Vector3::new(d, BOARD, body_h),
        ),
        &frame,
        m,
        part,
    );
    push_solid(
        out,
        cuboid(
            Vector3::new(-d / 2.0, w / 2.0 - BOARD / 2.0, zc),
            Vector3::new(d, BOARD, body_h),
        ),
        &frame,
        m,
        part,
    );
    push_solid(
        out,
        cuboid(
            Vector3::new(-d / 2.0, 0.0, h - BOARD / 2.0),
            Vector3::new(d, w, BOARD),
        ),
        &frame,
        m,
        part,
    );
    push_solid(
        out,
        cuboid(
            Vector3::new(-d / 2.0, 0.0, body_bottom + BOARD / 2.0),
            Vector3::new(d, w, BOARD),
        ),
        &frame,
        m,
        part,
    );
    push_solid(
        out,
        cuboid(
            Vector3::new(-d + BOARD / 2.0, 0.0, zc),
            Vector3::new(BOARD, w, body_h),
        ),
        &frame,
        m,
        part,
    );
    for stile in &unit.stiles {
        push_solid(out, stile_box(unit, stile, BOARD), &frame, m, part);
    }
    if unit.plinth > 0.0 {
        let plinth = Material {
            color: m.color.map(|c| c * 0.5),
            ..m
        };
        push_solid(
            out,
            cuboid(
                Vector3::new(-d / 2.0 - 0.03, 0.0, unit.plinth / 2.0),
                Vector3::new(d - 0.06, w, unit.plinth),
            ),
            &frame,
            plinth,
            part,
        );
    }
    push_countertop(out, unit, &frame, part);
}

/// A unit's worktop, if it has one.
fn push_countertop(out: &mut Vec<Solid>, unit: &Unit, frame: &Isometry3<f64>, part: Part) {
    let (w, d, h) = (unit.width, unit.depth, unit.height);
    if let Some(top) = unit.countertop {
        let depth = d + top.overhang;
        push_solid(
            out,
            cuboid(
                Vector3::new(-d + depth / 2.0, 0.0, h + top.thickness / 2.0),
                Vector3::new(depth, w + 0.01, top.thickness),
            ),
            frame,
            top.material,
            part,
        );
    }
}

/// Loose clutter: boxes and upright cylinders standing on their bottom face.
fn push_clutter(out: &mut Vec<Solid>, scene: &Scene) {
    for item in &scene.clutter {
        let [x, y, z] = item.position;
        let frame = Isometry3::from_parts(
            Translation3::new(x, y, z + item.size[2] / 2.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), item.yaw),
        );
        let shape = match item.shape {
            ClutterShape::Box => Shape::Box {
                half_extents: Vector3::from(item.size) / 2.0,
            },
            ClutterShape::Cylinder => Shape::Cylinder {
                radius: item.size[0] / 2.0,
                half_height: item.size[2] / 2.0,
            },
        };
        push_solid(
            out,
            (shape, Isometry3::identity()),
            &frame,
            item.material,
            Part::Clutter,
        );
    }
}

/// `room_from_panel` of a front at joint value `q` (see the module docs for the panel frame).
pub fn room_from_panel(unit: &Unit, front: &Front, q: f64) -> Isometry3<f64> {
    let (size, centre) = panel_at_rest(unit, front);
    room_from_unit(unit) * unit_from_panel(front, &size, &centre, q)
}

/// The primitives that move with a front, in its panel frame: the panel (its outer face at
/// x = 0), a drawer's tray, and the handle.
pub(crate) fn front_parts(
    unit: &Unit,
    front: &Front,
    index: usize,
) -> Vec<(Shape, Isometry3<f64>, Material, Part)> {
    let (size, _) = panel_at_rest(unit, front);
    let mut parts = Vec::new();
    let (shape, pose) = cuboid(Vector3::new(-size.x / 2.0, 0.0, 0.0), size);
    parts.push((shape, pose, front.material, Part::Front(index)));
    if let Some(panel) = &front.panel {
        for (shape, pose, material) in framed_panel_pieces(panel, &size, front.material) {
            parts.push((shape, pose, material, Part::Front(index)));
        }
    }
    if let Some(depth) = front.drawer_depth {
        let tray = unit.carcass_material;
        let (tw, th) = (size.y - 0.04, (size.z - 0.04).max(0.04));
        let x0 = -size.x - depth / 2.0;
        let board = 0.012;
        let mut add = |(shape, pose): (Shape, Isometry3<f64>)| {
            parts.push((shape, pose, tray, Part::Front(index)))
        };
        for side in [-1.0, 1.0] {
            add(cuboid(
                Vector3::new(x0, side * (tw / 2.0 - board / 2.0), -0.01),
                Vector3::new(depth, board, th),
            ));
        }
        add(cuboid(
            Vector3::new(x0, 0.0, -th / 2.0 - 0.01 + board / 2.0),
            Vector3::new(depth, tw, board),
        ));
        add(cuboid(
            Vector3::new(-size.x - depth + board / 2.0, 0.0, -0.01),
            Vector3::new(board, tw, th),
        ));
    }
    if let Some(handle) = front.handle {
        for (shape, pose) in handle_pieces(front, &size) {
            parts.push((shape, pose, handle.material, Part::Handle(index)));
        }
    }
    parts
}

/// The grip of a front's handle in its panel frame: the two ends of the grip axis and the grip
/// diameter (a knob's "axis" is its short cylinder across the face). `None` without a handle.
pub(crate) fn handle_grip(unit: &Unit, front: &Front) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
    let (size, _) = panel_at_rest(unit, front);
    let handle = front.handle?;
    let c = handle_in_panel(front, &size)?;
    let half = match (handle.kind, handle.orientation) {
        (HandleKind::Knob, _) => Vector3::new(0.0, 0.0, handle.diameter / 2.0),
        (_, BarOrientation::Horizontal) => Vector3::new(0.0, handle.length / 2.0, 0.0),
        (_, BarOrientation::Vertical) => Vector3::new(0.0, 0.0, handle.length / 2.0),
    };
    Some((c - half, c + half, handle.diameter))
}

/// The handle's primitives in the panel frame.
fn handle_pieces(front: &Front, size: &Vector3<f64>) -> Vec<(Shape, Isometry3<f64>)> {
    let Some(handle) = front.handle else {
        return Vec::new();
    };
    let Some(c) = handle_in_panel(front, size) else {
        return Vec::new();
    };
    let r = handle.diameter / 2.0;
    let along = match handle.orientation {
        BarOrientation::Horizontal => Vector3::y(),
        BarOrientation::Vertical => Vector3::z(),
    };
    let mut pieces = Vec::new();
    match handle.kind {
        HandleKind::Bar | HandleKind::BailPull => {
            let half = along * (handle.length / 2.0);
            pieces.push(rod(c - half, c + half, r));
            let post_r = if handle.kind == HandleKind::BailPull {
                r * 0.5
            } else {
                r * 0.8
            };
            let inset = along * (handle.length / 2.0 - 0.012).max(0.0);
            for end in [c - inset, c + inset] {
                pieces.push(rod(Vector3::new(0.0, end.y, end.z), end, post_r));
            }
        }
        HandleKind::Knob => {
            pieces.push(rod(
                Vector3::new(0.0, c.y, c.z),
                Vector3::new(c.x, c.y, c.z),
                r * 0.4,
            ));
            pieces.push(rod(
                Vector3::new(c.x - r * 0.6, c.y, c.z),
                Vector3::new(c.x + r * 0.6, c.y, c.z),
                r,
            ));
        }
        HandleKind::EdgePull => {
            // A lip standing proud of the face: a flat bar with a thin web to the panel.
            let lip = Vector3::new(0.012, 0.0, 0.0)
                + along * handle.length
                + along.cross(&Vector3::x()).abs() * handle.diameter;
            pieces.push(cuboid(c, lip.map(f64::abs)));
            let web = Vector3::new(c.x, 0.0, 0.0)
                + along * handle.length
                + along.cross(&Vector3::x()).abs() * 0.01;
            pieces.push(cuboid(Vector3::new(c.x / 2.0, c.y, c.z), web.map(f64::abs)));
        }
    }
    pieces
}

/// The static geometry near `centre` (within `radius`) as planning primitives in the room frame,
/// fronts at joint values `q`. Floor and walls are included; handles are included too (the
/// gripper must not sweep through them, though a grasp planner may ignore its own target's).
pub fn planning_scene(
    scene: &Scene,
    q: &[f64],
    centre: &Point3<f64>,
    radius: f64,
) -> Vec<Primitive> {
    let fronts: Vec<String> = scene.fronts().map(|(_, f)| f.id.clone()).collect();
    solids(scene, q)
        .into_iter()
        .filter(|s| {
            let reach = s.shape.bounding_radius();
            (Point3::from(s.room_from_shape.translation.vector) - centre).norm() <= radius + reach
                || matches!(s.part, Part::Floor | Part::Wall)
        })
        .map(|s| Primitive {
            name: match s.part {
                Part::Floor => "floor".to_string(),
                Part::Wall => "wall".to_string(),
                Part::Carcass(u) => format!("{}/carcass", scene.units[u].id),
                Part::Front(i) => fronts[i].clone(),
                Part::Handle(i) => format!("{}/handle", fronts[i]),
                Part::Clutter => "clutter".to_string(),
                Part::Robot(l) => format!("robot/{l}"),
            },
            shape: s.shape,
            frame_from_shape: s.room_from_shape,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{generate, GenerateParams};

    #[test]
    fn doors_open_outward_and_drawers_slide_out() {
        let scene = generate(11, &GenerateParams::default());
        let closed = front_truths(&scene, &[]);
        let open: Vec<f64> = scene.fronts().map(|(_, f)| f.joint.upper * 0.5).collect();
        let opened = front_truths(&scene, &open);
        for (c, o) in closed.iter().zip(&opened) {
            // The handle moves into the room, along the closed front's normal.
            let moved = (o.handle_room - c.handle_room).dot(&c.normal_room);
            assert!(moved > 0.02, "{}: handle moved {moved} m outward", c.id);
            if let Some(axis) = c.axis_room {
                // A hinge keeps the handle at its radius.
                let r = |p: &Point3<f64>| {
                    let v = p - axis.point;
                    (v - axis.direction.into_inner() * v.dot(&axis.direction)).norm()
                };
                assert!((r(&o.handle_room) - r(&c.handle_room)).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn the_planning_scene_keeps_nearby_geometry_and_names_it() {
        let scene = generate(11, &GenerateParams::default());
        let truth = &front_truths(&scene, &[])[0];
        let near = planning_scene(&scene, &[], &truth.handle_room, 1.0);
        assert!(near.iter().any(|p| p.name == truth.id));
        assert!(near
            .iter()
            .any(|p| p.name == format!("{}/handle", truth.id)));
        assert!(near.iter().any(|p| p.name == "floor"));
        let all = solids(&scene, &[]).len();
        let tiny = planning_scene(&scene, &[], &Point3::new(-50.0, -50.0, 0.0), 0.1);
        assert!(tiny.len() < all, "far away only the floor and walls remain");
        assert!(tiny.iter().all(|p| p.name == "floor" || p.name == "wall"));
    }
}
