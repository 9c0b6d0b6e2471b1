//! What every solver of this crate is to a caller: minimise a cost over a box from a start,
//! reporting each iteration to one observer (a history, a progress line), and say how it
//! ended. Nelder–Mead and CMA-ES implement it; a tuning session runs either through it.

use super::{Bounds, CmaEs, CmaStop, Generation, NelderMead, Simplex, Stop};

/// The best so far after one iteration (a Nelder–Mead step, a CMA-ES generation).
#[derive(Debug, Clone, Copy)]
pub struct Progress<'a> {
    /// Iterations (or generations) done.
    pub iteration: usize,
    /// Cost evaluations so far.
    pub evaluations: usize,
    /// The best point evaluated so far.
    pub best: &'a [f64],
    /// Its cost (NaN counted as `+∞`).
    pub best_value: f64,
}

/// What a search found: its best point evaluated, how it stopped, and its effort.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// The best point evaluated, in the box.
    pub x: Vec<f64>,
    /// Its cost.
    pub value: f64,
    /// Why it stopped, in words (`converged`, `iteration limit`, `evaluation limit`).
    pub stop: &'static str,
    /// Iterations (Nelder–Mead steps, CMA-ES generations) done.
    pub iterations: usize,
    /// Cost evaluations done.
    pub evaluations: usize,
    /// How many times a converged run began again, where the solver reports it (CMA-ES;
    /// Nelder–Mead restarts too but does not count them: `None`).
    pub restarts: Option<usize>,
}

/// A minimiser of a cost over a box. The cost may be called from several threads at once.
pub trait Solver {
    /// The solver's name, as a scenario or a command names it.
    fn name(&self) -> &'static str;
    /// Iterations it takes at most with `dims` parameters (for a progress bar).
    fn planned_iterations(&self, dims: usize) -> usize;
    /// Minimise `f` over `bounds` from `x0` (`bounds.dim()` values), calling `observe` after
    /// every iteration; returns the best point evaluated, the start included.
    fn minimize(
        &self,
        f: &(dyn Fn(&[f64]) -> f64 + Sync),
        bounds: &Bounds,
        x0: &[f64],
        observe: &mut dyn FnMut(&Progress),
    ) -> Found;
}

/// Why a search cannot start: the start point's size against the box's.
pub fn check_start(bounds: &Bounds, x0: &[f64]) -> Result<(), String> {
    if x0.len() == bounds.dim() {
        Ok(())
    } else {
        Err(format!(
            "the start point has {} values, the box {} dimensions",
            x0.len(),
            bounds.dim()
        ))
    }
}

/// The outcome of a search that could not start: nothing evaluated, the start kept.
fn not_started(x0: &[f64]) -> Found {
    Found {
        x: x0.to_vec(),
        value: f64::INFINITY,
        stop: "the start point does not fit the box",
        iterations: 0,
        evaluations: 0,
        restarts: None,
    }
}

impl Solver for NelderMead {
    fn name(&self) -> &'static str {
        "nelder-mead"
    }

    fn planned_iterations(&self, _dims: usize) -> usize {
        self.max_iterations + 1
    }

    fn minimize(
        &self,
        f: &(dyn Fn(&[f64]) -> f64 + Sync),
        bounds: &Bounds,
        x0: &[f64],
        observe: &mut dyn FnMut(&Progress),
    ) -> Found {
        if check_start(bounds, x0).is_err() {
            return not_started(x0);
        }
        let o = NelderMead::minimize(self, f, bounds, x0, |s: &Simplex| {
            let (x, v) = s.best();
            observe(&Progress {
                iteration: s.iterations,
                evaluations: s.evaluations,
                best: x,
                best_value: v,
            });
        });
        Found {
            x: o.x,
            value: o.value,
            stop: match o.stop {
                Stop::Converged => "converged",
                Stop::MaxIterations => "iteration limit",
            },
            iterations: o.iterations,
            evaluations: o.evaluations,
            restarts: Some(o.restarts),
        }
    }
}

impl Solver for CmaEs {
    fn name(&self) -> &'static str {
        "cma-es"
    }

    fn planned_iterations(&self, dims: usize) -> usize {
        self.max_evaluations.saturating_sub(1) / self.first_population(dims)
    }

    fn minimize(
        &self,
        f: &(dyn Fn(&[f64]) -> f64 + Sync),
        bounds: &Bounds,
        x0: &[f64],
        observe: &mut dyn FnMut(&Progress),
    ) -> Found {
        if check_start(bounds, x0).is_err() {
            return not_started(x0);
        }
        let mut generations = 0;
        let o = CmaEs::minimize(self, f, bounds, x0, |g: &Generation| {
            generations += 1;
            observe(&Progress {
                iteration: generations,
                evaluations: g.evaluations,
                best: g.best,
                best_value: g.best_value,
            });
        });
        Found {
            x: o.x,
            value: o.value,
            stop: match o.stop {
                CmaStop::Converged => "converged",
                CmaStop::MaxEvaluations => "evaluation limit",
            },
            iterations: generations,
            evaluations: o.evaluations,
            restarts: Some(o.runs.saturating_sub(1)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both solvers, through the trait, find the minimum of a shifted bowl in the box, never
    /// report a best that gets worse, and count what they report.
    #[test]
    fn every_solver_minimises_a_bowl_through_the_trait() {
        let bowl = |x: &[f64]| (x[0] - 0.3).powi(2) + 4.0 * (x[1] + 0.2).powi(2);
        let bounds = Bounds::new(vec![-1.0, -1.0], vec![1.0, 1.0]).unwrap();
        let nm = NelderMead {
            max_iterations: 200,
            ..NelderMead::default()
        };
        let cma = CmaEs {
            max_evaluations: 2000,
            ..CmaEs::default()
        };
        let solvers: [&dyn Solver; 2] = [&nm, &cma];
        for solver in solvers {
            let mut seen: Vec<(usize, usize, f64)> = Vec::new();
            let found = solver.minimize(&bowl, &bounds, &[0.9, 0.9], &mut |p: &Progress| {
                seen.push((p.iteration, p.evaluations, p.best_value));
            });
            let name = solver.name();
            assert!((found.x[0] - 0.3).abs() < 1e-3, "{name}: {:?}", found.x);
            assert!((found.x[1] + 0.2).abs() < 1e-3, "{name}: {:?}", found.x);
            assert!(found.value < 1e-6, "{name}: {}", found.value);
            assert!(
                seen.windows(2).all(|w| w[1].2 <= w[0].2),
                "{name}: {seen:?}"
            );
            assert!(seen.windows(2).all(|w| w[1].1 >= w[0].1), "{name}");
            assert!(found.evaluations >= seen.last().unwrap().1, "{name}");
            assert!(found.iterations <= solver.planned_iterations(2), "{name}");
            // A start of the wrong size evaluates nothing and says so, never a panic.
            let bad = solver.minimize(&bowl, &bounds, &[0.5], &mut |_: &Progress| {});
            assert_eq!((bad.evaluations, bad.value), (0, f64::INFINITY), "{name}");
        }
    }
}
