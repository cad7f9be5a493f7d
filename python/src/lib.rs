//! `motorsizer._native`: the Rust side of the Python package `motorsizer`.
//!
//! It is thin on purpose: it validates studies and catalogs with the library's own loaders
//! (so the errors are the command line's), runs a study into a folder with `job::run` (so
//! the files are the command line's, byte for byte) and simulates one design into a folder
//! (the `simulate` subcommand's files). The pure-Python layer (`motorsizer/__init__.py`)
//! turns folders into DataFrames and dicts. Every entry point catches Rust panics and raises
//! them as `motorsizer.InternalError`; nothing prints.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use motorsizer::catalog::{Catalog, CatalogError};
use motorsizer::job::simulate::{ArgStyle, SimulateRequest};
use motorsizer::job::{self, JobError, Mode};
use motorsizer::study::{Study, StudyError};
use pyo3::exceptions::{PyException, PyKeyboardInterrupt};
use pyo3::prelude::*;

mod simulate;

pyo3::create_exception!(
    motorsizer,
    MotorsizerError,
    PyException,
    "Base class of the errors of motorsizer."
);
pyo3::create_exception!(
    motorsizer,
    InputError,
    MotorsizerError,
    "Bad input (study, catalog, arguments): `errors` lists every problem, each naming the \
     file or key, the line, the value and what is accepted, as the command line prints them."
);
pyo3::create_exception!(
    motorsizer,
    InternalError,
    MotorsizerError,
    "A bug in motorsizer (a Rust panic caught at the boundary); please report it."
);

/// An [`InputError`] with `message` as its text and `errors` as its list.
pub(crate) fn input_error(py: Python<'_>, message: String, errors: Vec<String>) -> PyErr {
    let err = InputError::new_err(message);
    let _ = err.value(py).setattr("errors", errors);
    err
}

/// An [`InputError`] of one problem.
pub(crate) fn input_error1(py: Python<'_>, message: impl std::fmt::Display) -> PyErr {
    let m = message.to_string();
    input_error(py, m.clone(), vec![m])
}

/// A run-time failure that is not the input's.
pub(crate) fn other_error(message: impl std::fmt::Display) -> PyErr {
    MotorsizerError::new_err(message.to_string())
}

/// The text of a panic's payload.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// Runs `f`, turning a Rust panic into an [`InternalError`].
fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| {
        Err(InternalError::new_err(format!(
            "motorsizer panicked (a bug; please report it): {}",
            panic_text(p.as_ref())
        )))
    })
}

/// Every problem of a study error, one per item, as the command line prints them.
fn study_problems(e: &StudyError) -> Vec<String> {
    match e {
        StudyError::Structure { path, problems } => {
            problems.iter().map(|p| format!("{path}:{p}")).collect()
        }
        StudyError::Invalid { path, problems } => {
            problems.iter().map(|p| format!("{path}:{p}")).collect()
        }
        _ => vec![e.to_string()],
    }
}

fn study_error(py: Python<'_>, e: StudyError) -> PyErr {
    input_error(py, e.to_string(), study_problems(&e))
}

/// Every problem of a catalog error, one per item.
fn catalog_error(py: Python<'_>, e: CatalogError) -> PyErr {
    let message = e.to_string();
    let errors = match &e {
        CatalogError::Rows { path, problems } => problems
            .iter()
            .map(|p| format!("{path}:{}: {}", p.line, p.kind))
            .collect(),
        CatalogError::Columns { .. } => message.lines().skip(1).map(String::from).collect(),
        _ => vec![message.clone()],
    };
    input_error(py, message, errors)
}

/// A validated study with the TOML text it was validated from.
#[pyclass(name = "_Study", module = "motorsizer._native", frozen)]
struct PyStudy {
    study: Study,
    /// The TOML text.
    text: String,
    /// What messages call it: the file's path, or `<dict>`.
    origin: String,
    /// The folder relative paths of the study resolve against.
    base_dir: PathBuf,
    /// The file it was read from, if any.
    path: Option<PathBuf>,
}

