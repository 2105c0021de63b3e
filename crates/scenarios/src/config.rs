//! Scenario configuration: TOML with unknown keys refused and every value range-checked,
//! naming the key and the reason.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::Deserialize;

/// The embedded default scenario.
pub const DEFAULT_SCENARIO: &str = include_str!("../../../assets/scenarios/glove-fuzzy-ur3e.toml");
/// The embedded seed 000 rule base.
pub const DEFAULT_FLL: &str = include_str!("../../../assets/fuzzy/seed000_joint_velocity.fll");
/// The embedded UR3e + gripper description.
pub const DEFAULT_URDF: &str = include_str!("../../../assets/robots/ur3e_gripper.urdf");
/// The embedded calibration of the simulated operator.
pub const DEFAULT_CALIBRATION: &str = include_str!("../../../assets/calibration/sim-operator.toml");

/// Which joint-velocity controller maps the gestures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ControllerKind {
    /// Seed 000 Table 2, Mamdani, centroid (Eq. 3).
    Fuzzy,
    /// Seed 000 Eq. (4).
    Piecewise,
}

impl ControllerKind {
    /// Its name in recordings and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Fuzzy => "fuzzy",
            ControllerKind::Piecewise => "piecewise",
        }
    }
}

/// A scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GloveScenario {
    /// Scenario name.
    pub name: String,
    /// Simulation seed.
    pub seed: u64,
    /// Controller.
    pub controller: ControllerKind,
    /// Simulated-time limit, s.
    pub time_limit_s: f64,
    /// File overrides.
    #[serde(default)]
    pub files: Files,
    /// Control loop.
    #[serde(rename = "loop")]
    pub control: Loop,
    /// Gloves.
    pub glove: Glove,
    /// Low-pass filter.
    pub filter: Filter,
    /// Robot.
    pub robot: Robot,
    /// Simulated operator.
    pub operator: Operator,
    /// Pick-and-place plan.
    pub task: Task,
}

/// Files replacing the embedded assets, relative to the scenario file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Files {
    /// Rule base.
    pub fll: Option<PathBuf>,
    /// Robot description.
    pub urdf: Option<PathBuf>,
    /// Glove calibration.
    pub calibration: Option<PathBuf>,
}

/// `[loop]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Loop {
    /// Hz.
    pub rate_hz: f64,
    /// s.
    pub watchdog_s: f64,
}

/// `[glove]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Glove {
    /// Hz.
    pub rate_hz: f64,
    /// Counts.
    pub noise_counts: f64,
    /// Counts per minute.
    pub drift_counts_per_min: f64,
    /// Counts.
    pub calibration_error_counts: f64,
}

/// `[filter]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Filter {
    /// Butterworth order.
    pub order: usize,
    /// Hz.
    pub cutoff_hz: f64,
}

/// `[robot]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// deg/s at full controller output.
    pub speed_scale_deg_s: [f64; 6],
    /// deg/s².
    pub acceleration_limit_deg_s2: [f64; 6],
    /// m.
    pub capture_radius_m: f64,
}

/// `[operator]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operator {
    /// s.
    pub reaction_s: f64,
    /// Hz.
    pub decision_hz: f64,
    /// deg.
    pub tolerance_deg: f64,
    /// deg.
    pub perception_noise_deg: f64,
    /// s.
    pub approach_s: f64,
    /// s.
    pub settle_s: f64,
    /// s.
    pub grip_wait_s: f64,
    /// s.
    pub finger_tau_s: f64,
    /// s.
    pub anticipation_s: f64,
}

/// `[task]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Task {
    /// deg.
    pub home_deg: [f64; 6],
    /// deg.
    pub above_object_deg: [f64; 6],
    /// deg.
    pub grasp_deg: [f64; 6],
    /// deg.
    pub above_target_deg: [f64; 6],
    /// deg.
    pub place_deg: [f64; 6],
    /// mm.
    pub success_radius_mm: f64,
}

/// A scenario with its files loaded.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The parsed scenario.
    pub scenario: GloveScenario,
    /// Scenario text and where it came from.
    pub text: (String, String),
    /// Rule base text and where it came from.
    pub fll: (String, String),
    /// URDF text and where it came from.
    pub urdf: (String, String),
    /// Calibration text and where it came from.
    pub calibration: (String, String),
}

