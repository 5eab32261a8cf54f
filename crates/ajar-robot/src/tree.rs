//! A kinematic tree: links joined by fixed, revolute, continuous and prismatic joints, as in URDF.
//!
//! Each joint places its child link in its parent link with `parent_from_child(q) = origin * motion(q)`,
//! where `motion` turns about (revolute, continuous) or slides along (prismatic) the unit `axis`
//! expressed in the joint frame. Forward kinematics walks the joints in topological order, so every
//! link's pose in the root frame costs one transform product. The tree knows nothing about the
//! Stretch; [`crate::StretchModel`] maps the driver's joints onto it.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::Serialize;

use ajar_core::{Error, Result, Shape};

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointKind {
    /// Rigid.
    Fixed,
    /// Turns about its axis within limits.
    Revolute,
    /// Turns about its axis without limits.
    Continuous,
    /// Slides along its axis within limits.
    Prismatic,
}

impl JointKind {
    /// Whether the joint has a degree of freedom.
    pub fn is_moving(self) -> bool {
        !matches!(self, JointKind::Fixed)
    }
}

/// Position limits of a joint (m or rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PositionLimits {
    /// Lowest position.
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
}

impl PositionLimits {
    /// Whether `q` lies inside, with a tolerance for round-off.
    pub fn contains(&self, q: f64) -> bool {
        q >= self.lower - 1e-9 && q <= self.upper + 1e-9
    }

    /// `q` moved to the nearest position inside, where the joint would stop.
    pub fn clamp(&self, q: f64) -> f64 {
        q.clamp(self.lower, self.upper)
    }
}

/// A collision primitive attached to a link, placed by `link_from_shape`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkShape {
    /// The primitive.
    pub shape: Shape,
    /// Where it sits in the link frame.
    pub link_from_shape: Isometry3<f64>,
}

/// A rigid body of the robot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Link {
    /// Name, unique in the tree.
    pub name: String,
    /// Collision primitives (boxes, cylinders, spheres); meshes are not kept.
    pub collision: Vec<LinkShape>,
}

/// A joint between two links.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Joint {
    /// Name, unique in the tree.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Joint frame in the parent link at q = 0.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Position limits; `None` for fixed and continuous joints.
    pub limits: Option<PositionLimits>,
}

impl Joint {
    /// `parent_from_child` at position `q`.
    pub fn parent_from_child(&self, q: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Fixed => self.origin,
            JointKind::Revolute | JointKind::Continuous => {
                self.origin * UnitQuaternion::from_axis_angle(&self.axis, q)
            }
            JointKind::Prismatic => self.origin * Translation3::from(self.axis.into_inner() * q),
        }
    }
}

/// A validated tree of links and joints with one root.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KinematicTree {
    /// Name of the robot.
    pub name: String,
    links: Vec<Link>,
    joints: Vec<Joint>,
    root: usize,
    /// Joint indices in an order where every parent link is placed before its children.
    order: Vec<usize>,
    /// For every joint, its index among the moving joints (`None` for fixed joints).
    dof_index: Vec<Option<usize>>,
    dof_count: usize,
    /// For every link, the joint whose child it is (`None` for the root).
    parent_joint: Vec<Option<usize>>,
}

/// The most links (and joints) a tree may have: a Stretch has about 40, a cabinet model tens;
/// far past this a file is broken or hostile, and is refused before the tree is built.
pub const MAX_LINKS: usize = 10_000;

impl KinematicTree {
    /// Builds and validates a tree. `source` names the input (a file path) in errors.
    ///
    /// Fails on duplicate names, a joint naming an unknown link, a link with two parents, a cycle,
    /// more than one root, a non-finite number, a zero axis or inverted limits.
    pub fn new(name: &str, links: Vec<Link>, joints: Vec<Joint>, source: &str) -> Result<Self> {
        if links.len() > MAX_LINKS || joints.len() > MAX_LINKS {
            return Err(Error::invalid(
                source,
                format!(
                    "{} links and {} joints, more than the {MAX_LINKS} a model may have",
                    links.len(),
                    joints.len()
                ),
            ));
        }
        check_links(&links, source)?;
        let parent_joint = check_joints(&links, &joints, source)?;
        let root = find_root(&links, &parent_joint, source)?;
        let order = placement_order(&links, &joints, root, source)?;
        let (dof_index, dof_count) = dof_indices(&joints);
        Ok(Self {
            name: name.to_string(),
            links,
            joints,
            root,
            order,
            dof_index,
            dof_count,
            parent_joint,
        })
    }

