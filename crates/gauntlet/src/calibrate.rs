//! `gauntlet calibrate`: an operator's glove calibration, pose by pose, into the file the
//! scenarios read (`[files] calibration`).
//!
//! Eq. (1)–(2) of seed 000 need, per channel, the raw reading at each end of the joint's range.
//! Three held poses give them: the hand flat with the fingers together (flexion at 0, spread at
//! −15°), a fist (flexion at its maximum) and the fingers spread wide (spread at +15°). Each
//! pose is held for a few seconds; the median of what the glove read is kept, and the spread of
//! the readings while holding is shown so that a pose that was not held still can be repeated.

use std::io::{BufRead, Write};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use gauntlet_core::{
    ALL_JOINTS, FingerJoint, GLOVE_CHANNELS, GloveSample, GloveSource, Hand, channel_name,
};
use gauntlet_runtime::{Device, ThreadedGlove};
use gauntlet_signal::{Calibration, ChannelRange, HandCalibration};

/// The poses, what the operator is told, and which end of which channels each one gives.
const POSES: [(&str, &str); 3] = [
    (
        "flat",
        "lay your hand flat, fingers straight and together, thumb alongside",
    ),
    ("fist", "make a fist, thumb over the fingers"),
    (
        "spread",
        "spread your fingers as wide as they go, keeping them straight",
    ),
];

/// What one held pose read: per channel, the median and the range (max − min) of the samples.
#[derive(Debug, Clone)]
pub struct Held {
    /// Median per channel.
    pub median: [f64; GLOVE_CHANNELS],
    /// Max − min per channel while held.
    pub jitter: [f64; GLOVE_CHANNELS],
    /// Samples taken.
    pub samples: usize,
}

fn hold(glove: &mut ThreadedGlove, seconds: f64, out: &mut dyn Write) -> Result<Held> {
    // What arrived before the pose was taken is not the pose.
    while glove.poll(0.0)?.is_some() {}
    let start = Instant::now();
    let mut rows: Vec<[f64; GLOVE_CHANNELS]> = Vec::new();
    let mut shown = 0;
    while start.elapsed().as_secs_f64() < seconds {
        match glove.poll(0.0)? {
            Some(s) => rows.push(s.raw),
            None => std::thread::sleep(Duration::from_millis(2)),
        }
        let ticks = (start.elapsed().as_secs_f64() / seconds * 20.0) as usize;
        if ticks > shown && ticks <= 20 {
            write!(out, "{}", "#".repeat(ticks - shown))?;
            out.flush()?;
            shown = ticks;
        }
    }
    writeln!(
        out,
        "{} {} samples",
        "#".repeat(20usize.saturating_sub(shown)),
        rows.len()
    )?;
    if rows.len() < 3 {
        bail!(
            "only {} samples in {seconds} s: is the glove streaming?",
            rows.len()
        );
    }
    let mut median = [0.0; GLOVE_CHANNELS];
    let mut jitter = [0.0; GLOVE_CHANNELS];
    let mut col = vec![0.0; rows.len()];
    for c in 0..GLOVE_CHANNELS {
        for (v, r) in col.iter_mut().zip(&rows) {
            *v = r[c];
        }
        col.sort_by(f64::total_cmp);
        median[c] = col[col.len() / 2];
        jitter[c] = col[col.len() - 1] - col[0];
    }
    Ok(Held {
        median,
        jitter,
        samples: rows.len(),
    })
}

/// Ranges from the three poses; a channel whose far end is not above its near end is refused,
/// naming the channel, the two readings and the poses.
pub fn ranges(hand: Hand, flat: &Held, fist: &Held, spread: &Held) -> Result<HandCalibration> {
    let mut r = [ChannelRange {
        raw_min: 0.0,
        raw_max: 1.0,
    }; GLOVE_CHANNELS];
    let mut bad = Vec::new();
    for c in 0..GLOVE_CHANNELS {
        let (far, far_pose) = if ALL_JOINTS[c % 4] == FingerJoint::Spread {
            (spread.median[c], "spread")
        } else {
            (fist.median[c], "fist")
        };
        let near = flat.median[c];
        if !(far > near) {
            bad.push(format!(
                "{}: {far_pose} read {far}, not above flat {near}",
                channel_name(c)
            ));
        }
        r[c] = ChannelRange {
            raw_min: near,
            raw_max: far,
        };
    }
    if !bad.is_empty() {
        bail!(
            "[{hand}] the sensors did not move as the poses need (is the glove on, and worn on \
             the {hand} hand?):\n  {}",
            bad.join("\n  ")
        );
    }
    Ok(HandCalibration::new(hand, r)?)
}

/// Walk the operator through the poses for each glove, then return the calibration (hands not
/// calibrated keep `base`'s ranges).
pub fn calibrate(
    gloves: Vec<(Hand, Box<dyn Device<Sample = GloveSample>>)>,
    operator: &str,
    base: Calibration,
    hold_s: f64,
    input: &mut dyn BufRead,
    out: &mut dyn Write,
) -> Result<Calibration> {
    let mut cal = base;
    cal.operator = operator.to_owned();
    for (hand, device) in gloves {
        let name = device.name();
        let mut glove = ThreadedGlove::spawn(hand, device, Instant::now())
            .with_context(|| format!("starting {name}"))?;
        writeln!(out, "calibrating the {hand} glove ({name})")?;
        let mut held = Vec::new();
        for (i, (pose, what)) in POSES.iter().enumerate() {
            writeln!(
                out,
                "step {}/{} [{hand}] {pose}: {what}; press Enter, then hold still for {hold_s} s",
                i + 1,
                POSES.len()
            )?;
            out.flush()?;
            let mut line = String::new();
            if input.read_line(&mut line)? == 0 {
                bail!("input ended before the {pose} pose of the {hand} glove was held");
            }
            let h =
                hold(&mut glove, hold_s, out).with_context(|| format!("{name}, pose {pose}"))?;
            let (worst, c) = h
                .jitter
                .iter()
                .enumerate()
                .map(|(c, j)| (*j, c))
                .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
            writeln!(
                out,
                "  held: {} samples, largest movement {worst} counts ({})",
                h.samples,
                channel_name(c)
            )?;
            held.push(h);
        }
        let hc = ranges(hand, &held[0], &held[1], &held[2])?;
        match hand {
            Hand::Left => cal.left = hc,
            Hand::Right => cal.right = hc,
        }
        writeln!(out, "{hand} glove calibrated")?;
    }
    Ok(cal)
}
