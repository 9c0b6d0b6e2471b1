//! Active disturbance rejection control (ADRC), one loop per joint, model-free: each joint is
//! taken as q̈ = b₀·τ + f, where f lumps everything unknown (gravity, coupling, the base's
//! reaction, b₀'s own error). An extended state observer (ESO) estimates z ≈ (q, q̇, f) from the
//! measured angle alone,
//!
//! ```text
//! ż₁ = z₂ − β₁·g₁(e),  ż₂ = z₃ − β₂·g₂(e) + b₀·τ,  ż₃ = −β₃·g₃(e),   e = z₁ − q,
//! ```
//!
//! with the bandwidth parametrisation β₁ = 3ω_o, β₂ = 3ω_o², β₃ = ω_o³ (all observer poles at
//! −ω_o) and gᵢ(e) = e (linear) or Han's fal(e, αᵢ, δ) with α = (1, ½, ¼) (nonlinear gains). The
//! control cancels the estimate and places the tracking poles at −ω_c:
//!
//! ```text
//! τ = (q̈_d + 2ω_c (q̇_d − z₂) + ω_c² (q_d − z₁) − z₃) / b₀.
//! ```
//!
//! Between samples the observer is integrated with the torque held and the measured angle
//! interpolated linearly between the two samples (RK4, steps short against 1/ω_o).

use crate::controller::{Command, Controller, Measurement, Signals};
use crate::error::SimError;

/// Han's fal: linear within ±δ, |e|^α·sign(e) beyond (continuous at ±δ).
pub fn fal(e: f64, alpha: f64, delta: f64) -> f64 {
    if e.abs() <= delta {
        e / delta.powf(1.0 - alpha)
    } else {
        e.abs().powf(alpha) * e.signum()
    }
}

/// Nonlinear observer gains: the width δ of fal's linear zone, rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FalGains {
    pub delta: f64,
}

/// ADRC parameters, per joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Adrc {
    /// Nominal input gain b₀ = 1 / (nominal inertia the joint sees), 1/(kg·m²).
    pub b0: Vec<f64>,
    /// Observer bandwidth ω_o, rad/s.
    pub observer_bandwidth: Vec<f64>,
    /// Controller (tracking) bandwidth ω_c, rad/s.
    pub controller_bandwidth: Vec<f64>,
    /// `None`: the linear ESO; `Some`: fal gains.
    pub fal: Option<FalGains>,
}

/// The observer of every joint, the previous sample's measurement and command.
#[derive(Debug, Clone)]
pub struct AdrcState {
    /// (z₁, z₂, z₃) per joint.
    pub z: Vec<[f64; 3]>,
    previous_q: Vec<f64>,
    previous_tau: Vec<f64>,
    previous_qd_des: Vec<f64>,
    started: bool,
}

impl Adrc {
    fn observer_rates(&self, j: usize, z: [f64; 3], q: f64, tau: f64) -> [f64; 3] {
        let w = self.observer_bandwidth[j];
        let e = z[0] - q;
        let g = |alpha: f64| match self.fal {
            None => e,
            Some(f) => fal(e, alpha, f.delta),
        };
        [
            z[1] - 3.0 * w * g(1.0),
            z[2] - 3.0 * w * w * g(0.5) + self.b0[j] * tau,
            -w * w * w * g(0.25),
        ]
    }

    /// Integrate joint `j`'s observer over one period of length `dt`, the torque held and the
    /// angle going linearly from `q0` to `q1`.
    fn propagate(&self, j: usize, z: &mut [f64; 3], (q0, q1): (f64, f64), tau: f64, dt: f64) {
        // RK4 is stable for h·ω below 2.78; 0.5 keeps it accurate as well. Inside its zone fal
        // multiplies the gains by δ^(α−1): β₂ by δ^(−1/2), β₃ by δ^(−3/4), as a linear
        // observer of bandwidth ω_o δ^(−1/4) has, so that is the speed to resolve.
        let speed = match self.fal {
            Some(f) if f.delta < 1.0 => self.observer_bandwidth[j] * f.delta.powf(-0.25),
            _ => self.observer_bandwidth[j],
        };
        let steps = ((speed * dt / 0.5).ceil() as usize).max(1);
        let h = dt / steps as f64;
        let q_at = |s: f64| q0 + (q1 - q0) * (s / dt);
        for i in 0..steps {
            let s = i as f64 * h;
            let add = |z: [f64; 3], k: [f64; 3], c: f64| {
                [z[0] + c * k[0], z[1] + c * k[1], z[2] + c * k[2]]
            };
            let k1 = self.observer_rates(j, *z, q_at(s), tau);
            let k2 = self.observer_rates(j, add(*z, k1, h / 2.0), q_at(s + h / 2.0), tau);
            let k3 = self.observer_rates(j, add(*z, k2, h / 2.0), q_at(s + h / 2.0), tau);
            let k4 = self.observer_rates(j, add(*z, k3, h), q_at(s + h), tau);
            for n in 0..3 {
                z[n] += h / 6.0 * (k1[n] + 2.0 * k2[n] + 2.0 * k3[n] + k4[n]);
            }
        }
    }
}

/// The ADRC publishes its estimate of the total disturbance f per joint, rad/s².
const SIGNALS: &[&str] = &["disturbance"];

impl Controller for Adrc {
    type State = AdrcState;

    fn new_state(&self) -> AdrcState {
        let n = self.b0.len();
        AdrcState {
            z: vec![[0.0; 3]; n],
            previous_q: vec![0.0; n],
            previous_tau: vec![0.0; n],
            previous_qd_des: vec![0.0; n],
            started: false,
        }
    }

    fn signals(&self) -> Signals {
        Signals {
            per_joint: SIGNALS,
            scalar: &[],
        }
    }

    fn update(
        &self,
        s: &mut AdrcState,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError> {
        for j in 0..self.b0.len() {
            let qdd_des = if s.started {
                self.propagate(
                    j,
                    &mut s.z[j],
                    (s.previous_q[j], m.q[j]),
                    s.previous_tau[j],
                    m.dt,
                );
                (m.qd_des[j] - s.previous_qd_des[j]) / m.dt
            } else {
                // The observer starts where the arm is, at rest with respect to its estimate.
                s.z[j] = [m.q[j], m.qd[j], 0.0];
                0.0
            };
            let [z1, z2, z3] = s.z[j];
            let wc = self.controller_bandwidth[j];
            let u0 = qdd_des + 2.0 * wc * (m.qd_des[j] - z2) + wc * wc * (m.q_des[j] - z1);
            out.tau[j] = (u0 - z3) / self.b0[j];
            out.set(0, j, z3);
            s.previous_q[j] = m.q[j];
            s.previous_tau[j] = out.tau[j];
            s.previous_qd_des[j] = m.qd_des[j];
        }
        s.started = true;
        Ok(())
    }

    fn applied(&self, s: &mut AdrcState, tau: &[f64]) {
        s.previous_tau.copy_from_slice(tau);
    }
}
