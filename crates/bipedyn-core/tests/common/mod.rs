//! Helpers shared by the integration tests: seeded random configurations (the one random source of the
//! tests, `bipedyn_core::testing::SplitMix64`).
#![allow(dead_code)]

use bipedyn_core::testing::SplitMix64;
use bipedyn_core::{Model, Real};

/// A seeded generator.
pub fn rng(seed: u64) -> SplitMix64 {
    SplitMix64::new(seed)
}

/// A configuration uniformly inside the joint limits (±π where a joint is unlimited).
pub fn random_q(model: &Model, rng: &mut SplitMix64) -> Vec<Real> {
    let mut q = model.neutral();
    for j in &model.joints()[1..] {
        if j.nq() == 1 {
            let i = j.idx_q;
            let lo = model.lower_limits()[i].max(-std::f64::consts::PI);
            let hi = model.upper_limits()[i].min(std::f64::consts::PI);
            q[i] = rng.uniform(lo, hi);
        }
    }
    q
}

/// A vector of length n with entries uniform in [-a, a).
pub fn random_vec(n: usize, a: Real, rng: &mut SplitMix64) -> Vec<Real> {
    bipedyn_core::testing::random_vector(n, a, rng)
}
