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
mod number;
mod rules;
mod term;
mod validate;

pub use activation::{Activation, Comparator};
pub use compile::{Compiled, MAX_TABLE_POINTS};
pub use defuzzify::{DEFAULT_RESOLUTION, Defuzzifier, MAX_RESOLUTION, WeightedType};
pub use engine::Engine;
pub use error::FuzzyError;
pub use function::{Formula, Vars};
pub use norm::{Hedge, SNorm, TNorm};
pub use number::{format_number, parse_number};
pub use rules::{Conclusion, Expr, InputVariable, OutputVariable, Rule, RuleBlock};
pub use term::{Shape, Term};
