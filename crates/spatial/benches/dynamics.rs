//! Forward dynamics (ABA) of the 7-joint spacecraft arm, fixed and free-flying, and of generated
//! chains of 8 to 64 joints (to show linear growth); RNEA, CRBA and the derivatives of RNEA and
//! ABA of the 7-joint arm, fixed and free, and one RK4 step of the free-flyer for scale. Targets
//! (issue 23): ABA ≤ 0.45 µs fixed, ≤ 0.55 µs free; CRBA ≤ 0.25 µs; RNEA ≤ 0.3 µs; ABA
//! derivatives ≤ 3 ABAs. Results and where the time goes: docs/benchmarks.md.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use spacearm_integrate::Rk4;
use spacearm_spatial::{
    Base, Inertial, JointType, Model, RobotDescription, Transform, TreeOde, V3,
};

fn spacecraft(base: Base) -> Model {
    let text = include_str!("../models/spacecraft7.urdf");
    Model::from_urdf(text, "spacecraft7.urdf", base).unwrap()
}

/// A chain of `n` revolute joints about z, y, x in turn, 0.3 m apart, each link a 1 kg box.
fn chain(n: usize) -> Model {
    let mut d = RobotDescription::new("chain", "chain");
    let box_inertial = Inertial {
        origin: Transform::from_xyz_rpy([0.0, 0.0, 0.15], [0.0; 3]),
        mass: 1.0,
        inertia: [0.008, 0.0, 0.0, 0.008, 0.0, 0.002],
        line: 0,
    };
    d.link("l0", Some(box_inertial));
    let axes = [V3::z(), V3::y(), V3::x()];
    for k in 1..=n {
        d.link(&format!("l{k}"), Some(box_inertial));
        d.joint(
            &format!("j{k}"),
            JointType::Revolute,
            &format!("l{}", k - 1),
            &format!("l{k}"),
            Transform::from_xyz_rpy([0.0, 0.0, 0.3], [0.0; 3]),
            axes[k % 3],
        );
    }
    Model::new(&d, Base::Fixed { g: 9.81 }).unwrap()
}

/// A state that moves every joint.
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

fn aba(c: &mut Criterion) {
    for (name, model) in [
        ("fixed_7joint", spacecraft(Base::Fixed { g: 9.81 })),
        ("free_7joint", spacecraft(Base::ORBIT)),
    ] {
        let mut d = model.data();
        let (q, v, tau) = state(&model);
        c.bench_function(&format!("aba/{name}"), |b| {
            b.iter(|| {
                let a = model
                    .forward_dynamics(&mut d, black_box(&q), black_box(&v), black_box(&tau))
                    .unwrap();
                black_box(a[0])
            });
        });
    }
    let mut group = c.benchmark_group("aba/chain");
    for n in [8, 16, 32, 64] {
        let model = chain(n);
        let mut d = model.data();
        let (q, v, tau) = state(&model);
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                let a = model
                    .forward_dynamics(&mut d, black_box(&q), black_box(&v), black_box(&tau))
                    .unwrap();
                black_box(a[0])
            });
        });
    }
    group.finish();
}

fn others(c: &mut Criterion) {
    for (name, model) in [
        ("fixed_7joint", spacecraft(Base::Fixed { g: 9.81 })),
        ("free_7joint", spacecraft(Base::ORBIT)),
    ] {
        let mut d = model.data();
        let (q, v, tau) = state(&model);
        c.bench_function(&format!("rnea/{name}"), |b| {
            b.iter(|| {
                black_box(
                    model
                        .inverse_dynamics(&mut d, black_box(&q), &v, &v)
                        .unwrap()[0],
                )
            });
        });
        c.bench_function(&format!("crba/{name}"), |b| {
            b.iter(|| black_box(model.mass_matrix(&mut d, black_box(&q)).unwrap()[(0, 0)]));
        });
        c.bench_function(&format!("rnea_derivatives/{name}"), |b| {
            b.iter(|| {
                let (dq, _) = model
                    .rnea_derivatives(&mut d, black_box(&q), &v, &v)
                    .unwrap();
                black_box(dq[(0, 0)])
            });
        });
        c.bench_function(&format!("aba_derivatives/{name}"), |b| {
            b.iter(|| {
                let (dq, _, _) = model
                    .aba_derivatives(&mut d, black_box(&q), &v, &tau)
                    .unwrap();
                black_box(dq[(0, 0)])
            });
        });
    }
    let model = spacecraft(Base::ORBIT);
    let (q, v, tau) = state(&model);
    let mut ode = TreeOde::new(&model);
    ode.set_torque(&tau).unwrap();
    let x0 = ode.state(&q, &v).unwrap();
    let mut rk = Rk4::new(&x0);
    let mut x = x0.clone();
    c.bench_function("rk4_step/free_7joint", |b| {
        b.iter(|| {
            x.copy_from_slice(&x0);
            rk.step(&mut ode, 0.0, &mut x, black_box(1e-3)).unwrap();
            black_box(x[0])
        });
    });
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
}

criterion_group! { name = benches; config = config(); targets = aba, others }
criterion_main!(benches);
