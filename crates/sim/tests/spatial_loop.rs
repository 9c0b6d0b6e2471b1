//! The closed loop on spatial trees from URDF: physics that must hold whatever the controller.

use spacearm_sim::plant::{Robot, TreePlant};
use spacearm_sim::scenario::{Case, Resources, Scenario};

const INDUSTRIAL6: &str = include_str!("../../spatial/models/industrial6.urdf");
const SPACECRAFT7: &str = include_str!("../../spatial/models/spacecraft7.urdf");

fn case(text: &str, urdf: &str) -> Case {
    let scenario: Scenario = toml::from_str(text).unwrap();
    let res = Resources {
        urdf: Some((urdf.to_string(), "model.urdf".into())),
        ..Resources::default()
    };
    scenario.build("test", &res).unwrap()
}

fn tree(p: &std::sync::Arc<dyn Robot>) -> &spacearm_spatial::Model {
    &p.as_any().downcast_ref::<TreePlant>().unwrap().model
}

/// The spacecraft in orbit starts at rest and nothing outside acts on it: whatever the joint
/// torques of the fuzzy PID, the total momentum stays zero.
#[test]
fn total_momentum_stays_zero_in_orbit_under_the_closed_loop() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/spacecraft7-orbit.toml"
    ))
    .unwrap();
    let c = case(&text, SPACECRAFT7);
    let rec = c.run().unwrap();
    let m = tree(&c.plant);
    let mut d = m.data();
    let (q, v) = rec.final_state.split_at(m.nq());
    let h = m.momentum(&mut d, q, v).unwrap();
    let peak = rec.tau.iter().flatten().fold(0.0f64, |a, t| a.max(t.abs()));
    assert!(peak > 1.0, "the arm was driven ({peak} N·m)");
    assert!(h.linear.norm() < 1e-9, "linear momentum {}", h.linear);
    assert!(h.angular.norm() < 1e-9, "angular momentum {}", h.angular);
    // The base moved under the arm's reaction, and its quaternion stayed unit.
    assert!(rec.base_x.iter().chain(&rec.base_z).any(|x| x.abs() > 1e-6));
    for quat in &rec.base_quat {
        let n: f64 = quat.iter().map(|x| x * x).sum();
        assert!((n.sqrt() - 1.0).abs() < 1e-12);
    }
}

const GROUND: &str = r#"
[plant]
model = "industrial6.urdf"
base = "fixed"
g = 9.81

[trajectory]
kind = "circle"
radius = 0.15
period = 10.0

[ik]
posture = [0.0, -0.6, 1.4, 0.0, -0.8, 0.0]

[controller]
kind = "pid-gravity"
kp = [2000.0, 2500.0, 600.0, 4.0, 7.0, 0.3]
ki = [20.0, 25.0, 6.0, 0.04, 0.07, 0.003]
kd = [150.0, 180.0, 50.0, 0.35, 0.55, 0.02]
gravity_model_g = 9.81

[simulation]
duration = 10.0
"#;

/// The IK's joint references put the tool on the circle (forward kinematics of q_d is x_d), and
/// the fixed 6-joint arm with PID + gravity model tracks the circle to a few millimetres.
#[test]
fn fixed_arm_with_gravity_compensated_pid_tracks_a_reachable_circle() {
    let c = case(GROUND, INDUSTRIAL6);
    let m = tree(&c.plant);
    let frame = c.plant.end_effector();
    let mut d = m.data();
    let r = &c.reference;
    let (xd0, xd_half) = (r.x_world[0], r.x_world[r.t.len() / 2]);
    // Half a period later the tool is across the circle: a diameter, 0.3 m.
    assert!(((xd0 - xd_half).norm() - 0.3).abs() < 1e-9);
    // To within the damped IK's lag: the damping leaves (λ/σ)² of the path's velocity
    // (0.094 m/s) to the CLIK correction of gain 20/s; along the arm's weakest direction
    // (σ ≈ 0.15 m) that is a few tenths of a millimetre, a tenth of the tracking bound below.
    let mut worst = 0.0f64;
    for k in 0..r.t.len() {
        let x = m
            .frame_placement(&mut d, &r.q[k], frame)
            .unwrap()
            .translation;
        worst = worst.max((x - r.x_world[k]).norm());
    }
    assert!(
        worst < 5e-4,
        "forward kinematics of q_d is {worst} m off the path"
    );
    // q̇_d is the derivative of q_d (central differences).
    let dt = r.t[1];
    for k in (1..r.t.len() - 1).step_by(50) {
        for j in 0..6 {
            let fd = (r.q[k + 1][j] - r.q[k - 1][j]) / (2.0 * dt);
            assert!(
                (fd - r.qd[k][j]).abs() < 1e-4,
                "joint {j} at t = {}",
                r.t[k]
            );
        }
    }
    let rec = c.run().unwrap();
    let m = spacearm_sim::Metrics::of(&rec);
    assert!(
        m.max_task_error < 5e-3,
        "task error up to {} m",
        m.max_task_error
    );
    assert!(
        m.rms_task_error < 2e-3,
        "RMS task error {} m",
        m.rms_task_error
    );
}

