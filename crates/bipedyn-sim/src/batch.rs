//! Batches of independent jobs (strides or walks from many initial states) shared among scoped threads by an
//! atomic counter, cancelled through an [`Interrupt`]. The Python binding runs them with the GIL released
//! and a progress bar reading [`run_parallel`]'s `done` counter.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::vec::Vec;

use crate::drawing::{walk_drawn, DrawnWalk, Geometry};
use crate::error::{check_state, Error, Result};
use crate::hybrid::Output;
use crate::interrupt::Interrupt;
use crate::math::SVec;
use crate::stride::{stride_n, MultiStride, StrideOptions};
use crate::walkers::Walker;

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

/// `n` strides ([`stride_n`]) from each of the `xs.len() / N` states stored row after row in `xs`, on
/// `threads` threads ([`run_parallel`], interrupted through `opts.ode.interrupt`): per row its multi-stride
/// or its error. The states (`NonFinite { what: "X", index }`, `index` into `xs`), `n ≥ 1` and `opts` are
/// checked once up front; `None` if interrupted.
pub fn stride_batch<W: Walker<N> + Sync, const N: usize>(
    w: &W,
    xs: &[f64],
    n: usize,
    threads: usize,
    opts: &StrideOptions,
    done: &AtomicUsize,
) -> Result<Option<Vec<Result<MultiStride<N>>>>> {
    check_rows::<N>(xs)?;
    crate::stride::check_strides(n)?;
    opts.validate()?;
    let job = |i: usize, interrupt: Interrupt| {
        stride_n(w, &row::<N>(xs, i), n, &with_interrupt(opts, interrupt))
    };
    Ok(run_parallel(
        xs.len() / N,
        threads,
        opts.ode.interrupt,
        done,
        &job,
    ))
}

/// [`walk_drawn`] of `n_steps` from each state of `xs` (as in [`stride_batch`]), recording `output` (for
/// each walk a copy).
pub fn walk_batch<W: Geometry<N> + Sync, const N: usize>(
    w: &W,
    xs: &[f64],
    n_steps: usize,
    output: Output,
    threads: usize,
    opts: &StrideOptions,
    done: &AtomicUsize,
) -> Result<Option<Vec<Result<DrawnWalk<N>>>>> {
    check_rows::<N>(xs)?;
    opts.validate()?;
    let job = |i: usize, interrupt: Interrupt| {
        walk_drawn(
            w,
            &row::<N>(xs, i),
            n_steps,
            output.clone(),
            &with_interrupt(opts, interrupt),
        )
    };
    Ok(run_parallel(
        xs.len() / N,
        threads,
        opts.ode.interrupt,
        done,
        &job,
    ))
}

fn check_rows<const N: usize>(xs: &[f64]) -> Result<()> {
    if xs.len() % N != 0 {
        return Err(Error::InvalidParameter {
            name: "X".into(),
            value: xs.len() as f64,
            reason: "the number of values must be a multiple of the state size",
        });
    }
    check_state("X", xs)
}

fn row<const N: usize>(xs: &[f64], i: usize) -> SVec<N> {
    SVec::<N>::from_column_slice(&xs[i * N..(i + 1) * N])
}

fn with_interrupt(opts: &StrideOptions, interrupt: Interrupt) -> StrideOptions {
    let mut o = *opts;
    o.ode.interrupt = interrupt;
    o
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
    fn a_batch_checks_its_states_once_and_keeps_the_row_order() {
        use crate::walkers::{SimplestParams, SimplestWalker};
        let w = SimplestWalker::new(SimplestParams::default()).unwrap();
        let opts = StrideOptions::default();
        let g = w.guess();
        let mut xs = Vec::new();
        for k in 0..5 {
            let mut x = g;
            x[0] += 1e-3 * k as f64;
            xs.extend_from_slice(x.as_slice());
        }
        let done = AtomicUsize::new(0);
        let r = stride_batch::<_, 4>(&w, &xs, 2, 2, &opts, &done)
            .unwrap()
            .unwrap();
        for (k, m) in r.iter().enumerate() {
            let one = stride_n(&w, &row::<4>(&xs, k), 2, &opts).unwrap();
            assert_eq!(m.as_ref().unwrap().last, one.last);
        }
        xs[6] = f64::NAN;
        assert!(matches!(
            stride_batch::<_, 4>(&w, &xs, 1, 2, &opts, &done),
            Err(Error::NonFinite {
                what: "X",
                index: 6,
                ..
            })
        ));
        xs[6] = g[2] + 0.0;
        let d = walk_batch::<_, 4>(&w, &xs[..8], 1, Output::Steps, 2, &opts, &done)
            .unwrap()
            .unwrap();
        assert_eq!(d.len(), 2);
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
