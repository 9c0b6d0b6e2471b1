//! Minimise Rosenbrock's function over a box with both solvers through the one `Solver` trait:
//! Nelder–Mead (local) and CMA-ES (global), each reporting its iterations to one observer.
//!
//! `cargo run -p spacearm-tune --example solvers`

use spacearm_tune::{Bounds, CmaEs, NelderMead, Progress, Solver};

/// Rosenbrock's banana valley: minimum 0 at (1, 1), curved and badly scaled.
fn rosenbrock(x: &[f64]) -> f64 {
    (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
}

fn main() -> Result<(), String> {
    let bounds = Bounds::new(vec![-2.0, -1.0], vec![2.0, 3.0])?;
    let start = [-1.5, 2.5];
    let nelder_mead = NelderMead {
        max_iterations: 500,
        ..NelderMead::default()
    };
    let cma_es = CmaEs {
        max_evaluations: 3000,
        ..CmaEs::default()
    };
    let solvers: [&dyn Solver; 2] = [&nelder_mead, &cma_es];

    for solver in solvers {
        // The observer sees the best so far after every iteration: here, every fiftieth is printed.
        let mut observe = |p: &Progress| {
            if p.iteration.is_multiple_of(50) {
                println!(
                    "  {:>12} iteration {:>3}: {:>5} evaluations, best {:.3e} at {:.4?}",
                    solver.name(),
                    p.iteration,
                    p.evaluations,
                    p.best_value,
                    p.best
                );
            }
        };
        let found = solver.minimize(&rosenbrock, &bounds, &start, &mut observe);
        println!(
            "{}: f = {:.3e} at ({:.6}, {:.6}), {} ({} iterations, {} evaluations, restarts {:?})\n",
            solver.name(),
            found.value,
            found.x[0],
            found.x[1],
            found.stop,
            found.iterations,
            found.evaluations,
            found.restarts
        );
    }
    Ok(())
}
