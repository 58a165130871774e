//! Support of the tests and benchmarks of the workspace, one of each:
//!
//! * **Random source**: [`SplitMix64`], seeded and free of external dependencies, with seeded sample models
//!   (random kinematic trees, fixed or floating base; a humanoid-shaped 31-DOF tree) and inputs
//!   ([`random_configuration`], [`random_vector`]).
//! * **Comparisons**: [`assert_close!`](crate::assert_close) with the named tolerances of [`tol`]
//!   (`tol::MACHINE`, `tol::ALGORITHM`, `tol::FD`).
//! * **Allocation counting** (feature `std`): [`CountingAllocator`], to install as the global allocator of a
//!   test binary, and [`count_allocations`].

use alloc::format;
use alloc::vec::Vec;

use crate::math::{na as nalgebra, Matrix3, Real, Vector3};
use crate::model::{JointKind, JointLimits, JointSpec, Model, ModelBuilder};
use crate::spatial::{Inertia, SE3};

/// SplitMix64: a small, fast, seeded generator (not cryptographic).
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> Real {
        (self.next_u64() >> 11) as Real / (1u64 << 53) as Real
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: Real, hi: Real) -> Real {
        lo + (hi - lo) * self.unit()
    }
    /// Uniform integer in [0, n) (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    /// A vector with entries uniform in [lo, hi).
    pub fn vector3(&mut self, lo: Real, hi: Real) -> Vector3 {
        Vector3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }
    /// A uniformly random unit vector.
    pub fn unit_vector(&mut self) -> Vector3 {
        for _ in 0..64 {
            let v = self.vector3(-1.0, 1.0);
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
        Vector3::z()
    }
    /// A random rotation (axis-angle with a uniform axis and angle).
    pub fn rotation(&mut self) -> Matrix3 {
        let axis = self.unit_vector();
        let angle = self.uniform(-crate::math::consts::PI, crate::math::consts::PI);
        crate::math::axis_angle(&axis, angle)
    }
    /// A random rigid transform with translation entries in [-t, t].
    pub fn placement(&mut self, t: Real) -> SE3 {
        SE3::new(self.rotation(), self.vector3(-t, t))
    }
    /// A random physical inertia: mass in [0.2, 3] kg, centre of mass within 0.2 m, principal moments
    /// satisfying the triangle inequality strictly, random principal axes.
    pub fn inertia(&mut self) -> Inertia {
        let mass = self.uniform(0.2, 3.0);
        let com = self.vector3(-0.2, 0.2);
        // Principal moments from a random box: I = m/12 (b²+c², a²+c², a²+b²).
        let (a, b, c) = (
            self.uniform(0.05, 0.4),
            self.uniform(0.05, 0.4),
            self.uniform(0.05, 0.4),
        );
        let d = Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (mass / 12.0);
        let r = self.rotation();
        Inertia::new(mass, com, r * Matrix3::from_diagonal(&d) * r.transpose())
    }
}

/// Options of [`random_tree`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomTreeOptions {
    /// Number of joints below the root (free-flyer included).
    pub joints: usize,
    /// Make joint 1 a free-flyer (floating base).
    pub free_flyer: bool,
    /// Probability that a 1-DOF joint is prismatic instead of revolute.
    pub prismatic_probability: Real,
    /// Make the tree a single chain (each joint's parent is the previous one).
    pub chain: bool,
}

impl Default for RandomTreeOptions {
    fn default() -> Self {
        Self {
            joints: 20,
            free_flyer: false,
            prismatic_probability: 0.15,
            chain: false,
        }
    }
}

/// A random kinematic tree: random parents, axes, placements (within 0.3 m) and inertias, seeded.
pub fn random_tree(seed: u64, opts: &RandomTreeOptions) -> Model {
    let mut rng = SplitMix64::new(seed);
    let mut b = ModelBuilder::new(&format!("random_tree_{seed}"), "base", rng.inertia());
    for k in 0..opts.joints {
        let index = k + 1;
        let name = format!("j{index}");
        let spec = if opts.free_flyer && k == 0 {
            JointSpec {
                kind: JointKind::FreeFlyer,
                ..JointSpec::revolute(&name, 0, SE3::identity(), Vector3::z())
            }
        } else {
            let parent = if opts.chain {
                k
            } else if opts.free_flyer {
                1 + rng.below(k)
            } else {
                rng.below(index)
            };
            let placement = rng.placement(0.3);
            let axis = rng.unit_vector();
            let s = if rng.unit() < opts.prismatic_probability {
                JointSpec::prismatic(&name, parent, placement, axis)
            } else {
                JointSpec::revolute(&name, parent, placement, axis)
            };
            s.with_offset(rng.uniform(-0.5, 0.5))
                .with_limits(JointLimits {
                    lower: -3.0,
                    upper: 3.0,
                    velocity: 10.0,
                    effort: 100.0,
                })
        };
        let inertia = rng.inertia();
        b.add_joint(spec.with_link(&format!("l{index}"), inertia));
    }
    b.build().expect("random tree is valid")
}

