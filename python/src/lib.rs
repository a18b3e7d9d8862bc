//! `lead_rubber._native`: the Rust half of the Python package `lead_rubber` (PyO3,
//! numpy). Parameters, the basic 2-D and 3-D elements, the stateless kernel and whole
//! histories run in Rust through the loop of `lrb run` ([`lrb_cli::history::drive`]),
//! with the GIL released. Every failure is a typed Python exception naming the field
//! (`docs/python.md`). Units: those of the parameter file (kN, mm, s by default).
#![forbid(unsafe_code)]

use std::sync::Arc;

use lead_rubber::error::first_non_finite;
use lead_rubber::params::{PRESETS, UnitSystem};
use lead_rubber::{
    BasicElement2d, BasicElement3d, Bearing2d, Bearing3d, BearingElement, BearingParams,
    ElementError, Input2d, Input3d, ParamError as RsParamError, Response, State,
    StepError as RsStepError, TangentKind,
};
use lrb_cli::history::{self, AxialControl, History, HistoryRow};
use lrb_cli::{output, run as cli_run};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::BoundObject;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

create_exception!(
    lead_rubber,
    ParamError,
    PyValueError,
    "Invalid parameters: `field` (dotted path as in the file), `value`, `limit`, and \
     `violations` (every broken constraint as (field, value, limit))."
);
create_exception!(
    lead_rubber,
    InputError,
    PyValueError,
    "Invalid input (shape, length, non-finite value, unknown name): `field` names it."
);
create_exception!(
    lead_rubber,
    StepError,
    PyRuntimeError,
    "A state determination failed (committed state untouched): `recoverable` says whether \
     a smaller step may help; `row` is the 0-based history row in `run` (else None)."
);

/// Raises `exc` with `message` and the attributes `attrs` set on the instance.
fn raise<E: pyo3::PyTypeInfo>(
    py: Python<'_>,
    message: String,
    attrs: &[(&str, Py<PyAny>)],
) -> PyErr {
    let err = PyErr::new::<E, _>(message);
    for (k, v) in attrs {
        // Setting an attribute on a fresh exception instance cannot fail.
        let _ = err.value(py).setattr(*k, v.clone_ref(py));
    }
    err
}

fn obj<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    v.into_pyobject(py)
        .map(|b| b.into_any().unbind())
        .unwrap_or_else(|_| py.None())
}

/// An input error naming `field`.
fn input_error(py: Python<'_>, field: &str, message: String) -> PyErr {
    raise::<InputError>(py, message, &[("field", obj(py, field))])
}

/// The field a parser message names (`unknown field `x``, `missing field `x``), if any.
fn parsed_field(message: &str) -> Option<String> {
    ["unknown field `", "missing field `", "unknown variant `"]
        .iter()
        .find_map(|key| {
            let rest = &message[message.find(key)? + key.len()..];
            Some(rest[..rest.find('`')?].to_string())
        })
}

fn param_error(py: Python<'_>, e: RsParamError) -> PyErr {
    let message = e.to_string();
    let (field, value, limit, violations): (
        Option<String>,
        Option<String>,
        Option<String>,
        Vec<_>,
    ) = match &e {
        RsParamError::Parse { message, .. } => {
            (parsed_field(message), None, Some(message.clone()), vec![])
        }
        RsParamError::Invalid(v) => (
            v.first().map(|x| x.field.clone()),
            v.first().map(|x| x.value.clone()),
            v.first().map(|x| x.limit.clone()),
            v.iter()
                .map(|x| (x.field.clone(), x.value.clone(), x.limit.clone()))
                .collect(),
        ),
        RsParamError::UnknownPreset { name, known } => (
            Some("preset".into()),
            Some(name.clone()),
            Some(format!("one of {}", known.join(", "))),
            vec![],
        ),
    };
    raise::<ParamError>(
        py,
        message,
        &[
            ("field", obj(py, field)),
            ("value", obj(py, value)),
            ("limit", obj(py, limit)),
            ("violations", obj(py, violations)),
        ],
    )
}

