//! The pieces every scenario's summary text shares (each kind prints its own, in its folder's
//! `text.rs`).

/// Append one formatted line to a `String`.
#[macro_export]
macro_rules! out {
    ($s:expr, $($arg:tt)*) => {{
        $s.push_str(&format!($($arg)*));
        $s.push('\n');
    }};
}
pub use crate::out;

/// The control-step line of a summary (and the deadline misses of a real-time run).
pub(crate) fn control_step(
    t: &mut String,
    p: &gauntlet_runtime::Percentiles,
    note: &str,
    misses: u64,
) {
    out!(
        t,
        "control step        p50 {:.1} us   p99 {:.1} us   p99.9 {:.1} us   max {:.1} us{note}",
        p.p50,
        p.p99,
        p.p99_9,
        p.max
    );
    if misses > 0 {
        out!(t, "deadline misses     {misses}");
    }
}

/// The task's line of a summary, and how the arms were stopped if the run ended early.
pub(crate) fn task_line(
    t: &mut String,
    failure: &Option<String>,
    interrupted: bool,
    halted: Option<f64>,
) {
    match (failure, interrupted) {
        (None, _) => out!(t, "task                success"),
        (Some(why), true) => out!(t, "task                STOPPED: {why}"),
        (Some(why), false) => out!(t, "task                FAILED: {why}"),
    }
    if let Some(h) = halted {
        out!(
            t,
            "stopping            arms braked to rest in {:.3} s (coordinated, within the acceleration limits)",
            h
        );
    }
}

/// A servo's holds by reason, those that happened: "workspace 1, singularity 2", or "none".
pub(crate) fn holds(a: &gauntlet_servo::ServoCounts) -> String {
    let holds: Vec<String> = a
        .holds
        .iter()
        .filter(|(_, v)| **v > 0)
        .map(|(k, v)| format!("{k} {v}"))
        .collect();
    if holds.is_empty() {
        "none".to_owned()
    } else {
        holds.join(", ")
    }
}
