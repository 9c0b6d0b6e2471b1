//! T-norms and S-norms with fuzzylite's definitions (exact comparisons where fuzzylite uses
//! its 10⁻⁶ tolerance), on degrees in [0, 1].

/// A triangular norm: fuzzy AND, and implication.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TNorm {
    /// min(a, b).
    Minimum,
    /// a · b.
    AlgebraicProduct,
    /// max(0, a + b − 1).
    BoundedDifference,
    /// min(a, b) if max(a, b) = 1, else 0.
    DrasticProduct,
    /// ab / (2 − (a + b − ab)).
    EinsteinProduct,
    /// ab / (a + b − ab), 0 at a = b = 0.
    HamacherProduct,
    /// min(a, b) if a + b > 1, else 0.
    NilpotentMinimum,
}

/// A triangular conorm: fuzzy OR, and aggregation (with MATLAB's unbounded `sum`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SNorm {
    /// max(a, b).
    Maximum,
    /// a + b − ab.
    AlgebraicSum,
    /// min(1, a + b).
    BoundedSum,
    /// max(a, b) if min(a, b) = 0, else 1.
    DrasticSum,
    /// (a + b) / (1 + ab).
    EinsteinSum,
    /// (a + b − 2ab) / (1 − ab), 1 at a = b = 1.
    HamacherSum,
    /// max(a, b) if a + b < 1, else 1.
    NilpotentMaximum,
    /// (a + b) / max(1, a + b) (on [0, 1] the bounded sum, up to rounding).
    NormalizedSum,
    /// a + b (not a conorm: it leaves [0, 1]).
    UnboundedSum,
}

impl TNorm {
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Minimum => a.min(b),
            Self::AlgebraicProduct => a * b,
            Self::BoundedDifference => (a + b - 1.0).max(0.0),
            Self::DrasticProduct => {
                if a.max(b) == 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
            Self::EinsteinProduct => a * b / (2.0 - (a + b - a * b)),
            Self::HamacherProduct => {
                if a + b == 0.0 {
                    0.0
                } else {
                    a * b / (a + b - a * b)
                }
            }
            Self::NilpotentMinimum => {
                if a + b > 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }
}

impl SNorm {
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Maximum => a.max(b),
            Self::AlgebraicSum => a + b - a * b,
            Self::BoundedSum => (a + b).min(1.0),
            Self::DrasticSum => {
                if a.min(b) == 0.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            Self::EinsteinSum => (a + b) / (1.0 + a * b),
            Self::HamacherSum => {
                if a * b == 1.0 {
                    1.0
                } else {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                }
            }
            Self::NilpotentMaximum => {
                if a + b < 1.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            Self::NormalizedSum => (a + b) / (a + b).max(1.0),
            Self::UnboundedSum => a + b,
        }
    }
}
