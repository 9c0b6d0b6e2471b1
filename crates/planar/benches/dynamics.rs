//! Forward dynamics and one RK4 step of the paper's arm, fixed (2 coordinates) and
//! free-floating (5 coordinates). Target: free-floating forward dynamics ≤ 250 ns.
//! Forward dynamics of longer chains (4 to 64 links, fixed and free), to show how the cost grows
//! with the number of links.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use spacearm_integrate::Rk4;
use spacearm_planar::{Arm, ArmOde, BaseBody, Link, Model, Mount};

fn forward_dynamics(c: &mut Criterion) {
    let fixed = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let mut d = fixed.data();
    let (q, qd, tau) = ([0.4, -0.9], [0.3, -0.2], [12.0, 3.0]);
    c.bench_function("forward_dynamics/fixed_2link", |b| {
        b.iter(|| {
            let qdd = fixed
                .forward_dynamics(&mut d, black_box(&q), black_box(&qd), black_box(&tau))
                .unwrap();
            black_box(qdd[0])
        });
    });

    let free = Model::paper_table4(Mount::FreeFloating);
    let mut d = free.data();
    let (q, qd, tau) = (
        [0.1, -0.2, 0.05, 0.4, -0.9],
        [0.01, 0.02, -0.03, 0.3, -0.2],
        [12.0, 3.0],
    );
    c.bench_function("forward_dynamics/free_5coord", |b| {
        b.iter(|| {
            let qdd = free
                .forward_dynamics(&mut d, black_box(&q), black_box(&qd), black_box(&tau))
                .unwrap();
            black_box(qdd[0])
        });
    });
}

fn rk4_step(c: &mut Criterion) {
    let fixed = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let mut ode = ArmOde::new(&fixed);
    ode.set_torque(&[12.0, 3.0]).unwrap();
    let x0 = SVector::<f64, 4>::new(0.4, -0.9, 0.3, -0.2);
    let mut rk = Rk4::new(&x0);
    c.bench_function("rk4_step/fixed_2link", |b| {
        b.iter(|| {
            let mut x = x0;
            rk.step(&mut ode, 0.0, &mut x, black_box(0.001)).unwrap();
            black_box(x)
        });
    });

    let free = Model::paper_table4(Mount::FreeFloating);
    let mut ode = ArmOde::new(&free);
    ode.set_torque(&[12.0, 3.0]).unwrap();
    let x0 = SVector::<f64, 10>::from_column_slice(&[
        0.1, -0.2, 0.05, 0.4, -0.9, 0.01, 0.02, -0.03, 0.3, -0.2,
    ]);
    let mut rk = Rk4::new(&x0);
    c.bench_function("rk4_step/free_5coord", |b| {
        b.iter(|| {
            let mut x = x0;
            rk.step(&mut ode, 0.0, &mut x, black_box(0.001)).unwrap();
            black_box(x)
        });
    });
}

/// A chain of `n` links whose parameters vary along it, and a state that moves every joint.
fn long_chain(n: usize, mount: Mount) -> (Model, Vec<f64>, Vec<f64>, Vec<f64>) {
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
    let model = Model::new(Arm { base, links }, mount).unwrap();
    let nq = model.nq();
    let q = (0..nq).map(|i| 0.3 * (i as f64 * 1.3).cos()).collect();
    let qd = (0..nq).map(|i| 0.2 * (i as f64 * 0.9).sin()).collect();
    let tau = (0..n).map(|i| 1.0 - 0.1 * i as f64).collect();
    (model, q, qd, tau)
}

fn long_chains(c: &mut Criterion) {
    let mut group = c.benchmark_group("forward_dynamics_long");
    for (name, mount) in [
        ("fixed", Mount::Fixed { g: 9.8 }),
        ("free", Mount::FreeFloating),
    ] {
        for n in [4, 8, 16, 32, 64] {
            let (model, q, qd, tau) = long_chain(n, mount);
            let mut d = model.data();
            group.bench_function(format!("{name}_{n}link"), |b| {
                b.iter(|| {
                    let qdd = model
                        .forward_dynamics(&mut d, black_box(&q), black_box(&qd), black_box(&tau))
                        .unwrap();
                    black_box(qdd[0])
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, forward_dynamics, rk4_step, long_chains);
criterion_main!(benches);
