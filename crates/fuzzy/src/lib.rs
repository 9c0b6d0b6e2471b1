//! Fuzzy inference: membership functions, Mamdani and Sugeno systems, MATLAB .fis files.
//!
//! A [`FuzzySystem`] is plain data mirroring a .fis file ([`parse_fis`], [`FuzzySystem::to_fis`]).
//! An [`Engine`] is built from it once, validating everything, and then evaluated with no heap
//! allocation and no string look-ups:
//!
//! ```
//! use spacearm_fuzzy::{parse_fis, Engine, EngineOptions};
//!
//! let fis = "[System]\nName='t'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=2\n\
//!            AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='max'\nDefuzzMethod='centroid'\n\
//!            [Input1]\nName='x'\nRange=[0 1]\nNumMFs=2\nMF1='lo':'trimf',[0 0 1]\nMF2='hi':'trimf',[0 1 1]\n\
//!            [Output1]\nName='y'\nRange=[0 1]\nNumMFs=2\nMF1='lo':'trimf',[0 0 1]\nMF2='hi':'trimf',[0 1 1]\n\
//!            [Rules]\n1, 1 (1) : 1\n2, 2 (1) : 1\n";
//! let system = parse_fis(fis)?;
//! let engine = Engine::new(&system, EngineOptions::default())?;
//! let mut ws = engine.workspace();
//! let mut y = [0.0];
//! let report = engine.evaluate(&[0.5], &mut y, &mut ws)?;
//! assert!((y[0] - 0.5).abs() < 1e-15);
//! assert!(report.fallback_outputs().is_empty());
//! # Ok::<(), spacearm_fuzzy::FuzzyError>(())
//! ```

mod defuzz;
mod discrete;
mod engine;
mod error;
pub mod expr;
mod fis;
mod format;
mod function;
mod mf;
pub mod norm;
mod number;
mod options;
mod quad;
mod system;
mod tsukamoto;

pub use engine::{Engine, MAX_VARIABLES, State, Workspace};
pub use error::FuzzyError;
pub use fis::parse_fis;
pub use format::{Document, Format, parse, parse_fcl, parse_fll, write};
pub use function::{Formula, FunctionMf};
pub use mf::{MF_TYPES, MembershipFunction, SugenoOutput};
pub use options::{
    EngineOptions, Evaluation, FUZZYLITE_FIRING_THRESHOLD, MAX_SAMPLES, MAX_TABLE_ENTRIES, Maxima,
    OutOfRange, OutputOptions, Resolution, VarSet,
};
pub use system::{
    Activation, AggregationMethod, AndMethod, Comparison, Connection, Defuzzifier, FuzzySystem,
    Hedge, ImplicationMethod, InputVariable, OrMethod, OutputVariable, PremiseStep, Rule,
    SourceLines, SystemType, Term,
};
