//! Membership functions with MATLAB's definitions, parameter order and degenerate cases, and
//! the Sugeno output functions.
//!
//! The definitions follow the Fuzzy Logic Toolbox reference pages and the toolbox's own C
//! evaluator (`fis.c`): e.g. `trimf` with `a == b` is 1 at `x == a`, `smf`/`zmf` with `a >= b`
//! are steps at `(a + b) / 2`, `gauss2mf` is the product of a left and a right Gaussian
//! shoulder, `dsigmf` is the absolute difference of two sigmoids.

use crate::FuzzyError;

/// A type-1 membership function, validated. Parameters are in MATLAB's order.
#[derive(Debug, Clone, PartialEq)]
pub enum MembershipFunction {
    /// `trimf [a b c]`, `a <= b <= c`.
    Triangular { a: f64, b: f64, c: f64 },
    /// `trapmf [a b c d]`, `a <= b`, `c <= d` (`b > c` gives a triangle whose top is below 1).
    Trapezoidal { a: f64, b: f64, c: f64, d: f64 },
    /// `gaussmf [sigma c]`, `sigma != 0`.
    Gaussian { sigma: f64, c: f64 },
    /// `gauss2mf [sigma1 c1 sigma2 c2]`: left shoulder for `x < c1`, right for `x > c2`, product.
    Gaussian2 {
        sigma1: f64,
        c1: f64,
        sigma2: f64,
        c2: f64,
    },
    /// `gbellmf [a b c]`: `1 / (1 + |(x - c) / a|^(2b))`, `a != 0`.
    GeneralizedBell { a: f64, b: f64, c: f64 },
    /// `sigmf [a c]`: `1 / (1 + exp(-a (x - c)))`.
    Sigmoid { a: f64, c: f64 },
    /// `dsigmf [a1 c1 a2 c2]`: `|sig1 - sig2|`.
    DifferenceSigmoid { a1: f64, c1: f64, a2: f64, c2: f64 },
    /// `psigmf [a1 c1 a2 c2]`: `sig1 * sig2`.
    ProductSigmoid { a1: f64, c1: f64, a2: f64, c2: f64 },
    /// `zmf [a b]` (spline Z; a step down at `(a + b) / 2` when `a >= b`).
    ZShaped { a: f64, b: f64 },
    /// `smf [a b]` (spline S; a step up at `(a + b) / 2` when `a >= b`).
    SShaped { a: f64, b: f64 },
    /// `pimf [a b c d]` = `smf [a b] * zmf [c d]`.
    PiShaped { a: f64, b: f64, c: f64, d: f64 },
    /// `linsmf [a b]`, `a <= b` (a step up at `a` when `a == b`).
    LinearS { a: f64, b: f64 },
    /// `linzmf [a b]`, `a <= b` (a step down at `a` when `a == b`).
    LinearZ { a: f64, b: f64 },
    /// fuzzylite's `Rectangle start end` (`rectangle [s e]`): 1 on `[s, e]`, else 0; `s <= e`.
    Rectangle { start: f64, end: f64 },
    /// fuzzylite's `Spike center width` (`spike [c w]`): `exp(-|10 (x - c) / w|)`, `w != 0`.
    Spike { center: f64, width: f64 },
    /// fuzzylite's `Cosine center width` (`cosine [c w]`): `(1 + cos(2π (x - c) / w)) / 2` on
    /// `[c - w/2, c + w/2]`, else 0; `w > 0`.
    Cosine { center: f64, width: f64 },
    /// fuzzylite's `Concave inflection end` (`concave [i e]`): rising to 1 at `e` when `i <= e`
    /// (`(e - i) / (2e - i - x)` below `e`), falling from 1 at `e` when `i > e`; 0.5 at `i`.
    Concave { inflection: f64, end: f64 },
    /// fuzzylite's `Binary start direction` (`binary [s d]`): 1 for `x >= s` when `d > s`, for
    /// `x <= s` when `d < s`, else 0; `d != s`.
    Binary { start: f64, direction: f64 },
    /// fuzzylite's `Discrete x1 y1 x2 y2 …` (`discrete [x1 y1 x2 y2 …]`): linear between
    /// points sorted by x, each degree in [0, 1], the end degrees held outside (see
    /// `discrete.rs`).
    Discrete { points: Box<[(f64, f64)]> },
    /// fuzzylite's `Function`: a formula of the variable's value `x` (see `function.rs`).
    Function(std::sync::Arc<crate::function::FunctionMf>),
}

