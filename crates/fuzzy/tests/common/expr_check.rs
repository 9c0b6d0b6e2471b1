//! The checks of the `expr` fuzz target (`fuzz/fuzz_targets/expr.rs`), shared with the test
//! that replays its findings (`tests/fuzz_regressions.rs`): any bytes, read as a fuzzylite
//! `Function` formula (lossy UTF-8), either fail to parse with a position inside the text
//! and a short message, or give an expression that compiles, evaluates anywhere without a
//! panic, and is written in fuzzylite's syntax as a text that parses back to the same
//! values, bit for bit, and writes the same text again. Only the public API is used.
#![allow(dead_code)]

use spacearm_fuzzy::expr::{Expr, Slot, parse};

/// Variables x (0) and y (1); every other name a constant (pi and e their values).
fn compile(e: &Expr) -> spacearm_fuzzy::expr::Program {
    e.compile(&mut |n| {
        Ok(match n {
            "x" => Slot::Var(0),
            "y" => Slot::Var(1),
            "pi" => Slot::Const(std::f64::consts::PI),
            "e" => Slot::Const(std::f64::consts::E),
            _ => Slot::Const(n.len() as f64),
        })
    })
    .expect("every name resolves")
}

const POINTS: [f64; 9] = [
    0.0,
    -0.0,
    1.0,
    -2.5,
    0.3,
    1e300,
    -1e-300,
    f64::INFINITY,
    f64::NAN,
];

pub fn check(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let e = match parse(&text) {
        Ok(e) => e,
        Err(err) => {
            let chars = text.chars().count();
            assert!(
                err.position >= 1 && err.position <= chars + 1,
                "position {} in {chars} characters",
                err.position
            );
            assert!(err.to_string().chars().count() <= 1000, "{err}");
            return;
        }
    };
    let p = compile(&e);
    let keep = |n: &str| n != "pi" && n != "e";
    let written = e.to_fuzzylite(&keep);
    let again = match parse(&written) {
        Ok(again) => again,
        // Spelled out (constants as digits, parentheses for prefix minus), a formula may
        // outgrow the bounds; the writers then refuse it.
        Err(err) if err.expected.starts_with("at most") || err.expected.contains("bytes") => {
            return;
        }
        Err(err) => panic!("{written:?}: {err}"),
    };
    assert_eq!(again.to_fuzzylite(&keep), written, "not idempotent");
    let q = compile(&again);
    for x in POINTS {
        for y in [0.5, f64::NAN] {
            let (a, b) = (p.eval(&[x, y]), q.eval(&[x, y]));
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "{text:?} -> {written:?} at ({x}, {y}): {a} vs {b}"
            );
            let (c, _) = p.eval_branches(&[x, y]);
            assert!(c.to_bits() == a.to_bits() || (a.is_nan() && c.is_nan()));
            // Fewer variables than read: NaN, not a panic.
            p.eval(&[]);
        }
    }
    let _ = e.names();
}
