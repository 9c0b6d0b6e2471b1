//! The one error type of the simulation crate.

use thiserror::Error;

/// Everything that can go wrong building or running a simulation. Each message is one line
/// that names what was wrong (a key, an input, a case) and what was expected.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A scenario or model value is out of its domain; `key` is its path in the file.
    #[error("{key}: {reason}")]
    Invalid {
        /// The dotted key (`simulation.dt`, `plant.arm.links[1].mass`).
        key: String,
        /// What was given and what was expected.
        reason: String,
    },
    /// An input of a run is out of its domain. Domain code says which input; the scenario
    /// layer turns this into [`SimError::Invalid`] with the key of the file that set it.
    #[error("{input}: {reason}")]
    Input {
        /// Which input.
        input: Input,
        /// What was wrong with it.
        reason: String,
    },
    /// The model rejected a computation (e.g. an unreachable IK target).
    #[error(transparent)]
    Model(#[from] spacearm_planar::ModelError),
    /// The spatial engine rejected a model or a computation (a URDF error names its file,
    /// line and element).
    #[error(transparent)]
    Spatial(#[from] spacearm_spatial::SpatialError),
    /// The fuzzy engine failed (e.g. an input out of range under the `error` policy).
    #[error("fuzzy engine: {0}")]
    Fuzzy(String),
    /// The closed loop could not continue: a state or torque went non-finite or beyond its
    /// physical bound (see [`crate::closed_loop::MAX_RATE`]), or the integrator failed.
    #[error("simulation stopped at t = {t:?} s: {reason}")]
    Diverged {
        /// Simulation time of the failure, s.
        t: f64,
        /// What went wrong, with the offending value.
        reason: String,
    },
    /// An error in the named case (of a set of cases run together).
    #[error("case {name}: {source}")]
    Case {
        /// The case's name.
        name: String,
        /// Its error.
        source: Box<SimError>,
    },
    /// The run used up the integration work it may do (see
    /// [`crate::closed_loop::WorkLimit`]) without a sign of divergence.
    #[error("simulation stopped at t = {t:?} s: {reason}")]
    WorkLimit {
        /// Simulation time at which the run stopped, s.
        t: f64,
        /// The work done and the limit.
        reason: String,
    },
}

/// The inputs of a run that domain code judges (see [`SimError::Input`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Input {
    /// The starting state [q; q̇].
    InitialState,
    /// The ground-to-orbit release.
    Release,
    /// The integration work asked for (steps per period × periods).
    Work,
    /// The fuzzy system of a fuzzy PID.
    FuzzySystem,
    /// The task-space path (e.g. a point out of reach).
    Path,
    /// The ground gravity model of a controller (e.g. handed the scratch of another model).
    GravityModel,
}

impl std::fmt::Display for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Input::InitialState => "initial state",
            Input::Release => "release",
            Input::Work => "integration work",
            Input::FuzzySystem => "fuzzy system",
            Input::Path => "trajectory",
            Input::GravityModel => "gravity model",
        })
    }
}

/// A measured number for a message: four significant digits (a message names a magnitude; the
/// record keeps the exact value).
pub(crate) fn short(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || !v.is_finite() {
        // No magnitude to take digits from (log10 of 0 is −∞).
        return format!("{v:?}").trim_end_matches(".0").to_string();
    }
    if (1e-2..1e5).contains(&a) {
        // Decimals for four significant digits: |v| < 1e5 keeps the exponent small.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let decimals = (3.0 - a.log10().floor()).max(0.0) as usize;
        let s = format!("{v:.decimals$}");
        // Trailing zeros are dropped after a decimal point only: 22180 stays 22180.
        if !s.contains('.') {
            return s;
        }
        let s = s.trim_end_matches('0');
        s.strip_suffix('.').unwrap_or(s).to_string()
    } else {
        format!("{v:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::short;

    /// A magnitude keeps its order: four significant digits, never a zero of the integer part
    /// dropped (22180 was shown as 2218, "beyond 1e4" while it was beyond it).
    #[test]
    fn short_numbers_keep_their_magnitude() {
        for (v, shown) in [
            (22180.0, "22180"),
            (10000.0, "10000"),
            (2218.4, "2218"),
            (1.5, "1.5"),
            (0.012_345, "0.01235"),
            (-300.0, "-300"),
            (0.0, "0"),
            (f64::INFINITY, "inf"),
            (123_456.0, "1.235e5"),
        ] {
            assert_eq!(short(v), shown, "{v}");
            let back: f64 = short(v).parse().unwrap();
            assert!(
                back == v || (back - v).abs() <= 5e-4 * v.abs(),
                "{v}: {back}"
            );
        }
    }
}
