//! Fault injection: a wrapper around any device, driver or link that makes it fail on a
//! schedule — the simulated ones now, the real ones the same way — so that every fault a lab
//! meets can be run, recorded and checked: a glove that stops, stutters, floods, sends NaN or
//! jumps in time; a tracker that loses lock; a link that drops, delays, duplicates or reorders;
//! an arm that disconnects or goes into a protective stop; a disk that fills up.
//!
//! Faults are written `DEVICE:KIND[=VALUE]@FROM[-UNTIL]` (times in s of the scenario clock;
//! without `UNTIL`, to the end), e.g. `left-glove:nan@10-10.5`, `a-tracker:delay=0.2@3-5`,
//! `arm:protective-stop@30`, `recording:disk-full=2000000`.

use std::collections::VecDeque;

use gauntlet_core::{
    ArmDriver, DriverError, GloveSample, GloveSource, Hand, JointState, JointVelocityCommand,
    TrackerSample,
};

/// What goes wrong.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultKind {
    /// The device is gone (unplugged, powered off): every poll is an error.
    Vanish,
    /// The device is silent (a tracker out of range, a stalled link): no samples, no error.
    Silence,
    /// Only every `n`-th sample gets through.
    Stutter(u32),
    /// Every sample arrives `n` times.
    Flood(u32),
    /// Every value of every sample is NaN (a sensor glitch, a corrupted packet).
    Nan,
    /// Time stamps are shifted by this many seconds (a clock that jumped).
    TimeJump(f64),
    /// Every `n`-th sample is lost (a lossy link).
    Drop(u32),
    /// Samples arrive this many seconds late (a congested link).
    Delay(f64),
    /// Every sample arrives twice (a link that retransmits).
    Duplicate,
    /// Consecutive samples arrive swapped (a link that reorders).
    Reorder,
    /// The arm's connection is lost: every command is an error.
    Disconnect,
    /// The arm stops itself (a protective stop) and refuses commands until the run ends.
    ProtectiveStop,
    /// The recording's disk is full after this many bytes.
    DiskFull(u64),
}

/// One fault: a device, what goes wrong and when.
#[derive(Debug, Clone, PartialEq)]
pub struct Fault {
    /// The device it happens to (the scenario's names: `left-glove`, `a-tracker`, `arm`, …).
    pub device: String,
    /// What goes wrong.
    pub kind: FaultKind,
    /// From, s.
    pub from_s: f64,
    /// Until, s (exclusive; infinite: to the end).
    pub until_s: f64,
}

