//! CMA-ES, the covariance matrix adaptation evolution strategy (Hansen's (μ/μ_w, λ) form with
//! rank-one and rank-μ updates and cumulative step-size adaptation), with IPOP restarts that
//! double the population. A global, derivative-free search: where Nelder–Mead follows one
//! valley from its start, CMA-ES samples a population, so it can leave a poor basin. The box is
//! handled by the same change of variables as [`super::NelderMead`]; failed evaluations
//! (infinite cost) rank last. The points of a generation are evaluated in parallel.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rayon::prelude::*;

use super::Bounds;
use spacearm_sim::rng::Rng;

/// CMA-ES settings.
#[derive(Debug, Clone, PartialEq)]
pub struct CmaEs {
    /// Seed of the sampling: the same seed, the same search.
    pub seed: u64,
    /// Initial step size in the free coordinates (where a box's full width is π).
    pub sigma: f64,
    /// Population of the first run; 0: 4 + ⌊3 ln n⌋.
    pub population: usize,
    /// Most evaluations over all runs.
    pub max_evaluations: usize,
    /// Restarts (each doubling the population) after a run stops before the budget is spent.
    pub max_restarts: usize,
    /// A run stops when the spread of its generation's values falls below this.
    pub value_tolerance: f64,
    /// A run stops when every step σ·√C_ii falls below this (free coordinates).
    pub step_tolerance: f64,
}

impl Default for CmaEs {
    fn default() -> Self {
        CmaEs {
            seed: 1,
            sigma: 0.3,
            population: 0,
            max_evaluations: 2000,
            max_restarts: 4,
            value_tolerance: 1e-12,
            step_tolerance: 1e-10,
        }
    }
}

/// Why a CMA-ES search ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CmaStop {
    /// The evaluation budget was spent.
    MaxEvaluations,
    /// The last run converged (value or step tolerance) and no restart was left.
    Converged,
}

/// One generation, for a history: run (restart) index, generation, evaluations so far, the best
/// point and value so far.
#[derive(Debug, Clone)]
pub struct Generation<'a> {
    /// Which run this generation belongs to: 1 for the first, 2 after the first restart, …
    pub run: usize,
    /// Generations done in this run (1 after its first).
    pub generation: usize,
    /// Cost evaluations so far, over every run, the start point included.
    pub evaluations: usize,
    /// The best point evaluated so far, over every run.
    pub best: &'a [f64],
    /// Its cost (NaN costs counted as `+∞`).
    pub best_value: f64,
}

/// The result: the best point evaluated (in the box) and why the search stopped.
#[derive(Debug, Clone)]
pub struct CmaOutcome {
    /// The best point evaluated, in the box.
    pub x: Vec<f64>,
    /// Its cost (`+∞` when every evaluation failed).
    pub value: f64,
    /// Why the search ended.
    pub stop: CmaStop,
    /// Cost evaluations, the start point included; at most `max_evaluations`.
    pub evaluations: usize,
    /// Runs made: 1 plus the restarts.
    pub runs: usize,
}

/// The running distribution of one CMA-ES run.
struct Strategy {
    n: usize,
    lambda: usize,
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c1: f64,
    c_mu: f64,
    chi_n: f64,
    mean: DVector<f64>,
    sigma: f64,
    cov: DMatrix<f64>,
    p_sigma: DVector<f64>,
    p_c: DVector<f64>,
    /// Eigen decomposition of `cov`: B (columns) and D (square roots of the eigenvalues).
    b: DMatrix<f64>,
    d: DVector<f64>,
    generation: usize,
}