/// The MATLAB names of the supported membership functions, for error messages.
pub const MF_TYPES: &str = "trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, zmf, smf, pimf, linsmf, linzmf, \
     and fuzzylite's rectangle, spike, cosine, concave, binary, discrete";

#[inline]
fn sig(a: f64, c: f64, x: f64) -> f64 {
    // Slope 0 is 1/2 everywhere; computed, 0 · (x − c) is NaN where x − c overflows (an
    // unclamped input far from c).
    if a == 0.0 {
        return 0.5;
    }
    1.0 / (1.0 + (-a * (x - c)).exp())
}

#[inline]
fn smf(a: f64, b: f64, x: f64) -> f64 {
    if a >= b {
        return if x >= a.midpoint(b) { 1.0 } else { 0.0 };
    }
    if x <= a {
        0.0
    } else if x <= a.midpoint(b) {
        let t = (x - a) / (b - a);
        2.0 * t * t
    } else if x <= b {
        let t = (b - x) / (b - a);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

#[inline]
fn zmf(a: f64, b: f64, x: f64) -> f64 {
    if a >= b {
        return if x <= a.midpoint(b) { 1.0 } else { 0.0 };
    }
    if x <= a {
        1.0
    } else if x <= a.midpoint(b) {
        let t = (x - a) / (b - a);
        1.0 - 2.0 * t * t
    } else if x <= b {
        let t = (b - x) / (b - a);
        2.0 * t * t
    } else {
        0.0
    }
}

impl MembershipFunction {
    /// Build from a MATLAB type name and parameters, checking count and constraints.
    /// `variable` and `term` only label errors.
    pub fn from_matlab(
        mf_type: &str,
        params: &[f64],
        variable: &str,
        term: &str,
    ) -> Result<Self, FuzzyError> {
        let expected = match mf_type {
            "trimf" | "gbellmf" => 3,
            "trapmf" | "gauss2mf" | "dsigmf" | "psigmf" | "pimf" => 4,
            "gaussmf" | "sigmf" | "zmf" | "smf" | "linsmf" | "linzmf" => 2,
            "rectangle" | "spike" | "cosine" | "concave" | "binary" => 2,
            // Any even count: the points' own checks say what is wrong.
            "discrete" => params.len(),
            _ => {
                return Err(FuzzyError::UnknownMembershipFunction {
                    variable: variable.to_string(),
                    term: term.to_string(),
                    mf_type: mf_type.to_string(),
                    expected: MF_TYPES,
                });
            }
        };
        if params.len() != expected {
            return Err(FuzzyError::ParameterCount {
                variable: variable.to_string(),
                term: term.to_string(),
                mf_type: mf_type.to_string(),
                expected,
                found: params.len(),
            });
        }
        let invalid = |reason: &'static str| FuzzyError::InvalidParameters {
            variable: variable.to_string(),
            term: term.to_string(),
            mf_type: mf_type.to_string(),
            params: params.to_vec(),
            reason,
        };
        if params.iter().any(|p| !p.is_finite()) {
            return Err(invalid("every parameter must be finite"));
        }
        Self::from_checked_params(mf_type, params).map_err(invalid)
    }

    /// The membership function of `term` of variable `variable`, whose range is `range`:
    /// fuzzylite's Function terms compiled (reading only their variable's value `x`; see
    /// `docs/fuzzy.md`), any other by [`Self::from_matlab`].
    pub fn of_term(
        term: &crate::system::Term,
        variable: &str,
        range: [f64; 2],
    ) -> Result<Self, FuzzyError> {
        if term.mf_type == "function" {
            crate::function::membership(term, variable, range).map(Self::Function)
        } else {
            Self::from_matlab(&term.mf_type, &term.params, variable, &term.name)
        }
    }

    /// The function of MATLAB type `mf_type` (known, with the right parameter count of finite
    /// values) from `p`, or the constraint `p` breaks.
    fn from_checked_params(mf_type: &str, p: &[f64]) -> Result<Self, &'static str> {
        let mf = match mf_type {
            "trimf" => {
                if !(p[0] <= p[1] && p[1] <= p[2]) {
                    return Err("trimf needs a <= b <= c");
                }
                Self::Triangular {
                    a: p[0],
                    b: p[1],
                    c: p[2],
                }
            }
            "trapmf" => {
                if !(p[0] <= p[1] && p[2] <= p[3]) {
                    return Err("trapmf needs a <= b and c <= d");
                }
                Self::Trapezoidal {
                    a: p[0],
                    b: p[1],
                    c: p[2],
                    d: p[3],
                }
            }
            "gaussmf" => {
                if p[0] == 0.0 {
                    return Err("gaussmf needs sigma != 0");
                }
                Self::Gaussian {
                    sigma: p[0],
                    c: p[1],
                }
            }
            "gauss2mf" => {
                if p[0] == 0.0 || p[2] == 0.0 {
                    return Err("gauss2mf needs sigma1 != 0 and sigma2 != 0");
                }
                Self::Gaussian2 {
                    sigma1: p[0],
                    c1: p[1],
                    sigma2: p[2],
                    c2: p[3],
                }
            }
            "gbellmf" => {
                if p[0] == 0.0 {
                    return Err("gbellmf needs a != 0");
                }
                Self::GeneralizedBell {
                    a: p[0],
                    b: p[1],
                    c: p[2],
                }
            }
            "sigmf" => Self::Sigmoid { a: p[0], c: p[1] },
            "dsigmf" => Self::DifferenceSigmoid {
                a1: p[0],
                c1: p[1],
                a2: p[2],
                c2: p[3],
            },
            "psigmf" => Self::ProductSigmoid {
                a1: p[0],
                c1: p[1],
                a2: p[2],
                c2: p[3],
            },
            "zmf" => Self::ZShaped { a: p[0], b: p[1] },
            "smf" => Self::SShaped { a: p[0], b: p[1] },
            "pimf" => Self::PiShaped {
                a: p[0],
                b: p[1],
                c: p[2],
                d: p[3],
            },
            "linsmf" => {
                if p[0] > p[1] {
                    return Err("linsmf needs a <= b");
                }
                Self::LinearS { a: p[0], b: p[1] }
            }
            "linzmf" => {
                if p[0] > p[1] {
                    return Err("linzmf needs a <= b");
                }
                Self::LinearZ { a: p[0], b: p[1] }
            }
            _ => Self::from_fuzzylite_params(mf_type, p)?,
        };
        Ok(mf)
    }

    /// The fuzzylite-only shapes (two parameters each, finite), or the constraint broken.
    fn from_fuzzylite_params(mf_type: &str, p: &[f64]) -> Result<Self, &'static str> {
        Ok(match mf_type {
            "rectangle" => {
                if p[0] > p[1] {
                    return Err("rectangle needs start <= end");
                }
                Self::Rectangle {
                    start: p[0],
                    end: p[1],
                }
            }
            "spike" => {
                if p[1] == 0.0 {
                    return Err("spike needs width != 0");
                }
                Self::Spike {
                    center: p[0],
                    width: p[1],
                }
            }
            "cosine" => {
                if p[1] <= 0.0 {
                    return Err("cosine needs width > 0");
                }
                Self::Cosine {
                    center: p[0],
                    width: p[1],
                }
            }
            "concave" => Self::Concave {
                inflection: p[0],
                end: p[1],
            },
            "discrete" => Self::Discrete {
                points: crate::discrete::points(p)?,
            },
            "binary" => {
                if p[0] == p[1] {
                    return Err("binary needs direction != start");
                }
                Self::Binary {
                    start: p[0],
                    direction: p[1],
                }
            }
            _ => unreachable!("type names were matched above"),
        })
    }

    /// MATLAB's name of this function.
    pub fn matlab_name(&self) -> &'static str {
        match self {
            Self::Triangular { .. } => "trimf",
            Self::Trapezoidal { .. } => "trapmf",
            Self::Gaussian { .. } => "gaussmf",
            Self::Gaussian2 { .. } => "gauss2mf",
            Self::GeneralizedBell { .. } => "gbellmf",
            Self::Sigmoid { .. } => "sigmf",
            Self::DifferenceSigmoid { .. } => "dsigmf",
            Self::ProductSigmoid { .. } => "psigmf",
            Self::ZShaped { .. } => "zmf",
            Self::SShaped { .. } => "smf",
            Self::PiShaped { .. } => "pimf",
            Self::LinearS { .. } => "linsmf",
            Self::LinearZ { .. } => "linzmf",
            Self::Rectangle { .. } => "rectangle",
            Self::Spike { .. } => "spike",
            Self::Cosine { .. } => "cosine",
            Self::Concave { .. } => "concave",
            Self::Binary { .. } => "binary",
            Self::Discrete { .. } => "discrete",
            Self::Function(_) => "function",
        }
    }

    /// Parameters in MATLAB's order.
    pub fn params(&self) -> Vec<f64> {
        match *self {
            Self::Triangular { a, b, c } | Self::GeneralizedBell { a, b, c } => vec![a, b, c],
            Self::Trapezoidal { a, b, c, d } | Self::PiShaped { a, b, c, d } => vec![a, b, c, d],
            Self::Gaussian { sigma, c } => vec![sigma, c],
            Self::Gaussian2 {
                sigma1,
                c1,
                sigma2,
                c2,
            } => vec![sigma1, c1, sigma2, c2],
            Self::Sigmoid { a, c } => vec![a, c],
            Self::DifferenceSigmoid { a1, c1, a2, c2 }
            | Self::ProductSigmoid { a1, c1, a2, c2 } => {
                vec![a1, c1, a2, c2]
            }
            Self::ZShaped { a, b }
            | Self::SShaped { a, b }
            | Self::LinearS { a, b }
            | Self::LinearZ { a, b } => vec![a, b],
            Self::Rectangle { start, end } => vec![start, end],
            Self::Spike { center, width } | Self::Cosine { center, width } => vec![center, width],
            Self::Concave { inflection, end } => vec![inflection, end],
            Self::Binary { start, direction } => vec![start, direction],
            Self::Discrete { ref points } => points.iter().flat_map(|&(x, y)| [x, y]).collect(),
            Self::Function(_) => Vec::new(),
        }
    }

    /// The parameters of the same shape on an axis stretched by `s` (a power of two, so that
    /// every product is exact): positions and widths are multiplied by `s`, sigmoid slopes
    /// divided by it, `gbellmf`'s exponent kept. Then `f.eval(x) == g.eval(x * s)` for
    /// `g` built from them, bit for bit, as long as nothing overflows or underflows.
    pub(crate) fn scaled_params(&self, s: f64) -> Vec<f64> {
        let mut p = self.params();
        match self {
            Self::GeneralizedBell { .. } => {
                p[0] *= s;
                p[2] *= s;
            }
            Self::Sigmoid { .. } => {
                p[0] /= s;
                p[1] *= s;
            }
            Self::DifferenceSigmoid { .. } | Self::ProductSigmoid { .. } => {
                for (i, v) in p.iter_mut().enumerate() {
                    *v = if i % 2 == 0 { *v / s } else { *v * s };
                }
            }
            // Positions scale, degrees do not.
            Self::Discrete { .. } => p.iter_mut().step_by(2).for_each(|v| *v *= s),
            _ => p.iter_mut().for_each(|v| *v *= s),
        }
        p
    }

    /// Whether every difference of parameters the evaluation divides by is finite (two
    /// parameters near ±1.8e308 of opposite signs are not: their difference overflows and the
    /// ramp between them would come out 0 or NaN).
    pub(crate) fn widths_finite(&self) -> bool {
        let fin = |a: f64, b: f64| (b - a).is_finite();
        // The splines divide by b − a only when a < b (else they are steps).
        let spline = |a: f64, b: f64| a >= b || fin(a, b);
        match *self {
            Self::Triangular { a, b, c } => fin(a, b) && fin(b, c),
            Self::Trapezoidal { a, b, c, d } => fin(a, b) && fin(c, d),
            Self::PiShaped { a, b, c, d } => spline(a, b) && spline(c, d),
            Self::ZShaped { a, b } | Self::SShaped { a, b } => spline(a, b),
            Self::LinearS { a, b } | Self::LinearZ { a, b } => fin(a, b),
            Self::Cosine { center, width } => {
                (center - width).is_finite() && (center + width).is_finite()
            }
            Self::Concave { inflection, end } => fin(inflection, end) && (2.0 * end).is_finite(),
            Self::Discrete { ref points } => crate::discrete::widths_finite(points),
            _ => true,
        }
    }

    /// The closed interval outside which the function is exactly 0, for the shapes that have one
    /// (trimf, trapmf); `None` for the others. Lets an engine skip evaluating terms far
    /// from the input.
    pub fn zero_outside(&self) -> Option<(f64, f64)> {
        match *self {
            Self::Triangular { a, c, .. } => Some((a, c)),
            Self::Trapezoidal { a, d, .. } => Some((a, d)),
            Self::Rectangle { start, end } => Some((start, end)),
            Self::Cosine { center, width } => Some(cosine_support(center, width)),
            Self::Discrete { ref points } => crate::discrete::zero_outside(points),
            _ => None,
        }
    }

    /// Membership degree at `x`.
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Self::Triangular { a, b, c } => {
                if a == b && b == c {
                    if x == a { 1.0 } else { 0.0 }
                } else if a == b {
                    if b <= x && x <= c {
                        (c - x) / (c - b)
                    } else {
                        0.0
                    }
                } else if b == c {
                    if a <= x && x <= b {
                        (x - a) / (b - a)
                    } else {
                        0.0
                    }
                } else {
                    ((x - a) / (b - a)).min((c - x) / (c - b)).max(0.0)
                }
            }
            Self::Trapezoidal { a, b, c, d } => {
                let y1 = if b <= x {
                    1.0
                } else if x < a {
                    0.0
                } else {
                    // a <= x < b, so a != b here.
                    (x - a) / (b - a)
                };
                let y2 = if x <= c {
                    1.0
                } else if d < x {
                    0.0
                } else {
                    (d - x) / (d - c)
                };
                y1.min(y2)
            }
            Self::Gaussian { sigma, c } => {
                let t = (x - c) / sigma;
                (-t * t / 2.0).exp()
            }
            Self::Gaussian2 {
                sigma1,
                c1,
                sigma2,
                c2,
            } => {
                let left = if x >= c1 {
                    1.0
                } else {
                    let t = (x - c1) / sigma1;
                    (-t * t / 2.0).exp()
                };
                let right = if x <= c2 {
                    1.0
                } else {
                    let t = (x - c2) / sigma2;
                    (-t * t / 2.0).exp()
                };
                left * right
            }
            Self::GeneralizedBell { a, b, c } => {
                let t = (x - c) / a;
                let t2 = t * t;
                if t2 == 0.0 && b == 0.0 {
                    0.5
                } else if t2 == 0.0 && b < 0.0 {
                    0.0
                } else {
                    1.0 / (1.0 + t2.powf(b))
                }
            }
            Self::Sigmoid { a, c } => sig(a, c, x),
            Self::DifferenceSigmoid { a1, c1, a2, c2 } => (sig(a1, c1, x) - sig(a2, c2, x)).abs(),
            Self::ProductSigmoid { a1, c1, a2, c2 } => sig(a1, c1, x) * sig(a2, c2, x),
            Self::ZShaped { a, b } => zmf(a, b, x),
            Self::SShaped { a, b } => smf(a, b, x),
            Self::PiShaped { a, b, c, d } => smf(a, b, x) * zmf(c, d, x),
            _ => self.eval_saturating(x),
        }
    }

    /// Membership degree of the saturating ramps and the fuzzylite-only shapes (0 for the
    /// others, which [`Self::eval`] handles).
    #[inline]
    fn eval_saturating(&self, x: f64) -> f64 {
        match *self {
            Self::LinearS { a, b } => {
                if x < a {
                    0.0
                } else if x >= b {
                    1.0
                } else {
                    (x - a) / (b - a)
                }
            }
            Self::LinearZ { a, b } => {
                if x < a {
                    1.0
                } else if x >= b {
                    0.0
                } else {
                    (b - x) / (b - a)
                }
            }
            Self::Rectangle { start, end } => f64::from(start <= x && x <= end),
            Self::Spike { center, width } => (-(10.0 / width * (x - center)).abs()).exp(),
            Self::Cosine { center, width } => {
                let (lo, hi) = cosine_support(center, width);
                if x < lo || x > hi {
                    0.0
                } else {
                    0.5 * (1.0 + (2.0 / width * std::f64::consts::PI * (x - center)).cos())
                }
            }
            Self::Concave { inflection, end } => {
                if inflection <= end && x < end {
                    (end - inflection) / (2.0 * end - inflection - x)
                } else if inflection > end && x > end {
                    (inflection - end) / (inflection - 2.0 * end + x)
                } else {
                    1.0
                }
            }
            Self::Binary { start, direction } => {
                f64::from((direction > start && x >= start) || (direction < start && x <= start))
            }
            Self::Discrete { ref points } => crate::discrete::eval(points, x),
            Self::Function(ref f) => f.eval(x),
            _ => 0.0,
        }
    }

    /// True when the function is piecewise linear between its [`Self::knots`], so that its
    /// integrals can be taken exactly segment by segment.
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self,
            Self::Triangular { .. }
                | Self::Trapezoidal { .. }
                | Self::LinearS { .. }
                | Self::LinearZ { .. }
                | Self::Discrete { .. }
        )
    }

    /// Points where the function is not smooth (kinks, jumps, spline joins) and, for smooth
    /// shapes, points that bound where it changes (peak, ±1 and ±3 widths), so that quadrature
    /// panels resolve narrow features. Between consecutive knots a piecewise-linear function
    /// is linear.
    pub fn knots(&self, out: &mut Vec<f64>) {
        let spread = |out: &mut Vec<f64>, c: f64, w: f64| {
            let w = w.abs();
            out.extend([c - 3.0 * w, c - w, c, c + w, c + 3.0 * w]);
        };
        match *self {
            Self::Gaussian { sigma, c } => spread(out, c, sigma),
            Self::GeneralizedBell { a, c, .. } => spread(out, c, a),
            Self::Gaussian2 {
                sigma1,
                c1,
                sigma2,
                c2,
            } => {
                out.extend([
                    c1 - 3.0 * sigma1.abs(),
                    c1 - sigma1.abs(),
                    c1,
                    c2,
                    c2 + sigma2.abs(),
                    c2 + 3.0 * sigma2.abs(),
                ]);
            }
            // A sigmoid goes from 2% to 98% within ±3.9/|a| of its centre (20% to 80% within ±1.3/|a|).
            Self::Sigmoid { a, c } if a != 0.0 => spread(out, c, 1.3 / a),
            Self::DifferenceSigmoid { a1, c1, a2, c2 }
            | Self::ProductSigmoid { a1, c1, a2, c2 } => {
                if matches!(self, Self::DifferenceSigmoid { .. }) && a1 != a2 {
                    // |sig1 - sig2| has a V-shaped zero where the two arguments are equal.
                    out.push((a1 * c1 - a2 * c2) / (a1 - a2));
                }
                if a1 != 0.0 {
                    spread(out, c1, 1.3 / a1);
                }
                if a2 != 0.0 {
                    spread(out, c2, 1.3 / a2);
                }
            }
            Self::Sigmoid { .. } => {}
            Self::Triangular { a, b, c } => out.extend([a, b, c]),
            Self::Trapezoidal { a, b, c, d } => {
                out.extend([a, b, c, d]);
                if b > c && b > a && d > c {
                    // The rising and falling ramps cross below 1: that corner is a knot too.
                    let (r, f) = (b - a, d - c);
                    out.push((a * f + d * r) / (f + r));
                }
            }
            Self::ZShaped { a, b } | Self::SShaped { a, b } => out.extend([a, a.midpoint(b), b]),
            Self::PiShaped { a, b, c, d } => out.extend([a, a.midpoint(b), b, c, c.midpoint(d), d]),
            Self::LinearS { a, b } | Self::LinearZ { a, b } => out.extend([a, b]),
            Self::Rectangle { start, end } => out.extend([start, end]),
            Self::Spike { center, width } => {
                spread(out, center, width / 10.0);
                out.extend([center - 0.5 * width.abs(), center + 0.5 * width.abs()]);
            }
            Self::Cosine { center, width } => {
                let (lo, hi) = cosine_support(center, width);
                out.extend([lo, center - 0.25 * width, center, center + 0.25 * width, hi]);
            }
            Self::Concave { inflection, end } => {
                // 1/2 at the inflection, 1/3 and 1/5 one and three widths further out.
                let w = end - inflection;
                out.extend([end, inflection, inflection - w, inflection - 3.0 * w]);
            }
            Self::Binary { start, .. } => out.push(start),
            Self::Discrete { ref points } => crate::discrete::knots(points, out),
            Self::Function(ref f) => out.extend_from_slice(f.knots()),
        }
    }

    /// For a piecewise-linear function and an interval `(l, r)` that contains no knot, the
    /// one-sided limits at `l` (from the right) and at `r` (from the left) of the linear piece
    /// covering it. `None` for functions that are not piecewise linear.
    pub fn linear_piece(&self, l: f64, r: f64) -> Option<(f64, f64)> {
        let m = 0.5 * (l + r);
        let ramp_up = |a: f64, b: f64, x: f64| (x - a) / (b - a);
        let ramp_down = |c: f64, d: f64, x: f64| (d - x) / (d - c);
        match *self {
            Self::Triangular { a, b, c } => Some(if m <= a || m >= c {
                (0.0, 0.0)
            } else if m < b {
                (ramp_up(a, b, l), ramp_up(a, b, r))
            } else {
                (ramp_down(b, c, l), ramp_down(b, c, r))
            }),
            Self::Trapezoidal { a, b, c, d } => {
                let rise = |x: f64| {
                    if m >= b {
                        1.0
                    } else if m <= a {
                        0.0
                    } else {
                        ramp_up(a, b, x)
                    }
                };
                let fall = |x: f64| {
                    if m <= c {
                        1.0
                    } else if m >= d {
                        0.0
                    } else {
                        ramp_down(c, d, x)
                    }
                };
                // Without a knot inside, one of the two ramps is the smaller on the whole interval.
                let (r1, f1) = (rise(m), fall(m));
                Some(if r1 <= f1 {
                    (rise(l), rise(r))
                } else {
                    (fall(l), fall(r))
                })
            }
            Self::LinearS { a, b } => Some(if m <= a {
                (0.0, 0.0)
            } else if m >= b {
                (1.0, 1.0)
            } else {
                (ramp_up(a, b, l), ramp_up(a, b, r))
            }),
            Self::LinearZ { a, b } => Some(if m <= a {
                (1.0, 1.0)
            } else if m >= b {
                (0.0, 0.0)
            } else {
                (ramp_down(a, b, l), ramp_down(a, b, r))
            }),
            Self::Discrete { ref points } => Some(crate::discrete::linear_piece(points, l, r)),
            _ => None,
        }
    }
}