#[pymethods]
impl PyStudy {
    /// Reads and validates the study file at `path` (relative paths inside it resolve against
    /// its folder).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyStudy> {
        guard(|| {
            let study = Study::load(&path).map_err(|e| study_error(py, e))?;
            let text = std::fs::read_to_string(&path)
                .map_err(|e| input_error1(py, format!("{}: cannot read: {e}", path.display())))?;
            Ok(PyStudy {
                study,
                text,
                origin: path.display().to_string(),
                base_dir: path.parent().unwrap_or(Path::new("")).to_path_buf(),
                path: Some(path),
            })
        })
    }

    /// Validates study TOML `text`; `origin` names it in messages, `base_dir` resolves its
    /// relative paths.
    #[staticmethod]
    fn from_toml(
        py: Python<'_>,
        text: String,
        origin: String,
        base_dir: PathBuf,
    ) -> PyResult<Self> {
        guard(|| {
            let study =
                Study::from_toml(&origin, &text, &base_dir).map_err(|e| study_error(py, e))?;
            Ok(PyStudy {
                study,
                text,
                origin,
                base_dir,
                path: None,
            })
        })
    }

    /// The TOML text of a study given as JSON (a dict's `json.dumps`): tables, arrays,
    /// strings, booleans, integers and floats.
    #[staticmethod]
    fn toml_of_json(py: Python<'_>, json: &str) -> PyResult<String> {
        guard(|| {
            let table: toml::Table = serde_json::from_str(json).map_err(|e| {
                input_error1(
                    py,
                    format!("<dict>: not a study table (tables, arrays, strings, numbers, booleans): {e}"),
                )
            })?;
            toml::to_string(&table)
                .map_err(|e| input_error1(py, format!("<dict>: cannot be written as TOML: {e}")))
        })
    }

    /// The TOML text the study was validated from.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// What messages call the study.
    #[getter]
    fn origin(&self) -> &str {
        &self.origin
    }

    /// The folder relative paths resolve against.
    #[getter]
    fn base_dir(&self) -> PathBuf {
        self.base_dir.clone()
    }

    /// The file the study was read from, if any.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }

    /// The study's name.
    #[getter]
    fn name(&self) -> &str {
        &self.study.name
    }

    /// The catalog path, resolved against `base_dir`.
    #[getter]
    fn catalog_path(&self) -> PathBuf {
        self.study.catalog_path.clone()
    }

    /// The drives as `(name, kind)`, in design order.
    #[getter]
    fn drives(&self) -> Vec<(String, String)> {
        (self.study.drives.iter())
            .map(|d| (d.name.clone(), d.kind().as_str().to_string()))
            .collect()
    }

    /// The study's warnings (valid, but worth a look).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.study.warnings()
    }

    /// The number of designs of the study with `catalog` (its own catalog by default).
    #[pyo3(signature = (catalog=None))]
    fn design_count(&self, py: Python<'_>, catalog: Option<&PyCatalog>) -> PyResult<usize> {
        guard(|| {
            let (study, catalog) = study_with(py, self, catalog)?;
            motorsizer::sweep::DesignSpace::new(&study, &catalog)
                .map(|s| s.len())
                .map_err(|e| input_error1(py, format!("{}: {e}", self.origin)))
        })
    }
}

/// A validated motor catalog with the CSV bytes it was validated from.
#[pyclass(name = "_Catalog", module = "motorsizer._native", frozen)]
struct PyCatalog {
    catalog: Catalog,
    bytes: Vec<u8>,
}

