//! The checks of the `urdf` fuzz target (`fuzz/`), shared with the test that replays its
//! findings and seeds (`tests/fuzz_regressions.rs`): whatever the bytes, `parse_urdf` and
//! `Model::new` on what it gives (fixed and free-flying) end with a model or a typed error of
//! one short line, never a panic; a model that loads evaluates at two configurations to
//! finite numbers (or a typed error) whose physics hold together: M symmetric with a
//! positive diagonal, the kinetic energy ½ vᵀ M v.
#![allow(dead_code)]

use spacearm_spatial::{Base, Model, SpatialError, parse_urdf};

/// An error says what and where in one line, without echoing whole inputs.
fn one_short_line(e: &SpatialError) {
    let message = e.to_string();
    assert!(!message.contains('\n'), "two lines: {message}");
    assert!(message.len() < 2000, "a {}-byte message", message.len());
}

/// Any bytes as a URDF text.
pub fn check(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let description = match parse_urdf(&text, "fuzz.urdf") {
        Ok(d) => d,
        Err(e) => return one_short_line(&e),
    };
    for base in [Base::Fixed { g: 9.81 }, Base::FreeFlyer { g: 0.0 }] {
        match Model::new(&description, base) {
            Ok(model) => evaluate(&model),
            Err(e) => one_short_line(&e),
        }
    }
}

/// The model's quantities at its neutral configuration and at every joint turned 0.5
/// (rad or m), moving with unit rates, under zero torques.
fn evaluate(model: &Model) {
    let mut d = model.data();
    let base = model.base_dofs();
    let neutral = model.neutral();
    let mut turned = neutral.clone();
    let first_joint = model.nq() - model.n_actuated();
    for q in &mut turned[first_joint..] {
        *q = 0.5;
    }
    let v = vec![1.0; model.nv()];
    let tau = vec![0.0; model.n_actuated()];
    for q in [&neutral, &turned] {
        let m = match model.mass_matrix(&mut d, q) {
            Ok(m) => m.clone(),
            Err(e) => return one_short_line(&e),
        };
        let scale = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(scale.is_finite(), "M not finite: {m}");
        for i in 0..m.nrows() {
            // Sᵀ I S of positive semi-definite inertias, to rounding.
            assert!(m[(i, i)] >= -1e-12 * scale, "M[{i}][{i}] = {}", m[(i, i)]);
            for j in 0..i {
                let gap = (m[(i, j)] - m[(j, i)]).abs();
                assert!(gap <= 1e-9 * scale, "M not symmetric at ({i}, {j}): {m}");
            }
        }
        let vmv: f64 = (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| v[i] * m[(i, j)] * v[j]).sum::<f64>())
            .sum();
        let size: f64 = m.iter().map(|x| x.abs()).sum();
        match model.kinetic_energy(&mut d, q, &v) {
            Ok(ke) => assert!(
                (ke - 0.5 * vmv).abs() <= 1e-8 * size + 1e-300,
                "kinetic energy {ke} against ½ vᵀMv = {}",
                0.5 * vmv
            ),
            Err(e) => one_short_line(&e),
        }
        let finite =
            |what: &str, x: &[f64]| assert!(x.iter().all(|v| v.is_finite()), "{what}: {x:?}");
        match model.bias(&mut d, q, &v) {
            Ok(h) => finite("bias", h.as_slice()),
            Err(e) => one_short_line(&e),
        }
        if let Err(e) = model.forward_dynamics(&mut d, q, &v, &tau) {
            one_short_line(&e);
        }
        let frame = model.end_effector();
        match model.frame_jacobian(&mut d, q, frame) {
            Ok(j) => finite("Jacobian", j.as_slice()),
            Err(e) => one_short_line(&e),
        }
        if base > 0 {
            match model.momentum(&mut d, q, &v) {
                Ok(h) => finite("momentum", h.linear.as_slice()),
                Err(e) => one_short_line(&e),
            }
        }
    }
}
