//! URDF → serial chain → forward kinematics.

use nalgebra::{Isometry3, SMatrix, SVector, Translation3, Unit, UnitQuaternion, Vector3};

/// Errors from reading a chain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// The URDF text does not parse.
    #[error("URDF does not parse: {0}")]
    Urdf(String),
    /// A named link is not in the robot.
    #[error("link `{0}` is not in the URDF")]
    NoLink(String),
    /// `tip` is not below `base`.
    #[error("link `{tip}` is not below `{base}`")]
    NotConnected {
        /// Base link.
        base: String,
        /// Tip link.
        tip: String,
    },
    /// A joint type this crate does not handle.
    #[error("joint `{joint}` has unsupported type {kind}")]
    Unsupported {
        /// Joint name.
        joint: String,
        /// Its type.
        kind: String,
    },
    /// A joint with unusable limits or axis.
    #[error("joint `{joint}`: {reason}")]
    BadJoint {
        /// Joint name.
        joint: String,
        /// What is wrong.
        reason: String,
    },
}

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Rigid.
    Fixed,
    /// Rotation about a unit axis (revolute or continuous).
    Revolute(Unit<Vector3<f64>>),
    /// Translation along a unit axis.
    Prismatic(Unit<Vector3<f64>>),
}

/// Limits of a movable joint, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimit {
    /// Lowest position (−∞ for continuous joints).
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Largest speed.
    pub velocity: f64,
    /// Largest torque or force.
    pub effort: f64,
}

#[derive(Debug, Clone)]
struct Link {
    name: String,
    origin: Isometry3<f64>,
    kind: JointKind,
    /// Which chain variable drives the joint, and how: value = multiplier · q[index] + offset
    /// (1 and 0 for an independent joint; a URDF `<mimic>` otherwise). `None` when fixed.
    var: Option<(usize, f64, f64)>,
}

/// A serial chain from a base link to a tip link.
#[derive(Debug, Clone)]
pub struct Chain {
    links: Vec<Link>,
    movable: Vec<String>,
    limits: Vec<JointLimit>,
}

