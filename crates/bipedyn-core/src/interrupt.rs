//! Cancellation of long computations (Ctrl-C in the Python bindings, a deadline in an application).
//!
//! An [`Interrupt`] is a cheap, `Copy` handle on a flag that another thread may raise; the long loops check it
//! (one relaxed atomic load) and stop with an `Interrupted` error: here the gait planner (field
//! `WalkParams::interrupt`, checked at every sample, [`crate::Error::Interrupted`]) and
//! [`crate::algorithm::torque_profile::torque_profile_interruptible`]; in bipedyn-sim every integrator step
//! (`OdeOptions::interrupt`), so every stride, fixed point, continuation and recorded walk. The default
//! handle is never raised.
//!
//! The flag is `'static` (a `static AtomicBool` of the application): the handle stays `Copy`, `Send` and
//! `Sync` like the options that carry it, and works without `std`.
//!
//! ```
//! use core::sync::atomic::{AtomicBool, Ordering};
//! use bipedyn_core::interrupt::Interrupt;
//!
//! static STOP: AtomicBool = AtomicBool::new(false);
//! let i = Interrupt::on(&STOP);
//! assert!(!i.is_raised());
//! STOP.store(true, Ordering::Relaxed);
//! assert!(i.is_raised());
//! assert!(!Interrupt::never().is_raised());
//! ```

use core::sync::atomic::{AtomicBool, Ordering};

/// A handle on a cancellation flag (see the module doc).
#[derive(Clone, Copy, Default)]
pub struct Interrupt(Option<&'static AtomicBool>);

impl Interrupt {
    /// A handle that is never raised (the default).
    pub const fn never() -> Self {
        Self(None)
    }
    /// A handle on `flag`: raised while `flag` is true.
    pub const fn on(flag: &'static AtomicBool) -> Self {
        Self(Some(flag))
    }
    /// Whether the computation should stop now.
    #[inline]
    pub fn is_raised(&self) -> bool {
        match self.0 {
            Some(f) => f.load(Ordering::Relaxed),
            None => false,
        }
    }
}

impl PartialEq for Interrupt {
    /// Two handles are equal when they watch the same flag.
    fn eq(&self, other: &Self) -> bool {
        match (self.0, other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => core::ptr::eq(a, b),
            _ => false,
        }
    }
}

impl core::fmt::Debug for Interrupt {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self.0 {
            None => f.write_str("Interrupt::never()"),
            Some(_) => f.write_str("Interrupt::on(..)"),
        }
    }
}
