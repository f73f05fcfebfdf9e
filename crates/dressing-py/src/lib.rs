//! `dressing._dressing`: the compiled core of the Python package `dressing`.
//!
//! Every function takes the text of a problem (TOML, as read by `dressing::problem`) and
//! plain options, releases the GIL while the library computes, and returns dictionaries of
//! NumPy arrays and Python values; the Python layer (`python/dressing/__init__.py`) wraps them
//! in classes. Mistakes in the input raise `InputError` (a `ValueError`) with the library's
//! message, naming the field; failures of a computation raise `DressingError`.

use dressing::simulate::{Origin, SimulateError};
use dressing::RunSettings;
use dressing::spectral::bands::{BandOptions, BandStructure};
use dressing::spectral::points::PointOptions;
use dressing::spectral::spectrum::{Route, SpectrumError, SpectrumOptions};
use dressing::{Problem, System};
use num_complex::Complex64;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

pyo3::create_exception!(
    _dressing,
    InputError,
    PyValueError,
    "A mistake in the input: a problem, a field or an option that cannot be used."
);
pyo3::create_exception!(
    _dressing,
    DressingError,
    PyRuntimeError,
    "A computation that could not be carried out (the message says why)."
);

fn input_error(msg: impl std::fmt::Display) -> PyErr {
    InputError::new_err(msg.to_string())
}

fn compute_error(msg: impl std::fmt::Display) -> PyErr {
    DressingError::new_err(msg.to_string())
}

fn problem(text: &str) -> PyResult<Problem> {
    dressing::problem::from_toml(text).map_err(input_error)
}

/// `(kind, dim, title)` of a problem: checks it.
#[pyfunction]
fn describe(text: &str) -> PyResult<(String, usize, Option<String>)> {
    let p = problem(text)?;
    let kind = match &p.system {
        System::Potential(s) => s.description.clone(),
        s => s.kind().to_string(),
    };
    Ok((kind, p.system.dim(), p.title.clone()))
}

fn complex_matrix<'py>(
    py: Python<'py>,
    rows: &[Vec<Complex64>],
) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
    PyArray2::from_vec2(py, rows).map_err(compute_error)
}

/// Integrate a problem: options as in the command line's `simulate`.
#[pyfunction]
#[pyo3(signature = (text, x_start=None, x_end=None, method=None, rtol=None, atol=None, step=None, dx=None, past_poles=None, max_steps=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    text: &str,
    x_start: Option<f64>,
    x_end: Option<f64>,
    method: Option<String>,
    rtol: Option<f64>,
    atol: Option<f64>,
    step: Option<f64>,
    dx: Option<f64>,
    past_poles: Option<bool>,
    max_steps: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = problem(text)?;
    let opts = RunSettings {
        x_start,
        x_end,
        method,
        rtol,
        atol,
        step,
        output_step: dx,
        past_poles,
        max_steps,
    };
    let run = py
        .detach(|| dressing::simulate::simulate(&p, &opts))
        .map_err(|e| match &e {
            SimulateError::Setting { name, origin, .. } => input_error(match origin {
                Origin::Options => {
                    format!("{}: {e}", if *name == "output_step" { "dx" } else { name })
                }
                Origin::Problem => format!("field `integrate.{name}`: {e}"),
            }),
            SimulateError::System { field, .. } => input_error(format!("field `{field}`: {e}")),
            SimulateError::NotASystem => input_error(e),
            _ => compute_error(e),
        })?;
    let t = &run.trajectory;
    let d = PyDict::new(py);
    d.set_item("x", PyArray1::from_slice(py, &t.xs))?;
    let k = t.coordinate_names.len();
    let states = if t.states.is_empty() {
        PyArray2::<f64>::zeros(py, [0, k], false)
    } else {
        PyArray2::from_vec2(py, &t.states).map_err(compute_error)?
    };
    d.set_item("states", states)?;
    d.set_item("coordinate_names", t.coordinate_names.clone())?;
    let names: Vec<String> = t.initial.iter().map(|i| i.name.clone()).collect();
    let inv = PyDict::new(py);
    for (j, name) in names.iter().enumerate() {
        let col: Vec<Complex64> = t.invariants.iter().map(|row| row[j]).collect();
        if run.complex {
            inv.set_item(name, PyArray1::from_vec(py, col))?;
        } else {
            let re: Vec<f64> = col.iter().map(|z| z.re).collect();
            inv.set_item(name, PyArray1::from_vec(py, re))?;
        }
    }
    d.set_item("invariants", inv)?;
    d.set_item("max_drift", PyArray1::from_slice(py, &t.max_drift_each))?;
    d.set_item(
        "max_drift_vs_terms",
        PyArray1::from_slice(py, &t.max_drift_vs_terms_each),
    )?;
    d.set_item("max_rel_drift", t.max_rel_drift())?;
    d.set_item("complex", run.complex)?;
    d.set_item("system", run.system)?;
    d.set_item("dimension", run.dim)?;
    d.set_item("method", run.method_name())?;
    d.set_item("x_reached", t.x_reached)?;
    d.set_item("steps", t.stats.steps)?;
    d.set_item("stop", run.stop_message())?;
    let poles = PyList::empty(py);
    if let Some(c) = &run.continuation {
        for pl in &c.poles {
            poles.append((pl.pole, pl.order))?;
        }
    }
    d.set_item("poles", poles)?;
    Ok(d)
}