    /// All links, in definition order.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints, in definition order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The root link (base_link for a Stretch).
    pub fn root(&self) -> &Link {
        &self.links[self.root]
    }

    /// Number of moving joints; joint position vectors have this length.
    pub fn dof_count(&self) -> usize {
        self.dof_count
    }

    /// Index of a joint among the moving joints.
    pub fn dof_index(&self, joint: usize) -> Option<usize> {
        self.dof_index[joint]
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of a joint by name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Mutable access to a joint's origin (calibration edits it).
    pub(crate) fn origin_mut(&mut self, joint: usize) -> &mut Isometry3<f64> {
        &mut self.joints[joint].origin
    }

    /// Adds a collision primitive to a link.
    pub(crate) fn push_collision(&mut self, link: usize, shape: LinkShape) {
        self.links[link].collision.push(shape);
    }

    /// The joints from the root down to `link`, root first.
    pub fn path_to(&self, link: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut current = link;
        while current != self.root {
            // Validation guarantees every non-root link has exactly one parent joint.
            let Some(j) = self.parent_joint[current] else {
                break;
            };
            path.push(j);
            current = self.joints[j].parent;
        }
        path.reverse();
        path
    }

    /// Pose of every link in the root frame, indexed like [`Self::links`].
    ///
    /// `q` holds one position per moving joint (see [`Self::dof_index`]).
    pub fn link_poses(&self, q: &[f64]) -> Result<Vec<Isometry3<f64>>> {
        if q.len() != self.dof_count {
            return Err(Error::invalid(
                "joint positions",
                format!("{} values for {} moving joints", q.len(), self.dof_count),
            ));
        }
        let mut poses = vec![Isometry3::identity(); self.links.len()];
        for &j in &self.order {
            let joint = &self.joints[j];
            let value = self.dof_index[j].map_or(0.0, |d| q[d]);
            poses[joint.child] = poses[joint.parent] * joint.parent_from_child(value);
        }
        Ok(poses)
    }
}

fn check_isometry(pose: &Isometry3<f64>, source: &str, what: &str) -> Result<()> {
    let t = pose.translation.vector;
    let q = pose.rotation.quaternion();
    if !t.iter().chain(q.coords.iter()).all(|v| v.is_finite()) {
        return Err(Error::invalid(source, format!("{what} is not finite")));
    }
    Ok(())
}

/// Checks the links: unique names, valid collision shapes with finite origins.
fn check_links(links: &[Link], source: &str) -> Result<()> {
    let mut names = std::collections::HashSet::with_capacity(links.len());
    for link in links {
        if !names.insert(link.name.as_str()) {
            return Err(Error::invalid(
                source,
                format!("link {:?} is defined twice", link.name),
            ));
        }
        for (k, shape) in link.collision.iter().enumerate() {
            shape
                .shape
                .validate(&format!("{source}: link {:?} collision {k}", link.name))?;
            check_isometry(
                &shape.link_from_shape,
                source,
                &format!("link {:?} collision {k} origin", link.name),
            )?;
        }
    }
    Ok(())
}

/// Checks the joints (unique names, existing and distinct links, one parent per link, finite
/// origins, unit axes, ordered limits) and returns, for every link, the joint whose child it is.
fn check_joints(links: &[Link], joints: &[Joint], source: &str) -> Result<Vec<Option<usize>>> {
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    let mut names = std::collections::HashSet::with_capacity(joints.len());
    for (j, joint) in joints.iter().enumerate() {
        if !names.insert(joint.name.as_str()) {
            return Err(Error::invalid(
                source,
                format!("joint {:?} is defined twice", joint.name),
            ));
        }
        if joint.parent >= links.len() || joint.child >= links.len() {
            return Err(Error::invalid(
                source,
                format!("joint {:?} refers to a missing link", joint.name),
            ));
        }
        if joint.parent == joint.child {
            return Err(Error::invalid(
                source,
                format!(
                    "joint {:?} connects link {:?} to itself",
                    joint.name, links[joint.child].name
                ),
            ));
        }
        if let Some(other) = parent_joint[joint.child] {
            return Err(Error::invalid(
                source,
                format!(
                    "link {:?} is the child of both joint {:?} and joint {:?}",
                    links[joint.child].name, joints[other].name, joint.name
                ),
            ));
        }
        parent_joint[joint.child] = Some(j);
        check_isometry(
            &joint.origin,
            source,
            &format!("joint {:?} origin", joint.name),
        )?;
        let axis = joint.axis.into_inner();
        if !axis.iter().all(|a| a.is_finite()) || (axis.norm() - 1.0).abs() > 1e-6 {
            return Err(Error::invalid(
                source,
                format!(
                    "joint {:?} axis {:?} is not a finite unit vector",
                    joint.name,
                    axis.as_slice()
                ),
            ));
        }
        if let Some(limits) = joint.limits {
            if !limits.lower.is_finite() || !limits.upper.is_finite() || limits.lower > limits.upper
            {
                return Err(Error::invalid(
                    source,
                    format!(
                        "joint {:?} has limits [{}, {}]",
                        joint.name, limits.lower, limits.upper
                    ),
                ));
            }
        }
    }
    Ok(parent_joint)
}

/// The one link without a parent joint.
fn find_root(links: &[Link], parent_joint: &[Option<usize>], source: &str) -> Result<usize> {
    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [root] => *root,
        [] => {
            return Err(Error::invalid(
                source,
                "the joints contain a cycle: every link has a parent, so there is no root link",
            ))
        }
        many => {
            let names: Vec<&str> = many.iter().map(|&l| links[l].name.as_str()).collect();
            return Err(Error::invalid(
                source,
                format!(
                    "the links form {} separate trees (roots {names:?}); expected one",
                    many.len()
                ),
            ));
        }
    };
    Ok(root)
}

