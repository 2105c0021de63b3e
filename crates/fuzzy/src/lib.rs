#![doc = include_str!("../README.md")]

mod activation;
mod antecedent;
mod compile;
mod defuzzify;
mod engine;
mod envelope;
mod error;
mod fis;
mod fll;
mod function;
mod norm;
mod term;
mod validate;

pub use compile::{Compiled, MAX_TABLE_POINTS};
pub use defuzzify::{DEFAULT_RESOLUTION, Defuzzifier, MAX_RESOLUTION, WeightedType};
pub use engine::{
    Activation, Comparator, Conclusion, Engine, Expr, InputVariable, OutputVariable, Rule,
    RuleBlock,
};
pub use error::FuzzyError;
pub use fll::{format_number, parse_number};
pub use function::{Formula, Vars};
pub use norm::{Hedge, SNorm, TNorm};
pub use term::{Shape, Term};
