//! Forward dynamics in a loop, for instruction counting when timers are too noisy (a shared
//! machine): `valgrind --tool=callgrind target/release/examples/icount_dynamics CASE [CALLS]`
//! and divide the total by CALLS (default 100 000). Running with CALLS = 0 gives the fixed
//! cost of starting the program, to subtract.
//!
//! CASE: `fixed2` and `free5` (the paper's arm, one forward dynamics per call), `rk4-fixed2`
//! and `rk4-free5` (one RK4 step per call), `fixed-N` and `free-N` (a chain of N links, one
//! forward dynamics per call).
//!
//! With a third argument `time`, it times 300 rounds of CALLS calls instead and prints the
//! fastest round in ns per call: on a loaded machine the minimum is the round nobody
//! interrupted, steadier than a mean.

use std::hint::black_box;

use nalgebra::SVector;
use spacearm_integrate::Rk4;
use spacearm_planar::{Arm, ArmOde, BaseBody, Link, Model, Mount};

/// A chain of `n` links whose parameters vary along it (the bench's `long_chain`).
fn chain(n: usize, mount: Mount) -> Model {
    let links = (0..n)
        .map(|i| {
            let s = (i as f64 * 0.7).sin();
            Link {
                a: 0.2 + 0.05 * s,
                b: 0.25 - 0.04 * s,
                mass: 1.0 + 0.3 * s,
                inertia: 0.02 + 0.005 * s,
            }
        })
        .collect();
    let base = Some(BaseBody {
        mass: 40.0,
        inertia: 6.0,
        b: 0.5,
    });
    Model::new(Arm { base, links }, mount).unwrap()
}

fn forward_dynamics(model: &Model, calls: usize) -> f64 {
    let nq = model.nq();
    let q: Vec<f64> = (0..nq).map(|i| 0.3 * (i as f64 * 1.3).cos()).collect();
    let qd: Vec<f64> = (0..nq).map(|i| 0.2 * (i as f64 * 0.9).sin()).collect();
    let tau: Vec<f64> = (0..model.n_joints())
        .map(|i| 1.0 - 0.1 * i as f64)
        .collect();
    let mut d = model.data();
    let mut sum = 0.0;
    for _ in 0..calls {
        let qdd = model
            .forward_dynamics(&mut d, black_box(&q), black_box(&qd), black_box(&tau))
            .unwrap();
        sum += qdd[0];
    }
    sum
}

fn rk4<const N: usize>(model: &Model, calls: usize) -> f64 {
    let mut ode = ArmOde::new(model);
    ode.set_torque(&[12.0, 3.0]).unwrap();
    let x0 = SVector::<f64, N>::from_fn(|i, _| 0.1 + 0.05 * i as f64);
    let mut rk = Rk4::new(&x0);
    let mut x = x0;
    for _ in 0..calls {
        rk.step(&mut ode, 0.0, &mut x, black_box(1e-4)).unwrap();
    }
    x[0]
}

fn run(case: &str, calls: usize) -> f64 {
    let fixed = Mount::Fixed { g: 9.8 };
    let free = Mount::FreeFloating;
    match case {
        "fixed2" => forward_dynamics(&Model::paper_table4(fixed), calls),
        "free5" => forward_dynamics(&Model::paper_table4(free), calls),
        "rk4-fixed2" => rk4::<4>(&Model::paper_table4(fixed), calls),
        "rk4-free5" => rk4::<10>(&Model::paper_table4(free), calls),
        other => {
            let (mount, n) = match other.split_once('-') {
                Some(("fixed", n)) => (fixed, n),
                Some(("free", n)) => (free, n),
                _ => panic!("unknown case {other}"),
            };
            forward_dynamics(&chain(n.parse().expect("N links"), mount), calls)
        }
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let case = args.next().unwrap_or_else(|| "free5".into());
    let calls = args.next().map_or(100_000, |s| s.parse().expect("CALLS"));
    if args.next().as_deref() == Some("time") {
        let fastest = (0..300)
            .map(|_| {
                let start = std::time::Instant::now();
                black_box(run(&case, calls));
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        println!("{case} {:.1} ns", fastest * 1e9 / calls as f64);
    } else {
        println!("{}", run(&case, calls));
    }
}
