//! The study: its knobs, its score, its budget, and the shipped presets re-derived.

use spacearm_sim::study::{
    self, Budget, Contender, Environment, Presets, Variant, chattering, cost, resolved_start,
};
use spacearm_sim::tune::CmaEs;

#[test]
fn every_knob_reads_back_what_was_set_and_stays_inside_its_box() {
    let budget = Budget::default();
    for c in Contender::ALL {
        let mut spec = resolved_start(c, &budget).unwrap();
        for (i, k) in c.knobs().iter().enumerate() {
            let (lo, hi) = k.bounds();
            assert!(0.0 < lo && lo < hi, "{c:?} {k:?}");
            // A value inside the box, distinct per knob, so that a knob writing another's
            // field is caught below.
            let v = lo * (hi / lo).powf((i as f64 + 1.0) / (c.knobs().len() as f64 + 2.0));
            k.set(&mut spec, v);
        }
        for (i, k) in c.knobs().iter().enumerate() {
            let (lo, hi) = k.bounds();
            let v = lo * (hi / lo).powf((i as f64 + 1.0) / (c.knobs().len() as f64 + 2.0));
            assert_eq!(k.get(&spec), Some(v), "{c:?} {}", k.key());
        }
        // The controller so set is one the scenario layer accepts.
        let s = study::scenario(
            c.name(),
            &spec,
            &budget.torque_limit,
            Environment::Ground,
            Variant::Nominal,
        );
        s.build(c.name(), &Default::default()).unwrap();
    }
}

#[test]
fn chattering_counts_the_sign_changes_of_a_sine() {
    // sin(2π f t) over T seconds changes sign 2 f T times (sampled off its zeros).
    let signals = spacearm_sim::controller::Signals {
        per_joint: &[],
        scalar: &[],
    };
    let mut rec = spacearm_sim::Record::with_capacity(2, 1001, false, signals);
    let (f, dt) = (3.0, 0.01);
    for k in 0..1001 {
        let t = k as f64 * dt;
        rec.t.push(t);
        rec.tau[0].push((2.0 * std::f64::consts::PI * f * (t + dt / 2.0)).sin());
        rec.tau[1].push(1.0);
    }
    assert!(
        (chattering(&rec) - 2.0 * f).abs() < 0.11,
        "{}",
        chattering(&rec)
    );
}

#[test]
fn the_budget_caps_every_torque_and_the_shipped_presets_are_what_tuning_found() {
    let presets = Presets::shipped().unwrap();
    assert_eq!(presets.tuned.len(), Contender::ALL.len());
    let ev = study::evaluate(&presets, &|| {}).unwrap();
    for row in &ev.rows {
        let s = row.score.as_ref().unwrap();
        for (t, l) in s.peak_torque.iter().zip(&presets.budget.torque_limit) {
            assert!(
                t <= l,
                "{:?} {:?} {:?}: {t} > {l}",
                row.contender,
                row.environment,
                row.variant
            );
        }
    }
    // The recorded costs are reproduced by this code: the presets come from this search.
    for t in &presets.tuned {
        let c = Contender::from_name(&t.contender).unwrap();
        let again = cost(c, &t.controller, &presets.budget);
        assert!(
            (again - t.cost).abs() <= 1e-12 * t.cost,
            "{}: {again} vs {}",
            t.contender,
            t.cost
        );
        assert!(t.cost < t.start_cost, "{}", t.contender);
    }
    // The payload cannot be held on the ground within the budget, so those runs are excluded
    // from the verdicts, and in orbit it can.
    assert!(!ev.feasible(Environment::Ground, Variant::Payload));
    assert!(ev.feasible(Environment::Orbit, Variant::Payload));
}

#[test]
fn a_short_search_improves_on_the_start() {
    let budget = Budget::default();
    let search = CmaEs {
        max_evaluations: 30,
        ..CmaEs::default()
    };
    let tuned = study::tune(Contender::Tde, &budget, &search, |_| {}).unwrap();
    assert!(
        tuned.cost < tuned.start_cost,
        "{} vs {}",
        tuned.cost,
        tuned.start_cost
    );
    assert!(tuned.evaluations <= 30);
    // Its presets read back to themselves.
    let p = Presets {
        command: "test".into(),
        seed: 1,
        max_evaluations: 30,
        budget,
        tuned: vec![tuned],
    };
    assert_eq!(Presets::parse(&p.to_toml()).unwrap(), p);
}

#[test]
fn presets_naming_an_unknown_controller_are_an_error() {
    let text = Presets::shipped().unwrap().to_toml().replacen(
        "contender = \"pid\"",
        "contender = \"pdi\"",
        1,
    );
    let p = Presets::parse(&text).unwrap();
    let e = study::evaluate(&p, &|| {}).unwrap_err().to_string();
    assert!(e.contains("\"pdi\"") && e.contains("tde"), "{e}");
    assert!(Presets::parse("command = 1").is_err());
}
