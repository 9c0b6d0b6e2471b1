//! Engine options: how output sets are integrated and what happens at the edges.

use std::fmt;
use std::str::FromStr;

use crate::FuzzyError;
use crate::system::Defuzzifier;

/// How Mamdani output sets are defuzzified. Sugeno systems ignore it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Resolution {
    /// No sampling: piecewise-linear aggregates are integrated piece by piece in closed form
    /// (max and sum aggregation of trimf/trapmf/linsmf/linzmf consequents); everything else by
    /// adaptive Gauss–Legendre quadrature split at the terms' knots. See `docs/fuzzy.md`.
    #[default]
    Exact,
    /// N evenly spaced points, both range ends included (MATLAB `evalfis`; N = 101 there).
    Matlab(usize),
    /// N equal cells, the aggregate taken at each cell's midpoint (fuzzylite's sampling).
    Midpoint(usize),
}

/// Largest sample count accepted by `matlab:N` and `midpoint:N`.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Most entries of a table the engine precomputes for one output: exact integration of
/// piecewise-linear terms tabulates every used term on every knot interval (terms × knots),
/// adaptive quadrature keeps up to that many split points. A bigger system is an error
/// ([`FuzzyError::TooLarge`]) that suggests a sampled resolution. The sampled resolutions
/// tabulate their terms up to this size too, and beyond it evaluate the terms at the sample
/// points on each evaluation instead (the same numbers, more slowly).
pub const MAX_TABLE_ENTRIES: usize = 1 << 22;

impl FromStr for Resolution {
    type Err = FuzzyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || FuzzyError::InvalidResolution {
            text: s.to_string(),
        };
        let t = s.trim();
        if t == "exact" {
            return Ok(Self::Exact);
        }
        if t == "matlab" {
            return Ok(Self::Matlab(101));
        }
        let (kind, n) = t.split_once(':').ok_or_else(bad)?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        let r = match kind.trim() {
            "matlab" if n >= 2 => Self::Matlab(n),
            "midpoint" if n >= 1 => Self::Midpoint(n),
            _ => return Err(bad()),
        };
        if n > MAX_SAMPLES {
            return Err(bad());
        }
        Ok(r)
    }
}

impl fmt::Display for Resolution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Exact => f.write_str("exact"),
            Self::Matlab(n) => write!(f, "matlab:{n}"),
            Self::Midpoint(n) => write!(f, "midpoint:{n}"),
        }
    }
}

/// What to do with an input outside its variable's range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutOfRange {
    /// Use the nearest range end (and report the input in [`crate::Evaluation`]).
    #[default]
    Clamp,
    /// Fail the evaluation with [`FuzzyError::InputOutOfRange`].
    Error,
    /// Evaluate the membership functions at the value as given, which is what MATLAB's
    /// `evalfis` does (it only warns). Still reported in [`crate::Evaluation`].
    Unclamped,
}

impl FromStr for OutOfRange {
    type Err = FuzzyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "clamp" => Ok(Self::Clamp),
            "error" => Ok(Self::Error),
            "unclamped" => Ok(Self::Unclamped),
            _ => Err(FuzzyError::InvalidOutOfRange {
                text: s.to_string(),
            }),
        }
    }
}

impl fmt::Display for OutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Clamp => "clamp",
            Self::Error => "error",
            Self::Unclamped => "unclamped",
        })
    }
}

/// Which point of the set where a Mamdani output is maximal `mom`, `som` and `lom` give.
/// MATLAB's and fuzzylite 6's definitions agree on one plateau in a range that does not
/// reach below 0, and differ elsewhere.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Maxima {
    /// MATLAB's `evalfis` (and fuzzylite 7–8's mom): mom is the mean of every maximal x;
    /// som and lom the maximal x of smallest and of largest magnitude (the smaller x of a tie).
    #[default]
    Matlab,
    /// fuzzylite 6 (Debian's, QtFuzzyLite's, and IEC 61131-7's leftmost and rightmost
    /// maximum): mom is the middle of the first maximal plateau, som the smallest maximal x,
    /// lom the largest. Sampled (`midpoint:N`), degrees within fuzzylite's 10⁻⁶ count as
    /// equal, as it compares them. The default for FLL and FCL files.
    Fuzzylite,
}

impl FromStr for Maxima {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "matlab" => Ok(Self::Matlab),
            "fuzzylite" => Ok(Self::Fuzzylite),
            other => Err(format!(
                "expected matlab or fuzzylite (which maximum mom, som and lom take), found {other:?}"
            )),
        }
    }
}

impl fmt::Display for Maxima {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Matlab => "matlab",
            Self::Fuzzylite => "fuzzylite",
        })
    }
}

