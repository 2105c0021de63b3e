//! nalgebra (Gauntlet) ↔ glam (rapier's boundary).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::math::{Pose, Rotation, Vector};

pub(crate) fn vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

pub(crate) fn na_vector(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

pub(crate) fn pose(p: &Isometry3<f64>) -> Pose {
    let q = p.rotation.coords;
    Pose::from_parts(
        vector(&p.translation.vector),
        Rotation::from_xyzw(q.x, q.y, q.z, q.w),
    )
}

pub(crate) fn isometry(p: &Pose) -> Isometry3<f64> {
    let r = p.rotation;
    Isometry3::from_parts(
        Translation3::from(na_vector(p.translation)),
        UnitQuaternion::new_normalize(nalgebra::Quaternion::new(r.w, r.x, r.y, r.z)),
    )
}
