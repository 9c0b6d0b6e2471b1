//! The hot path never touches the heap: a counting global allocator watches forward kinematics,
//! frame placements, RNEA, the bias and gravity vectors, CRBA, ABA, the derivatives of RNEA and
//! ABA, frame Jacobians, the generalized Jacobian and its product's derivative, energies,
//! momentum, centre of mass, and RK4 and Dormand–Prince steps of the tree as an ODE, on a fixed
//! and on a free base.

use spacearm_integrate::{DormandPrince, DormandPrinceOptions, Rk4};
use spacearm_spatial::{Base, Model, TreeOde};
use spacearm_testkit::{CountingAllocator, allocations_during};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn check(model: &Model, q: &[f64]) {
    let (nv, n) = (model.nv(), model.n_actuated());
    let v: Vec<f64> = (0..nv).map(|i| 0.1 * i as f64 - 0.3).collect();
    let a: Vec<f64> = (0..nv).map(|i| 0.2 - 0.05 * i as f64).collect();
    let tau: Vec<f64> = (0..n).map(|i| 1.0 - 0.1 * i as f64).collect();
    let ee = model.end_effector();
    let mut d = model.data();
    let mut rate = vec![0.0; model.nq()];
    let mut next = vec![0.0; model.nq()];
    let mut sink = 0.0;
    let count = allocations_during(|| {
        for _ in 0..50 {
            sink += model.forward_kinematics(&mut d, q).unwrap()[0]
                .translation
                .x;
            sink += model.frame_placements(&mut d, q).unwrap()[ee].translation.y;
            sink += model.frame_placement(&mut d, q, ee).unwrap().translation.z;
            sink += model.inverse_dynamics(&mut d, q, &v, &a).unwrap()[0];
            sink += model.bias(&mut d, q, &v).unwrap()[0];
            sink += model.gravity_vector(&mut d, q).unwrap()[0];
            sink += model.mass_matrix(&mut d, q).unwrap()[(0, 0)];
            sink += model.forward_dynamics(&mut d, q, &v, &tau).unwrap()[0];
            sink += model.rnea_derivatives(&mut d, q, &v, &a).unwrap().0[(0, 0)];
            sink += model.aba_derivatives(&mut d, q, &v, &tau).unwrap().2[(0, 0)];
            sink += model.frame_jacobian(&mut d, q, ee).unwrap()[(0, 0)];
            sink += model.generalized_jacobian(&mut d, q, ee).unwrap()[(0, 0)];
            sink += model
                .generalized_jacobian_derivative(&mut d, q, &tau, ee)
                .unwrap()[(0, 0)];
            sink += model.frame_velocity(&mut d, q, &v, ee).unwrap().linear.x;
            sink += model.kinetic_energy(&mut d, q, &v).unwrap();
            sink += model.potential_energy(&mut d, q).unwrap();
            sink += model.center_of_mass(&mut d, q).unwrap().x;
            sink += model.momentum(&mut d, q, &v).unwrap().angular.z;
            model.configuration_rate(q, &v, &mut rate).unwrap();
            model
                .integrate_configuration(q, &v, 0.01, &mut next)
                .unwrap();
            sink += rate[0] + next[0];
        }
    });
    assert!(sink.is_finite());
    assert_eq!(
        count,
        0,
        "{} ({:?}): algorithms allocated",
        model.name(),
        model.base()
    );

    let mut ode = TreeOde::new(model);
    let mut x = ode.state(q, &v).unwrap();
    let mut rk = Rk4::new(&x);
    let mut dp = DormandPrince::new(&x, DormandPrinceOptions::default());
    let count = allocations_during(|| {
        for i in 0..100 {
            ode.set_torque(&tau).unwrap();
            let t = i as f64 * 1e-3;
            rk.step(&mut ode, t, &mut x, 1e-3).unwrap();
            dp.integrate(&mut ode, 1.0 + t, &mut x, 1.0 + t + 1e-3)
                .unwrap();
        }
    });
    assert_eq!(
        count,
        0,
        "{} ({:?}): integrator steps allocated",
        model.name(),
        model.base()
    );
}

fn shipped(name: &str, base: Base) -> Model {
    let path = format!("{}/models/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
    Model::from_urdf(&std::fs::read_to_string(path).unwrap(), name, base).unwrap()
}

#[test]
fn algorithms_and_integrator_steps_do_not_allocate() {
    let fixed = shipped("industrial6", Base::Fixed { g: 9.81 });
    check(&fixed, &[0.3, -0.7, 1.1, 0.2, -0.4, 0.9]);
    let free = shipped("spacecraft7", Base::ORBIT);
    let mut q = vec![
        0.3, -0.2, 0.1, 0.1, -0.2, 0.3, 0.9, 0.4, -0.6, 0.3, 1.2, -0.5, 0.7, 0.2,
    ];
    free.normalize_configuration(&mut q);
    check(&free, &q);
}
