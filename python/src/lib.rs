//! The `camforge` Python module (`camforge._camforge`, re-exported by the package's
//! `__init__.py`): a [`Spec`] loaded from a file or a string, with one method per command of
//! the command line, each returning the command's `--json` report as a `dict`.
//!
//! Reports cross to Python as the JSON text the command line prints (`serde_json`, then
//! Python's `json.loads`), so a dict equals `json.loads` of the command's output exactly —
//! the same keys, the same `None` for JSON's `null` and the same floats (shortest round-trip
//! digits both ways). Every run releases the GIL ([`Python::detach`]).
//!
//! Errors: [`SpecError`] (a `ValueError` with `.path`, `.line`, `.column`, `.key`, `.rule`)
//! for a spec that is wrong, `ValueError` for a bad keyword argument, [`InfeasibleError`]
//! when no design meets the limits, `OSError` when a file cannot be read or written, and
//! `RuntimeError` for a failure of camforge itself.

use std::path::{Path, PathBuf};

use capsule::stickslip::{TargetSign, WallModel};
use camforge::error::{BadArgument, Infeasible, NoDesignFound, OutputError};
use camforge::pipeline::{self, ParetoLimit, SimulateOptions, TorqueOptions};
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    camforge,
    SpecError,
    PyValueError,
    "A spec that cannot be read, parsed or validated, or that a command refuses.\n\n\
     Attributes: path (str, the spec's path or the name given to `loads`), line and column \
     (1-based ints, or None when unknown), key (the dotted spec key, or None) and rule (what \
     is wrong, without the location). str() of the error is the command line's message."
);

pyo3::create_exception!(
    camforge,
    InfeasibleError,
    pyo3::exceptions::PyException,
    "No design meets the spec's limits (the command line's exit code 3): raised by \
     `Spec.design` and by `Spec.optimize(emit_spec=...)`; `Spec.optimize()` returns the \
     report with status 'infeasible' instead. The message says why each jump count failed."
);

pyo3::create_exception!(
    camforge,
    NoDesignFoundError,
    pyo3::exceptions::PyException,
    "The optimiser's search found no design that meets the spec's limits, and not every jump \
     count is proven infeasible (the command line's exit code 4): raised where \
     InfeasibleError would be; `Spec.optimize()` returns the report with status \
     'no-design-found' instead. The message names each jump count's nearest miss."
);

/// The range of `samples` and `steps_per_rev`, as the command line takes them.
const MIN_SAMPLES: i64 = 12;
const MAX_SAMPLES: i64 = 1_000_000;

/// The Python error of a pipeline error (see the module's documentation).
fn to_py_err(py: Python<'_>, e: &anyhow::Error) -> PyErr {
    if let Some(se) = e.downcast_ref::<camforge::SpecError>() {
        return spec_error(py, se);
    }
    let message = format!("{e:#}");
    if e.downcast_ref::<BadArgument>().is_some() {
        PyValueError::new_err(message)
    } else if e.downcast_ref::<OutputError>().is_some()
        || e.downcast_ref::<std::io::Error>().is_some()
    {
        PyOSError::new_err(message)
    } else if e.downcast_ref::<Infeasible>().is_some() {
        InfeasibleError::new_err(message)
    } else if e.downcast_ref::<NoDesignFound>().is_some() {
        NoDesignFoundError::new_err(message)
    } else {
        PyRuntimeError::new_err(message)
    }
}

