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

macro_rules! named {
    ($ty:ident { $($variant:ident),* $(,)? }) => {
        impl $ty {
            /// Every variant, in fuzzylite's order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),*];

            /// The FLL name.
            pub fn name(self) -> &'static str {
                match self { $($ty::$variant => stringify!($variant)),* }
            }

            /// The variant with this FLL name.
            pub fn from_name(name: &str) -> Option<Self> {
                match name { $(stringify!($variant) => Some($ty::$variant),)* _ => None }
            }
        }
    };
}

/// A T-norm (conjunction, implication).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum TNorm {
    /// a · b.
    AlgebraicProduct,
    /// max(0, a + b − 1).
    BoundedDifference,
    /// min(a, b) if max(a, b) = 1, else 0.
    DrasticProduct,
    /// a·b / (2 − (a + b − a·b)).
    EinsteinProduct,
    /// a·b / (a + b − a·b), 0 when a + b = 0.
    HamacherProduct,
    /// min(a, b).
    Minimum,
    /// min(a, b) if a + b > 1, else 0.
    NilpotentMinimum,
}

named!(TNorm {
    AlgebraicProduct,
    BoundedDifference,
    DrasticProduct,
    EinsteinProduct,
    HamacherProduct,
    Minimum,
    NilpotentMinimum
});

impl TNorm {
    /// Apply the norm.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::AlgebraicProduct => a * b,
            TNorm::BoundedDifference => nan_max(0.0, a + b - 1.0),
            // numpy's `where` with a NaN condition takes the "else" branch; so do these.
            TNorm::DrasticProduct => {
                if nan_max(a, b) == 1.0 {
                    nan_min(a, b)
                } else {
                    0.0
                }
            }
            TNorm::EinsteinProduct => a * b / (2.0 - (a + b - a * b)),
            TNorm::HamacherProduct => {
                if a + b != 0.0 {
                    a * b / (a + b - a * b)
                } else {
                    0.0
                }
            }
            TNorm::Minimum => nan_min(a, b),
            TNorm::NilpotentMinimum => {
                if a + b > 1.0 {
                    nan_min(a, b)
                } else {
                    0.0
                }
            }
        }
    }
}

/// An S-norm (disjunction, aggregation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum SNorm {
    /// a + b − a·b.
    AlgebraicSum,
    /// min(1, a + b).
    BoundedSum,
    /// max(a, b) if min(a, b) = 0, else 1.
    DrasticSum,
    /// (a + b) / (1 + a·b).
    EinsteinSum,
    /// (a + b − 2ab) / (1 − ab), 1 when ab = 1.
    HamacherSum,
    /// max(a, b).
    Maximum,
    /// max(a, b) if a + b < 1, else 1.
    NilpotentMaximum,
    /// (a + b) / max(1, a + b).
    NormalizedSum,
    /// a + b.
    UnboundedSum,
}

named!(SNorm {
    AlgebraicSum,
    BoundedSum,
    DrasticSum,
    EinsteinSum,
    HamacherSum,
    Maximum,
    NilpotentMaximum,
    NormalizedSum,
    UnboundedSum
});

impl SNorm {
    /// Apply the norm.
    #[inline]
    pub fn compute(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::AlgebraicSum => a + b - a * b,
            SNorm::BoundedSum => nan_min(1.0, a + b),
            SNorm::DrasticSum => {
                if nan_min(a, b) == 0.0 {
                    nan_max(a, b)
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                if a * b != 1.0 {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                } else {
                    1.0
                }
            }
            SNorm::Maximum => nan_max(a, b),
            SNorm::NilpotentMaximum => {
                if a + b < 1.0 {
                    nan_max(a, b)
                } else {
                    1.0
                }
            }
            SNorm::NormalizedSum => (a + b) / nan_max(1.0, a + b),
            SNorm::UnboundedSum => a + b,
        }
    }
}

/// A linguistic hedge on a proposition (`e is very NB`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Hedge {
    /// 1 everywhere: `x is any` holds whatever x is.
    Any,
    /// 2x² below ½, 1 − 2(1 − x)² above.
    Extremely,
    /// 1 − x.
    Not,
    /// √(x/2) below ½, 1 − √((1 − x)/2) above.
    Seldom,
    /// √x.
    Somewhat,
    /// x².
    Very,
}

impl Hedge {
    /// Every hedge.
    pub const ALL: &'static [Hedge] = &[
        Hedge::Any,
        Hedge::Extremely,
        Hedge::Not,
        Hedge::Seldom,
        Hedge::Somewhat,
        Hedge::Very,
    ];

    /// Apply the hedge.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Hedge::Any => 1.0,
            Hedge::Extremely => {
                if x <= 0.5 {
                    2.0 * x * x
                } else {
                    1.0 - 2.0 * (1.0 - x) * (1.0 - x)
                }
            }
            Hedge::Not => 1.0 - x,
            Hedge::Seldom => {
                if x <= 0.5 {
                    (0.5 * x).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).sqrt()
                }
            }
            Hedge::Somewhat => x.sqrt(),
            Hedge::Very => x * x,
        }
    }

    /// The FLL keyword.
    pub fn name(self) -> &'static str {
        match self {
            Hedge::Any => "any",
            Hedge::Extremely => "extremely",
            Hedge::Not => "not",
            Hedge::Seldom => "seldom",
            Hedge::Somewhat => "somewhat",
            Hedge::Very => "very",
        }
    }

    /// The hedge with this FLL keyword.
    pub fn from_name(name: &str) -> Option<Self> {
        Hedge::ALL.iter().copied().find(|h| h.name() == name)
    }
}
