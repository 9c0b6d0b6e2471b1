//! `Engine::evaluate` allocates nothing, on every path (counted by a global allocator, on the
//! measured thread only: the test harness allocates on its own threads meanwhile).

mod common;
#[path = "common/large.rs"]
mod large;

use common::*;
use spacearm_fuzzy::{Engine, EngineOptions, FuzzySystem, Resolution, parse_fis};
use spacearm_testkit::{CountingAllocator, allocations_during};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn smooth_system(agg: &str, defuzz: &str) -> FuzzySystem {
    let mut s = FuzzySystem::mamdani("smooth");
    s.inputs = vec![
        input("x", [-3.0, 3.0], seven(3.0)),
        input(
            "v",
            [-1.0, 1.0],
            vec![
                term("n", "sigmf", &[-4.0, 0.0]),
                term("p", "sigmf", &[4.0, 0.0]),
            ],
        ),
    ];
    s.outputs = vec![output(
        "y",
        [-2.0, 2.0],
        vec![
            term("a", "gaussmf", &[0.5, -1.0]),
            term("b", "gbellmf", &[0.6, 2.0, 0.0]),
            term("c", "pimf", &[0.2, 0.8, 1.2, 1.9]),
        ],
    )];
    s.rules = (0..7)
        .flat_map(|i| (0..2).map(move |j| rule(&[i + 1, j + 1], &[(i + j) % 3 + 1], 1.0, false)))
        .collect();
    s.aggregation_method = agg.into();
    s.defuzz_method = defuzz.into();
    s
}

/// fuzzylite's own shapes on both sides, its Einstein and Hamacher norms, OR rules too.
fn fuzzylite_system(and: &str, or: &str, imp: &str, agg: &str, defuzz: &str) -> FuzzySystem {
    let mut s = FuzzySystem::mamdani("fuzzylite");
    s.inputs = vec![
        input(
            "x",
            [-3.0, 3.0],
            vec![
                term("r", "rectangle", &[-2.0, 0.5]),
                term("s", "spike", &[0.0, 2.0]),
                term("c", "cosine", &[1.0, 3.0]),
                term("v", "concave", &[1.5, 3.0]),
            ],
        ),
        input(
            "v",
            [-1.0, 1.0],
            vec![
                term("b", "binary", &[0.0, 1.0]),
                term("n", "concave", &[0.0, -1.0]),
            ],
        ),
    ];
    s.outputs = vec![output(
        "y",
        [-2.0, 2.0],
        vec![
            term("a", "rectangle", &[-1.5, -0.5]),
            term("b", "cosine", &[0.0, 2.0]),
            term("c", "spike", &[1.0, 1.5]),
        ],
    )];
    s.rules = (0..4)
        .flat_map(|i| (0..2).map(move |j| rule(&[i + 1, j + 1], &[(i + j) % 3 + 1], 1.0, i == 3)))
        .collect();
    s.and_method = and.into();
    s.or_method = or.into();
    s.implication_method = imp.into();
    s.aggregation_method = agg.into();
    s.defuzz_method = defuzz.into();
    s
}

/// Allocations while `engine` (two inputs) evaluates 64 points spread over
/// [−3.3, 3.3] × [−1.1, 1.1], a little beyond the paper's universes, on one workspace.
fn allocations_over_the_grid(engine: &Engine) -> usize {
    let mut ws = engine.workspace();
    let mut out = vec![0.0; engine.num_outputs()];
    allocations_during(|| {
        for k in 0..64 {
            let x = [
                -3.3 + 6.6 * ((k as f64 * 0.618_034) % 1.0),
                -1.1 + 2.2 * ((k as f64 * 0.414_214) % 1.0),
            ];
            engine.evaluate(&x, &mut out, &mut ws).unwrap();
        }
    })
}