pub(crate) fn positive(key: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && v > 0.0) {
        bail!("`{key}` = {v}: must be a finite number above 0");
    }
    Ok(())
}

/// Control-loop rates a scenario may ask for, Hz: below 10 Hz is no teleoperation loop, and
/// above 10 kHz nothing the loop reads or drives (gloves at 90 Hz, trackers at 144 Hz, RTDE
/// at 500 Hz, CAN drives at 1 kHz) changes that often.
pub const LOOP_RATE_HZ: (f64, f64) = (10.0, 10_000.0);

/// Device sample rates a scenario may give, Hz.
pub const DEVICE_RATE_HZ: (f64, f64) = (1.0, 10_000.0);

/// The longest simulated run, s (a day).
pub const MAX_TIME_LIMIT_S: f64 = 86_400.0;

/// `v` must lie in `range` (inclusive); `key` names it in the error (a scenario key).
pub(crate) fn within(key: &str, v: f64, range: (f64, f64), unit: &str) -> Result<()> {
    within_range(&format!("`{key}`"), v, range, unit)
}

/// `v` must lie in `range` (inclusive); `what` names it in the error as it is.
pub fn within_range(what: &str, v: f64, range: (f64, f64), unit: &str) -> Result<()> {
    if !(v >= range.0 && v <= range.1) {
        bail!(
            "{what} = {v}: must be from {} to {} {unit}",
            range.0,
            range.1
        );
    }
    Ok(())
}

/// A scenario's name becomes part of its recording's file name (`runs/<name>-<time>.mcap`):
/// letters, digits, `-`, `_` and `.`, not starting with `.`, at most 64 characters.
pub(crate) fn scenario_name(name: &str) -> Result<()> {
    let ok = !name.is_empty()
        && name.len() <= 64
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if !ok {
        bail!(
            "`name` = {name:?}: must be 1 to 64 letters, digits, `-`, `_` or `.`, not starting with `.` (it names the recording file)"
        );
    }
    Ok(())
}

/// The checks every scenario's loop shares: name, time limit, loop rate, watchdog.
pub(crate) fn check_loop(
    name: &str,
    time_limit_s: f64,
    rate_hz: f64,
    watchdog_s: f64,
) -> Result<()> {
    scenario_name(name)?;
    positive("time_limit_s", time_limit_s)?;
    within("time_limit_s", time_limit_s, (0.0, MAX_TIME_LIMIT_S), "s")?;
    within("loop.rate_hz", rate_hz, LOOP_RATE_HZ, "Hz")?;
    positive("loop.watchdog_s", watchdog_s)?;
    if watchdog_s < 1.0 / rate_hz {
        bail!("`loop.watchdog_s` = {watchdog_s}: shorter than one control period (1/{rate_hz} Hz)");
    }
    within("loop.watchdog_s", watchdog_s, (0.0, 10.0), "s")
}

pub(crate) fn non_negative(key: &str, v: f64) -> Result<()> {
    if !(v.is_finite() && v >= 0.0) {
        bail!("`{key}` = {v}: must be a finite number, 0 or more");
    }
    Ok(())
}

/// A scenario file of any kind from `text` (named `origin` in errors): parsed (unknown keys
/// refused by name), then range-checked by `check`.
pub(crate) fn parse_checked<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &str,
    check: impl FnOnce(&T) -> Result<()>,
) -> Result<T> {
    let s: T = toml::from_str(text).map_err(|e| anyhow::anyhow!("{origin}: {e}"))?;
    check(&s).with_context(|| format!("{origin}: invalid scenario"))?;
    Ok(s)
}

