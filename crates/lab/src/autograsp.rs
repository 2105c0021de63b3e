//! `gauntlet experiment autograsp`: seed 001's three autonomous grasps (its Fig. 10) in contact
//! physics, each under seed 001's parallel torque/position autograsp and under full
//! teleoperation with hand tremor; the table of results and Fig. 11's joint angles and torques
//! through the position → torque switch as CSV.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result};
use gauntlet_hands::{GraspParams, HandModel, Preshapes};
use gauntlet_physics::{HandMode, TrialResult, TrialSpec, run_trial};

use gauntlet_runtime::files::write_file;

/// What `experiment autograsp` asks for.
#[derive(Debug, Clone)]
pub struct AutograspOptions {
    /// Standard deviation of the operator's tremor under teleoperation, rad.
    pub tremor_rad: f64,
    /// Seed of the tremor.
    pub seed: u64,
    /// Where autograsp.csv goes.
    pub out: PathBuf,
    /// Palm placement error to test each grasp against, m (0: not tested): every trial again
    /// with the palm moved by −e, 0 and +e along the table's x and y (nine placements).
    pub placement_error_m: f64,
}

/// Control period of the hand loop, s (seed 001's 1 kHz).
pub const PERIOD_S: f64 = 1e-3;

/// One row of the table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// Which grasp.
    pub grasp: String,
    /// "autograsp" or "teleoperation".
    pub mode: &'static str,
    /// Lifted and still held at the end.
    pub success: bool,
    /// How far the object came up, m (the arm lifts 0.1).
    pub rise_m: f64,
    /// Drops.
    pub drops: u32,
    /// Slips (moves of more than 5 mm in the hand).
    pub slips: u32,
    /// Joints that switched to torque control, and the first and last switch times, s.
    pub switched: usize,
    /// First switch, s after closing began.
    pub first_switch_s: Option<f64>,
    /// Mean joint torque while holding, N·m.
    pub hold_torque_mean: f64,
    /// Its standard deviation, N·m.
    pub hold_torque_std: f64,
    /// Physics step wall time p50 and p99, µs.
    pub step_us: (f64, f64),
    /// Of the nine placements (`--placement-error`), how many held (None: not tested).
    pub held_at_placements: Option<u32>,
}

fn row(r: &TrialResult) -> Row {
    Row {
        grasp: r.name.clone(),
        mode: match r.mode {
            HandMode::Autograsp => "autograsp",
            HandMode::Teleop { .. } => "teleoperation",
        },
        success: r.success,
        rise_m: r.rise_m,
        drops: r.drops,
        slips: r.slips,
        switched: r.switched.len(),
        first_switch_s: r.switched.iter().map(|(_, t)| *t).reduce(f64::min),
        hold_torque_mean: r.hold_torque_mean,
        hold_torque_std: r.hold_torque_std,
        step_us: (r.step_s.0 * 1e6, r.step_s.1 * 1e6),
        held_at_placements: None,
    }
}

/// The palm's nine placements of `--placement-error` `e` m: −e, 0, +e along x and y.
fn placements(e: f64) -> impl Iterator<Item = nalgebra::Vector3<f64>> {
    [-e, 0.0, e]
        .into_iter()
        .flat_map(move |x| [-e, 0.0, e].map(|y| nalgebra::Vector3::new(x, y, 0.0)))
}

