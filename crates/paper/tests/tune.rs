//! Nelder–Mead on functions whose minima are known in closed form.

use proptest::prelude::*;
use spacearm_tune::{Bounds, NelderMead, Stop};

fn rosenbrock(x: &[f64]) -> f64 {
    (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
}

#[test]
fn finds_the_rosenbrock_valley_floor_from_the_classic_start() {
    let bounds = Bounds::new(vec![-2.0, -2.0], vec![2.0, 3.0]).unwrap();
    let nm = NelderMead {
        max_iterations: 2000,
        value_tolerance: 1e-16,
        size_tolerance: 1e-10,
        ..NelderMead::default()
    };
    let out = nm.minimize(rosenbrock, &bounds, &[-1.2, 1.0], |_| {});
    assert_eq!(out.stop, Stop::Converged);
    assert!(
        (out.x[0] - 1.0).abs() < 1e-5 && (out.x[1] - 1.0).abs() < 1e-5,
        "{:?}",
        out.x
    );
    assert!(out.value < 1e-10);
}

#[test]
fn the_best_value_never_gets_worse_and_every_trial_stays_in_the_box() {
    let bounds = Bounds::new(vec![0.0, -1.0, 2.0], vec![1.0, 1.0, 5.0]).unwrap();
    let inside = |x: &[f64]| {
        x.iter()
            .zip(bounds.lo.iter().zip(&bounds.hi))
            .all(|(v, (l, h))| l <= v && v <= h)
    };
    let mut history = Vec::new();
    let out = NelderMead::default().minimize(
        |x| {
            assert!(inside(x), "trial {x:?} outside the box");
            // Unconstrained minimum (3, 0.2, 1) lies outside in x0 and x2.
            (x[0] - 3.0).powi(2) + 4.0 * (x[1] - 0.2).powi(2) + (x[2] - 1.0).powi(2)
        },
        &bounds,
        &[0.5, 0.0, 3.0],
        |s| history.push(s.best().1),
    );
    assert!(history.windows(2).all(|w| w[1] <= w[0]));
    // The constrained minimum is on the faces x0 = 1, x2 = 2.
    assert!(
        (out.x[0] - 1.0).abs() < 1e-6 && (out.x[2] - 2.0).abs() < 1e-6,
        "{:?}",
        out.x
    );
    assert!((out.x[1] - 0.2).abs() < 1e-4);
}

#[test]
fn failed_evaluations_are_the_worst_vertex_not_an_abort() {
    // A "closed loop" that diverges (NaN or +inf) past 0.6, with its best point just before:
    // the growing steps from the start overshoot into the failures and must come back.
    let bounds = Bounds::new(vec![0.0], vec![1.0]).unwrap();
    let mut failures = 0;
    let out = NelderMead::default().minimize(
        |x| match x[0] {
            v if v > 0.8 => {
                failures += 1;
                f64::NAN
            }
            v if v > 0.6 => {
                failures += 1;
                f64::INFINITY
            }
            v => (v - 0.55).powi(2),
        },
        &bounds,
        &[0.05],
        |_| {},
    );
    assert!(failures > 0, "the test must reach the failing region");
    assert!((out.x[0] - 0.55).abs() < 1e-4, "{:?}", out.x);
}

#[test]
fn bad_bounds_are_refused_with_the_coordinate() {
    assert!(
        Bounds::new(vec![0.0], vec![0.0])
            .unwrap_err()
            .contains("coordinate 1")
    );
    assert!(
        Bounds::new(vec![0.0, 1.0], vec![1.0, f64::NAN])
            .unwrap_err()
            .contains("coordinate 2")
    );
    assert!(Bounds::new(vec![0.0], vec![1.0, 2.0]).is_err());
    assert!(Bounds::new(vec![], vec![]).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn convex_quadratics_reach_their_minimiser(
        centre in prop::collection::vec(-0.9..0.9f64, 1..5),
        scale in prop::collection::vec(0.2..5.0f64, 5),
        start in prop::collection::vec(-1.0..1.0f64, 5),
    ) {
        let n = centre.len();
        let bounds = Bounds::new(vec![-1.0; n], vec![1.0; n]).unwrap();
        let nm = NelderMead { max_iterations: 5000, value_tolerance: 1e-18, size_tolerance: 1e-9, ..NelderMead::default() };
        let f = |x: &[f64]| x.iter().zip(&centre).zip(&scale).map(|((v, c), s)| s * (v - c).powi(2)).sum::<f64>();
        let out = nm.minimize(f, &bounds, &start[..n], |_| {});
        for (v, c) in out.x.iter().zip(&centre) {
            prop_assert!((v - c).abs() < 1e-4, "{:?} vs {centre:?}", out.x);
        }
    }
}

#[test]
fn the_outcome_is_never_worse_than_the_start_even_with_bounds_wider_than_the_start() {
    // With bounds 1..1e300 the sine change of variables rounds a start of 250 onto 1: the
    // simplex then never sees 250, whose cost is the lowest here. The outcome must be the
    // best point evaluated, the start included.
    let bounds = Bounds::new(vec![1.0], vec![1e300]).unwrap();
    let f = |x: &[f64]| (x[0].ln() - 250f64.ln()).powi(2);
    let mut first = None;
    let out = NelderMead {
        max_iterations: 5,
        ..NelderMead::default()
    }
    .minimize(
        |x| {
            first.get_or_insert(x[0]);
            f(x)
        },
        &bounds,
        &[250.0],
        |_| {},
    );
    assert_eq!(first, Some(250.0), "the start is evaluated exactly");
    assert!(out.value <= f(&[250.0]), "{} > start", out.value);
    assert_eq!(f(&out.x), out.value);
}

fn metrics(rms: [f64; 2], last: [f64; 2], task: f64, torque: [f64; 2]) -> spacearm_sim::Metrics {
    spacearm_sim::Metrics {
        rms_joint_error: rms.to_vec(),
        max_joint_error: rms.to_vec(),
        final_joint_error: last.to_vec(),
        rms_task_error: task,
        max_task_error: task,
        final_task_error: task,
        max_abs_torque: torque.to_vec(),
        rms_torque: torque.to_vec(),
        kp_range: vec![],
        ki_range: vec![],
        kd_range: vec![],
        base_displacement: None,
        base_rotation: None,
        fuzzy_fallbacks: 0,
        fuzzy_saturations: 0,
        torque_limited_samples: 0,
        final_gravity_estimate: None,
    }
}

#[test]
fn a_point_costs_its_worst_scenario_and_infinity_if_one_failed() {
    use spacearm_tune::objective::{Cost, Objective};
    let ground = metrics([0.02, 0.01], [0.03, 0.0], 0.05, [40.0, 10.0]);
    let orbit = metrics([0.001, 0.004], [0.002, 0.001], 0.2, [2.0, 1.0]);
    let by = |cost, effort| Objective { cost, effort };
    assert_eq!(
        by(Cost::Rms, 0.0).point_cost([Some(&ground), Some(&orbit)]),
        0.02
    );
    assert_eq!(
        by(Cost::Final, 0.0).point_cost([Some(&ground), Some(&orbit)]),
        0.03
    );
    assert_eq!(
        by(Cost::Task, 0.0).point_cost([Some(&ground), Some(&orbit)]),
        0.2
    );
    // The effort term adds W × the worst joint's RMS torque to each run before the maximum.
    let with_effort = by(Cost::Task, 0.01).point_cost([Some(&ground), Some(&orbit)]);
    assert!((with_effort - (0.05 + 0.4f64).max(0.2 + 0.02)).abs() < 1e-15);
    assert_eq!(
        by(Cost::Rms, 0.0).point_cost([Some(&ground), None]),
        f64::INFINITY
    );
    // A run whose cost is not a number is as bad as a failed one, not ignored by the maximum.
    let nan = metrics([f64::NAN, 0.0], [0.0, 0.0], 0.0, [0.0, 0.0]);
    assert_eq!(
        by(Cost::Rms, 0.0).point_cost([Some(&nan), Some(&orbit)]),
        f64::INFINITY
    );
    assert_eq!("final".parse::<Cost>(), Ok(Cost::Final));
    assert!("best".parse::<Cost>().unwrap_err().contains("rms"));
}

mod cma_es {
    use spacearm_tune::{Bounds, CmaEs, CmaStop};

    fn rastrigin(x: &[f64]) -> f64 {
        10.0 * x.len() as f64
            + x.iter()
                .map(|v| v * v - 10.0 * (std::f64::consts::TAU * v).cos())
                .sum::<f64>()
    }

    #[test]
    fn finds_the_minimum_of_a_shifted_ellipsoid_to_high_accuracy() {
        let n = 6;
        let bounds = Bounds::new(vec![-5.0; n], vec![5.0; n]).unwrap();
        let f = |x: &[f64]| {
            x.iter()
                .enumerate()
                .map(|(i, v)| 10f64.powi(i as i32) * (v - 1.0 - 0.1 * i as f64).powi(2))
                .sum::<f64>()
        };
        let cma = CmaEs {
            max_evaluations: 20_000,
            max_restarts: 0,
            ..CmaEs::default()
        };
        let out = cma.minimize(f, &bounds, &[-3.0; 6], |_| {});
        assert!(out.value < 1e-10, "{} at {:?}", out.value, out.x);
        for (i, v) in out.x.iter().enumerate() {
            assert!((v - 1.0 - 0.1 * i as f64).abs() < 1e-5, "{:?}", out.x);
        }
    }

    #[test]
    fn follows_the_rosenbrock_valley() {
        let bounds = Bounds::new(vec![-2.0; 4], vec![2.0; 4]).unwrap();
        let f = |x: &[f64]| {
            x.windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
                .sum::<f64>()
        };
        let out = CmaEs {
            max_evaluations: 30_000,
            ..CmaEs::default()
        }
        .minimize(f, &bounds, &[-1.2, 1.0, -1.2, 1.0], |_| {});
        assert!(out.value < 1e-8, "{} at {:?}", out.value, out.x);
    }

    #[test]
    fn restarts_leave_a_local_basin_that_a_local_search_would_stay_in() {
        // Rastrigin has a local minimum at every integer point; start far out.
        let bounds = Bounds::new(vec![-5.12; 2], vec![5.12; 2]).unwrap();
        let out = CmaEs {
            seed: 7,
            max_evaluations: 20_000,
            max_restarts: 9,
            ..CmaEs::default()
        }
        .minimize(rastrigin, &bounds, &[4.0, -3.0], |_| {});
        assert!(
            out.value < 1e-8,
            "{} at {:?} after {} runs",
            out.value,
            out.x,
            out.runs
        );
        assert!(out.runs > 1, "the restarts did the work");
    }

    #[test]
    fn a_seed_fixes_the_search_and_the_box_is_never_left() {
        let bounds = Bounds::new(vec![0.0, -1.0], vec![1.0, 3.0]).unwrap();
        let inside = |x: &[f64]| {
            x.iter()
                .zip(&bounds.lo)
                .zip(&bounds.hi)
                .all(|((v, l), h)| l <= v && v <= h)
        };
        let f = |x: &[f64]| {
            assert!(inside(x), "{x:?} outside the box");
            (x[0] - 2.0).powi(2) + (x[1] - 0.5).powi(2)
        };
        let run = |seed| {
            let mut history = Vec::new();
            let out = CmaEs {
                seed,
                max_evaluations: 500,
                ..CmaEs::default()
            }
            .minimize(f, &bounds, &[0.5, 0.0], |g| history.push(g.best_value));
            (out.x, history)
        };
        let (a, ha) = run(3);
        let (b, hb) = run(3);
        assert_eq!(a, b);
        assert_eq!(ha, hb);
        assert!(
            ha.windows(2).all(|w| w[1] <= w[0]),
            "the best never gets worse"
        );
        // The constrained minimum lies on the face x0 = 1.
        assert!(
            (a[0] - 1.0).abs() < 1e-6 && (a[1] - 0.5).abs() < 1e-4,
            "{a:?}"
        );
    }

    /// Every point a search samples, generation by generation (each generation's points
    /// sorted, as they are evaluated in parallel), and its outcome.
    fn trace(
        seed: u64,
        f: fn(&[f64]) -> f64,
        x0: &[f64],
    ) -> (Vec<Vec<f64>>, spacearm_tune::CmaOutcome) {
        let bounds = Bounds::new(vec![-5.12; 2], vec![5.12; 2]).unwrap();
        let seen = std::sync::Mutex::new(Vec::new());
        let mut generations = Vec::new();
        let out = CmaEs {
            seed,
            max_evaluations: 3000,
            max_restarts: 5,
            ..CmaEs::default()
        }
        .minimize(
            |x| {
                seen.lock().unwrap().push(x.to_vec());
                f(x)
            },
            &bounds,
            x0,
            |_| {
                let mut g = std::mem::take(&mut *seen.lock().unwrap());
                // The start point is evaluated first whatever the seed: not a sample.
                g.retain(|p| p != x0);
                g.sort_by(|a, b| a.partial_cmp(b).unwrap());
                generations.extend(g);
            },
        );
        (generations, out)
    }

    #[test]
    fn different_seeds_search_differently_and_one_seed_searches_the_same_way() {
        let sphere = |x: &[f64]| (x[0] - 1.0).powi(2) + (x[1] + 2.0).powi(2);
        let (a, out_a) = trace(1, sphere, &[4.0, 4.0]);
        let (again, out_again) = trace(1, sphere, &[4.0, 4.0]);
        let (b, out_b) = trace(2, sphere, &[4.0, 4.0]);
        assert_eq!(a, again, "the same seed, the same points");
        assert_eq!((out_a.x.clone(), out_a.runs), (out_again.x, out_again.runs));
        // Another seed samples other points from the first generation on...
        assert_eq!(a[0].len(), 2);
        let first = CmaEs::default().first_population(2);
        assert!(a[..first].iter().zip(&b[..first]).all(|(p, q)| p != q));
        // ...and both find the sphere's one minimum, (1, −2).
        for out in [&out_a, &out_b] {
            assert!(
                (out.x[0] - 1.0).abs() < 1e-5 && (out.x[1] + 2.0).abs() < 1e-5,
                "{:?}",
                out.x
            );
        }
        // On Rastrigin the restarts begin at random points: the seeds take other routes.
        let (ra, _) = trace(1, rastrigin, &[4.0, -3.0]);
        let (rb, _) = trace(2, rastrigin, &[4.0, -3.0]);
        assert_ne!(ra, rb);
    }

    #[test]
    fn the_first_population_is_hansens_default_unless_given() {
        // λ = 4 + ⌊3 ln n⌋: 4 at n = 1, 6 at n = 2 (3 ln 2 = 2.08), 10 at n = 10 (6.91),
        // 17 at n = 100 (13.8).
        let cma = CmaEs::default();
        for (n, lambda) in [(1, 4), (2, 6), (10, 10), (100, 17)] {
            assert_eq!(cma.first_population(n), lambda, "n = {n}");
        }
        let given = CmaEs {
            population: 12,
            ..CmaEs::default()
        };
        assert_eq!(given.first_population(2), 12);
        // The first generation of a search has that many points.
        let (points, _) = trace(1, rastrigin, &[4.0, -3.0]);
        let bounds = Bounds::new(vec![-5.12; 2], vec![5.12; 2]).unwrap();
        let mut first = 0;
        CmaEs {
            max_evaluations: 100,
            ..CmaEs::default()
        }
        .minimize(rastrigin, &bounds, &[4.0, -3.0], |g| {
            if first == 0 {
                first = g.evaluations;
            }
        });
        assert_eq!(first, 1 + 6, "the start point, then λ = 6");
        assert!(points.len() > 6);
        assert!(!points.contains(&vec![4.0, -3.0]));
    }

    #[test]
    fn failed_points_rank_last_and_the_budget_is_kept() {
        let bounds = Bounds::new(vec![0.0], vec![1.0]).unwrap();
        let f = |x: &[f64]| {
            if x[0] > 0.6 {
                f64::NAN
            } else {
                (x[0] - 0.55).powi(2)
            }
        };
        let out = CmaEs {
            max_evaluations: 300,
            ..CmaEs::default()
        }
        .minimize(f, &bounds, &[0.1], |_| {});
        assert!((out.x[0] - 0.55).abs() < 1e-4, "{:?}", out.x);
        assert!(out.evaluations <= 300);
        assert!(matches!(
            out.stop,
            CmaStop::MaxEvaluations | CmaStop::Converged
        ));
    }
}

/// A whole tuning session as `spacearm tune` runs it, from the library alone: the PD gain of
/// the paper's ground PID over two scenarios (the ground and the Moon), the worst of the two
/// minimised. The history starts at the start point, the best is never worse than it, and a
/// larger kp lowers the error of a gravity-loaded PD (e ≈ G/kp): the search moves kp up.
#[test]
fn a_session_tunes_scenario_keys_from_the_start_point() {
    use spacearm_scenario::load::Template;
    use spacearm_tune::NelderMead;
    use spacearm_tune::objective::{Cost, Objective};
    use spacearm_tune::session::{Param, Problem, case, evaluate, search, start_value};
    let path = std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/pid-ground.toml"
    ));
    let ground = Template::load(path).unwrap();
    let mut moon = Template::load(path).unwrap();
    moon.set("--set", "plant.g", toml::Value::Float(1.62))
        .unwrap();
    moon.set("--set", "name", toml::Value::String("moon".into()))
        .unwrap();
    let sources = [ground, moon];
    let params = [Param {
        key: "controller.kp".into(),
        lo: 50.0,
        hi: 2000.0,
    }];
    let first = case(&sources[0], (&[], "param"), &[]).unwrap();
    let x0 = vec![start_value(&first, "controller.kp", "param").unwrap()];
    let objective = Objective {
        cost: Cost::Rms,
        effort: 0.0,
    };
    let problem = Problem {
        sources: &sources,
        params: &params,
        origin: "param",
        objective: &objective,
    };
    let start = evaluate(&problem, &x0);
    assert!(start.runs.iter().all(Result::is_ok) && start.cost.is_finite());
    let bounds = Bounds::new(vec![50.0], vec![2000.0]).unwrap();
    let ticks = std::cell::Cell::new(0);
    let solver = NelderMead {
        max_iterations: 6,
        ..NelderMead::default()
    };
    let found = search(&problem, &bounds, (&x0, start.cost), &solver, &|_: &str| {
        ticks.set(ticks.get() + 1);
    });
    assert_eq!(
        found.history[0],
        (0, 0, start.cost, x0.clone()),
        "row 0 is the start"
    );
    assert!(
        found.value <= start.cost,
        "{} > {}",
        found.value,
        start.cost
    );
    assert!(
        found.x[0] > x0[0],
        "a stiffer PD holds the arm closer: kp {} from {}",
        found.x[0],
        x0[0]
    );
    assert_eq!(ticks.get(), found.history.len() - 1);
    assert_eq!(found.failed, 0);
}
