//! The simulated operator of seed 001's arm-hand station: one hand on the SpaceMouse (the arm's
//! TCP velocity and the three mode buttons), the other in the CyberGlove (the robot hand under
//! full teleoperation). It watches the palm and the hand as the world and hand-eye cameras
//! would show them and works through the task's plan: steer the palm to each waypoint, press a
//! button and wait for the hand.

use gauntlet_hands::{GloveToHand, Mode, Preshape, min_jerk};
use gauntlet_mapping::PuckParams;
use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand_distr::{Distribution, Normal};

use super::config::ArmHandScenario;

/// SpaceMouse buttons: the seed's three — (1) mode switch, (2) preshape, (3) grasp — and (4)
/// select the next preshape (the seed's operator selects one; it does not say how).
pub const BUTTONS: usize = 4;

/// The button that selects the next preshape (0-based).
pub const SELECT: usize = 3;
/// Sensors of a CyberGlove (22-sensor model).
pub const GLOVE_SENSORS: usize = 22;
/// How long the operator takes to open or close the glove hand, s.
const GLOVE_MOVE_S: f64 = 0.5;
/// How long the operator takes to straighten the fingers that cage an object, letting go, s
/// (the ball of the sphere precise grasp: straightened in 0.5 s, the index and ring rolled it
/// up to 3 mm further from where it was set down than in 1.5 s, seeds 1-4).
pub const RELEASE_MOVE_S: f64 = 1.5;
/// How long a button is held down, s.
const PRESS_S: f64 = 0.1;
/// Tremor on each SpaceMouse axis, counts (inside the dead band: it moves nothing at rest).
const TREMOR_COUNTS: f64 = 3.0;

/// What the operator does at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Steer the palm to this position (world, m).
    Steer(Vector3<f64>),
    /// Steer the object in the hand to this position (world, m): the operator watches where
    /// the object is, not where the palm is.
    Carry(Vector3<f64>),
    /// Set the object in the hand down: its centre to this position, the height taken above
    /// the top of what it is to stand on as the operator sees it (the table, or a tower's
    /// block below, which may have settled a little lower than it was placed).
    SetDown(Vector3<f64>),
    /// Move the palm by this much from where it is when the step begins (world, m).
    Withdraw(Vector3<f64>),
    /// Press SpaceMouse button `k` (0-based) and wait for the hand as `Wait` says.
    Press(usize, Wait),
    /// Hold the glove hand in this posture from now on, and wait this long, s.
    Glove(Posture, f64),
    /// Keep still for this long, s (the devices go on reporting).
    Keep(f64),
    /// Turn to object `k` (a tower's next block): the one the operator watches and carries.
    Focus(usize),
    /// Press button 4 until the hand's preshape `k` (its index in the hand's file) is selected.
    Select(usize),
    /// Move the drawer (drawing it by its handle in the hand, or pushing it with the palm) until
    /// it is drawn this far, m: the operator watches the drawer, not the palm, and moves the
    /// palm along x only.
    Draw(f64),
}

/// The posture the operator holds the glove hand in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Posture {
    /// Open, the robot hand following it open (ready to let go).
    Open,
    /// The preshape's release posture (its `release` fingers straightened), reached slowly
    /// ([`RELEASE_MOVE_S`]): to let go of an object the open posture still cages.
    Release,
    /// Closed on what the robot hand holds: the hand's posture as the operator sees it when
    /// closing, each closing joint `squeeze_deg` further in (the reference lies inside the
    /// object, so under full teleoperation the fingers squeeze it).
    Closed,
}

/// What the operator waits for after pressing a button.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wait {
    /// A pause.
    Pause,
    /// The hand to finish its preshape (its mode back to holding).
    Preshape,
    /// Every closing joint of the autonomous grasp in torque control (stricter than the hand's
    /// own report, which asks one per closing finger), or the operator's patience to run out.
    Grasp,
    /// The hand to open after returning to full teleoperation.
    Open,
}

