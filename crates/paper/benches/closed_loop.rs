//! One 10-s closed-loop run of the paper (1001 control samples, RK4, one plant step per
//! period): fuzzy PID on the free-floating base (target ≤ 1 ms), and for scale the PID cases;
//! and one evaluation of the study's tuner.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use spacearm_paper as paper;
use spacearm_scenario::Resources;

fn closed_loop(c: &mut Criterion) {
    for name in [
        "fig13-fuzzy-space",
        "fig12-fuzzy-ground",
        "fig10-pid-space",
        "fig09-pid-ground",
    ] {
        let scenario = paper::cases()
            .into_iter()
            .find(|s| s.name.as_deref() == Some(name))
            .unwrap();
        let case = scenario.build(name, &Resources::default()).unwrap();
        c.bench_function(&format!("closed_loop_10s/{name}"), |b| {
            b.iter(|| black_box(case.run().unwrap().final_state[0]));
        });
    }
    // Building a case includes the IK of all 1001 references and the fuzzy engine compilation.
    let scenario = paper::cases()
        .into_iter()
        .find(|s| s.name.as_deref() == Some("fig13-fuzzy-space"))
        .unwrap();
    c.bench_function("build_case/fig13-fuzzy-space", |b| {
        b.iter(|| black_box(scenario.build("fig13", &Resources::default()).unwrap().x0[0]));
    });
}

/// One evaluation of the study's tuner: a contender's cost, i.e. its ground (10 s), orbit
/// (10 s) and release (20 s) runs under the budget. A tuning run is 2000 of them, two at a time.
fn study_evaluation(c: &mut Criterion) {
    use spacearm_paper::study::{Contender, Presets, cost};
    let presets = Presets::shipped().unwrap();
    for contender in [Contender::Pid, Contender::Adrc, Contender::TunedFuzzy] {
        let tuned = presets.get(contender).unwrap();
        c.bench_function(&format!("study_evaluation/{}", contender.name()), |b| {
            b.iter(|| black_box(cost(contender, &tuned.controller, &presets.budget)));
        });
    }
}

criterion_group!(benches, closed_loop, study_evaluation);
criterion_main!(benches);
