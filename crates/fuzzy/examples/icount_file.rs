//! Evaluate any system file (.fis, .fll, .fcl; the file's own options) many times at inputs
//! spread over its ranges, for instruction counting when timers are too noisy:
//! `valgrind --tool=callgrind target/release/examples/icount_file FILE 100000`, then divide
//! the total (less a run with 0) by the count.

use spacearm_fuzzy::{Engine, Format, parse};

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("a system file");
    let n: usize = args.next().map_or(100_000, |s| s.parse().expect("a count"));
    let format = Format::from_extension(&path).expect("a .fis, .fll or .fcl file");
    let doc = parse(&std::fs::read_to_string(&path).expect("readable"), format).expect("parses");
    let engine = Engine::new(&doc.system, doc.options()).expect("builds");
    let mut ws = engine.workspace();
    let mut out = vec![0.0; engine.num_outputs()];
    let m = engine.num_inputs();
    let golden = 0.618_033_988_749_894_9f64;
    let xs: Vec<Vec<f64>> = (0..1024)
        .map(|i| {
            (0..m)
                .map(|j| {
                    let [lo, hi] = engine.input_range(j);
                    let u = (0.5 + golden * (i * (j + 1)) as f64) % 1.0;
                    lo + u * (hi - lo)
                })
                .collect()
        })
        .collect();
    let mut acc = 0.0;
    for i in 0..n {
        let _ = engine.evaluate(&xs[i & 1023], &mut out, &mut ws);
        acc += out[0];
    }
    println!("{acc}");
}
