//! A hand as data: a palm box and fingers of revolute joints, each joint moving one link
//! (a capsule along the link's z axis), actuated joints as degrees of freedom and coupled
//! joints that follow one of them (`q = ratio · q_dof + offset`). Files are TOML
//! (`assets/hands/*.toml`); limits in degrees there, radians here.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::error::{HandError, config};

/// What drives a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drive {
    /// Its own actuator: degree of freedom `dof` of the hand.
    Dof(usize),
    /// Coupled to degree of freedom `dof` by a linkage or a mimic: `q = ratio · q_dof + offset`.
    Coupled {
        /// The degree of freedom it follows.
        dof: usize,
        /// Ratio.
        ratio: f64,
        /// Offset, rad.
        offset: f64,
    },
}

/// One revolute joint and the link it moves.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Name, unique in the hand.
    pub name: String,
    /// Rotation axis in the link frame.
    pub axis: Unit<Vector3<f64>>,
    /// Where the joint sits in its parent link's frame (the palm's for the first joint of a
    /// finger: then in the finger's base frame), m.
    pub origin: Vector3<f64>,
    /// Lower limit, rad.
    pub lower: f64,
    /// Upper limit, rad.
    pub upper: f64,
    /// Largest actuator torque, N·m (for a coupled joint: carried by its linkage).
    pub max_torque: f64,
    /// Reflected rotor inertia of the actuator, kg·m².
    pub armature: f64,
    /// Viscous friction, N·m·s/rad.
    pub damping: f64,
    /// Link length along z from this joint, m (the capsule's segment).
    pub length: f64,
    /// Capsule radius, m.
    pub radius: f64,
    /// Link mass, kg.
    pub mass: f64,
    /// What drives it.
    pub drive: Drive,
}

impl Joint {
    /// The degree of freedom this joint follows and at what ratio (1 for an actuated joint):
    /// its column in a Jacobian over degrees of freedom, its share of a torque by virtual work.
    pub fn follows(&self) -> (usize, f64) {
        match self.drive {
            Drive::Dof(d) => (d, 1.0),
            Drive::Coupled { dof, ratio, .. } => (dof, ratio),
        }
    }
}

/// One finger: a chain of joints from a base frame on the palm.
#[derive(Debug, Clone, PartialEq)]
pub struct Finger {
    /// Name (thumb, index, …).
    pub name: String,
    /// The finger's base frame in the palm frame.
    pub palm_from_base: Isometry3<f64>,
    /// Its joints, from the palm out.
    pub joints: Vec<Joint>,
    /// The fingertip point in the last link's frame, m.
    pub tip: Vector3<f64>,
}

impl Finger {
    /// The degrees of freedom this finger's joints follow, in order, each once.
    pub fn dofs(&self) -> Vec<usize> {
        let mut out = Vec::new();
        for j in &self.joints {
            let d = match j.drive {
                Drive::Dof(d) | Drive::Coupled { dof: d, .. } => d,
            };
            if !out.contains(&d) {
                out.push(d);
            }
        }
        out
    }
}

/// The palm: a box in the palm frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Palm {
    /// Half extents, m.
    pub half_extents: Vector3<f64>,
    /// Centre in the palm frame, m.
    pub centre: Vector3<f64>,
    /// Mass, kg.
    pub mass: f64,
}

/// A hand: palm, fingers, and its degrees of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct HandModel {
    /// Name.
    pub name: String,
    /// Where its numbers come from (and which are assumed).
    pub source: String,
    /// The palm.
    pub palm: Palm,
    /// The fingers.
    pub fingers: Vec<Finger>,
    /// Degree-of-freedom names (the actuated joints' names), in order.
    pub dof_names: Vec<String>,
    /// Lower and upper limit of each degree of freedom, rad.
    pub dof_limits: Vec<(f64, f64)>,
    /// Largest torque of each degree of freedom, N·m.
    pub dof_max_torque: Vec<f64>,
}

