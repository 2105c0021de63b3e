//! `gauntlet kin`: the kinematics tools (forward and inverse kinematics of a URDF chain, a
//! shipped hand as URDF, the Cartesian fingertip mapping offline).

use anyhow::Result;

use crate::args::KinCommand;

/// Run one `gauntlet kin` subcommand: CSV from stdin to stdout.
pub fn run(command: KinCommand) -> Result<()> {
    match command {
        KinCommand::HandUrdf { hand } => {
            crate::emit(&gauntlet_hands::HandModel::embedded(&hand)?.to_urdf())?;
        }
        KinCommand::Retarget {
            robot,
            human,
            human_scale,
            cutoff_hz,
            dt_s,
            time,
        } => {
            if !(human_scale.is_finite() && human_scale > 0.0) {
                anyhow::bail!("--human-scale {human_scale}: must be a finite number above 0");
            }
            let h = gauntlet_hands::HandModel::embedded(&human)?.scaled(human_scale);
            let r = gauntlet_hands::HandModel::embedded(&robot)?;
            gauntlet_lab::tools::kin_retarget(
                &h,
                &r,
                cutoff_hz,
                dt_s,
                time,
                std::io::stdin().lock(),
                std::io::stdout().lock(),
            )?;
        }
        KinCommand::Fk { chain } => {
            let c = gauntlet_lab::tools::load_chain(&chain.urdf, &chain.base, &chain.tip)?;
            gauntlet_lab::tools::kin_fk(&c, std::io::stdin().lock(), std::io::stdout().lock())?;
        }
        KinCommand::Ik {
            chain,
            iterations,
            tolerance_m,
            tolerance_rad,
            restarts,
            time,
        } => {
            for (name, v) in [
                ("--tolerance-m", tolerance_m),
                ("--tolerance-rad", tolerance_rad),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    anyhow::bail!("{name} {v}: must be a finite number above 0");
                }
            }
            let c = gauntlet_lab::tools::load_chain(&chain.urdf, &chain.base, &chain.tip)?;
            let options = gauntlet_lab::tools::IkOptions {
                ik: gauntlet_kinematics::DlsIk {
                    max_iterations: iterations.max(1),
                    tolerance_m,
                    tolerance_rad,
                    ..Default::default()
                },
                restarts,
                time,
            };
            gauntlet_lab::tools::kin_ik(
                &c,
                &options,
                std::io::stdin().lock(),
                std::io::stdout().lock(),
            )?;
        }
    }
    Ok(())
}
