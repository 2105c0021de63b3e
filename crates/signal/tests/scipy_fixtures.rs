//! The Butterworth design and streaming filter against scipy (fixtures from
//! `tools/gen_signal_fixtures.py`).

use gauntlet_signal::{Butterworth, LowPass};

#[derive(serde::Deserialize)]
struct Case {
    order: usize,
    cutoff_hz: f64,
    rate_hz: f64,
    sos: Vec<[f64; 6]>,
    input: Vec<f64>,
    output: Vec<f64>,
}

#[derive(serde::Deserialize)]
struct Fixtures {
    cases: Vec<Case>,
}

fn fixtures() -> Fixtures {
    serde_json::from_str(include_str!("fixtures/butterworth.json")).expect("fixture parses")
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300) || (a - b).abs() < 1e-15
}

#[test]
fn sections_match_scipy_butter_sos() {
    let f = fixtures();
    assert!(f.cases.len() >= 10);
    for c in &f.cases {
        let d = Butterworth::lowpass(c.order, c.cutoff_hz, c.rate_hz).expect("valid design");
        assert_eq!(d.sections().len(), c.sos.len(), "order {}", c.order);
        for (k, (s, r)) in d.sections().iter().zip(&c.sos).enumerate() {
            let mine = [s.b[0], s.b[1], s.b[2], 1.0, s.a[0], s.a[1]];
            for (m, r) in mine.iter().zip(r) {
                assert!(
                    close(*m, *r, 1e-12),
                    "order {} {} Hz @ {} Hz section {k}: {mine:?} vs scipy {r:?}",
                    c.order,
                    c.cutoff_hz,
                    c.rate_hz
                );
            }
        }
    }
}

#[test]
fn streaming_output_matches_scipy_sosfilt() {
    for c in &fixtures().cases {
        let d = Butterworth::lowpass(c.order, c.cutoff_hz, c.rate_hz).expect("valid design");
        let mut f = LowPass::new(&d, 1);
        let peak = c.output.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut y = [0.0];
        for (k, (x, want)) in c.input.iter().zip(&c.output).enumerate() {
            f.step(&[*x], &mut y);
            assert!(
                (y[0] - want).abs() <= 1e-12 * peak,
                "order {} sample {k}: {} vs scipy {want}",
                c.order,
                y[0]
            );
        }
    }
}
