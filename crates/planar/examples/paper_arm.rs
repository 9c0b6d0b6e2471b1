//! The paper's two-link arm (Table 4) on the ground and in orbit: forward dynamics at one state,
//! then one second of motion under a constant shoulder torque, integrated with RK4.
//!
//! On the ground gravity pulls the arm down; in orbit the 40 kg base reacts to the torque, and
//! the arm's momentum stays what it was at the start (zero).
//!
//! `cargo run -p spacearm-planar --example paper_arm`

use spacearm_integrate::Rk4;
use spacearm_planar::{ArmOde, Model, ModelError, Mount};

fn main() -> Result<(), ModelError> {
    let (q1, q2) = (0.3, -0.4); // rad, counter-clockwise from +y
    let tau = [2.0, 0.0]; // N·m at the shoulder and the elbow

    for mount in [Mount::Fixed { g: 9.81 }, Mount::FreeFloating] {
        let model = Model::paper_table4(mount);
        let mut data = model.data();
        // Generalized coordinates: [q1, q2] on the ground, [x0, y0, θ0, q1, q2] in orbit.
        let mut q = vec![0.0; model.base_dofs()];
        q.extend([q1, q2]);
        let qd = vec![0.0; model.nq()];
        let qdd = model.forward_dynamics(&mut data, &q, &qd, &tau)?.to_vec();
        let label = if mount.is_free() { "orbit " } else { "ground" };
        println!("{label}: q̈ at rest = {qdd:.4?}");

        // The ODE state is [q; q̇]; the torque is held over each step (a zero-order hold).
        let mut ode = ArmOde::new(&model);
        ode.set_torque(&tau)?;
        let mut x: Vec<f64> = q.iter().chain(&qd).copied().collect();
        Rk4::new(&x).integrate(&mut ode, 0.0, &mut x, 1.0, 1000)?;

        let (q, qd) = x.split_at(model.nq());
        let tip = model.end_effector(&mut data, q)?;
        let energy =
            model.kinetic_energy(&mut data, q, qd)? + model.potential_energy(&mut data, q)?;
        println!(
            "{label}: after 1 s, q = {q:.4?}, end effector ({:.4}, {:.4}) m, energy {energy:.4} J",
            tip.x, tip.y
        );
        if mount.is_free() {
            let p = model.linear_momentum(&mut data, q, qd)?;
            let l = model.angular_momentum(&mut data, q, qd)?;
            println!(
                "{label}: momentum ({:.1e}, {:.1e}) kg·m/s, {l:.1e} kg·m²/s",
                p.x, p.y
            );
        }
    }
    Ok(())
}