/// A humanoid-shaped random tree (fixed base at the pelvis, 31 revolute DOF): a 3-DOF waist carrying a
/// 2-DOF neck and two 7-DOF arms, and two 6-DOF legs. Geometry and inertias random but of human scale.
pub fn humanoid_tree(seed: u64) -> Model {
    let mut rng = SplitMix64::new(seed);
    let mut b = ModelBuilder::new("humanoid_tree", "pelvis", rng.inertia());
    let mut count = 0usize;
    let mut chain = |b: &mut ModelBuilder, rng: &mut SplitMix64, parent: usize, n: usize| {
        let mut p = parent;
        for _ in 0..n {
            count += 1;
            let name = format!("h{count}");
            let placement = SE3::new(rng.rotation(), rng.vector3(-0.25, 0.25));
            let axis = rng.unit_vector();
            let s = JointSpec::revolute(&name, p, placement, axis)
                .with_link(&format!("hl{count}"), rng.inertia());
            p = b.add_joint(s);
        }
        p
    };
    let waist = chain(&mut b, &mut rng, 0, 3);
    chain(&mut b, &mut rng, waist, 2);
    chain(&mut b, &mut rng, waist, 7);
    chain(&mut b, &mut rng, waist, 7);
    chain(&mut b, &mut rng, 0, 6);
    chain(&mut b, &mut rng, 0, 6);
    b.build().expect("humanoid tree is valid")
}

/// A random configuration: 1-DOF joints uniform in [-π, π] (within limits if finite), free-flyers at a
/// random pose with a unit quaternion.
pub fn random_configuration(model: &Model, rng: &mut SplitMix64) -> Vec<Real> {
    let mut q = model.neutral();
    for j in model.joints().iter().skip(1) {
        match j.kind {
            JointKind::FreeFlyer => {
                let t = rng.vector3(-1.0, 1.0);
                let mut quat = [0.0; 4];
                let mut n2 = 0.0;
                for x in quat.iter_mut() {
                    *x = rng.uniform(-1.0, 1.0);
                    n2 += *x * *x;
                }
                let n = crate::math::sqrt(n2.max(1e-12));
                for k in 0..3 {
                    q[j.idx_q + k] = t[k];
                }
                for k in 0..4 {
                    q[j.idx_q + 3 + k] = quat[k] / n;
                }
            }
            JointKind::Root => {}
            _ => {
                let lo = model.lower_limits()[j.idx_q].max(-crate::math::consts::PI);
                let hi = model.upper_limits()[j.idx_q].min(crate::math::consts::PI);
                q[j.idx_q] = rng.uniform(lo, hi);
            }
        }
    }
    q
}

/// A random vector of length `n` with entries in [-s, s].
pub fn random_vector(n: usize, s: Real, rng: &mut SplitMix64) -> Vec<Real> {
    (0..n).map(|_| rng.uniform(-s, s)).collect()
}

/// Named tolerances of the tests, and the [`Tol`](tol::Tol) that [`assert_close!`](crate::assert_close)
/// takes.
pub mod tol {
    use super::Real;

    /// A tolerance: `|actual − expected| ≤ max(abs, rel · |expected|)` entry by entry (with `rel = abs = t`
    /// that is `t · max(|expected|, 1)`).
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct Tol {
        /// Relative part, times `|expected|`.
        pub rel: Real,
        /// Absolute floor.
        pub abs: Real,
    }

    impl Tol {
        /// `rel = abs = t`.
        pub const fn new(t: Real) -> Self {
            Self { rel: t, abs: t }
        }
        /// The absolute tolerance `abs · max(scale, 1)` (no relative part): for comparisons whose error grows
        /// with the size of the whole result (`scale` = its largest entry), as `‖a − e‖∞ ≤ t · max(s, 1)`.
        /// `scaled(1.0)` is the plain absolute tolerance `abs`.
        pub fn scaled(self, scale: Real) -> Self {
            Self {
                rel: 0.0,
                abs: self.abs * scale.max(1.0),
            }
        }
        /// The allowed difference for `expected`.
        pub fn allowed(&self, expected: Real) -> Real {
            self.abs.max(self.rel * expected.abs())
        }
    }

