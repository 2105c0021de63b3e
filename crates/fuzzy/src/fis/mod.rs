//! MATLAB `.fis` files: import ([`read`]), and export where the engine maps onto what the
//! format can say ([`write`]). Anything that does not map is named in the error.

mod read;
mod write;

use crate::{SNorm, TNorm};

/// FIS names of the norms and defuzzifiers that map both ways.
const FIS_TNORMS: [(&str, TNorm); 2] = [("min", TNorm::Minimum), ("prod", TNorm::AlgebraicProduct)];
const FIS_SNORMS: [(&str, SNorm); 3] = [
    ("max", SNorm::Maximum),
    ("probor", SNorm::AlgebraicSum),
    ("sum", SNorm::UnboundedSum),
];

#[cfg(test)]
mod tests {
    use crate::Engine;

    /// MATLAB's tipper example, as documented by MathWorks.
    const TIPPER: &str = "\
[System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 2, 3 (1) : 2
";

    const TIPPER_FLL: &str = "\
Engine: tipper
InputVariable: service
  range: 0 10
  term: poor Gaussian 0 1.5
  term: good Gaussian 5 1.5
  term: excellent Gaussian 10 1.5
InputVariable: food
  range: 0 10
  term: rancid Trapezoid 0 0 1 3
  term: delicious Trapezoid 7 9 10 10
OutputVariable: tip
  range: 0 30
  aggregation: Maximum
  defuzzifier: Centroid 1000
  term: cheap Triangle 0 5 10
  term: average Triangle 10 15 20
  term: generous Triangle 20 25 30
RuleBlock: rules
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if service is poor or food is rancid then tip is cheap
  rule: if service is good then tip is average
  rule: if service is excellent or food is delicious then tip is generous
";

    #[test]
    fn tipper_imports_as_the_equivalent_fll() {
        let mut fis = Engine::from_fis(TIPPER, "tipper.fis").expect("imports");
        let mut fll = Engine::from_fll(TIPPER_FLL, "tipper.fll").expect("loads");
        let (mut a, mut b) = ([0.0], [0.0]);
        for x in [[1.0, 2.0], [5.0, 5.0], [9.0, 9.5], [2.5, 8.0]] {
            fis.process(&x, &mut a).expect("arity");
            fll.process(&x, &mut b).expect("arity");
            assert_eq!(a, b, "{x:?}");
        }
        // A mediocre meal with poor service earns a cheap tip.
        fis.process(&[1.0, 2.0], &mut a).expect("arity");
        assert!(a[0] > 4.0 && a[0] < 7.0, "{}", a[0]);
    }

    #[test]
    fn fis_round_trip() {
        let engine = Engine::from_fis(TIPPER, "tipper.fis").expect("imports");
        let text = engine.to_fis().expect("exports");
        let back = Engine::from_fis(&text, "written.fis").expect("reads back");
        assert_eq!(back, engine, "{text}");
    }

    #[test]
    fn unsupported_parts_are_named() {
        let e = Engine::from_fis(&TIPPER.replace("gaussmf", "mygaussmf"), "t.fis").unwrap_err();
        assert!(
            e.to_string().contains("t.fis:18:5") && e.to_string().contains("mygaussmf"),
            "{e}"
        );
        let e =
            Engine::from_fis(&TIPPER.replace("Type='mamdani'", "Type='tsk'"), "t.fis").unwrap_err();
        assert!(e.to_string().contains("tsk"), "{e}");
        let e = Engine::from_fis(&TIPPER.replace("1 1, 1 (1) : 2", "1 9, 1 (1) : 2"), "t.fis")
            .unwrap_err();
        assert!(e.to_string().contains("MF9"), "{e}");
        // Export names what FIS cannot say.
        let seed = Engine::from_fll(
            include_str!("../../../../assets/fuzzy/seed000_joint_velocity.fll"),
            "s",
        )
        .expect("loads");
        let e = seed.to_fis().unwrap_err();
        assert!(
            e.to_string().contains("cannot be written as FIS")
                && e.to_string().contains("infinite"),
            "{e}"
        );
        let mixed =
            Engine::from_fll(include_str!("../../tests/fixtures/mixed.fll"), "m").expect("loads");
        let e = mixed.to_fis().unwrap_err();
        assert!(e.to_string().contains("cannot be written as FIS"), "{e}");
    }
}