/// The hands Gauntlet ships.
pub const EMBEDDED: [(&str, &str); 4] = [
    (
        "hit-dlr",
        include_str!("../../../assets/hands/hit_dlr.toml"),
    ),
    ("sah", include_str!("../../../assets/hands/sah.toml")),
    ("sdh", include_str!("../../../assets/hands/sdh.toml")),
    // The operator's hand of the fingertip mapping (tools/gen_human_hand.py writes it).
    ("human", include_str!("../../../assets/hands/human.toml")),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileHand {
    name: String,
    source: String,
    palm: FilePalm,
    fingers: Vec<FileFinger>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePalm {
    half_extents: [f64; 3],
    centre: [f64; 3],
    mass: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileFinger {
    name: String,
    origin: [f64; 3],
    #[serde(default)]
    rpy_deg: [f64; 3],
    tip: Option<[f64; 3]>,
    joints: Vec<FileJoint>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileJoint {
    name: String,
    axis: [f64; 3],
    origin: Option<[f64; 3]>,
    lower_deg: f64,
    upper_deg: f64,
    max_torque: f64,
    #[serde(default)]
    armature: f64,
    #[serde(default)]
    damping: f64,
    length: f64,
    radius: f64,
    mass: f64,
    coupled: Option<FileCoupling>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileCoupling {
    to: String,
    ratio: f64,
    #[serde(default)]
    offset_deg: f64,
}

fn vec3(v: [f64; 3]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

impl HandModel {
    /// One of the shipped hands by name (`hit-dlr`, `sah`, `sdh`, and `human`: the operator's
    /// hand of the fingertip mapping).
    pub fn embedded(name: &str) -> Result<Self, HandError> {
        let text = crate::error::shipped(&EMBEDDED, name, "hand")?;
        Self::from_toml(text, &format!("embedded: {name}"))
    }

    /// Parse and check a hand file; `origin` names it in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, HandError> {
        let file: FileHand = toml::from_str(text).map_err(|e| config(origin, e.to_string()))?;
        Self::build(file, origin)
    }

    fn build(file: FileHand, origin: &str) -> Result<Self, HandError> {
        let positive = |what: String, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(config(
                    origin,
                    format!("{what} = {v} must be a positive number"),
                ))
            }
        };
        let non_negative = |what: String, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(config(
                    origin,
                    format!("{what} = {v} must be zero or positive"),
                ))
            }
        };
        let all_finite = |what: String, v: &[f64]| {
            if v.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(config(origin, format!("{what} = {v:?} must be finite")))
            }
        };
        positive("palm.mass".into(), file.palm.mass)?;
        for (i, h) in file.palm.half_extents.iter().enumerate() {
            positive(format!("palm.half_extents[{i}]"), *h)?;
        }
        all_finite("palm.centre".into(), &file.palm.centre)?;
        // Degrees of freedom first (a coupled joint may follow one declared after it).
        let mut dof_names = Vec::new();
        let mut dof_limits = Vec::new();
        let mut dof_max_torque = Vec::new();
        let mut seen = Vec::new();
        for f in &file.fingers {
            for j in &f.joints {
                if seen.contains(&j.name) {
                    return Err(config(
                        origin,
                        format!("joint {:?} is declared twice", j.name),
                    ));
                }
                seen.push(j.name.clone());
                if j.coupled.is_none() {
                    dof_names.push(j.name.clone());
                    dof_limits.push((j.lower_deg.to_radians(), j.upper_deg.to_radians()));
                    dof_max_torque.push(j.max_torque);
                }
            }
        }
        if dof_names.is_empty() {
            return Err(config(origin, "the hand has no actuated joint"));
        }
        let mut fingers = Vec::new();
        for f in file.fingers {
            let at = |k: &str| format!("finger {:?} {k}", f.name);
            all_finite(at("origin"), &f.origin)?;
            all_finite(at("rpy_deg"), &f.rpy_deg)?;
            if f.joints.is_empty() {
                return Err(config(origin, format!("finger {:?} has no joint", f.name)));
            }
            let [r, p, y] = f.rpy_deg.map(f64::to_radians);
            let palm_from_base = Isometry3::from_parts(
                Translation3::from(vec3(f.origin)),
                UnitQuaternion::from_euler_angles(r, p, y),
            );
            let mut joints: Vec<Joint> = Vec::new();
            for j in f.joints {
                let at = |k: &str| format!("joint {:?} {k}", j.name);
                all_finite(at("axis"), &j.axis)?;
                let axis = Unit::try_new(vec3(j.axis), 1e-9)
                    .ok_or_else(|| config(origin, format!("{} is zero", at("axis"))))?;
                let joint_origin = match j.origin {
                    Some(o) => {
                        all_finite(at("origin"), &o)?;
                        vec3(o)
                    }
                    None => Vector3::new(0.0, 0.0, joints.last().map_or(0.0, |p| p.length)),
                };
                if !(j.lower_deg.is_finite()
                    && j.upper_deg.is_finite()
                    && j.lower_deg < j.upper_deg)
                {
                    return Err(config(
                        origin,
                        format!(
                            "{} = {}…{} deg must be finite, lower < upper",
                            at("limits"),
                            j.lower_deg,
                            j.upper_deg
                        ),
                    ));
                }
                positive(at("max_torque"), j.max_torque)?;
                positive(at("radius"), j.radius)?;
                positive(at("mass"), j.mass)?;
                non_negative(at("length"), j.length)?;
                non_negative(at("armature"), j.armature)?;
                non_negative(at("damping"), j.damping)?;
                let drive = match &j.coupled {
                    None => Drive::Dof(dof_index(&dof_names, &j.name)),
                    Some(c) => {
                        if !(c.ratio.is_finite() && c.ratio != 0.0 && c.offset_deg.is_finite()) {
                            return Err(config(
                                origin,
                                format!(
                                    "{} ratio {} offset {} deg must be finite, ratio non-zero",
                                    at("coupled"),
                                    c.ratio,
                                    c.offset_deg
                                ),
                            ));
                        }
                        let Some(dof) = dof_names.iter().position(|n| *n == c.to) else {
                            return Err(config(
                                origin,
                                format!(
                                    "{} to {:?}: no actuated joint of that name",
                                    at("coupled"),
                                    c.to
                                ),
                            ));
                        };
                        Drive::Coupled {
                            dof,
                            ratio: c.ratio,
                            offset: c.offset_deg.to_radians(),
                        }
                    }
                };
                joints.push(Joint {
                    name: j.name,
                    axis,
                    origin: joint_origin,
                    lower: j.lower_deg.to_radians(),
                    upper: j.upper_deg.to_radians(),
                    max_torque: j.max_torque,
                    armature: j.armature,
                    damping: j.damping,
                    length: j.length,
                    radius: j.radius,
                    mass: j.mass,
                    drive,
                });
            }
            let tip = match f.tip {
                Some(t) => {
                    all_finite(format!("finger {:?} tip", f.name), &t)?;
                    vec3(t)
                }
                None => Vector3::new(0.0, 0.0, joints.last().map_or(0.0, |j| j.length)),
            };
            fingers.push(Finger {
                name: f.name,
                palm_from_base,
                joints,
                tip,
            });
        }
        Ok(Self {
            name: file.name,
            source: file.source,
            palm: Palm {
                half_extents: vec3(file.palm.half_extents),
                centre: vec3(file.palm.centre),
                mass: file.palm.mass,
            },
            fingers,
            dof_names,
            dof_limits,
            dof_max_torque,
        })
    }

    /// The same hand `k` times as large (every length, the palm and the capsules; masses by
    /// k³): e.g. a human hand model from an anthropomorphic one, scaled to an operator.
    pub fn scaled(&self, k: f64) -> Self {
        let mut m = self.clone();
        m.name = format!("{} × {k:.3}", self.name);
        m.palm.half_extents *= k;
        m.palm.centre *= k;
        m.palm.mass *= k.powi(3);
        for f in &mut m.fingers {
            f.palm_from_base.translation.vector *= k;
            f.tip *= k;
            for j in &mut f.joints {
                j.origin *= k;
                j.length *= k;
                j.radius *= k;
                j.mass *= k.powi(3);
            }
        }
        m
    }

    /// Number of degrees of freedom.
    pub fn dofs(&self) -> usize {
        self.dof_names.len()
    }

    /// Number of joints (actuated and coupled).
    pub fn joints(&self) -> usize {
        self.fingers.iter().map(|f| f.joints.len()).sum()
    }

    /// The degree of freedom named `name`.
    pub fn dof(&self, name: &str) -> Option<usize> {
        self.dof_names.iter().position(|n| n == name)
    }

    /// The finger named `name`.
    pub fn finger(&self, name: &str) -> Option<usize> {
        self.fingers.iter().position(|f| f.name == name)
    }

    /// `dofs` clamped into their limits.
    pub fn clamp(&self, dofs: &mut [f64]) {
        for (q, (lo, hi)) in dofs.iter_mut().zip(&self.dof_limits) {
            *q = q.clamp(*lo, *hi);
        }
    }

    /// Every joint's angle from the degrees of freedom (fingers in order, joints in order).
    pub fn joint_angles(&self, dofs: &[f64], out: &mut Vec<f64>) {
        out.clear();
        for f in &self.fingers {
            for j in &f.joints {
                out.push(joint_angle(j, dofs));
            }
        }
    }
}

