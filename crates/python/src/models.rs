//! `spacearm.Model`: a planar arm or a 3D tree from URDF, one robot interface
//! (`spacearm_sim::plant::Robot`) whichever engine computes it, with its dynamics on one state
//! or on every row of a batch.

use std::path::Path;

use numpy::{AllowTypeChange, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::sync::Arc;

use spacearm_planar::{Arm, MAX_GRAVITY, Mount};
use spacearm_sim::SimError;
use spacearm_sim::plant::{Robot, TreePlant, Workspace, World};
use spacearm_spatial::Base;

use crate::arrays::{Rows, common, output, put_matrix, rows, zeros};
use crate::interrupt::each_row;
use crate::{chain, error};

type Array<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// What a model was made from: what it pickles as.
#[derive(Clone)]
struct Source {
    /// "planar" or "urdf".
    kind: String,
    /// The model file's text (TOML arm or URDF), or `None` for the paper's Table 4 arm.
    text: Option<String>,
    /// The file's name, for errors.
    name: String,
    base: String,
    g: Option<f64>,
}

/// A robot model: a planar arm (`Model.planar`) or a URDF tree (`Model.urdf`).
///
/// Every dynamics method takes one state as 1-D arrays (q, v, tau) or a batch as 2-D arrays
/// (one state per row) and returns numpy arrays of the matching shape. Batches are computed in
/// Rust with the GIL released.
#[pyclass(module = "spacearm._native", frozen)]
pub struct Model {
    robot: Arc<dyn Robot>,
    source: Source,
}

fn planar_mount(base: &str, g: Option<f64>) -> PyResult<Mount> {
    match (base, g) {
        ("fixed", g) => {
            let g = g.unwrap_or(9.8);
            if !(0.0..=MAX_GRAVITY).contains(&g) {
                return Err(error(format!(
                    "g {g:?}: expected 0 <= g <= {MAX_GRAVITY} m/s² (gravity points along -y)"
                )));
            }
            Ok(Mount::Fixed { g })
        }
        ("free", Some(g)) if g != 0.0 => Err(error(format!(
            "g {g:?}: a free-floating base has no gravity; g applies to base=\"fixed\" only"
        ))),
        ("free", _) => Ok(Mount::FreeFloating),
        (other, _) => Err(error(format!(
            "base {other:?}: expected \"fixed\" or \"free\""
        ))),
    }
}

fn spatial_base(base: &str, g: Option<f64>) -> PyResult<Base> {
    match base {
        "fixed" => Ok(Base::Fixed {
            g: g.unwrap_or(9.81),
        }),
        "free" => Ok(Base::FreeFlyer {
            g: g.unwrap_or(0.0),
        }),
        other => Err(error(format!(
            "base {other:?}: expected \"fixed\" or \"free\""
        ))),
    }
}

/// The one place that chooses the engine: a planar arm's TOML or the paper's, or a URDF.
fn build(source: Source) -> PyResult<Model> {
    let robot: Arc<dyn Robot> = match (source.kind.as_str(), &source.text) {
        ("planar", None) => Arc::new(spacearm_planar::Model::paper_table4(planar_mount(
            &source.base,
            source.g,
        )?)),
        ("planar", Some(text)) => {
            let mount = planar_mount(&source.base, source.g)?;
            let path = Path::new(&source.name);
            let arm: Arm = spacearm_scenario::load::parse_toml(path, text).map_err(chain)?;
            let model = spacearm_scenario::arm_model(&arm, mount, "")
                .map_err(|e| chain(spacearm_scenario::load::locate(path, text, e.into())))?;
            Arc::new(model)
        }
        ("urdf", Some(text)) => {
            let base = spatial_base(&source.base, source.g)?;
            let description = spacearm_spatial::parse_urdf(text, &source.name).map_err(error)?;
            Arc::new(TreePlant::new(description, base, None).map_err(error)?)
        }
        (kind, _) => return Err(error(format!("unknown model kind {kind:?}"))),
    };
    Ok(Model { robot, source })
}

/// A model file's text, bounded as `limit` says.
fn read(path: &str, limit: spacearm_scenario::load::ReadLimit) -> PyResult<String> {
    spacearm_scenario::load::read_text(Path::new(path), limit).map_err(chain)
}

/// One state's inputs, in the order the operation takes them.
type Inputs<'s> = [&'s [f64]];

impl Model {
    fn nv(&self) -> usize {
        self.robot.sizes().nv
    }

    fn nq(&self) -> usize {
        self.robot.sizes().nq
    }

