//! A simple pendulum integrated for 10 s with fixed-step RK4 and adaptive Dormand–Prince 5(4),
//! printing how far each drifts from the conserved energy.
//!
//! `cargo run -p spacearm-integrate --example pendulum`

use spacearm_integrate::{DormandPrince, DormandPrinceOptions, OdeSystem, Rk4};

/// A point mass `m` (kg) on a massless rod of length `l` (m) under gravity `g` (m/s²);
/// state `[θ, θ̇]` in rad and rad/s, θ measured from the downward vertical.
struct Pendulum {
    m: f64,
    l: f64,
    g: f64,
}

impl Pendulum {
    /// Kinetic plus potential energy (J), zero potential at the pivot's height.
    fn energy(&self, x: &[f64; 2]) -> f64 {
        0.5 * self.m * (self.l * x[1]).powi(2) - self.m * self.g * self.l * x[0].cos()
    }
}

impl OdeSystem<[f64; 2]> for Pendulum {
    type Error = std::convert::Infallible;

    fn derivative(
        &mut self,
        _t: f64,
        x: &[f64; 2],
        dxdt: &mut [f64; 2],
    ) -> Result<(), Self::Error> {
        dxdt[0] = x[1];
        dxdt[1] = -self.g / self.l * x[0].sin();
        Ok(())
    }
}

fn main() {
    let mut pendulum = Pendulum {
        m: 1.0,
        l: 0.5,
        g: 9.81,
    };
    let start = [2.0, 0.0]; // released from rest at 2 rad: far from the small-angle regime
    let (t_end, e0) = (10.0, pendulum.energy(&start));

    for steps in [100, 1_000, 10_000] {
        let mut x = start;
        let mut rk4 = Rk4::new(&x);
        let Ok(()) = rk4.integrate(&mut pendulum, 0.0, &mut x, t_end, steps);
        let drift = (pendulum.energy(&x) - e0).abs();
        println!(
            "RK4, h = {:.0e} s: energy drift {drift:.3e} J",
            t_end / steps as f64
        );
    }

    for rtol in [1e-6, 1e-9, 1e-12] {
        let mut x = start;
        let options = DormandPrinceOptions {
            rtol,
            atol: rtol * 1e-3,
            ..Default::default()
        };
        let mut dp = DormandPrince::new(&x, options);
        match dp.integrate(&mut pendulum, 0.0, &mut x, t_end) {
            Ok(stats) => {
                let drift = (pendulum.energy(&x) - e0).abs();
                println!(
                    "Dormand–Prince, rtol = {rtol:.0e}: energy drift {drift:.3e} J in {} steps \
                     ({} rejected, {} evaluations)",
                    stats.accepted, stats.rejected, stats.evaluations
                );
            }
            Err(e) => eprintln!("Dormand–Prince, rtol = {rtol:.0e}: {e}"),
        }
    }
}