impl Fault {
    /// Parse `DEVICE:KIND[=VALUE]@FROM[-UNTIL]`; the error names what is wrong.
    pub fn parse(spec: &str) -> Result<Self, String> {
        let bad = |why: &str| {
            format!(
                "--fault `{spec}`: {why} (expected DEVICE:KIND[=VALUE]@FROM[-UNTIL], e.g. left-glove:nan@10-10.5)"
            )
        };
        let (device, rest) = spec.split_once(':').ok_or_else(|| bad("no `:`"))?;
        let (what, when) = match rest.split_once('@') {
            Some((w, t)) => (w, Some(t)),
            None => (rest, None),
        };
        let (kind, value) = match what.split_once('=') {
            Some((k, v)) => (k, Some(v)),
            None => (what, None),
        };
        let number = |v: Option<&str>| -> Result<f64, String> {
            let v = v.ok_or_else(|| bad(&format!("`{kind}` needs a value (`{kind}=N`)")))?;
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| bad(&format!("`{v}` is not a number")))
        };
        let count = |v: Option<&str>| -> Result<u32, String> {
            let n = number(v)?;
            if (1.0..=1e6).contains(&n) && n.fract() == 0.0 {
                Ok(n as u32)
            } else {
                Err(bad(&format!(
                    "`{n}` must be a whole number from 1 to 1000000"
                )))
            }
        };
        let kind = match kind {
            "vanish" => FaultKind::Vanish,
            "silence" | "lose-lock" => FaultKind::Silence,
            "stutter" => FaultKind::Stutter(count(value)?),
            "flood" => FaultKind::Flood(count(value)?),
            "nan" => FaultKind::Nan,
            "jump" => FaultKind::TimeJump(number(value)?),
            "drop" => FaultKind::Drop(count(value)?),
            "delay" => {
                let d = number(value)?;
                if !(0.0..=10.0).contains(&d) {
                    return Err(bad("a delay must be from 0 to 10 s"));
                }
                FaultKind::Delay(d)
            }
            "duplicate" => FaultKind::Duplicate,
            "reorder" => FaultKind::Reorder,
            "disconnect" => FaultKind::Disconnect,
            "protective-stop" => FaultKind::ProtectiveStop,
            "disk-full" => FaultKind::DiskFull(number(value)?.max(0.0) as u64),
            other => {
                return Err(bad(&format!(
                    "unknown fault `{other}` (vanish, silence, lose-lock, stutter=N, flood=N, nan, jump=S, drop=N, delay=S, duplicate, reorder, disconnect, protective-stop, disk-full=BYTES)"
                )));
            }
        };
        let time = |t: &str| {
            t.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(|| bad(&format!("`{t}` is not a time in s")))
        };
        let (from_s, until_s) = match when {
            None => (0.0, f64::INFINITY),
            Some(w) => match w.split_once('-') {
                Some((a, b)) => (time(a)?, time(b)?),
                None => (time(w)?, f64::INFINITY),
            },
        };
        if !(until_s > from_s) {
            return Err(bad("the fault must end after it starts"));
        }
        if device.is_empty() {
            return Err(bad("no device"));
        }
        Ok(Self {
            device: device.to_owned(),
            kind,
            from_s,
            until_s,
        })
    }

    fn active(&self, t: f64) -> bool {
        t >= self.from_s && t < self.until_s
    }
}

impl std::fmt::Display for Fault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self.kind {
            FaultKind::Vanish => "vanish".to_owned(),
            FaultKind::Silence => "silence".to_owned(),
            FaultKind::Stutter(n) => format!("stutter={n}"),
            FaultKind::Flood(n) => format!("flood={n}"),
            FaultKind::Nan => "nan".to_owned(),
            FaultKind::TimeJump(s) => format!("jump={s}"),
            FaultKind::Drop(n) => format!("drop={n}"),
            FaultKind::Delay(s) => format!("delay={s}"),
            FaultKind::Duplicate => "duplicate".to_owned(),
            FaultKind::Reorder => "reorder".to_owned(),
            FaultKind::Disconnect => "disconnect".to_owned(),
            FaultKind::ProtectiveStop => "protective-stop".to_owned(),
            FaultKind::DiskFull(b) => format!("disk-full={b}"),
        };
        write!(f, "{}:{kind}@{}", self.device, self.from_s)?;
        if self.until_s.is_finite() {
            write!(f, "-{}", self.until_s)?;
        }
        Ok(())
    }
}

/// Every fault of a run, checked against the devices the scenario has.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Faults(pub Vec<Fault>);

impl Faults {
    /// Refuse a fault on a device the scenario does not have, naming those it has, and a fault
    /// its device cannot have (`nan` on an arm, `disconnect` on a glove): `streams` are the
    /// devices that deliver samples (gloves, trackers, the links they come over), `arms` the
    /// drivers; `recording` is always there.
    pub fn check(&self, streams: &[&str], arms: &[&str]) -> Result<(), String> {
        for f in &self.0 {
            let d = f.device.as_str();
            let fits = match f.kind {
                FaultKind::Disconnect | FaultKind::ProtectiveStop => arms.contains(&d),
                FaultKind::DiskFull(_) => d == "recording",
                _ => streams.contains(&d),
            };
            if fits {
                continue;
            }
            let known = streams.contains(&d) || arms.contains(&d) || d == "recording";
            return Err(if known {
                format!(
                    "--fault `{f}`: `{d}` cannot have this fault (disconnect and protective-stop are for arms: {}; disk-full for recording; the others for devices that deliver samples: {})",
                    arms.join(", "),
                    streams.join(", ")
                )
            } else {
                format!(
                    "--fault `{f}`: this scenario has no device `{d}` (it has {}, {}, recording)",
                    streams.join(", "),
                    arms.join(", ")
                )
            });
        }
        Ok(())
    }

