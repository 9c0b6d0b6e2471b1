#![allow(dead_code)]

use proptest::prelude::*;
use spacearm_planar::{Arm, BaseBody, Link, Model, Mount};

/// Random link parameters in a physically plausible box.
pub fn link() -> impl Strategy<Value = Link> {
    (0.0..1.2f64, 0.05..1.2f64, 0.3..10.0f64, 0.01..2.0f64).prop_map(|(a, b, mass, inertia)| Link {
        a,
        b,
        mass,
        inertia,
    })
}

pub fn base_body() -> impl Strategy<Value = BaseBody> {
    (2.0..100.0f64, 0.2..20.0f64, 0.0..1.0f64).prop_map(|(mass, inertia, b)| BaseBody {
        mass,
        inertia,
        b,
    })
}

pub fn mount() -> impl Strategy<Value = Mount> {
    prop_oneof![
        (0.0..12.0f64).prop_map(|g| Mount::Fixed { g }),
        Just(Mount::FreeFloating)
    ]
}

/// A random model with 1–4 links on a mount drawn from `mount`.
pub fn model_on(mount: impl Strategy<Value = Mount>) -> impl Strategy<Value = Model> {
    chain_on(1..=4, mount)
}

/// A random model with a number of links drawn from `links` on a mount drawn from `mount`.
pub fn chain_on(
    links: std::ops::RangeInclusive<usize>,
    mount: impl Strategy<Value = Mount>,
) -> impl Strategy<Value = Model> {
    (base_body(), prop::collection::vec(link(), links), mount).prop_map(|(base, links, mount)| {
        Model::new(
            Arm {
                base: Some(base),
                links,
            },
            mount,
        )
        .unwrap()
    })
}

/// A random model with 1–4 links on a random mount.
pub fn model() -> impl Strategy<Value = Model> {
    model_on(mount())
}

/// A model from `models` with a random state (q, q̇) of matching size.
pub fn with_state(
    models: impl Strategy<Value = Model>,
) -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>)> {
    models.prop_flat_map(|m| {
        let nq = m.nq();
        (
            Just(m),
            prop::collection::vec(-3.0..3.0f64, nq),
            prop::collection::vec(-2.0..2.0f64, nq),
        )
    })
}

/// A random model with a random state (q, q̇) of matching size.
pub fn model_and_state() -> impl Strategy<Value = (Model, Vec<f64>, Vec<f64>)> {
    with_state(model())
}

pub fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The paper's arm with a state that moves every coordinate.
pub fn table4_state(mount: Mount) -> (Model, Vec<f64>, Vec<f64>) {
    let model = Model::paper_table4(mount);
    if mount == Mount::FreeFloating {
        (
            model,
            vec![0.3, -0.2, 0.4, 0.7, -1.1],
            vec![0.05, -0.1, 0.2, -0.8, 1.3],
        )
    } else {
        (model, vec![0.7, -1.1], vec![-0.8, 1.3])
    }
}
