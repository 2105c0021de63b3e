//! Linguistic terms and their membership functions, with fuzzylite 8's edge-case semantics
//! (term by term as in `fuzzylite/term.py`).

use std::f64::consts::PI;

use crate::function::{Formula, Vars};

/// The shape of a membership function (fuzzylite's term classes).
#[derive(Debug, Clone, PartialEq)]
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
    /// 1 on [min(start, end), max(start, end)], else 0.
    Rectangle {
        /// One edge.
        start: f64,
        /// Other edge.
        end: f64,
    },
    /// Linear from 0 at `start` to 1 at `end` (either direction), saturated beyond.
    Ramp {
        /// Where it is 0.
        start: f64,
        /// Where it reaches 1.
        end: f64,
    },
    /// exp(−(x − mean)² / 2σ²).
    Gaussian {
        /// Centre.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
    /// A Gaussian left of `mean_a`, 1 between the means, a Gaussian right of `mean_b`.
    GaussianProduct {
        /// Left centre.
        mean_a: f64,
        /// Left standard deviation.
        sd_a: f64,
        /// Right centre.
        mean_b: f64,
        /// Right standard deviation.
        sd_b: f64,
    },
    /// 1 / (1 + |(x − center)/width|^(2·slope)).
    Bell {
        /// Centre.
        center: f64,
        /// Half width.
        width: f64,
        /// Slope.
        slope: f64,
    },
    /// 1 / (1 + exp(−slope·(x − inflection))).
    Sigmoid {
        /// Inflection point.
        inflection: f64,
        /// Slope.
        slope: f64,
    },
    /// |sigmoid(left, rising) − sigmoid(right, falling)|.
    SigmoidDifference {
        /// Left inflection.
        left: f64,
        /// Left slope.
        rising: f64,
        /// Right slope.
        falling: f64,
        /// Right inflection.
        right: f64,
    },
    /// sigmoid(left, rising) · sigmoid(right, falling).
    SigmoidProduct {
        /// Left inflection.
        left: f64,
        /// Left slope.
        rising: f64,
        /// Right slope.
        falling: f64,
        /// Right inflection.
        right: f64,
    },
    /// SShape(a, b) · ZShape(c, d).
    PiShape {
        /// Bottom left.
        a: f64,
        /// Top left.
        b: f64,
        /// Top right.
        c: f64,
        /// Bottom right.
        d: f64,
    },
    /// Smooth rise from 0 at `start` to 1 at `end`.
    SShape {
        /// Start.
        start: f64,
        /// End.
        end: f64,
    },
    /// Smooth fall from 1 at `start` to 0 at `end`.
    ZShape {
        /// Start.
        start: f64,
        /// End.
        end: f64,
    },
    /// exp(−|10/width · (x − center)|).
    Spike {
        /// Centre.
        center: f64,
        /// Width.
        width: f64,
    },
    /// ½(1 + cos(2π/width · (x − center))) within width/2 of the centre.
    Cosine {
        /// Centre.
        center: f64,
        /// Width.
        width: f64,
    },
    /// A concave ramp reaching 1 at `end`, ½ at `inflection`.
    Concave {
        /// Where it is ½.
        inflection: f64,
        /// Where it reaches 1.
        end: f64,
    },
    /// 1 on the side of `start` that `direction` points to.
    Binary {
        /// Edge.
        start: f64,
        /// A point on the side that is 1.
        direction: f64,
    },
    /// A quarter ellipse from 0 at `start` to 1 at `end`.
    Arc {
        /// Where it is 0.
        start: f64,
        /// Where it is 1.
        end: f64,
    },
    /// Half an ellipse over [start, end].
    SemiEllipse {
        /// One end.
        start: f64,
        /// Other end.
        end: f64,
    },
    /// Linear interpolation between (x, y) points sorted by x (numpy's `interp`: constant
    /// beyond the ends).
    Discrete {
        /// The points.
        points: Vec<(f64, f64)>,
    },
    /// Takagi–Sugeno constant output.
    Constant {
        /// The value.
        value: f64,
    },
    /// Takagi–Sugeno linear output: Σ cᵢ·inputᵢ (+ c₀ when one coefficient more than inputs).
    Linear {
        /// Coefficients, one per input, then an optional constant.
        coefficients: Vec<f64>,
    },
    /// fuzzylite's `Function`: a formula over `x` and the engine's variables.
    Function {
        /// The parsed formula.
        formula: Formula,
    },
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

/// NaN-propagating factor numpy code writes as `where(isnan(x), nan, 1)`.
#[inline]
fn nan_guard(x: f64) -> f64 {
    if x.is_nan() { f64::NAN } else { 1.0 }
}

#[inline]
fn sigmoid(x: f64, inflection: f64, slope: f64) -> f64 {
    nan_guard(x) / (1.0 + (-slope * (x - inflection)).exp())
}

#[inline]
fn s_shape(x: f64, s: f64, e: f64) -> f64 {
    let y = if x <= s {
        0.0
    } else if x <= 0.5 * (s + e) {
        2.0 * ((x - s) / (e - s)).powi(2)
    } else if x < e {
        1.0 - 2.0 * ((x - e) / (e - s)).powi(2)
    } else {
        1.0
    };
    nan_guard(x) * y
}

#[inline]
fn z_shape(x: f64, s: f64, e: f64) -> f64 {
    let y = if x <= s {
        1.0
    } else if x < 0.5 * (s + e) {
        1.0 - 2.0 * ((x - s) / (e - s)).powi(2)
    } else if x < e {
        2.0 * ((x - e) / (e - s)).powi(2)
    } else {
        0.0
    };
    nan_guard(x) * y
}

#[inline]
fn gaussian(x: f64, mean: f64, sd: f64) -> f64 {
    nan_guard(x) * (-(x - mean).powi(2) / (2.0 * sd * sd)).exp()
}

/// numpy's `interp` over sorted points.
fn interp(x: f64, p: &[(f64, f64)]) -> f64 {
    if x.is_nan() || p.is_empty() {
        return f64::NAN;
    }
    let last = p.len() - 1;
    if x <= p[0].0 {
        return p[0].1;
    }
    if x >= p[last].0 {
        return p[last].1;
    }
    let i = p.partition_point(|q| q.0 <= x);
    let (x0, y0) = p[i - 1];
    let (x1, y1) = p[i];
    if x == x0 {
        return y0;
    }
    let slope = (y1 - y0) / (x1 - x0);
    slope * (x - x0) + y0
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

    /// μ(x), as fuzzylite 8 computes it. `vars` are the engine's values, used only by
    /// [`Shape::Linear`] (the inputs) and [`Shape::Function`] (any variable).
    #[inline]
    pub fn membership_with(&self, x: f64, vars: Vars<'_>) -> f64 {
        let h = self.height;
        match self.shape {
            Shape::Triangle { a, b, c } => {
                let y = if x < a || x > c {
                    0.0
                } else if x == b
                    || (a == f64::NEG_INFINITY && x < b)
                    || (c == f64::INFINITY && x > b)
                {
                    1.0
                } else if x < b {
                    (x - a) / (b - a)
                } else if x > b {
                    (c - x) / (c - b)
                } else {
                    f64::NAN
                };
                h * nan_guard(x) * y
            }
            Shape::Trapezoid { a, b, c, d } => {
                let y = if x < a || x > d {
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
                };
                h * nan_guard(x) * y
            }
            Shape::Rectangle { start, end } => {
                let (s, e) = (start.min(end), start.max(end));
                h * nan_guard(x) * f64::from(u8::from(s <= x && x <= e))
            }
            Shape::Ramp { start: s, end: e } => {
                let (inc, dec) = (s < e, s > e);
                let guard = if x.is_nan() || inc == dec {
                    f64::NAN
                } else {
                    1.0
                };
                let y = if inc && e > x && x > s {
                    (x - s) / (e - s)
                } else if dec && e < x && x < s {
                    (s - x) / (s - e)
                } else {
                    f64::from(u8::from((inc && x >= e) || (dec && x <= e)))
                };
                h * guard * y
            }
            Shape::Gaussian { mean, sd } => h * gaussian(x, mean, sd),
            Shape::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => {
                let a = if x < mean_a {
                    gaussian(x, mean_a, sd_a)
                } else {
                    1.0
                };
                let b = if x > mean_b {
                    gaussian(x, mean_b, sd_b)
                } else {
                    1.0
                };
                h * nan_guard(x) * a * b
            }
            Shape::Bell {
                center,
                width,
                slope,
            } => h * nan_guard(x) * (1.0 / (1.0 + ((x - center) / width).abs().powf(2.0 * slope))),
            // numpy: height * where(...) / (1 + exp(...)), divided last.
            Shape::Sigmoid { inflection, slope } => {
                h * nan_guard(x) / (1.0 + (-slope * (x - inflection)).exp())
            }
            Shape::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            } => {
                let a = sigmoid(x, left, rising);
                let b = sigmoid(x, right, falling);
                h * nan_guard(x) * (a - b).abs()
            }
            Shape::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => {
                let a = sigmoid(x, left, rising);
                let b = sigmoid(x, right, falling);
                h * nan_guard(x) * (a * b)
            }
            Shape::PiShape { a, b, c, d } => h * nan_guard(x) * s_shape(x, a, b) * z_shape(x, c, d),
            Shape::SShape { start, end } => h * s_shape(x, start, end),
            Shape::ZShape { start, end } => h * z_shape(x, start, end),
            Shape::Spike { center, width } => {
                h * nan_guard(x) * (-(10.0 / width * (x - center)).abs()).exp()
            }
            Shape::Cosine { center, width } => {
                let within = x >= center - 0.5 * width && x <= center + 0.5 * width;
                let y = if x.is_finite() && within {
                    0.5 * (1.0 + (2.0 / width * PI * (x - center)).cos())
                } else {
                    0.0
                };
                h * nan_guard(x) * y
            }
            Shape::Concave {
                inflection: i,
                end: e,
            } => {
                let y = if i <= e && x < e {
                    (e - i) / (2.0 * e - i - x)
                } else if i >= e && x > e {
                    (i - e) / (i - 2.0 * e + x)
                } else {
                    1.0
                };
                h * nan_guard(x) * y
            }
            Shape::Binary { start, direction } => {
                let right = direction > start && x >= start;
                let left = direction < start && x <= start;
                h * nan_guard(x) * f64::from(u8::from(right || left))
            }
            Shape::Arc { start: s, end: e } => {
                let r = e - s;
                let c = s + r;
                let (left, right) = (s > e, s < e);
                let y = if (left && c <= x && x <= s) || (right && s <= x && x <= c) {
                    (r * r - (x - c).powi(2)).sqrt() / r.abs()
                } else {
                    f64::from(u8::from((left && x < e) || (right && x > e)))
                };
                h * nan_guard(x) * y
            }
            Shape::SemiEllipse { start, end } => {
                let (s, e) = (start.min(end), start.max(end));
                let r = (e - s) / 2.0;
                let c = s + r;
                let y = if x >= s && x <= e {
                    (r * r - (x - c).powi(2)).sqrt() / r
                } else {
                    0.0
                };
                h * nan_guard(x) * y
            }
            Shape::Discrete { ref points } => h * interp(x, points),
            Shape::Constant { value } => value,
            Shape::Function { ref formula } => formula.evaluate(x, vars),
            Shape::Linear { ref coefficients } => {
                let inputs = vars.inputs;
                let n = inputs.len();
                let mut y = 0.0;
                for (c, v) in coefficients.iter().zip(inputs) {
                    y += c * v;
                }
                y + if coefficients.len() > n {
                    coefficients[n]
                } else {
                    0.0
                }
            }
        }
    }

    /// μ(x) for terms that do not depend on the engine's values (every shape but `Linear`
    /// and a `Function` that names a variable).
    #[inline]
    pub fn membership(&self, x: f64) -> f64 {
        self.membership_with(x, Vars::default())
    }

    /// A `Function` term from its formula.
    pub fn function(name: &str, formula: &str) -> Result<Self, String> {
        Ok(Self::new(
            name,
            Shape::Function {
                formula: Formula::parse(formula)?,
            },
        ))
    }

    /// Whether μ(x) is a number ≥ 0 for every finite x: every shape with a non-negative
    /// height, but a `Discrete` with a negative point, a `Function`, and the Takagi–Sugeno
    /// outputs.
    pub fn never_negative(&self) -> bool {
        self.height >= 0.0
            && match &self.shape {
                Shape::Discrete { points } => points.iter().all(|p| p.1 >= 0.0),
                Shape::Function { .. } | Shape::Constant { .. } | Shape::Linear { .. } => false,
                _ => true,
            }
    }

    /// Whether the term is monotonic, so Tsukamoto inference can invert it.
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self.shape,
            Shape::Arc { .. }
                | Shape::Concave { .. }
                | Shape::Ramp { .. }
                | Shape::Sigmoid { .. }
                | Shape::SShape { .. }
                | Shape::ZShape { .. }
        )
    }

    /// Whether the term is a Takagi–Sugeno output (Constant, Linear, Function).
    pub fn is_takagi_sugeno(&self) -> bool {
        matches!(
            self.shape,
            Shape::Constant { .. } | Shape::Linear { .. } | Shape::Function { .. }
        )
    }

    /// The x where μ(x) = y, for monotonic terms (fuzzylite's `tsukamoto`); NaN otherwise.
    pub fn tsukamoto(&self, y: f64) -> f64 {
        let h = self.height;
        match self.shape {
            Shape::Arc { start: s, end: e } => {
                let r = e - s;
                let c = s + r;
                let sign = if s < e { -1.0 } else { 1.0 };
                c + sign * (r * r - (y * r / h).powi(2)).sqrt()
            }
            Shape::Concave {
                inflection: i,
                end: e,
            } => h * (i - e) / y + 2.0 * e - i,
            Shape::Ramp { start: s, end: e } => s + (e - s) * y / h,
            Shape::Sigmoid { inflection, slope } => inflection + (h / y - 1.0).ln() / -slope,
            Shape::SShape { start: s, end: e } => {
                if y <= h / 2.0 {
                    s + (e - s) * (y / (2.0 * h)).sqrt()
                } else {
                    e - (e - s) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            Shape::ZShape { start: s, end: e } => {
                if y <= h / 2.0 {
                    e - (e - s) * (y / (2.0 * h)).sqrt()
                } else {
                    s + (e - s) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            _ => f64::NAN,
        }
    }

    /// The FLL class name.
    pub fn class(&self) -> &'static str {
        match self.shape {
            Shape::Triangle { .. } => "Triangle",
            Shape::Trapezoid { .. } => "Trapezoid",
            Shape::Rectangle { .. } => "Rectangle",
            Shape::Ramp { .. } => "Ramp",
            Shape::Gaussian { .. } => "Gaussian",
            Shape::GaussianProduct { .. } => "GaussianProduct",
            Shape::Bell { .. } => "Bell",
            Shape::Sigmoid { .. } => "Sigmoid",
            Shape::SigmoidDifference { .. } => "SigmoidDifference",
            Shape::SigmoidProduct { .. } => "SigmoidProduct",
            Shape::PiShape { .. } => "PiShape",
            Shape::SShape { .. } => "SShape",
            Shape::ZShape { .. } => "ZShape",
            Shape::Spike { .. } => "Spike",
            Shape::Cosine { .. } => "Cosine",
            Shape::Concave { .. } => "Concave",
            Shape::Binary { .. } => "Binary",
            Shape::Arc { .. } => "Arc",
            Shape::SemiEllipse { .. } => "SemiEllipse",
            Shape::Discrete { .. } => "Discrete",
            Shape::Constant { .. } => "Constant",
            Shape::Linear { .. } => "Linear",
            Shape::Function { .. } => "Function",
        }
    }

    /// Every FLL class name this crate reads.
    pub const CLASSES: [&'static str; 23] = [
        "Triangle",
        "Trapezoid",
        "Rectangle",
        "Ramp",
        "Gaussian",
        "GaussianProduct",
        "Bell",
        "Sigmoid",
        "SigmoidDifference",
        "SigmoidProduct",
        "PiShape",
        "SShape",
        "ZShape",
        "Spike",
        "Cosine",
        "Concave",
        "Binary",
        "Arc",
        "SemiEllipse",
        "Discrete",
        "Constant",
        "Linear",
        "Function",
    ];

    /// Build a term from its FLL class and parameters (the height, when present, is the
    /// extra last parameter; Constant and Linear have none). Errors say what was expected.
    pub fn from_parameters(name: &str, class: &str, p: &[f64]) -> Result<Self, String> {
        let fixed = |n: usize| -> Result<f64, String> {
            match p.len() {
                k if k == n => Ok(1.0),
                k if k == n + 1 => Ok(p[n]),
                k => Err(format!(
                    "{class} takes {n} parameters (and an optional height), found {k}"
                )),
            }
        };
        let (shape, height) = match class {
            "Triangle" => (
                Shape::Triangle {
                    a: at(p, 0),
                    b: at(p, 1),
                    c: at(p, 2),
                },
                fixed(3)?,
            ),
            "Trapezoid" => (
                Shape::Trapezoid {
                    a: at(p, 0),
                    b: at(p, 1),
                    c: at(p, 2),
                    d: at(p, 3),
                },
                fixed(4)?,
            ),
            "Rectangle" => (
                Shape::Rectangle {
                    start: at(p, 0),
                    end: at(p, 1),
                },
                fixed(2)?,
            ),
            "Ramp" => (
                Shape::Ramp {
                    start: at(p, 0),
                    end: at(p, 1),
                },
                fixed(2)?,
            ),
            "Gaussian" => (
                Shape::Gaussian {
                    mean: at(p, 0),
                    sd: at(p, 1),
                },
                fixed(2)?,
            ),
            "GaussianProduct" => (
                Shape::GaussianProduct {
                    mean_a: at(p, 0),
                    sd_a: at(p, 1),
                    mean_b: at(p, 2),
                    sd_b: at(p, 3),
                },
                fixed(4)?,
            ),
            "Bell" => (
                Shape::Bell {
                    center: at(p, 0),
                    width: at(p, 1),
                    slope: at(p, 2),
                },
                fixed(3)?,
            ),
            "Sigmoid" => (
                Shape::Sigmoid {
                    inflection: at(p, 0),
                    slope: at(p, 1),
                },
                fixed(2)?,
            ),
            "SigmoidDifference" => (
                Shape::SigmoidDifference {
                    left: at(p, 0),
                    rising: at(p, 1),
                    falling: at(p, 2),
                    right: at(p, 3),
                },
                fixed(4)?,
            ),
            "SigmoidProduct" => (
                Shape::SigmoidProduct {
                    left: at(p, 0),
                    rising: at(p, 1),
                    falling: at(p, 2),
                    right: at(p, 3),
                },
                fixed(4)?,
            ),
            "PiShape" => (
                Shape::PiShape {
                    a: at(p, 0),
                    b: at(p, 1),
                    c: at(p, 2),
                    d: at(p, 3),
                },
                fixed(4)?,
            ),
            "SShape" => (
                Shape::SShape {
                    start: at(p, 0),
                    end: at(p, 1),
                },
                fixed(2)?,
            ),
            "ZShape" => (
                Shape::ZShape {
                    start: at(p, 0),
                    end: at(p, 1),
                },
                fixed(2)?,
            ),
            "Spike" => (
                Shape::Spike {
                    center: at(p, 0),
                    width: at(p, 1),
                },
                fixed(2)?,
            ),
            "Cosine" => (
                Shape::Cosine {
                    center: at(p, 0),
                    width: at(p, 1),
                },
                fixed(2)?,
            ),
            "Concave" => (
                Shape::Concave {
                    inflection: at(p, 0),
                    end: at(p, 1),
                },
                fixed(2)?,
            ),
            "Binary" => (
                Shape::Binary {
                    start: at(p, 0),
                    direction: at(p, 1),
                },
                fixed(2)?,
            ),
            "Arc" => (
                Shape::Arc {
                    start: at(p, 0),
                    end: at(p, 1),
                },
                fixed(2)?,
            ),
            "SemiEllipse" => (
                Shape::SemiEllipse {
                    start: at(p, 0),
                    end: at(p, 1),
                },
                fixed(2)?,
            ),
            "Discrete" => {
                let (pairs, height) = if p.len().is_multiple_of(2) {
                    (p, 1.0)
                } else {
                    (&p[..p.len() - 1], p[p.len() - 1])
                };
                if pairs.is_empty() {
                    return Err("Discrete needs at least one x y pair".into());
                }
                let points: Vec<(f64, f64)> = pairs.chunks(2).map(|c| (c[0], c[1])).collect();
                if points.windows(2).any(|w| w[1].0 < w[0].0) {
                    return Err("Discrete points must be sorted by x".into());
                }
                (Shape::Discrete { points }, height)
            }
            "Constant" => {
                if p.len() != 1 {
                    return Err(format!("Constant takes 1 parameter, found {}", p.len()));
                }
                (Shape::Constant { value: p[0] }, 1.0)
            }
            "Linear" => (
                Shape::Linear {
                    coefficients: p.to_vec(),
                },
                1.0,
            ),
            other => {
                return Err(format!(
                    "term class `{other}` is not supported (supported: {})",
                    Self::CLASSES.join(", ")
                ));
            }
        };
        Ok(Self {
            name: name.to_owned(),
            shape,
            height,
        })
    }

    /// The parameters in FLL order (without the height).
    pub fn parameters(&self) -> Vec<f64> {
        match self.shape {
            Shape::Triangle { a, b, c } => vec![a, b, c],
            Shape::Trapezoid { a, b, c, d } | Shape::PiShape { a, b, c, d } => vec![a, b, c, d],
            Shape::Rectangle { start, end }
            | Shape::Ramp { start, end }
            | Shape::SShape { start, end }
            | Shape::ZShape { start, end }
            | Shape::Arc { start, end }
            | Shape::SemiEllipse { start, end } => vec![start, end],
            Shape::Gaussian { mean, sd } => vec![mean, sd],
            Shape::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => vec![mean_a, sd_a, mean_b, sd_b],
            Shape::Bell {
                center,
                width,
                slope,
            } => vec![center, width, slope],
            Shape::Sigmoid { inflection, slope } => vec![inflection, slope],
            Shape::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            }
            | Shape::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => {
                vec![left, rising, falling, right]
            }
            Shape::Spike { center, width } | Shape::Cosine { center, width } => vec![center, width],
            Shape::Concave { inflection, end } => vec![inflection, end],
            Shape::Binary { start, direction } => vec![start, direction],
            Shape::Discrete { ref points } => points.iter().flat_map(|(x, y)| [*x, *y]).collect(),
            Shape::Constant { value } => vec![value],
            Shape::Linear { ref coefficients } => coefficients.clone(),
            Shape::Function { .. } => Vec::new(),
        }
    }

    /// Whether the term is piecewise linear (the exact centroid handles it).
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self.shape,
            Shape::Triangle { .. }
                | Shape::Trapezoid { .. }
                | Shape::Rectangle { .. }
                | Shape::Discrete { .. }
        )
    }

    /// The closed interval outside which μ(x) is exactly 0 (the whole line when it is not
    /// known to be bounded).
    pub(crate) fn support(&self) -> (f64, f64) {
        match self.shape {
            Shape::Triangle { a, c, .. } => (a, c),
            Shape::Trapezoid { a, d, .. } => (a, d),
            Shape::Rectangle { start, end } => (start.min(end), start.max(end)),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// Abscissae where a piecewise-linear membership function changes slope (finite ones).
    pub(crate) fn vertices(&self, out: &mut Vec<f64>) {
        match self.shape {
            Shape::Triangle { a, b, c } => {
                out.extend([a, b, c].into_iter().filter(|v| v.is_finite()))
            }
            Shape::Trapezoid { a, b, c, d } => {
                out.extend([a, b, c, d].into_iter().filter(|v| v.is_finite()))
            }
            Shape::Rectangle { start, end } => {
                out.extend([start, end].into_iter().filter(|v| v.is_finite()))
            }
            Shape::Discrete { ref points } => {
                out.extend(points.iter().map(|p| p.0).filter(|v| v.is_finite()))
            }
            _ => {}
        }
    }

    /// Abscissae where μ(x) = `level` on a linear edge (for clipped sets).
    pub(crate) fn level_crossings(&self, level: f64, out: &mut Vec<f64>) {
        let mut edge = |x0: f64, y0: f64, x1: f64, y1: f64| {
            if x0.is_finite() && x1.is_finite() && x1 > x0 && (y0 - level) * (y1 - level) < 0.0 {
                out.push(x0 + (level - y0) / (y1 - y0) * (x1 - x0));
            }
        };
        let h = self.height;
        match self.shape {
            Shape::Triangle { a, b, c } => {
                edge(a, 0.0, b, h);
                edge(b, h, c, 0.0);
            }
            Shape::Trapezoid { a, b, c, d } => {
                edge(a, 0.0, b, h);
                edge(c, h, d, 0.0);
            }
            Shape::Discrete { ref points } => {
                for w in points.windows(2) {
                    edge(w[0].0, h * w[0].1, w[1].0, h * w[1].1);
                }
            }
            _ => {}
        }
    }
}

fn at(p: &[f64], i: usize) -> f64 {
    p.get(i).copied().unwrap_or(f64::NAN)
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

    #[test]
    fn tsukamoto_inverts_monotonic_terms() {
        for shape in [
            Shape::Ramp {
                start: 1.0,
                end: 3.0,
            },
            Shape::Ramp {
                start: 3.0,
                end: 1.0,
            },
            Shape::Sigmoid {
                inflection: 0.5,
                slope: 4.0,
            },
            Shape::SShape {
                start: -1.0,
                end: 2.0,
            },
            Shape::ZShape {
                start: -1.0,
                end: 2.0,
            },
            Shape::Concave {
                inflection: 0.5,
                end: 1.0,
            },
            Shape::Arc {
                start: 0.0,
                end: 2.0,
            },
        ] {
            let t = Term::new("t", shape);
            assert!(t.is_monotonic());
            for y in [0.1, 0.3, 0.5, 0.7, 0.9] {
                let x = t.tsukamoto(y);
                assert!((t.membership(x) - y).abs() < 1e-9, "{t:?} y {y} x {x}");
            }
        }
    }

    #[test]
    fn discrete_is_numpy_interp() {
        let t =
            Term::from_parameters("d", "Discrete", &[0.0, 0.0, 1.0, 1.0, 3.0, 0.5]).expect("valid");
        assert_eq!(t.membership(-1.0), 0.0);
        assert_eq!(t.membership(0.5), 0.5);
        assert_eq!(t.membership(2.0), 0.75);
        assert_eq!(t.membership(9.0), 0.5);
        assert!(Term::from_parameters("d", "Discrete", &[1.0, 0.0, 0.0, 1.0]).is_err());
    }
}
