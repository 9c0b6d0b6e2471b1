//! The paper's fuzzy PID (eq. 8): per joint, a fuzzy system reads the scaled error ke·e and its
//! scaled change kec·ec and returns ΔKp, ΔKi, ΔKd; the gains in force are
//! kp = kp⁰ + k1·ΔKp, ki = ki⁰ + k2·ΔKi, kd = kd⁰ + k3·ΔKd.

use spacearm_fuzzy::{Engine, EngineOptions, OutOfRange, State as FuzzyMemory, Workspace};

use crate::controller::{
    Command, Controller, ErrorRate, GAINS, GravityModel, Measurement, Signals,
};
use crate::controllers::pid::law::PidState;
use crate::error::{Input, SimError};

/// Which printed table drives which gain. The .fis keeps the printed titles (Table 3 → ΔKp,
/// Table 1 → ΔKd); `Swapped` exchanges the two, matching the classic fuzzy-PID tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TableAssignment {
    #[default]
    AsPrinted,
    Swapped,
}

spacearm_model::keyword_serde!(TableAssignment {
    AsPrinted = "as-printed",
    Swapped = "swapped"
});

impl TableAssignment {
    pub fn name(self) -> &'static str {
        match self {
            TableAssignment::AsPrinted => "as-printed",
            TableAssignment::Swapped => "swapped",
        }
    }
}

/// How the fuzzy outputs move the gains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GainScheduling {
    /// Eq. (8) as written: kp = kp⁰ + k1·ΔKp (and likewise ki, kd). With the paper's k1 = 0.1
    /// and ΔKp in [−3, 3], kp moves by ±0.3 on 250.
    #[default]
    Absolute,
    /// Scalings relative to the initial gains: kp = kp⁰·(1 + k1·ΔKp), so k1 = 0.1 moves kp by
    /// ±30 %, and a tuner can reach useful gains whatever kp⁰'s magnitude.
    Relative,
}

spacearm_model::keyword_serde!(GainScheduling {
    Absolute = "absolute",
    Relative = "relative"
});

/// Lower limit on the scheduled gains.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GainFloor {
    /// Eq. (8) as written: a gain may go negative (k2·ΔKi can exceed ki⁰).
    #[default]
    None,
    /// Gains are clipped at zero.
    Zero,
}

spacearm_model::keyword_serde!(GainFloor {
    None = "none",
    Zero = "zero"
});

impl GainFloor {
    pub fn name(self) -> &'static str {
        match self {
            GainFloor::None => "none",
            GainFloor::Zero => "zero",
        }
    }
}

/// Fuzzy gain-scheduled PID: its parameters and the engine built from its .fis.
#[derive(Debug, Clone)]
pub struct FuzzyPid {
    pub params: FuzzyPidParams,
    engine: Engine,
    /// Engine input indices of e and ec, and output indices feeding kp, ki, kd.
    inputs: [usize; 2],
    outputs: [usize; 3],
}

/// State of a fuzzy PID run: the PID's integral and previous error, the engine's scratch, and
/// how many samples fell back to an output default.
#[derive(Debug, Clone)]
pub struct FuzzyPidState {
    pub pid: PidState,
    workspace: Workspace,
    /// Per joint, what the engine keeps from one sample to the next (fuzzylite's
    /// lock-previous outputs; nothing for a .fis controller).
    memory: Vec<FuzzyMemory>,
    outputs: Vec<f64>,
    pub fallbacks: usize,
    /// Samples at which a scaled input was outside its universe.
    pub saturations: usize,
}

/// Inputs `e`, `ec` and outputs `dKp`, `dKi`, `dKd` by name, or by position when the names differ.
fn layout(engine: &Engine) -> Result<([usize; 2], [usize; 3]), SimError> {
    let sys = engine.system();
    let inputs = match (sys.input_index("e"), sys.input_index("ec")) {
        (Some(a), Some(b)) => [a, b],
        _ if sys.inputs.len() == 2 => [0, 1],
        _ => {
            return Err(SimError::Input {
                input: Input::FuzzySystem,
                reason: format!("{} inputs, expected 2 (e, ec)", sys.inputs.len()),
            });
        }
    };
    let outputs = match (
        sys.output_index("dKp"),
        sys.output_index("dKi"),
        sys.output_index("dKd"),
    ) {
        (Some(a), Some(b), Some(c)) => [a, b, c],
        _ if sys.outputs.len() == 3 => [0, 1, 2],
        _ => {
            return Err(SimError::Input {
                input: Input::FuzzySystem,
                reason: format!("{} outputs, expected 3 (dKp, dKi, dKd)", sys.outputs.len()),
            });
        }
    };
    Ok((inputs, outputs))
}

/// Everything of a fuzzy PID but its engine.
#[derive(Debug, Clone)]
pub struct FuzzyPidParams {
    /// Initial gains kp⁰, ki⁰, kd⁰ per joint.
    pub kp0: Vec<f64>,
    pub ki0: Vec<f64>,
    pub kd0: Vec<f64>,
    /// Input scaling of e and ec.
    pub ke: f64,
    pub kec: f64,
    /// Output scaling: kp = kp⁰ + k1·ΔKp, ki = ki⁰ + k2·ΔKi, kd = kd⁰ + k3·ΔKd.
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    /// Source of ė in the derivative term.
    pub derivative: ErrorRate,
    /// Source of the fuzzy input ec: ė (rate) or e_k − e_{k−1} (difference, per sample).
    pub ec: ErrorRate,
    /// Clamp ke·e and kec·ec to the input universes before fuzzification; otherwise the
    /// membership functions are evaluated at the raw values, as MATLAB's evalfis does.
    pub saturate_inputs: bool,
    pub gain_floor: GainFloor,
    pub tables: TableAssignment,
    pub scheduling: GainScheduling,
    pub gravity: Option<GravityModel>,
}

