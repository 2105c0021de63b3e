//! Collision checking with `parry3d` (f64): each robot's links as the primitive shapes of its
//! URDF (collision shapes, else visual; a link whose geometry is a mesh is refused, never
//! skipped), a scene of boxes, and checks of self, robot–robot and
//! robot–environment pairs with a clearance margin, every call. A bounding-sphere test skips
//! pairs that are far apart; the hot path allocates nothing.

mod shape;

use gauntlet_kinematics::Chain;
use nalgebra::Isometry3;

pub use shape::CollisionError;
use shape::{Part, iso, part, to_parry};

/// Most robots one checker (and one guard) watches in a swept check: their configurations
/// are kept on the stack.
pub const MAX_ROBOTS: usize = 8;

/// A body of the checker: a robot link or a scene object.
#[derive(Debug, Clone)]
struct Body {
    name: String,
    /// Robot index (`None`: scene).
    robot: Option<usize>,
    /// Position along the robot's chain (0 = base).
    index: usize,
    /// How many of the robot's joint variables move this body (0 for the base and the scene).
    dofs: usize,
    parts: Vec<Part>,
    /// A scene body's pose in the world (its parts are placed in this frame): the identity
    /// but for one moved by [`CollisionChecker::move_body`].
    world: Isometry3<f64>,
}

/// A robot placed in the world.
#[derive(Debug, Clone)]
pub struct RobotModel {
    /// Its name (for reports).
    pub name: String,
    chain: Chain,
    base: Isometry3<f64>,
    /// Chain link index (+1; 0 is the base link) of each body of this robot.
    bodies: Vec<usize>,
    /// For each chain link, how many joint variables move it.
    dof_counts: Vec<usize>,
}

impl RobotModel {
    /// Its kinematic chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Where its base stands in the world.
    pub fn base(&self) -> &Isometry3<f64> {
        &self.base
    }

    /// The tip's pose in the world for joint values `q`.
    pub fn tcp_in_world(&self, q: &[f64]) -> Isometry3<f64> {
        self.base * self.chain.forward(q)
    }
}

/// An axis-aligned box of the scene (a table, a wall of a box), world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneBox {
    /// Name, for reports.
    pub name: &'static str,
    /// Centre, m.
    pub center: [f64; 3],
    /// Full size along x, y, z, m.
    pub size: [f64; 3],
}

/// The first colliding pair found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// One body, by index: [`CollisionChecker::body_name`] names it ("robot/link" or the scene
    /// object's name). Indices, not names, so that a refusal in the control loop allocates
    /// nothing.
    pub a: usize,
    /// The other.
    pub b: usize,
    /// Which kind of pair.
    pub kind: ContactKind,
    /// Their distance, m (below the margin in force; 0 for a pair that cannot be measured,
    /// which counts as touching).
    pub distance: f64,
}

/// The kind of a colliding pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ContactKind {
    /// Two links of one robot.
    SelfCollision,
    /// Links of two robots.
    RobotRobot,
    /// A link and the scene.
    Environment,
}

/// Checks configurations of several robots against each other and a scene.
#[derive(Debug, Clone)]
pub struct CollisionChecker {
    robots: Vec<RobotModel>,
    bodies: Vec<Body>,
    /// Pairs of body indices checked, after the allowed-collision filtering.
    pairs: Vec<(usize, usize)>,
    /// World pose of each body, reused between calls.
    poses: Vec<Isometry3<f64>>,
    margin: f64,
}

impl CollisionChecker {
    /// An empty world with clearance `margin` (m): bodies closer than that count as touching.
    pub fn new(margin: f64) -> Self {
        Self {
            robots: Vec::new(),
            bodies: Vec::new(),
            pairs: Vec::new(),
            poses: Vec::new(),
            margin: margin.max(0.0),
        }
    }

