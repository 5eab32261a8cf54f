//! One step of the physical world, in named phases: where the robot's body is, what geometry is
//! near its arm and near the rest of its body, the contact forces, the grasp spring, the fronts'
//! joint integration and the robot's motors. The order of the phases (and of every sum within them) is the model's.

use nalgebra::{Isometry3, Point3, Vector3};

use ajar_core::Shape;
use ajar_robot::{CollisionSphere, Configuration};

use super::bodies::{Collision, JointLoads, Physics, Touched, EFFORT_FULL_SCALE_A};

/// A shape near a group of robot spheres, with its bounding box in the room.
struct Candidate {
    shape: Shape,
    pose: Isometry3<f64>,
    /// Centre and half extents of its axis-aligned bounding box.
    centre: Point3<f64>,
    half: Vector3<f64>,
    /// The front it moves with (`None` for fixed geometry).
    owner: Option<usize>,
    /// Whether it is a front's handle.
    handle: bool,
}

impl Candidate {
    /// Whether a sphere at `p` of `radius` may touch it (their boxes overlap).
    fn near(&self, p: &Point3<f64>, radius: f64) -> bool {
        ((p - self.centre).abs() - self.half).max() <= radius
    }
}

/// A penalty contact between a robot sphere and a candidate: force (N), the shape's outward
/// normal, the surface point.
struct Contact {
    force_n: f64,
    normal: Vector3<f64>,
    surface: Point3<f64>,
}

/// Penetration of a sphere into a shape: (depth, outward normal, surface point), if touching.
fn sphere_contact(
    shape: &Shape,
    world_from_shape: &Isometry3<f64>,
    centre: &Point3<f64>,
    radius: f64,
) -> Option<(f64, Vector3<f64>, Point3<f64>)> {
    let (distance, normal, surface) = ajar_core::distance_to_point(shape, world_from_shape, centre);
    let depth = radius - distance;
    (depth > 0.0).then_some((depth, normal, surface))
}

/// Where the robot's body is at the start of a step (room frame).
struct BodyAtStep {
    /// Direction a lift motion moves the grasp centre.
    lift_axis: Vector3<f64>,
    /// Direction an arm motion moves the grasp centre.
    arm_axis: Vector3<f64>,
    /// Every arm collision sphere's centre.
    spheres: Vec<Point3<f64>>,
    /// Every body collision sphere's centre (base, mast, lift carriage, head).
    body_spheres: Vec<Point3<f64>>,
    /// A point on the wrist-yaw axis and its direction.
    wrist_point: Point3<f64>,
    wrist_axis: Vector3<f64>,
    room_from_grasp: Isometry3<f64>,
    /// Across the fingers (the grasp frame's y).
    across: Vector3<f64>,
}

/// What the contacts and the grasp do in one step.
struct StepForces {
    /// Generalised force on each front (scene order).
    generalised: Vec<f64>,
    /// Total force on the robot.
    robot_force: Vector3<f64>,
    /// Torque about the wrist-yaw axis.
    wrist_torque: f64,
    /// Largest force against a closing finger.
    finger_force: f64,
    /// Largest single contact force.
    max_contact: f64,
    /// Contacts past [`COLLISION_N`] that are collisions: (link, force, what it touched).
    collisions: Vec<(usize, f64, Touched)>,
}

/// A contact at least this strong (N) is a collision: a link pressing on something, not a brush.
pub(super) const COLLISION_N: f64 = 10.0;

impl Physics {
    /// Advances the world by one step with the robot's joints and base moving at the given
    /// velocities (the motor model may slow the lift and arm when something pushes back).
    /// Returns the velocities actually applied to (lift, arm).
    pub fn step(
        &mut self,
        joint_velocity: &Configuration,
        base_velocity: (f64, f64),
    ) -> (f64, f64) {
        let mut body = self.body_at_step();
        let front_poses: Vec<Isometry3<f64>> = (0..self.fronts.len())
            .map(|i| self.room_from_panel_at(i, self.state[i].q))
            .collect();
        let candidates = self.geometry_near(&body.spheres, &self.spheres, &front_poses, true);
        let mut forces = self.contact_forces(&body, &candidates);
        let near_body =
            self.geometry_near(&body.body_spheres, &self.body_spheres, &front_poses, false);
        self.body_contact_forces(&body, &near_body, &mut forces);
        self.record_collisions(&forces.collisions);
        self.pull_grasp_spring(&body, &front_poses, &mut forces);
        self.previous_sphere_world = std::mem::take(&mut body.spheres);
        self.previous_body_world = std::mem::take(&mut body.body_spheres);
        self.integrate_fronts(&forces.generalised);
        self.drive_robot(joint_velocity, base_velocity, &body, &forces)
    }

