//! What a run is set to, as plain data: how the plant is integrated between samples and the
//! noise on what the controller measures. (Below the closed loop and the plant interface, so
//! both can name them.)

/// How the plant is integrated over one control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with `substeps` equal steps per control period.
    Rk4 {
        /// Steps per control period, at least 1.
        substeps: usize,
    },
    /// Adaptive Dormand–Prince 5(4), landing on every control instant.
    DormandPrince {
        /// Relative tolerance per state component.
        rtol: f64,
        /// Absolute tolerance per state component (rad, m, rad/s, m/s).
        atol: f64,
    },
}

impl Integrator {
    /// The keyword in scenario files (`simulation.integrator`): `"rk4"` or `"dopri5"`.
    pub fn name(&self) -> &'static str {
        match self {
            Integrator::Rk4 { .. } => "rk4",
            Integrator::DormandPrince { .. } => "dopri5",
        }
    }
}

impl Integrator {
    /// Plant steps a run of `periods` control periods takes, when known before it runs (RK4).
    pub fn planned_steps(&self, periods: usize) -> Option<u64> {
        match *self {
            Integrator::Rk4 { substeps } => {
                Some((periods as u64).saturating_mul(substeps.max(1) as u64))
            }
            Integrator::DormandPrince { .. } => None,
        }
    }
}

/// Gaussian noise added to the joint angles and rates the controller sees, independent at each
/// sample and joint, from a seeded generator (the same seed, the same run).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    /// Standard deviation on q, rad.
    pub q: f64,
    /// Standard deviation of independent noise on q̇, rad/s.
    pub qd: f64,
    /// Whether q̇ also carries the angle noise differenced over the period, (n_k − n_{k−1})/dt,
    /// as a rate differenced from the noisy angles does: variance 2σ²/dt², correlated with the
    /// angle's noise and −½ from one sample to the next.
    pub differenced: bool,
    /// Seed of the noise generator.
    pub seed: u64,
}