/// With the exact ground gravity model and no feedback at all, a resting arm holding a pose
/// stays exactly there: G(q) from RNEA is the torque gravity needs.
#[test]
fn exact_gravity_model_holds_a_pose_without_feedback() {
    let text = GROUND
        .replace(
            "[trajectory]\nkind = \"circle\"\nradius = 0.15\nperiod = 10.0",
            "[trajectory]\nkind = \"point-to-point\"\nto = [0.0, 0.0, 0.0]\nstart = 100.0\nduration = 1.0",
        )
        .replace(
            "kp = [2000.0, 2500.0, 600.0, 4.0, 7.0, 0.3]\nki = [20.0, 25.0, 6.0, 0.04, 0.07, 0.003]\nkd = [150.0, 180.0, 50.0, 0.35, 0.55, 0.02]",
            "kp = 0.0\nki = 0.0\nkd = 0.0",
        )
        .replace("duration = 10.0", "duration = 2.0");
    let c = case(&text, INDUSTRIAL6);
    let rec = c.run().unwrap();
    let drift = rec.e.iter().flatten().fold(0.0f64, |a, e| a.max(e.abs()));
    assert!(drift < 1e-12, "the pose drifted by {drift} rad");
    // A 10 % wrong model lets it sag.
    let wrong = case(
        &text.replace("gravity_model_g = 9.81", "gravity_model_g = 8.8"),
        INDUSTRIAL6,
    );
    let rec = wrong.run().unwrap();
    let sag = rec.e.iter().flatten().fold(0.0f64, |a, e| a.max(e.abs()));
    assert!(sag > 1e-3, "sagged by only {sag} rad");
}

/// A released arm: after the release the momentum of the free system stays what it was just
/// after the release (the ground held it until then, nothing acts after).
#[test]
fn release_of_a_urdf_arm_switches_to_the_free_flyer() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/spacecraft7-release.toml"
    ))
    .unwrap();
    let c = case(&text, SPACECRAFT7);
    let rec = c.run().unwrap();
    let (k, orbit) = c.release.as_ref().unwrap();
    let m = tree(orbit);
    assert_eq!(rec.final_state.len(), m.nq() + m.nv());
    // Bolted before the release, moving after it.
    assert!(rec.base_x[..=*k].iter().all(|x| *x == 0.0));
    assert!(rec.base_x[k + 1..].iter().any(|x| *x != 0.0));
}

/// Every controller works per joint on a tree: the model-free ADRC and TDE (their defaults from
/// the tree's inertia at the start), the adaptive-gravity PID (its regressor G(q; 1) from RNEA)
/// and the fuzzy PID with relative scheduling all settle on the circle within 3 s.
#[test]
fn every_controller_runs_on_a_urdf_arm() {
    let pid_gains = "kp = [2000.0, 2500.0, 600.0, 4.0, 7.0, 0.3]\nki = [20.0, 25.0, 6.0, 0.04, 0.07, 0.003]\nkd = [150.0, 180.0, 50.0, 0.35, 0.55, 0.02]";
    for (kind, extra) in [
        ("adrc", ""),
        ("tde", ""),
        ("pid-adaptive-gravity", pid_gains),
        (
            "fuzzy-pid",
            &*format!(
                "{pid_gains}\ngravity_model_g = 9.81\n[controller.fuzzy]\nscheduling = \"relative\"\nk1 = 0.1\nk2 = 0.1\nk3 = 0.1"
            ),
        ),
    ] {
        let start = GROUND.find("[controller]").unwrap();
        let end = GROUND.find("[simulation]").unwrap();
        let text = format!(
            "{}[controller]\nkind = \"{kind}\"\n{extra}\n\n{}",
            &GROUND[..start],
            GROUND[end..].replace("duration = 10.0", "duration = 3.0")
        );
        let rec = case(&text, INDUSTRIAL6).run().unwrap();
        let m = spacearm_sim::Metrics::of(&rec);
        let worst = m.final_joint_error.iter().fold(0.0f64, |a, e| a.max(*e));
        assert!(worst < 0.01, "{kind}: final joint error {worst} rad");
    }
}

/// Ground to orbit with the generalized Jacobian: after the release the references come from
/// J* of the arm in orbit with the momentum the arm carries at the release, so once the
/// gravity estimate has fallen the tool is back on the circle in the inertial frame (the true
/// dynamics conserve that momentum on their own). References kept in the bus frame drift off
/// it with the bus; before the release the two are the same ground IK.
#[test]
fn released_arm_tracks_in_the_inertial_frame_through_the_generalized_jacobian() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/spacecraft7-ground-to-orbit.toml"
    ))
    .unwrap();
    let gj = case(&text, SPACECRAFT7);
    let base_frame = case(
        &text.replace("mode = \"generalized-jacobian\"", "mode = \"base-frame\""),
        SPACECRAFT7,
    );
    let k = gj.release.as_ref().unwrap().0;
    assert_eq!(gj.reference.q[..=k], base_frame.reference.q[..=k]);
    assert_ne!(gj.reference.q[k + 1], base_frame.reference.q[k + 1]);
    let (a, b) = (gj.run().unwrap(), base_frame.run().unwrap());
    let (rms_gj, last_gj) = crate::tracking::world_error_after(&a, 7.0);
    let (rms_bf, last_bf) = crate::tracking::world_error_after(&b, 7.0);
    assert!(
        rms_gj < 5e-3 && last_gj < 1e-2,
        "J*: {rms_gj} m RMS, {last_gj} m at the end"
    );
    assert!(
        rms_bf > 10.0 * rms_gj,
        "bus frame {rms_bf} m against J* {rms_gj} m"
    );
    assert!(last_bf > 5e-2, "bus frame ends {last_bf} m off");
    // The bus drifted: the inertial-frame tracking is not the ground's.
    let drift = a.base_x.last().unwrap().abs() + a.base_y.last().unwrap().abs();
    assert!(drift > 1e-3, "the bus moved {drift} m");
}