    /// Round-off of one computation done two ways with the same operations in another order (a result and
    /// its reference implementation, a round trip through a file): `1e-12`.
    pub const MACHINE: Tol = Tol::new(1e-12);
    /// Two algorithms of different structure (RNEA against the Lagrangian form, ABA against Cholesky),
    /// whose round-off grows with the tree depth: `1e-10`.
    pub const ALGORITHM: Tol = Tol::new(1e-10);
    /// A central finite difference with a step of about `1e-5`/`1e-6` (truncation and cancellation error):
    /// `1e-6`.
    pub const FD: Tol = Tol::new(1e-6);
}

/// What [`assert_close!`](crate::assert_close) compares: a scalar, an array, a slice, a `Vec` or a
/// (contiguous) nalgebra matrix or vector, as a slice of its entries (column-major for matrices).
pub trait Values {
    /// The entries.
    fn values(&self) -> &[Real];
}

impl Values for Real {
    fn values(&self) -> &[Real] {
        core::slice::from_ref(self)
    }
}
impl Values for [Real] {
    fn values(&self) -> &[Real] {
        self
    }
}
impl<const N: usize> Values for [Real; N] {
    fn values(&self) -> &[Real] {
        self
    }
}
impl Values for Vec<Real> {
    fn values(&self) -> &[Real] {
        self
    }
}
impl<T: Values + ?Sized> Values for &T {
    fn values(&self) -> &[Real] {
        (**self).values()
    }
}
impl<R, C, S> Values for nalgebra::Matrix<Real, R, C, S>
where
    R: nalgebra::Dim,
    C: nalgebra::Dim,
    S: nalgebra::RawStorage<Real, R, C> + nalgebra::IsContiguous,
{
    fn values(&self) -> &[Real] {
        self.as_slice()
    }
}

/// `Ok` if `actual` and `expected` have the same length and every entry is within `tol`
/// (`|a − e| ≤ max(tol.abs, tol.rel · |e|)`; NaN is never close), else a message with the first index at
/// fault and both values. Used by [`assert_close!`](crate::assert_close).
pub fn close(
    actual: &(impl Values + ?Sized),
    expected: &(impl Values + ?Sized),
    tol: tol::Tol,
) -> Result<(), alloc::string::String> {
    let (a, e) = (actual.values(), expected.values());
    if a.len() != e.len() {
        return Err(format!("lengths differ: {} vs {}", a.len(), e.len()));
    }
    for (index, (&x, &y)) in a.iter().zip(e).enumerate() {
        let allowed = tol.allowed(y);
        let diff = (x - y).abs();
        // `diff <= allowed` is false for a NaN, so a NaN fails; equal infinities pass.
        let within = diff <= allowed || x == y;
        if !within {
            return Err(format!(
                "index {index}: actual {x:e}, expected {y:e}, |difference| {diff:e} > {allowed:e} \
                 (tolerance rel {:e}, abs {:e})",
                tol.rel, tol.abs
            ));
        }
    }
    Ok(())
}

/// Asserts that two scalars, arrays, slices, vectors or matrices are equal to a [`tol::Tol`]
/// (`|a − e| ≤ max(abs, rel · |e|)` entry by entry); on failure prints both values, the index and the
/// tolerance, then the optional message.
///
/// ```
/// use bipedyn_core::assert_close;
/// use bipedyn_core::testing::tol;
/// assert_close!([1.0, 2.0], [1.0, 2.0 + 1e-13], tol::MACHINE);
/// assert_close!(100.0, 100.0 + 1e-11, tol::MACHINE, "case {}", 1); // 1e-12 · 100 allowed
/// assert_close!(0.0, 1e-10, tol::MACHINE.scaled(100.0)); // absolute 1e-12 · 100
/// ```
#[macro_export]
macro_rules! assert_close {
    ($actual:expr, $expected:expr, $tol:expr $(,)?) => {
        if let Err(msg) = $crate::testing::close(&$actual, &$expected, $tol) {
            panic!(
                "assert_close!({}, {}) failed: {}",
                stringify!($actual),
                stringify!($expected),
                msg
            );
        }
    };
    ($actual:expr, $expected:expr, $tol:expr, $($arg:tt)+) => {
        if let Err(msg) = $crate::testing::close(&$actual, &$expected, $tol) {
            panic!(
                "assert_close!({}, {}) failed: {}: {}",
                stringify!($actual),
                stringify!($expected),
                msg,
                format_args!($($arg)+)
            );
        }
    };
}

