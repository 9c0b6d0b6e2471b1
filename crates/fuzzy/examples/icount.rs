use spacearm_fuzzy::*;
fn main() {
    let sys = parse_fis(include_str!("../../../presets/fuzzy_pid.fis")).unwrap();
    let res: Resolution = std::env::args().nth(1).unwrap_or("exact".into()).parse().unwrap();
    let e = Engine::new(&sys, EngineOptions { resolution: res, ..Default::default() }).unwrap();
    let mut ws = e.workspace();
    let mut out = [0.0; 3];
    let (g1, g2) = (0.754_877_666_246_692_7f64, 0.569_840_290_998_053_2f64);
    let mut acc = 0.0;
    let n: usize = std::env::args().nth(2).map_or(1_000_000, |s| s.parse().unwrap());
    for i in 0..n {
        let i = (i % 4096) as f64;
        let x = [-3.0 + 6.0 * ((0.5 + g1 * i) % 1.0), -3.0 + 6.0 * ((0.5 + g2 * i) % 1.0)];
        e.evaluate(std::hint::black_box(&x), &mut out, &mut ws).unwrap();
        acc += out[0] + out[1] + out[2];
    }
    println!("{acc}");
}