    fn n_joints(&self) -> usize {
        self.robot.sizes().joints
    }

    /// Rows of a frame Jacobian as the API gives it: the planar end effector's (x, y), a
    /// spatial frame's twist `[v; ω]`.
    fn twist_rows(&self) -> &'static [usize] {
        match self.robot.world() {
            World::Plane => &[0, 1],
            World::Space => &[0, 1, 2, 3, 4, 5],
        }
    }

    fn frame(&self, frame: Option<&str>) -> PyResult<usize> {
        match frame {
            None => Ok(self.robot.end_effector()),
            Some(f) => self.robot.frame_id(f).map_err(error),
        }
    }

    /// Run `f` on every state of `inputs` (name, array, width, layout) with the GIL released;
    /// each result fills `shape` values.
    fn batch<'py, F>(
        &self,
        py: Python<'py>,
        inputs: &[(&str, &Array<'py>, usize, &str)],
        shape: &[usize],
        f: F,
    ) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(&dyn Robot, &mut Workspace, &Inputs<'_>, &mut [f64]) -> Result<(), SimError> + Sync,
    {
        let rows: Vec<Rows<'_>> = inputs
            .iter()
            .map(|(name, a, w, layout)| rows(a, name, *w, layout))
            .collect::<PyResult<_>>()?;
        let named: Vec<(&str, &Rows<'_>)> = inputs.iter().map(|i| i.0).zip(&rows).collect();
        let (n, batched) = common(&named)?;
        let size: usize = shape.iter().product();
        let mut out = zeros("result", n, size)?;
        let mut scratch = self.robot.workspace();
        let all: Vec<(&[f64], usize)> = rows.iter().map(|r| (r.all(), r.width)).collect();
        let mut state: Vec<&[f64]> = Vec::with_capacity(rows.len());
        each_row(py, n, |k| {
            state.clear();
            state.extend(all.iter().map(|(a, w)| &a[k * w..(k + 1) * w]));
            let o = &mut out[k * size..(k + 1) * size];
            f(self.robot.as_ref(), &mut scratch, &state, o).map_err(|e| {
                if batched {
                    format!("row {k}: {e}")
                } else {
                    e.to_string()
                }
            })
        })?;
        output(py, out, n, batched, shape)
    }

    fn layout(&self) -> String {
        self.coordinates().join(" ")
    }

    /// Names of q's coordinates, as `spacearm dynamics` prints them: a planar arm's joints are
    /// q1..qn, a URDF tree's are its joints' names.
    fn coordinates(&self) -> Vec<String> {
        self.robot.coordinate_names()
    }
}

/// Rows `rows` of a 6-row matrix into `out`, row-major.
fn put_rows(m: &nalgebra::DMatrix<f64>, rows: &[usize], out: &mut [f64]) {
    let cols = m.ncols();
    for (r, &row) in rows.iter().enumerate() {
        for c in 0..cols {
            out[r * cols + c] = m[(row, c)];
        }
    }
}

#[pymethods]
impl Model {
    /// A planar arm: the paper's Table 4 arm, or the arm of a TOML model file (`[base]` and
    /// one `[[links]]` table per link, as `spacearm dynamics --model`). `base` is "fixed"
    /// (ground, gravity `g` along -y, default 9.8) or "free" (free-floating base in orbit).
    #[staticmethod]
    #[pyo3(signature = (path=None, base="fixed", g=None))]
    fn planar(path: Option<&str>, base: &str, g: Option<f64>) -> PyResult<Self> {
        let text = path
            .map(|p| read(p, spacearm_scenario::load::ReadLimit::TOML))
            .transpose()?;
        build(Source {
            kind: "planar".into(),
            text,
            name: path.unwrap_or("table4").into(),
            base: base.into(),
            g,
        })
    }

    /// A planar arm from the text of a TOML model file; `name` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, base="fixed", g=None, name="<string>"))]
    fn planar_from_string(text: &str, base: &str, g: Option<f64>, name: &str) -> PyResult<Self> {
        build(Source {
            kind: "planar".into(),
            text: Some(text.into()),
            name: name.into(),
            base: base.into(),
            g,
        })
    }

    /// A 3D tree from a URDF file. `base` is "fixed" (root link bolted to the world, gravity
    /// `g` along -z, default 9.81) or "free" (a free-flyer, default g = 0: in orbit).
    /// Coordinates are Pinocchio's: q = [x y z qx qy qz qw, q1..qn], v = [v ω, q̇1..q̇n].
    #[staticmethod]
    #[pyo3(signature = (path, base="fixed", g=None))]
    fn urdf(path: &str, base: &str, g: Option<f64>) -> PyResult<Self> {
        Self::urdf_from_string(
            &read(path, spacearm_scenario::load::ReadLimit::URDF)?,
            base,
            g,
            path,
        )
    }

    /// A 3D tree from URDF text; `name` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, base="fixed", g=None, name="<string>"))]
    fn urdf_from_string(text: &str, base: &str, g: Option<f64>, name: &str) -> PyResult<Self> {
        build(Source {
            kind: "urdf".into(),
            text: Some(text.into()),
            name: name.into(),
            base: base.into(),
            g,
        })
    }

    /// Rebuild a pickled model from its file's content (used by pickle).
    #[staticmethod]
    #[pyo3(signature = (kind, text, name, base, g))]
    fn _restore(
        kind: String,
        text: Option<String>,
        name: String,
        base: String,
        g: Option<f64>,
    ) -> PyResult<Self> {
        build(Source {
            kind,
            text,
            name,
            base,
            g,
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let s = &slf.get().source;
        let restore = py.get_type::<Model>().getattr("_restore")?;
        let args = (
            s.kind.clone(),
            s.text.clone(),
            s.name.clone(),
            s.base.clone(),
            s.g,
        );
        PyTuple::new(py, [restore, args.into_pyobject(py)?.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Model.{}({:?}, base={:?}, nq={}, nv={})",
            self.source.kind,
            self.source.name,
            self.source.base,
            self.nq(),
            self.nv()
        )
    }

    /// "planar" or "urdf".
    #[getter]
    fn kind(&self) -> &str {
        &self.source.kind
    }

    /// "fixed" or "free".
    #[getter]
    fn base(&self) -> &str {
        &self.source.base
    }

    /// Gravity, m/s² (0 on a free planar base).
    #[getter]
    fn g(&self) -> f64 {
        self.robot.gravity()
    }

    /// Length of q.
    #[getter(nq)]
    fn py_nq(&self) -> usize {
        self.nq()
    }

    /// Length of v (and of the generalized forces).
    #[getter(nv)]
    fn py_nv(&self) -> usize {
        self.nv()
    }

    /// Actuated joints: the length of tau.
    #[getter(n_joints)]
    fn py_n_joints(&self) -> usize {
        self.n_joints()
    }

    /// Names of the entries of q.
    #[getter(coordinates)]
    fn py_coordinates(&self) -> Vec<String> {
        self.coordinates()
    }

    /// Frame names a Jacobian can be taken at (every link of a URDF; "end_effector" on a
    /// planar arm).
    #[getter]
    fn frames(&self) -> Vec<String> {
        self.robot.frame_names()
    }

    /// Forward dynamics: accelerations v̇ (nv) under joint torques tau (n_joints), by LDLᵀ
    /// (planar) or ABA (URDF).
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: Array<'py>,
        v: Array<'py>,
        tau: Array<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv, n) = (self.layout(), self.nq(), self.nv(), self.n_joints());
        let inputs = [
            ("q", &q, nq, l.as_str()),
            ("v", &v, nv, "one rate per velocity coordinate"),
            ("tau", &tau, n, "one torque per joint"),
        ];
        self.batch(py, &inputs, &[nv], |robot, ws, x, out| {
            robot.forward_dynamics(ws, (x[0], x[1]), x[2], out)
        })
    }

    /// Inverse dynamics: generalized forces (nv) giving accelerations `a` — M(q) a + h(q, v)
    /// (planar) or RNEA (URDF; on a free-flyer the first six entries are the base wrench).
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: Array<'py>,
        v: Array<'py>,
        a: Array<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        let inputs = [
            ("q", &q, nq, l.as_str()),
            ("v", &v, nv, "one rate per velocity coordinate"),
            ("a", &a, nv, "one acceleration per velocity coordinate"),
        ];
        self.batch(py, &inputs, &[nv], |robot, ws, x, out| {
            robot.inverse_dynamics(ws, (x[0], x[1]), x[2], out)
        })
    }

    /// Mass matrix M(q), nv × nv.
    fn mass_matrix<'py>(&self, py: Python<'py>, q: Array<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[nv, nv],
            |robot, ws, x, out| {
                let n = robot.sizes().nv;
                let mut m = nalgebra::DMatrix::zeros(n, n);
                robot.mass_matrix(ws, x[0], &mut m)?;
                put_matrix(&m, out);
                Ok(())
            },
        )
    }

    /// Bias forces h(q, v) = C(q, v) v + G(q), nv.
    fn bias<'py>(
        &self,
        py: Python<'py>,
        q: Array<'py>,
        v: Array<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        let inputs = [
            ("q", &q, nq, l.as_str()),
            ("v", &v, nv, "one rate per velocity coordinate"),
        ];
        self.batch(py, &inputs, &[nv], |robot, ws, x, out| {
            robot.bias(ws, x[0], x[1], out)
        })
    }

    /// Gravity forces G(q), nv.
    fn gravity<'py>(&self, py: Python<'py>, q: Array<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[nv],
            |robot, ws, x, out| robot.gravity_vector(ws, x[0], out),
        )
    }

    /// Jacobian of a frame: planar, ∂(x, y)/∂q of the end effector (2 × nq); URDF, the 6 × nv
    /// frame Jacobian in world axes (Pinocchio's LOCAL_WORLD_ALIGNED), at `frame` (a link
    /// name; default the end effector).
    #[pyo3(signature = (q, frame=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Array<'py>,
        frame: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = self.frame(frame)?;
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        let rows = self.twist_rows();
        let rows_out = rows.len();
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[rows_out, nv],
            |robot, ws, x, out| {
                let mut j = nalgebra::DMatrix::zeros(6, robot.sizes().nv);
                robot.frame_jacobian(ws, x[0], f, &mut j)?;
                put_rows(&j, rows, out);
                Ok(())
            },
        )
    }

    /// Generalized Jacobian J* = J_m − J_b H_b⁻¹ H_bm (2 × n planar, 6 × n URDF): the frame's
    /// velocity per joint rate with zero total momentum, the base reacting freely. On a fixed
    /// base, the joint columns of the ordinary Jacobian.
    #[pyo3(signature = (q, frame=None))]
    fn generalized_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Array<'py>,
        frame: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = self.frame(frame)?;
        let (l, nq, n) = (self.layout(), self.nq(), self.n_joints());
        let rows = self.twist_rows();
        let rows_out = rows.len();
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[rows_out, n],
            |robot, ws, x, out| {
                let mut j = nalgebra::DMatrix::zeros(6, robot.sizes().joints);
                robot.generalized_jacobian(ws, x[0], f, &mut j)?;
                put_rows(&j, rows, out);
                Ok(())
            },
        )
    }

    /// Kinetic energy ½ vᵀ M(q) v (a number per state).
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        q: Array<'py>,
        v: Array<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        let inputs = [
            ("q", &q, nq, l.as_str()),
            ("v", &v, nv, "one rate per velocity coordinate"),
        ];
        self.batch(py, &inputs, &[], |robot, ws, x, out| {
            out[0] = robot.kinetic_energy(ws, x[0], x[1])?;
            Ok(())
        })
    }

    /// Potential energy in gravity (a number per state; 0 in orbit).
    fn potential_energy<'py>(&self, py: Python<'py>, q: Array<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq) = (self.layout(), self.nq());
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[],
            |robot, ws, x, out| {
                out[0] = robot.potential_energy(ws, x[0])?;
                Ok(())
            },
        )
    }

    /// Centre of mass of every moving body, world frame: planar [x, y] (the base included when
    /// it floats), URDF [x, y, z] (as `spacearm dynamics`'s `com`).
    fn center_of_mass<'py>(&self, py: Python<'py>, q: Array<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq) = (self.layout(), self.nq());
        let width = self.robot.world().dims();
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[width],
            |robot, ws, x, out| {
                let c = robot.center_of_mass(ws, x[0])?;
                out.copy_from_slice(&c[..out.len()]);
                Ok(())
            },
        )
    }

    /// Total momentum about the world origin: planar [p_x, p_y, L] (linear, then angular);
    /// URDF [p; L] (6, world axes).
    fn momentum<'py>(
        &self,
        py: Python<'py>,
        q: Array<'py>,
        v: Array<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        let inputs = [
            ("q", &q, nq, l.as_str()),
            ("v", &v, nv, "one rate per velocity coordinate"),
        ];
        let width = match self.robot.world() {
            World::Plane => 3,
            World::Space => 6,
        };
        self.batch(py, &inputs, &[width], |robot, ws, x, out| {
            let h = robot.momentum(ws, x[0], x[1])?;
            match robot.world() {
                World::Plane => out.copy_from_slice(&[h.linear.x, h.linear.y, h.angular.z]),
                World::Space => {
                    out[..3].copy_from_slice(h.linear.as_slice());
                    out[3..].copy_from_slice(h.angular.as_slice());
                }
            }
            Ok(())
        })
    }
}