/// The counting allocator of the tests: forwards to the system allocator and counts, per thread, the
/// allocations (and reallocations) and bytes asked for, so that a test can show that a call allocates
/// nothing. A test binary installs it with
///
/// ```ignore
/// #[global_allocator]
/// static ALLOC: bipedyn_core::testing::CountingAllocator = bipedyn_core::testing::CountingAllocator;
/// ```
///
/// and measures with [`count_allocations`] (or reads [`allocations`] before and after). Counters are per
/// thread: the test harness's own threads do not disturb a measurement.
#[cfg(feature = "std")]
#[derive(Clone, Copy, Debug, Default)]
pub struct CountingAllocator;

#[cfg(feature = "std")]
std::thread_local! {
    static ALLOCATIONS: core::cell::Cell<usize> = const { core::cell::Cell::new(0) };
    static ALLOCATED_BYTES: core::cell::Cell<usize> = const { core::cell::Cell::new(0) };
}

#[cfg(feature = "std")]
fn record(bytes: usize) {
    // `try_with`: the thread-local may already be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
    let _ = ALLOCATED_BYTES.try_with(|c| c.set(c.get() + bytes));
}

// The only unsafe code of the crate, test support only: a `GlobalAlloc` forwarding to the system allocator.
#[cfg(feature = "std")]
#[allow(unsafe_code)]
// SAFETY: every method forwards its arguments unchanged to `std::alloc::System`, which upholds the
// `GlobalAlloc` contract; counting touches only thread-local `Cell`s and never allocates.
unsafe impl std::alloc::GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        record(layout.size());
        // SAFETY: the caller's contract for `alloc` is passed on unchanged.
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout` (through this forwarder).
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new_size: usize) -> *mut u8 {
        record(new_size);
        // SAFETY: the caller's contract for `realloc` is passed on unchanged.
        unsafe { std::alloc::System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations (and reallocations) counted by [`CountingAllocator`] on this thread so far (0 if it is not
/// the global allocator).
#[cfg(feature = "std")]
pub fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// Bytes asked for by the allocations counted by [`CountingAllocator`] on this thread so far.
#[cfg(feature = "std")]
pub fn allocated_bytes() -> usize {
    ALLOCATED_BYTES.with(|c| c.get())
}

/// Runs `f` and returns the number of allocations it made on this thread (counted by
/// [`CountingAllocator`], which must be the global allocator) with its result.
#[cfg(feature = "std")]
pub fn count_allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = allocations();
    let r = f();
    (allocations() - before, r)
}

#[cfg(test)]
mod tests {
    use super::tol;
    use crate::math::Real;

    #[test]
    #[cfg_attr(
        feature = "f32",
        ignore = "f64 tolerances (f32: see tests/f32_check.rs)"
    )]
    fn close_passes_within_and_fails_beyond_the_tolerance() {
        super::close(&[1.0, 1e6], &[1.0 + 1e-13, 1e6 + 1e-7], tol::MACHINE).unwrap();
        let msg = super::close(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.1], tol::MACHINE).unwrap_err();
        assert!(
            msg.starts_with("index 2: actual 3e0, expected 3.1e0"),
            "{msg}"
        );
        assert!(super::close(&Real::NAN, &Real::NAN, tol::FD).is_err());
        super::close(&Real::INFINITY, &Real::INFINITY, tol::FD).unwrap();
        assert!(super::close(&[1.0], &[1.0, 2.0], tol::FD).is_err());
        // The scaled floor: 1e-12 · 1000.
        super::close(&0.0, &5e-10, tol::MACHINE.scaled(1000.0)).unwrap();
        assert!(super::close(&2e4, &(2e4 + 1e-8), tol::MACHINE.scaled(1.0)).is_err());
        assert!(super::close(&0.0, &5e-10, tol::MACHINE).is_err());
    }

    #[test]
    #[should_panic(expected = "index 1: actual 2e0, expected 2.5e0")]
    fn assert_close_prints_index_and_values() {
        let v = crate::math::DVector::from_vec(alloc::vec![1.0, 2.0]);
        crate::assert_close!(v, [1.0, 2.5], tol::ALGORITHM, "case {}", 7);
    }
}