fn dof_index(names: &[String], name: &str) -> usize {
    names.iter().position(|n| n == name).unwrap_or(0)
}

/// The angle of `joint` for these degrees of freedom, rad.
pub fn joint_angle(joint: &Joint, dofs: &[f64]) -> f64 {
    match joint.drive {
        Drive::Dof(d) => dofs[d],
        Drive::Coupled { dof, ratio, offset } => ratio * dofs[dof] + offset,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_human_hand_is_the_sah_at_human_size_with_human_finger_ranges() {
        let human = HandModel::embedded("human").unwrap();
        let sah = HandModel::embedded("sah").unwrap().scaled(1.0 / 1.4);
        assert_eq!(human.dof_names, sah.dof_names);
        // The same kinematics: every fingertip where the scaled SAH's is, straight and bent
        // within both hands' ranges (the distal couplings differ: bend the medial joints only
        // where the couplings agree, at 0).
        let mut q = vec![0.0; human.dofs()];
        for (d, n) in human.dof_names.iter().enumerate() {
            if n.ends_with("proximal") || n == "thumb_base" {
                q[d] = 0.5;
            }
        }
        for qq in [vec![0.0; human.dofs()], q] {
            for (a, b) in human.fingers.iter().zip(&sah.fingers) {
                let (ta, tb) = (crate::kin::fingertip(a, &qq), crate::kin::fingertip(b, &qq));
                assert!((ta - tb).norm() < 1e-9, "{}: {ta} vs {tb}", a.name);
            }
        }
        // Lin, Wu & Huang (REFERENCES.md): MCP 0-90, PIP 0-110 deg, the DIP at 2/3 of the PIP.
        for f in ["index", "middle", "ring"] {
            let lim = |j: &str| human.dof_limits[human.dof(&format!("{f}_{j}")).unwrap()];
            assert!((lim("proximal").1.to_degrees() - 90.0).abs() < 1e-9);
            assert!((lim("medial").1.to_degrees() - 110.0).abs() < 1e-9);
            let finger = &human.fingers[human.finger(f).unwrap()];
            let distal = finger.joints.last().unwrap();
            assert!((distal.follows().1 - 2.0 / 3.0).abs() < 1e-12, "{f}");
        }
    }

    #[test]
    fn shipped_hands_parse_with_their_published_degrees_of_freedom() {
        let dlr = HandModel::embedded("hit-dlr").unwrap();
        // Seed 001: four fingers of 3 DOF + the thumb's base DOF = 13; 4 joints per finger.
        assert_eq!(dlr.fingers.len(), 4);
        assert_eq!(dlr.dofs(), 13);
        assert_eq!(dlr.joints(), 17);
        let sah = HandModel::embedded("sah").unwrap();
        // Seed 002 / REFERENCES: 17 joints, 13 DOF.
        assert_eq!((sah.joints(), sah.dofs()), (17, 13));
        let sdh = HandModel::embedded("sdh").unwrap();
        // The URDF: 8 revolute joints, finger_21 mimics the knuckle -> 7 DOF.
        assert_eq!((sdh.joints(), sdh.dofs()), (8, 7));
        assert!(
            HandModel::embedded("nope")
                .unwrap_err()
                .to_string()
                .contains("hit-dlr")
        );
    }

    #[test]
    fn unknown_keys_and_bad_values_are_refused_by_name() {
        let text = include_str!("../../../assets/hands/hit_dlr.toml");
        let bad = text.replacen("mass = ", "masss = ", 1);
        assert!(
            HandModel::from_toml(&bad, "f.toml")
                .unwrap_err()
                .to_string()
                .contains("masss")
        );
        let bad = text.replacen("ratio = 1.047619", "ratio = nan", 1);
        let e = HandModel::from_toml(&bad, "f.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("f.toml") && e.contains("ratio"), "{e}");
        let bad = text.replacen("to = \"index_medial\"", "to = \"index_nothing\"", 1);
        let e = HandModel::from_toml(&bad, "f.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("index_nothing"), "{e}");
        let bad = text.replacen("upper_deg = 90", "upper_deg = -90", 1);
        assert!(
            HandModel::from_toml(&bad, "f.toml")
                .unwrap_err()
                .to_string()
                .contains("lower < upper")
        );
    }

    #[test]
    fn coupled_joints_follow_their_degree_of_freedom() {
        let dlr = HandModel::embedded("hit-dlr").unwrap();
        let mut q = vec![0.0; dlr.dofs()];
        let medial = dlr.dof("index_medial").unwrap();
        q[medial] = 0.5;
        let mut angles = Vec::new();
        dlr.joint_angles(&q, &mut angles);
        let f = dlr.finger("index").unwrap();
        let offset: usize = dlr.fingers[..f].iter().map(|f| f.joints.len()).sum();
        let distal = dlr.fingers[f]
            .joints
            .iter()
            .position(|j| j.name == "index_distal")
            .unwrap();
        // GraspIt's DLR.xml: θ4 = 1.047619·θ3 (+ 90° of DH frame offset, not a joint angle).
        assert!((angles[offset + distal] - 1.047619 * 0.5).abs() < 1e-12);
    }
}