impl GloveScenario {
    /// Parse scenario text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        parse_checked(text, origin, Self::check)
    }

    /// Range checks that serde cannot express.
    fn check(&self) -> Result<()> {
        check_loop(
            &self.name,
            self.time_limit_s,
            self.control.rate_hz,
            self.control.watchdog_s,
        )?;
        within("glove.rate_hz", self.glove.rate_hz, DEVICE_RATE_HZ, "Hz")?;
        if self.control.watchdog_s < 1.0 / self.glove.rate_hz {
            bail!(
                "`loop.watchdog_s` = {}: shorter than one glove period (1/{} Hz), every command would be stale",
                self.control.watchdog_s,
                self.glove.rate_hz
            );
        }
        non_negative("glove.noise_counts", self.glove.noise_counts)?;
        non_negative(
            "glove.drift_counts_per_min",
            self.glove.drift_counts_per_min,
        )?;
        non_negative(
            "glove.calibration_error_counts",
            self.glove.calibration_error_counts,
        )?;
        positive("filter.cutoff_hz", self.filter.cutoff_hz)?;
        for (j, (v, a)) in self
            .robot
            .speed_scale_deg_s
            .iter()
            .zip(&self.robot.acceleration_limit_deg_s2)
            .enumerate()
        {
            positive(&format!("robot.speed_scale_deg_s[{j}]"), *v)?;
            positive(&format!("robot.acceleration_limit_deg_s2[{j}]"), *a)?;
        }
        positive("robot.capture_radius_m", self.robot.capture_radius_m)?;
        let o = &self.operator;
        positive("operator.reaction_s", o.reaction_s)?;
        positive("operator.decision_hz", o.decision_hz)?;
        positive("operator.tolerance_deg", o.tolerance_deg)?;
        non_negative("operator.perception_noise_deg", o.perception_noise_deg)?;
        positive("operator.approach_s", o.approach_s)?;
        non_negative("operator.settle_s", o.settle_s)?;
        non_negative("operator.grip_wait_s", o.grip_wait_s)?;
        positive("operator.finger_tau_s", o.finger_tau_s)?;
        non_negative("operator.anticipation_s", o.anticipation_s)?;
        positive("task.success_radius_mm", self.task.success_radius_mm)?;
        for (name, pose) in self.poses() {
            if let Some(j) = pose.iter().position(|v| !v.is_finite()) {
                bail!("`task.{name}[{j}]` = {}: must be finite", pose[j]);
            }
        }
        Ok(())
    }

    /// The plan's poses by key name, degrees.
    pub fn poses(&self) -> [(&'static str, [f64; 6]); 5] {
        let t = &self.task;
        [
            ("home_deg", t.home_deg),
            ("above_object_deg", t.above_object_deg),
            ("grasp_deg", t.grasp_deg),
            ("above_target_deg", t.above_target_deg),
            ("place_deg", t.place_deg),
        ]
    }
}

/// Scenario text (either kind) with some keys set: `("loop.rate_hz", 1000.0)` — for runs
/// derived from a scenario (short test runs, the soak), so that the recording stores what ran.
/// `origin` names the text in errors; a key whose table is missing is an error.
pub fn with_values(text: &str, origin: &str, values: &[(&str, f64)]) -> Result<String> {
    let mut table: toml::Table =
        toml::from_str(text).map_err(|e| anyhow::anyhow!("{origin}: {e}"))?;
    for (key, v) in values {
        let mut at = &mut table;
        let mut parts: Vec<&str> = key.split('.').collect();
        let last = parts.pop().unwrap_or_default();
        for p in parts {
            at = at
                .get_mut(p)
                .and_then(toml::Value::as_table_mut)
                .with_context(|| format!("{origin}: no table `{p}` for `{key}`"))?;
        }
        at.insert(last.into(), toml::Value::Float(*v));
    }
    toml::to_string(&table).context("writing the scenario")
}

impl Loaded {
    /// The embedded default scenario.
    pub fn embedded() -> Result<Self> {
        Self::from_text(DEFAULT_SCENARIO, "embedded glove-fuzzy-ur3e", None)
    }

