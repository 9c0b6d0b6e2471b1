//! The checks of the `fll` and `fcl` fuzz targets (`fuzz/fuzz_targets/{fll,fcl}.rs`), shared
//! with the test that replays their findings (`tests/fuzz_regressions.rs`): any bytes, read
//! as FLL or FCL, either fail with a typed error of reasonable length, or give a document
//! whose engine evaluates to finite outputs (or a typed error), and that every format either
//! writes — and then reads back evaluating to the same bits — or refuses with an
//! `Inexpressible` error. Only the public API is used.
#![allow(dead_code)]

use spacearm_fuzzy::{Document, Engine, EngineOptions, Format, FuzzyError, parse, write};

const MAX_MESSAGE: usize = 1000;

fn check_message(e: &FuzzyError) {
    let msg = e.to_string();
    assert!(
        msg.chars().count() <= MAX_MESSAGE,
        "message of {} characters: {msg}",
        msg.chars().count()
    );
}

/// Inputs at fixed fractions of each range, the ends and beyond.
fn rows(doc: &Document) -> Vec<Vec<f64>> {
    [0.0, 0.137, 0.5, 0.731, 1.0, -0.25, 1.25]
        .iter()
        .map(|u| {
            doc.system
                .inputs
                .iter()
                .map(|v| {
                    let [lo, hi] = v.range;
                    (lo + u * (hi / 2.0 - lo / 2.0) * 2.0).clamp(f64::MIN, f64::MAX)
                })
                .collect()
        })
        .collect()
}

fn evaluate(doc: &Document, options: &EngineOptions) -> Option<Vec<Result<Vec<u64>, String>>> {
    let engine = match Engine::new(&doc.system, options.clone()) {
        Ok(e) => e,
        Err(e) => {
            check_message(&e);
            return None;
        }
    };
    let mut ws = engine.workspace();
    let mut y = vec![0.0; engine.num_outputs()];
    Some(
        rows(doc)
            .iter()
            .map(|x| match engine.evaluate(x, &mut y, &mut ws) {
                Ok(_) => {
                    assert!(
                        y.iter().all(|v| v.is_finite()),
                        "non-finite output at {x:?}: {y:?}"
                    );
                    Ok(y.iter().map(|v| v.to_bits()).collect())
                }
                Err(e) => {
                    check_message(&e);
                    Err(e.to_string())
                }
            })
            .collect(),
    )
}

/// Run every check on `data` read as `format`. Panics (saying which) on a failure.
pub fn check(data: &[u8], format: Format) {
    let text = String::from_utf8_lossy(data);
    let doc = match parse(&text, format) {
        Ok(d) => d,
        Err(e) => return check_message(&e),
    };
    let options = doc.options();
    let Some(want) = evaluate(&doc, &options) else {
        return;
    };
    for target in [Format::Fis, Format::Fll, Format::Fcl] {
        let written = match write(&doc, target) {
            Ok(w) => w,
            Err(e) => {
                assert!(
                    matches!(e, FuzzyError::Inexpressible { .. }),
                    "{target}: {e}"
                );
                check_message(&e);
                continue;
            }
        };
        let again =
            parse(&written, target).unwrap_or_else(|e| panic!("{target} output: {e}\n{written}"));
        // The written file says less about evaluation than the document may (FCL has no
        // resolution): evaluate it with the original's options.
        let got = evaluate(&again, &options)
            .unwrap_or_else(|| panic!("{target}: the written system does not build\n{written}"));
        assert_eq!(
            got, want,
            "{target}: the written system evaluates differently\n{written}"
        );
    }
}
