//! Every quantity against Pinocchio's, to 1e-10 relative (the dynamics derivatives to 1e-8), on
//! the shipped models and a branched test tree, fixed and free. The reference numbers were computed once by
//! `tests/data/pinocchio/make_reference.py` (see the README there) and committed: this test only
//! reads `reference.json`, so Python is never needed by `cargo test`.
//!
//! Relative error of a quantity = max |ours − Pinocchio's| / max |Pinocchio's| over its entries
//! (an absolute error where Pinocchio's is exactly zero).

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use spacearm_spatial::{Base, Model};

const TOLERANCE: f64 = 1e-10;
/// The derivatives' (the bound): their entries sum many products of large and small
/// terms, and M⁻¹ is the inverse of the ABA's articulated inertias in one frame.
const DERIVATIVE_TOLERANCE: f64 = 1e-8;

#[derive(Deserialize)]
struct Reference {
    pinocchio: String,
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    model: String,
    urdf: String,
    base: String,
    g: f64,
    frame: String,
    joints: Vec<String>,
    states: Vec<State>,
}

#[derive(Deserialize)]
#[allow(non_snake_case)]
struct State {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau: Vec<f64>,
    M: Vec<Vec<f64>>,
    nle: Vec<f64>,
    gravity: Vec<f64>,
    rnea: Vec<f64>,
    aba: Vec<f64>,
    frame_rotation: Vec<Vec<f64>>,
    frame_translation: Vec<f64>,
    jacobian: Vec<Vec<f64>>,
    com: Vec<f64>,
    momentum_linear: Vec<f64>,
    momentum_angular: Vec<f64>,
    kinetic: f64,
    potential: f64,
    dtau_dq: Vec<Vec<f64>>,
    dtau_dv: Vec<Vec<f64>>,
    ddq_dq: Vec<Vec<f64>>,
    ddq_dv: Vec<Vec<f64>>,
    ddq_dtau: Vec<Vec<f64>>,
}

/// Our velocity index of each of Pinocchio's, and our q from the reference's (joints by name).
struct Map {
    v: Vec<usize>,
}

impl Map {
    fn new(model: &Model, case: &Case) -> Map {
        let b = model.base_dofs();
        let mut v: Vec<usize> = (0..b).collect();
        for name in &case.joints {
            let j = model.joints().iter().find(|j| &j.name == name).expect(name);
            v.push(j.idx_v);
        }
        assert_eq!(
            v.len(),
            model.nv(),
            "{}: joints {:?}",
            case.model,
            case.joints
        );
        Map { v }
    }

    fn q(&self, model: &Model, pin_q: &[f64]) -> Vec<f64> {
        let (bq, bv) = (model.nq() - model.n_actuated(), model.base_dofs());
        let mut q = pin_q[..bq].to_vec();
        q.resize(model.nq(), 0.0);
        for (k, &iv) in self.v[bv..].iter().enumerate() {
            q[bq + iv - bv] = pin_q[bq + k];
        }
        q
    }

    /// An nv × nv matrix of Pinocchio's order (rows of nested lists) in ours, column-major.
    fn matrix(&self, pin: &[Vec<f64>]) -> Vec<f64> {
        let nv = self.v.len();
        let mut out = vec![0.0; nv * nv];
        for (r, row) in pin.iter().enumerate() {
            for (c, x) in row.iter().enumerate() {
                out[self.v[r] + nv * self.v[c]] = *x;
            }
        }
        out
    }

    /// A v-indexed vector of Pinocchio's order in ours.
    fn vector(&self, pin: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; pin.len()];
        for (k, &i) in self.v.iter().enumerate() {
            out[i] = pin[k];
        }
        out
    }
}

