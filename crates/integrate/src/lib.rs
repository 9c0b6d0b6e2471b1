//! Integrators for ẋ = f(t, x) over states of any size: classical RK4 with a fixed step and
//! adaptive Dormand–Prince 5(4).
//!
//! The shape follows argmin's solver/state split: a stepper holds its options and stage buffers,
//! and steps a state it does not own. Stage buffers are allocated once from a template state, so
//! stepping never allocates, whatever the state type.
//!
//! The crate knows nothing of units: `t` and the step are in whatever unit the right-hand side
//! uses (seconds for every plant of spacearm), and the state is a flat vector of `f64`. A
//! state that lives on a manifold (a unit quaternion) is brought back onto it by
//! [`OdeSystem::project`] after each step.
//!
//! ```
//! use spacearm_integrate::{OdeSystem, Rk4};
//!
//! /// ẋ = −x, whose solution from x(0) = 1 is e^(−t).
//! struct Decay;
//! impl OdeSystem<[f64; 1]> for Decay {
//!     type Error = std::convert::Infallible;
//!     fn derivative(&mut self, _t: f64, x: &[f64; 1], dxdt: &mut [f64; 1]) -> Result<(), Self::Error> {
//!         dxdt[0] = -x[0];
//!         Ok(())
//!     }
//! }
//!
//! let mut x = [1.0];
//! Rk4::new(&x).integrate(&mut Decay, 0.0, &mut x, 1.0, 100).unwrap();
//! assert!((x[0] - (-1.0f64).exp()).abs() < 1e-9);
//! ```
#![warn(missing_docs)]

use nalgebra::{DVector, SVector};

/// A state vector an integrator can step: a flat slice of f64 underneath.
///
/// The integrators clone a template state once for their stage buffers and then only read and
/// write through these slices, so every clone of a state must have the same length as the
/// template (true of fixed-size arrays, and of a `Vec` or `DVector` the caller does not resize).
pub trait OdeState: Clone {
    /// The components, in the order the right-hand side reads them.
    fn as_slice(&self) -> &[f64];
    /// The components, writable; the same length and order as [`OdeState::as_slice`].
    fn as_mut_slice(&mut self) -> &mut [f64];
}

impl<const N: usize> OdeState for [f64; N] {
    fn as_slice(&self) -> &[f64] {
        self
    }
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
}

impl OdeState for Vec<f64> {
    fn as_slice(&self) -> &[f64] {
        self
    }
    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }
}

impl<const N: usize> OdeState for SVector<f64, N> {
    fn as_slice(&self) -> &[f64] {
        nalgebra::Matrix::as_slice(self)
    }
    fn as_mut_slice(&mut self) -> &mut [f64] {
        nalgebra::Matrix::as_mut_slice(self)
    }
}

impl OdeState for DVector<f64> {
    fn as_slice(&self) -> &[f64] {
        nalgebra::Matrix::as_slice(self)
    }
    fn as_mut_slice(&mut self) -> &mut [f64] {
        nalgebra::Matrix::as_mut_slice(self)
    }
}

/// A right-hand side ẋ = f(t, x). `&mut self` lets it keep scratch space (e.g. an engine's
/// per-state data); an `Err` stops the integration (e.g. a state that went non-finite).
pub trait OdeSystem<S: OdeState> {
    /// Why the right-hand side could not be evaluated; the integrators pass it through unchanged
    /// ([`Rk4`] as is, [`DormandPrince`] inside [`IntegrateError::System`] with the time).
    type Error;

    /// Write ẋ = f(t, x) into `dxdt` (every component: its previous contents are a stage of the
    /// integrator, not zeros). An `Err` aborts the step; the integrator's state is then left at
    /// the start of that step.
    fn derivative(&mut self, t: f64, x: &S, dxdt: &mut S) -> Result<(), Self::Error>;

    /// Bring a state back onto the manifold it lives on (e.g. rescale a unit quaternion) after
    /// the integrator has moved it off by a step's truncation error. [`Rk4`] calls it after
    /// every step, [`DormandPrince`] on every trial step's result before its last stage is
    /// evaluated there. The default does nothing: states in a vector space need no projection.
    fn project(&mut self, _x: &mut S) {}
}

/// `y = x + c·k`, elementwise over slices of equal length, in one pass.
#[inline]
fn axpy_into(y: &mut [f64], x: &[f64], c: f64, k: &[f64]) {
    for ((yi, xi), ki) in y.iter_mut().zip(x).zip(k) {
        *yi = xi + c * ki;
    }
}

