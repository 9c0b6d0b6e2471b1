//! The model-free controllers on one-joint plants whose answers are known: ADRC's observer
//! finds a constant disturbance at the rate its bandwidth sets; TDE knows a constant load after
//! one control period.

use spacearm_sim::controller::{Command, Controller, Measurement};
use spacearm_sim::controllers::adrc::law::{Adrc, FalGains, fal};
use spacearm_sim::controllers::tde::law::Tde;

/// A rigid joint J q̈ = τ + d under torque held over each period, integrated exactly; the
/// controller regulates it at q = 0. Returns the controller's published signal per sample.
fn regulate<C: Controller>(c: &C, inertia: f64, load: f64, dt: f64, samples: usize) -> Vec<f64> {
    let mut state = c.new_state();
    let (mut q, mut qd) = (0.3, 0.0);
    let (mut tau, mut signal, mut scalar) = ([0.0], vec![0.0; c.signals().per_joint.len()], vec![]);
    let mut published = Vec::with_capacity(samples);
    for k in 0..samples {
        let m = Measurement {
            t: k as f64 * dt,
            dt,
            q_des: &[0.0],
            qd_des: &[0.0],
            qdd_des: &[0.0],
            q: &[q],
            qd: &[qd],
        };
        let mut cmd = Command {
            tau: &mut tau,
            per_joint: &mut signal,
            scalar: &mut scalar,
        };
        c.update(&mut state, &m, &mut cmd).unwrap();
        c.applied(&mut state, cmd.tau);
        published.push(signal[0]);
        let a = (tau[0] + load) / inertia;
        q += qd * dt + 0.5 * a * dt * dt;
        qd += a * dt;
    }
    published
}

fn adrc(b0: f64, wo: f64, wc: f64) -> Adrc {
    Adrc {
        b0: vec![b0],
        observer_bandwidth: vec![wo],
        controller_bandwidth: vec![wc],
        fal: None,
    }
}

/// First sample after which the relative estimation error stays below `tol`.
fn settled(estimate: &[f64], truth: f64, tol: f64) -> usize {
    estimate
        .iter()
        .rposition(|z| ((z - truth) / truth).abs() > tol)
        .map_or(0, |k| k + 1)
}

#[test]
fn the_extended_state_observer_finds_a_constant_disturbance_at_the_rate_its_bandwidth_sets() {
    // J = 2 kg m², b0 = 1/J exactly: the total disturbance is f = d / J.
    let (inertia, load, dt) = (2.0, -7.0, 1e-3);
    let f = load / inertia;
    for wo in [20.0, 40.0] {
        let z3 = regulate(&adrc(1.0 / inertia, wo, 5.0), inertia, load, dt, 4000);
        let last = *z3.last().unwrap();
        assert!(
            ((last - f) / f).abs() < 1e-6,
            "ω_o = {wo}: z3 = {last}, f = {f}"
        );
    }
    // Triple pole at −ω_o: the error falls as (ω_o t)² e^(−ω_o t), so doubling ω_o halves the
    // time to any given accuracy.
    let t_slow = settled(
        &regulate(&adrc(0.5, 20.0, 5.0), inertia, load, dt, 4000),
        f,
        1e-3,
    );
    let t_fast = settled(
        &regulate(&adrc(0.5, 40.0, 5.0), inertia, load, dt, 4000),
        f,
        1e-3,
    );
    let ratio = t_fast as f64 / t_slow as f64;
    assert!(
        (0.4..0.6).contains(&ratio),
        "{t_fast} vs {t_slow} samples: ratio {ratio}"
    );
    // And that time is what (ω_o t)² e^(−ω_o t) predicts, within the observer's transient
    // from its start (a few 1/ω_o): about 11/ω_o for 1e-3.
    let t = t_slow as f64 * dt * 20.0;
    assert!((6.0..16.0).contains(&t), "settled at ω_o t = {t}");
}

#[test]
fn an_adrc_with_the_wrong_input_gain_still_finds_the_total_disturbance() {
    // b0 off by 40 %: the part of the input it gets wrong joins f, and the observer tracks it.
    let (inertia, load, dt) = (2.0, 3.0, 1e-3);
    let z3 = regulate(&adrc(0.3, 40.0, 5.0), inertia, load, dt, 6000);
    // At rest on target the input balances the load: τ = −d, so f = (d + τ)/J − b0 τ = b0 d.
    let f = 0.3 * load;
    assert!(
        ((z3.last().unwrap() - f) / f).abs() < 1e-4,
        "{:?}",
        z3.last()
    );
}