#[test]
fn evaluate_never_allocates() {
    let preset = parse_fis(include_str!("../../../presets/fuzzy_pid.fis")).unwrap();
    let mut systems = Vec::new();
    for d in ["centroid", "bisector", "mom", "som", "lom"] {
        for agg in ["max", "sum", "probor"] {
            let mut s = preset.clone();
            s.defuzz_method = d.into();
            s.aggregation_method = agg.into();
            systems.push(s);
            systems.push(smooth_system(agg, d));
        }
        for (and, or, imp, agg) in [
            (
                "einstein_product",
                "einstein_sum",
                "einstein_product",
                "einstein_sum",
            ),
            (
                "hamacher_product",
                "hamacher_sum",
                "hamacher_product",
                "hamacher_sum",
            ),
            ("drastic_product", "nilpotent_maximum", "min", "max"),
            ("bounded_difference", "normalized_sum", "prod", "sum"),
        ] {
            systems.push(fuzzylite_system(and, or, imp, agg, d));
        }
    }
    for s in &systems {
        for res in [
            Resolution::Exact,
            Resolution::Matlab(101),
            Resolution::Midpoint(50),
        ] {
            let engine = Engine::new(
                s,
                EngineOptions {
                    resolution: res,
                    ..Default::default()
                },
            )
            .unwrap();
            let n = allocations_over_the_grid(&engine);
            assert_eq!(
                n, 0,
                "{res} {} {} {}",
                s.name, s.aggregation_method, s.defuzz_method
            );
        }
    }
}

/// fuzzylite's activation methods, consequent hedges, the firing threshold and the
/// non-smooth norms in implication and aggregation (sampled) allocate nothing either.
#[test]
fn fuzzylite_vocabulary_never_allocates() {
    use spacearm_fuzzy::{Activation, Comparison, Hedge};
    let activations = [
        Activation::First {
            rules: 2,
            threshold: 0.1,
        },
        Activation::Last {
            rules: 1,
            threshold: 0.0,
        },
        Activation::Highest { rules: 2 },
        Activation::Lowest { rules: 3 },
        Activation::Proportional,
        Activation::Threshold {
            comparison: Comparison::Less,
            value: 0.5,
        },
    ];
    let mut systems = Vec::new();
    for (imp, agg) in [
        ("min", "max"),
        ("prod", "sum"),
        ("drastic_product", "bounded_sum"),
        ("nilpotent_minimum", "drastic_sum"),
    ] {
        for a in activations {
            let mut s = fuzzylite_system("min", "max", imp, agg, "centroid");
            s.activation = a;
            s.rules[1].consequent_hedges = vec![vec![Hedge::Very, Hedge::Not]];
            systems.push(s);
        }
    }
    for s in &systems {
        let options = EngineOptions {
            resolution: Resolution::Midpoint(50),
            firing_threshold: spacearm_fuzzy::FUZZYLITE_FIRING_THRESHOLD,
            ..Default::default()
        };
        let engine = Engine::new(s, options).unwrap();
        let n = allocations_over_the_grid(&engine);
        assert_eq!(n, 0, "{:?} {}", s.activation, s.implication_method);
    }
}

/// The paths taken only by large systems allocate nothing either: sum aggregation of more
/// than 32 contributions per knot interval (running sums), adaptive quadrature with more
/// split points than its panel budget (thinned), and a sampled output too large to tabulate.
#[test]
fn evaluate_never_allocates_on_the_paths_of_large_systems() {
    let mut probor = large::large_mamdani_sum([10, 10, 12]);
    probor.aggregation_method = "probor".into();
    let preset = parse_fis(include_str!("../../../presets/fuzzy_pid.fis")).unwrap();
    let cases = [
        (large::large_mamdani_sum([10, 10, 2]), Resolution::Exact),
        (probor, Resolution::Exact),
        (preset, Resolution::Matlab(1_000_000)),
    ];
    for (s, res) in &cases {
        let engine = Engine::new(
            s,
            EngineOptions {
                resolution: *res,
                ..Default::default()
            },
        )
        .unwrap();
        let mut ws = engine.workspace();
        let mut out = vec![0.0; engine.num_outputs()];
        let inputs: Vec<Vec<f64>> = (0..1)
            .map(|k| {
                (0..engine.num_inputs())
                    .map(|i| 0.3 * (k + i) as f64 - 0.4)
                    .collect()
            })
            .collect();
        let n = allocations_during(|| {
            for x in &inputs {
                engine.evaluate(x, &mut out, &mut ws).unwrap();
            }
        });
        assert_eq!(n, 0, "{res} {} {}", s.name, s.aggregation_method);
    }
}