fn step_error(py: Python<'_>, e: &RsStepError, row: Option<usize>) -> PyErr {
    let message = match row {
        Some(i) => format!("history row {i}: {e}"),
        None => e.to_string(),
    };
    raise::<StepError>(
        py,
        message,
        &[
            ("recoverable", obj(py, e.is_recoverable())),
            ("row", obj(py, row)),
        ],
    )
}

fn element_error(py: Python<'_>, e: &ElementError) -> PyErr {
    match e {
        ElementError::Step(s) => step_error(py, s, None),
        ElementError::Length { field, .. }
        | ElementError::Config { field, .. }
        | ElementError::NonFinite { field, .. } => input_error(py, field, e.to_string()),
        ElementError::ResponseUnavailable { .. } => input_error(py, "response", e.to_string()),
        ElementError::Record(_) => input_error(py, "record", e.to_string()),
        _ => raise::<StepError>(
            py,
            e.to_string(),
            &[
                ("recoverable", obj(py, e.is_recoverable())),
                ("row", py.None()),
            ],
        ),
    }
}

/// Refuses a non-finite entry of `values`, naming `field[i]`.
fn check_finite(py: Python<'_>, field: &str, values: &[f64]) -> PyResult<()> {
    match first_non_finite(values) {
        Some((i, v)) => Err(input_error(
            py,
            field,
            format!("{field}[{i}] = {v} is not finite"),
        )),
        None => Ok(()),
    }
}

/// A contiguous copy-free view of a 1-D float array (numpy arrays of other layouts are
/// made contiguous by the Python layer).
fn slice<'a>(py: Python<'_>, field: &str, a: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
    let s = a
        .as_slice()
        .map_err(|_| input_error(py, field, format!("{field} must be a contiguous 1-D array")))?;
    check_finite(py, field, s)?;
    Ok(s)
}

/// A validated bearing parameter set (`docs/theory.md` §1; schema `docs/parameters.md`).
/// Build it with `Params.preset`, `Params.from_toml`, `Params.from_json`,
/// `Params.from_dict` or `Params.from_file` (the Python layer); invalid values raise
/// `ParamError` naming the field.
#[pyclass(frozen, module = "lead_rubber")]
#[derive(Clone)]
pub struct Params {
    inner: Arc<BearingParams>,
}

impl Params {
    fn wrap(py: Python<'_>, r: Result<BearingParams, RsParamError>) -> PyResult<Self> {
        r.map(|p| Params { inner: Arc::new(p) })
            .map_err(|e| param_error(py, e))
    }
}

#[pymethods]
impl Params {
    /// A built-in preset (`presets()` lists them).
    #[staticmethod]
    fn preset(py: Python<'_>, name: &str) -> PyResult<Self> {
        Self::wrap(py, BearingParams::preset(name))
    }

    /// Parses and validates TOML text.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        Self::wrap(py, BearingParams::from_toml_str(text))
    }

    /// Parses and validates JSON text (an object of the parameter tables).
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<Self> {
        Self::wrap(py, BearingParams::from_json_str(text))
    }

    /// The parameters as TOML text (round-trips through `from_toml`).
    fn to_toml(&self) -> String {
        self.inner.to_toml_string()
    }

    /// The parameters as JSON text (round-trips through `from_json`).
    fn to_json(&self) -> String {
        self.inner.to_json_string()
    }

    /// The same bearing in the unit system `label` (`FORCE-LENGTH-s`, e.g. `N-m-s`).
    fn to_units(&self, py: Python<'_>, label: &str) -> PyResult<Self> {
        let to = UnitSystem::named("units", label).map_err(|e| param_error(py, e))?;
        let spec = self
            .inner
            .spec()
            .to_units(&to)
            .map_err(|e| param_error(py, e))?;
        Self::wrap(py, BearingParams::new(spec))
    }

    /// The declared unit system (`kN-mm-s` by default).
    #[getter]
    fn units(&self) -> String {
        self.inner.spec().units.clone()
    }

    /// The file's `name` field, if any.
    #[getter]
    fn name(&self) -> Option<String> {
        self.inner.spec().name.clone()
    }

    /// Whether the bearing has a lead core that heats (`docs/theory.md` §13).
    #[getter]
    fn heating(&self) -> bool {
        self.inner.heating().is_some()
    }

    /// The derived quantities (`docs/theory.md` §1, §6) as a dict, in model units.
    fn derived<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.inner.derived();
        let out = PyDict::new(py);
        for (k, v) in d.named() {
            out.set_item(k, v)?;
        }
        Ok(out)
    }

    fn __eq__(&self, other: &Params) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        let spec = self.inner.spec();
        match &spec.name {
            Some(n) => format!("Params(name={n:?}, units={:?})", spec.units),
            None => format!("Params(units={:?})", spec.units),
        }
    }
}

