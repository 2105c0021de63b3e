//! A finger-joint drive: a geared DC motor turning one phalanx (seed 003's "DC/Brushless Servo
//! Motors, Optical Encoders", whose parameters the seed does not give — see
//! `assets/hands/finger_drive.toml`, every value marked assumed).
//!
//! The armature inductance is neglected (its time constant, L/R ≈ 0.1 ms for motors of this
//! size, is below the 1 ms control period), so the current follows the voltage:
//! i = (u − Kₑ·N·ω)/R. At the joint, τ = η·N·Kₜ·i − b·ω − τ_c·sgn(ω) − g·(m_link·l/2 + m_tip·l)·cos θ,
//! with J = J_link + m_tip·l² + N²·J_rotor. Coulomb friction sticks (ω = 0 while the other
//! torques stay below τ_c); the link stops at its hard stops; the encoder reports whole counts.

use serde::Deserialize;

use crate::ControlError;

const GRAVITY: f64 = 9.81;

/// The motor.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Motor {
    /// Kₜ (N·m/A), equal to the back-EMF constant Kₑ (V·s/rad) in SI.
    pub torque_constant_nm_per_a: f64,
    /// Terminal resistance (Ω).
    pub resistance_ohm: f64,
    /// Rotor inertia (kg·m²).
    pub rotor_inertia_kg_m2: f64,
    /// Supply voltage: commands saturate at ± this (V).
    pub supply_v: f64,
}

/// The gear.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gear {
    /// Motor turns per joint turn.
    pub ratio: f64,
    /// Torque efficiency (0–1].
    pub efficiency: f64,
}

/// The phalanx and its bearing.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// Length to the fingertip (m).
    pub length_m: f64,
    /// Mass (kg), a uniform rod.
    pub mass_kg: f64,
    /// Viscous friction at the joint (N·m·s/rad).
    pub viscous_nm_s_per_rad: f64,
    /// Coulomb friction at the joint (N·m).
    pub coulomb_nm: f64,
    /// Hard stop, open (degrees).
    pub min_deg: f64,
    /// Hard stop, closed (degrees).
    pub max_deg: f64,
}

/// The encoder on the motor shaft.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Encoder {
    /// Counts per motor revolution (lines × 4 for quadrature).
    pub counts_per_motor_rev: u32,
}

/// What the finger carries.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// Point mass at the fingertip (kg).
    pub fingertip_mass_kg: f64,
}

/// Every parameter of one joint's drive.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveParams {
    /// The motor.
    pub motor: Motor,
    /// The gear.
    pub gear: Gear,
    /// The link.
    pub link: Link,
    /// The encoder.
    pub encoder: Encoder,
    /// The load.
    pub load: Load,
}

/// The embedded parameter file.
pub const DEFAULT_DRIVE: &str = include_str!("../../../assets/hands/finger_drive.toml");

impl DriveParams {
    /// Parse and check a parameter file; errors name the file and the key.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ControlError> {
        let p: Self = toml::from_str(text).map_err(|e| ControlError::Config {
            origin: origin.to_owned(),
            message: e.to_string(),
        })?;
        p.check().map_err(|message| ControlError::Config {
            origin: origin.to_owned(),
            message,
        })?;
        Ok(p)
    }

    /// The embedded parameters.
    pub fn embedded() -> Self {
        // A test parses the embedded file; it cannot fail at run time.
        Self::from_toml(DEFAULT_DRIVE, "finger_drive.toml").unwrap_or_else(|e| panic!("{e}"))
    }

    fn check(&self) -> Result<(), String> {
        let positive = [
            (
                "motor.torque_constant_nm_per_a",
                self.motor.torque_constant_nm_per_a,
            ),
            ("motor.resistance_ohm", self.motor.resistance_ohm),
            ("motor.rotor_inertia_kg_m2", self.motor.rotor_inertia_kg_m2),
            ("motor.supply_v", self.motor.supply_v),
            ("gear.ratio", self.gear.ratio),
            ("gear.efficiency", self.gear.efficiency),
            ("link.length_m", self.link.length_m),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("`{key}` = {v} must be a positive number"));
            }
        }
        let non_negative = [
            ("link.mass_kg", self.link.mass_kg),
            ("link.viscous_nm_s_per_rad", self.link.viscous_nm_s_per_rad),
            ("link.coulomb_nm", self.link.coulomb_nm),
            ("load.fingertip_mass_kg", self.load.fingertip_mass_kg),
        ];
        for (key, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("`{key}` = {v} must be a number ≥ 0"));
            }
        }
        if self.gear.efficiency > 1.0 {
            return Err(format!(
                "`gear.efficiency` = {} must be at most 1",
                self.gear.efficiency
            ));
        }
        if !(self.link.min_deg.is_finite()
            && self.link.max_deg.is_finite()
            && self.link.min_deg < self.link.max_deg)
        {
            return Err(format!(
                "`link.min_deg` = {} must be below `link.max_deg` = {}",
                self.link.min_deg, self.link.max_deg
            ));
        }
        if self.encoder.counts_per_motor_rev == 0 {
            return Err("`encoder.counts_per_motor_rev` must be at least 1".into());
        }
        Ok(())
    }

    /// Inertia at the joint (kg·m²).
    pub fn inertia(&self) -> f64 {
        let l = self.link.length_m;
        self.link.mass_kg * l * l / 3.0
            + self.load.fingertip_mass_kg * l * l
            + self.gear.ratio * self.gear.ratio * self.motor.rotor_inertia_kg_m2
    }

    /// Joint angle per encoder count (rad).
    pub fn count_rad(&self) -> f64 {
        std::f64::consts::TAU / (self.encoder.counts_per_motor_rev as f64 * self.gear.ratio)
    }

    /// Joint torque at stall for a voltage (N·m).
    pub fn stall_torque(&self, volts: f64) -> f64 {
        self.gear.efficiency * self.gear.ratio * self.motor.torque_constant_nm_per_a * volts
            / self.motor.resistance_ohm
    }
}

