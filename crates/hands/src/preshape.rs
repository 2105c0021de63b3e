//! Seed 001's six preshapes as data (`assets/hands/*_preshapes.toml`): for each, the hand's
//! open posture (where button 2 sends it), the fingers its autonomous grasp closes (button 3)
//! and the degrees of freedom that close them (flexions; abductions and the thumb's base keep
//! the preshape). The closing target is computed, not listed: each closing finger's tip aimed
//! through the centroid of the closing fingertips (the grasp centre) and [`OVERSHOOT`] beyond
//! it, by per-finger inverse kinematics over its closing degrees of freedom with the couplings
//! and limits — the tips converge on the object whatever its size, and contact stops them. Degrees of freedom a preshape does not
//! name are 0 in the posture.

use serde::Deserialize;

use crate::error::{HandError, config};
use crate::model::HandModel;

/// The six preshapes of seed 001 (its Fig. 5), in its order.
pub const SEED001_PRESHAPES: [&str; 6] = [
    "large-precision",
    "small-precision",
    "sphere-precision",
    "sphere-power",
    "cylinder-power",
    "side-opposition",
];

/// One preshape.
#[derive(Debug, Clone, PartialEq)]
pub struct Preshape {
    /// Name.
    pub name: String,
    /// What it is for.
    pub description: String,
    /// The open posture, rad per degree of freedom.
    pub open: Vec<f64>,
    /// The closing target, rad per degree of freedom.
    pub close: Vec<f64>,
    /// The fingers that close.
    pub fingers: Vec<usize>,
    /// The grasp centre: the centroid of the closing fingertips in the open posture, palm
    /// frame, m.
    pub centre: nalgebra::Vector3<f64>,
    /// The posture that lets go of what the open posture would still cage: the open posture
    /// with the closing joints of the preshape's `release` fingers straightened (None: the
    /// open posture lets go), rad per degree of freedom.
    pub release: Option<Vec<f64>>,
}

/// How far past the grasp centre a closing fingertip is aimed, as a fraction of its distance
/// to it.
pub const OVERSHOOT: f64 = 0.3;

impl Preshape {
    /// Which way each degree of freedom closes: +1, −1, or 0 (it does not move).
    pub fn closing_sign(&self, dof: usize) -> f64 {
        let d = self.close[dof] - self.open[dof];
        if d.abs() < 1e-9 { 0.0 } else { d.signum() }
    }

    /// How many degrees of freedom close.
    pub fn closing_dofs(&self) -> usize {
        (0..self.open.len())
            .filter(|&d| self.closing_sign(d) != 0.0)
            .count()
    }
}

/// A hand's preshapes.
#[derive(Debug, Clone, PartialEq)]
pub struct Preshapes {
    /// The hand they are for.
    pub hand: String,
    /// The preshapes.
    pub shapes: Vec<Preshape>,
}