#[test]
fn the_fal_observer_finds_a_constant_disturbance_in_the_loop() {
    // Han's fal gains: at rest on target the observer's corrections vanish only when
    // z₃ = f = d/J, whatever the nonlinearity, so the estimate must end there; sampled at
    // 1 ms and at the paper's 10 ms, with a narrow and a wide linear zone.
    let (inertia, load) = (2.0, -7.0);
    let f = load / inertia;
    for (dt, wo, wc) in [(1e-3, 40.0, 5.0), (0.01, 40.0, 10.0)] {
        for delta in [0.01, 0.1] {
            let c = Adrc {
                fal: Some(FalGains { delta }),
                ..adrc(1.0 / inertia, wo, wc)
            };
            let samples = (6.0 / dt) as usize;
            let z3 = regulate(&c, inertia, load, dt, samples);
            let last = *z3.last().unwrap();
            assert!(
                ((last - f) / f).abs() < 1e-6,
                "dt {dt}, δ {delta}: z3 = {last}, f = {f}"
            );
            if dt == 1e-3 && delta == 0.01 {
                // Inside its zone fal(e, α, δ) = δ^(α−1) e: gains δ^(−1/2) and δ^(−3/4) times
                // the linear ones, so the small-error end of the transient is faster.
                let linear = settled(
                    &regulate(&adrc(1.0 / inertia, wo, wc), inertia, load, dt, samples),
                    f,
                    1e-3,
                );
                let nonlinear = settled(&z3, f, 1e-3);
                assert!(nonlinear < linear, "{nonlinear} vs {linear} samples");
            }
        }
    }
}

#[test]
fn fal_is_continuous_odd_and_linear_inside_its_zone() {
    for alpha in [1.0, 0.5, 0.25] {
        let delta = 0.01;
        assert!((fal(delta, alpha, delta) - fal(delta * (1.0 + 1e-12), alpha, delta)).abs() < 1e-9);
        assert_eq!(fal(-0.3, alpha, delta), -fal(0.3, alpha, delta));
        assert!((fal(0.004, alpha, delta) / fal(0.002, alpha, delta) - 2.0).abs() < 1e-12);
    }
    assert_eq!(fal(0.7, 1.0, 0.01), 0.7);
}

#[test]
fn time_delay_estimation_knows_a_constant_load_after_one_period() {
    let (inertia, load, dt) = (1.5, 4.0, 0.01);
    let tde = Tde {
        inertia: vec![inertia],
        bandwidth: vec![10.0],
    };
    let h = regulate(&tde, inertia, load, dt, 300);
    // τ = M̄ q̈ + H with the plant J q̈ = τ + d and M̄ = J: H = −d, exactly, from sample 1 on.
    assert_eq!(h[0], 0.0, "nothing is known before the first period");
    for (k, v) in h.iter().enumerate().skip(1) {
        assert!((v + load).abs() <= 1e-12 * load, "sample {k}: {v}");
    }
}

#[test]
fn time_delay_estimation_with_a_smaller_inertia_estimate_still_regulates() {
    // M̄ = J/2: H now carries (J − M̄) q̈ as well, and the loop stays stable (|1 − M̄/J| < 1).
    let (inertia, load, dt) = (1.5, 4.0, 0.01);
    let tde = Tde {
        inertia: vec![inertia / 2.0],
        bandwidth: vec![10.0],
    };
    let h = regulate(&tde, inertia, load, dt, 1000);
    assert!((h.last().unwrap() + load).abs() < 1e-6, "{:?}", h.last());
}

mod on_the_paper_arm {
    use spacearm_sim::metrics::worst;
    use spacearm_sim::paper::TRACK_TOLERANCE;
    use spacearm_sim::scenario::{Resources, Scenario};
    use spacearm_sim::{Metrics, SimError};

    fn run(text: &str) -> Result<Metrics, SimError> {
        let s: Scenario = toml::from_str(text).unwrap();
        let case = s.build("t", &Resources::default())?;
        Ok(Metrics::of(&case.run()?))
    }

    /// With the defaults derived from the arm, both model-free controllers track the paper's
    /// circle on the ground and in orbit ("tracks well": RMS and final error within 0.01 rad).
    #[test]
    fn the_defaults_track_the_circle_on_the_ground_and_in_orbit() {
        for kind in ["adrc", "tde"] {
            for base in ["fixed", "free"] {
                let m = run(&format!(
                    "[plant]\nbase = \"{base}\"\n[controller]\nkind = \"{kind}\"\n"
                ))
                .unwrap();
                let (rms, last) = (worst(&m.rms_joint_error), worst(&m.final_joint_error));
                assert!(
                    rms <= TRACK_TOLERANCE && last <= TRACK_TOLERANCE,
                    "{kind} on {base}: {rms}, {last}"
                );
                assert!(m.kp_range.is_empty(), "no gains to report");
            }
        }
    }

