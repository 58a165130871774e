//! Batches of independent jobs (strides or walks from many initial states) shared among scoped threads by an
//! atomic counter, cancelled through an [`Interrupt`]. The Python binding runs them with the GIL released
//! and a progress bar reading [`run_parallel`]'s `done` counter.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::vec::Vec;

use crate::error::{Error, Result};
use crate::interrupt::Interrupt;

/// The number of threads for `n` jobs: `requested` (`None`: every core), at most `n` and at least 1; 1 when
/// the jobs cannot run in `parallel`. `Some(0)` is [`Error::InvalidParameter`].
pub fn threads_for(requested: Option<usize>, n: usize, parallel: bool) -> Result<usize> {
    let t = match requested {
        Some(0) => {
            return Err(Error::InvalidParameter {
                name: "threads".into(),
                value: 0.0,
                reason: "must be >= 1 (None: all cores)",
            })
        }
        Some(t) => t,
        None => std::thread::available_parallelism()
            .map(|x| x.get())
            .unwrap_or(1),
    };
    Ok(if parallel { t.min(n).max(1) } else { 1 })
}

/// Runs `job(i, interrupt)` for i in 0..n on `threads` threads and returns the results in order, or `None`
/// if `interrupt` was raised before every job had finished (the jobs see it within one integrator step when
/// they put it into their options). `done` counts the jobs finished (for a progress bar). A panic in a job
/// is resumed on the calling thread.
pub fn run_parallel<T: Send>(
    n: usize,
    threads: usize,
    interrupt: Interrupt,
    done: &AtomicUsize,
    job: &(dyn Fn(usize, Interrupt) -> T + Sync),
) -> Option<Vec<T>> {
    let next = AtomicUsize::new(0);
    let worker = || {
        let mut out = Vec::new();
        while !interrupt.is_raised() {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= n {
                break;
            }
            out.push((i, job(i, interrupt)));
            if !interrupt.is_raised() {
                done.fetch_add(1, Ordering::Relaxed);
            }
        }
        out
    };
    let mut all = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads.max(1)).map(|_| s.spawn(worker)).collect();
        let mut all: Vec<(usize, T)> = Vec::with_capacity(n);
        for h in handles {
            match h.join() {
                Ok(mut v) => all.append(&mut v),
                Err(payload) => std::panic::resume_unwind(payload),
            }
        }
        all
    });
    if all.len() < n || interrupt.is_raised() {
        return None;
    }
    all.sort_by_key(|(i, _)| *i);
    Some(all.into_iter().map(|(_, r)| r).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::AtomicBool;

    #[test]
    fn results_come_back_in_order() {
        let done = AtomicUsize::new(0);
        let r = run_parallel(100, 3, Interrupt::never(), &done, &|i, _| i * i).unwrap();
        assert_eq!(r, (0..100).map(|i| i * i).collect::<Vec<_>>());
        assert_eq!(done.load(Ordering::Relaxed), 100);
    }

    #[test]
    fn a_raised_interrupt_stops_the_batch() {
        static FLAG: AtomicBool = AtomicBool::new(false);
        let done = AtomicUsize::new(0);
        let job = |i: usize, _: Interrupt| {
            if i == 5 {
                FLAG.store(true, Ordering::SeqCst);
            }
            i
        };
        assert!(run_parallel(1000, 2, Interrupt::on(&FLAG), &done, &job).is_none());
        assert!(done.load(Ordering::Relaxed) < 1000);
    }

    #[test]
    fn thread_counts() {
        assert_eq!(threads_for(Some(8), 3, true), Ok(3));
        assert_eq!(threads_for(Some(8), 0, true), Ok(1));
        assert_eq!(threads_for(Some(4), 10, false), Ok(1));
        assert!(threads_for(None, 10, true).unwrap() >= 1);
        assert!(matches!(
            threads_for(Some(0), 10, true),
            Err(Error::InvalidParameter { .. })
        ));
    }
}