/// Options fixed when an [`crate::Engine`] is built.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EngineOptions {
    pub resolution: Resolution,
    pub out_of_range: OutOfRange,
    /// Value of output `k` when no rule fires for it or its output set is empty. `None` (and
    /// outputs past the end of the vector) take MATLAB's choice, the middle of the range.
    pub output_defaults: Vec<Option<f64>>,
    /// Per output, what fuzzylite says of it beyond the system (see [`OutputOptions`]);
    /// outputs past the end of the vector take `OutputOptions::default()`.
    pub output_options: Vec<OutputOptions>,
    /// The least firing strength (weight × premise degree) at which a rule fires. `0.0` (the
    /// default, MATLAB's `evalfis`): every rule with a strength above 0 fires. fuzzylite 6
    /// skips rules whose strength is not above 0 by its 10⁻⁶ tolerance, i.e. below
    /// [`FUZZYLITE_FIRING_THRESHOLD`]; set that to reproduce its answers. In [0, 1].
    pub firing_threshold: f64,
    /// Which maximum mom, som and lom take (see [`Maxima`]).
    pub maxima: Maxima,
}

/// What an output does beyond MATLAB's semantics (fuzzylite's output settings).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct OutputOptions {
    /// This output's resolution, in place of [`EngineOptions::resolution`] (fuzzylite gives
    /// each output its own, `Centroid 200` and `Centroid 500` in one engine).
    pub resolution: Option<Resolution>,
    /// This output's defuzzifier, in place of the system's (fuzzylite gives each output its
    /// own). In a Mamdani system, `wtaver`/`wtsum` on an output whose terms are `constant`
    /// or `linear` make it a Takagi-Sugeno output of a hybrid engine, and on an output of
    /// monotonic terms (`linsmf`, `linzmf`, `sigmf`, `smf`, `zmf`, `concave`) a Tsukamoto
    /// output; in a Sugeno system, an output with its own (`wtaver`/`wtsum`) is averaged over
    /// the rules that conclude on it (fuzzylite's way) instead of over every rule (MATLAB's).
    /// See `docs/fuzzy.md`.
    pub defuzzifier: Option<Defuzzifier>,
    /// fuzzylite's `lock-previous`: when nothing can be defuzzified, the output keeps the
    /// last value it had in the [`crate::State`] given to [`crate::Engine::evaluate_with`]
    /// (its default while there is none).
    pub lock_previous: bool,
    /// fuzzylite's `lock-range` of an output: its value (defaults and kept values included)
    /// is clamped to its range.
    pub lock_range: bool,
}

/// fuzzylite 6's firing threshold (its `fuzzylite::macheps()`, 10⁻⁶): a rule fires when its
/// strength is at least this (see [`EngineOptions::firing_threshold`]).
pub const FUZZYLITE_FIRING_THRESHOLD: f64 = 1e-6;

impl EngineOptions {
    /// Set the fallback value of output `index`.
    pub fn with_output_default(mut self, index: usize, value: f64) -> Self {
        if self.output_defaults.len() <= index {
            self.output_defaults.resize(index + 1, None);
        }
        self.output_defaults[index] = Some(value);
        self
    }
}

/// A set of variable indices (inputs or outputs), at most [`crate::MAX_VARIABLES`]. `Copy`.
#[derive(Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct VarSet(u64);

impl VarSet {
    #[inline]
    pub(crate) fn insert(&mut self, i: usize) {
        self.0 |= 1u64 << i;
    }
    /// A set holding `0..n`.
    pub(crate) fn first_n(n: usize) -> Self {
        Self(if n >= 64 { u64::MAX } else { (1u64 << n) - 1 })
    }
    pub fn contains(&self, i: usize) -> bool {
        i < 64 && self.0 & (1u64 << i) != 0
    }
    pub fn is_empty(&self) -> bool {
        self.0 == 0
    }
    pub fn len(&self) -> usize {
        self.0.count_ones() as usize
    }
    pub fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }
    /// The indices in `self` and not in `other`.
    pub fn difference(self, other: Self) -> Self {
        Self(self.0 & !other.0)
    }
    /// Indices in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        let bits = self.0;
        (0..64).filter(move |i| bits & (1u64 << i) != 0)
    }
}

impl fmt::Debug for VarSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_set().entries(self.iter()).finish()
    }
}

/// What happened during one evaluation besides the numbers. Small and `Copy`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Evaluation {
    /// Inputs outside their range: clamped under [`OutOfRange::Clamp`], used as given under
    /// [`OutOfRange::Unclamped`].
    pub out_of_range_inputs: VarSet,
    /// Outputs for which no rule fired (every firing strength zero); they hold their default.
    pub no_rule_fired: VarSet,
    /// Outputs whose rules fired but whose aggregated set has zero area or height; default too.
    pub empty_output_set: VarSet,
    /// Outputs of `no_rule_fired` that are `lock-previous` and held the value they had
    /// before, from the [`crate::State`], instead of their default.
    pub kept_previous: VarSet,
    /// Weighted outputs whose value came out NaN or infinite (a Function term's formula, e.g.
    /// sin(x)/x at 0, where fuzzylite gives NaN); they hold their default.
    pub undefined: VarSet,
}

impl Evaluation {
    /// Outputs that hold their default value instead of a defuzzified (or kept) one.
    pub fn fallback_outputs(&self) -> VarSet {
        self.no_rule_fired
            .union(self.empty_output_set)
            .difference(self.kept_previous)
            .union(self.undefined)
    }
}