    /// The faults of `device`, for a stream of samples `S` (an arm's plan holds `()`).
    pub fn plan<S>(&self, device: &str) -> FaultPlan<S> {
        FaultPlan {
            device: device.to_owned(),
            faults: self
                .0
                .iter()
                .filter(|f| f.device == device)
                .cloned()
                .collect(),
            queue: VecDeque::with_capacity(QUEUE),
            seen: 0,
            held: None,
            overflowed: 0,
        }
    }

    /// The byte budget of the recording's disk, if one fills up.
    pub fn disk_budget(&self) -> Option<u64> {
        self.0
            .iter()
            .find_map(|f| match (f.device.as_str(), f.kind) {
                ("recording", FaultKind::DiskFull(b)) => Some(b),
                _ => None,
            })
    }
}

/// Samples a plan holds back at most (delays, floods); more are dropped, oldest first.
const QUEUE: usize = 256;

/// What a fault plan can do to a sample.
pub trait Sample: Clone {
    /// Shift its time stamp.
    fn shift(&mut self, by: f64);
    /// Make every value NaN.
    fn poison(&mut self);
}

impl Sample for GloveSample {
    fn shift(&mut self, by: f64) {
        self.t += by;
    }
    fn poison(&mut self) {
        self.raw = [f64::NAN; gauntlet_core::GLOVE_CHANNELS];
    }
}

impl Sample for TrackerSample {
    fn shift(&mut self, by: f64) {
        self.t += by;
    }
    fn poison(&mut self) {
        self.pose.translation.vector.fill(f64::NAN);
    }
}

/// The faults of one device, applied to the samples `S` it delivers or (`S = ()`) to the
/// commands it takes (an arm). With no faults it passes everything through unchanged and
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct FaultPlan<S> {
    device: String,
    faults: Vec<Fault>,
    /// Samples on their way: (when they are delivered, the sample).
    queue: VecDeque<(f64, S)>,
    seen: u64,
    /// A sample held back to be delivered after the next one (reordering).
    held: Option<S>,
    overflowed: u64,
}

impl<S> FaultPlan<S> {
    /// A plan with no faults.
    pub fn none(device: &str) -> Self {
        Faults::default().plan(device)
    }

    /// Samples dropped because too many were held back at once.
    pub fn overflowed(&self) -> u64 {
        self.overflowed
    }

    fn active(&self, t: f64) -> impl Iterator<Item = FaultKind> + '_ {
        self.faults
            .iter()
            .filter(move |f| f.active(t))
            .map(|f| f.kind)
    }

    /// Whether commands to the arm fail at `t`, and how.
    pub fn arm_fault(&self, t: f64) -> Option<FaultKind> {
        self.faults
            .iter()
            .find(|f| {
                t >= f.from_s && matches!(f.kind, FaultKind::Disconnect | FaultKind::ProtectiveStop)
            })
            .map(|f| f.kind)
    }
}