fn spectrum_error(e: SpectrumError) -> PyErr {
    match e {
        SpectrumError::Nothing
        | SpectrumError::PeriodicChain
        | SpectrumError::NeedsTop
        | SpectrumError::QuasiPeriodic(_)
        | SpectrumError::NotPeriodic => input_error(e),
        SpectrumError::Bands(ref b)
            if matches!(
                b,
                dressing::spectral::bands::BandError::Window(..)
                    | dressing::spectral::bands::BandError::WindowTooNarrow(..)
                    | dressing::spectral::bands::BandError::NotSelfAdjoint
                    | dressing::spectral::bands::BandError::Period(_)
            ) =>
        {
            input_error(e)
        }
        SpectrumError::Points(dressing::spectral::floquet::FloquetError::Period(_)) => {
            input_error(e)
        }
        e => compute_error(e),
    }
}

fn route(method: Option<&str>) -> PyResult<Option<Route>> {
    match method.map(|m| m.to_ascii_lowercase()) {
        None => Ok(None),
        Some(m) if m == "floquet" => Ok(Some(Route::Floquet)),
        Some(m) if m == "algebraic" => Ok(Some(Route::Algebraic)),
        Some(m) => Err(input_error(format!(
            "method: unknown method \"{m}\"; the methods are floquet and algebraic"
        ))),
    }
}

fn band_dict<'py>(py: Python<'py>, bs: &BandStructure, d: &Bound<'py, PyDict>) -> PyResult<()> {
    let bands = PyList::empty(py);
    for b in &bs.bands {
        bands.append((b.lo, b.hi, b.multiplicity))?;
    }
    d.set_item("bands", bands)?;
    let edges = PyList::empty(py);
    for e in &bs.edges {
        edges.append((e.lambda, e.kind.name(), e.mult_below, e.mult_above, e.error))?;
    }
    d.set_item("edges", edges)?;
    let gaps = PyList::empty(py);
    for g in &bs.closed_gaps {
        gaps.append((g.lambda, g.kind.name(), g.multiplicity, g.width))?;
    }
    d.set_item("closed_gaps", gaps)?;
    d.set_item("resolution", bs.resolution)?;
    d.set_item("resolution_relative", bs.resolution_relative)?;
    d.set_item("resolution_floor", bs.resolution_floor)?;
    if let Some(c) = &bs.certificate {
        let cd = PyDict::new(py);
        cd.set_item("structure", format!("{:?}", c.structure).to_lowercase())?;
        cd.set_item("hill_modes", c.hill_modes)?;
        cd.set_item("hill_size", c.hill_size)?;
        cd.set_item("hill_local_basis", c.hill_local)?;
        cd.set_item("eigenvalue_error", c.eigenvalue_error)?;
        cd.set_item("theta_evaluations", c.theta_evaluations)?;
        cd.set_item("extrema", c.extrema)?;
        cd.set_item("crossings", c.crossings)?;
        let unc = PyList::empty(py);
        for u in &c.uncertain {
            unc.append((u.band, u.theta, u.lambda))?;
        }
        cd.set_item("uncertain", unc)?;
        cd.set_item("monodromy_confirmed", c.monodromy_confirmed)?;
        cd.set_item("monodromy_skipped", c.monodromy_skipped)?;
        d.set_item("certificate", cd)?;
    }
    Ok(())
}

/// The band structure on [lo, hi] (route and check as in the command line).
#[pyfunction]
#[pyo3(signature = (text, lo, hi, method=None, check=false))]
fn spectrum<'py>(
    py: Python<'py>,
    text: &str,
    lo: f64,
    hi: f64,
    method: Option<&str>,
    check: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let p = problem(text)?;
    let opts = SpectrumOptions {
        route: route(method)?,
        check,
        bands: BandOptions::default(),
        points: PointOptions::default(),
    };
    let rep = py
        .detach(|| dressing::spectral::spectrum::spectrum(&p.system, Some((lo, hi)), None, &opts))
        .map_err(spectrum_error)?;
    let d = PyDict::new(py);
    d.set_item("route", format!("{:?}", rep.route).to_lowercase())?;
    d.set_item("potential", rep.potential.clone())?;
    d.set_item("period", rep.period)?;
    if let Some(bs) = &rep.bands {
        band_dict(py, bs, &d)?;
    } else if let Some(alg) = &rep.algebraic {
        let bands = PyList::empty(py);
        for b in &alg.bands {
            bands.append((b.lo, b.hi, b.multiplicity))?;
        }
        d.set_item("bands", bands)?;
        let edges = PyList::empty(py);
        for e in &alg.edges {
            let kind = match e.kind {
                dressing::spectral::algebraic::CriticalKind::EigenvalueOfP => "eigenvalue of P",
                _ => "collision",
            };
            edges.append((e.lambda, kind, e.mult_below, e.mult_above, f64::NAN))?;
        }
        d.set_item("edges", edges)?;
        d.set_item("closed_gaps", PyList::empty(py))?;
    }
    if let Some(c) = &rep.check {
        d.set_item("max_edge_difference", c.max_edge_difference)?;
    }
    Ok(d)
}

