//! Stepping never touches the heap: a counting global allocator watches RK4 and Dormand–Prince
//! steps of both plants, for a heap-backed state (Vec) and a fixed-size one (SVector), and every
//! function that computes into `Data` (matrices, vectors, forward dynamics on the stack path
//! and the articulated-body path, energies, momenta).

use nalgebra::SVector;
use spacearm_integrate::{DormandPrince, DormandPrinceOptions, Rk4};
use spacearm_planar::{Arm, ArmOde, Link, Model, Mount};
use spacearm_testkit::{CountingAllocator, allocations_during};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[test]
fn integrator_steps_do_not_allocate() {
    let free = Model::paper_table4(Mount::FreeFloating);
    let mut ode = ArmOde::new(&free);
    let mut x = SVector::<f64, 10>::from_column_slice(&[
        0.0, 0.0, 0.0, -1.0, 1.2, 0.0, 0.0, 0.0, 0.3, -0.2,
    ]);
    let mut rk = Rk4::new(&x);
    let mut dp = DormandPrince::new(&x, DormandPrinceOptions::default());
    let n = allocations_during(|| {
        for i in 0..200 {
            ode.set_torque(&[1.0, -(i as f64) * 0.01]).unwrap();
            rk.step(&mut ode, i as f64 * 0.01, &mut x, 0.01).unwrap();
            dp.integrate(
                &mut ode,
                2.0 + i as f64 * 0.01,
                &mut x,
                2.0 + (i + 1) as f64 * 0.01,
            )
            .unwrap();
        }
    });
    assert_eq!(n, 0, "free base, SVector state");

    let fixed = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let mut ode = ArmOde::new(&fixed);
    let mut x = vec![0.3, -0.5, 0.0, 0.0];
    let mut rk = Rk4::new(&x);
    let n = allocations_during(|| {
        for i in 0..200 {
            rk.step(&mut ode, i as f64 * 0.01, &mut x, 0.01).unwrap();
        }
    });
    assert_eq!(n, 0, "fixed base, Vec state");
}

/// Every function that computes into `Data`, once, for a state of the model's size.
fn every_data_function(model: &Model, d: &mut spacearm_planar::Data, q: &[f64], qd: &[f64]) {
    let tau: [f64; 16] = std::array::from_fn(|i| 0.5 - 0.1 * i as f64);
    let tau = &tau[..model.n_joints()];
    let mut g = [0.0; 19];
    let g = &mut g[..model.nq()];
    let mut sink = 0.0;
    sink += model.mass_matrix(d, q).unwrap()[(0, 0)];
    sink += model.bias(d, q, qd).unwrap()[0];
    sink += model.gravity_vector(d, q).unwrap()[0];
    sink += model.gravity_vector_for(d, q, 1.6).unwrap()[0];
    model.gravity_into(d, q, 9.8, g).unwrap();
    sink += model.coriolis_matrix(d, q, qd).unwrap()[(0, 0)];
    sink += model.jacobian(d, q).unwrap()[(0, 0)];
    sink += model.generalized_jacobian(d, q).unwrap()[(0, 0)];
    sink += model.end_effector(d, q).unwrap().x;
    sink += model.forward_dynamics(d, q, qd, tau).unwrap()[0];
    sink += model.kinetic_energy(d, q, qd).unwrap();
    sink += model.potential_energy(d, q).unwrap();
    sink += model.center_of_mass(d, q).unwrap().x;
    sink += model.linear_momentum(d, q, qd).unwrap().x;
    sink += model.angular_momentum(d, q, qd).unwrap();
    std::hint::black_box(sink + g[0]);
}

#[test]
fn functions_computing_into_data_do_not_allocate() {
    // 16 links: forward dynamics by the articulated-body algorithm; the paper's arm: on the
    // stack.
    let link = Link {
        a: 0.2,
        b: 0.2,
        mass: 1.0,
        inertia: 0.02,
    };
    let long = Arm {
        links: vec![link; 16],
        ..Arm::paper_table4()
    };
    for links in [Arm::paper_table4(), long] {
        for mount in [Mount::Fixed { g: 9.8 }, Mount::FreeFloating] {
            let model = Model::new(links.clone(), mount).unwrap();
            let mut d = model.data();
            let q: Vec<f64> = (0..model.nq()).map(|i| 0.3 - 0.1 * i as f64).collect();
            let qd: Vec<f64> = (0..model.nq()).map(|i| 0.2 * i as f64).collect();
            let n = allocations_during(|| every_data_function(&model, &mut d, &q, &qd));
            assert_eq!(n, 0, "{} links, {mount:?}", model.n_joints());
        }
    }
}

#[test]
fn integrator_steps_of_a_long_chain_do_not_allocate() {
    let link = Link {
        a: 0.2,
        b: 0.2,
        mass: 1.0,
        inertia: 0.02,
    };
    let arm = Arm {
        links: vec![link; 12],
        ..Arm::paper_table4()
    };
    let model = Model::new(arm, Mount::FreeFloating).unwrap();
    let mut ode = ArmOde::new(&model);
    ode.set_torque(&[0.1; 12]).unwrap();
    let mut x = vec![0.05; 2 * model.nq()];
    let mut rk = Rk4::new(&x);
    let mut dp = DormandPrince::new(&x, DormandPrinceOptions::default());
    let n = allocations_during(|| {
        for i in 0..50 {
            rk.step(&mut ode, i as f64 * 1e-3, &mut x, 1e-3).unwrap();
            dp.integrate(
                &mut ode,
                1.0 + i as f64 * 1e-3,
                &mut x,
                1.0 + (i + 1) as f64 * 1e-3,
            )
            .unwrap();
        }
    });
    assert_eq!(n, 0, "12 links on a free base");
}
