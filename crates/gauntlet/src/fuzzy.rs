//! `gauntlet fuzzy`: the fuzzy tools (evaluate an engine on CSV rows, sample its surface,
//! convert between FLL and FIS, compile it to a lookup table).

use anyhow::{Context, Result};
use gauntlet_runtime::files::write_file;

use crate::args::FuzzyCommand;
use crate::emit;

/// Run one `gauntlet fuzzy` subcommand.
pub fn run(command: FuzzyCommand) -> Result<()> {
    match command {
        FuzzyCommand::Eval {
            file,
            resolution,
            exact,
        } => {
            gauntlet_lab::tools::fuzzy_eval(
                &file,
                resolution,
                exact,
                std::io::stdin().lock(),
                std::io::stdout().lock(),
            )?;
        }
        FuzzyCommand::Surface {
            file,
            x,
            y,
            output,
            points,
            at,
            csv,
            svg,
        } => {
            let mut engine = gauntlet_lab::tools::load_engine(&file)?;
            let at = at
                .iter()
                .map(|a| {
                    let (n, v) = a
                        .split_once('=')
                        .with_context(|| format!("--at `{a}`: expected NAME=VALUE"))?;
                    let v: f64 = v
                        .parse()
                        .with_context(|| format!("--at `{a}`: `{v}` is not a number"))?;
                    Ok((n.to_owned(), v))
                })
                .collect::<Result<Vec<_>>>()?;
            let spec = gauntlet_view::surface::SurfaceSpec {
                x,
                y,
                output,
                points,
                at,
            };
            let surface = gauntlet_view::surface::sample(&mut engine, &spec)?;
            let text = surface.to_csv();
            match csv {
                Some(p) => write_file(&p, text)?,
                None => emit(&text)?,
            }
            if let Some(p) = svg {
                write_file(&p, gauntlet_view::surface::to_svg(&engine, &surface)?)?;
            }
        }
        FuzzyCommand::Convert { from, to } => gauntlet_lab::tools::convert(&from, &to)?,
        FuzzyCommand::Compile { file, points, out } => {
            let mut engine = gauntlet_lab::tools::load_engine(&file)?;
            let n: Vec<usize> = points
                .split(',')
                .map(|p| {
                    p.trim()
                        .parse::<usize>()
                        .with_context(|| format!("--points `{points}`: `{p}` is not a count"))
                })
                .collect::<Result<_>>()?;
            let n = if n.len() == 1 {
                vec![n[0]; engine.inputs.len()]
            } else {
                n
            };
            let table = engine.compile(&n)?;
            match out {
                Some(p) => write_file(&p, table.to_csv())?,
                None => emit(&table.to_csv())?,
            }
            for (o, e) in table.outputs.iter().zip(&table.max_error) {
                eprintln!(
                    "{o}: grid {n:?}, largest error {e:.3e} over {} probe points (cell centres and random points)",
                    table.probes
                );
            }
        }
    }
    Ok(())
}