/// Classical fourth-order Runge–Kutta with a fixed step.
#[derive(Debug, Clone)]
pub struct Rk4<S> {
    k1: S,
    k2: S,
    k3: S,
    k4: S,
    tmp: S,
}

impl<S: OdeState> Rk4<S> {
    /// Stage buffers shaped like `template`.
    pub fn new(template: &S) -> Self {
        Rk4 {
            k1: template.clone(),
            k2: template.clone(),
            k3: template.clone(),
            k4: template.clone(),
            tmp: template.clone(),
        }
    }

    /// Advance `x` from `t` to `t + h` in one step (four evaluations of the right-hand side,
    /// then [`OdeSystem::project`]). A negative `h` steps backwards.
    ///
    /// # Errors
    ///
    /// The first error of [`OdeSystem::derivative`]; `x` is then unchanged.
    pub fn step<F: OdeSystem<S>>(
        &mut self,
        sys: &mut F,
        t: f64,
        x: &mut S,
        h: f64,
    ) -> Result<(), F::Error> {
        sys.derivative(t, x, &mut self.k1)?;
        axpy_into(
            self.tmp.as_mut_slice(),
            x.as_slice(),
            0.5 * h,
            self.k1.as_slice(),
        );
        sys.derivative(t + 0.5 * h, &self.tmp, &mut self.k2)?;
        axpy_into(
            self.tmp.as_mut_slice(),
            x.as_slice(),
            0.5 * h,
            self.k2.as_slice(),
        );
        sys.derivative(t + 0.5 * h, &self.tmp, &mut self.k3)?;
        axpy_into(self.tmp.as_mut_slice(), x.as_slice(), h, self.k3.as_slice());
        sys.derivative(t + h, &self.tmp, &mut self.k4)?;
        let (k1, k2, k3, k4) = (
            self.k1.as_slice(),
            self.k2.as_slice(),
            self.k3.as_slice(),
            self.k4.as_slice(),
        );
        let h6 = h / 6.0;
        for ((((xi, a), b), c), d) in x.as_mut_slice().iter_mut().zip(k1).zip(k2).zip(k3).zip(k4) {
            *xi += h6 * (a + 2.0 * b + 2.0 * c + d);
        }
        sys.project(x);
        Ok(())
    }

    /// Advance `x` from `t0` to `t1` in `steps` equal steps of `(t1 − t0) / steps` (a `steps`
    /// of 0 is taken as 1).
    ///
    /// # Errors
    ///
    /// The first error of [`OdeSystem::derivative`]; `x` is then left at the end of the last
    /// step that succeeded.
    pub fn integrate<F: OdeSystem<S>>(
        &mut self,
        sys: &mut F,
        t0: f64,
        x: &mut S,
        t1: f64,
        steps: usize,
    ) -> Result<(), F::Error> {
        let steps = steps.max(1);
        let h = (t1 - t0) / steps as f64;
        for i in 0..steps {
            self.step(sys, t0 + i as f64 * h, x, h)?;
        }
        Ok(())
    }
}

/// Options of the adaptive Dormand–Prince 5(4) integrator. Steps are in the unit of `t`
/// (seconds for spacearm's plants); the tolerances are in the unit of each state component.
///
/// They are not checked: a zero `rtol` and `atol` rejects every step and ends in
/// [`IntegrateError::StepTooSmall`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DormandPrinceOptions {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: f64,
    /// Largest step, also the first step tried when no earlier step is known.
    pub max_step: f64,
    /// Smallest step before the integrator gives up.
    pub min_step: f64,
    /// Most steps (accepted or rejected) per [`DormandPrince::integrate`] call.
    pub max_steps: usize,
}

impl Default for DormandPrinceOptions {
    fn default() -> Self {
        DormandPrinceOptions {
            rtol: 1e-9,
            atol: 1e-12,
            max_step: f64::INFINITY,
            min_step: 1e-14,
            max_steps: 1_000_000,
        }
    }
}

