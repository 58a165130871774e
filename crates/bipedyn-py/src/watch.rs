//! Long calls that stay responsive: the computation runs on a worker thread with the GIL released while the
//! calling thread wakes every [`TICK`] to advance a tqdm bar and to check for signals
//! (`Python::check_signals`, which only the main thread can do).
//!
//! On Ctrl-C (or an exception raised by the bar's `update`, which is where a pending `KeyboardInterrupt`
//! usually surfaces) the flag behind the computation's [`Interrupt`] is raised: every integrator step checks
//! it (`bipedyn_sim::ode::OdeOptions::interrupt`), so the worker returns within one step and the caller
//! re-raises the Python exception — not the `Interrupted` error, and not after the work is done.
//!
//! The flag is one `static` for the main thread: only the main thread receives signals, and it runs one call
//! at a time. Calls from other threads get [`Interrupt::never`] (Python could not interrupt them either).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

use bipedyn_sim::interrupt::Interrupt;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyDict;

use crate::errors::{internal_error, make, obj, Kind};

/// How often the calling thread wakes up (the Ctrl-C latency is at most this plus one integrator step).
pub const TICK: Duration = Duration::from_millis(20);

static MAIN_FLAG: AtomicBool = AtomicBool::new(false);

/// Whether the current thread is Python's main thread.
fn is_main_thread(py: Python<'_>) -> PyResult<bool> {
    static MAIN_IDENT: PyOnceLock<u64> = PyOnceLock::new();
    let threading = py.import("threading")?;
    let main = *MAIN_IDENT.get_or_try_init(py, || {
        threading
            .call_method0("main_thread")?
            .getattr("ident")?
            .extract::<u64>()
    })?;
    let me: u64 = threading.call_method0("get_ident")?.extract()?;
    Ok(me == main)
}

/// What a watched computation gets: the interrupt to put into its options, and a counter of work done for
/// the progress bar.
pub struct Watch<'a> {
    /// Raised on Ctrl-C.
    pub interrupt: Interrupt,
    /// Units of work done (the bar shows it).
    pub done: &'a AtomicUsize,
}

/// A tqdm bar with `total` units (tqdm imported now; without it, `bipedyn.MissingDependency` naming the
/// `plot` extra).
fn tqdm_bar<'py>(py: Python<'py>, total: usize, desc: &str) -> PyResult<Bound<'py, PyAny>> {
    let tqdm = match py.import("tqdm") {
        Ok(m) => m.getattr("tqdm")?,
        Err(e) if e.is_instance_of::<pyo3::exceptions::PyImportError>(py) => {
            let err = make(
                py,
                Kind::MissingDependency,
                "tqdm is not installed: pip install 'bipedyn[plot]'",
                &[
                    ("name", obj(py, "tqdm")),
                    ("package", obj(py, "tqdm")),
                    ("extra", obj(py, "plot")),
                ],
            );
            err.set_cause(py, Some(e));
            return Err(err);
        }
        Err(e) => return Err(e),
    };
    let kw = PyDict::new(py);
    kw.set_item("total", total)?;
    kw.set_item("desc", desc)?;
    tqdm.call((), Some(&kw))
}

/// Whether this is Python's main thread, and the interrupt the work is to watch: the main thread's flag,
/// lowered (only the main thread receives signals; elsewhere the work is never interrupted).
fn fresh_interrupt(py: Python<'_>) -> PyResult<(bool, Interrupt)> {
    let main = is_main_thread(py)?;
    if main {
        MAIN_FLAG.store(false, Ordering::SeqCst);
        Ok((true, Interrupt::on(&MAIN_FLAG)))
    } else {
        Ok((false, Interrupt::never()))
    }
}

/// Runs `work` on a worker thread with the GIL released (see the module doc); `progress` = `(total, desc)`
/// shows a tqdm bar. A panic in `work` becomes `BipedynError("internal error: …")`.
pub fn watched<T: Send>(
    py: Python<'_>,
    progress: Option<(usize, &str)>,
    work: impl FnOnce(&Watch<'_>) -> T + Send,
) -> PyResult<T> {
    let (main, interrupt) = fresh_interrupt(py)?;
    let bar = match progress {
        Some((total, desc)) => Some(tqdm_bar(py, total, desc)?),
        None => None,
    };
    let done = AtomicUsize::new(0);
    let mut shown = 0usize;
    let mut failure: Option<PyErr> = None;
    let outcome = std::thread::scope(|s| {
        let (tx, rx) = mpsc::channel::<()>();
        let rx = std::sync::Mutex::new(rx);
        let watch = Watch {
            interrupt,
            done: &done,
        };
        let handle = s.spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| work(&watch)));
            let _ = tx.send(());
            r
        });
        loop {
            let finished = py.detach(|| {
                let rx = rx.lock().unwrap_or_else(|e| e.into_inner());
                !matches!(rx.recv_timeout(TICK), Err(mpsc::RecvTimeoutError::Timeout))
            });
            if let Some(b) = &bar {
                let d = done.load(Ordering::Relaxed);
                if d > shown {
                    if let Err(e) = b.call_method1("update", (d - shown,)) {
                        failure.get_or_insert(e);
                    }
                    shown = d;
                }
            }
            if failure.is_none() {
                if let Err(e) = py.check_signals() {
                    failure = Some(e);
                }
            }
            if failure.is_some() && main {
                MAIN_FLAG.store(true, Ordering::SeqCst);
            }
            if finished {
                break;
            }
        }
        handle.join()
    });
    if main {
        MAIN_FLAG.store(false, Ordering::SeqCst);
    }
    if let Some(b) = &bar {
        let closed = b.call_method0("close");
        if failure.is_none() {
            closed?;
        }
    }
    if let Some(e) = failure {
        return Err(e);
    }
    match outcome {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(payload)) | Err(payload) => Err(internal_error(payload.as_ref())),
    }
}

/// [`watched`] for a computation that owns its inputs, on a detached thread: on Ctrl-C the caller raises
/// the interrupt and returns at once, without waiting for the worker to unwind — a gait plan interrupted
/// late spends ~0.2 s returning a gigabyte of partial results to the system, which the user need not wait
/// for. No progress bar.
pub fn watched_detached<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce(Interrupt) -> T + Send + 'static,
) -> PyResult<T> {
    let (main, interrupt) = fresh_interrupt(py)?;
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = catch_unwind(AssertUnwindSafe(|| work(interrupt)));
        let _ = tx.send(r);
    });
    let rx = std::sync::Mutex::new(rx);
    loop {
        let got = py.detach(|| {
            let rx = rx.lock().unwrap_or_else(|e| e.into_inner());
            match rx.recv_timeout(TICK) {
                Ok(r) => Some(Some(r)),
                Err(mpsc::RecvTimeoutError::Timeout) => None,
                // The worker died without sending (cannot happen: the panic is caught).
                Err(mpsc::RecvTimeoutError::Disconnected) => Some(None),
            }
        });
        match got {
            Some(Some(Ok(v))) => return Ok(v),
            Some(Some(Err(payload))) => return Err(internal_error(payload.as_ref())),
            Some(None) => {
                return Err(crate::errors::err(
                    crate::errors::Kind::Base,
                    "internal error: worker lost",
                ))
            }
            None => {}
        }
        if let Err(e) = py.check_signals() {
            if main {
                MAIN_FLAG.store(true, Ordering::SeqCst);
            }
            return Err(e);
        }
    }
}