/// Sub-steps of the integration per control period: the mechanical time constant is ≈ 4 ms
/// with the embedded parameters, so 0.1 ms steps keep semi-implicit Euler well inside its
/// stability region.
pub const SUBSTEP_S: f64 = 1e-4;

/// One joint's drive, integrated in time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Parameters.
    pub params: DriveParams,
    /// Joint angle (rad).
    pub angle: f64,
    /// Joint velocity (rad/s).
    pub velocity: f64,
    /// Voltage applied over the last step, after saturation (V).
    pub applied_v: f64,
    /// A constant external torque at the joint (N·m), e.g. a disturbance.
    pub external_nm: f64,
}

impl Drive {
    /// At rest at the open hard stop.
    pub fn new(params: DriveParams) -> Self {
        Self {
            params,
            angle: params.link.min_deg.to_radians(),
            velocity: 0.0,
            applied_v: 0.0,
            external_nm: 0.0,
        }
    }

    /// Change the fingertip load (kg) without moving the joint.
    pub fn set_fingertip_mass(&mut self, kg: f64) {
        self.params.load.fingertip_mass_kg = kg.max(0.0);
    }

    /// The encoder's reading: the angle in whole counts.
    pub fn measured(&self) -> f64 {
        let q = self.params.count_rad();
        (self.angle / q).floor() * q
    }

    /// Gravity torque at the joint (N·m): the finger horizontal at θ = 0 and flexing down.
    pub fn gravity_nm(&self) -> f64 {
        let p = &self.params;
        let l = p.link.length_m;
        GRAVITY * (p.link.mass_kg * l / 2.0 + p.load.fingertip_mass_kg * l) * self.angle.cos()
    }