    /// Add a robot: the chain `base` → `tip` of `urdf`, its base at `base_pose` in the world.
    /// Returns its index.
    pub fn add_robot(
        &mut self,
        name: &str,
        urdf: &str,
        base: &str,
        tip: &str,
        base_pose: Isometry3<f64>,
    ) -> Result<usize, CollisionError> {
        let chain =
            Chain::from_urdf(urdf, base, tip).map_err(|e| CollisionError::Model(e.to_string()))?;
        let robot =
            urdf_rs::read_from_string(urdf).map_err(|e| CollisionError::Model(e.to_string()))?;
        let r = self.robots.len();
        let mut bodies = Vec::new();
        // Built aside and added only once every link is modelled: a refused robot leaves
        // nothing behind.
        let mut new_bodies = Vec::new();
        let links: Vec<String> = std::iter::once(base.to_owned())
            .chain(chain.link_names().map(str::to_owned))
            .collect();
        let dof_counts: Vec<usize> = std::iter::once(0).chain(chain.link_dof_counts()).collect();
        for (index, link_name) in links.iter().enumerate() {
            let Some(link) = robot.links.iter().find(|l| &l.name == link_name) else {
                continue;
            };
            let (role, shapes): (_, Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)>) =
                if link.collision.is_empty() {
                    let v = link.visual.iter().map(|v| (&v.origin, &v.geometry));
                    ("visual", v.collect())
                } else {
                    let c = link.collision.iter().map(|c| (&c.origin, &c.geometry));
                    ("collision", c.collect())
                };
            let parts = shapes
                .into_iter()
                .map(|(o, g)| part(iso(o), g, link_name, role))
                .collect::<Result<Vec<_>, _>>()?;
            // A link with no geometry at all (a frame such as `tcp`) has nothing to check.
            if parts.is_empty() {
                continue;
            }
            bodies.push(index);
            new_bodies.push(Body {
                name: format!("{name}/{link_name}"),
                robot: Some(r),
                index,
                dofs: dof_counts[index],
                parts,
                world: Isometry3::identity(),
            });
        }
        self.poses
            .extend(new_bodies.iter().map(|_| Isometry3::identity()));
        self.bodies.extend(new_bodies);
        let dof_counts = chain.link_dof_counts();
        self.robots.push(RobotModel {
            name: name.to_owned(),
            chain,
            base: base_pose,
            bodies,
            dof_counts,
        });
        self.rebuild_pairs();
        Ok(r)
    }

    /// Add a box to the scene.
    pub fn add_box(&mut self, b: SceneBox) -> Result<(), CollisionError> {
        self.add_body(b.name, &[b]).map(drop)
    }

    /// Add a rigid scene body made of boxes (`boxes`' centres in the body's own frame, which
    /// starts at the world's), that [`CollisionChecker::move_body`] can move: a drawer's tray.
    /// Returns its index.
    pub fn add_body(&mut self, name: &str, boxes: &[SceneBox]) -> Result<usize, CollisionError> {
        let mut parts = Vec::new();
        for b in boxes {
            let g = urdf_rs::Geometry::Box {
                size: urdf_rs::Vec3(b.size),
            };
            let local = Isometry3::translation(b.center[0], b.center[1], b.center[2]);
            parts.push(part(local, &g, b.name, "scene")?);
        }
        if parts.is_empty() {
            return Err(CollisionError::Model(format!("{name}: a body of no boxes")));
        }
        self.bodies.push(Body {
            name: name.to_owned(),
            robot: None,
            index: 0,
            dofs: 0,
            parts,
            world: Isometry3::identity(),
        });
        self.poses.push(Isometry3::identity());
        self.rebuild_pairs();
        Ok(self.bodies.len() - 1)
    }

    /// Move scene body `body` (an index from [`CollisionChecker::add_body`]) to `pose` in the
    /// world: every later check sees it there. A robot's link, or an index that is no body,
    /// is left alone (false).
    pub fn move_body(&mut self, body: usize, pose: Isometry3<f64>) -> bool {
        match self.bodies.get_mut(body) {
            Some(b) if b.robot.is_none() => {
                b.world = pose;
                true
            }
            _ => false,
        }
    }

    /// The robots, in the order they were added.
    pub fn robots(&self) -> &[RobotModel] {
        &self.robots
    }

    /// Which pairs are checked: every pair of bodies, except two links of one robot next to each
    /// other on the chain (their shapes meet at the joint), and a robot's base link against the
    /// scene (it stands on the table). Pairs of one robot that collide in every one of 200 random
    /// configurations (shapes that always overlap) are left out too, as MoveIt's setup
    /// assistant does.
    fn rebuild_pairs(&mut self) {
        self.pairs.clear();
        for a in 0..self.bodies.len() {
            for b in a + 1..self.bodies.len() {
                let (x, y) = (&self.bodies[a], &self.bodies[b]);
                let keep = match (x.robot, y.robot) {
                    (None, None) => false,
                    (Some(r), Some(s)) if r == s => {
                        let bodies = &self.robots[r].bodies;
                        let pa = bodies.iter().position(|i| *i == x.index);
                        let pb = bodies.iter().position(|i| *i == y.index);
                        matches!((pa, pb), (Some(pa), Some(pb)) if pa.abs_diff(pb) > 1)
                    }
                    (Some(_), None) => x.index != 0,
                    (None, Some(_)) => y.index != 0,
                    _ => true,
                };
                if keep {
                    self.pairs.push((a, b));
                }
            }
        }
        // Self pairs that always overlap.
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        let mut always: Vec<bool> = self
            .pairs
            .iter()
            .map(|(a, b)| {
                self.bodies[*a].robot.is_some() && self.bodies[*a].robot == self.bodies[*b].robot
            })
            .collect();
        if always.iter().any(|x| *x) {
            for _ in 0..200 {
                let qs: Vec<Vec<f64>> = self
                    .robots
                    .iter()
                    .map(|r| {
                        r.chain
                            .limits()
                            .iter()
                            .map(|l| {
                                state ^= state << 13;
                                state ^= state >> 7;
                                state ^= state << 17;
                                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                                let (lo, hi) = (
                                    l.lower.max(-std::f64::consts::PI),
                                    l.upper.min(std::f64::consts::PI),
                                );
                                lo + u * (hi - lo)
                            })
                            .collect()
                    })
                    .collect();
                let refs: Vec<&[f64]> = qs.iter().map(Vec::as_slice).collect();
                self.place(&refs);
                for (k, (a, b)) in self.pairs.iter().enumerate() {
                    if always[k] && !self.touching(*a, *b) {
                        always[k] = false;
                    }
                }
            }
        }
        let mut k = 0;
        self.pairs.retain(|_| {
            let keep = !always[k];
            k += 1;
            keep
        });
    }

    /// Put every body at its world pose for joint values `q[r]` of robot `r`.
    fn place(&mut self, q: &[&[f64]]) {
        for (i, body) in self.bodies.iter().enumerate() {
            if body.robot.is_none() {
                self.poses[i] = body.world;
            }
        }
        for (r, robot) in self.robots.iter().enumerate() {
            let qr = q.get(r).copied().unwrap_or(&[]);
            let base = robot.base;
            // Index 0 is the base link itself.
            let mut at = 0usize;
            let bodies = &self.bodies;
            let poses = &mut self.poses;
            let set = |index: usize, pose: &Isometry3<f64>, poses: &mut Vec<Isometry3<f64>>| {
                for (i, b) in bodies.iter().enumerate() {
                    if b.robot == Some(r) && b.index == index {
                        poses[i] = base * pose;
                    }
                }
            };
            set(0, &Isometry3::identity(), poses);
            robot.chain.walk(qr, |_, pose| {
                at += 1;
                set(at, pose, poses);
            });
        }
    }

    fn touching(&self, a: usize, b: usize) -> bool {
        self.gap(a, b).is_some()
    }

    /// The distance of two bodies if it is below the margin (`Some(0)` for a shape pair that
    /// cannot be measured: never silently unchecked).
    fn gap(&self, a: usize, b: usize) -> Option<f64> {
        let (x, y) = (&self.bodies[a], &self.bodies[b]);
        for p in &x.parts {
            let pp = self.poses[a] * p.local;
            for q in &y.parts {
                let pq = self.poses[b] * q.local;
                let gap = (pp.translation.vector - pq.translation.vector).norm();
                if gap > p.radius + q.radius + self.margin {
                    continue;
                }
                match parry3d_f64::query::distance(
                    &to_parry(&pp),
                    p.shape.as_ref(),
                    &to_parry(&pq),
                    q.shape.as_ref(),
                ) {
                    Ok(d) if d.distance > self.margin => {}
                    Ok(d) => return Some(d.distance.max(0.0)),
                    // An unsupported pair is treated as touching: never silently unchecked.
                    Err(_) => return Some(0.0),
                }
            }
        }
        None
    }

    /// The first pair closer than the margin for joint values `q[r]` of each robot, if any.
    pub fn check(&mut self, q: &[&[f64]]) -> Option<Contact> {
        self.check_involving(q, None)
    }

    /// Like [`CollisionChecker::check`], but only the pairs with a link of robot `robot` (all
    /// pairs for `None`): what changes when only that robot's configuration is new.
    pub fn check_involving(&mut self, q: &[&[f64]], robot: Option<usize>) -> Option<Contact> {
        self.first_contact(q, robot)
    }

    /// Like [`CollisionChecker::check_involving`] for robot `robot` at `q`, covering its
    /// motion to `q[robot] + dq` along the straight joint-space line: each pair's margin grows by
    /// how far the pair can come together on the way — Σ |dq_k| · lever_k over the joints that
    /// move one body relative to the other (all joints moving the link, against the scene or
    /// another robot; the joints between them, for two links of the robot), lever_k being the
    /// largest distance from joint k's axis point to a shape it moves, taken at both ends of the
    /// way. If nothing is found, every configuration on the way is free.
    pub fn check_swept(&mut self, q: &[&[f64]], robot: usize, dq: &[f64]) -> Option<Contact> {
        const MAX_DOF: usize = 16;
        let mut lever = [0.0f64; MAX_DOF];
        let qr = q.get(robot).copied().unwrap_or(&[]);
        // The far end of the way, on the stack.
        let mut end_buf = [0.0f64; MAX_DOF];
        let n_end = qr.len().min(MAX_DOF);
        for (k, e) in end_buf.iter_mut().enumerate().take(n_end) {
            *e = qr[k] + dq.get(k).copied().unwrap_or(0.0);
        }
        let end = &end_buf[..n_end];
        // The far end first, then `q` itself, which leaves the bodies placed at `q` for the
        // pair checks below.
        for ends in [end, qr] {
            let mut with_end: [&[f64]; MAX_ROBOTS] = [&[]; MAX_ROBOTS];
            for (k, c) in q.iter().take(MAX_ROBOTS).enumerate() {
                with_end[k] = if k == robot { ends } else { c };
            }
            self.place(&with_end[..q.len().min(MAX_ROBOTS)]);
            let model = &self.robots[robot];
            // Joint k's axis point: the origin of the first link it moves.
            let mut axis = [nalgebra::Vector3::zeros(); MAX_DOF];
            let mut seen = 0usize;
            let mut i = 0usize;
            model.chain.walk(ends, |_, pose| {
                let count = model.dof_counts.get(i).copied().unwrap_or(seen);
                while seen < count && seen < MAX_DOF {
                    axis[seen] = (model.base * pose).translation.vector;
                    seen += 1;
                }
                i += 1;
            });
            for (b, body) in self.bodies.iter().enumerate() {
                if body.robot != Some(robot) {
                    continue;
                }
                for part in &body.parts {
                    let c = (self.poses[b] * part.local).translation.vector;
                    for k in 0..body.dofs.min(MAX_DOF) {
                        lever[k] = lever[k].max((c - axis[k]).norm() + part.radius);
                    }
                }
            }
        }
        let moved = |from: usize, to: usize| -> f64 {
            (from..to.min(MAX_DOF))
                .map(|k| dq.get(k).map_or(0.0, |d| d.abs()) * lever[k])
                .sum()
        };
        let base = self.margin;
        for &(a, b) in &self.pairs {
            let (x, y) = (&self.bodies[a], &self.bodies[b]);
            let pad = match (x.robot == Some(robot), y.robot == Some(robot)) {
                (false, false) => continue,
                (true, true) => moved(x.dofs.min(y.dofs), x.dofs.max(y.dofs)),
                (true, false) => moved(0, x.dofs),
                (false, true) => moved(0, y.dofs),
            };
            self.margin = base + pad;
            let hit = self.gap(a, b);
            self.margin = base;
            if let Some(d) = hit {
                return Some(self.contact(a, b, d));
            }
        }
        None
    }

    /// Like [`CollisionChecker::check_involving`] with the clearance margin grown by `extra`
    /// for every pair (hysteresis: a held arm resumes only with room to spare).
    pub fn check_with_margin(
        &mut self,
        q: &[&[f64]],
        robot: Option<usize>,
        extra: f64,
    ) -> Option<Contact> {
        let base = self.margin;
        self.margin = base + extra.max(0.0);
        let found = self.first_contact(q, robot);
        self.margin = base;
        found
    }

    /// The name of body `i` of a [`Contact`] ("robot/link", or the scene object's name; `"?"`
    /// for an index that is not a body).
    pub fn body_name(&self, i: usize) -> &str {
        self.bodies.get(i).map_or("?", |b| b.name.as_str())
    }

    /// Every body's name, by index.
    pub fn body_names(&self) -> impl Iterator<Item = &str> {
        self.bodies.iter().map(|b| b.name.as_str())
    }

    /// `a – b`, the names of a contact's bodies, for messages.
    pub fn describe(&self, c: &Contact) -> String {
        format!("{} – {}", self.body_name(c.a), self.body_name(c.b))
    }

    fn contact(&self, a: usize, b: usize, distance: f64) -> Contact {
        let (x, y) = (&self.bodies[a], &self.bodies[b]);
        let kind = match (x.robot, y.robot) {
            (Some(r), Some(s)) if r == s => ContactKind::SelfCollision,
            (Some(_), Some(_)) => ContactKind::RobotRobot,
            _ => ContactKind::Environment,
        };
        Contact {
            a,
            b,
            kind,
            distance,
        }
    }

    fn first_contact(&mut self, q: &[&[f64]], robot: Option<usize>) -> Option<Contact> {
        self.place(q);
        for &(a, b) in &self.pairs {
            if let Some(r) = robot
                && self.bodies[a].robot != Some(r)
                && self.bodies[b].robot != Some(r)
            {
                continue;
            }
            if let Some(d) = self.gap(a, b) {
                return Some(self.contact(a, b, d));
            }
        }
        None
    }

    /// The nearest other body to robot `robot` — another robot or the scene, among the pairs
    /// the checker checks; its own links are left out — for joint values `q[r]` of each robot:
    /// the two bodies and their distance (0 if they overlap).
    /// Every pair is measured — no early exit — so this is for analysis (a report's clearance
    /// figure), not for the control loop.
    pub fn clearance(&mut self, q: &[&[f64]], robot: usize) -> Option<Contact> {
        self.nearest(q, robot, |_| true)
    }

    /// Like [`CollisionChecker::clearance`], among the scene bodies `among` only (indices from
    /// [`CollisionChecker::add_body`]): how near robot `robot` comes to a moving body.
    pub fn clearance_to(&mut self, q: &[&[f64]], robot: usize, among: &[usize]) -> Option<Contact> {
        self.nearest(q, robot, |b| among.contains(&b))
    }

    fn nearest(
        &mut self,
        q: &[&[f64]],
        robot: usize,
        other: impl Fn(usize) -> bool,
    ) -> Option<Contact> {
        self.place(q);
        let mut best: Option<Contact> = None;
        for &(a, b) in &self.pairs {
            let (x, y) = (self.bodies[a].robot, self.bodies[b].robot);
            if (x != Some(robot) && y != Some(robot)) || x == y {
                continue;
            }
            if !other(if x == Some(robot) { b } else { a }) {
                continue;
            }
            let d = self.distance(a, b);
            if best.is_none_or(|c| d < c.distance) {
                best = Some(self.contact(a, b, d));
            }
        }
        best
    }

    /// The distance of two placed bodies (0 for shapes that overlap or cannot be measured).
    fn distance(&self, a: usize, b: usize) -> f64 {
        let (x, y) = (&self.bodies[a], &self.bodies[b]);
        let mut best = f64::INFINITY;
        for p in &x.parts {
            let pp = self.poses[a] * p.local;
            for q in &y.parts {
                let pq = self.poses[b] * q.local;
                let d = parry3d_f64::query::distance(
                    &to_parry(&pp),
                    p.shape.as_ref(),
                    &to_parry(&pq),
                    q.shape.as_ref(),
                )
                .map_or(0.0, |d| d.distance.max(0.0));
                best = best.min(d);
            }
        }
        best
    }

    /// Pairs checked per call.
    pub fn pair_count(&self) -> usize {
        self.pairs.len()
    }
}

#[cfg(test)]
mod tests;