impl Strategy {
    fn new(mean: DVector<f64>, sigma: f64, lambda: usize) -> Self {
        let n = mean.len();
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (0..mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - ((i + 1) as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let c1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        Strategy {
            n,
            lambda,
            mu_eff,
            c_sigma,
            d_sigma: 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma,
            c_c: (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf),
            c1,
            c_mu: (1.0 - c1)
                .min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff)),
            chi_n: nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf)),
            weights,
            mean,
            sigma,
            cov: DMatrix::identity(n, n),
            p_sigma: DVector::zeros(n),
            p_c: DVector::zeros(n),
            b: DMatrix::identity(n, n),
            d: DVector::from_element(n, 1.0),
            generation: 0,
        }
    }

    /// λ samples y = B D z of N(0, C), to be placed at mean + σ y.
    fn sample(&self, rng: &mut Rng) -> Vec<DVector<f64>> {
        (0..self.lambda)
            .map(|_| {
                let z = DVector::from_fn(self.n, |_, _| rng.normal());
                &self.b * self.d.component_mul(&z)
            })
            .collect()
    }

    /// Move the distribution towards the best μ samples (`ys` sorted best first).
    fn update(&mut self, ys: &[DVector<f64>]) {
        let step: DVector<f64> = ys
            .iter()
            .zip(&self.weights)
            .fold(DVector::zeros(self.n), |acc, (y, w)| acc + y * *w);
        self.mean += &step * self.sigma;
        // C^{-1/2} step = B D⁻¹ Bᵀ step.
        let whitened = &self.b * (self.b.transpose() * &step).component_div(&self.d);
        let cs = self.c_sigma;
        self.p_sigma =
            &self.p_sigma * (1.0 - cs) + whitened * (cs * (2.0 - cs) * self.mu_eff).sqrt();
        self.generation += 1;
        let norm = self.p_sigma.norm();
        let decay = (1.0 - (1.0 - cs).powi(2 * self.generation as i32)).sqrt();
        let h_sigma = norm / decay < (1.4 + 2.0 / (self.n as f64 + 1.0)) * self.chi_n;
        let cc = self.c_c;
        let h = if h_sigma { 1.0 } else { 0.0 };
        self.p_c = &self.p_c * (1.0 - cc) + &step * (h * (cc * (2.0 - cc) * self.mu_eff).sqrt());
        let rank_mu = ys
            .iter()
            .zip(&self.weights)
            .fold(DMatrix::zeros(self.n, self.n), |acc, (y, w)| {
                acc + y * y.transpose() * *w
            });
        let (c1, cmu) = (self.c1, self.c_mu);
        let keep = 1.0 - c1 - cmu + (1.0 - h) * c1 * cc * (2.0 - cc);
        self.cov = &self.cov * keep + &self.p_c * self.p_c.transpose() * c1 + rank_mu * cmu;
        self.sigma *= ((cs / self.d_sigma) * (norm / self.chi_n - 1.0)).exp();
        self.decompose();
    }

    fn decompose(&mut self) {
        // Symmetric by construction; keep it exactly so against rounding.
        let sym = (&self.cov + self.cov.transpose()) * 0.5;
        let eig = SymmetricEigen::new(sym.clone());
        self.cov = sym;
        self.b = eig.eigenvectors;
        self.d = eig.eigenvalues.map(|v| v.max(1e-300).sqrt());
    }

    fn largest_step(&self) -> f64 {
        (0..self.n)
            .map(|i| self.sigma * self.cov[(i, i)].sqrt())
            .fold(0.0, f64::max)
    }
}

fn ranked(v: f64) -> f64 {
    if v.is_nan() { f64::INFINITY } else { v }
}

impl CmaEs {
    /// The population λ of the first run in `n` dimensions: [`CmaEs::population`] if given (at
    /// least 2), else Hansen's default 4 + ⌊3 ln n⌋. Each restart doubles it.
    pub fn first_population(&self, n: usize) -> usize {
        if self.population > 0 {
            self.population.max(2)
        } else {
            4 + (3.0 * (n.max(1) as f64).ln()).floor() as usize
        }
    }

    /// Minimise `f` over the box from `x0` (`bounds.dim()` values), calling `observe` after
    /// every generation. The outcome is the best point evaluated, `x0` (clamped into the box)
    /// included. `f` is called from several threads at once (a generation in parallel); the
    /// search is the same for the same seed whatever the number of threads.
    pub fn minimize(
        &self,
        f: impl Fn(&[f64]) -> f64 + Sync,
        bounds: &Bounds,
        x0: &[f64],
        mut observe: impl FnMut(&Generation),
    ) -> CmaOutcome {
        let n = bounds.dim();
        let mut rng = Rng::new(self.seed);
        let mut start = x0.to_vec();
        bounds.clamp(&mut start);
        let mut best = (start.clone(), ranked(f(&start)));
        let mut evaluations = 1;
        let mut lambda = self.first_population(n);
        let mut runs = 0;
        let stop = loop {
            // The first run starts from x0; each restart from a point drawn uniformly over the
            // box, with a doubled population (IPOP): a global search, not a local refinement.
            let mean: Vec<f64> = if runs == 0 {
                bounds.from_box(&start)
            } else {
                (0..n)
                    .map(|_| (rng.uniform() - 0.5) * std::f64::consts::PI)
                    .collect()
            };
            let mut s = Strategy::new(DVector::from_vec(mean), self.sigma, lambda);
            runs += 1;
            loop {
                if evaluations + s.lambda > self.max_evaluations {
                    break;
                }
                let ys = s.sample(&mut rng);
                let points: Vec<Vec<f64>> = ys
                    .iter()
                    .map(|y| bounds.to_box((&s.mean + y * s.sigma).as_slice()))
                    .collect();
                let values: Vec<f64> = points.par_iter().map(|x| ranked(f(x))).collect();
                evaluations += points.len();
                let mut order: Vec<usize> = (0..points.len()).collect();
                order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
                if values[order[0]] < best.1 {
                    best = (points[order[0]].clone(), values[order[0]]);
                }
                let spread = values[order[order.len() - 1]] - values[order[0]];
                let sorted: Vec<DVector<f64>> = order.iter().map(|&i| ys[i].clone()).collect();
                s.update(&sorted);
                observe(&Generation {
                    run: runs,
                    generation: s.generation,
                    evaluations,
                    best: &best.0,
                    best_value: best.1,
                });
                if spread.is_finite() && spread < self.value_tolerance
                    || s.largest_step() < self.step_tolerance
                {
                    break;
                }
            }
            if evaluations + lambda * 2 > self.max_evaluations {
                break CmaStop::MaxEvaluations;
            }
            if runs > self.max_restarts {
                break CmaStop::Converged;
            }
            lambda *= 2;
        };
        CmaOutcome {
            x: best.0,
            value: best.1,
            stop,
            evaluations,
            runs,
        }
    }
}
