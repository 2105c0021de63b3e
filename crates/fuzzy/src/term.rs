//! Linguistic terms and their membership functions, with fuzzylite's edge-case semantics.

/// The shape of a membership function.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Shape {
    /// Rises from `a` to 1 at `b`, falls to 0 at `c`. Infinite `a` or `c` make a shoulder.
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// Rises from `a` to 1 at `b`, flat to `c`, falls to 0 at `d`.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
}

impl Shape {
    /// The FLL class name.
    pub fn class(&self) -> &'static str {
        match self {
            Shape::Triangle { .. } => "Triangle",
            Shape::Trapezoid { .. } => "Trapezoid",
        }
    }

    /// The parameters in FLL order.
    pub fn parameters(&self) -> Vec<f64> {
        match *self {
            Shape::Triangle { a, b, c } => vec![a, b, c],
            Shape::Trapezoid { a, b, c, d } => vec![a, b, c, d],
        }
    }
}

/// A named term of a linguistic variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The term's name, e.g. `NB`.
    pub name: String,
    /// Its membership function.
    pub shape: Shape,
    /// Scale of the membership function (fuzzylite's `height`, 1 by default).
    pub height: f64,
}

impl Term {
    /// A term of height 1.
    pub fn new(name: impl Into<String>, shape: Shape) -> Self {
        Self {
            name: name.into(),
            shape,
            height: 1.0,
        }
    }

    /// μ(x), exactly as fuzzylite 8 computes it (including NaN and infinite feet).
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        if x.is_nan() {
            return f64::NAN;
        }
        let y = match self.shape {
            Shape::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x == b
                    || (a == f64::NEG_INFINITY && x < b)
                    || (c == f64::INFINITY && x > b)
                {
                    1.0
                } else if x < b {
                    (x - a) / (b - a)
                } else {
                    (c - x) / (c - b)
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if (b <= x && x <= c)
                    || (a == f64::NEG_INFINITY && x < b)
                    || (d == f64::INFINITY && x > c)
                {
                    1.0
                } else if x < b {
                    (x - a) / (b - a)
                } else if x > c {
                    (d - x) / (d - c)
                } else {
                    f64::NAN
                }
            }
        };
        self.height * y
    }

    /// The closed interval outside which μ(x) is exactly 0.
    pub(crate) fn support(&self) -> (f64, f64) {
        match self.shape {
            Shape::Triangle { a, c, .. } => (a, c),
            Shape::Trapezoid { a, d, .. } => (a, d),
        }
    }

    /// Abscissae where the membership function changes slope (finite ones only).
    pub(crate) fn vertices(&self, out: &mut Vec<f64>) {
        match self.shape {
            Shape::Triangle { a, b, c } => {
                out.extend([a, b, c].into_iter().filter(|v| v.is_finite()))
            }
            Shape::Trapezoid { a, b, c, d } => {
                out.extend([a, b, c, d].into_iter().filter(|v| v.is_finite()))
            }
        }
    }

    /// Abscissae where μ(x) = `level` on a rising or falling edge (for clipped sets).
    pub(crate) fn level_crossings(&self, level: f64, out: &mut Vec<f64>) {
        if self.height <= 0.0 || level <= 0.0 || level >= self.height {
            return;
        }
        let u = level / self.height;
        let (rise, fall) = match self.shape {
            Shape::Triangle { a, b, c } => ((a, b), (b, c)),
            Shape::Trapezoid { a, b, c, d } => ((a, b), (c, d)),
        };
        if rise.0.is_finite() && rise.1 > rise.0 {
            out.push(rise.0 + u * (rise.1 - rise.0));
        }
        if fall.1.is_finite() && fall.1 > fall.0 {
            out.push(fall.1 - u * (fall.1 - fall.0));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_edges_follow_fuzzylite() {
        let t = Term::new(
            "t",
            Shape::Triangle {
                a: -1.0,
                b: 0.0,
                c: 1.0,
            },
        );
        assert_eq!(t.membership(0.0), 1.0);
        assert_eq!(t.membership(-0.5), 0.5);
        assert_eq!(t.membership(0.25), 0.75);
        assert_eq!(t.membership(1.0), 0.0);
        assert_eq!(t.membership(2.0), 0.0);
        assert!(t.membership(f64::NAN).is_nan());
        // A degenerate left edge (a == b) is 1 at b.
        let s = Term::new(
            "s",
            Shape::Triangle {
                a: 0.0,
                b: 0.0,
                c: 1.0,
            },
        );
        assert_eq!(s.membership(0.0), 1.0);
        let shoulder = Term::new(
            "sh",
            Shape::Triangle {
                a: f64::NEG_INFINITY,
                b: 0.0,
                c: 1.0,
            },
        );
        assert_eq!(shoulder.membership(-1e9), 1.0);
    }

    #[test]
    fn trapezoid_plateau_and_height() {
        let mut t = Term::new(
            "t",
            Shape::Trapezoid {
                a: 0.0,
                b: 1.0,
                c: 2.0,
                d: 4.0,
            },
        );
        t.height = 0.5;
        assert_eq!(t.membership(1.5), 0.5);
        assert_eq!(t.membership(3.0), 0.25);
        assert_eq!(t.membership(0.5), 0.25);
    }
}
