//! T-norms, S-norms and hedges, with fuzzylite's (numpy's) NaN propagation.

/// NaN-propagating minimum, as `numpy.minimum` (fuzzylite's `Minimum`).
#[inline]
pub(crate) fn nan_min(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else if a < b {
        a
    } else {
        b
    }
}

/// NaN-propagating maximum, as `numpy.maximum` (fuzzylite's `Maximum`).
#[inline]
pub(crate) fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else if a > b {
        a
    } else {
        b
    }
}

/// A T-norm (conjunction, implication).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum TNorm {
    /// min(a, b).
    Minimum,
    /// a · b.
    AlgebraicProduct,
}

impl TNorm {
    /// Apply the norm.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Minimum => nan_min(a, b),
            TNorm::AlgebraicProduct => a * b,
        }
    }

    /// The FLL name.
    pub fn name(self) -> &'static str {
        match self {
            TNorm::Minimum => "Minimum",
            TNorm::AlgebraicProduct => "AlgebraicProduct",
        }
    }

    pub(crate) fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "Minimum" => TNorm::Minimum,
            "AlgebraicProduct" => TNorm::AlgebraicProduct,
            _ => return None,
        })
    }
}

/// An S-norm (disjunction, aggregation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SNorm {
    /// max(a, b).
    Maximum,
    /// a + b − a · b.
    AlgebraicSum,
}

impl SNorm {
    /// Apply the norm.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Maximum => nan_max(a, b),
            SNorm::AlgebraicSum => a + b - a * b,
        }
    }

    /// The FLL name.
    pub fn name(self) -> &'static str {
        match self {
            SNorm::Maximum => "Maximum",
            SNorm::AlgebraicSum => "AlgebraicSum",
        }
    }

    pub(crate) fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "Maximum" => SNorm::Maximum,
            "AlgebraicSum" => SNorm::AlgebraicSum,
            _ => return None,
        })
    }
}

/// A linguistic hedge on a proposition (`e is very NB`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Hedge {
    /// 1 − x.
    Not,
    /// x².
    Very,
    /// √x.
    Somewhat,
}

impl Hedge {
    /// Apply the hedge.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Hedge::Not => 1.0 - x,
            Hedge::Very => x * x,
            Hedge::Somewhat => x.sqrt(),
        }
    }

    /// The FLL keyword.
    pub fn name(self) -> &'static str {
        match self {
            Hedge::Not => "not",
            Hedge::Very => "very",
            Hedge::Somewhat => "somewhat",
        }
    }

    pub(crate) fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "not" => Hedge::Not,
            "very" => Hedge::Very,
            "somewhat" => Hedge::Somewhat,
            _ => return None,
        })
    }
}