impl<S: Sample> FaultPlan<S> {
    /// What the device delivers at `now`, given what it would deliver without faults.
    pub fn apply(
        &mut self,
        now: f64,
        polled: Result<Option<S>, DriverError>,
    ) -> Result<Option<S>, DriverError> {
        if self.faults.is_empty() {
            return polled;
        }
        if self.active(now).any(|k| k == FaultKind::Vanish) {
            return Err(DriverError::Disconnected {
                device: self.device.clone(),
                reason: format!("injected fault at t = {now:.3} s"),
            });
        }
        if let Some(mut s) = polled? {
            self.seen += 1;
            let (mut copies, mut delay, mut keep, mut reorder) = (1, 0.0, true, false);
            for kind in self.active(now) {
                match kind {
                    FaultKind::Silence => keep = false,
                    FaultKind::Stutter(n) => keep &= self.seen.is_multiple_of(u64::from(n)),
                    FaultKind::Drop(n) => keep &= !self.seen.is_multiple_of(u64::from(n)),
                    FaultKind::Flood(n) => copies = n,
                    FaultKind::Duplicate => copies = 2,
                    FaultKind::Nan => s.poison(),
                    FaultKind::TimeJump(by) => s.shift(by),
                    FaultKind::Delay(d) => delay = d,
                    FaultKind::Reorder => reorder = true,
                    _ => {}
                }
            }
            if keep {
                // Reordering: hold this one back and send it after the next.
                let order = match (reorder, self.held.take()) {
                    (true, None) => {
                        self.held = Some(s);
                        [None, None]
                    }
                    (true, Some(h)) => [Some(s), Some(h)],
                    (false, h) => [h, Some(s)],
                };
                for s in order.into_iter().flatten() {
                    for _ in 0..copies {
                        if self.queue.len() == QUEUE {
                            self.queue.pop_front();
                            self.overflowed += 1;
                        }
                        self.queue.push_back((now + delay, s.clone()));
                    }
                }
            }
        }
        // One sample per poll, the oldest that is due.
        match self.queue.front() {
            Some((due, _)) if *due <= now => Ok(self.queue.pop_front().map(|(_, s)| s)),
            _ => Ok(None),
        }
    }
}

/// A glove behind a fault plan.
pub struct FaultyGlove<G> {
    inner: G,
    plan: FaultPlan<GloveSample>,
}

impl<G> FaultyGlove<G> {
    /// `inner`, failing as `plan` says.
    pub fn new(inner: G, plan: FaultPlan<GloveSample>) -> Self {
        Self { inner, plan }
    }

    /// The glove itself (a simulated one senses the hand through it).
    pub fn inner_mut(&mut self) -> &mut G {
        &mut self.inner
    }
}

impl<G: GloveSource> GloveSource for FaultyGlove<G> {
    fn hand(&self) -> Hand {
        self.inner.hand()
    }

    fn poll(&mut self, now: f64) -> Result<Option<GloveSample>, DriverError> {
        let polled = self.inner.poll(now);
        self.plan.apply(now, polled)
    }
}

/// An arm driver behind a fault plan: from a `disconnect`, every command is an error; from a
/// `protective-stop`, the arm brakes itself to rest (it is commanded zero velocity, which its
/// own joint loops follow) and every command is refused.
pub struct FaultyArm<D> {
    inner: D,
    plan: FaultPlan<()>,
}

impl<D> FaultyArm<D> {
    /// `inner`, failing as `plan` says.
    pub fn new(inner: D, plan: FaultPlan<()>) -> Self {
        Self { inner, plan }
    }
}

impl<D> std::ops::Deref for FaultyArm<D> {
    type Target = D;
    fn deref(&self) -> &D {
        &self.inner
    }
}

impl<D> std::ops::DerefMut for FaultyArm<D> {
    fn deref_mut(&mut self) -> &mut D {
        &mut self.inner
    }
}

impl<D: ArmDriver<N>, const N: usize> ArmDriver<N> for FaultyArm<D> {
    fn state(&self) -> JointState<N> {
        self.inner.state()
    }

    fn advance(&mut self, dt: f64) {
        self.inner.advance(dt);
    }

    fn command(&mut self, command: &JointVelocityCommand<N>) -> Result<(), DriverError> {
        match self.plan.arm_fault(command.t) {
            None => self.inner.command(command),
            Some(FaultKind::ProtectiveStop) => {
                let stop = JointVelocityCommand {
                    velocity: nalgebra::SVector::zeros(),
                    ..*command
                };
                self.inner.command(&stop)?;
                Err(DriverError::Refused {
                    device: self.plan.device.clone(),
                    reason: "protective stop (injected fault): the arm stopped itself".into(),
                })
            }
            Some(_) => Err(DriverError::Disconnected {
                device: self.plan.device.clone(),
                reason: "connection lost (injected fault)".into(),
            }),
        }
    }
}

#[cfg(test)]
mod tests;