/// Why an adaptive integration stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegrateError<E> {
    /// The right-hand side failed. The state is left where the last accepted step landed.
    #[error("right-hand side failed at t = {t:?}: {source}")]
    System {
        /// The time of the failed evaluation (a stage time, inside the trial step).
        t: f64,
        /// The right-hand side's own error.
        source: E,
    },
    /// The tolerances asked for a step below `min_step`: after a rejection, the reduced step
    /// was smaller than [`DormandPrinceOptions::min_step`]. A right-hand side that turns
    /// non-finite makes every trial error infinite and ends here too. The state is left at `t`.
    #[error("step size {h:?} fell below the minimum at t = {t:?}")]
    StepTooSmall {
        /// Where the last accepted step landed.
        t: f64,
        /// The step that was refused.
        h: f64,
    },
    /// `max_steps` steps (accepted or rejected; `rejected` of them rejected) did not reach the
    /// end; `t` is where the last accepted step landed, and the state is left there.
    #[error(
        "{steps} steps ({rejected} of them rejected) did not reach the end time (stopped at t = {t:?})"
    )]
    TooManySteps {
        /// Where the last accepted step landed.
        t: f64,
        /// The limit reached, [`DormandPrinceOptions::max_steps`].
        steps: usize,
        /// How many of those steps were rejected.
        rejected: usize,
    },
}

/// Counters of one adaptive integration ([`DormandPrince::integrate`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IntegrationStats {
    /// Steps whose error estimate passed the tolerances.
    pub accepted: usize,
    /// Steps retried with a smaller step.
    pub rejected: usize,
    /// Evaluations of the right-hand side: one at the start, six per trial step (the seventh
    /// stage of an accepted step is the next step's first).
    pub evaluations: usize,
}

// Dormand–Prince 5(4) tableau (Dormand & Prince 1980; Hairer, Nørsett & Wanner, Table 5.2).
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A2: [f64; 1] = [1.0 / 5.0];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
const A6: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
/// Fifth-order weights (also row 7 of A: the method is first-same-as-last).
const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// Fifth-order minus fourth-order weights: the local error estimate.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Adaptive Dormand–Prince 5(4) with error control per component,
/// `|err_i| ≤ atol + rtol·max(|x_i|, |x_new_i|)` in the RMS norm.
#[derive(Debug, Clone)]
pub struct DormandPrince<S> {
    /// The tolerances and step bounds; read at the start of every [`DormandPrince::integrate`]
    /// call, so they may be changed between calls.
    pub options: DormandPrinceOptions,
    k: [S; 7],
    tmp: S,
    x_new: S,
    /// Step to try next; carried across calls so that consecutive control periods start warm.
    h_next: Option<f64>,
}

impl<S: OdeState> DormandPrince<S> {
    /// An integrator whose stage buffers are shaped like `template`, with no step history (the
    /// first call picks its first step by Hairer's heuristic).
    pub fn new(template: &S, options: DormandPrinceOptions) -> Self {
        DormandPrince {
            options,
            k: std::array::from_fn(|_| template.clone()),
            tmp: template.clone(),
            x_new: template.clone(),
            h_next: None,
        }
    }

    /// Forget the step-size history (e.g. when the right-hand side jumps).
    pub fn reset(&mut self) {
        self.h_next = None;
    }