/// What the operator sees of the robot at a step.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// The palm (world).
    pub palm: Isometry3<f64>,
    /// The centre of the object the operator works on (world).
    pub object: Vector3<f64>,
    /// Height of the top of what that object is to stand on (the table: 0), m.
    pub support_top: f64,
    /// How far the drawer is drawn (none: 0), m.
    pub drawer_opening: f64,
    /// The hand's mode.
    pub mode: Mode,
    /// Joints in torque control, and how many the grasp closes.
    pub torque_joints: usize,
    /// Degrees of freedom the selected preshape closes.
    pub closing: usize,
    /// Which preshape is selected (its index in the hand's file).
    pub selected: usize,
}

/// The devices' readings the operator produced at a step (each only when the device reports).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Readings {
    /// SpaceMouse axes (counts) and buttons, when it reported.
    pub puck: Option<([f64; 6], [bool; BUTTONS])>,
    /// Glove angles (rad), when it reported.
    pub glove: Option<Vec<f64>>,
}

/// The operator.
pub struct Operator {
    /// The plan: a name per step and what to do.
    pub plan: Vec<(&'static str, Action)>,
    /// Which step.
    pub at: usize,
    /// The object the operator works on.
    pub focus: usize,
    /// When the operator finished, s.
    pub finished_at: Option<f64>,
    puck: PuckParams,
    gain: f64,
    tolerance: f64,
    pause: f64,
    grasp_wait: f64,
    /// When the current step began, and when its condition was first met.
    since: f64,
    met_at: Option<f64>,
    pressed_at: Option<f64>,
    /// Where a withdrawal goes, set when it begins.
    from: Option<Vector3<f64>>,
    puck_period: f64,
    glove_period: f64,
    next_puck: u64,
    next_glove: u64,
    axes: [f64; 6],
    relaxed: Vec<f64>,
    /// The glove that holds the robot hand in the preshape's release posture (rad).
    release: Vec<f64>,
    closed: Vec<f64>,
    /// The glove hand's move: from, to (sensor angles, rad), since when (s).
    glove_from: Vec<f64>,
    glove_to: Vec<f64>,
    glove_t0: f64,
    /// How long the glove hand's current move takes, s.
    glove_move_s: f64,
    map: GloveToHand,
    /// Per degree of freedom, how much further than the hand's posture a closed glove goes,
    /// rad (signed: the preshape's closing sense; 0 for joints it does not close).
    squeeze: Vec<f64>,
    /// The robot hand's angles as the operator last saw them (the hand-eye camera), rad.
    hand: Vec<f64>,
    scratch: Vec<f64>,
    /// Whether the current step has begun (its first tick done).
    entered: bool,
    rng: SmallRng,
    glove_noise: Normal<f64>,
    tremor: Normal<f64>,
}

impl Operator {
    /// The operator for `s` with its `plan`, the glove's `map`, the selected preshape (the
    /// operator holds their own hand so that the robot's takes its open posture, ready to let
    /// go, and knows which joints it closes) and the devices' parameters.
    pub fn new(
        s: &ArmHandScenario,
        plan: Vec<(&'static str, Action)>,
        map: &GloveToHand,
        preshape: &Preshape,
        puck: PuckParams,
        seed: u64,
    ) -> anyhow::Result<Self> {
        let o = &s.operator;
        let mut map = map.clone();
        let mut relaxed = vec![0.0; GLOVE_SENSORS];
        map.sensors_for(&preshape.open, &mut relaxed)?;
        let n = preshape.open.len();
        let mut release = vec![0.0; GLOVE_SENSORS];
        map.sensors_for(
            preshape.release.as_ref().unwrap_or(&preshape.open),
            &mut release,
        )?;
        let squeeze = o.squeeze_deg.to_radians();
        Ok(Self {
            plan,
            at: 0,
            focus: 0,
            finished_at: None,
            puck,
            gain: o.gain_per_s,
            tolerance: o.tolerance_m,
            pause: o.pause_s,
            grasp_wait: o.grasp_wait_s,
            since: 0.0,
            met_at: None,
            pressed_at: None,
            from: None,
            puck_period: 1.0 / s.spacemouse.rate_hz,
            glove_period: 1.0 / s.glove.rate_hz,
            next_puck: 0,
            next_glove: 0,
            axes: [0.0; 6],
            closed: relaxed.clone(),
            glove_from: relaxed.clone(),
            glove_to: relaxed.clone(),
            glove_t0: 0.0,
            glove_move_s: GLOVE_MOVE_S,
            relaxed,
            release,
            map,
            squeeze: (0..n).map(|d| squeeze * preshape.closing_sign(d)).collect(),
            hand: preshape.open.clone(),
            scratch: vec![0.0; n],
            entered: false,
            rng: SmallRng::seed_from_u64(seed ^ 0x5eed_0001),
            glove_noise: Normal::new(0.0, s.glove.noise_deg.to_radians())?,
            tremor: Normal::new(0.0, TREMOR_COUNTS)?,
        })
    }

    /// The operator's glove posture at `t` (sensor angles, rad, without noise): on its way
    /// from one posture to the next, a minimum-jerk move of `GLOVE_MOVE_S` (`RELEASE_MOVE_S`
    /// to let go).
    fn glove_at(&self, t: f64) -> impl Iterator<Item = f64> + '_ {
        let s = min_jerk(((t - self.glove_t0) / self.glove_move_s).clamp(0.0, 1.0));
        self.glove_from
            .iter()
            .zip(&self.glove_to)
            .map(move |(a, b)| a + s * (b - a))
    }