/// A [`SpecError`] with its attributes set from the library's error.
fn spec_error(py: Python<'_>, se: &camforge::SpecError) -> PyErr {
    let err = SpecError::new_err(se.to_string());
    let value = err.value(py);
    let (line, column) = se.at.unzip();
    let set = || -> PyResult<()> {
        value.setattr("path", se.file.display().to_string())?;
        value.setattr("line", line)?;
        value.setattr("column", column)?;
        value.setattr("key", se.key.clone())?;
        value.setattr("rule", se.message.clone())?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The JSON text of a report, as `dict` (through Python's `json.loads`).
fn json_to_py<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// Serialises a report to JSON text (inside the GIL-free part of a call).
fn json_text(report: &impl serde::Serialize) -> anyhow::Result<String> {
    Ok(serde_json::to_string(report)?)
}

/// Runs `f` without the GIL and turns its JSON text into a `dict`, or its error into the
/// Python error.
fn run_json<'py, F>(py: Python<'py>, f: F) -> PyResult<Bound<'py, PyAny>>
where
    F: FnOnce() -> anyhow::Result<String> + Send,
{
    match py.detach(f) {
        Ok(text) => json_to_py(py, &text),
        Err(e) => Err(to_py_err(py, &e)),
    }
}

/// Checks a per-revolution count keyword (`samples`, `steps_per_rev`) as the command line
/// checks its flag.
fn count_arg(name: &str, value: i64) -> PyResult<usize> {
    if (MIN_SAMPLES..=MAX_SAMPLES).contains(&value) {
        Ok(value as usize)
    } else {
        Err(PyValueError::new_err(format!(
            "{name}={value}: must lie in {MIN_SAMPLES}..={MAX_SAMPLES}"
        )))
    }
}

/// `model=`: the command line's `--model` values.
fn wall_model(name: &str) -> PyResult<WallModel> {
    match name {
        "paper" => Ok(WallModel::Paper),
        "kv-coulomb" => Ok(WallModel::KvCoulomb),
        _ => Err(PyValueError::new_err(format!(
            "model='{name}': must be 'paper' or 'kv-coulomb'"
        ))),
    }
}

/// `target_sign=`: the command line's `--target-sign` values.
fn target_sign(name: &str) -> PyResult<TargetSign> {
    match name {
        "slider-velocity" => Ok(TargetSign::SliderVelocity),
        "previous-wall-velocity" => Ok(TargetSign::PreviousWallVelocity),
        "relative-velocity" => Ok(TargetSign::RelativeVelocity),
        _ => Err(PyValueError::new_err(format!(
            "target_sign='{name}': must be 'slider-velocity', 'previous-wall-velocity' or \
             'relative-velocity'"
        ))),
    }
}

/// `limit=` of `pareto`: the command line's `--pareto` values.
fn pareto_limit(name: &str) -> PyResult<ParetoLimit> {
    match name {
        "ripple" => Ok(ParetoLimit::Ripple),
        "torque" => Ok(ParetoLimit::Torque),
        "rocking" => Ok(ParetoLimit::Rocking),
        _ => Err(PyValueError::new_err(format!(
            "limit='{name}': must be 'ripple', 'torque' or 'rocking'"
        ))),
    }
}

/// `rpm=`: checked here, so that the message names the Python argument (the library's names
/// the command line's `--rpm`).
fn rpm_arg(rpm: Option<f64>) -> PyResult<Option<f64>> {
    match rpm {
        Some(r) if !camforge::spec::design::rpm_ok(r) => Err(PyValueError::new_err(format!(
            "rpm={r}: {}",
            camforge::spec::design::RPM_RULE
        ))),
        r => Ok(r),
    }
}

/// A validated camforge spec. Make one with `camforge.load(path)` or
/// `camforge.loads(text)`; each method runs one command of the command line on it.
#[pyclass(frozen, module = "camforge", name = "Spec")]
pub struct Spec {
    spec: camforge::Spec,
}

#[pymethods]
impl Spec {
    /// The path that names the spec in messages (the file, or the name given to `loads`).
    #[getter]
    fn path(&self) -> String {
        self.spec.path.display().to_string()
    }

    /// The spec's TOML text.
    #[getter]
    fn source(&self) -> &str {
        &self.spec.source
    }

    /// The design's name (`name`, else the stem of the path).
    #[getter]
    fn name(&self) -> &str {
        &self.spec.design.name
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let name = self.spec.design.name.as_str().into_pyobject(py)?.repr()?;
        let path = self.path().into_pyobject(py)?.repr()?;
        Ok(format!("<camforge.Spec {name} from {path}>"))
    }

    /// The analysis of the law as given: `camforge analyze --json`.
    fn analyze<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        run_json(py, || json_text(&pipeline::analyze(&self.spec)?))
    }

    /// Forces, separation, motor torque and rocking: `camforge torque --json`.
    ///
    /// rpm: cam speed (None: the spec's `[drive] speed_rpm`); samples: samples per
    /// revolution (12 to 1 000 000); trace: a path to write the trace CSV to (`--trace`).
    #[pyo3(signature = (*, rpm = None, samples = 3600, trace = None))]
    fn torque<'py>(
        &self,
        py: Python<'py>,
        rpm: Option<f64>,
        samples: i64,
        trace: Option<PathBuf>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let options = TorqueOptions {
            rpm: rpm_arg(rpm)?,
            samples: count_arg("samples", samples)?,
        };
        run_json(py, || {
            let report = match &trace {
                Some(path) => {
                    let (report, csv) = pipeline::torque_with_trace(&self.spec, &options)?;
                    camforge::output::write_atomic(path, csv.as_bytes())?;
                    report
                }
                None => pipeline::torque(&self.spec, &options)?,
            };
            json_text(&report)
        })
    }

    /// The viscoelastic stick–slip thrust: `camforge simulate --json`.
    ///
    /// model: 'paper' or 'kv-coulomb'; rpm: cam speed (None: the spec's); steps_per_rev:
    /// time steps per revolution (12 to 1 000 000, sliders × steps at most 4 000 000);
    /// target_sign: 'slider-velocity', 'previous-wall-velocity' or 'relative-velocity';
    /// trace: a path to write the last revolution as CSV to (`--trace`); refine: False runs
    /// Algorithm 1 at exactly steps_per_rev, without the step check and its doubling
    /// (`--no-refine`; with True, steps_per_rev is where the doubling starts).
    #[pyo3(signature = (*, model = "paper", rpm = None, steps_per_rev = 3600,
                        target_sign = "slider-velocity", trace = None, refine = true))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        rpm: Option<f64>,
        steps_per_rev: i64,
        target_sign: &str,
        trace: Option<PathBuf>,
        refine: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let options = SimulateOptions {
            model: wall_model(model)?,
            rpm: rpm_arg(rpm)?,
            steps_per_rev: count_arg("steps_per_rev", steps_per_rev)?,
            target_sign: self::target_sign(target_sign)?,
            refine,
        };
        let sliders = self.spec.design.sliders;
        if let Some(why) = pipeline::simulate::work_excess(sliders, options.steps_per_rev) {
            return Err(PyValueError::new_err(format!(
                "steps_per_rev={}: {why}",
                options.steps_per_rev
            )));
        }
        run_json(py, || {
            let (report, run) = pipeline::simulate_run(&self.spec, &options)?;
            if let Some(path) = &trace {
                let mut sink = camforge::output::Sink::open(Some(path))?;
                pipeline::write_trace(&run, &mut sink)?;
                sink.finish()?;
            }
            json_text(&report)
        })
    }

    /// The best law under the spec's `[limits]`, verified: `camforge optimize --json`.
    ///
    /// An infeasible problem is a report (status 'infeasible'), not an error — unless
    /// emit_spec is given: then the optimum is written there as a complete spec
    /// (`--emit-spec`), and InfeasibleError says why there is none.
    #[pyo3(signature = (*, emit_spec = None))]
    fn optimize<'py>(
        &self,
        py: Python<'py>,
        emit_spec: Option<PathBuf>,
    ) -> PyResult<Bound<'py, PyAny>> {
        run_json(py, || {
            let (report, result) = pipeline::optimize_run(&self.spec)?;
            if let Some(path) = &emit_spec {
                let Some(i) = result.best else {
                    return Err(pipeline::optimize::infeasible(&self.spec, &result));
                };
                let problem = pipeline::optimize::problem(&self.spec)?;
                let rounded = pipeline::optimize::round_design(&problem, &result.per_jumps[i]);
                let text = pipeline::emitted_spec(&self.spec.source, &rounded, "optimize")?;
                camforge::output::write_atomic(path, text.as_bytes())?;
            }
            json_text(&report)
        })
    }

    /// The Pareto front of one limit as CSV text: `camforge optimize --pareto LIMIT`.
    ///
    /// limit: 'ripple' (`max_ripple_cv`), 'torque' (`max_motor_torque_mnm`) or 'rocking'
    /// (`max_rocking_moment_mnm`, exact); points: 2 to 200.
    #[pyo3(signature = (limit, *, points = 8))]
    fn pareto(&self, py: Python<'_>, limit: &str, points: i64) -> PyResult<String> {
        let which = pareto_limit(limit)?;
        if !(2..=200).contains(&points) {
            return Err(PyValueError::new_err(format!(
                "points={points}: must lie in 2..=200"
            )));
        }
        py.detach(|| pipeline::pareto(&self.spec, which, points as usize))
            .map_err(|e| to_py_err(py, &e))
    }

    /// Writes what `camforge design SPEC --out OUT` writes (optimised when the spec has
    /// `[optimize]`) and returns the summary: the command, the directory, the files and
    /// their sizes, the verdict and the caveats. An existing `out` is replaced only with
    /// force=True, and only when camforge wrote it.
    #[pyo3(signature = (out, *, force = false))]
    fn design<'py>(
        &self,
        py: Python<'py>,
        out: PathBuf,
        force: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.write(py, &out, force, true)
    }

    /// Writes what `camforge export SPEC --out OUT` writes (the law as given) and returns
    /// the summary, as `design` does.
    #[pyo3(signature = (out, *, force = false))]
    fn export<'py>(
        &self,
        py: Python<'py>,
        out: PathBuf,
        force: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.write(py, &out, force, false)
    }
}