/// The preshape files Gauntlet ships, by hand.
pub const EMBEDDED: [(&str, &str); 1] = [(
    "hit-dlr",
    include_str!("../../../assets/hands/hit_dlr_preshapes.toml"),
)];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePreshapes {
    hand: String,
    preshapes: Vec<FilePreshape>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePreshape {
    name: String,
    description: String,
    open_deg: toml::Table,
    fingers: Vec<String>,
    closing: Vec<String>,
    /// Where the object sits in the palm frame (m), for grasps against the palm; the
    /// fingertips' centroid when absent.
    centre: Option<[f64; 3]>,
    /// The closing fingers straightened to let go (none: opening to the preshape lets go).
    #[serde(default)]
    release: Vec<String>,
}

impl Preshapes {
    /// The shipped preshapes of `hand`.
    pub fn embedded(hand: &HandModel, name: &str) -> Result<Self, HandError> {
        let text = crate::error::shipped(&EMBEDDED, name, "preshapes")?;
        Self::from_toml(text, &format!("embedded: {name} preshapes"), hand)
    }

    /// Parse preshapes for `hand`; `origin` names the file in errors. Every value must lie
    /// within its joint's limits.
    pub fn from_toml(text: &str, origin: &str, hand: &HandModel) -> Result<Self, HandError> {
        let file: FilePreshapes =
            toml::from_str(text).map_err(|e| config(origin, e.to_string()))?;
        let mut shapes = Vec::new();
        for p in file.preshapes {
            let posture = |table: &toml::Table, what: &str| -> Result<Vec<f64>, HandError> {
                let mut q = vec![0.0; hand.dofs()];
                for (k, v) in table {
                    let at = format!("preshape {:?} {what}.{k}", p.name);
                    let d = hand.dof(k).ok_or_else(|| {
                        config(
                            origin,
                            format!("{at}: not a degree of freedom of {}", hand.name),
                        )
                    })?;
                    let deg = v
                        .as_float()
                        .or_else(|| v.as_integer().map(|i| i as f64))
                        .ok_or_else(|| config(origin, format!("{at} = {v}: not a number")))?;
                    let (lo, hi) = hand.dof_limits[d];
                    let rad = deg.to_radians();
                    if !(rad >= lo - 1e-9 && rad <= hi + 1e-9) {
                        return Err(config(
                            origin,
                            format!(
                                "{at} = {deg} deg is outside {:.1}…{:.1} deg",
                                lo.to_degrees(),
                                hi.to_degrees()
                            ),
                        ));
                    }
                    q[d] = rad.clamp(lo, hi);
                }
                Ok(q)
            };
            let open = posture(&p.open_deg, "open_deg")?;
            let mut fingers = Vec::new();
            for name in &p.fingers {
                let f = hand.finger(name).ok_or_else(|| {
                    config(
                        origin,
                        format!(
                            "preshape {:?} fingers: {name:?} is not a finger of {}",
                            p.name, hand.name
                        ),
                    )
                })?;
                fingers.push(f);
            }
            if fingers.is_empty() {
                return Err(config(
                    origin,
                    format!("preshape {:?} closes no finger", p.name),
                ));
            }
            let tips: Vec<_> = fingers
                .iter()
                .map(|&f| crate::kin::fingertip(&hand.fingers[f], &open))
                .collect();
            let centre = match p.centre {
                Some([x, y, z]) if x.is_finite() && y.is_finite() && z.is_finite() => {
                    nalgebra::Vector3::new(x, y, z)
                }
                Some(c) => {
                    return Err(config(
                        origin,
                        format!("preshape {:?} centre = {c:?} must be finite", p.name),
                    ));
                }
                None => {
                    tips.iter().fold(nalgebra::Vector3::zeros(), |a, t| a + t) / tips.len() as f64
                }
            };
            let mut closing = vec![false; hand.dofs()];
            for name in &p.closing {
                let d = hand.dof(name).ok_or_else(|| {
                    config(
                        origin,
                        format!(
                            "preshape {:?} closing: {name:?} is not a degree of freedom of {}",
                            p.name, hand.name
                        ),
                    )
                })?;
                closing[d] = true;
            }
            let mut release: Option<Vec<f64>> = None;
            for name in &p.release {
                let f = hand
                    .finger(name)
                    .filter(|f| fingers.contains(f))
                    .ok_or_else(|| {
                        config(
                            origin,
                            format!(
                                "preshape {:?} release: {name:?} is not one of its closing fingers ({})",
                                p.name,
                                p.fingers.join(", ")
                            ),
                        )
                    })?;
                let q = release.get_or_insert_with(|| open.clone());
                for d in hand.fingers[f].dofs() {
                    if closing[d] {
                        let (lo, hi) = hand.dof_limits[d];
                        q[d] = 0.0f64.clamp(lo, hi);
                    }
                }
            }
            let mut close = open.clone();
            for (&f, tip) in fingers.iter().zip(&tips) {
                let target = centre + (centre - tip) * OVERSHOOT;
                crate::kin::reach(hand, f, &target, &mut close, &|d| closing[d], 200);
            }
            if shapes.iter().any(|s: &Preshape| s.name == p.name) {
                return Err(config(
                    origin,
                    format!("preshape {:?} is declared twice", p.name),
                ));
            }
            shapes.push(Preshape {
                name: p.name,
                description: p.description,
                open,
                close,
                fingers,
                centre,
                release,
            });
        }
        Ok(Self {
            hand: file.hand,
            shapes,
        })
    }

    /// The preshape named `name`.
    pub fn get(&self, name: &str) -> Option<&Preshape> {
        self.shapes.iter().find(|s| s.name == name)
    }
}
