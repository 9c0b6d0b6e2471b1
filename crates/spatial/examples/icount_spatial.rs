//! One algorithm of the spatial engine in a loop, for instruction counting when timers are too
//! noisy (a shared machine): `valgrind --tool=callgrind target/release/examples/icount_spatial
//! CASE [CALLS]` and divide the total by CALLS (default 100 000). Running with CALLS = 0 gives
//! the fixed cost of starting the program, to subtract.
//!
//! CASE is `ALGORITHM-BASE`: ALGORITHM one of `aba`, `rnea`, `crba`, `rnea_derivatives`,
//! `aba_derivatives`; BASE `fixed` (the shipped spacecraft's 7-joint arm with the bus bolted
//! down, g = 9.81) or `free` (the same arm on its free-flying bus in orbit), the state of
//! `benches/dynamics.rs`.
//!
//! With a third argument `time`, it times 300 rounds of CALLS calls instead and prints the
//! fastest round in ns per call: on a loaded machine the minimum is the round nobody
//! interrupted, steadier than a mean.

use std::hint::black_box;
use std::time::Instant;

use spacearm_spatial::{Base, Model};

fn spacecraft(base: Base) -> Model {
    let text = include_str!("../models/spacecraft7.urdf");
    Model::from_urdf(text, "spacecraft7.urdf", base).expect("the shipped model loads")
}

/// The state of the benches: every joint moves.
fn state(model: &Model) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = model.neutral();
    let b = model.nq() - model.n_actuated();
    if b == 7 {
        q[..7].copy_from_slice(&[0.3, -0.2, 0.1, 0.1, -0.2, 0.3, 0.9]);
        model.normalize_configuration(&mut q);
    }
    for (k, x) in q[b..].iter_mut().enumerate() {
        *x = 0.3 + 0.1 * k as f64;
    }
    let v = (0..model.nv()).map(|k| 0.2 - 0.05 * k as f64).collect();
    let tau = (0..model.n_actuated())
        .map(|k| 1.0 - 0.1 * k as f64)
        .collect();
    (q, v, tau)
}

/// `calls` calls of one algorithm; the sum of one output entry, so nothing is optimised away.
fn run(model: &Model, algorithm: &str, calls: usize) -> f64 {
    let mut d = model.data();
    let (q, v, tau) = state(model);
    let mut sum = 0.0;
    for _ in 0..calls {
        let (q, v) = (black_box(&q[..]), black_box(&v[..]));
        sum += match algorithm {
            "aba" => model
                .forward_dynamics(&mut d, q, v, black_box(&tau))
                .unwrap()[0],
            "rnea" => model.inverse_dynamics(&mut d, q, v, v).unwrap()[0],
            "crba" => model.mass_matrix(&mut d, q).unwrap()[(0, 0)],
            "rnea_derivatives" => model.rnea_derivatives(&mut d, q, v, v).unwrap().0[(6, 6)],
            "aba_derivatives" => model.aba_derivatives(&mut d, q, v, &tau).unwrap().0[(6, 6)],
            other => panic!("unknown algorithm {other}"),
        };
    }
    sum
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let case = args.get(1).map_or("aba-free", String::as_str);
    let calls: usize = args
        .get(2)
        .map_or(100_000, |n| n.parse().expect("CALLS: a count"));
    let (algorithm, base) = case.rsplit_once('-').expect("CASE: ALGORITHM-BASE");
    let model = match base {
        "fixed" => spacecraft(Base::Fixed { g: 9.81 }),
        "free" => spacecraft(Base::ORBIT),
        other => panic!("unknown base {other}"),
    };
    if args.get(3).map(String::as_str) == Some("time") {
        let mut best = f64::INFINITY;
        let mut sum = 0.0;
        for _ in 0..300 {
            let start = Instant::now();
            sum += run(&model, algorithm, calls);
            best = best.min(start.elapsed().as_secs_f64());
        }
        println!(
            "{case}: fastest of 300 rounds {:.1} ns per call (checksum {sum})",
            best * 1e9 / calls.max(1) as f64
        );
    } else {
        println!("{case}: checksum {}", run(&model, algorithm, calls));
    }
}
