#![doc = include_str!("../README.md")]
//!
//! Each kind is a folder: it supplies its world, its operator, its pipeline and the streams it
//! records to the runtime (`gauntlet-runtime`), which runs the loop.

pub mod arm;
pub mod arm_hand;
pub mod config;
pub mod dual_arm;
mod error;
pub mod glove_fuzzy_ur3e;
mod kind;
pub mod pipeline;
pub mod text;

pub use arm::{Arm, ArmDrivers, ArmSlot};
pub use error::ScenarioError;
pub use kind::{Asked, Named, Ran, RunOptions, ScenarioFile, ScenarioKind};
pub(crate) use kind::{ran, run_on_runtime};

/// Every scenario kind. A new kind is its folder and one line here; everything that lists,
/// runs, replays, reports or sweeps scenarios reads this list.
pub static KINDS: &[&dyn ScenarioKind] =
    &[&glove_fuzzy_ur3e::Kind, &dual_arm::Kind, &arm_hand::Kind];

/// The default scenario (`gauntlet run` with no name): the first kind's first.
pub fn default_scenario() -> &'static Named {
    &KINDS[0].scenarios()[0]
}

/// Every named scenario, kind by kind, with its kind.
pub fn all() -> impl Iterator<Item = (&'static dyn ScenarioKind, &'static Named)> {
    KINDS
        .iter()
        .flat_map(|k| k.scenarios().iter().map(move |n| (*k, n)))
}

/// The scenario called `name`, or an error listing those there are.
pub fn named(name: &str) -> Result<(&'static dyn ScenarioKind, &'static Named), ScenarioError> {
    all().find(|(_, n)| n.name == name).ok_or_else(|| {
        ScenarioError::Input(anyhow::anyhow!(
            "unknown scenario `{name}` (available: {}; `gauntlet run --list` says what each is)",
            all().map(|(_, n)| n.name).collect::<Vec<_>>().join(", ")
        ))
    })
}

/// The kind of a recording made before recordings named their kind (seed 000's scenario was
/// then the only one).
pub const KIND_OF_UNNAMED: &str = "glove-fuzzy-ur3e";

/// The kind `rec` says it is a recording of (or [`KIND_OF_UNNAMED`]).
pub fn recorded_kind(rec: &gauntlet_runtime::replay::Recording) -> Result<&str, ScenarioError> {
    Ok(rec.kind()?.unwrap_or(KIND_OF_UNNAMED))
}

/// The kind that made `rec`, or an error naming the kind it records and those this Gauntlet
/// knows.
pub fn kind_of(
    rec: &gauntlet_runtime::replay::Recording,
) -> Result<&'static dyn ScenarioKind, ScenarioError> {
    let kind = recorded_kind(rec)?;
    KINDS
        .iter()
        .copied()
        .find(|k| k.recorded_as().contains(&kind))
        .ok_or_else(|| {
            ScenarioError::Input(anyhow::anyhow!(
                "{}: recorded by scenario kind `{kind}`, which this Gauntlet does not know (it knows {})",
                rec.origin,
                KINDS
                    .iter()
                    .flat_map(|k| k.recorded_as())
                    .copied()
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })
}

/// Replay `rec` as its kind does.
pub fn replay(
    rec: &gauntlet_runtime::replay::Recording,
) -> Result<gauntlet_runtime::replay::ReplayReport, ScenarioError> {
    kind_of(rec)?.replay(rec)
}

/// The HTML report of `rec`, with its kind's figures.
pub fn report(rec: &gauntlet_runtime::replay::Recording) -> Result<String, ScenarioError> {
    Ok(gauntlet_view::report::page(
        rec,
        &kind_of(rec)?.figures(rec)?,
    )?)
}

/// The `--fault` help: each scenario's devices (scenarios with the same devices together).
pub fn fault_devices_help() -> String {
    let mut groups: Vec<(Vec<&str>, Vec<&str>)> = Vec::new();
    for (_, n) in all() {
        let devices: Vec<&str> = n.streams.iter().chain(n.arms).copied().collect();
        match groups.iter_mut().find(|(d, _)| *d == devices) {
            Some((_, names)) => names.push(n.name),
            None => groups.push((devices, vec![n.name])),
        }
    }
    let mut s = String::new();
    for (devices, names) in groups {
        let devices: Vec<String> = devices.iter().map(|d| format!("`{d}`")).collect();
        s.push_str(&format!("{} ({}); ", devices.join(", "), names.join(", ")));
    }
    s.push_str("`recording` (every scenario)");
    s
}

#[cfg(test)]
mod tests;