/// Names of the built-in presets.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    PRESETS.to_vec()
}

/// A column-major `rows × cols` matrix as a 2-D numpy array.
fn matrix<'py>(
    py: Python<'py>,
    cm: &[f64],
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rm: Vec<f64> = (0..rows * cols)
        .map(|k| cm[(k / cols) + (k % cols) * rows])
        .collect();
    PyArray1::from_vec(py, rm).reshape([rows, cols])
}

/// The names of the limit states set in a report (`docs/reliability.md`).
fn limit_names(l: lead_rubber::Limits) -> Vec<&'static str> {
    l.iter().map(|s| s.name()).collect()
}

/// One bearing element at basic level: 2-D (inputs `u`, `w`) or 3-D (`uy`, `uz`, `w`),
/// with the host state machine trial / commit / revert / revert-to-start
/// (`docs/theory.md` §2). `Element2d` and `Element3d` (the Python layer) fix `dim`.
#[pyclass(unsendable, subclass, module = "lead_rubber")]
pub struct Element {
    el: Box<dyn BearingElement>,
    params: Arc<BearingParams>,
    out: Vec<f64>,
}

impl Element {
    fn input(&self, py: Python<'_>, input: &PyReadonlyArray1<'_, f64>) -> PyResult<Vec<f64>> {
        let s = slice(py, "input", input)?;
        if s.len() != self.el.input_len() {
            return Err(input_error(
                py,
                "input",
                format!(
                    "input has length {}, a {} element needs {} ({})",
                    s.len(),
                    self.el.kind(),
                    self.el.input_len(),
                    self.el.input_names().join(", ")
                ),
            ));
        }
        Ok(s.to_vec())
    }
}

#[pymethods]
impl Element {
    #[new]
    #[pyo3(signature = (params, dim = 2))]
    fn new(py: Python<'_>, params: &Params, dim: usize) -> PyResult<Self> {
        let p = params.inner.clone();
        let el: Result<Box<dyn BearingElement>, ElementError> = match dim {
            2 => BasicElement2d::new(p.clone()).map(|e| Box::new(e) as Box<dyn BearingElement>),
            3 => BasicElement3d::new(p.clone()).map(|e| Box::new(e) as Box<dyn BearingElement>),
            _ => {
                return Err(input_error(
                    py,
                    "dim",
                    format!("dim = {dim}: must be 2 or 3"),
                ));
            }
        };
        Ok(Element {
            el: el.map_err(|e| element_error(py, &e))?,
            params: p,
            out: Vec::new(),
        })
    }