    /// A collision is counted when a link starts pressing on something (it was not the step
    /// before); a link held against it is one collision, not one a millisecond.
    fn record_collisions(&mut self, now: &[(usize, f64, Touched)]) {
        let links = self.model.tree().links();
        let mut pressing: Vec<(usize, Touched)> = Vec::new();
        for &(link, force_n, touched) in now {
            if pressing.contains(&(link, touched)) {
                continue;
            }
            pressing.push((link, touched));
            if !self.pressing.contains(&(link, touched)) {
                self.collisions.push(Collision {
                    time_s: self.time_s,
                    link: links[link].name.clone(),
                    touched,
                    force_n,
                });
            }
        }
        self.pressing = pressing;
    }

    /// Phase 1: the robot's body at the current joints and base.
    fn body_at_step(&self) -> BodyAtStep {
        let (_, jacobian) = self.model.grasp_center_whole_body(&self.base, &self.joints);
        let lift_axis = Vector3::new(jacobian[(0, 2)], jacobian[(1, 2)], jacobian[(2, 2)]);
        let arm_axis = Vector3::new(jacobian[(0, 3)], jacobian[(1, 3)], jacobian[(2, 3)]);
        let poses = self.link_poses();
        let spheres = self.place(&self.spheres, &poses);
        let body_spheres = self.place(&self.body_spheres, &poses);
        let (wrist_point, wrist_axis) = self.wrist_yaw_axis(&poses);
        let room_from_grasp = self.room_from_grasp();
        let across = room_from_grasp.rotation * Vector3::y();
        BodyAtStep {
            lift_axis,
            arm_axis,
            spheres,
            body_spheres,
            wrist_point,
            wrist_axis,
            room_from_grasp,
            across,
        }
    }

