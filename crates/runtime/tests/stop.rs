//! Stopping a run early: the robots are brought to rest through `halt`, within their limits,
//! before the run ends — on a stop request, on a failed control step.

use gauntlet_core::{Stage, Tap};
use gauntlet_runtime::{Pacing, Scenario, Stop, run};

/// One joint driven at 1 rad/s, braked at `decel` rad/s² when halting; fails at `fail_at`.
struct Joint {
    v: f64,
    decel: f64,
    fail_at: f64,
    stop: Option<(Stop, f64)>,
    halting_ticks: u64,
    largest_change: f64,
}

impl Joint {
    fn new() -> Self {
        Self {
            v: 0.0,
            decel: 5.0,
            fail_at: f64::INFINITY,
            stop: None,
            halting_ticks: 0,
            largest_change: 0.0,
        }
    }

    fn command(&mut self, v: f64, t: f64, tap: &mut impl Tap) {
        self.largest_change = self.largest_change.max((v - self.v).abs());
        self.v = v;
        tap.record(Stage::Command(0), t, &[v]);
    }
}

const DT: f64 = 0.002;

impl Scenario for Joint {
    fn period_s(&self) -> f64 {
        DT
    }
    fn time_limit_s(&self) -> f64 {
        2.0
    }
    fn plan(&self) -> Vec<&'static str> {
        vec!["move"]
    }
    fn world(&mut self, t: f64, _tap: &mut impl Tap) {
        if let Some((stop, at)) = &self.stop
            && t >= *at
        {
            stop.request();
        }
    }
    fn control(&mut self, t: f64, tap: &mut impl Tap) -> Result<(), String> {
        if t >= self.fail_at {
            return Err("glove on /dev/ttyUSB0: disconnected".into());
        }
        // Accelerate toward 1 rad/s within the same limit.
        let v = (self.v + self.decel * DT).min(1.0);
        self.command(v, t, tap);
        Ok(())
    }
    fn halt(&mut self, t: f64, tap: &mut impl Tap) -> Result<bool, String> {
        self.halting_ticks += 1;
        let v = (self.v - self.decel * DT).max(0.0);
        self.command(v, t, tap);
        Ok(v == 0.0)
    }
    fn physics(&mut self, _t: f64, _tap: &mut impl Tap) {}
    fn plan_step(&self) -> usize {
        0
    }
    fn finished(&self) -> bool {
        false
    }
}

#[test]
fn a_stop_request_brings_the_robot_to_rest_within_its_limits_then_ends_the_run() {
    let stop = Stop::new();
    let mut s = Joint::new();
    s.stop = Some((stop.clone(), 1.0));
    let out = run(&mut s, Pacing::Simulated, None, &mut (), &stop, |s, _| s.v).expect("runs");
    assert!(out.run.interrupted);
    assert!(out.run.failure.is_none(), "{:?}", out.run.failure);
    assert_eq!(out.summary, 0.0, "at rest");
    // From 1 rad/s at 5 rad/s²: 0.2 s, 100 ticks, never faster than the limit.
    assert_eq!(s.halting_ticks, 100);
    let halted = out.run.halted_in_s.expect("came to rest");
    assert!((halted - 0.198).abs() < 1e-9, "{halted}");
    assert!(s.largest_change <= 5.0 * DT + 1e-12);
    assert!(out.run.end_s < 1.25, "{}", out.run.end_s);
}

#[test]
fn a_failed_control_step_halts_the_robot_and_is_the_runs_failure() {
    let mut s = Joint::new();
    s.fail_at = 0.5;
    let out = run(
        &mut s,
        Pacing::Simulated,
        None,
        &mut (),
        &Stop::new(),
        |s, _| s.v,
    )
    .expect("runs");
    assert!(!out.run.interrupted);
    let f = out.run.failure.expect("failed");
    assert!(f.contains("t = 0.500 s") && f.contains("ttyUSB0"), "{f}");
    assert_eq!(out.summary, 0.0);
    assert!(out.run.halted_in_s.is_some());
    assert!(s.largest_change <= 5.0 * DT + 1e-12);
}

#[test]
fn a_run_without_a_stop_is_unchanged() {
    let mut s = Joint::new();
    let out = run(
        &mut s,
        Pacing::Simulated,
        None,
        &mut (),
        &Stop::new(),
        |s, _| s.v,
    )
    .expect("runs");
    assert_eq!(out.run.steps, 1000);
    assert_eq!((s.halting_ticks, out.run.halted_in_s), (0, None));
}
