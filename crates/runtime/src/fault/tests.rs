//! The fault plans, one fault at a time.
use super::*;

fn faults(specs: &[&str]) -> Faults {
    Faults(specs.iter().map(|s| Fault::parse(s).expect(s)).collect())
}

/// Poll a 100 Hz stream of gloves samples through `plan` at 500 Hz for `seconds`.
fn stream(
    plan: &mut FaultPlan<GloveSample>,
    seconds: f64,
) -> Vec<Result<Option<GloveSample>, DriverError>> {
    (0..(seconds * 500.0) as u64)
        .map(|k| {
            let now = k as f64 * 0.002;
            let due = k % 5 == 0;
            let s = due.then(|| GloveSample::new(Hand::Left, now, [k as f64; 20]));
            plan.apply(now, Ok(s))
        })
        .collect()
}

fn samples(v: &[Result<Option<GloveSample>, DriverError>]) -> Vec<GloveSample> {
    v.iter().filter_map(|r| r.clone().ok().flatten()).collect()
}

#[test]
fn specs_parse_print_back_and_refuse_nonsense_by_name() {
    for s in [
        "left-glove:nan@10-10.5",
        "a-tracker:delay=0.2@3",
        "arm:protective-stop@30",
        "recording:disk-full=2000000@0",
    ] {
        assert_eq!(Fault::parse(s).expect(s).to_string(), s);
    }
    for (s, why) in [
        ("left-glove", "no `:`"),
        ("left-glove:melt@1", "unknown fault `melt`"),
        ("left-glove:stutter@1", "needs a value"),
        ("left-glove:stutter=0@1", "whole number"),
        ("left-glove:nan@5-2", "end after it starts"),
        ("left-glove:nan@x", "`x` is not a time"),
        ("left-glove:delay=99@1", "from 0 to 10 s"),
    ] {
        let e = Fault::parse(s).expect_err(s);
        assert!(e.contains(why) && e.contains(s), "{s}: {e}");
    }
    let e = faults(&["knee:nan@1"])
        .check(&["left-glove"], &["arm"])
        .expect_err("no knee");
    assert!(
        e.contains("no device `knee`") && e.contains("left-glove, arm"),
        "{e}"
    );
    // A fault its device cannot have would do nothing: refused.
    for s in [
        "arm:nan@1",
        "left-glove:disconnect@1",
        "recording:nan@1",
        "arm:disk-full=5",
    ] {
        let e = faults(&[s]).check(&["left-glove"], &["arm"]).expect_err(s);
        assert!(e.contains("cannot have this fault"), "{s}: {e}");
    }
    let ok = [
        "left-glove:nan@1",
        "arm:disconnect@1",
        "recording:disk-full=5",
    ];
    assert_eq!(faults(&ok).check(&["left-glove"], &["arm"]), Ok(()));
}

#[test]
fn no_fault_passes_every_sample_unchanged() {
    let mut plan = FaultPlan::none("left-glove");
    let got = samples(&stream(&mut plan, 1.0));
    assert_eq!(got.len(), 100);
    assert!(
        got.iter()
            .enumerate()
            .all(|(i, s)| s.raw[0] == (i * 5) as f64)
    );
}

#[test]
fn each_fault_does_what_it_says_in_its_window_only() {
    let window = |kind: &str| faults(&[&format!("left-glove:{kind}@0.2-0.4")]).plan("left-glove");
    let inside = |s: &GloveSample| s.t >= 0.2 && s.t < 0.4;
    // Silence and drop and stutter: fewer samples inside, all outside.
    let got = samples(&stream(&mut window("silence"), 1.0));
    assert_eq!(
        (got.len(), got.iter().filter(|s| inside(s)).count()),
        (80, 0)
    );
    let got = samples(&stream(&mut window("stutter=4"), 1.0));
    assert_eq!(got.iter().filter(|s| inside(s)).count(), 5);
    let got = samples(&stream(&mut window("drop=2"), 1.0));
    assert_eq!(got.iter().filter(|s| inside(s)).count(), 10);
    // NaN: every value of the samples inside.
    let got = samples(&stream(&mut window("nan"), 1.0));
    assert_eq!(got.len(), 100);
    assert!(got.iter().all(|s| inside(s) != s.is_finite()));
    // A time jump: stamps inside are shifted.
    let got = samples(&stream(&mut window("jump=-5"), 1.0));
    assert_eq!(got.iter().filter(|s| s.t < 0.0).count(), 20);
    // Duplicates and floods: copies, one per poll, in order.
    let got = samples(&stream(&mut window("duplicate"), 1.0));
    assert_eq!(got.len(), 120);
    let got = samples(&stream(&mut window("flood=5"), 1.0));
    assert_eq!(got.len(), 180);
    assert!(got.windows(2).all(|w| w[1].t >= w[0].t));
    // Reordering swaps neighbours: some stamp goes backwards.
    let got = samples(&stream(&mut window("reorder"), 1.0));
    assert_eq!(got.len(), 100);
    assert!(got.windows(2).any(|w| w[1].t < w[0].t));
    // A delay holds samples back: none of those sent inside arrives before it is due.
    let mut plan = window("delay=0.1");
    let mut late = 0;
    for k in 0..500u64 {
        let now = k as f64 * 0.002;
        let s = (k % 5 == 0).then(|| GloveSample::new(Hand::Left, now, [0.0; 20]));
        if let Ok(Some(s)) = plan.apply(now, Ok(s))
            && inside(&s)
        {
            assert!(now - s.t >= 0.1 - 1e-9, "{} at {now}", s.t);
            late += 1;
        }
    }
    assert_eq!(late, 20);
    // Vanish: an error naming the device on every poll inside.
    let got = stream(&mut window("vanish"), 1.0);
    let errors: Vec<_> = got.iter().filter_map(|r| r.as_ref().err()).collect();
    assert_eq!(errors.len(), 100);
    assert!(
        errors[0].to_string().contains("left-glove"),
        "{}",
        errors[0]
    );
}