    /// Phase 2: only geometry near a group of spheres (the arm's, the body's) can touch it;
    /// gather it once per step, with poses. The floor only with `with_floor` (the body stands
    /// on it).
    fn geometry_near(
        &self,
        spheres: &[Point3<f64>],
        model_spheres: &[CollisionSphere],
        front_poses: &[Isometry3<f64>],
        with_floor: bool,
    ) -> Vec<Candidate> {
        let mut candidates: Vec<Candidate> = Vec::new();
        if spheres.is_empty() {
            return candidates;
        }
        let max_radius = model_spheres.iter().map(|s| s.radius).fold(0.0, f64::max);
        let (lo, hi) = spheres.iter().fold(
            (
                Vector3::repeat(f64::INFINITY),
                Vector3::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)),
        );
        // The group's box, and a shape's: near when they overlap.
        let (group_centre, group_half) = ((lo + hi) / 2.0, (hi - lo) / 2.0);
        let near = |centre: &Point3<f64>, half: &Vector3<f64>| {
            ((centre.coords - group_centre).abs() - half - group_half).max() <= max_radius
        };
        for solid in &self.statics {
            if (with_floor || !solid.floor) && near(&solid.centre, &solid.half) {
                candidates.push(Candidate {
                    shape: solid.shape,
                    pose: solid.pose,
                    centre: solid.centre,
                    half: solid.half,
                    owner: None,
                    handle: false,
                });
            }
        }
        for (i, body) in self.fronts.iter().enumerate() {
            for (shape, panel_from_shape, handle) in &body.parts {
                let pose = front_poses[i] * panel_from_shape;
                let centre = Point3::from(pose.translation.vector);
                let half = shape.aabb_half_extents(&pose.rotation);
                if near(&centre, &half) {
                    candidates.push(Candidate {
                        shape: *shape,
                        pose,
                        centre,
                        half,
                        owner: Some(i),
                        handle: *handle,
                    });
                }
            }
        }
        candidates
    }

    /// The penalty contact of a robot sphere at `p` moving at `v_sphere` with a candidate, if
    /// they touch.
    fn contact(
        &self,
        candidate: &Candidate,
        p: &Point3<f64>,
        v_sphere: &Vector3<f64>,
        radius: f64,
    ) -> Option<Contact> {
        let (depth, normal, surface) =
            sphere_contact(&candidate.shape, &candidate.pose, p, radius)?;
        let v_rel = match candidate.owner {
            Some(i) => v_sphere - self.point_velocity(i, &surface),
            None => *v_sphere,
        };
        let force_n = (self.params.contact_stiffness * depth
            - self.params.contact_damping * v_rel.dot(&normal))
        .max(0.0);
        Some(Contact {
            force_n,
            normal,
            surface,
        })
    }

    /// Phase 3: penalty contacts between the arm's spheres and the geometry near them.
    fn contact_forces(&self, body: &BodyAtStep, candidates: &[Candidate]) -> StepForces {
        let dt = self.params.dt;
        let mut forces = StepForces {
            generalised: vec![0.0; self.fronts.len()],
            robot_force: Vector3::zeros(),
            wrist_torque: 0.0,
            finger_force: 0.0,
            max_contact: 0.0,
            collisions: Vec::new(),
        };
        for (s, (sphere, p)) in self.spheres.iter().zip(&body.spheres).enumerate() {
            let v_sphere = (p - self.previous_sphere_world.get(s).copied().unwrap_or(*p)) / dt;
            for candidate in candidates {
                if !candidate.near(p, sphere.radius) {
                    continue;
                }
                let (owner, handle) = (candidate.owner, candidate.handle);
                // The fingers' hold on a grasped handle is the grasp spring's (friction-capped)
                // alone; their spheres do not also hook the bar.
                if handle && self.on_finger[s] && self.grasp.is_some_and(|g| Some(g.front) == owner)
                {
                    continue;
                }
                let Some(Contact {
                    force_n: f,
                    normal,
                    surface,
                }) = self.contact(candidate, p, &v_sphere, sphere.radius)
                else {
                    continue;
                };
                forces.robot_force += normal * f;
                if self.on_finger[s] && !handle {
                    // Only the part of the force against the finger's closing motion (toward
                    // the middle, across the gripper) loads the servo; along a panel it slides.
                    let side =
                        (p.coords - body.room_from_grasp.translation.vector).dot(&body.across);
                    let closing = -body.across * side.signum();
                    forces.finger_force = forces
                        .finger_force
                        .max((-normal.dot(&closing)).max(0.0) * f);
                }
                if self.beyond_wrist_yaw[s] {
                    forces.wrist_torque += (p - body.wrist_point)
                        .cross(&(normal * f))
                        .dot(&body.wrist_axis);
                }
                // The gripper's work is to press on fronts and their handles; anything else
                // it presses, and anything any other link presses, is a collision.
                let counts = !(self.on_gripper[s] && owner.is_some());
                self.press(
                    &mut forces,
                    sphere.link,
                    owner,
                    (f, &normal, &surface),
                    counts,
                );
            }
        }
        forces
    }

    /// Phase 3b: the rest of the body. A front pressed by the base, the mast or the head is
    /// pushed back (a door swung into the robot stops there); the base is too heavy for it to
    /// move, and of the body's motors only the lift's feels a push, on its carriage, along the
    /// lift. Every press past [`COLLISION_N`] is a collision.
    fn body_contact_forces(
        &self,
        body: &BodyAtStep,
        candidates: &[Candidate],
        forces: &mut StepForces,
    ) {
        if candidates.is_empty() {
            return;
        }
        let dt = self.params.dt;
        for (s, (sphere, p)) in self.body_spheres.iter().zip(&body.body_spheres).enumerate() {
            let v_sphere = (p - self.previous_body_world.get(s).copied().unwrap_or(*p)) / dt;
            for candidate in candidates {
                if !candidate.near(p, sphere.radius) {
                    continue;
                }
                let owner = candidate.owner;
                let Some(Contact {
                    force_n: f,
                    normal,
                    surface,
                }) = self.contact(candidate, p, &v_sphere, sphere.radius)
                else {
                    continue;
                };
                if self.body_on_lift[s] {
                    forces.robot_force += body.lift_axis * (normal * f).dot(&body.lift_axis);
                }
                self.press(forces, sphere.link, owner, (f, &normal, &surface), true);
            }
        }
    }

    /// What every contact does, of the arm or the body: `link` presses with `force_n` along
    /// `normal` at `surface` on its front (if `owner`), which it pushes; the largest contact is
    /// kept, and one past [`COLLISION_N`] that `counts` is a collision.
    fn press(
        &self,
        forces: &mut StepForces,
        link: usize,
        owner: Option<usize>,
        (force_n, normal, surface): (f64, &Vector3<f64>, &Point3<f64>),
        counts: bool,
    ) {
        forces.max_contact = forces.max_contact.max(force_n);
        if counts && force_n >= COLLISION_N {
            let touched = owner.map_or(Touched::Fixed, Touched::Front);
            forces.collisions.push((link, force_n, touched));
        }
        if let Some(i) = owner {
            forces.generalised[i] -= self.generalised(i, surface, &(normal * force_n));
        }
    }

    /// Phase 4: the grasp spring. Across the fingers (grasp y, the closing direction) the squeeze
    /// holds the bar rigidly; along the approach (x) and along the pads (z) friction caps the
    /// force and the bar slides past it. A bar slid out of the fingers is no longer held.
    fn pull_grasp_spring(
        &mut self,
        body: &BodyAtStep,
        front_poses: &[Isometry3<f64>],
        forces: &mut StepForces,
    ) {
        let Some(mut grasp) = self.grasp else {
            return;
        };
        let room_from_grasp = body.room_from_grasp;
        let held = front_poses[grasp.front] * Point3::from(grasp.in_panel);
        let finger = room_from_grasp * Point3::from(grasp.in_gripper);
        let stretch_local = room_from_grasp.inverse_transform_vector(&(finger - held));
        let k = self.params.grasp_stiffness;
        let mut sliding = Vector3::new(stretch_local.x, 0.0, stretch_local.z) * k;
        if sliding.norm() > grasp.capacity_n {
            // Friction gives: the handle slides in the fingers until the spring holds.
            let excess = sliding.normalize() * (sliding.norm() - grasp.capacity_n) / k;
            grasp.in_gripper -= excess;
            grasp.slipped_m += excess.norm();
            sliding = sliding.normalize() * grasp.capacity_n;
        }
        let force_local = Vector3::new(sliding.x, stretch_local.y * k, sliding.z);
        let force = room_from_grasp.rotation * force_local;
        forces.generalised[grasp.front] += self.generalised(grasp.front, &held, &force);
        forces.robot_force -= force;
        forces.wrist_torque -= (finger - body.wrist_point)
            .cross(&force)
            .dot(&body.wrist_axis);
        // Out past the fingertips, or slid off the pads along them: the grasp is lost.
        let out = grasp.in_gripper;
        self.grasp = if out.x > 0.025 || out.z.abs() > grasp.along_margin_m {
            None
        } else {
            Some(grasp)
        };
    }

    /// Phase 5: every front's joint, semi-implicit Euler with spring, damping, Coulomb
    /// stiction/friction and inelastic limits.
    fn integrate_fronts(&mut self, generalised: &[f64]) {
        let dt = self.params.dt;
        for (i, body) in self.fronts.iter().enumerate() {
            let st = &mut self.state[i];
            let drive = generalised[i] - body.stiffness * (st.q - body.rest) - body.damping * st.qd;
            if st.qd.abs() < 1e-4 && drive.abs() <= body.friction {
                st.qd = 0.0;
            } else {
                let direction = if st.qd.abs() >= 1e-4 {
                    st.qd.signum()
                } else {
                    drive.signum()
                };
                let new_qd = st.qd + (drive - body.friction * direction) / body.inertia * dt;
                // Kinetic friction stops a front; it never reverses it within a step.
                st.qd = if st.qd != 0.0 && new_qd.signum() != st.qd.signum() {
                    0.0
                } else {
                    new_qd
                };
            }
            st.q += st.qd * dt;
            if st.q < body.lower {
                st.q = body.lower;
                st.qd = st.qd.max(0.0);
            } else if st.q > body.upper {
                st.q = body.upper;
                st.qd = st.qd.min(0.0);
            }
        }
    }

    /// Phase 6: the robot. Position-controlled joints, slowed when the load nears the motor's
    /// limit, and the base driven open loop. Returns the (lift, arm) velocities applied.
    fn drive_robot(
        &mut self,
        joint_velocity: &Configuration,
        base_velocity: (f64, f64),
        body: &BodyAtStep,
        forces: &StepForces,
    ) -> (f64, f64) {
        let dt = self.params.dt;
        let lift_load = forces.robot_force.dot(&body.lift_axis);
        let arm_load = forces.robot_force.dot(&body.arm_axis);
        self.loads = JointLoads {
            lift_n: lift_load,
            arm_n: arm_load,
            max_contact_n: forces.max_contact,
            wrist_yaw_nm: forces.wrist_torque,
            finger_n: forces.finger_force,
        };
        let stall = |velocity: f64, load: f64, full: f64| {
            if velocity * load < 0.0 {
                velocity * (1.0 - load.abs() / full).max(0.0)
            } else {
                velocity
            }
        };
        let lift_v = stall(
            joint_velocity.lift,
            lift_load,
            EFFORT_FULL_SCALE_A * self.params.lift_force_per_amp,
        );
        let arm_v = stall(
            joint_velocity.arm,
            arm_load,
            EFFORT_FULL_SCALE_A * self.params.arm_force_per_amp,
        );
        let q = &mut self.joints;
        q.lift += lift_v * dt;
        q.arm += arm_v * dt;
        q.wrist_yaw += joint_velocity.wrist_yaw * dt;
        q.wrist_pitch += joint_velocity.wrist_pitch * dt;
        q.wrist_roll += joint_velocity.wrist_roll * dt;
        q.gripper += joint_velocity.gripper * dt;
        q.head_pan += joint_velocity.head_pan * dt;
        q.head_tilt += joint_velocity.head_tilt * dt;
        let (forward, turn) = base_velocity;
        let yaw = self.base.yaw + 0.5 * turn * dt;
        self.base.x += forward * yaw.cos() * dt;
        self.base.y += forward * yaw.sin() * dt;
        self.base.yaw += turn * dt;
        self.time_s += dt;
        (lift_v, arm_v)
    }
}