    /// Apply `volts` (saturated to the supply; NaN applies 0 V) for `dt` seconds.
    pub fn step(&mut self, volts: f64, dt: f64) {
        let p = self.params;
        let v_max = p.motor.supply_v;
        let u = if volts.is_nan() {
            0.0
        } else {
            volts.clamp(-v_max, v_max)
        };
        self.applied_v = u;
        let n = p.gear.ratio;
        let k = p.motor.torque_constant_nm_per_a;
        let j = p.inertia();
        let (lo, hi) = (p.link.min_deg.to_radians(), p.link.max_deg.to_radians());
        let steps = (dt / SUBSTEP_S).ceil().max(1.0) as usize;
        let h = dt / steps as f64;
        for _ in 0..steps {
            let w = self.velocity;
            let current = (u - k * n * w) / p.motor.resistance_ohm;
            let drive = p.gear.efficiency * n * k * current
                - p.link.viscous_nm_s_per_rad * w
                - self.gravity_nm()
                + self.external_nm;
            let tc = p.link.coulomb_nm;
            let mut w_next = if w == 0.0 {
                if drive.abs() <= tc {
                    0.0
                } else {
                    h * (drive - tc * drive.signum()) / j
                }
            } else {
                let w_next = w + h * (drive - tc * w.signum()) / j;
                // Friction stops the joint; it does not reverse it within a step.
                if w_next * w < 0.0 { 0.0 } else { w_next }
            };
            let mut angle = self.angle + h * w_next;
            if angle <= lo {
                angle = lo;
                w_next = w_next.max(0.0);
            } else if angle >= hi {
                angle = hi;
                w_next = w_next.min(0.0);
            }
            self.angle = angle;
            self.velocity = w_next;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frictionless() -> DriveParams {
        let mut p = DriveParams::embedded();
        p.link.coulomb_nm = 0.0;
        p.link.viscous_nm_s_per_rad = 0.0;
        p.link.mass_kg = 0.0;
        p.link.min_deg = -1e6;
        p.link.max_deg = 1e6;
        p
    }

    #[test]
    fn embedded_parameters_parse_and_unknown_keys_are_refused() {
        let p = DriveParams::embedded();
        assert_eq!(p.gear.ratio, 100.0);
        let bad = DEFAULT_DRIVE.replace("ratio = 100.0", "ratio = 100.0\nratoi = 1");
        let e = DriveParams::from_toml(&bad, "x.toml").expect_err("unknown key");
        assert!(
            e.to_string().contains("x.toml") && e.to_string().contains("ratoi"),
            "{e}"
        );
        let bad = DEFAULT_DRIVE.replace("efficiency = 0.7", "efficiency = 1.5");
        let e = DriveParams::from_toml(&bad, "x.toml").expect_err("efficiency");
        assert!(e.to_string().contains("gear.efficiency"), "{e}");
        let bad = DEFAULT_DRIVE.replace("resistance_ohm = 3.4", "resistance_ohm = nan");
        assert!(DriveParams::from_toml(&bad, "x.toml").is_err());
    }

    #[test]
    fn no_load_speed_is_the_supply_over_the_back_emf_constant() {
        // Frictionless and unloaded, the joint accelerates to ω = V/(Kₑ·N).
        let p = frictionless();
        let mut d = Drive::new(p);
        for _ in 0..2000 {
            d.step(6.0, 1e-3);
        }
        let want = 6.0 / (p.motor.torque_constant_nm_per_a * p.gear.ratio);
        assert!(
            (d.velocity - want).abs() < 1e-6 * want,
            "{} vs {want}",
            d.velocity
        );
        // … with the electrical time constant J·R/(η·N²·Kₜ·Kₑ): 63 % after one.
        let tau = p.inertia() * p.motor.resistance_ohm
            / (p.gear.efficiency * (p.gear.ratio * p.motor.torque_constant_nm_per_a).powi(2));
        let mut d = Drive::new(p);
        let steps = (tau / 1e-4).round() as usize;
        for _ in 0..steps {
            d.step(6.0, 1e-4);
        }
        let frac = d.velocity / want;
        assert!((frac - (1.0 - (-1.0f64).exp())).abs() < 0.01, "{frac}");
    }

    #[test]
    fn coulomb_friction_holds_below_its_torque_and_gravity_pulls_the_heavier_finger() {
        let p = DriveParams::embedded();
        // A voltage whose stall torque is below gravity + friction does not lift the finger.
        let mut d = Drive::new(p);
        let weak = 0.9 * (p.link.coulomb_nm) / p.stall_torque(1.0);
        d.angle = 0.5;
        d.step(weak + (d.gravity_nm()) / p.stall_torque(1.0), 0.1);
        assert_eq!(d.velocity, 0.0);
        assert_eq!(d.angle, 0.5);
        // With the motor off, the finger held at 30° by friction alone stays (its gravity
        // torque is below τ_c), and +50 g at the tip makes it fall.
        let mut d = Drive::new(p);
        d.angle = 30f64.to_radians();
        d.step(0.0, 0.2);
        assert_eq!(d.angle, 30f64.to_radians());
        d.set_fingertip_mass(0.05);
        d.step(0.0, 0.2);
        assert!(d.angle < 30f64.to_radians());
    }

    #[test]
    fn hard_stops_and_encoder_counts() {
        let p = DriveParams::embedded();
        let mut d = Drive::new(p);
        for _ in 0..1000 {
            d.step(12.0, 1e-3);
        }
        assert_eq!(d.angle, p.link.max_deg.to_radians());
        assert!(d.velocity <= 0.0);
        for _ in 0..1000 {
            d.step(-12.0, 1e-3);
        }
        assert_eq!(d.angle, p.link.min_deg.to_radians());
        d.angle = 0.123456;
        let q = p.count_rad();
        assert!((d.measured() - 0.123456).abs() < q && d.measured() <= 0.123456);
        assert_eq!((d.measured() / q).round() * q, d.measured());
        // NaN and out-of-range commands: 0 V and the supply.
        d.step(f64::NAN, 1e-3);
        assert_eq!(d.applied_v, 0.0);
        d.step(1e9, 1e-3);
        assert_eq!(d.applied_v, p.motor.supply_v);
    }
}
