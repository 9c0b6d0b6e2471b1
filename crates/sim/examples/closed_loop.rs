//! The closed loop by hand, without a scenario file: the paper's two-link arm bolted to the
//! ground (a `Robot`), the joint references of eq. (9)'s circle by the closed-form IK, a PID
//! with gravity compensation read through the controller registry, 10 s simulated with
//! `Robot::simulate` (controller sampled every 10 ms, torque held, RK4 in between).
//!
//! `cargo run -p spacearm-sim --example closed_loop`

use std::collections::BTreeMap;

use spacearm_planar::{Elbow, Model, Mount};
use spacearm_sim::controllers::{BuildContext, read_section};
use spacearm_sim::plant::{Job, Robot};
use spacearm_sim::reference::{IkMode, joint_reference};
use spacearm_sim::settings::Integrator;
use spacearm_sim::trajectory::Trajectory;
use spacearm_sim::{Metrics, SimError};

fn main() -> Result<(), SimError> {
    let (dt, steps) = (0.01, 1000); // s, control periods
    let arm = Model::paper_table4(Mount::Fixed { g: 9.8 });
    let robot: &dyn Robot = &arm;

    // q_d, q̇_d, q̈_d at every sample: the circle through the 2-link closed-form IK.
    let reference = joint_reference(
        &arm,
        &Trajectory::paper_circle(),
        IkMode::BaseFrame,
        Elbow::Positive,
        [0.0; 3],
        dt,
        steps,
    )?;

    // A `[controller]` table as a scenario would hold it, read by its kind.
    let table: toml::Table =
        toml::from_str("kp = 250.0\nki = 1.0\nkd = 50.0\ngravity_model_g = 9.8")
            .expect("valid TOML");
    let spec = read_section("pid-gravity", table).map_err(|e| SimError::Invalid {
        key: format!("controller.{}", e.key),
        reason: e.reason,
    })?;
    let q_start = reference.q[0].clone();
    let files = BTreeMap::new();
    let context = BuildContext {
        plant: robot,
        q_start: &q_start,
        dt,
        torque_limit: None,
        files: &files,
    };
    let (controller, resolved) = spec.build(&context)?;
    // The spec with every default written out, as the resolved scenario shows it.
    let keys = resolved.to_table()?.to_string().replace('\n', "; ");
    println!("{} ({}): {keys}", resolved.kind(), resolved.description());

    // Start on the reference, at rest: x0 = [q; q̇].
    let x0: Vec<f64> = q_start.iter().copied().chain([0.0, 0.0]).collect();
    let job = Job {
        reference: &reference,
        controller: controller.as_ref(),
        x0: &x0,
        integrator: Integrator::Rk4 { substeps: 1 },
        release: None,
        torque_limit: None,
        progress: None,
        noise: None,
    };
    let record = robot.simulate(&job)?;
    let m = Metrics::of(&record);
    println!(
        "{} samples; RMS joint error {:.2e} rad, RMS end-effector error {:.2} mm, peak torque {:.1?} N·m",
        record.len(),
        spacearm_sim::metrics::worst(&m.rms_joint_error),
        1e3 * m.rms_task_error,
        m.max_abs_torque
    );
    Ok(())
}