/// Where fuzzylite's `Cosine` is not 0: `[c - w/2, c + w/2]`.
#[inline]
fn cosine_support(center: f64, width: f64) -> (f64, f64) {
    (center - 0.5 * width, center + 0.5 * width)
}

/// A Sugeno (zero- or first-order) output function.
#[derive(Debug, Clone, PartialEq)]
pub enum SugenoOutput {
    /// `constant [c]`.
    Constant(f64),
    /// `linear [p1 .. pn c]`: `p · x + c`, one coefficient per input then the constant.
    Linear(Vec<f64>),
}

impl SugenoOutput {
    /// Build from a MATLAB type name (`constant` or `linear`) and parameters.
    pub fn from_matlab(
        mf_type: &str,
        params: &[f64],
        num_inputs: usize,
        variable: &str,
        term: &str,
    ) -> Result<Self, FuzzyError> {
        let expected = match mf_type {
            "constant" => 1,
            "linear" => num_inputs + 1,
            _ => {
                return Err(FuzzyError::UnknownMembershipFunction {
                    variable: variable.to_string(),
                    term: term.to_string(),
                    mf_type: mf_type.to_string(),
                    expected: "constant, linear",
                });
            }
        };
        if params.len() != expected {
            return Err(FuzzyError::ParameterCount {
                variable: variable.to_string(),
                term: term.to_string(),
                mf_type: mf_type.to_string(),
                expected,
                found: params.len(),
            });
        }
        if params.iter().any(|p| !p.is_finite()) {
            return Err(FuzzyError::InvalidParameters {
                variable: variable.to_string(),
                term: term.to_string(),
                mf_type: mf_type.to_string(),
                params: params.to_vec(),
                reason: "every parameter must be finite",
            });
        }
        Ok(if mf_type == "constant" {
            Self::Constant(params[0])
        } else {
            Self::Linear(params.to_vec())
        })
    }

    /// The rule output at inputs `x`.
    #[inline]
    pub fn eval(&self, x: &[f64]) -> f64 {
        match self {
            Self::Constant(c) => *c,
            Self::Linear(p) => {
                let n = p.len() - 1;
                let mut acc = 0.0;
                for (xi, pi) in x.iter().zip(&p[..n]) {
                    acc += xi * pi;
                }
                acc + p[n]
            }
        }
    }
}