    /// The input names (`u, w` or `uy, uz, w`).
    #[getter]
    fn input_names(&self) -> Vec<&'static str> {
        self.el.input_names().to_vec()
    }

    /// Sets the time increment (s) of the next trials (heating conducts over it).
    fn set_time_increment(&mut self, dt: f64) {
        self.el.set_time_increment(dt);
    }

    /// Solves a trial from the committed state at `input`; raises `StepError` (the
    /// committed state is kept) or `InputError` (wrong length, non-finite).
    fn trial(&mut self, py: Python<'_>, input: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let v = self.input(py, &input)?;
        self.el
            .set_trial(&v)
            .map(|_| ())
            .map_err(|e| element_error(py, &e))
    }

    /// Solves a trial at lateral `input` (the last entry, `w`, is found) carrying the
    /// axial compression `P`; returns the `w` found.
    #[pyo3(name = "trial_axial_load")]
    fn trial_axial_load(
        &mut self,
        py: Python<'_>,
        input: PyReadonlyArray1<'_, f64>,
        #[allow(non_snake_case)] P: f64,
    ) -> PyResult<f64> {
        let v = self.input(py, &input)?;
        check_finite(py, "P", &[P])?;
        let dof = v.len() - 1;
        self.el
            .set_trial_axial_load(&v, dof, P)
            .map(|t| t.value)
            .map_err(|e| element_error(py, &e))
    }

    /// Accepts the current trial (refused after a failed trial).
    fn commit(&mut self, py: Python<'_>) -> PyResult<()> {
        self.el.commit().map_err(|e| element_error(py, &e))
    }

    /// Back to the last committed state.
    fn revert(&mut self) {
        self.el.revert_to_last_commit();
    }

    /// Back to the virgin state.
    fn revert_to_start(&mut self) {
        self.el.revert_to_start();
    }

    /// Basic forces of the current trial (the shear force(s), `P`, then the end moment(s)).
    #[getter]
    fn force<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.el.resisting_force())
    }

    /// Consistent tangent of the current trial (force × input).
    #[getter]
    fn tangent<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(
            py,
            self.el.tangent(),
            self.el.force_len(),
            self.el.input_len(),
        )
    }

    /// Axial compression `P` of the current trial.
    #[getter]
    fn axial_force(&self) -> f64 {
        self.el.axial_force()
    }

    /// The limit states the current trial is past (names, `docs/reliability.md`).
    #[getter]
    fn limit_states(&self) -> Vec<&'static str> {
        limit_names(self.report_limits())
    }

    /// The lead core's temperature (°C) at the current trial; None without heating.
    #[getter]
    fn lead_temperature(&self) -> Option<f64> {
        self.params
            .heating()
            .map(|h| h.initial_temperature + self.el.lead_temperature_rise())
    }

    /// The local solve of the current trial: iterations, substeps, residual, past_critical.
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = self.el.report();
        let d = PyDict::new(py);
        d.set_item("iterations", r.iterations)?;
        d.set_item("substeps", r.substeps)?;
        d.set_item("residual", r.residual)?;
        d.set_item("past_critical", r.past_critical)?;
        Ok(d)
    }

    /// A named response of the current trial (the OpenSees names, e.g. `z`, `theta`,
    /// `F_L`, `eps0`, `limitStates`).
    fn response<'py>(
        &mut self,
        py: Python<'py>,
        name: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let r = Response::from_name(name)
            .ok_or_else(|| input_error(py, "response", format!("unknown response `{name}`")))?;
        self.el
            .response(r, &mut self.out)
            .map_err(|e| element_error(py, &e))?;
        Ok(PyArray1::from_slice(py, &self.out))
    }

    /// The committed record (checkpoint; layout `record_names`).
    #[getter]
    fn committed_record<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.el.committed_record())
    }

    /// The trial record.
    #[getter]
    fn trial_record<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.el.trial_record())
    }

    /// Names of the record entries, in order.
    #[getter]
    fn record_names(&self) -> Vec<String> {
        (0..self.el.record_len())
            .filter_map(|i| self.el.record_name(i))
            .collect()
    }

    /// Restarts from a committed record (as `committed_record` wrote it).
    fn restart(&mut self, py: Python<'_>, record: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let s = slice(py, "record", &record)?;
        self.el.restart(s).map_err(|e| element_error(py, &e))
    }
}

impl Element {
    fn report_limits(&self) -> lead_rubber::Limits {
        self.el.report().limits
    }
}

/// Length of the bearing record of `G` for `p` (the springs' memory included).
fn state_len<G: lead_rubber::Geometry>(p: &BearingParams) -> usize {
    <G as lead_rubber::Geometry>::state_len(p)
}

