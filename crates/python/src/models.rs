//! `spacearm.Model`: a planar arm (spacearm-model) or a 3D tree from URDF (spacearm-spatial),
//! with its dynamics on one state or on every row of a batch.

use std::path::Path;

use numpy::{AllowTypeChange, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use spacearm_model::{Arm, MAX_GRAVITY, Mount};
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

enum Inner {
    Planar(spacearm_model::Model),
    Spatial(spacearm_spatial::Model),
}

enum Scratch {
    Planar(spacearm_model::Data),
    Spatial(spacearm_spatial::Data),
}

/// A robot model: a planar arm (`Model.planar`) or a URDF tree (`Model.urdf`).
///
/// Every dynamics method takes one state as 1-D arrays (q, v, tau) or a batch as 2-D arrays
/// (one state per row) and returns numpy arrays of the matching shape. Batches are computed in
/// Rust with the GIL released.
#[pyclass(module = "spacearm._native", frozen)]
pub struct Model {
    inner: Inner,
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

fn build(source: Source) -> PyResult<Model> {
    let inner = match (source.kind.as_str(), &source.text) {
        ("planar", None) => Inner::Planar(spacearm_model::Model::paper_table4(planar_mount(
            &source.base,
            source.g,
        )?)),
        ("planar", Some(text)) => {
            let mount = planar_mount(&source.base, source.g)?;
            let path = Path::new(&source.name);
            let arm: Arm = spacearm_sim::load::parse_toml(path, text).map_err(chain)?;
            let model = spacearm_sim::scenario::arm_model(&arm, mount, "")
                .map_err(|e| chain(spacearm_sim::load::locate(path, text, e.into())))?;
            Inner::Planar(model)
        }
        ("urdf", Some(text)) => {
            let base = spatial_base(&source.base, source.g)?;
            let model =
                spacearm_spatial::Model::from_urdf(text, &source.name, base).map_err(error)?;
            Inner::Spatial(model)
        }
        (kind, _) => return Err(error(format!("unknown model kind {kind:?}"))),
    };
    Ok(Model { inner, source })
}

fn read(path: &str) -> PyResult<String> {
    spacearm_sim::load::read_text(Path::new(path)).map_err(chain)
}

/// One state's inputs, in the order the operation takes them.
type Inputs<'s> = [&'s [f64]];

impl Model {
    fn nv(&self) -> usize {
        match &self.inner {
            Inner::Planar(m) => m.nq(),
            Inner::Spatial(m) => m.nv(),
        }
    }

    fn nq(&self) -> usize {
        match &self.inner {
            Inner::Planar(m) => m.nq(),
            Inner::Spatial(m) => m.nq(),
        }
    }

    /// Rows of a frame Jacobian: the planar end effector's (x, y), a spatial frame's twist.
    fn twist_rows(&self) -> usize {
        match &self.inner {
            Inner::Planar(_) => 2,
            Inner::Spatial(_) => 6,
        }
    }

    fn n_joints(&self) -> usize {
        match &self.inner {
            Inner::Planar(m) => m.n_joints(),
            Inner::Spatial(m) => m.n_actuated(),
        }
    }

    fn scratch(&self) -> Scratch {
        match &self.inner {
            Inner::Planar(m) => Scratch::Planar(m.data()),
            Inner::Spatial(m) => Scratch::Spatial(m.data()),
        }
    }

    fn frame(&self, frame: Option<&str>) -> PyResult<usize> {
        match (&self.inner, frame) {
            (Inner::Spatial(m), None) => Ok(m.end_effector()),
            (Inner::Spatial(m), Some(f)) => m.frame_id(f).map_err(error),
            (Inner::Planar(_), None | Some("end_effector")) => Ok(0),
            (Inner::Planar(_), Some(f)) => Err(error(format!(
                "frame {f:?}: a planar arm has one frame, \"end_effector\""
            ))),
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
        F: Fn(&Inner, &mut Scratch, &Inputs<'_>, &mut [f64]) -> Result<(), String> + Sync,
    {
        let rows: Vec<Rows<'_>> = inputs
            .iter()
            .map(|(name, a, w, layout)| rows(a, name, *w, layout))
            .collect::<PyResult<_>>()?;
        let named: Vec<(&str, &Rows<'_>)> = inputs.iter().map(|i| i.0).zip(&rows).collect();
        let (n, batched) = common(&named)?;
        let size: usize = shape.iter().product();
        let mut out = zeros("result", n, size)?;
        let mut scratch = self.scratch();
        let all: Vec<(&[f64], usize)> = rows.iter().map(|r| (r.all(), r.width)).collect();
        let mut state: Vec<&[f64]> = Vec::with_capacity(rows.len());
        each_row(py, n, |k| {
            state.clear();
            state.extend(all.iter().map(|(a, w)| &a[k * w..(k + 1) * w]));
            let o = &mut out[k * size..(k + 1) * size];
            f(&self.inner, &mut scratch, &state, o)
                .map_err(|e| if batched { format!("row {k}: {e}") } else { e })
        })?;
        output(py, out, n, batched, shape)
    }

    fn layout(&self) -> String {
        self.coordinates().join(" ")
    }

    /// Names of q's coordinates, as `spacearm dynamics` prints them: a planar arm's joints are
    /// q1..qn, a URDF tree's are its joints' names.
    fn coordinates(&self) -> Vec<String> {
        let joints: Vec<String> = match &self.inner {
            Inner::Planar(_) => (1..=self.n_joints()).map(|j| format!("q{j}")).collect(),
            Inner::Spatial(m) => m
                .joints()
                .iter()
                .filter(|j| j.parent.is_some() || !m.base().is_free())
                .map(|j| j.name.clone())
                .collect(),
        };
        let joints = joints.into_iter();
        match &self.inner {
            Inner::Planar(m) if m.mount().is_free() => ["x0", "y0", "theta0"]
                .map(String::from)
                .into_iter()
                .chain(joints)
                .collect(),
            Inner::Spatial(m) if m.base().is_free() => ["x", "y", "z", "qx", "qy", "qz", "qw"]
                .map(String::from)
                .into_iter()
                .chain(joints)
                .collect(),
            _ => joints.collect(),
        }
    }
}

fn copy(dst: &mut [f64], src: &[f64]) {
    dst.copy_from_slice(src);
}

macro_rules! both {
    ($inner:expr, $scratch:expr, |$m:ident, $d:ident| $planar:expr, |$m2:ident, $d2:ident| $spatial:expr) => {
        match ($inner, $scratch) {
            (Inner::Planar($m), Scratch::Planar($d)) => $planar.map_err(|e| e.to_string()),
            (Inner::Spatial($m2), Scratch::Spatial($d2)) => $spatial.map_err(|e| e.to_string()),
            _ => unreachable!("scratch made by the same model"),
        }
    };
}

#[pymethods]
impl Model {
    /// A planar arm: the paper's Table 4 arm, or the arm of a TOML model file (`[base]` and
    /// one `[[links]]` table per link, as `spacearm dynamics --model`). `base` is "fixed"
    /// (ground, gravity `g` along -y, default 9.8) or "free" (free-floating base in orbit).
    #[staticmethod]
    #[pyo3(signature = (path=None, base="fixed", g=None))]
    fn planar(path: Option<&str>, base: &str, g: Option<f64>) -> PyResult<Self> {
        let text = path.map(read).transpose()?;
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
        Self::urdf_from_string(&read(path)?, base, g, path)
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
        match &self.inner {
            Inner::Planar(m) => m.gravity(),
            Inner::Spatial(m) => m.gravity(),
        }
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
        match &self.inner {
            Inner::Planar(_) => vec!["end_effector".into()],
            Inner::Spatial(m) => m.frames().iter().map(|f| f.name.clone()).collect(),
        }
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
        self.batch(py, &inputs, &[nv], |inner, s, x, out| {
            both!(
                inner,
                s,
                |m, d| m
                    .forward_dynamics(d, x[0], x[1], x[2])
                    .map(|a| copy(out, a)),
                |m, d| m.aba(d, x[0], x[1], x[2]).map(|a| copy(out, a.as_slice()))
            )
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
        self.batch(py, &inputs, &[nv], |inner, s, x, out| {
            both!(
                inner,
                s,
                |m, d| m
                    .bias(d, x[0], x[1])
                    .map(|h| copy(out, h.as_slice()))
                    .and_then(|()| {
                        let mm = m.mass_matrix(d, x[0])?;
                        for (i, o) in out.iter_mut().enumerate() {
                            *o += (0..x[2].len()).map(|j| mm[(i, j)] * x[2][j]).sum::<f64>();
                        }
                        Ok(())
                    }),
                |m, d| m.rnea(d, x[0], x[1], x[2]).map(|t| copy(out, t.as_slice()))
            )
        })
    }

    /// Mass matrix M(q), nv × nv.
    fn mass_matrix<'py>(&self, py: Python<'py>, q: Array<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[nv, nv],
            |inner, s, x, out| {
                both!(
                    inner,
                    s,
                    |m, d| m.mass_matrix(d, x[0]).map(|mm| put_matrix(mm, out)),
                    |m, d| m.crba(d, x[0]).map(|mm| put_matrix(mm, out))
                )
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
        self.batch(py, &inputs, &[nv], |inner, s, x, out| {
            both!(
                inner,
                s,
                |m, d| m.bias(d, x[0], x[1]).map(|h| copy(out, h.as_slice())),
                |m, d| m
                    .nonlinear_effects(d, x[0], x[1])
                    .map(|h| copy(out, h.as_slice()))
            )
        })
    }

    /// Gravity forces G(q), nv.
    fn gravity<'py>(&self, py: Python<'py>, q: Array<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq, nv) = (self.layout(), self.nq(), self.nv());
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[nv],
            |inner, s, x, out| {
                both!(
                    inner,
                    s,
                    |m, d| m.gravity_vector(d, x[0]).map(|g| copy(out, g.as_slice())),
                    |m, d| m.gravity_vector(d, x[0]).map(|g| copy(out, g.as_slice()))
                )
            },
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
        let rows_out = self.twist_rows();
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[rows_out, nv],
            |inner, s, x, out| {
                both!(
                    inner,
                    s,
                    |m, d| m.jacobian(d, x[0]).map(|j| put_matrix(j, out)),
                    |m, d| m.frame_jacobian(d, x[0], f).map(|j| put_matrix(j, out))
                )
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
        let rows_out = self.twist_rows();
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[rows_out, n],
            |inner, s, x, out| {
                both!(
                    inner,
                    s,
                    |m, d| m.generalized_jacobian(d, x[0]).map(|j| put_matrix(j, out)),
                    |m, d| m
                        .generalized_jacobian(d, x[0], f)
                        .map(|j| put_matrix(j, out))
                )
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
        self.batch(py, &inputs, &[], |inner, s, x, out| {
            both!(
                inner,
                s,
                |m, d| m.kinetic_energy(d, x[0], x[1]).map(|e| out[0] = e),
                |m, d| m.kinetic_energy(d, x[0], x[1]).map(|e| out[0] = e)
            )
        })
    }

    /// Potential energy in gravity (a number per state; 0 in orbit).
    fn potential_energy<'py>(&self, py: Python<'py>, q: Array<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq) = (self.layout(), self.nq());
        self.batch(py, &[("q", &q, nq, l.as_str())], &[], |inner, s, x, out| {
            both!(
                inner,
                s,
                |m, d| m.potential_energy(d, x[0]).map(|e| out[0] = e),
                |m, d| m.potential_energy(d, x[0]).map(|e| out[0] = e)
            )
        })
    }

    /// Centre of mass of every moving body, world frame: planar [x, y] (the base included when
    /// it floats), URDF [x, y, z] (as `spacearm dynamics`'s `com`).
    fn center_of_mass<'py>(&self, py: Python<'py>, q: Array<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (l, nq) = (self.layout(), self.nq());
        let width = if matches!(self.inner, Inner::Planar(_)) {
            2
        } else {
            3
        };
        self.batch(
            py,
            &[("q", &q, nq, l.as_str())],
            &[width],
            |inner, s, x, out| {
                both!(
                    inner,
                    s,
                    |m, d| m
                        .center_of_mass(d, x[0])
                        .map(|c| out.copy_from_slice(c.as_slice())),
                    |m, d| m
                        .center_of_mass(d, x[0])
                        .map(|c| out.copy_from_slice(c.as_slice()))
                )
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
        let width = if matches!(self.inner, Inner::Planar(_)) {
            3
        } else {
            6
        };
        self.batch(py, &inputs, &[width], |inner, s, x, out| {
            both!(
                inner,
                s,
                |m, d| m.linear_momentum(d, x[0], x[1]).and_then(|p| {
                    let l = m.angular_momentum(d, x[0], x[1])?;
                    out.copy_from_slice(&[p.x, p.y, l]);
                    Ok(())
                }),
                |m, d| m.momentum(d, x[0], x[1]).map(|h| {
                    out[..3].copy_from_slice(h.linear.as_slice());
                    out[3..].copy_from_slice(h.angular.as_slice());
                })
            )
        })
    }
}
