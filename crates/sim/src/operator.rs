//! A simulated operator who watches the robot and works through a plan with seed 000's
//! gestures (Table 1): the left ring finger sets the direction, one right finger the speed of
//! one joint, the left index finger the gripper.

use std::collections::VecDeque;

use gauntlet_core::{GLOVE_CHANNELS, Hand};
use gauntlet_mapping::{LEFT_GRIPPER as LEFT_INDEX, LEFT_RING, TABLE1};
use nalgebra::SVector;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

use crate::SimHand;

/// One step of the operator's plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Bring the arm to these joint positions (rad), joint by joint.
    MoveTo(SVector<f64, 6>),
    /// Close the gripper and wait for it.
    Close,
    /// Open the gripper and wait for it.
    Open,
}

/// How the simulated person behaves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatorConfig {
    /// Delay between the robot moving and the operator reacting to it, s.
    pub reaction_s: f64,
    /// How often the operator revises the gesture, Hz.
    pub decision_hz: f64,
    /// A joint within this of its goal counts as there, rad.
    pub tolerance_rad: f64,
    /// Standard deviation of the operator's perception of joint positions, rad.
    pub perception_noise_rad: f64,
    /// The operator aims to close the remaining error in about this long, s.
    pub approach_s: f64,
    /// How long the robot must look still and on target before the next step, s.
    pub settle_s: f64,
    /// How long the operator waits after a gripper gesture, s.
    pub grip_wait_s: f64,
    /// Time constant of finger motion, s.
    pub finger_tau_s: f64,
    /// How far ahead the operator extrapolates the joint's motion when deciding to stop, s.
    pub anticipation_s: f64,
}

/// The controller's speed as a function of the right finger's flexion, as the operator has
/// learned it in a short practice session: |normalised velocity| for right_x on a grid, with
/// the left ring held for positive motion.
#[derive(Debug, Clone)]
pub struct SpeedCurve {
    x: Vec<f64>,
    speed: Vec<f64>,
}

impl SpeedCurve {
    /// Learn the curve by trying `velocity(right_x)` on a grid of 201 flexions.
    pub fn learn(mut velocity: impl FnMut(f64) -> f64) -> Self {
        let x: Vec<f64> = (0..=200).map(|i| -1.0 + i as f64 / 100.0).collect();
        let mut best: f64 = 0.0;
        let speed = x
            .iter()
            .map(|&xi| {
                best = best.max(velocity(xi).abs());
                best
            })
            .collect();
        Self { x, speed }
    }

    /// The fastest normalised speed the gesture can give.
    pub fn max_speed(&self) -> f64 {
        self.speed.last().copied().unwrap_or(0.0)
    }

