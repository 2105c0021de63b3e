//! Seed 002's tracker → TCP mapping (Eqs. 1–2): the virtual operator workspace vH is oriented
//! like the camera the operator watches, and the virtual coupling puts the tracker's origin
//! (vHIP) on the TCP when teleoperation starts or resumes.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// The fixed transforms of Eq. (2), set at each (re-)synchronisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    /// T_W^vH: the virtual operator workspace in the robot's world frame.
    w_vh: Isometry3<f64>,
    /// R_vHIP^TCP: the constant rotation from the tracker frame to the TCP.
    vhip_tcp: UnitQuaternion<f64>,
    /// Scale from operator displacement to robot displacement.
    scale: f64,
    /// The hand position at coupling time (scaling is about it).
    hip0: nalgebra::Vector3<f64>,
}

impl Coupling {
    /// Couple (Eq. 2): the tracker reads `hip` (T_vH^HIP; the operator workspace is taken as
    /// vH), the robot's TCP is at `tcp` (T_W^TCP), the operator watches camera `camera`
    /// (R_W^Ci), displacements are multiplied by `scale`.
    pub fn new(
        tcp: &Isometry3<f64>,
        hip: &Isometry3<f64>,
        camera: &UnitQuaternion<f64>,
        scale: f64,
    ) -> Self {
        // R_vHIP^TCP = (R_vH^vHIP)⁻¹ · (R_W^Ci)⁻¹ · R_W^TCP
        let vhip_tcp = hip.rotation.inverse() * camera.inverse() * tcp.rotation;
        // T_W^vH = T_W^TCP · (T_vHIP^TCP)⁻¹ · (T_vH^vHIP)⁻¹, with vHIP at the scaled origin.
        let vhip = Isometry3::from_parts(Translation3::identity(), hip.rotation);
        let w_vh = tcp
            * Isometry3::from_parts(Translation3::identity(), vhip_tcp).inverse()
            * vhip.inverse();
        Self {
            w_vh,
            vhip_tcp,
            scale,
            hip0: hip.translation.vector,
        }
    }

    /// The TCP target for tracker reading `hip` (Eq. 1): T_W^TCP = T_W^vH · T_vH^vHIP · T_vHIP^TCP.
    pub fn target(&self, hip: &Isometry3<f64>) -> Isometry3<f64> {
        let vhip = Isometry3::from_parts(
            Translation3::from((hip.translation.vector - self.hip0) * self.scale),
            hip.rotation,
        );
        self.w_vh * vhip * Isometry3::from_parts(Translation3::identity(), self.vhip_tcp)
    }

    /// The tracker reading that would command `tcp` (the inverse of [`Coupling::target`]): what
    /// an operator aiming for `tcp` does with the hand.
    pub fn hand_for(&self, tcp: &Isometry3<f64>) -> Isometry3<f64> {
        let vhip = self.w_vh.inverse()
            * tcp
            * Isometry3::from_parts(Translation3::identity(), self.vhip_tcp).inverse();
        Isometry3::from_parts(
            Translation3::from(vhip.translation.vector / self.scale + self.hip0),
            vhip.rotation,
        )
    }

    /// The scale factor.
    pub fn scale(&self) -> f64 {
        self.scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;
    use proptest::prelude::*;

    fn pose(p: [f64; 3], r: [f64; 3]) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
        )
    }

    proptest! {
        #[test]
        fn coupling_puts_the_tcp_where_it_is_and_moves_it_as_the_hand_moves_in_the_camera_frame(
            tp in proptest::array::uniform3(-1.0f64..1.0), tr in proptest::array::uniform3(-3.0f64..3.0),
            hp in proptest::array::uniform3(-1.0f64..1.0), hr in proptest::array::uniform3(-3.0f64..3.0),
            cr in proptest::array::uniform3(-3.0f64..3.0), d in proptest::array::uniform3(-0.3f64..0.3),
            scale in 0.2f64..3.0,
        ) {
            let (tcp, hip, cam) = (pose(tp, tr), pose(hp, hr), UnitQuaternion::from_euler_angles(cr[0], cr[1], cr[2]));
            let c = Coupling::new(&tcp, &hip, &cam, scale);
            // At coupling time the target is the TCP itself: no jump.
            let t0 = c.target(&hip);
            prop_assert!((t0.translation.vector - tcp.translation.vector).norm() < 1e-9);
            prop_assert!(t0.rotation.angle_to(&tcp.rotation) < 1e-9);
            // A hand displacement d (in the operator frame vH) moves the TCP by scale·R_W^Ci·d.
            let moved = Isometry3::from_parts(Translation3::from(hip.translation.vector + Vector3::from(d)), hip.rotation);
            let t1 = c.target(&moved);
            let expect = tcp.translation.vector + cam * Vector3::from(d) * scale;
            prop_assert!((t1.translation.vector - expect).norm() < 1e-9);
            // hand_for inverts target.
            let back = c.hand_for(&t1);
            prop_assert!((back.translation.vector - moved.translation.vector).norm() < 1e-9);
            prop_assert!(back.rotation.angle_to(&moved.rotation) < 1e-9);
        }
    }
}