#[pymethods]
impl PyCatalog {
    /// Reads and validates the catalog file at `path`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyCatalog> {
        guard(|| {
            let catalog = Catalog::load(&path).map_err(|e| catalog_error(py, e))?;
            let bytes = std::fs::read(&path)
                .map_err(|e| input_error1(py, format!("{}: cannot read: {e}", path.display())))?;
            Ok(PyCatalog { catalog, bytes })
        })
    }

    /// Validates catalog CSV `text`; `name` names it in messages (and its folder holds the
    /// efficiency-map files the rows name).
    #[staticmethod]
    fn from_csv(py: Python<'_>, text: String, name: String) -> PyResult<PyCatalog> {
        guard(|| {
            let bytes = text.into_bytes();
            let catalog = Catalog::from_bytes(&name, &bytes).map_err(|e| catalog_error(py, e))?;
            Ok(PyCatalog { catalog, bytes })
        })
    }

    /// The CSV text.
    #[getter]
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.bytes).into_owned()
    }

    /// The path (or name) messages give.
    #[getter]
    fn name(&self) -> &str {
        self.catalog.name()
    }

    /// The motor ids, in file order.
    #[getter]
    fn ids(&self) -> Vec<String> {
        self.catalog.motors().iter().map(|m| m.id.clone()).collect()
    }

    /// The loader's warnings (suspicious but valid rows).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.catalog
            .warnings()
            .iter()
            .map(|w| w.to_string())
            .collect()
    }

    fn __len__(&self) -> usize {
        self.catalog.motors().len()
    }
}

/// The study to run with its catalog: `catalog`, or the study's own (loaded); a given
/// catalog replaces the study's `catalog` path (so `summary.json` names it).
fn study_with(
    py: Python<'_>,
    s: &PyStudy,
    catalog: Option<&PyCatalog>,
) -> PyResult<(Study, Catalog)> {
    let mut study = s.study.clone();
    let catalog = match catalog {
        Some(c) => {
            study.catalog_path = PathBuf::from(c.catalog.name());
            c.catalog.clone()
        }
        None => Catalog::load(&study.catalog_path).map_err(|e| catalog_error(py, e))?,
    };
    Ok((study, catalog))
}

/// The most worker threads `jobs` accepts (as `--jobs`).
const MAX_JOBS: usize = 1024;

fn pool(py: Python<'_>, jobs: Option<usize>) -> PyResult<rayon::ThreadPool> {
    match jobs {
        Some(0) => Err(input_error1(py, "jobs=0: expected at least 1 thread")),
        Some(n) if n > MAX_JOBS => Err(input_error1(
            py,
            format!("jobs={n}: expected at most {MAX_JOBS} threads"),
        )),
        _ => rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.unwrap_or(0))
            .build()
            .map_err(other_error),
    }
}

/// Runs `work` on its own thread with the GIL released, polling every 50 ms for Ctrl-C
/// (`check_signals`) and calling `progress(done, total)` with the GIL held. On a signal (or a
/// failing callback) it sets `cancel`, waits for `work` to stop and returns that error.
pub(crate) fn run_detached<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    counters: &(AtomicUsize, AtomicUsize),
    cancel: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let mut stop: Option<PyErr> = None;
    let outcome = std::thread::scope(|scope| {
        let handle = scope.spawn(move || catch_unwind(AssertUnwindSafe(work)));
        let mut last = (usize::MAX, usize::MAX);
        loop {
            let finished = handle.is_finished();
            if !finished {
                py.detach(|| std::thread::sleep(Duration::from_millis(50)));
            }
            if stop.is_none()
                && let Err(e) = py.check_signals()
            {
                cancel.store(true, Ordering::Relaxed);
                stop = Some(e);
            }
            if let (Some(cb), None) = (progress, &stop) {
                let now = (
                    counters.0.load(Ordering::Relaxed),
                    counters.1.load(Ordering::Relaxed),
                );
                if now != last {
                    last = now;
                    if let Err(e) = cb.call1(now) {
                        cancel.store(true, Ordering::Relaxed);
                        stop = Some(e);
                    }
                }
            }
            if finished {
                break;
            }
        }
        py.detach(|| handle.join())
    });
    if let Some(e) = stop {
        return Err(e);
    }
    match outcome {
        Ok(Ok(t)) => Ok(t),
        Ok(Err(p)) | Err(p) => Err(InternalError::new_err(format!(
            "motorsizer panicked (a bug; please report it): {}",
            panic_text(p.as_ref())
        ))),
    }
}