/// Run the six trials (three grasps × two modes), write autograsp.csv, return the table.
pub fn autograsp(o: &AutograspOptions, mut progress: impl FnMut(&str)) -> Result<Vec<Row>> {
    if !(o.tremor_rad.is_finite() && (0.0..=0.2).contains(&o.tremor_rad)) {
        anyhow::bail!(
            "--tremor {}: a standard deviation in 0…0.2 rad",
            o.tremor_rad
        );
    }
    let e = o.placement_error_m;
    if !(e.is_finite() && (0.0..=0.02).contains(&e)) {
        anyhow::bail!("--placement-error {} mm: in 0…20 mm", e * 1e3);
    }
    let model = HandModel::embedded("hit-dlr")?;
    let shapes = Preshapes::embedded(&model, "hit-dlr")?;
    let params = GraspParams::embedded();
    let mut rows = Vec::new();
    let mut csv =
        String::from("grasp,mode,t_s,phase,dof,angle_rad,torque_nm,tau_ext_nm,torque_mode\n");
    for spec in TrialSpec::seed001(&model, &shapes)? {
        for mode in [
            HandMode::Autograsp,
            HandMode::Teleop {
                tremor_rad: o.tremor_rad,
                seed: o.seed,
            },
        ] {
            let r = run_trial(&model, &params, &spec, mode, PERIOD_S)?;
            let mut out = row(&r);
            if e > 0.0 {
                let mut held = 0;
                for offset in placements(e) {
                    let mut moved = spec.clone();
                    moved.grasp_pose.translation.vector += offset;
                    held += u32::from(run_trial(&model, &params, &moved, mode, PERIOD_S)?.success);
                }
                out.held_at_placements = Some(held);
            }
            progress(&format!(
                "{} ({}): {}",
                out.grasp,
                out.mode,
                if out.success { "held" } else { "not held" }
            ));
            // Fig. 11's series at 200 Hz.
            for s in r.samples.iter().step_by(5) {
                for d in 0..model.dofs() {
                    let _ = writeln!(
                        csv,
                        "{},{},{:.3},{},{},{:.6},{:.6},{:.6},{}",
                        out.grasp,
                        out.mode,
                        s.t,
                        s.phase,
                        model.dof_names[d],
                        s.angles[d],
                        s.torques[d],
                        s.tau_ext[d],
                        u8::from(s.torque_mode[d])
                    );
                }
            }
            rows.push(out);
        }
    }
    std::fs::create_dir_all(&o.out).with_context(|| format!("creating {}", o.out.display()))?;
    write_file(&o.out.join("autograsp.csv"), csv.as_bytes())?;
    Ok(rows)
}

/// The table as text.
pub fn table(rows: &[Row]) -> String {
    let mut t = String::from(
        "seed 001 autograsp experiments (HIT/DLR hand, contact physics, 1 kHz; the arm lifts 0.100 m)\n\
         grasp              mode           held  rise m  drops slips switched  hold torque N·m mean ± std   step µs p50/p99\n",
    );
    for r in rows {
        let _ = write!(
            t,
            "{:<18} {:<14} {:<5} {:>6.3} {:>6} {:>5} {:>8}  {:>8.4} ± {:<8.4}        {:>6.0}/{:<6.0}",
            r.grasp,
            r.mode,
            if r.success { "yes" } else { "no" },
            r.rise_m,
            r.drops,
            r.slips,
            r.switched,
            r.hold_torque_mean,
            r.hold_torque_std,
            r.step_us.0,
            r.step_us.1
        );
        match r.held_at_placements {
            Some(k) => {
                let _ = writeln!(t, "  held at {k} of 9 placements");
            }
            None => t.push('\n'),
        }
    }
    t.push_str(
        "seed 001 claims the autograsp \"can hold more stable joint torques than fully teleoperation mode\";\n\
         compare the std column of the rows that held. Tremor and every gain are assumptions (README).\n",
    );
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_placements_are_the_nine_points_of_a_grid_and_a_bad_error_is_refused_by_name() {
        let p: Vec<_> = placements(0.003).collect();
        assert_eq!(p.len(), 9);
        assert!(p.contains(&nalgebra::Vector3::zeros()));
        for (i, a) in p.iter().enumerate() {
            assert_eq!(a.z, 0.0);
            assert!(a.x.abs().max(a.y.abs()) <= 0.003 + 1e-12);
            assert!(p[..i].iter().all(|b| (a - b).norm() > 1e-9), "{a:?} twice");
        }
        for bad in [0.025, -0.001, f64::NAN] {
            let o = AutograspOptions {
                tremor_rad: 0.02,
                seed: 1,
                out: PathBuf::from("unused"),
                placement_error_m: bad,
            };
            let e = autograsp(&o, |_| {}).unwrap_err().to_string();
            assert!(e.contains("--placement-error"), "{e}");
        }
    }
}
