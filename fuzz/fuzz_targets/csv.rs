//! The CSV tools on arbitrary stdin: `fuzzy eval` (seed 000's engine), `kin fk`, `kin ik` (the
//! embedded UR3e) and `signal lowpass` — the first byte chooses — each write CSV or return an
//! error naming the line and column, never panic, and never hold more than a bounded line.
#![no_main]

use std::sync::OnceLock;

use gauntlet::tools::{self, IkOptions};
use gauntlet_fuzzy::Engine;
use gauntlet_kinematics::{Chain, DlsIk};
use libfuzzer_sys::fuzz_target;

fn engine() -> &'static Engine {
    static E: OnceLock<Engine> = OnceLock::new();
    E.get_or_init(|| Engine::from_fll(gauntlet::config::DEFAULT_FLL, "seed 000").expect("embedded"))
}

fn chain() -> &'static Chain {
    static C: OnceLock<Chain> = OnceLock::new();
    C.get_or_init(|| Chain::from_urdf(gauntlet::config::DEFAULT_URDF, "base_link", "tcp").expect("embedded"))
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, stdin)) = data.split_first() else {
        return;
    };
    let out = std::io::sink();
    let _ = match which % 5 {
        0 => tools::fuzzy_eval_engine(engine().clone(), "seed000.fll", None, false, stdin, out)
            .map(drop),
        1 => tools::fuzzy_eval_engine(engine().clone(), "seed000.fll", Some(50), true, stdin, out)
            .map(drop),
        2 => tools::kin_fk(chain(), stdin, out),
        3 => {
            let o = IkOptions {
                ik: DlsIk {
                    max_iterations: 20,
                    ..Default::default()
                },
                restarts: 1,
                time: false,
            };
            tools::kin_ik(chain(), &o, stdin, out)
        }
        _ => tools::lowpass(2, 5.0, 90.0, which & 0x80 != 0, stdin, out).map(drop),
    };
});