    /// Advance `x` from `t0` to exactly `t1` with adaptive steps.
    ///
    /// The first stage is evaluated afresh at `t0`, so the right-hand side may change between
    /// calls (a zero-order-hold torque, say) without corrupting the first-same-as-last reuse.
    /// The last step planned is kept for the next call (see [`DormandPrince::reset`]). A span
    /// `t1 ≤ t0` does nothing and returns zero counters.
    ///
    /// # Errors
    ///
    /// [`IntegrateError::System`] when the right-hand side fails, [`IntegrateError::StepTooSmall`]
    /// when the tolerances cannot be met above `min_step`, [`IntegrateError::TooManySteps`] when
    /// `max_steps` trial steps do not reach `t1`. In every case `x` holds the state at the last
    /// accepted step.
    pub fn integrate<F: OdeSystem<S>>(
        &mut self,
        sys: &mut F,
        t0: f64,
        x: &mut S,
        t1: f64,
    ) -> Result<IntegrationStats, IntegrateError<F::Error>> {
        let mut stats = IntegrationStats::default();
        let span = t1 - t0;
        if span <= 0.0 {
            return Ok(stats);
        }
        let opts = self.options;
        let mut t = t0;
        sys.derivative(t, x, &mut self.k[0])
            .map_err(|source| IntegrateError::System { t, source })?;
        stats.evaluations += 1;
        let mut h = self
            .h_next
            .unwrap_or_else(|| self.initial_step(x, span))
            .min(opts.max_step);
        while t < t1 {
            if stats.accepted + stats.rejected >= opts.max_steps {
                return Err(IntegrateError::TooManySteps {
                    t,
                    steps: opts.max_steps,
                    rejected: stats.rejected,
                });
            }
            // Land exactly on t1 without leaving a sliver step behind.
            let remaining = t1 - t;
            let last = h >= remaining * (1.0 - 1e-12);
            let h_try = if last { remaining } else { h.min(remaining) };
            let err = self
                .attempt(sys, t, x, h_try)
                .map_err(|(t, source)| IntegrateError::System { t, source })?;
            stats.evaluations += 6;
            // Standard controller: safety 0.9, growth bounded to [0.2, 5].
            let factor = if err == 0.0 {
                5.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
            };
            if err <= 1.0 {
                t = if last { t1 } else { t + h_try };
                x.as_mut_slice().copy_from_slice(self.x_new.as_slice());
                // First same as last: stage 7 is f(t + h, x_new).
                self.k.swap(0, 6);
                stats.accepted += 1;
                let grown = (h_try * factor).min(opts.max_step);
                // A step clipped to land on t1 says nothing against the longer step planned.
                h = if h_try < h { grown.max(h) } else { grown };
            } else {
                stats.rejected += 1;
                h = h_try * factor.min(1.0);
                if h < opts.min_step {
                    return Err(IntegrateError::StepTooSmall { t, h });
                }
            }
        }
        self.h_next = Some(h);
        Ok(stats)
    }

    /// One trial step from (t, x) with step h; stages in `self.k`, result in `self.x_new`.
    /// Returns the scaled RMS error (accept when ≤ 1).
    fn attempt<F: OdeSystem<S>>(
        &mut self,
        sys: &mut F,
        t: f64,
        x: &S,
        h: f64,
    ) -> Result<f64, (f64, F::Error)> {
        let rows: [&[f64]; 5] = [&A2, &A3, &A4, &A5, &A6];
        for (stage, row) in rows.iter().enumerate() {
            let s = stage + 1;
            {
                let (done, _) = self.k.split_at(s);
                let y = self.tmp.as_mut_slice();
                y.copy_from_slice(x.as_slice());
                for (a, k) in row.iter().zip(done) {
                    for (yi, ki) in y.iter_mut().zip(k.as_slice()) {
                        *yi += h * a * ki;
                    }
                }
            }
            let ts = t + C[s] * h;
            sys.derivative(ts, &self.tmp, &mut self.k[s])
                .map_err(|e| (ts, e))?;
        }
        {
            let y = self.x_new.as_mut_slice();
            y.copy_from_slice(x.as_slice());
            for (b, k) in B.iter().zip(&self.k[..6]) {
                if *b != 0.0 {
                    for (yi, ki) in y.iter_mut().zip(k.as_slice()) {
                        *yi += h * b * ki;
                    }
                }
            }
        }
        sys.project(&mut self.x_new);
        let ts = t + h;
        sys.derivative(ts, &self.x_new, &mut self.k[6])
            .map_err(|e| (ts, e))?;
        let opts = self.options;
        let n = x.as_slice().len().max(1);
        let mut sum = 0.0;
        for i in 0..x.as_slice().len() {
            let mut e = 0.0;
            for (j, ej) in E.iter().enumerate() {
                e += ej * self.k[j].as_slice()[i];
            }
            e *= h;
            let scale =
                opts.atol + opts.rtol * x.as_slice()[i].abs().max(self.x_new.as_slice()[i].abs());
            sum += (e / scale) * (e / scale);
        }
        let err = (sum / n as f64).sqrt();
        Ok(if err.is_finite() { err } else { f64::INFINITY })
    }

    /// Hairer's starting-step heuristic, bounded by the span and the maximum step.
    fn initial_step(&self, x: &S, span: f64) -> f64 {
        let opts = self.options;
        let (mut d0, mut d1) = (0.0, 0.0);
        for (xi, fi) in x.as_slice().iter().zip(self.k[0].as_slice()) {
            let sc = opts.atol + opts.rtol * xi.abs();
            d0 += (xi / sc).powi(2);
            d1 += (fi / sc).powi(2);
        }
        let h = if d0 < 1e-10 || d1 < 1e-10 {
            1e-6
        } else {
            0.01 * (d0 / d1).sqrt()
        };
        h.min(span).min(opts.max_step).max(opts.min_step)
    }
}