/// Names of the bearing record of `G` for `p`, in order.
fn layout<G: lead_rubber::Geometry>(p: &BearingParams) -> Vec<String> {
    let n = state_len::<G>(p);
    (0..n).map(State::<G>::name).collect()
}

/// Names of the bearing record (kernel layout) of a `dim`-D bearing of `params`.
#[pyfunction]
#[pyo3(signature = (params, dim = 2))]
fn record_names(py: Python<'_>, params: &Params, dim: usize) -> PyResult<Vec<String>> {
    match dim {
        2 => Ok(layout::<Bearing2d>(&params.inner)),
        3 => Ok(layout::<Bearing3d>(&params.inner)),
        _ => Err(input_error(
            py,
            "dim",
            format!("dim = {dim}: must be 2 or 3"),
        )),
    }
}

/// Offset of the record entry `name` (e.g. `z`, `eps_max[3]`) of a `dim`-D bearing.
#[pyfunction]
#[pyo3(signature = (params, name, dim = 2))]
fn record_offset(py: Python<'_>, params: &Params, name: &str, dim: usize) -> PyResult<usize> {
    let p = &params.inner;
    let found = match dim {
        2 => State::<Bearing2d>::index(name).filter(|&i| i < state_len::<Bearing2d>(p)),
        3 => State::<Bearing3d>::index(name).filter(|&i| i < state_len::<Bearing3d>(p)),
        _ => {
            return Err(input_error(
                py,
                "dim",
                format!("dim = {dim}: must be 2 or 3"),
            ));
        }
    };
    found.ok_or_else(|| input_error(py, "name", format!("no record entry `{name}`")))
}

/// The virgin record of a `dim`-D bearing (the kernel's starting state).
#[pyfunction]
#[pyo3(signature = (params, dim = 2))]
fn initial_record<'py>(
    py: Python<'py>,
    params: &Params,
    dim: usize,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let p = &params.inner;
    let rec = match dim {
        2 => lead_rubber::initial_step::<Bearing2d>(p).map(|s| s.state.as_flat().to_vec()),
        3 => lead_rubber::initial_step::<Bearing3d>(p).map(|s| s.state.as_flat().to_vec()),
        _ => {
            return Err(input_error(
                py,
                "dim",
                format!("dim = {dim}: must be 2 or 3"),
            ));
        }
    };
    Ok(PyArray1::from_vec(
        py,
        rec.map_err(|e| step_error(py, &e, None))?,
    ))
}

/// One kernel call of `G`: checks the record's length, solves, returns
/// `(record, force, column-major tangent, iterations, limits)`.
type KernelOut = (Vec<f64>, Vec<f64>, Vec<f64>, u32, lead_rubber::Limits);

fn kernel<G: lead_rubber::Geometry>(
    py: Python<'_>,
    p: &BearingParams,
    record: &[f64],
    input: &G::Input,
    forces: impl Fn(&lead_rubber::Step<G>) -> (Vec<f64>, Vec<f64>),
) -> PyResult<KernelOut> {
    let n = state_len::<G>(p);
    if record.len() != n {
        return Err(input_error(
            py,
            "record",
            format!(
                "record has length {}, this bearing's record has {n}",
                record.len()
            ),
        ));
    }
    let s0 = State::<G>::from_flat(record).map_err(|e| input_error(py, "record", e.to_string()))?;
    let step = py
        .detach(|| lead_rubber::integrate(p, &s0, input, TangentKind::Consistent))
        .map_err(|e| step_error(py, &e, None))?;
    let (f, k) = forces(&step);
    Ok((
        step.state.as_flat().to_vec(),
        f,
        k,
        step.report.iterations,
        step.report.limits,
    ))
}

