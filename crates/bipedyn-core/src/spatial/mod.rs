//! Rigid transforms and spatial (6-D) motion, force and inertia.
//!
//! Conventions: spatial vectors put the **linear part first** (`[v; ω]`, `[f; n]`), as in the Jacobians of
//! the paper's eq. 4. A transform `aMb` maps coordinates in frame b to frame a: `p_a = R p_b + t`.

mod inertia;
mod motion;
mod se3;

pub use inertia::Inertia;
pub use motion::{Force, Motion};
pub use se3::{RIGID_TOLERANCE, SE3};