impl Spec {
    fn write<'py>(
        &self,
        py: Python<'py>,
        out: &Path,
        force: bool,
        optimise: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        run_json(py, || {
            json_text(&pipeline::write_design(
                &self.spec,
                out,
                force,
                optimise,
                &|_| {},
            )?)
        })
    }
}

/// Reads, parses and validates the spec file at `path` (a str or os.PathLike). A file that
/// cannot be read raises OSError; one that is not UTF-8, or a spec that is wrong, SpecError.
#[pyfunction]
fn load(py: Python<'_>, path: PathBuf) -> PyResult<Spec> {
    let bytes = std::fs::read(&path).map_err(|e| read_error(&path, &e))?;
    let Ok(text) = String::from_utf8(bytes) else {
        // not text: the library's own error (it reads the file again), as the command line
        return match py.detach(|| camforge::Spec::load(&path)) {
            Ok(spec) => Ok(Spec { spec }),
            Err(e) => Err(spec_error(py, &e)),
        };
    };
    parse(py, &path, text)
}

/// The OSError of a spec file that cannot be read: `OSError(errno, strerror, filename)`, so
/// Python picks the subclass (`FileNotFoundError`, `PermissionError`, …).
fn read_error(path: &Path, e: &std::io::Error) -> PyErr {
    let file = path.display().to_string();
    match e.raw_os_error() {
        Some(code) => {
            let strerror = std::io::Error::from_raw_os_error(code).to_string();
            // the Rust text ends with " (os error N)"; Python's strerror has no such tail
            let strerror = match strerror.rfind(" (os error") {
                Some(i) => strerror[..i].to_string(),
                None => strerror,
            };
            PyOSError::new_err((code, strerror, file))
        }
        None => PyOSError::new_err(format!("{file}: cannot read the spec: {e}")),
    }
}

/// Parses and validates spec text. `path` names the spec in messages and, when the spec has
/// no `name`, names the design by its stem.
#[pyfunction]
#[pyo3(signature = (text, path = PathBuf::from("<string>")), text_signature = "(text, path='<string>')")]
fn loads(py: Python<'_>, text: String, path: PathBuf) -> PyResult<Spec> {
    parse(py, &path, text)
}

fn parse(py: Python<'_>, path: &Path, text: String) -> PyResult<Spec> {
    match py.detach(|| camforge::Spec::parse(path, text)) {
        Ok(spec) => Ok(Spec { spec }),
        Err(e) => Err(spec_error(py, &e)),
    }
}

/// The compiled part of the `camforge` package.
#[pymodule]
fn _camforge(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<Spec>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(loads, m)?)?;
    m.add("SpecError", py.get_type::<SpecError>())?;
    m.add("InfeasibleError", py.get_type::<InfeasibleError>())?;
    m.add("NoDesignFoundError", py.get_type::<NoDesignFoundError>())?;
    Ok(())
}