/// The stateless kernel (`docs/theory.md` §2): solves the trial `input` (`u, w` or
/// `uy, uz, w`) over `dt` seconds from the committed `record`; returns a dict with the
/// trial `record`, `force`, `tangent`, `iterations` and `limit_states`. Nothing is
/// modified.
#[pyfunction]
#[pyo3(signature = (params, record, input, dt = 0.0))]
fn integrate<'py>(
    py: Python<'py>,
    params: &Params,
    record: PyReadonlyArray1<'_, f64>,
    input: PyReadonlyArray1<'_, f64>,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let p = &params.inner;
    let rec = slice(py, "record", &record)?;
    let x = slice(py, "input", &input)?;
    check_finite(py, "dt", &[dt])?;
    let (state, force, k, iterations, limits) = match x.len() {
        2 => kernel::<Bearing2d>(py, p, rec, &Input2d::new(x[0], x[1]).with_dt(dt), |s| {
            let k = s
                .tangent
                .as_ref()
                .map_or(vec![f64::NAN; 4], |t| t.k.as_slice().to_vec());
            (vec![s.forces.shear, s.forces.axial], k)
        })?,
        3 => kernel::<Bearing3d>(
            py,
            p,
            rec,
            &Input3d::new([x[0], x[1]], x[2]).with_dt(dt),
            |s| {
                let k = s
                    .tangent
                    .as_ref()
                    .map_or(vec![f64::NAN; 9], |t| t.k.as_slice().to_vec());
                (
                    vec![s.forces.shear[0], s.forces.shear[1], s.forces.axial],
                    k,
                )
            },
        )?,
        n => {
            return Err(input_error(
                py,
                "input",
                format!("input has length {n}: 2 (u, w) or 3 (uy, uz, w)"),
            ));
        }
    };
    let m = force.len();
    let d = PyDict::new(py);
    d.set_item("record", PyArray1::from_vec(py, state))?;
    d.set_item("force", PyArray1::from_vec(py, force))?;
    d.set_item("tangent", matrix(py, &k, m, m)?)?;
    d.set_item("iterations", iterations)?;
    d.set_item("limit_states", limit_names(limits))?;
    Ok(d)
}

/// The column names of `run`, those of `lrb run` in its order (`docs/outputs.md`).
fn run_columns() -> Vec<&'static str> {
    output::REQUIRED_COLUMNS
        .iter()
        .chain(output::EXTRA_COLUMNS.iter())
        .chain(cli_run::THERMAL_COLUMNS.iter())
        .copied()
        .collect()
}

/// The history of `run` from arrays: equal lengths, finite values, time from 0 and not
/// decreasing (the rules of `lrb run`'s CSV, `docs/outputs.md`).
fn history_of(
    py: Python<'_>,
    u: &[f64],
    axial: &[f64],
    axial_name: &str,
    t: Option<&[f64]>,
) -> PyResult<History> {
    if u.is_empty() {
        return Err(input_error(
            py,
            "u",
            "u is empty: a history needs at least one row".into(),
        ));
    }
    for (name, len) in [
        (axial_name, axial.len()),
        ("t", t.map_or(u.len(), <[f64]>::len)),
    ] {
        if len != u.len() {
            return Err(input_error(
                py,
                name,
                format!("{name} has length {len}, u has length {}", u.len()),
            ));
        }
    }
    let mut rows = Vec::with_capacity(u.len());
    let mut t0 = 0.0;
    for i in 0..u.len() {
        let ti = t.map_or(0.0, |t| t[i]);
        if ti < t0 {
            return Err(input_error(
                py,
                "t",
                format!(
                    "t[{i}] = {ti} is before t[{}] = {t0}; time must start at 0 or later and not decrease",
                    i.saturating_sub(1)
                ),
            ));
        }
        rows.push(HistoryRow {
            line: i + 1,
            u: u[i],
            axial: axial[i],
            dt: ti - t0,
            t: ti,
        });
        t0 = ti;
    }
    let control = if axial_name == "P" {
        AxialControl::Force
    } else {
        AxialControl::Shortening
    };
    Ok(History { control, rows })
}

