//! Joint-space glove → hand mapping from a table of (sensor, joint, gain, offset, limits) —
//! seed 002's Table 1 (CyberGlove → SAH) and Table 2 (CyberGlove → SDH) are two such tables in
//! `assets/mappings/`. A sensor value is a calibrated glove angle in radians; each row sets one
//! degree of freedom to `gain · sensor + offset`, clamped into the row's limits and the
//! joint's; a `[[fixed]]` entry holds a degree of freedom at a value (the SAH's middle
//! abduction, the SDH's knuckle set by the chosen grasp).

use serde::Deserialize;

use crate::error::{HandError, config};
use crate::model::HandModel;

/// One row of a mapping table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Glove sensor index (0-based, in the glove's own order).
    pub sensor: usize,
    /// The seed's label for the sensor (e.g. "c"), for reports.
    pub label: String,
    /// Degree of freedom of the hand it sets.
    pub dof: usize,
    /// Gain, rad/rad.
    pub gain: f64,
    /// Offset, rad.
    pub offset: f64,
    /// Limits, rad (within the joint's own).
    pub lower: f64,
    /// Upper limit, rad.
    pub upper: f64,
}

/// A glove → hand table.
#[derive(Debug, Clone, PartialEq)]
pub struct JointMap {
    /// Name (which table of which seed).
    pub name: String,
    /// The hand it drives (a name `HandModel::embedded` knows).
    pub hand: String,
    /// Sensors the glove gives.
    pub sensors: usize,
    /// Its rows.
    pub rows: Vec<Row>,
    /// Degrees of freedom held at a value, rad.
    pub fixed: Vec<(usize, f64)>,
}