/// Floquet data at the points `lambdas`.
#[pyfunction]
#[pyo3(signature = (text, lambdas, method=None))]
fn spectrum_at<'py>(
    py: Python<'py>,
    text: &str,
    lambdas: Vec<f64>,
    method: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = problem(text)?;
    let opts = SpectrumOptions {
        route: route(method)?,
        ..SpectrumOptions::default()
    };
    let rep = py
        .detach(|| dressing::spectral::spectrum::spectrum(&p.system, None, Some(&lambdas), &opts))
        .map_err(spectrum_error)?;
    let d = PyDict::new(py);
    d.set_item("lambdas", PyArray1::from_slice(py, &lambdas))?;
    if let Some(pr) = &rep.points {
        let m: Vec<i64> = pr.points.iter().map(|q| q.multiplicity() as i64).collect();
        d.set_item("multiplicity", PyArray1::from_vec(py, m))?;
        let taus: Vec<Vec<Complex64>> = pr.points.iter().map(|q| q.multipliers.clone()).collect();
        d.set_item("multipliers", complex_matrix(py, &taus)?)?;
        let edge: Vec<bool> = pr.points.iter().map(|q| q.at_edge_within_error()).collect();
        d.set_item("at_edge_within_error", PyArray1::from_vec(py, edge))?;
        let err: Vec<f64> = pr.points.iter().map(|q| q.error).collect();
        d.set_item("error_estimate", PyArray1::from_vec(py, err))?;
        d.set_item("certified", pr.self_adjoint)?;
    } else if let Some(alg) = &rep.algebraic {
        let m: Vec<i64> = alg.points.iter().map(|q| q.1 as i64).collect();
        d.set_item("multiplicity", PyArray1::from_vec(py, m))?;
        d.set_item("multipliers", py.None())?;
        d.set_item("certified", true)?;
    }
    d.set_item("route", format!("{:?}", rep.route).to_lowercase())?;
    Ok(d)
}

/// The lowest `count` discrete levels of a confining potential.
#[pyfunction]
fn eigen<'py>(py: Python<'py>, text: &str, count: usize) -> PyResult<Bound<'py, PyDict>> {
    let p = problem(text)?;
    let System::Potential(spec) = &p.system else {
        return Err(input_error(
            "eigen computes discrete levels of a confining [potential]; this problem has none",
        ));
    };
    if count == 0 {
        return Err(input_error("count: must be at least 1"));
    }
    let (levels, method) = py
        .detach(|| dressing::spectral::discrete::levels(spec, count))
        .map_err(compute_error)?;
    let d = PyDict::new(py);
    d.set_item(
        "lambdas",
        PyArray1::from_vec(py, levels.iter().map(|l| l.lambda).collect()),
    )?;
    d.set_item(
        "multiplicity",
        PyArray1::from_vec(py, levels.iter().map(|l| l.multiplicity as i64).collect()),
    )?;
    d.set_item(
        "errors",
        PyArray1::from_vec(py, levels.iter().map(|l| l.error).collect()),
    )?;
    d.set_item("method", method)?;
    Ok(d)
}

/// The paper's claims, recomputed: a list of dictionaries.
#[pyfunction]
fn claims<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
    let cs = py.detach(dressing::paper::claims).map_err(compute_error)?;
    let out = PyList::empty(py);
    let value = |v: &dressing::paper::ClaimValue| -> PyResult<Py<PyAny>> {
        Ok(match v {
            dressing::paper::ClaimValue::Number(x) => x.into_pyobject(py)?.into_any().unbind(),
            dressing::paper::ClaimValue::List(l) => PyArray1::from_slice(py, l).into_any().unbind(),
        })
    };
    for c in &cs {
        let d = PyDict::new(py);
        d.set_item("id", c.id)?;
        d.set_item("section", c.section)?;
        d.set_item("equation", c.label)?;
        d.set_item("statement", &c.statement)?;
        d.set_item("expected", value(&c.expected)?)?;
        d.set_item("computed", value(&c.computed)?)?;
        d.set_item("error", c.error)?;
        d.set_item("tolerance", c.tolerance)?;
        d.set_item("pass", c.pass())?;
        out.append(d)?;
    }
    Ok(out)
}

/// The compiled core of `dressing`.
#[pymodule]
fn _dressing(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("DressingError", m.py().get_type::<DressingError>())?;
    m.add_function(wrap_pyfunction!(describe, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum_at, m)?)?;
    m.add_function(wrap_pyfunction!(eigen, m)?)?;
    m.add_function(wrap_pyfunction!(claims, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