impl FuzzyPid {
    /// The engine's out-of-range policy is set from `saturate_inputs` (clamp, or evaluate as
    /// given), whatever policy it was built with.
    pub fn new(p: FuzzyPidParams, engine: Engine) -> Result<Self, SimError> {
        let (inputs, [op, oi, od]) = layout(&engine)?;
        let outputs = match p.tables {
            TableAssignment::AsPrinted => [op, oi, od],
            TableAssignment::Swapped => [od, oi, op],
        };
        let policy = if p.saturate_inputs {
            OutOfRange::Clamp
        } else {
            OutOfRange::Unclamped
        };
        let engine = if engine.options().out_of_range == policy {
            engine
        } else {
            let options = EngineOptions {
                out_of_range: policy,
                ..engine.options().clone()
            };
            Engine::new(engine.system(), options).map_err(|e| SimError::Fuzzy(e.to_string()))?
        };
        Ok(FuzzyPid {
            params: p,
            engine,
            inputs,
            outputs,
        })
    }

    pub fn engine(&self) -> &Engine {
        &self.engine
    }
}

impl Controller for FuzzyPid {
    type State = FuzzyPidState;

    fn new_state(&self) -> FuzzyPidState {
        FuzzyPidState {
            pid: PidState::new(self.params.kp0.len(), self.params.gravity.as_ref()),
            workspace: self.engine.workspace(),
            memory: vec![self.engine.state(); self.params.kp0.len()],
            outputs: vec![0.0; self.engine.num_outputs()],
            fallbacks: 0,
            saturations: 0,
        }
    }

    fn update(
        &self,
        s: &mut FuzzyPidState,
        m: &Measurement,
        out: &mut Command,
    ) -> Result<(), SimError> {
        let mut x = [0.0; 2];
        let (mut fell_back, mut saturated) = (false, false);
        for j in 0..self.params.kp0.len() {
            let e = m.q_des[j] - m.q[j];
            let rate = m.qd_des[j] - m.qd[j];
            let started = s.pid.started;
            let previous = s.pid.previous_error[j];
            let edot = s.pid.advance(j, e, rate, m, self.params.derivative);
            let ec = match self.params.ec {
                ErrorRate::Rate => rate,
                ErrorRate::Difference if started => e - previous,
                ErrorRate::Difference => 0.0,
            };
            x[self.inputs[0]] = self.params.ke * e;
            x[self.inputs[1]] = self.params.kec * ec;
            let report = self
                .engine
                .evaluate_with(&x, &mut s.outputs, &mut s.workspace, &mut s.memory[j])
                .map_err(|err| {
                    SimError::Fuzzy(format!("joint {} at t = {:?} s: {err}", j + 1, m.t))
                })?;
            fell_back |= !report.fallback_outputs().is_empty();
            saturated |= !report.out_of_range_inputs.is_empty();
            let floor = |g: f64| match self.params.gain_floor {
                GainFloor::None => g,
                GainFloor::Zero => g.max(0.0),
            };
            let p = &self.params;
            let scheduled = |g0: f64, k: f64, out: usize| match p.scheduling {
                GainScheduling::Absolute => g0 + k * s.outputs[out],
                GainScheduling::Relative => g0 * (1.0 + k * s.outputs[out]),
            };
            let kp = floor(scheduled(p.kp0[j], p.k1, self.outputs[0]));
            let ki = floor(scheduled(p.ki0[j], p.k2, self.outputs[1]));
            let kd = floor(scheduled(p.kd0[j], p.k3, self.outputs[2]));
            out.tau[j] = kp * e + ki * s.pid.integral[j] + kd * edot;
            out.set(0, j, kp);
            out.set(1, j, ki);
            out.set(2, j, kd);
            s.pid.previous_error[j] = e;
        }
        s.pid.started = true;
        s.fallbacks += usize::from(fell_back);
        s.saturations += usize::from(saturated);
        if let (Some(g), Some((d, buf))) = (&self.params.gravity, s.pid.gravity_scratch.as_mut()) {
            g.add_to(d, m.q, buf, out.tau)?;
        }
        Ok(())
    }

    fn signals(&self) -> Signals {
        Signals {
            per_joint: GAINS,
            scalar: &[],
        }
    }

    /// `fuzzy_fallbacks`: samples at which the engine fired no rule for some output (it then
    /// used the output's default); `fuzzy_saturations`: samples at which a scaled input was
    /// outside its universe (clamped, or evaluated as given when saturation is off).
    fn counters(&self, s: &FuzzyPidState) -> Vec<(&'static str, usize)> {
        vec![
            ("fuzzy_fallbacks", s.fallbacks),
            ("fuzzy_saturations", s.saturations),
        ]
    }
}
