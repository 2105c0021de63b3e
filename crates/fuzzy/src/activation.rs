//! Which rules of a block fire: fuzzylite's activation methods.

/// Comparison used by [`Activation::Threshold`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparator {
    /// `<`
    Less,
    /// `<=`
    LessOrEqual,
    /// `==`
    Equal,
    /// `!=`
    NotEqual,
    /// `>=`
    GreaterOrEqual,
    /// `>`
    Greater,
}

impl Comparator {
    /// The FLL symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            Comparator::Less => "<",
            Comparator::LessOrEqual => "<=",
            Comparator::Equal => "==",
            Comparator::NotEqual => "!=",
            Comparator::GreaterOrEqual => ">=",
            Comparator::Greater => ">",
        }
    }

    /// The comparator with this symbol.
    pub fn from_symbol(s: &str) -> Option<Self> {
        use Comparator::*;
        [Less, LessOrEqual, Equal, NotEqual, GreaterOrEqual, Greater]
            .into_iter()
            .find(|c| c.symbol() == s)
    }

    pub(crate) fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparator::Less => a < b,
            Comparator::LessOrEqual => a <= b,
            Comparator::Equal => a == b,
            Comparator::NotEqual => a != b,
            Comparator::GreaterOrEqual => a >= b,
            Comparator::Greater => a > b,
        }
    }
}

/// Which rules of a block fire (fuzzylite's activation methods).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Activation {
    /// Every rule.
    General,
    /// The first `rules` rules with a degree above 0 and at least `threshold`.
    First {
        /// How many.
        rules: usize,
        /// Least degree.
        threshold: f64,
    },
    /// The last `rules` such rules.
    Last {
        /// How many.
        rules: usize,
        /// Least degree.
        threshold: f64,
    },
    /// The `rules` rules of highest degree (ties: earlier first).
    Highest {
        /// How many.
        rules: usize,
    },
    /// The `rules` rules of lowest non-zero degree.
    Lowest {
        /// How many.
        rules: usize,
    },
    /// Every rule above 0, its degree divided by the sum of those degrees.
    Proportional,
    /// Every rule whose degree compares true with `threshold`.
    Threshold {
        /// The comparison.
        comparator: Comparator,
        /// Against this.
        threshold: f64,
    },
}

impl Activation {
    /// The FLL text.
    pub fn to_fll(self) -> String {
        let n = crate::number::format_number;
        match self {
            Activation::General => "General".into(),
            Activation::First { rules, threshold } => format!("First {rules} {}", n(threshold)),
            Activation::Last { rules, threshold } => format!("Last {rules} {}", n(threshold)),
            Activation::Highest { rules } => format!("Highest {rules}"),
            Activation::Lowest { rules } => format!("Lowest {rules}"),
            Activation::Proportional => "Proportional".into(),
            Activation::Threshold {
                comparator,
                threshold,
            } => format!("Threshold {} {}", comparator.symbol(), n(threshold)),
        }
    }
}
