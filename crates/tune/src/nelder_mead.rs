//! Derivative-free tuning: Nelder–Mead on a box. Closed-loop costs (an RMS error over a run
//! that may diverge) have no useful gradient and can be infinite, which the simplex method
//! tolerates. The solver's settings are kept apart from its running state, so a caller can
//! inspect or record every iteration (argmin's solver/state split).
//!
//! The box is handled by a change of variables, x = lo + (hi − lo)(1 + sin z)/2, with the
//! simplex moving freely in z: every trial point lies in the box, and the simplex cannot
//! collapse onto a face the way it does when trial points are clamped.

/// Lower and upper bound of each coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// Lower bound per coordinate.
    pub lo: Vec<f64>,
    /// Upper bound per coordinate, above `lo`.
    pub hi: Vec<f64>,
}

impl Bounds {
    /// Bounds with lo < hi in every coordinate, all finite.
    ///
    /// # Errors
    ///
    /// A message when `lo` and `hi` differ in length or are empty, or naming the first
    /// coordinate (1-based) whose bounds are not finite with lo < hi.
    pub fn new(lo: Vec<f64>, hi: Vec<f64>) -> Result<Self, String> {
        if lo.len() != hi.len() || lo.is_empty() {
            return Err(format!(
                "{} lower and {} upper bounds, expected the same number (at least one)",
                lo.len(),
                hi.len()
            ));
        }
        for (i, (l, h)) in lo.iter().zip(&hi).enumerate() {
            if !(l.is_finite() && h.is_finite() && l < h) {
                return Err(format!(
                    "coordinate {}: bounds {l}..{h}, expected finite lo < hi",
                    i + 1
                ));
            }
        }
        Ok(Bounds { lo, hi })
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    /// The nearest point of the box.
    pub fn clamp(&self, x: &mut [f64]) {
        for ((v, l), h) in x.iter_mut().zip(&self.lo).zip(&self.hi) {
            *v = v.clamp(*l, *h);
        }
    }

    /// The point of the box for free coordinates z.
    pub fn to_box(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(z, (l, h))| (l + (h - l) * 0.5 * (1.0 + z.sin())).clamp(*l, *h))
            .collect()
    }

    /// Free coordinates of a point of the box (clamped into it first).
    pub fn from_box(&self, x: &[f64]) -> Vec<f64> {
        x.iter()
            .zip(self.lo.iter().zip(&self.hi))
            .map(|(x, (l, h))| (2.0 * (x - l) / (h - l) - 1.0).clamp(-1.0, 1.0).asin())
            .collect()
    }
}

/// Nelder–Mead settings (the standard coefficients by default).
#[derive(Debug, Clone, PartialEq)]
pub struct NelderMead {
    /// Reflection α.
    pub reflection: f64,
    /// Expansion γ.
    pub expansion: f64,
    /// Contraction ρ.
    pub contraction: f64,
    /// Shrink σ.
    pub shrink: f64,
    /// Size of the first simplex's edges, as a fraction of each coordinate's range.
    pub initial_step: f64,
    /// Stop after this many iterations.
    pub max_iterations: usize,
    /// Stop when the simplex's values spread less than this (absolute).
    pub value_tolerance: f64,
    /// Stop when every vertex is within this fraction of each range from the best.
    pub size_tolerance: f64,
    /// Fresh simplices around the best point after convergence; the run ends when one finds
    /// nothing better (by more than `value_tolerance`). A simplex can stall away from the
    /// minimum, or flatten where the change of variables does (near a face of the box, where
    /// sin z turns); a restart undoes both.
    pub max_restarts: usize,
}

impl Default for NelderMead {
    fn default() -> Self {
        NelderMead {
            reflection: 1.0,
            expansion: 2.0,
            contraction: 0.5,
            shrink: 0.5,
            initial_step: 0.1,
            max_iterations: 200,
            value_tolerance: 1e-10,
            size_tolerance: 1e-6,
            max_restarts: 10,
        }
    }
}

/// Why a run of the solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The simplex collapsed below the size or value tolerance.
    Converged,
    /// `max_iterations` were spent.
    MaxIterations,
}