/// Drives one basic 2-D element through a whole history in Rust, committing after each
/// row, through the loop of `lrb run` (`lrb_cli::history::drive`), with the GIL
/// released. `axial` is `w` (mm) or, with `force_control`, `P` (kN); `t` is the rows'
/// time (s). Returns `(names, columns)`: the columns of `lrb run`, in its order.
#[pyfunction]
#[pyo3(signature = (params, u, axial, force_control, t = None))]
fn run_history<'py>(
    py: Python<'py>,
    params: &Params,
    u: PyReadonlyArray1<'_, f64>,
    axial: PyReadonlyArray1<'_, f64>,
    force_control: bool,
    t: Option<PyReadonlyArray1<'_, f64>>,
) -> PyResult<(Vec<&'static str>, Bound<'py, PyList>)> {
    let axial_name = if force_control { "P" } else { "w" };
    let u = slice(py, "u", &u)?;
    let a = slice(py, axial_name, &axial)?;
    let t = t.as_ref().map(|t| slice(py, "t", t)).transpose()?;
    let hist = history_of(py, u, a, axial_name, t)?;
    let p = params.inner.clone();
    let names = run_columns();
    let n = hist.rows.len();
    let mut el = BasicElement2d::new(p.clone()).map_err(|e| element_error(py, &e))?;
    let mut cols: Vec<Vec<f64>> = (0..names.len()).map(|_| Vec::with_capacity(n)).collect();
    let result = py.detach(|| {
        history::drive(&mut el, &hist, |i, el, local, outer| {
            let step = el.trial();
            let values = output::row_values(step, local, outer);
            let thermal = [hist.rows[i].t, cli_run::lead_temperature(el.params(), step)];
            for (c, v) in cols.iter_mut().zip(values.iter().chain(thermal.iter())) {
                c.push(*v);
            }
            Ok::<(), std::convert::Infallible>(())
        })
    });
    if let Err(history::DriveStop::Step(i, msg)) = result {
        let r = &hist.rows[i];
        return Err(raise::<StepError>(
            py,
            format!(
                "history row {i} (u = {}, {axial_name} = {}): {msg} ({i} rows done)",
                r.u, r.axial
            ),
            &[("recoverable", obj(py, false)), ("row", obj(py, i))],
        ));
    }
    let list = PyList::empty(py);
    for c in cols {
        list.append(PyArray1::from_vec(py, c))?;
    }
    Ok((names, list))
}

/// Compares the consistent tangent with central finite differences at `samples` random
/// states (`lrb check-tangent`, `docs/theory.md`); `spatial` checks the 3-D bearing.
/// Returns a dict: `worst` relative error, `checked`, `skipped_near_kink`, `dropped`.
#[pyfunction]
#[pyo3(signature = (params, samples = 200, seed = 1, spatial = false))]
fn check_tangent<'py>(
    py: Python<'py>,
    params: &Params,
    samples: usize,
    seed: u64,
    spatial: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let p = params.inner.clone();
    let r = py.detach(|| {
        if spatial {
            lead_rubber::tangent_check::check_random_states_3d(&p, samples, seed)
                .map(|r| (r.worst, r.checked, r.skipped_near_kink, r.dropped.total()))
        } else {
            lead_rubber::tangent_check::check_random_states_2d(&p, samples, seed)
                .map(|r| (r.worst, r.checked, r.skipped_near_kink, r.dropped.total()))
        }
    });
    let (worst, checked, skipped, dropped) = r.map_err(|e| element_error(py, &e))?;
    let d = PyDict::new(py);
    d.set_item("worst", worst)?;
    d.set_item("checked", checked)?;
    d.set_item("skipped_near_kink", skipped)?;
    d.set_item("dropped", dropped)?;
    Ok(d)
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_class::<Params>()?;
    m.add_class::<Element>()?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(record_names, m)?)?;
    m.add_function(wrap_pyfunction!(record_offset, m)?)?;
    m.add_function(wrap_pyfunction!(initial_record, m)?)?;
    m.add_function(wrap_pyfunction!(integrate, m)?)?;
    m.add_function(wrap_pyfunction!(run_history, m)?)?;
    m.add_function(wrap_pyfunction!(check_tangent, m)?)?;
    m.add("ParamError", py.get_type::<ParamError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("StepError", py.get_type::<StepError>())?;
    m.add("COLUMNS", run_columns())?;
    Ok(())
}