impl Chain {
    /// The chain from `base` to `tip` in a URDF document.
    pub fn from_urdf(urdf: &str, base: &str, tip: &str) -> Result<Self, KinematicsError> {
        let robot =
            urdf_rs::read_from_string(urdf).map_err(|e| KinematicsError::Urdf(e.to_string()))?;
        for l in [base, tip] {
            if !robot.links.iter().any(|k| k.name == l) {
                return Err(KinematicsError::NoLink(l.to_owned()));
            }
        }
        let mut path = Vec::new();
        let mut at = tip.to_owned();
        while at != base {
            let j = robot
                .joints
                .iter()
                .find(|j| j.child.link == at)
                .ok_or_else(|| KinematicsError::NotConnected {
                    base: base.to_owned(),
                    tip: tip.to_owned(),
                })?;
            path.push(j);
            at = j.parent.link.clone();
        }
        path.reverse();
        // Mimic joints follow another joint of the chain and are not variables of their own.
        let independent: Vec<&str> = path
            .iter()
            .filter(|j| j.mimic.is_none() && !matches!(j.joint_type, urdf_rs::JointType::Fixed))
            .map(|j| j.name.as_str())
            .collect();
        let mut links = Vec::new();
        let mut movable = Vec::new();
        let mut limits = Vec::new();
        for j in path {
            let [x, y, z] = *j.origin.xyz;
            let [r, p, yaw] = *j.origin.rpy;
            let origin = Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_euler_angles(r, p, yaw),
            );
            let axis = || {
                let a = Vector3::from(*j.axis.xyz);
                if a.norm() < 1e-9 || !a.iter().all(|v| v.is_finite()) {
                    return Err(KinematicsError::BadJoint {
                        joint: j.name.clone(),
                        reason: format!("axis {a:?} is not a direction"),
                    });
                }
                Ok(Unit::new_normalize(a))
            };
            let kind = match j.joint_type {
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    JointKind::Revolute(axis()?)
                }
                urdf_rs::JointType::Prismatic => JointKind::Prismatic(axis()?),
                ref other => {
                    return Err(KinematicsError::Unsupported {
                        joint: j.name.clone(),
                        kind: format!("{other:?}"),
                    });
                }
            };
            let mut var = None;
            if kind != JointKind::Fixed
                && let Some(m) = &j.mimic
            {
                let Some(k) = independent.iter().position(|n| *n == m.joint) else {
                    return Err(KinematicsError::BadJoint {
                        joint: j.name.clone(),
                        reason: format!(
                            "mimics `{}`, which is not an independent joint of this chain",
                            m.joint
                        ),
                    });
                };
                let (mul, off) = (m.multiplier.unwrap_or(1.0), m.offset.unwrap_or(0.0));
                if !(mul.is_finite() && off.is_finite()) {
                    return Err(KinematicsError::BadJoint {
                        joint: j.name.clone(),
                        reason: format!("mimic multiplier {mul} / offset {off} not finite"),
                    });
                }
                var = Some((k, mul, off));
            } else if kind != JointKind::Fixed {
                var = Some((movable.len(), 1.0, 0.0));
                let continuous = matches!(j.joint_type, urdf_rs::JointType::Continuous);
                let l = JointLimit {
                    lower: if continuous {
                        f64::NEG_INFINITY
                    } else {
                        j.limit.lower
                    },
                    upper: if continuous {
                        f64::INFINITY
                    } else {
                        j.limit.upper
                    },
                    velocity: j.limit.velocity,
                    effort: j.limit.effort,
                };
                let usable = l.lower < l.upper && l.velocity.is_finite() && l.velocity > 0.0;
                if !usable {
                    return Err(KinematicsError::BadJoint {
                        joint: j.name.clone(),
                        reason: format!(
                            "limits lower {} upper {} velocity {} are not usable",
                            l.lower, l.upper, l.velocity
                        ),
                    });
                }
                movable.push(j.name.clone());
                limits.push(l);
            }
            links.push(Link {
                name: j.child.link.clone(),
                origin,
                kind,
                var,
            });
        }
        Ok(Self {
            links,
            movable,
            limits,
        })
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.movable.len()
    }

    /// Names of the movable joints, base to tip.
    pub fn joint_names(&self) -> &[String] {
        &self.movable
    }

    /// Limits of the movable joints, base to tip.
    pub fn limits(&self) -> &[JointLimit] {
        &self.limits
    }

    /// Pose of the tip in the base frame for joint values `q` (base to tip; missing values
    /// count as 0). Allocates nothing.
    pub fn forward(&self, q: &[f64]) -> Isometry3<f64> {
        self.walk(q, |_, _| {})
    }

    /// Like [`Chain::forward`], also handing each link's pose (name, pose in base) to `visit`.
    pub fn walk(&self, q: &[f64], mut visit: impl FnMut(&str, &Isometry3<f64>)) -> Isometry3<f64> {
        let mut pose = Isometry3::identity();
        for l in &self.links {
            pose *= l.origin;
            let value = l.var.map_or(0.0, |(k, mul, off)| {
                mul * q.get(k).copied().unwrap_or(0.0) + off
            });
            match l.kind {
                JointKind::Fixed => {}
                JointKind::Revolute(axis) => pose *= UnitQuaternion::from_axis_angle(&axis, value),
                JointKind::Prismatic(axis) => pose *= Translation3::from(axis.into_inner() * value),
            }
            visit(&l.name, &pose);
        }
        pose
    }

    /// The tip pose and the geometric Jacobian at `q`: column `k` is the tip's linear
    /// (rows 0–2) and angular (rows 3–5) velocity in the base frame per unit speed of joint
    /// `k` (mimic joints add to the column of the joint they follow). Allocates nothing.
    pub fn jacobian<const N: usize>(
        &self,
        q: &SVector<f64, N>,
    ) -> (Isometry3<f64>, SMatrix<f64, 6, N>) {
        let tip = self.forward(q.as_slice());
        let mut j = SMatrix::<f64, 6, N>::zeros();
        let mut pose = Isometry3::identity();
        for l in &self.links {
            pose *= l.origin;
            let Some((k, mul, off)) = l.var else {
                continue;
            };
            if k >= N {
                continue;
            }
            let value = mul * q[k] + off;
            match l.kind {
                JointKind::Fixed => {}
                JointKind::Revolute(axis) => {
                    let z = pose.rotation * axis.into_inner();
                    let r = tip.translation.vector - pose.translation.vector;
                    let lin = z.cross(&r) * mul;
                    for i in 0..3 {
                        j[(i, k)] += lin[i];
                        j[(i + 3, k)] += z[i] * mul;
                    }
                    pose *= UnitQuaternion::from_axis_angle(&axis, value);
                }
                JointKind::Prismatic(axis) => {
                    let z = pose.rotation * axis.into_inner();
                    for i in 0..3 {
                        j[(i, k)] += z[i] * mul;
                    }
                    pose *= Translation3::from(axis.into_inner() * value);
                }
            }
        }
        (tip, j)
    }

    /// For each link of [`Chain::link_names`], how many of the chain's variables move it
    /// (the joints before it: variables `0..count`).
    pub fn link_dof_counts(&self) -> Vec<usize> {
        let mut count = 0;
        self.links
            .iter()
            .map(|l| {
                if let Some((k, _, _)) = l.var {
                    count = count.max(k + 1);
                }
                count
            })
            .collect()
    }

    /// Names of the links the chain passes through, base side first (the base link itself not
    /// included).
    pub fn link_names(&self) -> impl Iterator<Item = &str> {
        self.links.iter().map(|l| l.name.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix4;
    use proptest::prelude::*;

    const URDF: &str = include_str!("../../../assets/robots/ur3e_gripper.urdf");

    /// Standard DH: Rz(θ) Tz(d) Tx(a) Rx(α), UR3e table from REFERENCES.md.
    #[rustfmt::skip]
    fn dh(q: &[f64; 6]) -> Matrix4<f64> {
        let a = [0.0, -0.24355, -0.2132, 0.0, 0.0, 0.0];
        let d = [0.15185, 0.0, 0.0, 0.13105, 0.08535, 0.0921];
        let alpha = [std::f64::consts::FRAC_PI_2, 0.0, 0.0, std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2, 0.0];
        let mut t = Matrix4::identity();
        for i in 0..6 {
            let (st, ct) = q[i].sin_cos();
            let (sa, ca) = alpha[i].sin_cos();
            t *= Matrix4::new(
                ct, -st * ca, st * sa, a[i] * ct,
                st, ct * ca, -ct * sa, a[i] * st,
                0.0, sa, ca, d[i],
                0.0, 0.0, 0.0, 1.0,
            );
        }
        t
    }

    proptest! {
        #[test]
        fn urdf_fk_equals_dh_product(q in proptest::array::uniform6(-6.3f64..6.3)) {
            let chain = Chain::from_urdf(URDF, "base_link", "tool0").unwrap();
            let m = chain.forward(&q).to_homogeneous();
            let r = dh(&q);
            prop_assert!((m - r).abs().max() < 1e-12, "{m} vs {r}");
        }
    }

    #[test]
    fn limits_and_names_come_from_the_urdf() {
        let chain = Chain::from_urdf(URDF, "base_link", "tcp").unwrap();
        assert_eq!(chain.dof(), 6);
        assert_eq!(chain.joint_names()[2], "elbow_joint");
        assert!((chain.limits()[2].upper - std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(chain.limits()[5].effort, 12.0);
        let tcp = chain.forward(&[0.0; 6]);
        let flange = Chain::from_urdf(URDF, "base_link", "tool0")
            .unwrap()
            .forward(&[0.0; 6]);
        assert!(
            ((flange.inverse() * tcp).translation.vector - Vector3::new(0.0, 0.0, 0.14)).norm()
                < 1e-12
        );
    }

    #[test]
    fn a_joint_without_limits_is_refused() {
        // A revolute joint with no <limit> has velocity 0: no supervisor could be built on it.
        let stripped = URDF.replacen(
            r#"<limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.141592653589793" effort="28"/>"#,
            "",
            1,
        );
        assert_ne!(stripped, URDF);
        assert!(matches!(
            Chain::from_urdf(&stripped, "base_link", "tcp"),
            Err(KinematicsError::BadJoint { joint, .. }) if joint == "elbow_joint"
        ));
    }

    #[test]
    fn bad_documents_are_errors() {
        assert!(matches!(
            Chain::from_urdf("<robot", "a", "b"),
            Err(KinematicsError::Urdf(_))
        ));
        assert!(matches!(
            Chain::from_urdf(URDF, "base_link", "nope"),
            Err(KinematicsError::NoLink(_))
        ));
        assert!(matches!(
            Chain::from_urdf(URDF, "tool0", "base_link"),
            Err(KinematicsError::NotConnected { .. })
        ));
    }
}