/// The running simplex: n + 1 vertices sorted by value, best first.
#[derive(Debug, Clone)]
pub struct Simplex {
    /// Vertices in the free coordinates the simplex moves in.
    z: Vec<Vec<f64>>,
    /// The same vertices in the box.
    pub vertices: Vec<Vec<f64>>,
    /// The cost at each vertex, ascending (NaN stored as `+∞`).
    pub values: Vec<f64>,
    /// Iterations done (not reset by a restart).
    pub iterations: usize,
    /// Calls of the objective so far.
    pub evaluations: usize,
}

impl Simplex {
    /// The best vertex and its cost.
    pub fn best(&self) -> (&[f64], f64) {
        (&self.vertices[0], self.values[0])
    }

    fn sort(&mut self) {
        let mut order: Vec<usize> = (0..self.values.len()).collect();
        // NaN sorts last, with +inf: a failed run is the worst vertex.
        order.sort_by(|&a, &b| {
            let (x, y) = (self.values[a], self.values[b]);
            x.partial_cmp(&y)
                .unwrap_or_else(|| x.is_nan().cmp(&y.is_nan()))
        });
        self.z = order.iter().map(|&i| self.z[i].clone()).collect();
        self.vertices = order.iter().map(|&i| self.vertices[i].clone()).collect();
        self.values = order.iter().map(|&i| self.values[i]).collect();
    }
}

/// The result of a minimisation.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The best point evaluated, in the box.
    pub x: Vec<f64>,
    /// Its cost (`+∞` when every evaluation failed).
    pub value: f64,
    /// Why the last run stopped.
    pub stop: Stop,
    /// Iterations done, over every restart.
    pub iterations: usize,
    /// How many times a converged simplex began again from its best vertex.
    pub restarts: usize,
    /// Cost evaluations, over every restart.
    pub evaluations: usize,
}

fn value_of(f: &mut impl FnMut(&[f64]) -> f64, x: &[f64], evaluations: &mut usize) -> f64 {
    *evaluations += 1;
    let v = f(x);
    if v.is_nan() { f64::INFINITY } else { v }
}

impl NelderMead {
    /// The first simplex around `x0` (clamped into the box): one vertex per coordinate, a step
    /// of `initial_step` of its range towards the box's wider side. `x0` must have
    /// `bounds.dim()` values (a shorter one panics).
    pub fn start(&self, f: &mut impl FnMut(&[f64]) -> f64, bounds: &Bounds, x0: &[f64]) -> Simplex {
        let mut x = x0.to_vec();
        bounds.clamp(&mut x);
        let mut vertices = vec![x.clone()];
        for i in 0..bounds.dim() {
            let mut v = x.clone();
            let range = bounds.hi[i] - bounds.lo[i];
            let up = bounds.hi[i] - x[i] >= x[i] - bounds.lo[i];
            v[i] += if up { 1.0 } else { -1.0 } * self.initial_step * range;
            vertices.push(v);
        }
        let z: Vec<Vec<f64>> = vertices.iter().map(|v| bounds.from_box(v)).collect();
        let mut vertices: Vec<Vec<f64>> = z.iter().map(|z| bounds.to_box(z)).collect();
        // The start itself, not its round trip through the sine: with wide bounds
        // lo + (hi − lo)(1 + sin z)/2 rounds a start near lo onto lo.
        vertices[0] = x;
        let mut evaluations = 0;
        let values = vertices
            .iter()
            .map(|v| value_of(f, v, &mut evaluations))
            .collect();
        let mut s = Simplex {
            z,
            vertices,
            values,
            iterations: 0,
            evaluations,
        };
        s.sort();
        s
    }

    /// Whether the simplex is small enough to stop.
    pub fn converged(&self, s: &Simplex, bounds: &Bounds) -> bool {
        let (best, fb) = (s.values[0], &s.vertices[0]);
        let spread = s.values.last().copied().unwrap_or(best) - best;
        let small = s.vertices.iter().all(|v| {
            v.iter().zip(fb).enumerate().all(|(i, (a, b))| {
                (a - b).abs() <= self.size_tolerance * (bounds.hi[i] - bounds.lo[i])
            })
        });
        small || (spread.is_finite() && spread <= self.value_tolerance)
    }