/// Joint indices in an order where every parent link is placed before its children, walking
/// out from the root; fails when a joint is never reached (its link sits on a cycle).
fn placement_order(
    links: &[Link],
    joints: &[Joint],
    root: usize,
    source: &str,
) -> Result<Vec<usize>> {
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (j, joint) in joints.iter().enumerate() {
        children[joint.parent].push(j);
    }
    let mut order = Vec::with_capacity(joints.len());
    let mut frontier = vec![root];
    while let Some(link) = frontier.pop() {
        for &j in &children[link] {
            order.push(j);
            frontier.push(joints[j].child);
        }
    }
    if order.len() != joints.len() {
        let placed: Vec<bool> = {
            let mut placed = vec![false; joints.len()];
            order.iter().for_each(|&j| placed[j] = true);
            placed
        };
        let stuck = (0..joints.len())
            .find(|&j| !placed[j])
            .map(|j| joints[j].name.clone());
        return Err(Error::invalid(
            source,
            format!(
                "the joints contain a cycle (through joint {:?})",
                stuck.unwrap_or_default()
            ),
        ));
    }
    Ok(order)
}

/// For every joint its index among the moving joints (`None` for fixed ones), and their count.
fn dof_indices(joints: &[Joint]) -> (Vec<Option<usize>>, usize) {
    let mut dof_index = vec![None; joints.len()];
    let mut dof_count = 0;
    for (j, joint) in joints.iter().enumerate() {
        if joint.kind.is_moving() {
            dof_index[j] = Some(dof_count);
            dof_count += 1;
        }
    }
    (dof_index, dof_count)
}