#[derive(Default)]
struct Errors(BTreeMap<&'static str, f64>);

impl Errors {
    fn check(&mut self, what: &'static str, ours: &[f64], theirs: &[f64]) {
        assert_eq!(ours.len(), theirs.len(), "{what}");
        let scale = theirs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let diff = ours
            .iter()
            .zip(theirs)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let rel = if scale > 0.0 { diff / scale } else { diff };
        let e = self.0.entry(what).or_default();
        *e = e.max(rel);
    }
}

fn run_case(case: &Case, errors: &mut Errors) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(&case.urdf);
    let text = std::fs::read_to_string(&path).unwrap();
    let base = match case.base.as_str() {
        "free" => Base::FreeFlyer { g: case.g },
        _ => Base::Fixed { g: case.g },
    };
    let model = Model::from_urdf(&text, &case.urdf, base).unwrap();
    let map = Map::new(&model, case);
    let frame = model.frame_id(&case.frame).unwrap();
    let mut d = model.data();
    let nv = model.nv();
    for s in &case.states {
        let q = map.q(&model, &s.q);
        let (v, a) = (map.vector(&s.v), map.vector(&s.a));
        // τ of the joints in our order: the reference lists them in Pinocchio's.
        let b = model.base_dofs();
        let mut tau_v = vec![0.0; b];
        tau_v.extend(&s.tau);
        let tau = map.vector(&tau_v)[b..].to_vec();
        let m = model.mass_matrix(&mut d, &q).unwrap().clone();
        errors.check("M (crba)", m.as_slice(), &map.matrix(&s.M));
        check_derivatives(&model, &mut d, &map, s, (&q, &v, &a, &tau), errors);
        let h = model.bias(&mut d, &q, &v).unwrap();
        errors.check("h (nle)", h.as_slice(), &map.vector(&s.nle));
        let g = model.gravity_vector(&mut d, &q).unwrap();
        errors.check("G (gravity)", g.as_slice(), &map.vector(&s.gravity));
        let tau_rnea = model.inverse_dynamics(&mut d, &q, &v, &a).unwrap();
        errors.check("tau (rnea)", tau_rnea.as_slice(), &map.vector(&s.rnea));
        let vdot = model.forward_dynamics(&mut d, &q, &v, &tau).unwrap();
        errors.check("vdot (aba)", vdot.as_slice(), &map.vector(&s.aba));
        let x = model.frame_placement(&mut d, &q, frame).unwrap();
        let rot: Vec<f64> = s.frame_rotation.concat();
        let ours: Vec<f64> = (0..9).map(|k| x.rotation[(k / 3, k % 3)]).collect();
        errors.check("frame rotation", &ours, &rot);
        errors.check(
            "frame translation",
            x.translation.as_slice(),
            &s.frame_translation,
        );
        let j = model.frame_jacobian(&mut d, &q, frame).unwrap().clone();
        let mut theirs = vec![0.0; 6 * nv];
        for (r, row) in s.jacobian.iter().enumerate() {
            for (c, x) in row.iter().enumerate() {
                theirs[r + 6 * map.v[c]] = *x;
            }
        }
        errors.check("frame Jacobian (LWA)", j.as_slice(), &theirs);
        let com = model.center_of_mass(&mut d, &q).unwrap();
        errors.check("centre of mass", com.as_slice(), &s.com);
        let h = model.momentum(&mut d, &q, &v).unwrap();
        errors.check("linear momentum", h.linear.as_slice(), &s.momentum_linear);
        errors.check(
            "angular momentum (origin)",
            h.angular.as_slice(),
            &s.momentum_angular,
        );
        let t = model.kinetic_energy(&mut d, &q, &v).unwrap();
        errors.check("kinetic energy", &[t], &[s.kinetic]);
        let p = model.potential_energy(&mut d, &q).unwrap();
        errors.check("potential energy", &[p], &[s.potential]);
    }
}

/// computeRNEADerivatives and computeABADerivatives: Pinocchio's columns are along its tangent
/// space, as ours (a continuous joint's one angle, the free-flyer's integrate).
fn check_derivatives(
    model: &Model,
    d: &mut spacearm_spatial::Data,
    map: &Map,
    s: &State,
    (q, v, a, tau): (&[f64], &[f64], &[f64], &[f64]),
    errors: &mut Errors,
) {
    let (dq, dv) = model.rnea_derivatives(d, q, v, a).unwrap();
    errors.check(
        "∂τ/∂q (rnea derivatives)",
        dq.as_slice(),
        &map.matrix(&s.dtau_dq),
    );
    errors.check(
        "∂τ/∂v (rnea derivatives)",
        dv.as_slice(),
        &map.matrix(&s.dtau_dv),
    );
    let (dq, dv, dtau) = model.aba_derivatives(d, q, v, tau).unwrap();
    errors.check(
        "∂q̈/∂q (aba derivatives)",
        dq.as_slice(),
        &map.matrix(&s.ddq_dq),
    );
    errors.check(
        "∂q̈/∂v (aba derivatives)",
        dv.as_slice(),
        &map.matrix(&s.ddq_dv),
    );
    errors.check("∂q̈/∂τ = M⁻¹", dtau.as_slice(), &map.matrix(&s.ddq_dtau));
}

#[test]
fn every_quantity_matches_pinocchio() {
    let text = include_str!("data/pinocchio/reference.json");
    let reference: Reference = serde_json::from_str(text).unwrap();
    let mut worst = Errors::default();
    let mut states = 0;
    for case in &reference.cases {
        let mut errors = Errors::default();
        run_case(case, &mut errors);
        states += case.states.len();
        for (what, e) in errors.0 {
            // The derivatives are the quantities named ∂…
            let tolerance = if what.starts_with('∂') {
                DERIVATIVE_TOLERANCE
            } else {
                TOLERANCE
            };
            assert!(
                e < tolerance,
                "{} ({}, g = {}): {what} relative error {e:e}",
                case.model,
                case.base,
                case.g
            );
            let w = worst.0.entry(what).or_default();
            *w = w.max(e);
        }
    }
    eprintln!(
        "against Pinocchio {} ({} cases, {states} states), max relative error:",
        reference.pinocchio,
        reference.cases.len()
    );
    for (what, e) in &worst.0 {
        eprintln!("  {what:28} {e:.1e}");
    }
    assert!(states >= 50);
}