    /// The least flexion giving at least `speed`.
    pub fn flexion_for(&self, speed: f64) -> f64 {
        let i = self.speed.partition_point(|s| *s < speed);
        self.x.get(i).copied().unwrap_or(1.0)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Activity {
    /// Choosing what to do next.
    Idle,
    /// Setting the direction finger for joint `j`, then moving it: continuously (`nudge` is
    /// None) or as one short pulse of the given duration.
    Aiming {
        j: usize,
        dir: f64,
        nudge: Option<f64>,
    },
    /// Driving joint `j` continuously in direction `dir`.
    Driving { j: usize, dir: f64 },
    /// Holding a pulse until `until`.
    Nudging { until: f64 },
    /// Waiting until `until` (after a gripper gesture or a pulse).
    Waiting { until: f64 },
}

/// The simulated operator.
#[derive(Debug, Clone)]
pub struct SimOperator {
    cfg: OperatorConfig,
    plan: Vec<Action>,
    step: usize,
    curve: SpeedCurve,
    positive_direction: f64,
    speed_scale: SVector<f64, 6>,
    seen: VecDeque<(f64, SVector<f64, 6>)>,
    next_decision: f64,
    activity: Activity,
    settled_since: Option<f64>,
    last_perceived: Option<(f64, SVector<f64, 6>)>,
    velocity: SVector<f64, 6>,
    /// Per joint, how much longer than computed the operator has learned to hold a pulse.
    nudge_gain: [f64; 6],
    /// The pulse just made: joint and its error before.
    last_nudge: Option<(usize, f64)>,
    left: SimHand,
    right: SimHand,
    rng: SmallRng,
    finished_at: Option<f64>,
}

/// Errors below this many tolerances are closed with short pulses instead of a continuous
/// motion, as people do for fine positioning.
const FINE_BAND: f64 = 10.0;
/// Normalised speed of a pulse.
const NUDGE_SPEED: f64 = 0.15;

impl SimOperator {
    /// An operator with a plan, a learned speed curve, the left-ring flexion that gives
    /// positive motion, and each joint's velocity scale (rad/s at full output).
    pub fn new(
        cfg: OperatorConfig,
        plan: Vec<Action>,
        curve: SpeedCurve,
        positive_direction: f64,
        speed_scale: SVector<f64, 6>,
        seed: u64,
    ) -> Self {
        let mut left = SimHand::new(cfg.finger_tau_s);
        let mut right = SimHand::new(cfg.finger_tau_s);
        for i in 0..GLOVE_CHANNELS {
            left.aim(i, -1.0);
            right.aim(i, -1.0);
        }
        // Rest the direction finger at M (zero), where Table 2 commands nothing.
        left.aim(LEFT_RING, 0.0);
        Self {
            cfg,
            plan,
            step: 0,
            curve,
            positive_direction,
            speed_scale,
            seen: VecDeque::new(),
            next_decision: 0.0,
            activity: Activity::Idle,
            settled_since: None,
            last_perceived: None,
            velocity: SVector::zeros(),
            nudge_gain: [1.0; 6],
            last_nudge: None,
            left,
            right,
            rng: SmallRng::seed_from_u64(seed),
            finished_at: None,
        }
    }

    /// The hand wearing the `hand` glove.
    pub fn hand(&self, hand: Hand) -> &SimHand {
        match hand {
            Hand::Left => &self.left,
            Hand::Right => &self.right,
        }
    }

    /// Index of the plan step in progress (== plan length when done).
    pub fn step_index(&self) -> usize {
        self.step
    }

    /// When the plan was completed, if it was.
    pub fn finished_at(&self) -> Option<f64> {
        self.finished_at
    }

    /// Watch the robot at joint positions `q` at time `t`, think, and move the fingers for `dt`.
    pub fn advance(&mut self, t: f64, dt: f64, q: &SVector<f64, 6>) {
        self.seen.push_back((t, *q));
        while self.seen.len() > 1 && self.seen[1].0 <= t - self.cfg.reaction_s {
            self.seen.pop_front();
        }
        if t >= self.next_decision {
            self.next_decision = t + 1.0 / self.cfg.decision_hz;
            let perceived = self.seen[0].1.map(|x| {
                x + self.cfg.perception_noise_rad * self.rng.sample::<f64, _>(StandardNormal)
            });
            if let Some((tp, qp)) = self.last_perceived {
                let inst = (perceived - qp) / (t - tp).max(1e-6);
                self.velocity += (inst - self.velocity) * 0.1;
            }
            self.last_perceived = Some((t, perceived));
            // Where the joint will be once the operator's own lag has played out.
            let ahead = perceived + self.velocity * self.cfg.anticipation_s;
            self.decide(t, &perceived, &ahead);
        }
        self.left.advance(dt);
        self.right.advance(dt);
    }

    fn straighten_right(&mut self) {
        for c in TABLE1 {
            self.right.aim(c, -1.0);
        }
    }

    fn next_step(&mut self, t: f64) {
        self.step += 1;
        self.activity = Activity::Idle;
        self.settled_since = None;
        if self.step == self.plan.len() {
            self.finished_at = Some(t);
        }
    }

    fn decide(&mut self, t: f64, q: &SVector<f64, 6>, ahead: &SVector<f64, 6>) {
        let Some(action) = self.plan.get(self.step).copied() else {
            self.straighten_right();
            self.left.aim(LEFT_RING, 0.0);
            return;
        };
        let tol = self.cfg.tolerance_rad;
        match (action, self.activity) {
            (_, Activity::Waiting { until }) => {
                if t >= until {
                    match action {
                        Action::Close | Action::Open => self.next_step(t),
                        Action::MoveTo(_) => self.activity = Activity::Idle,
                    }
                }
            }
            (Action::Close | Action::Open, _) => {
                self.straighten_right();
                self.left
                    .aim(LEFT_INDEX, if action == Action::Close { 1.0 } else { -1.0 });
                self.activity = Activity::Waiting {
                    until: t + self.cfg.grip_wait_s,
                };
            }
            (Action::MoveTo(_), Activity::Aiming { j, dir, nudge }) => {
                // Set the direction first, with the speed finger straight (no motion).
                let ring = self.positive_direction * dir;
                self.left.aim(LEFT_RING, ring);
                if (self.left.felt(LEFT_RING) - ring).abs() > 0.1 {
                    return;
                }
                let channel = TABLE1[j];
                self.activity = match nudge {
                    None => {
                        self.right.aim(channel, 1.0);
                        Activity::Driving { j, dir }
                    }
                    Some(duration) => {
                        self.right.aim(channel, self.curve.flexion_for(NUDGE_SPEED));
                        Activity::Nudging {
                            until: t + duration,
                        }
                    }
                };
            }
            (Action::MoveTo(goal), Activity::Driving { j, dir }) => {
                let e_ahead = goal[j] - ahead[j];
                if e_ahead * dir < FINE_BAND * tol / 2.0 {
                    // Close enough to finish with pulses: let go and let the arm settle.
                    self.straighten_right();
                    self.activity = Activity::Waiting {
                        until: t + self.cfg.settle_s,
                    };
                    return;
                }
                let want = (e_ahead.abs() / (self.cfg.approach_s * self.speed_scale[j]))
                    .min(self.curve.max_speed());
                self.right.aim(TABLE1[j], self.curve.flexion_for(want));
            }
            (Action::MoveTo(_), Activity::Nudging { until }) => {
                if t >= until {
                    self.straighten_right();
                    self.activity = Activity::Waiting {
                        until: t + self.cfg.reaction_s + self.cfg.settle_s,
                    };
                }
            }
            (Action::MoveTo(goal), Activity::Idle) => {
                let e = goal - q;
                if let Some((j, before)) = self.last_nudge.take() {
                    // Learn from the last pulse: too little motion → hold longer next time;
                    // overshoot → shorter.
                    let ratio = (before - e[j]) / before;
                    if ratio < 0.3 {
                        self.nudge_gain[j] = (self.nudge_gain[j] * 1.6).min(30.0);
                    } else if ratio > 1.5 {
                        self.nudge_gain[j] = (self.nudge_gain[j] * 0.6).max(0.2);
                    }
                }
                let (j, _) = e.iamax_full();
                if e[j].abs() < tol {
                    let since = *self.settled_since.get_or_insert(t);
                    if t - since >= self.cfg.settle_s {
                        self.next_step(t);
                    }
                    return;
                }
                self.settled_since = None;
                let dir = e[j].signum();
                let nudge = (e[j].abs() < FINE_BAND * tol)
                    .then(|| self.nudge_gain[j] * e[j].abs() / (NUDGE_SPEED * self.speed_scale[j]));
                if nudge.is_some() {
                    self.last_nudge = Some((j, e[j]));
                }
                self.activity = Activity::Aiming { j, dir, nudge };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_curve_inverts_a_monotone_controller() {
        let c = SpeedCurve::learn(|x| if x > 0.5 { x - 0.5 } else { 0.0 });
        assert!((c.max_speed() - 0.5).abs() < 1e-12);
        assert!((c.flexion_for(0.25) - 0.75).abs() < 0.011);
        assert_eq!(c.flexion_for(10.0), 1.0);
    }
}