/// fuzzylite's engines allocate nothing either: Tsukamoto and hybrid outputs, a Sugeno
/// output averaged over its own rules, lock-previous (reading and writing the caller's
/// state) and lock-range.
#[test]
fn evaluate_with_state_never_allocates_on_fuzzylites_engines() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzzylite");
    let mut texts: Vec<String> = [
        "tsukamoto/tsukamoto",
        "hybrid/tipper",
        "hybrid/ObstacleAvoidance",
    ]
    .iter()
    .map(|n| std::fs::read_to_string(dir.join(format!("{n}.fll"))).unwrap())
    .collect();
    texts.push(
        "Engine: locks
InputVariable: x
  range: 0 1
  term: A Ramp 0.5 1
  term: B Ramp 1 0.5
OutputVariable: y
  range: 0 1
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: true
  lock-range: true
  term: f Linear 2 0
OutputVariable: z
  range: 0 1
  defuzzifier: WeightedAverage TakagiSugeno
  default: 0.25
  lock-previous: true
  term: g Constant 0.5
RuleBlock:
  rule: if x is A then y is f
  rule: if x is B then z is g
"
        .to_string(),
    );
    for text in &texts {
        let doc = spacearm_fuzzy::parse_fll(text).unwrap();
        let engine = Engine::new(&doc.system, doc.options()).unwrap();
        let mut ws = engine.workspace();
        let mut state = engine.state();
        let mut out = vec![0.0; engine.num_outputs()];
        let inputs: Vec<Vec<f64>> = (0..64)
            .map(|k| {
                (0..engine.num_inputs())
                    .map(|i| {
                        let [lo, hi] = engine.input_range(i);
                        lo + (hi - lo) * ((k as f64 * 0.618_034 + i as f64 * 0.3) % 1.0)
                    })
                    .collect()
            })
            .collect();
        let n = allocations_during(|| {
            for x in &inputs {
                engine
                    .evaluate_with(x, &mut out, &mut ws, &mut state)
                    .unwrap();
            }
        });
        assert_eq!(n, 0, "{}", doc.system.name);
    }
}

/// fuzzylite's Function terms: membership functions on inputs and Mamdani outputs (every
/// resolution, the quadrature among them), and Takagi-Sugeno outputs reading the inputs, an
/// earlier output and the firing strength.
#[test]
fn function_terms_never_allocate() {
    use spacearm_fuzzy::Term;
    let mut m = FuzzySystem::mamdani("functions");
    let inputs = vec![
        input(
            "x",
            [-3.0, 3.0],
            vec![
                Term::function("n", "max(0, min(1, -x / 3))"),
                Term::function("p", "1 / (1 + exp(-2 * x))"),
            ],
        ),
        input(
            "v",
            [-1.0, 1.0],
            vec![
                Term::function("n", "exp(-(x + 1)^2)"),
                Term::function("p", "fabs(x) * gt(x, 0)"),
            ],
        ),
    ];
    m.inputs = inputs.clone();
    m.outputs = vec![output(
        "y",
        [-2.0, 2.0],
        vec![
            Term::function("a", "max(0, 1 - fabs(x + 1))"),
            Term::function("b", "0.5 * (1 + cos(pi * x / 2))"),
        ],
    )];
    m.rules = vec![
        rule(&[1, 1], &[1], 1.0, false),
        rule(&[2, 2], &[2], 1.0, true),
        rule(&[1, 2], &[2], 0.5, false),
    ];
    let mut s = FuzzySystem::sugeno("functions_ts");
    s.inputs = inputs;
    s.outputs = vec![
        output(
            "y",
            [-2.0, 2.0],
            vec![
                term("c", "constant", &[0.5]),
                Term::function("f", "x * v + sin(x)"),
            ],
        ),
        output("z", [-2.0, 2.0], vec![Term::function("g", "y * 2 - x")]),
    ];
    s.rules = vec![
        rule(&[1, 1], &[1, 1], 1.0, false),
        rule(&[2, 2], &[2, 1], 1.0, true),
    ];
    for (sys, resolutions) in [
        (
            &m,
            &[
                Resolution::Exact,
                Resolution::Matlab(101),
                Resolution::Midpoint(50),
            ][..],
        ),
        (&s, &[Resolution::Exact][..]),
    ] {
        for &res in resolutions {
            let options = EngineOptions {
                resolution: res,
                ..Default::default()
            };
            let engine = Engine::new(sys, options).unwrap();
            let n = allocations_over_the_grid(&engine);
            assert_eq!(n, 0, "{res} {}", sys.name);
        }
    }
}