/// The work limit counts a step of a bigger plant as more work: 2.5e7 RK4 steps pass for the
/// planar arm (under 1e8) but not for the 13-velocity spacecraft, refused before any work.
#[test]
fn a_bigger_plant_may_take_fewer_steps_refused_before_the_run() {
    use spacearm_sim::closed_loop::{MAX_PLANT_STEPS, WorkLimit};
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/spacecraft7-orbit.toml"
    ))
    .unwrap()
    .replace("[simulation]\n", "[simulation]\nsubsteps = 5000\n")
    .replace("duration = 10.0", "duration = 50.0");
    let c = case(&text, SPACECRAFT7);
    let start = std::time::Instant::now();
    let err = c.run().unwrap_err().to_string();
    assert!(start.elapsed().as_secs() < 5, "refused before the run");
    assert!(
        err.contains("2.5e7 RK4 steps") && err.contains("for this plant"),
        "{err}"
    );
    // The planar plants keep the whole limit; (5/nv)² of it beyond five velocities.
    for nv in 1..=5 {
        assert_eq!(
            WorkLimit::default().for_plant(nv).steps_per_run,
            MAX_PLANT_STEPS
        );
    }
    let l13 = WorkLimit::default().for_plant(13).steps_per_run;
    assert!((l13 as f64 - 1e8 * 25.0 / 169.0).abs() < 200.0, "{l13}");
}

/// The tool's rotation along a fixed arm's reference, as the largest angle from its start
/// (rad), and the worst distance of the reference's forward kinematics from the path (m).
fn rotation_and_path_error(c: &Case) -> (f64, f64) {
    let m = tree(&c.plant);
    let frame = c.plant.end_effector();
    let mut d = m.data();
    let r = &c.reference;
    let (mut turn, mut off) = (0.0f64, 0.0f64);
    let mut start = None;
    for k in 0..r.t.len() {
        let x = m.frame_placement(&mut d, &r.q[k], frame).unwrap();
        let r0 = *start.get_or_insert(x.rotation);
        let rel = nalgebra::Rotation3::from_matrix_unchecked(r0.transpose() * x.rotation);
        turn = turn.max(rel.angle());
        off = off.max((x.translation - r.x_world[k]).norm());
    }
    (turn, off)
}

/// `ik.orientation = "held"`: the 6-joint arm keeps its tool's orientation of the start along
/// the whole circle (to the CLIK's lag), where the position task alone lets it turn by tenths
/// of a radian; the path is followed as closely either way. Refused on a planar arm and with a
/// release.
#[test]
fn a_held_orientation_keeps_the_tool_turned_as_it_started() {
    let held = GROUND.replace("[ik]\n", "[ik]\norientation = \"held\"\n");
    let (turn_free, off_free) = rotation_and_path_error(&case(GROUND, INDUSTRIAL6));
    let c = case(&held, INDUSTRIAL6);
    let (turn_held, off_held) = rotation_and_path_error(&c);
    assert!(turn_free > 0.05, "the free tool turns: {turn_free} rad");
    assert!(turn_held < 1e-3, "the held tool turns {turn_held} rad");
    assert!(off_held < 1e-3 && off_free < 1e-3, "{off_held} {off_free}");
    assert_eq!(
        c.resolved.ik.orientation,
        Some(spacearm_sim::scenario::IkOrientation::Held)
    );
    // It runs in closed loop.
    let rec = c.run().unwrap();
    assert!(rec.t.len() > 1);
    // The planar arm has no orientation to hold; a release is refused for now.
    let planar: Scenario = toml::from_str(
        "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n[ik]\norientation = \"held\"\n",
    )
    .unwrap();
    let e = planar
        .build("t", &Resources::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("ik.orientation"), "{e}");
    // On the free-flying spacecraft the generalized Jacobian's six rows hold it too: the
    // reference is built and the closed loop runs.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/spacecraft7-orbit.toml"
    ))
    .unwrap();
    let orbit = if text.contains("[ik]\n") {
        text.replace("[ik]\n", "[ik]\norientation = \"held\"\n")
    } else {
        text + "\n[ik]\norientation = \"held\"\n"
    };
    let c = case(&orbit, SPACECRAFT7);
    assert!(c.reference.q.iter().flatten().all(|q| q.is_finite()));
    c.run().unwrap();
}
