//! The damped least-squares IK on planar arms of any number of links (the same algorithm as a
//! URDF tree's, through the one robot interface): its references put the end effector on the
//! path, and an exact computed torque then tracks the path in the world.

use spacearm_sim::Metrics;
use spacearm_sim::scenario::{IkSolver, Resources, Scenario};

/// The three-link arm of `examples/three-link-joint-space.toml` with a circle to track.
fn three_links(base: &str, extra: &str) -> String {
    format!(
        "[plant]\nbase = \"{base}\"\n\
         [plant.arm]\n\
         base = {{ mass = 40.0, inertia = 6.667, b = 0.5 }}\n\
         [[plant.arm.links]]\na = 0.5\nb = 0.5\nmass = 4.0\ninertia = 0.333\n\
         [[plant.arm.links]]\na = 0.4\nb = 0.4\nmass = 3.0\ninertia = 0.16\n\
         [[plant.arm.links]]\na = 0.25\nb = 0.25\nmass = 1.0\ninertia = 0.02\n\
         [trajectory]\nkind = \"circle\"\ncenter = [1.1, 1.2]\nradius = 0.3\nperiod = 10.0\n\
         [ik]\nposture = [-0.3, -0.6, -0.6]\n\
         [controller]\nkind = \"computed-torque\"\n\
         [simulation]\nduration = 10.0\n{extra}"
    )
}

fn case(text: &str) -> spacearm_sim::scenario::Case {
    let s: Scenario = toml::from_str(text).unwrap();
    s.build("dls", &Resources::default()).unwrap()
}

/// How far forward kinematics of the references strays from the desired end effector: the
/// base where it starts (the references are in its frame).
fn off_path(text: &str) -> f64 {
    let c = case(text);
    let plant = c.plant.as_ref();
    let mut ws = plant.workspace();
    let sizes = plant.sizes();
    let mut worst = 0.0f64;
    for (q_ref, x_des) in c.reference.q.iter().zip(&c.reference.x_world) {
        let mut q = c.x0[..sizes.nq].to_vec();
        q[sizes.joint_q..].copy_from_slice(q_ref);
        let x = plant.frame_placement(&mut ws, &q, 0).unwrap().translation;
        worst = worst.max((x - x_des).norm());
    }
    worst
}

/// The references put the end effector on the path up to the damped CLIK's lag, on the ground
/// and (in the base frame) on a free base displaced and turned; the lag shrinks as λ² when the
/// damping λ does.
#[test]
fn the_references_put_the_end_effector_on_the_path() {
    for (base, extra) in [
        ("fixed", ""),
        ("free", "[initial]\nbase = [0.2, -0.4, 0.3]\n"),
    ] {
        let c = case(&three_links(base, extra));
        assert_eq!(c.resolved.ik.solver, Some(IkSolver::Dls));
        let off = off_path(&three_links(base, extra));
        assert!(off < 2e-3, "{base}: reference off the path by {off:e} m");
    }
    let damped = |lambda: f64| {
        off_path(
            &three_links("fixed", "").replace("[ik]\n", &format!("[ik]\ndamping = {lambda}\n")),
        )
    };
    let (a, b) = (damped(0.05), damped(0.005));
    assert!(b < a / 20.0, "λ = 0.05: {a:e} m, λ = 0.005: {b:e} m");
}

#[test]
fn computed_torque_tracks_the_circle_through_them_on_the_ground() {
    let rec = case(&three_links("fixed", "")).run().unwrap();
    let m = Metrics::of(&rec);
    // The arm starts at rest where its reference already moves: a transient of a few mm that
    // the error dynamics (ω_n = 10 rad/s) remove, leaving the reference's own CLIK lag.
    assert!(m.final_task_error < 5e-4, "{m:?}");
    assert!(m.rms_task_error < 2e-3, "{m:?}");
    let after = rec.t.iter().position(|t| *t >= 2.0).unwrap();
    for e in &rec.e {
        let late = e[after..].iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(late < 1e-3, "{late}");
    }
}

#[test]
fn the_closed_form_is_the_two_link_arms_and_says_so() {
    let text = three_links("fixed", "").replace("[ik]\n", "[ik]\nsolver = \"closed-form\"\n");
    let s: Scenario = toml::from_str(&text).unwrap();
    let e = s
        .build("cf", &Resources::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("ik.solver") && e.contains("3 links"), "{e}");
}
