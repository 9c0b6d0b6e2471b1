//! The paper's controller as shipped in presets/: structure, rule tables, and a few values
//! that follow from the choices documented in presets/fuzzy_pid.md.

use spacearm_fuzzy::{Connection, Engine, EngineOptions, FuzzySystem, parse_fis};

const PRESET: &str = include_str!("../../../presets/fuzzy_pid.fis");
const CLASSIC: &str = include_str!("../../../presets/fuzzy_pid_classic_ranges.fis");
const TERMS: [&str; 7] = ["NB", "NM", "NS", "ZO", "PS", "PM", "PB"];

fn term_index(name: &str) -> i32 {
    TERMS.iter().position(|t| *t == name).unwrap() as i32 + 1
}

/// Consequents (dKp, dKi, dKd) of the rule for e = row term, ec = column term.
fn consequents(s: &FuzzySystem, e: &str, ec: &str) -> Vec<i32> {
    let key = vec![term_index(e), term_index(ec)];
    let rules: Vec<_> = s.rules.iter().filter(|r| r.antecedents == key).collect();
    assert_eq!(rules.len(), 1, "one rule for e={e}, ec={ec}");
    rules[0].consequents.clone()
}

#[test]
fn structure_matches_section_3() {
    let s = parse_fis(PRESET).unwrap();
    assert_eq!(
        s.inputs.iter().map(|v| v.name.as_str()).collect::<Vec<_>>(),
        ["e", "ec"]
    );
    assert_eq!(
        s.outputs
            .iter()
            .map(|v| v.name.as_str())
            .collect::<Vec<_>>(),
        ["dKp", "dKi", "dKd"]
    );
    for v in s
        .inputs
        .iter()
        .map(|v| (&v.range, &v.terms))
        .chain(s.outputs.iter().map(|v| (&v.range, &v.terms)))
    {
        assert_eq!(*v.0, [-3.0, 3.0]);
        assert_eq!(
            v.1.iter().map(|t| t.name.as_str()).collect::<Vec<_>>(),
            TERMS
        );
        // Evenly spaced triangles peaking at -3..3, shoulders at the ends.
        for (i, t) in v.1.iter().enumerate() {
            let c = i as f64 - 3.0;
            assert_eq!(t.mf_type, "trimf");
            assert_eq!(t.params, vec![(c - 1.0).max(-3.0), c, (c + 1.0).min(3.0)]);
        }
    }
    assert_eq!(
        (s.and_method.as_str(), s.or_method.as_str()),
        ("min", "max")
    );
    assert_eq!(
        (
            s.implication_method.as_str(),
            s.aggregation_method.as_str(),
            s.defuzz_method.as_str()
        ),
        ("min", "max", "centroid")
    );
    assert_eq!(s.rules.len(), 49);
    assert!(
        s.rules
            .iter()
            .all(|r| r.weight == 1.0 && r.connection == Connection::And)
    );
    // Row e by column ec, as the tables are laid out.
    for (n, r) in s.rules.iter().enumerate() {
        assert_eq!(r.antecedents, vec![n as i32 / 7 + 1, n as i32 % 7 + 1]);
    }
    assert!(PRESET.contains("Tables 1 and 3 look swapped"));
}

#[test]
fn tables_as_printed() {
    let s = parse_fis(PRESET).unwrap();
    // Corners and a few inner cells of Tables 3 (k_p -> dKp), 2 (k_i -> dKi), 1 (k_d -> dKd).
    let cases = [
        ("NB", "NB", ["PB", "NB", "PS"]),
        ("NB", "NS", ["NB", "NM", "PM"]),
        ("NB", "PB", ["PS", "ZO", "ZO"]),
        ("NM", "NM", ["PB", "NB", "PB"]),
        ("ZO", "ZO", ["NS", "ZO", "ZO"]),
        ("PS", "PM", ["ZO", "PM", "NM"]),
        ("PM", "NM", ["NS", "NS", "ZO"]),
        ("PB", "NB", ["PB", "ZO", "ZO"]),
        ("PB", "PB", ["PB", "PB", "NB"]),
    ];
    for (e, ec, want) in cases {
        let want: Vec<i32> = want.iter().map(|t| term_index(t)).collect();
        assert_eq!(consequents(&s, e, ec), want, "e={e}, ec={ec}");
    }
}

#[test]
fn values_that_follow_from_the_design() {
    let s = parse_fis(PRESET).unwrap();
    let e = Engine::new(&s, EngineOptions::default()).unwrap();
    // At a term peak of both inputs a single rule fires fully; the output is the centroid of
    // the consequent triangle: NS -> -1, ZO -> 0; at a corner PB [2 3 3] -> 8/3.
    let (y, ev) = e.evaluate_once(&[0.0, 0.0]).unwrap();
    assert!(ev.fallback_outputs().is_empty());
    assert!(
        (y[0] - -1.0).abs() < 1e-15 && y[1].abs() < 1e-15 && y[2].abs() < 1e-15,
        "{y:?}"
    );
    let (y, _) = e.evaluate_once(&[3.0, -3.0]).unwrap();
    assert!(
        (y[0] - 8.0 / 3.0).abs() < 1e-15 && y[1].abs() < 1e-15 && y[2].abs() < 1e-15,
        "{y:?}"
    );
    // The triangles form a partition of unity, so some rule fires everywhere.
    for k in 0..400 {
        let x = [
            -3.0 + 6.0 * ((k as f64 * 0.618_034) % 1.0),
            -3.0 + 6.0 * ((k as f64 * 0.414_214) % 1.0),
        ];
        assert!(
            e.evaluate_once(&x).unwrap().1.fallback_outputs().is_empty(),
            "{x:?}"
        );
    }
}

#[test]
fn classic_ranges_variant_differs_only_in_output_universes() {
    let a = parse_fis(PRESET).unwrap();
    let b = parse_fis(CLASSIC).unwrap();
    assert_eq!(a.rules, b.rules);
    assert_eq!(a.inputs, b.inputs);
    let ranges: Vec<[f64; 2]> = b.outputs.iter().map(|o| o.range).collect();
    assert_eq!(ranges, [[-0.3, 0.3], [-0.06, 0.06], [-3.0, 3.0]]);
    // Seven evenly spaced triangles on each universe: the same shapes scaled.
    let ea = Engine::new(&a, EngineOptions::default()).unwrap();
    let eb = Engine::new(&b, EngineOptions::default()).unwrap();
    let (ya, _) = ea.evaluate_once(&[0.7, -1.3]).unwrap();
    let (yb, _) = eb.evaluate_once(&[0.7, -1.3]).unwrap();
    for (k, scale) in [0.1, 0.02, 1.0].iter().enumerate() {
        assert!(
            (yb[k] - ya[k] * scale).abs() < 1e-12 * scale,
            "output {k}: {} vs {}",
            yb[k],
            ya[k] * scale
        );
    }
}
