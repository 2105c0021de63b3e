//! `[hands]` of a dual-arm file (`dual-hand`): each arm's glove and the object its hand takes,
//! checked when the file is read.

use anyhow::{Context, Result};
use gauntlet_physics::Shape;
use serde::Deserialize;

use crate::config::{non_negative, positive};

/// `[hands]` of a dual-arm file: with it the scenario is `dual-hand`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandsConfig {
    /// Glove readings per second.
    pub glove_rate_hz: f64,
    /// Noise of a calibrated glove angle, deg.
    pub glove_noise_deg: f64,
    /// Largest glove–tracker skew paired, ms.
    pub max_skew_ms: f64,
    /// Largest gap between the two tracker readings a pose is interpolated between, ms.
    pub max_gap_ms: f64,
    /// How long the operator's hands take to close or open, s (first order).
    pub close_s: f64,
    /// Arm A's operator's hand and what the SAH takes: the prism, standing on the table under
    /// `scene.prism` (its grasp point, which the operator aims the hand's `tcp` at).
    pub a: HandSide,
    /// Arm B's operator's hand and what the SDH takes: the can, standing under `b.at` (its
    /// grasp point), to be set down on `b.mark`.
    pub b: HandSide,
}

/// One operator's hand, as the glove reads it open and closed, and the object its robot hand
/// takes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandSide {
    /// The fingers' MCP flexions (sensors g, k, o, r), open and closed, deg.
    pub mcp_deg: [f64; 2],
    /// The fingers' PIP and DIP flexions, open and closed, deg.
    pub pip_deg: [f64; 2],
    /// The thumb's roll (sensor c, Table 1's thumb base), open and closed, deg.
    pub thumb_roll_deg: [f64; 2],
    /// The thumb's flexions (sensors e and f), open and closed, deg.
    pub thumb_deg: [f64; 2],
    /// The object: `prism` (a box of `size_m`: x, y, height) or `can` (an upright cylinder of
    /// `size_m`: diameter, diameter, height).
    pub object: String,
    /// Its size, m.
    pub size_m: [f64; 3],
    /// Its mass, kg.
    pub mass_kg: f64,
    /// Its Coulomb friction coefficient.
    pub friction: f64,
    /// Where it stands: its grasp point (arm B's; arm A's is `scene.prism`), m.
    #[serde(default)]
    pub at: Option<[f64; 3]>,
    /// Where it is set down: the mark on the table (arm B's; arm A's goes in the box), m.
    #[serde(default)]
    pub mark: Option<[f64; 2]>,
}

impl HandSide {
    fn check(&self, name: &str) -> Result<()> {
        for (key, v) in [
            ("mcp_deg", self.mcp_deg),
            ("pip_deg", self.pip_deg),
            ("thumb_roll_deg", self.thumb_roll_deg),
            ("thumb_deg", self.thumb_deg),
        ] {
            for (i, x) in v.iter().enumerate() {
                if !(x.is_finite() && (-90.0..=120.0).contains(x)) {
                    anyhow::bail!(
                        "`hands.{name}.{key}[{i}]` = {x}: must be a joint angle in -90..120 deg"
                    );
                }
            }
        }
        self.shape()
            .with_context(|| format!("`hands.{name}.object`"))?;
        for (i, v) in self.size_m.iter().enumerate() {
            positive(&format!("hands.{name}.size_m[{i}]"), *v)?;
        }
        positive(&format!("hands.{name}.mass_kg"), self.mass_kg)?;
        non_negative(&format!("hands.{name}.friction"), self.friction)?;
        Ok(())
    }

    /// The object's shape.
    pub fn shape(&self) -> Result<Shape> {
        let [x, y, z] = self.size_m;
        match self.object.as_str() {
            "prism" => Ok(Shape::Cuboid {
                half_extents: [x / 2.0, y / 2.0, z / 2.0],
            }),
            "can" => Ok(Shape::Cylinder {
                radius: x / 2.0,
                half_height: z / 2.0,
            }),
            other => anyhow::bail!("`{other}`: expected `prism` or `can`"),
        }
    }

    /// The object's height, m.
    pub fn height(&self) -> f64 {
        self.size_m[2]
    }
}

impl HandsConfig {
    pub(super) fn check(&self) -> Result<()> {
        positive("hands.glove_rate_hz", self.glove_rate_hz)?;
        non_negative("hands.glove_noise_deg", self.glove_noise_deg)?;
        positive("hands.max_skew_ms", self.max_skew_ms)?;
        positive("hands.max_gap_ms", self.max_gap_ms)?;
        positive("hands.close_s", self.close_s)?;
        self.a.check("a")?;
        self.b.check("b")?;
        if self.b.at.is_none() || self.b.mark.is_none() {
            anyhow::bail!("`hands.b` needs `at` (where the can stands) and `mark` (where it goes)");
        }
        if self.a.at.is_some() || self.a.mark.is_some() {
            anyhow::bail!(
                "`hands.a.at` and `hands.a.mark` are not arm A's: its prism stands under `scene.prism` and goes in the box"
            );
        }
        Ok(())
    }

    /// Arm `k`'s side.
    pub fn side(&self, k: usize) -> &HandSide {
        if k == 0 { &self.a } else { &self.b }
    }
}