    /// The resolved ADRC of a scenario on the paper's arm: (ω_c, ω_o, b₀) per joint.
    fn adrc_defaults(extra: &str) -> [Vec<f64>; 3] {
        let text = format!("[plant]\nbase = \"fixed\"\n{extra}\n[controller]\nkind = \"adrc\"\n");
        let s: Scenario = toml::from_str(&text).unwrap();
        let a = s
            .build("t", &Resources::default())
            .unwrap()
            .resolved
            .controller
            .get::<spacearm_sim::controllers::adrc::AdrcSpec>()
            .unwrap()
            .adrc
            .clone()
            .unwrap();
        let v = |g: Option<spacearm_sim::scenario::Gains>| match g {
            Some(spacearm_sim::scenario::Gains::PerJoint(v)) => v,
            other => panic!("{other:?}"),
        };
        [v(a.controller_bandwidth), v(a.observer_bandwidth), v(a.b0)]
    }

    #[test]
    fn the_adrc_defaults_follow_the_control_period_and_the_actuator_budget() {
        // Sampled at 0.01 s: ω_o = 0.4/dt = 40 rad/s (ω_o dt/2 = 0.2 rad of phase lost to the
        // held torque) and ω_c = ω_o/4 = 10 rad/s; at 0.02 s both halve.
        let [wc, wo, b0] = adrc_defaults("");
        for j in 0..2 {
            assert!(
                (wc[j] - 10.0).abs() < 1e-12 && (wo[j] - 40.0).abs() < 1e-12,
                "{wc:?} {wo:?}"
            );
        }
        let [wc, wo, _] = adrc_defaults("[simulation]\ndt = 0.02\nsubsteps = 20\n");
        for j in 0..2 {
            assert!(
                (wc[j] - 5.0).abs() < 1e-12 && (wo[j] - 20.0).abs() < 1e-12,
                "{wc:?} {wo:?}"
            );
        }
        // Weak actuators: ω_c is the bandwidth at which a 0.1 rad error asks for the whole
        // limit, M_jj ω_c² · 0.1 = τ_max (M_jj = 1/b₀), and the observer stays 4 ω_c.
        let [wc, wo, b0_weak] = adrc_defaults("torque_limit = [6.0, 1.0]");
        assert_eq!(b0_weak, b0, "b₀ is the arm's, whatever the actuators");
        for (j, limit) in [6.0, 1.0].into_iter().enumerate() {
            let full = wc[j] * wc[j] * 0.1 / b0[j];
            assert!(
                (full - limit).abs() < 1e-9 * limit,
                "joint {j}: {full} N·m vs {limit}"
            );
            assert!(wc[j] < 10.0 && (wo[j] - 4.0 * wc[j]).abs() < 1e-12);
        }
        // The study's budget (60 and 20 N·m) leaves the paper's arm at the sampling limit.
        let [wc, _, _] = adrc_defaults("torque_limit = [60.0, 20.0]");
        assert_eq!(wc, [10.0, 10.0], "b₀ = {b0:?}");
    }

    #[test]
    fn gains_and_models_of_other_kinds_are_refused_by_key() {
        // Keys of another kind are refused as the file is read, at their line.
        let parsed = |text: &str| {
            spacearm_sim::load::parse_toml::<Scenario>(std::path::Path::new("k.toml"), text)
                .map(|_| ())
                .unwrap_err()
                .to_string()
        };
        let head = "[plant]\nbase = \"fixed\"\n[controller]\n";
        let e = parsed(&format!("{head}kind = \"adrc\"\nkp = 100.0\n"));
        assert!(
            e.starts_with("k.toml:5:6: key controller.kp: unknown field"),
            "{e}"
        );
        let e = parsed(&format!("{head}kind = \"tde\"\ngravity_model_g = 9.8\n"));
        assert!(
            e.starts_with("k.toml:5:19: key controller.gravity_model_g"),
            "{e}"
        );
        let e = parsed(&format!("{head}kind = \"pid\"\n[controller.adrc]\n"));
        assert!(e.starts_with("k.toml:5:1: key controller.adrc"), "{e}");
        let key = |text: &str| match run(text) {
            Err(SimError::Invalid { key, .. }) => key,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            key(&format!(
                "{head}kind = \"adrc\"\n[controller.adrc]\nobserver_bandwidth = -1.0\n"
            )),
            "controller.adrc.observer_bandwidth[0]"
        );
    }
}