/// Runs `study` into the empty folder `dir` as `motorsizer run STUDY --out DIR` does (every
/// result file, the figures, the report, the run marker, the file list and `timing.json`),
/// on a pool of `jobs` threads (default: all cores) with the GIL released. Ctrl-C stops the
/// sweep after its current block and raises KeyboardInterrupt. Returns the number of
/// designs.
#[pyfunction]
#[pyo3(signature = (study, dir, catalog=None, jobs=None, progress=None))]
fn run_into(
    py: Python<'_>,
    study: &PyStudy,
    dir: PathBuf,
    catalog: Option<&PyCatalog>,
    jobs: Option<usize>,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<usize> {
    guard(|| {
        let pool = pool(py, jobs)?;
        let (s, catalog) = study_with(py, study, catalog)?;
        let study_path = study
            .path
            .clone()
            .unwrap_or_else(|| PathBuf::from(&study.origin));
        let counters = (AtomicUsize::new(0), AtomicUsize::new(0));
        let cancel = AtomicBool::new(false);
        let started = Instant::now();
        let result = run_detached(py, progress.as_ref(), &counters, &cancel, || {
            pool.install(|| {
                job::run_cancellable(
                    &s,
                    &catalog,
                    &study_path,
                    &dir,
                    Mode::Fresh,
                    &|p| {
                        counters.0.store(p.done, Ordering::Relaxed);
                        counters.1.store(p.total, Ordering::Relaxed);
                    },
                    &cancel,
                )
            })
        })?;
        let (_, f) = match result {
            Ok(r) => r,
            Err(JobError::Cancelled) => {
                return Err(PyKeyboardInterrupt::new_err("the run was cancelled"));
            }
            Err(e) if e.is_bad_input() => {
                return Err(input_error1(py, format!("{}: {e}", study_path.display())));
            }
            Err(e) => return Err(other_error(e)),
        };
        let wall_s = started.elapsed().as_secs_f64();
        let timing = job::Timing::new(&f, wall_s, pool.current_num_threads());
        timing.write(&dir).map_err(other_error)?;
        Ok(f.result.designs)
    })
}

/// Simulates one design of one drive into the folder `dir` as `motorsizer simulate` does
/// (`trace.csv`, `summary.json`, and the figures of a traction or fan drive under `plots/`).
#[pyfunction]
#[pyo3(signature = (study, dir, drive, catalog=None, motor=None, ratio=None, speed_rpm=None, seed=None, step_s=None, cycle=None))]
#[allow(clippy::too_many_arguments)]
fn simulate_into(
    py: Python<'_>,
    study: &PyStudy,
    dir: PathBuf,
    drive: String,
    catalog: Option<&PyCatalog>,
    motor: Option<String>,
    ratio: Option<f64>,
    speed_rpm: Option<f64>,
    seed: Option<u64>,
    step_s: Option<f64>,
    cycle: Option<PathBuf>,
) -> PyResult<()> {
    guard(|| {
        let (s, catalog) = study_with(py, study, catalog)?;
        // Messages spell the arguments as this function's keywords.
        let req = SimulateRequest {
            drive,
            motor,
            ratio,
            speed_rpm,
            seed,
            cycle,
            step_s,
            study_origin: study.origin.clone(),
            style: ArgStyle::Keywords,
        };
        py.detach(|| motorsizer::job::simulate::run(&s, &catalog, &req, &dir).map(|_| ()))
            .map_err(|e| simulate::py_err(py, e))
    })
}

/// A deliberate panic, for the test that panics become exceptions.
#[pyfunction]
fn _panic_for_test() -> PyResult<()> {
    guard(|| panic!("a test panic"))
}

/// The Rust side of the Python package `motorsizer`.
#[pymodule]
mod _native {
    #[pymodule_export]
    use super::{
        _panic_for_test, InputError, InternalError, MotorsizerError, PyCatalog, PyStudy, run_into,
        simulate_into,
    };

    #[pymodule_init]
    fn init(m: &pyo3::Bound<'_, pyo3::types::PyModule>) -> pyo3::PyResult<()> {
        use pyo3::types::PyModuleMethods;
        m.add("__version__", env!("CARGO_PKG_VERSION"))?;
        m.add("MAX_JOBS", super::MAX_JOBS)?;
        Ok(())
    }
}
