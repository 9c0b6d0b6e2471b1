//! Forward dynamics and one RK4 step of the paper's arm, fixed (2 coordinates) and
//! free-floating (5 coordinates). Target: free-floating forward dynamics ≤ 250 ns.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use spacearm_model::integrate::Rk4;
use spacearm_model::{ArmOde, Model, Mount};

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
        })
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
        })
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
        })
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
        })
    });
}

criterion_group!(benches, forward_dynamics, rk4_step);
criterion_main!(benches);