/// The tables Gauntlet ships.
pub const EMBEDDED: [(&str, &str); 3] = [
    (
        "seed001-hit-dlr",
        include_str!("../../../assets/mappings/seed001_joint_hit_dlr.toml"),
    ),
    (
        "seed002-sah",
        include_str!("../../../assets/mappings/seed002_table1_sah.toml"),
    ),
    (
        "seed002-sdh",
        include_str!("../../../assets/mappings/seed002_table2_sdh.toml"),
    ),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileMap {
    name: String,
    hand: String,
    sensors: usize,
    rows: Vec<FileRow>,
    #[serde(default)]
    fixed: Vec<FileFixed>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRow {
    sensor: usize,
    #[serde(default)]
    label: String,
    joint: String,
    #[serde(default = "one")]
    gain: f64,
    #[serde(default)]
    offset_deg: f64,
    lower_deg: Option<f64>,
    upper_deg: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileFixed {
    joint: String,
    value_deg: f64,
}

fn one() -> f64 {
    1.0
}

impl JointMap {
    /// One of the shipped tables by name, checked against its hand.
    pub fn embedded(name: &str) -> Result<(Self, HandModel), HandError> {
        let text = crate::error::shipped(&EMBEDDED, name, "mapping")?;
        let origin = format!("embedded: {name}");
        let hand_name: String = toml::from_str::<FileMap>(text)
            .map_err(|e| config(&origin, e.to_string()))?
            .hand;
        let hand = HandModel::embedded(&hand_name)?;
        Ok((Self::from_toml(text, &origin, &hand)?, hand))
    }

    /// One of the shipped tables read onto `hand` instead of the hand it names: a hand whose
    /// degrees of freedom have the same names (the human hand model the fingertip mapping
    /// reads a glove onto). The limits are `hand`'s.
    pub fn embedded_onto(name: &str, hand: &HandModel) -> Result<Self, HandError> {
        let text = crate::error::shipped(&EMBEDDED, name, "mapping")?;
        Self::from_toml(text, &format!("embedded: {name}, onto {}", hand.name), hand)
    }

    /// Parse a table for `hand`; `origin` names the file in errors.
    pub fn from_toml(text: &str, origin: &str, hand: &HandModel) -> Result<Self, HandError> {
        let file: FileMap = toml::from_str(text).map_err(|e| config(origin, e.to_string()))?;
        let dof = |name: &str, what: &str| {
            hand.dof(name).ok_or_else(|| {
                config(
                    origin,
                    format!(
                        "{what}: {name:?} is not a degree of freedom of {}",
                        hand.name
                    ),
                )
            })
        };
        let mut rows = Vec::new();
        for (i, r) in file.rows.into_iter().enumerate() {
            let at = format!("rows[{i}]");
            if r.sensor >= file.sensors {
                return Err(config(
                    origin,
                    format!(
                        "{at}: sensor {} of a {}-sensor glove",
                        r.sensor, file.sensors
                    ),
                ));
            }
            let d = dof(&r.joint, &at)?;
            let (jlo, jhi) = hand.dof_limits[d];
            let lower = r.lower_deg.map_or(jlo, f64::to_radians).max(jlo);
            let upper = r.upper_deg.map_or(jhi, f64::to_radians).min(jhi);
            if !(r.gain.is_finite() && r.offset_deg.is_finite() && lower <= upper) {
                return Err(config(
                    origin,
                    format!(
                        "{at} ({}): gain {} offset {} deg limits {}…{} rad must be finite and ordered",
                        r.joint, r.gain, r.offset_deg, lower, upper
                    ),
                ));
            }
            if rows.iter().any(|x: &Row| x.dof == d) {
                return Err(config(
                    origin,
                    format!("{at}: {} is set by two rows", r.joint),
                ));
            }
            rows.push(Row {
                sensor: r.sensor,
                label: r.label,
                dof: d,
                gain: r.gain,
                offset: r.offset_deg.to_radians(),
                lower,
                upper,
            });
        }
        let mut fixed = Vec::new();
        for (i, f) in file.fixed.into_iter().enumerate() {
            let d = dof(&f.joint, &format!("fixed[{i}]"))?;
            let (lo, hi) = hand.dof_limits[d];
            let v = f.value_deg.to_radians();
            if !(v >= lo && v <= hi) || rows.iter().any(|r| r.dof == d) {
                return Err(config(
                    origin,
                    format!(
                        "fixed[{i}]: {} = {} deg is outside its limits or also set by a row",
                        f.joint, f.value_deg
                    ),
                ));
            }
            fixed.push((d, v));
        }
        Ok(Self {
            name: file.name,
            hand: file.hand,
            sensors: file.sensors,
            rows,
            fixed,
        })
    }

    /// Set the hand's degrees of freedom from calibrated glove `sensors` (rad). Degrees of
    /// freedom no row or fixed entry names keep their value in `dofs`. A non-finite sensor
    /// that a row reads is an error naming it, and `dofs` is left as it was (the hand holds).
    pub fn apply(&self, sensors: &[f64], dofs: &mut [f64]) -> Result<(), HandError> {
        if sensors.len() != self.sensors {
            return Err(HandError::Length {
                what: "glove sensors",
                expected: self.sensors,
                got: sensors.len(),
            });
        }
        if let Some(r) = self.rows.iter().find(|r| !sensors[r.sensor].is_finite()) {
            return Err(HandError::NonFinite {
                what: "glove sensor",
                index: r.sensor,
                value: sensors[r.sensor],
            });
        }
        for r in &self.rows {
            dofs[r.dof] = (r.gain * sensors[r.sensor] + r.offset).clamp(r.lower, r.upper);
        }
        for &(d, v) in &self.fixed {
            dofs[d] = v;
        }
        Ok(())
    }

    /// Hold degree of freedom `dof` at `value` (rad), replacing a fixed entry for it (the SDH's
    /// knuckle when the operator picks another grasp).
    pub fn set_fixed(&mut self, dof: usize, value: f64) {
        match self.fixed.iter_mut().find(|(d, _)| *d == dof) {
            Some(entry) => entry.1 = value,
            None => self.fixed.push((dof, value)),
        }
    }

    /// Glove readings (rad) that the table maps to `dofs` — what an operator looking at the
    /// robot hand does with their own to make it take a posture (the simulated operators use
    /// it). A sensor that several rows read takes the first row's; sensors no row reads, and
    /// rows of gain 0, leave `sensors` as it was. Clamping is not undone: a posture outside a
    /// row's limits maps back to the limit.
    pub fn sensors_for(&self, dofs: &[f64], sensors: &mut [f64]) -> Result<(), HandError> {
        if sensors.len() != self.sensors {
            return Err(HandError::Length {
                what: "glove sensors",
                expected: self.sensors,
                got: sensors.len(),
            });
        }
        for (i, r) in self.rows.iter().enumerate() {
            let first = !self.rows[..i].iter().any(|x| x.sensor == r.sensor);
            if first && r.gain != 0.0 {
                sensors[r.sensor] = (dofs[r.dof].clamp(r.lower, r.upper) - r.offset) / r.gain;
            }
        }
        Ok(())
    }

    /// The sensors the table reads, each once, in order.
    pub fn sensors_used(&self) -> Vec<usize> {
        let mut s: Vec<usize> = self.rows.iter().map(|r| r.sensor).collect();
        s.sort_unstable();
        s.dedup();
        s
    }
}
