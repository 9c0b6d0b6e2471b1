//! The checks of the `fis` fuzz target (`fuzz/fuzz_targets/fis.rs`), shared with the test
//! that replays its crash inputs (`tests/fuzz_regressions.rs`): any bytes, read as a .fis
//! text, either fail with a typed error of reasonable length or give a system that
//! evaluates (in every resolution, on inputs inside, outside and far outside the ranges) to
//! finite outputs or a typed error, and that round-trips through `to_fis` to the same bits.
//! Only the public API is used.
#![allow(dead_code)]

use spacearm_fuzzy::{
    Engine, EngineOptions, Evaluation, FuzzyError, FuzzySystem, OutOfRange, Resolution, SystemType,
    parse_fis,
};

/// Longest message an error may have: every echoed piece of the input is cut to 60
/// characters, so a message is a few of those plus fixed text.
const MAX_MESSAGE: usize = 1000;

fn check_message(e: &FuzzyError) {
    let msg = e.to_string();
    assert!(
        msg.chars().count() <= MAX_MESSAGE,
        "message of {} characters: {msg}",
        msg.chars().count()
    );
}

/// A few unit numbers from the bytes (so the inputs vary with the fuzz data), then fixed
/// extreme ones.
fn fractions(data: &[u8]) -> Vec<f64> {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    (0..3)
        .map(|i| {
            h = h.rotate_left(17).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ i;
            (h >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

/// Input rows: inside the ranges (from the data), at and beyond the ends, and far away.
fn input_rows(system: &FuzzySystem, data: &[u8]) -> Vec<Vec<f64>> {
    let n = system.inputs.len();
    let mut rows: Vec<Vec<f64>> = fractions(data)
        .into_iter()
        .chain([0.0, 1.0, -0.5, 1.5])
        .map(|u| {
            system
                .inputs
                .iter()
                .map(|v| {
                    let [lo, hi] = v.range;
                    // lo + u (hi - lo) without overflowing for ranges near ±MAX.
                    (lo + u * (hi / 2.0 - lo / 2.0) * 2.0).clamp(f64::MIN, f64::MAX)
                })
                .collect()
        })
        .collect();
    for x in [f64::MAX, f64::MIN, 1e300, -1e-300, 0.0, f64::MIN_POSITIVE] {
        rows.push(vec![x; n]);
    }
    rows
}

/// Evaluate `engine` on `rows`: every output finite (Mamdani: inside its range), an output
/// that fell back equal to its default, or a typed error that the inputs or a Sugeno
/// overflow explain. One workspace serves every row, and each result must equal that of a
/// fresh workspace (nothing of one evaluation leaks into the next). Returns the outputs
/// (None: error).
fn evaluate_all(engine: &Engine, system: &FuzzySystem, rows: &[Vec<f64>]) -> Vec<Option<Vec<f64>>> {
    let mut ws = engine.workspace();
    let mut y = vec![0.0; engine.num_outputs()];
    rows.iter()
        .map(|x| {
            let shared = engine.evaluate(x, &mut y, &mut ws);
            let fresh = engine.evaluate_once(x);
            match (shared, fresh) {
                (Ok(ev), Ok((y1, ev1))) => {
                    assert_eq!(
                        (ev, bits1(&y)),
                        (ev1, bits1(&y1)),
                        "a reused workspace at {x:?}"
                    );
                    check_outputs(engine, system, x, &y, ev);
                    Some(y.clone())
                }
                (Err(e), Err(e1)) => {
                    // (As text: a NaN in an error is not equal to itself.)
                    assert_eq!(e.to_string(), e1.to_string(), "a reused workspace at {x:?}");
                    check_error(engine, system, x, &e);
                    None
                }
                (a, b) => panic!("a reused workspace at {x:?}: {a:?} vs {b:?}"),
            }
        })
        .collect()
}

fn bits1(y: &[f64]) -> Vec<u64> {
    y.iter().map(|v| v.to_bits()).collect()
}

fn check_outputs(engine: &Engine, system: &FuzzySystem, x: &[f64], y: &[f64], ev: Evaluation) {
    for (k, v) in y.iter().enumerate() {
        assert!(v.is_finite(), "output {k} is {v} at {x:?}");
        if system.system_type == SystemType::Mamdani {
            let [lo, hi] = system.outputs[k].range;
            assert!(
                (lo..=hi).contains(v),
                "output {k} = {v} outside [{lo}, {hi}] at {x:?}"
            );
        }
        if ev.fallback_outputs().contains(k) {
            let d = engine.output_default(k);
            assert_eq!(
                v.to_bits(),
                d.to_bits(),
                "output {k} fell back to {v}, not {d}"
            );
        }
    }
}

fn check_error(engine: &Engine, system: &FuzzySystem, x: &[f64], e: &FuzzyError) {
    check_message(e);
    let expected = match e {
        FuzzyError::InputOutOfRange { .. } => engine.options().out_of_range == OutOfRange::Error,
        FuzzyError::NonFiniteOutput { .. } => system.system_type == SystemType::Sugeno,
        _ => false,
    };
    assert!(expected, "unexpected error at {x:?}: {e:?}");
}

/// Whether every input of `x` is inside its range (where the out-of-range policies agree).
fn inside(system: &FuzzySystem, x: &[f64]) -> bool {
    x.iter()
        .zip(&system.inputs)
        .all(|(v, i)| (i.range[0]..=i.range[1]).contains(v))
}

fn bits(y: &[Option<Vec<f64>>]) -> Vec<Option<Vec<u64>>> {
    y.iter()
        .map(|o| o.as_ref().map(|v| v.iter().map(|x| x.to_bits()).collect()))
        .collect()
}

/// Every f64 of a system, in a fixed order, as bits (`==` on f64 does not tell -0 from 0).
fn numbers(s: &FuzzySystem) -> Vec<u64> {
    let mut v = Vec::new();
    for (range, terms) in s
        .inputs
        .iter()
        .map(|x| (x.range, &x.terms))
        .chain(s.outputs.iter().map(|x| (x.range, &x.terms)))
    {
        v.extend(range.iter().map(|x| x.to_bits()));
        for t in terms {
            v.extend(t.params.iter().map(|x| x.to_bits()));
        }
    }
    v.extend(s.rules.iter().map(|r| r.weight.to_bits()));
    v
}

/// Run every check on `data`. Panics (with a message saying which) on a failure.
pub fn check(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let system = match parse_fis(&text) {
        Ok(s) => s,
        Err(e) => return check_message(&e),
    };
    let rows = input_rows(&system, data);
    let mut written: Option<FuzzySystem> = None;
    // Results of the exact settings, which must agree where the inputs are in range.
    let mut exact: Vec<Vec<Option<Vec<u64>>>> = Vec::new();
    let settings = [
        (Resolution::Exact, OutOfRange::Clamp),
        (Resolution::Exact, OutOfRange::Unclamped),
        (Resolution::Exact, OutOfRange::Error),
        (Resolution::Matlab(101), OutOfRange::Clamp),
        (Resolution::Midpoint(100), OutOfRange::Unclamped),
    ];
    for (resolution, out_of_range) in settings {
        let options = EngineOptions {
            resolution,
            out_of_range,
            ..Default::default()
        };
        let engine = match Engine::new(&system, options.clone()) {
            Ok(e) => e,
            Err(e) => {
                check_message(&e);
                continue;
            }
        };
        let y = evaluate_all(&engine, &system, &rows);
        if resolution == Resolution::Exact {
            let b = bits(&y);
            if let Some(first) = exact.first() {
                for (i, x) in rows.iter().enumerate() {
                    if inside(&system, x) {
                        assert_eq!(first[i], b[i], "{out_of_range} differs in range at {x:?}");
                    }
                }
            }
            exact.push(b);
        }
        // A system the engine accepts is written so that it reads back bit for bit, and
        // the copy evaluates to the same bits.
        let again = written.get_or_insert_with(|| {
            let fis = system.to_fis();
            let again = parse_fis(&fis).unwrap_or_else(|e| panic!("to_fis output: {e}\n{fis}"));
            assert_eq!(again, system, "to_fis does not round-trip:\n{fis}");
            assert_eq!(numbers(&again), numbers(&system), "numbers changed:\n{fis}");
            again
        });
        let engine2 = Engine::new(again, options).expect("the written system builds");
        let y2 = evaluate_all(&engine2, again, &rows);
        assert_eq!(
            bits(&y),
            bits(&y2),
            "{resolution}: the written system evaluates differently"
        );
    }
}
