//! `softfuse._core`: the extension module behind the Python package `softfuse`.
//!
//! Owns the crossing between Python and softfuse, nothing else: a command's request in
//! and its output out as JSON (`run_command`: softfuse-app's typed requests, each call with
//! its own budget and pool, so a call answers what `softfuse ... --json` prints), the
//! one-line errors as Python exceptions, the GIL released while a command runs and Ctrl-C
//! turned into cancellation, and the two vectorised evaluations (`C(A)` and Eq. 5 over
//! arrays), which call softfuse-design directly. The Python side (`python/softfuse`)
//! builds the requests and the result objects.

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use softfuse_design::calc::{self, Design};
use softfuse_design::report::CriticalConstantReport;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

create_exception!(
    softfuse,
    InputError,
    PyValueError,
    "Bad input: a value, unit, name or combination softfuse refuses (the CLI's exit code 2)."
);
create_exception!(
    softfuse,
    SolverError,
    PyRuntimeError,
    "A computation that failed: a solve that did not converge, a budget exceeded, a design \
     the surrogate cannot evaluate (the CLI's exit code 1)."
);

/// How often a running command lets Python look for a pending Ctrl-C.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs the command `command` of softfuse-app on its request (a JSON object of its
/// inputs) with this call's own budget, and returns its output as JSON.
#[pyfunction]
#[pyo3(signature = (command, request, memory_budget=None, time_budget=None))]
fn run_command(
    py: Python<'_>,
    command: String,
    request: String,
    memory_budget: Option<String>,
    time_budget: Option<String>,
) -> PyResult<String> {
    let budget = softfuse_app::run_budget(memory_budget.as_deref(), time_budget.as_deref())
        .map_err(app_to_py)?;
    let options = softfuse_app::RunOptions { budget, threads: 0 };
    cancellable(py, move |flag| {
        softfuse_app::call::call_json(&command, &request, options, &softfuse_app::Cancel::of(flag))
            .map_err(app_to_py)
    })
}

fn app_to_py(e: softfuse_app::AppError) -> PyErr {
    use softfuse_app::AppError as E;
    match e {
        E::Input(m) => InputError::new_err(m),
        E::Solver(m) => SolverError::new_err(m),
        e @ (E::Output(_) | E::Cancelled) => PyRuntimeError::new_err(e.to_string()),
    }
}

/// Runs `work` on its own thread with the GIL released; every 50 ms this thread takes the
/// GIL back to run Python's signal handlers, and a KeyboardInterrupt (or any exception
/// they raise) sets the cancel flag `work` was given, waits for it to stop at its next
/// progress report and is raised here.
fn cancellable(
    py: Python<'_>,
    work: impl FnOnce(Arc<AtomicBool>) -> PyResult<String> + Send + 'static,
) -> PyResult<String> {
    let cancel = Arc::new(AtomicBool::new(false));
    let (tx, rx) = mpsc::channel();
    let flag = cancel.clone();
    let worker = std::thread::Builder::new()
        .name("softfuse".into())
        .stack_size(16 << 20)
        .spawn(move || {
            let _ = tx.send(work(flag));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start the solver thread: {e}")))?;
    let mut rx = rx;
    loop {
        // The receiver moves into the GIL-free closure and back (it is Send, not Sync).
        let (back, received) = py.detach(move || {
            let r = rx.recv_timeout(SIGNAL_POLL);
            (rx, r)
        });
        rx = back;
        match received {
            Ok(result) => {
                let _ = py.detach(|| worker.join());
                return result;
            }
            Err(RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    let _ = py.detach(|| worker.join());
                    return Err(interrupt);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                let _ = py.detach(|| worker.join());
                return Err(PyRuntimeError::new_err(
                    "internal error: the solver thread ended without an answer",
                ));
            }
        }
    }
}

/// A one-dimensional float64 array's values (any strides).
fn floats(values: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    values.as_array().iter().copied().collect()
}

type Columns<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

/// `C(A, kappa)` with its band over one-dimensional float64 arrays of equal length (no
/// compressibility: incompressible). Returns the arrays of the value, the error and its
/// fit and table parts. The first element the surrogate refuses raises InputError naming
/// its index.
#[pyfunction]
#[pyo3(signature = (aspect, compressibility=None))]
fn critical_constant_many<'py>(
    py: Python<'py>,
    aspect: PyReadonlyArray1<'py, f64>,
    compressibility: Option<PyReadonlyArray1<'py, f64>>,
) -> PyResult<Columns<'py>> {
    let a = floats(&aspect);
    let kappa = compressibility.as_ref().map(floats);
    if kappa.as_ref().is_some_and(|k| k.len() != a.len()) {
        return Err(PyValueError::new_err(
            "aspect and compressibility must have the same length",
        ));
    }
    let s = softfuse_design::surrogate::Surrogates::embedded();
    columns(py, a.len(), |i| {
        let k = kappa.as_ref().map(|k| k[i]);
        let c = calc::critical_constant(a[i], k, s).map_err(|e| e.to_string())?;
        Ok([c.value, c.error, c.fit_error, c.table_error])
    })
}