    /// One iteration: reflect the worst vertex through the centroid of the others, expand,
    /// contract or shrink (in the free coordinates).
    pub fn step(&self, f: &mut impl FnMut(&[f64]) -> f64, bounds: &Bounds, s: &mut Simplex) {
        let n = bounds.dim();
        let worst = n;
        let centroid: Vec<f64> = (0..n)
            .map(|i| s.z[..n].iter().map(|v| v[i]).sum::<f64>() / n as f64)
            .collect();
        // centroid + t (centroid − worst).
        let toward = |t: f64, from: &[f64]| -> Vec<f64> {
            centroid
                .iter()
                .zip(from)
                .map(|(c, w)| c + t * (c - w))
                .collect()
        };
        let mut evals = 0;
        let mut eval = |z: Vec<f64>, evals: &mut usize| {
            let x = bounds.to_box(&z);
            let v = value_of(f, &x, evals);
            (z, x, v)
        };
        let (best, second_worst) = (s.values[0], s.values[n - 1]);
        let reflected = eval(toward(self.reflection, &s.z[worst]), &mut evals);
        let fr = reflected.2;
        let replace = |s: &mut Simplex, (z, x, v): (Vec<f64>, Vec<f64>, f64)| {
            s.z[worst] = z;
            s.vertices[worst] = x;
            s.values[worst] = v;
        };
        if fr < best {
            let expanded = eval(
                toward(self.reflection * self.expansion, &s.z[worst]),
                &mut evals,
            );
            replace(s, if expanded.2 < fr { expanded } else { reflected });
        } else if fr < second_worst {
            replace(s, reflected);
        } else {
            // Contract: outside if the reflection beat the worst, inside otherwise.
            let outside = fr < s.values[worst];
            let t = if outside {
                self.reflection * self.contraction
            } else {
                -self.contraction
            };
            let contracted = eval(toward(t, &s.z[worst]), &mut evals);
            if contracted.2 < if outside { fr } else { s.values[worst] } {
                replace(s, contracted);
            } else {
                let z0 = s.z[0].clone();
                for k in 1..=n {
                    let z: Vec<f64> = s.z[k]
                        .iter()
                        .zip(&z0)
                        .map(|(v, b)| b + self.shrink * (v - b))
                        .collect();
                    let (z, x, v) = eval(z, &mut evals);
                    (s.z[k], s.vertices[k], s.values[k]) = (z, x, v);
                }
            }
        }
        s.evaluations += evals;
        s.iterations += 1;
        s.sort();
    }

    /// Minimise `f` over the box from `x0`, calling `observe` after the start and each
    /// iteration (for a history; not after a restart's new simplex). The outcome is the best
    /// point evaluated, the start (clamped into the box) included, so it is never worse than
    /// the start. `x0` must have `bounds.dim()` values (a shorter one panics).
    pub fn minimize(
        &self,
        mut f: impl FnMut(&[f64]) -> f64,
        bounds: &Bounds,
        x0: &[f64],
        mut observe: impl FnMut(&Simplex),
    ) -> Outcome {
        let mut best: Option<(Vec<f64>, f64)> = None;
        let mut f = |x: &[f64]| {
            let v = f(x);
            let ranked = if v.is_nan() { f64::INFINITY } else { v };
            if best.as_ref().is_none_or(|(_, b)| ranked < *b) {
                best = Some((x.to_vec(), ranked));
            }
            v
        };
        let mut s = self.start(&mut f, bounds, x0);
        observe(&s);
        let (mut restarts, mut at_last_restart) = (0, f64::INFINITY);
        let stop = loop {
            if self.converged(&s, bounds) {
                let best = s.values[0];
                let improved = at_last_restart - best > self.value_tolerance;
                if restarts < self.max_restarts && best.is_finite() && improved {
                    at_last_restart = best;
                    restarts += 1;
                    let x = s.vertices[0].clone();
                    let (iterations, evaluations) = (s.iterations, s.evaluations);
                    s = self.start(&mut f, bounds, &x);
                    s.iterations = iterations;
                    s.evaluations += evaluations;
                    continue;
                }
                break Stop::Converged;
            }
            if s.iterations >= self.max_iterations {
                break Stop::MaxIterations;
            }
            self.step(&mut f, bounds, &mut s);
            observe(&s);
        };
        let (iterations, evaluations) = (s.iterations, s.evaluations);
        let (x, value) = best.unwrap_or_else(|| (s.vertices[0].clone(), s.values[0]));
        Outcome {
            x,
            value,
            stop,
            iterations,
            evaluations,
            restarts,
        }
    }
}