    /// A scenario file and the files it names.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = gauntlet_runtime::files::read_text(path)
            .with_context(|| format!("reading scenario {}", path.display()))?;
        Self::from_text(&text, &path.display().to_string(), path.parent())
    }

    /// A scenario from its text; the files it names are read from `dir` (or the working
    /// directory).
    pub fn from_text(text: &str, origin: &str, dir: Option<&Path>) -> Result<Self> {
        let scenario = GloveScenario::parse(text, origin)?;
        let load = |p: &Option<PathBuf>, embedded: &str, what: &str| -> Result<(String, String)> {
            match p {
                None => Ok((embedded.to_owned(), format!("embedded {what}"))),
                Some(p) => {
                    let full = dir.map_or_else(|| p.clone(), |d| d.join(p));
                    let text = gauntlet_runtime::files::read_text(&full).with_context(|| {
                        format!("{origin}: files.{what} = {}: cannot read", full.display())
                    })?;
                    Ok((text, full.display().to_string()))
                }
            }
        };
        Ok(Self {
            fll: load(&scenario.files.fll, DEFAULT_FLL, "fll")?,
            urdf: load(&scenario.files.urdf, DEFAULT_URDF, "urdf")?,
            calibration: load(
                &scenario.files.calibration,
                DEFAULT_CALIBRATION,
                "calibration",
            )?,
            text: (text.to_owned(), origin.to_owned()),
            scenario,
        })
    }

    /// The same scenario with another simulated-time limit (short runs for tests and
    /// benchmarks); the scenario text is rewritten too, so a recording stores what ran.
    pub fn with_time_limit(&self, seconds: f64) -> Result<Self> {
        let text = with_values(&self.text.0, &self.text.1, &[("time_limit_s", seconds)])?;
        Self::from_texts(
            &text,
            &self.fll.0,
            &self.urdf.0,
            &self.calibration.0,
            &format!("{} (time limit {seconds} s)", self.text.1),
        )
    }

    /// A scenario from its texts (as a recording stores them); `origin` names it in errors.
    pub fn from_texts(
        scenario: &str,
        fll: &str,
        urdf: &str,
        calibration: &str,
        origin: &str,
    ) -> Result<Self> {
        Ok(Self {
            scenario: GloveScenario::parse(scenario, origin)?,
            text: (scenario.to_owned(), origin.to_owned()),
            fll: (fll.to_owned(), format!("{origin}: rule base")),
            urdf: (urdf.to_owned(), format!("{origin}: robot description")),
            calibration: (calibration.to_owned(), format!("{origin}: calibration")),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_keys_are_refused_by_name() {
        let text = DEFAULT_SCENARIO.replace("[loop]\n", "[loop]\nrate_hz_typo = 3\n");
        let e = format!("{:#}", GloveScenario::parse(&text, "x.toml").unwrap_err());
        assert!(e.contains("rate_hz_typo") && e.contains("x.toml"), "{e}");
    }

    #[test]
    fn a_scenario_without_limits_does_not_load() {
        // docs/design.md invariant 5: there is no default for the acceleration limits.
        let text: String = DEFAULT_SCENARIO
            .lines()
            .filter(|l| !l.starts_with("acceleration_limit_deg_s2"))
            .map(|l| format!("{l}\n"))
            .collect();
        let e = format!("{:#}", GloveScenario::parse(&text, "x.toml").unwrap_err());
        assert!(e.contains("acceleration_limit_deg_s2"), "{e}");
    }

    #[test]
    fn rates_names_and_limits_out_of_range_are_refused_by_name() {
        for (from, to, key) in [
            ("rate_hz = 500.0", "rate_hz = 1e300", "loop.rate_hz"),
            ("rate_hz = 500.0", "rate_hz = 1e-3", "loop.rate_hz"),
            ("rate_hz = 90.0", "rate_hz = 0.0", "glove.rate_hz"),
            ("name = \"glove-fuzzy-ur3e\"", "name = \"../x\"", "name"),
            ("name = \"glove-fuzzy-ur3e\"", "name = \"a/b\"", "name"),
            (
                "time_limit_s = 300.0",
                "time_limit_s = 1e12",
                "time_limit_s",
            ),
        ] {
            assert!(DEFAULT_SCENARIO.contains(from), "{from}");
            let text = DEFAULT_SCENARIO.replacen(from, to, 1);
            let e = format!("{:#}", GloveScenario::parse(&text, "x.toml").expect_err(to));
            assert!(e.contains(&format!("`{key}`")), "{to}: {e}");
        }
    }

    #[test]
    fn out_of_range_values_name_the_key() {
        let text = DEFAULT_SCENARIO.replace("watchdog_s = 0.1", "watchdog_s = -1");
        let e = format!("{:#}", GloveScenario::parse(&text, "x.toml").unwrap_err());
        assert!(e.contains("loop.watchdog_s") && e.contains("-1"), "{e}");
        let text =
            DEFAULT_SCENARIO.replace("speed_scale_deg_s = [30.0,", "speed_scale_deg_s = [nan,");
        let e = format!("{:#}", GloveScenario::parse(&text, "x.toml").unwrap_err());
        assert!(e.contains("speed_scale_deg_s[0]"), "{e}");
        let text = DEFAULT_SCENARIO.replace("controller = \"fuzzy\"", "controller = \"pid\"");
        let e = format!("{:#}", GloveScenario::parse(&text, "x.toml").unwrap_err());
        assert!(e.contains("pid"), "{e}");
    }
}
