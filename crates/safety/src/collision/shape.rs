//! A link's URDF geometry as the checker's parts: boxes, cylinders, capsules and spheres become
//! parry shapes with a bounding radius; a mesh is refused, naming the link and the file.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rot3, Vec3};
use parry3d_f64::shape::SharedShape;

/// Errors building a collision model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// The URDF does not parse or the chain cannot be built.
    #[error("collision model: {0}")]
    Model(String),
    /// A shape with unusable dimensions.
    #[error("collision model: link `{link}`: {reason}")]
    BadShape {
        /// The link.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// A link whose geometry Gauntlet does not model (a mesh): refused, never skipped, so that
    /// no link of a robot goes unchecked.
    #[error(
        "link `{link}`: its {role} geometry is a mesh (`{file}`), which the \
         collision guard does not model; the robot is refused rather than the link left \
         unchecked (replace the mesh by boxes, cylinders, capsules or spheres)"
    )]
    Unmodelled {
        /// The link.
        link: String,
        /// `collision`, or `visual` where the link has no collision element and its visual
        /// geometry stands in.
        role: &'static str,
        /// The mesh's file name as the URDF gives it.
        file: String,
    },
}

/// One primitive shape fixed to a link (or to the world, for the scene).
#[derive(Clone)]
pub(super) struct Part {
    /// Pose in the link frame.
    pub(super) local: Isometry3<f64>,
    pub(super) shape: SharedShape,
    /// Radius of a sphere about `local`'s origin that holds the shape.
    pub(super) radius: f64,
}

impl std::fmt::Debug for Part {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Part")
            .field("radius", &self.radius)
            .finish_non_exhaustive()
    }
}

pub(super) fn part(
    local: Isometry3<f64>,
    g: &urdf_rs::Geometry,
    link: &str,
    role: &'static str,
) -> Result<Part, CollisionError> {
    let bad = |reason: String| CollisionError::BadShape {
        link: link.to_owned(),
        reason,
    };
    let ok = |v: f64| v.is_finite() && v > 0.0;
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            let [x, y, z] = **size;
            if !(ok(x) && ok(y) && ok(z)) {
                return Err(bad(format!("box size {x} {y} {z}")));
            }
            Part {
                local,
                shape: SharedShape::cuboid(x / 2.0, y / 2.0, z / 2.0),
                radius: (x * x + y * y + z * z).sqrt() / 2.0,
            }
        }
        urdf_rs::Geometry::Cylinder { radius, length }
        | urdf_rs::Geometry::Capsule { radius, length } => {
            if !(ok(*radius) && ok(*length)) {
                return Err(bad(format!("cylinder radius {radius} length {length}")));
            }
            // URDF cylinders run along z, parry's along y: turn y onto z.
            let along_z = local
                * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            let capsule = matches!(g, urdf_rs::Geometry::Capsule { .. });
            Part {
                local: along_z,
                shape: if capsule {
                    SharedShape::capsule_y(length / 2.0, *radius)
                } else {
                    SharedShape::cylinder(length / 2.0, *radius)
                },
                radius: (radius * radius + length * length / 4.0).sqrt()
                    + if capsule { *radius } else { 0.0 },
            }
        }
        urdf_rs::Geometry::Sphere { radius } => {
            if !ok(*radius) {
                return Err(bad(format!("sphere radius {radius}")));
            }
            Part {
                local,
                shape: SharedShape::ball(*radius),
                radius: *radius,
            }
        }
        urdf_rs::Geometry::Mesh { filename, .. } => {
            return Err(CollisionError::Unmodelled {
                link: link.to_owned(),
                role,
                file: filename.clone(),
            });
        }
    })
}

pub(super) fn iso(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = *p.xyz;
    let [r, pi, yaw] = *p.rpy;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, yaw),
    )
}

pub(super) fn to_parry(p: &Isometry3<f64>) -> Pose {
    let t = p.translation.vector;
    let q = p.rotation.coords;
    Pose::from_parts(
        Vec3::new(t.x, t.y, t.z),
        Rot3::from_xyzw(q.x, q.y, q.z, q.w),
    )
}