/// Eq. 5 over arrays of designs (SI, one-dimensional float64 arrays of equal length): the
/// arrays of the cutoff flux `Q_c` (m^3/s), its error, the aspect ratio `A` and
/// `C(A, kappa)`. The slab's bulk response, one for all designs, is given as the CLI takes
/// it (`bulk_modulus="2GPa"` or `poisson="0.4999"`). The first invalid design raises
/// InputError naming its index.
#[pyfunction]
#[pyo3(signature = (radius, depth, gap, modulus, viscosity, bulk_modulus=None, poisson=None))]
#[allow(clippy::too_many_arguments)]
fn cutoff_many<'py>(
    py: Python<'py>,
    radius: PyReadonlyArray1<'py, f64>,
    depth: PyReadonlyArray1<'py, f64>,
    gap: PyReadonlyArray1<'py, f64>,
    modulus: PyReadonlyArray1<'py, f64>,
    viscosity: PyReadonlyArray1<'py, f64>,
    bulk_modulus: Option<&str>,
    poisson: Option<&str>,
) -> PyResult<Columns<'py>> {
    let inputs = [
        floats(&radius),
        floats(&depth),
        floats(&gap),
        floats(&modulus),
        floats(&viscosity),
    ];
    let n = inputs[0].len();
    if inputs.iter().any(|x| x.len() != n) {
        return Err(PyValueError::new_err(
            "radius, depth, gap, modulus and viscosity must have the same length",
        ));
    }
    if bulk_modulus.is_some() && poisson.is_some() {
        return Err(InputError::new_err(
            "the argument '--bulk-modulus <BULK_MODULUS>' cannot be used with '--poisson <POISSON>'",
        ));
    }
    let text = softfuse_design::query::InputText {
        bulk_modulus,
        poisson,
        ..Default::default()
    };
    let (query, errors) = softfuse_design::query::parse_inputs(&text);
    if let Some((_, e)) = errors.into_iter().next() {
        return Err(InputError::new_err(e.to_string()));
    }
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let [radius, depth, gap, modulus, viscosity] = &inputs;
    columns(py, n, |i| {
        let design = Design {
            radius: radius[i],
            depth: depth[i],
            gap: gap[i],
            modulus: modulus[i],
            viscosity: viscosity[i],
            slab: query.slab,
            inlet_offset: query.inlet_offset.unwrap_or(0.0),
        };
        let c = calc::cutoff(&design, s).map_err(|e| e.to_string())?;
        Ok([
            c.critical_flux,
            c.critical_flux_error,
            c.aspect_ratio,
            c.critical_constant.value,
        ])
    })
}

/// Four result columns over `n` elements from `each`, computed with the GIL released, as
/// float64 arrays; the first element that fails raises InputError naming its index.
fn columns<'py>(
    py: Python<'py>,
    n: usize,
    each: impl Fn(usize) -> Result<[f64; 4], String> + Send + Sync,
) -> PyResult<Columns<'py>> {
    let out = py.detach(|| -> Result<[Vec<f64>; 4], (usize, String)> {
        let mut cols: [Vec<f64>; 4] = std::array::from_fn(|_| Vec::with_capacity(n));
        for i in 0..n {
            let row = each(i).map_err(|m| (i, m))?;
            for (col, v) in cols.iter_mut().zip(row) {
                col.push(v);
            }
        }
        Ok(cols)
    });
    let [a, b, c, d] = out.map_err(|(i, m)| InputError::new_err(format!("element {i}: {m}")))?;
    Ok((
        PyArray1::from_vec(py, a),
        PyArray1::from_vec(py, b),
        PyArray1::from_vec(py, c),
        PyArray1::from_vec(py, d),
    ))
}

#[pyfunction]
#[pyo3(signature = (aspect, compressibility=None))]
fn critical_constant_json(aspect: f64, compressibility: Option<f64>) -> PyResult<String> {
    let s = softfuse_design::surrogate::Surrogates::embedded();
    let c = calc::critical_constant(aspect, compressibility, s)
        .map_err(|e| InputError::new_err(e.to_string()))?;
    let mut json = serde_json::to_value(CriticalConstantReport::new(&c, s))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    if let Some(o) = json.as_object_mut() {
        // The CLI's one spelling of the 2D limit (`AspectRatio` serialises it as "inf").
        let a = if aspect == f64::INFINITY {
            serde_json::Value::from("inf")
        } else {
            aspect.into()
        };
        o.insert("aspect_ratio".into(), a);
        o.insert(
            "compressibility".into(),
            compressibility.unwrap_or(0.0).into(),
        );
    }
    Ok(json.to_string())
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_command, m)?)?;
    m.add_function(wrap_pyfunction!(critical_constant_many, m)?)?;
    m.add_function(wrap_pyfunction!(cutoff_many, m)?)?;
    m.add_function(wrap_pyfunction!(critical_constant_json, m)?)?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("SolverError", m.py().get_type::<SolverError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
