//! The recipe of ARCHITECTURE.md, followed from outside the crate: a controller is a law (a
//! [`Controller`]) and a spec (a [`Kind`]), registered once; scenarios then name it like any
//! shipped kind, its keys are checked as theirs are, and it runs through the same loop.

use serde::{Deserialize, Serialize};
use spacearm_sim::SimError;
use spacearm_sim::controller::{Command, Controller, Measurement, Signals};
use spacearm_sim::controllers::{self, BuildContext, Built, Kind};
use spacearm_sim::scenario::{Resources, Scenario};

/// The law: a pure joint damper, τ = −c·q̇, which only ever takes energy out of the arm.
#[derive(Debug, Clone)]
struct Damper {
    damping: Vec<f64>,
}

impl Controller for Damper {
    type State = ();

    fn new_state(&self) {}

    fn signals(&self) -> Signals {
        Signals {
            per_joint: &["damping"],
            scalar: &[],
        }
    }

    fn update(&self, _: &mut (), m: &Measurement, out: &mut Command) -> Result<(), SimError> {
        for (j, c) in self.damping.iter().enumerate() {
            out.tau[j] = -c * m.qd[j];
            out.set(0, j, *c);
        }
        Ok(())
    }
}

/// The spec: `kind = "test-damper"` with one key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct DamperSpec {
    /// N·m·s/rad on every joint.
    damping: f64,
}

impl Kind for DamperSpec {
    const KIND: &'static str = "test-damper";
    const DESCRIPTION: &'static str = "a joint damper (test)";

    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError> {
        let c = spacearm_sim::values::positive("controller.damping", self.damping)?;
        Ok(Built {
            controller: Box::new(Damper {
                damping: vec![c; cx.joints()],
            }),
            resolved: self.clone(),
        })
    }
}

fn register() {
    // Tests of this binary share the registry: the first registers.
    let _ = controllers::register::<DamperSpec>();
}

fn scenario(controller: &str) -> Result<Scenario, String> {
    let text = format!(
        "[plant]\nbase = \"fixed\"\ng = 0.0\n[initial]\nqd = [1.0, -0.5]\n\
         [simulation]\nduration = 3.0\n[controller]\n{controller}"
    );
    toml::from_str(&text).map_err(|e| e.to_string())
}

#[test]
fn a_controller_registered_from_outside_runs_as_a_shipped_one() {
    register();
    assert!(
        controllers::kinds()
            .iter()
            .any(|(k, _)| *k == "test-damper"),
        "listed with the shipped kinds"
    );
    let s = scenario("kind = \"test-damper\"\ndamping = 2.0\n").unwrap();
    let case = s.build("damper", &Resources::default()).unwrap();
    let rec = case.run().unwrap();
    // Without gravity, the arm's energy is kinetic and the damper only removes it: it falls
    // at every sample, and most of it is gone after 3 s.
    let mut ws = case.plant.workspace();
    let energy: Vec<f64> = (0..rec.len())
        .map(|k| {
            let q: Vec<f64> = rec.q.iter().map(|q| q[k]).collect();
            let qd: Vec<f64> = (0..2)
                .map(|j| {
                    // The rate from the torque the damper applied: τ = −c q̇.
                    -rec.tau[j][k] / 2.0
                })
                .collect();
            case.plant.kinetic_energy(&mut ws, &q, &qd).unwrap()
        })
        .collect();
    assert!(energy[0] > 0.1, "{}", energy[0]);
    for k in 1..energy.len() {
        assert!(energy[k] < energy[k - 1], "sample {k}: {energy:?}");
        // Work-energy: with no gravity, the held torque's work over the period, τ_k·Δq, is
        // the change of kinetic energy (to the integrator's error).
        let work: f64 = (0..2)
            .map(|j| rec.tau[j][k - 1] * (rec.q[j][k] - rec.q[j][k - 1]))
            .sum();
        let change = energy[k] - energy[k - 1];
        assert!(
            (change - work).abs() < 1e-8 * energy[0],
            "sample {k}: {change} against {work}"
        );
    }
    // Its resolved section is written back under its kind.
    let written = toml::to_string(&case.resolved.controller).unwrap();
    assert_eq!(written, "kind = \"test-damper\"\ndamping = 2.0\n");
    assert_eq!(rec.joint_signal("damping").unwrap()[1][0], 2.0);
}

#[test]
fn its_keys_are_checked_as_a_shipped_kinds_are() {
    register();
    let e = scenario("kind = \"test-damper\"\ndamping = 2.0\nkp = 1.0\n").unwrap_err();
    assert!(
        e.contains("controller.kp") && e.contains("unknown field"),
        "{e}"
    );
    // Its key in another kind's section names the kind that takes it.
    let e = scenario("kind = \"pid\"\ndamping = 2.0\n").unwrap_err();
    assert!(e.contains("kind = \"test-damper\""), "{e}");
    let s = scenario("kind = \"test-damper\"\ndamping = -1.0\n").unwrap();
    let e = s.build("damper", &Resources::default()).unwrap_err();
    assert!(
        matches!(&e, SimError::Invalid { key, .. } if key == "controller.damping"),
        "{e}"
    );
    // A kind is registered once.
    assert!(controllers::register::<DamperSpec>().is_err());
}
