//! Load a scenario file (by default the shipped `examples/pid-ground.toml`: the paper's PID
//! with gravity compensation on the ground), run it, and print its metrics. Nothing is written.
//!
//! `cargo run -p spacearm-scenario --example run_scenario [-- SCENARIO.toml]`

use std::path::PathBuf;

use spacearm_scenario::load::load_case;
use spacearm_sim::Metrics;

fn main() -> anyhow::Result<()> {
    let path = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/pid-ground.toml"),
        PathBuf::from,
    );
    // Parses the TOML, reads the files it names (relative to it), validates every section:
    // a bad value is an error with the file, line and key.
    let case = load_case(&path)?;
    println!(
        "{}: {} joints, {} control samples",
        case.name,
        case.plant.sizes().joints,
        case.reference.t.len()
    );

    let record = case.run()?;
    let m = Metrics::of(&record);
    println!(
        "end-effector error: RMS {:.4} mm, max {:.4} mm, last second {:.4} mm",
        1e3 * m.rms_task_error,
        1e3 * m.max_task_error,
        1e3 * m.final_task_error
    );
    for (j, (rms, tau)) in m.rms_joint_error.iter().zip(&m.max_abs_torque).enumerate() {
        println!(
            "joint {}: RMS error {:.3e} rad, peak torque {tau:.2} N·m",
            j + 1,
            rms
        );
    }

    // The scenario with every default filled in: here the start the IK found on the path.
    println!(
        "initial q = {:?} rad",
        case.resolved.initial.q.unwrap_or_default()
    );
    Ok(())
}