    /// What the operator sees of the robot hand's posture (rad per degree of freedom).
    pub fn see_hand(&mut self, angles: &[f64]) {
        self.hand.copy_from_slice(angles);
    }

    /// Whether the operator is keeping still (a hold).
    pub fn keeping(&self) -> bool {
        matches!(self.plan.get(self.at), Some((_, Action::Keep(_))))
    }

    /// The name of the step the operator is at.
    pub fn step_name(&self) -> &'static str {
        self.plan.get(self.at).map_or("done", |p| p.0)
    }

    /// The operator's open hand's glove reading (rad), without noise.
    pub fn relaxed(&self) -> &[f64] {
        &self.relaxed
    }

    fn due(next: &mut u64, period: f64, t: f64) -> bool {
        let k = ((t + 1e-9) / period).floor();
        if k >= *next as f64 {
            *next = k as u64 + 1;
            true
        } else {
            false
        }
    }

    fn next_step(&mut self, t: f64) {
        self.at += 1;
        self.since = t;
        self.met_at = None;
        self.pressed_at = None;
        self.from = None;
        self.entered = false;
        if self.at >= self.plan.len() {
            self.finished_at = Some(t);
        }
    }

    /// Step at `t` seeing `view`: decide, and read out the devices that report now.
    pub fn advance(&mut self, t: f64, view: &View) -> Readings {
        let mut buttons = [false; BUTTONS];
        let mut steer = None;
        if let Some(&(_, action)) = self.plan.get(self.at) {
            match action {
                Action::Steer(_)
                | Action::Carry(_)
                | Action::SetDown(_)
                | Action::Withdraw(_)
                | Action::Draw(_) => {
                    let palm = view.palm.translation.vector;
                    let e = match action {
                        Action::Carry(goal) => goal - view.object,
                        Action::SetDown(goal) => {
                            goal + Vector3::new(0.0, 0.0, view.support_top) - view.object
                        }
                        Action::Steer(goal) => goal - palm,
                        Action::Withdraw(by) => *self.from.get_or_insert(palm + by) - palm,
                        // Drawn further as the palm goes toward −x.
                        Action::Draw(to) => Vector3::new(view.drawer_opening - to, 0.0, 0.0),
                        _ => unreachable!("only these are steered"),
                    };
                    steer = Some(e);
                    if e.norm() < self.tolerance {
                        let met = *self.met_at.get_or_insert(t);
                        if t - met >= self.pause {
                            self.next_step(t);
                        }
                    } else {
                        self.met_at = None;
                    }
                }
                Action::Glove(posture, wait_s) => {
                    if !self.entered {
                        if posture == Posture::Closed {
                            for ((g, a), sq) in
                                self.scratch.iter_mut().zip(&self.hand).zip(&self.squeeze)
                            {
                                *g = a + sq;
                            }
                            // The map's table covers the hand (checked when the scenario loads).
                            let _ = self.map.sensors_for(&self.scratch, &mut self.closed);
                        }
                        // The hand moves from where it is now to the posture.
                        let now: Vec<f64> = self.glove_at(t).collect();
                        self.glove_from = now;
                        self.glove_to.copy_from_slice(match posture {
                            Posture::Open => &self.relaxed,
                            Posture::Release => &self.release,
                            Posture::Closed => &self.closed,
                        });
                        self.glove_t0 = t;
                        self.glove_move_s = match posture {
                            Posture::Release => RELEASE_MOVE_S,
                            _ => GLOVE_MOVE_S,
                        };
                    }
                    if t - self.since >= wait_s.max(self.pause).max(self.glove_move_s) {
                        self.next_step(t);
                    }
                }
                Action::Focus(k) => {
                    self.focus = k;
                    self.next_step(t);
                }
                Action::Select(k) => match self.pressed_at {
                    // One press at a time, each seen before the next.
                    Some(p) if t - p < PRESS_S.max(self.pause) => buttons[SELECT] = t - p < PRESS_S,
                    _ if view.selected == k => self.next_step(t),
                    _ => {
                        self.pressed_at = Some(t);
                        buttons[SELECT] = true;
                    }
                },
                Action::Keep(wait_s) => {
                    if t - self.since >= wait_s {
                        self.next_step(t);
                    }
                }
                Action::Press(k, wait) => {
                    let pressed = *self.pressed_at.get_or_insert(t);
                    buttons[k] = t - pressed < PRESS_S;
                    let after = t - pressed;
                    let ready = after >= PRESS_S.max(self.pause)
                        && match wait {
                            Wait::Pause => true,
                            Wait::Preshape => view.mode == Mode::Hold,
                            Wait::Grasp => {
                                view.torque_joints >= view.closing || after >= self.grasp_wait
                            }
                            Wait::Open => view.mode == Mode::Teleoperation && after >= 0.8,
                        };
                    if ready {
                        let met = *self.met_at.get_or_insert(t);
                        if t - met >= self.pause {
                            self.next_step(t);
                        }
                    }
                }
            }
        }
        if self.at < self.plan.len() && self.since < t {
            self.entered = true;
        }
        let puck = Self::due(&mut self.next_puck, self.puck_period, t).then(|| {
            // Deflect so that the puck's dead-banded, scaled twist is gain × error, capped at
            // 90 % of full speed: the operator has learnt the puck.
            let v = steer.map_or(Vector3::zeros(), |e| {
                let v = e * self.gain;
                let cap = 0.9 * self.puck.max_linear_m_s;
                if v.norm() > cap {
                    v * (cap / v.norm())
                } else {
                    v
                }
            });
            let p = &self.puck;
            for k in 0..6 {
                let want = if k < 3 {
                    v[k] / (p.max_linear_m_s * p.axis_scale[k])
                } else {
                    0.0
                };
                let deflection = if want.abs() > 1e-9 {
                    (p.deadband + (1.0 - p.deadband) * want.abs().min(1.0)).copysign(want)
                } else {
                    0.0
                };
                let counts = deflection * p.full_scale + self.tremor.sample(&mut self.rng);
                // spacenavd reports whole counts.
                self.axes[k] = counts.round();
            }
            (self.axes, buttons)
        });
        let glove = Self::due(&mut self.next_glove, self.glove_period, t).then(|| {
            let mut reading: Vec<f64> = self.glove_at(t).collect();
            for v in &mut reading {
                *v += self.glove_noise.sample(&mut self.rng);
            }
            reading
        });
        Readings { puck, glove }
    }
}
