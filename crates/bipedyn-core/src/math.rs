//! Scalar type, fixed-size aliases and the few scalar functions the crate needs.
//!
//! Transcendental functions go through nalgebra's [`na::ComplexField`], which uses the standard
//! library when the `std` feature is on and `libm` otherwise, so the same code builds for microcontrollers —
//! except the trigonometric functions and their inverses, which come from the `libm` crate on every target
//! (a port of musl's, < 1 ulp).
//!
//! Sine and cosine are evaluated for every joint in every algorithm. For a whole configuration vector bipedyn
//! has its own branch-free kernel, [`sin_cos_slice`], which the compiler maps onto SIMD registers; forward
//! kinematics and the dynamics passes call it once before their pass over the joints, which then runs without
//! waiting on them. One at a time, [`sin_cos`] is `libm`'s. (The measurements behind these choices are in
//! `benches/README.md`.)

pub use nalgebra as na;

/// The scalar type of every computation: `f64`, or `f32` with the feature `f32`.
#[cfg(not(feature = "f32"))]
pub type Real = f64;
/// The scalar type of every computation: `f32` (feature `f32`; `f64` without it).
#[cfg(feature = "f32")]
pub type Real = f32;
/// A 3-vector.
pub type Vector3 = na::Vector3<Real>;
/// A 6-vector; spatial quantities put the linear part first.
pub type Vector6 = na::Vector6<Real>;
/// A 3×3 matrix.
pub type Matrix3 = na::Matrix3<Real>;
/// A 4×4 matrix (homogeneous transforms).
pub type Matrix4 = na::Matrix4<Real>;
/// A 6×6 matrix.
pub type Matrix6 = na::Matrix6<Real>;
/// A 6×n matrix (Jacobians), allocated once in [`Data`](crate::Data).
pub type Matrix6xX = na::Matrix6xX<Real>;
/// A 3×n matrix (CoM Jacobian).
pub type Matrix3xX = na::Matrix3xX<Real>;
/// A heap vector of runtime length.
pub type DVector = na::DVector<Real>;
/// A heap matrix of runtime size.
pub type DMatrix = na::DMatrix<Real>;
/// Index of a joint in a [`Model`](crate::Model); 0 is the root (the fixed base or universe).
pub type JointIndex = usize;
/// Index of a frame in a [`Model`](crate::Model).
pub type FrameIndex = usize;

/// The mathematical constants of [`Real`] (`core::f32::consts`; `core::f64::consts` without the feature `f32`).
#[cfg(feature = "f32")]
pub use core::f32::consts;
/// `x` as an `f64`: exact (the identity in the default build, a widening with the feature `f32`).
#[inline(always)]
pub fn widen(x: Real) -> f64 {
    #[cfg(not(feature = "f32"))]
    return x;
    #[cfg(feature = "f32")]
    return f64::from(x);
}

/// Whether [`Real`] is `f32` (the feature `f32`): the crates that support only `f64` (bipedyn-sim, the Python
/// bindings) refuse to build with it.
pub const SINGLE_PRECISION: bool = cfg!(feature = "f32");

/// The mathematical constants of [`Real`] (`core::f64::consts` or, with the feature `f32`, `core::f32::consts`).
#[cfg(not(feature = "f32"))]
pub use core::f64::consts;

use na::ComplexField;

/// A tolerance or threshold chosen per precision: `double` in the default (`f64`) build, `single` with the
/// feature `f32`. For the constants whose `f64` value is far below `f32`'s round-off (`f32::EPSILON` ≈ 1.2e-7,
/// `f64::EPSILON` ≈ 2.2e-16): the `f64` build keeps its value bit for bit and the `f32` build gets one that
/// round-off can meet, documented where the constant is.
#[cfg(not(feature = "f32"))]
#[inline(always)]
pub const fn by_precision(double: f64, _single: f32) -> Real {
    double
}
/// A tolerance or threshold chosen per precision: `single` with the feature `f32`, `double` without it (see the
/// `f64` build's documentation).
#[cfg(feature = "f32")]
#[inline(always)]
pub const fn by_precision(_double: f64, single: f32) -> Real {
    single
}

/// The `libm` functions of the precision of [`Real`]: `sincos`, `atan2`… for `f64`, `sincosf`, `atan2f`… for
/// `f32`.
#[cfg(not(feature = "f32"))]
mod lm {
    pub(super) use libm::{acos, asin, atan2, cos, sin, sincos};
}
#[cfg(feature = "f32")]
mod lm {
    pub(super) use libm::{
        acosf as acos, asinf as asin, atan2f as atan2, cosf as cos, sincosf as sincos, sinf as sin,
    };
}

// Minimax polynomials of sin and cos on [−π/4, π/4]: the coefficients of fdlibm's k_sin.c and k_cos.c (Sun
// Microsystems 1993, also used by musl and the libm crate; |error| < 2⁻⁵⁸ on the interval), and π/2 in three
// parts for the Cody–Waite reduction (the first two have 33 significant bits, so `n · part` is exact for
// |n| < 2²⁰). The decimal strings are fdlibm's: more digits than a double holds, rounding to the intended values.
#[cfg(not(feature = "f32"))]
#[allow(clippy::excessive_precision)]
mod coefficients {
    use super::Real;
    pub(super) const S1: Real = -1.666_666_666_666_663_243_48e-1;
    pub(super) const S2: Real = 8.333_333_333_322_489_461_24e-3;
    pub(super) const S3: Real = -1.984_126_982_985_794_931_34e-4;
    pub(super) const S4: Real = 2.755_731_370_707_006_767_89e-6;
    pub(super) const S5: Real = -2.505_076_025_340_686_341_95e-8;
    pub(super) const S6: Real = 1.589_690_995_211_550_102_21e-10;
    pub(super) const C1: Real = 4.166_666_666_666_660_190_37e-2;
    pub(super) const C2: Real = -1.388_888_888_887_410_957_49e-3;
    pub(super) const C3: Real = 2.480_158_728_947_672_941_78e-5;
    pub(super) const C4: Real = -2.755_731_435_139_066_330_35e-7;
    pub(super) const C5: Real = 2.087_572_321_298_174_827_90e-9;
    pub(super) const C6: Real = -1.135_964_755_778_819_482_65e-11;
    pub(super) const PIO2_1: Real = 1.570_796_326_734_125_614_17;
    pub(super) const PIO2_2: Real = 6.077_100_506_303_965_976_60e-11;
    pub(super) const PIO2_3: Real = 2.022_266_248_711_166_455_80e-21;
    /// 2/π.
    pub(super) const INV_PIO2: Real = core::f64::consts::FRAC_2_PI;
    /// Largest |x| handled by the fast path (|n| ≤ 63,662, far inside the exact range of the reduction).
    pub(super) const FAST_LIMIT: Real = 1.0e5;
    /// 1.5·2⁵²: adding it rounds to an integer, which then sits in the low mantissa bits.
    pub(super) const SHIFT: Real = 6_755_399_441_055_744.0;
    /// The sign bit's position.
    pub(super) const SIGN_BIT: u32 = 63;
    /// The bits of a [`Real`].
    pub(super) type Bits = u64;
}

// Single precision: the Taylor series of sin to y⁹ and of cos to y¹⁰ (the first omitted terms, y¹¹/11! and
// y¹²/12!, are below 1.8e-9 and 1.2e-10 on |y| ≤ π/4, against an ulp of 6e-8 at 1), evaluated by Horner's
// rule in f32, and π/2 in three parts of 12, 12 and 24 significant bits for the Cody–Waite reduction (W. J.
// Cody, W. Waite, *Software Manual for the Elementary Functions*, 1980), so that `n · part` is exact for
// |n| < 2¹² (the fast path has |n| ≤ 1274).
#[cfg(feature = "f32")]
mod coefficients {
    use super::Real;
    /// π/2 in f64, the source of the three parts.
    const PIO2: f64 = core::f64::consts::FRAC_PI_2;
    /// The high 12 significant bits of π/2.
    pub(super) const PIO2_1: Real = f32::from_bits((PIO2 as f32).to_bits() & !0xFFF);
    /// The next 12 bits (what is left of π/2 − part 1, rounded, then cut to 12 bits).
    pub(super) const PIO2_2: Real =
        f32::from_bits(((PIO2 - PIO2_1 as f64) as f32).to_bits() & !0xFFF);
    /// The rest of π/2, rounded to f32.
    pub(super) const PIO2_3: Real = (PIO2 - PIO2_1 as f64 - PIO2_2 as f64) as f32;
    /// 2/π.
    pub(super) const INV_PIO2: Real = core::f32::consts::FRAC_2_PI;
    /// Largest |x| handled by the fast path (|n| ≤ 1274).
    pub(super) const FAST_LIMIT: Real = 2.0e3;
    /// 1.5·2²³: adding it rounds to an integer, which then sits in the low mantissa bits.
    pub(super) const SHIFT: Real = 12_582_912.0;
    /// The sign bit's position.
    pub(super) const SIGN_BIT: u32 = 31;
    /// The bits of a [`Real`].
    pub(super) type Bits = u32;
    /// −1/3!, 1/5!, −1/7!, 1/9!.
    pub(super) const S: [Real; 4] = [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5_040.0, 1.0 / 362_880.0];
    /// 1/4!, −1/6!, 1/8!, −1/10!.
    pub(super) const C: [Real; 4] = [1.0 / 24.0, -1.0 / 720.0, 1.0 / 40_320.0, -1.0 / 3_628_800.0];
}
use coefficients::*;

/// Whether `x` is for the fast path (false for NaN).
#[inline(always)]
fn is_fast(x: Real) -> bool {
    x.abs() <= FAST_LIMIT
}

/// The sine and cosine of `y`, |y| ≤ π/4: fdlibm's polynomials (double precision).
#[cfg(not(feature = "f32"))]
#[inline(always)]
fn sin_cos_reduced(y: Real) -> (Real, Real) {
    let z = y * y;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let sin_y = y + z * y * (S1 + z * r);
    let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let cos_y = one_minus + (((1.0 - one_minus) - hz) + z * rc);
    (sin_y, cos_y)
}

/// The sine and cosine of `y`, |y| ≤ π/4: Taylor polynomials (single precision).
#[cfg(feature = "f32")]
#[inline(always)]
fn sin_cos_reduced(y: Real) -> (Real, Real) {
    let z = y * y;
    let sin_y = y + y * z * (S[0] + z * (S[1] + z * (S[2] + z * S[3])));
    let cos_y = 1.0 - 0.5 * z + z * z * (C[0] + z * (C[1] + z * (C[2] + z * C[3])));
    (sin_y, cos_y)
}

/// Sine and cosine for |x| ≤ [`FAST_LIMIT`], without a branch: reduction `x = n π/2 + y`, |y| ≤ π/4, then
/// the two polynomials and a quadrant swap and sign flip done on the bits.
#[inline(always)]
fn sin_cos_kernel(x: Real) -> (Real, Real) {
    // Round x·2/π to the nearest integer by adding SHIFT: the integer then sits in the low mantissa bits.
    let t = x * INV_PIO2 + SHIFT;
    let quadrant: Bits = t.to_bits();
    let n = t - SHIFT;
    let y = ((x - n * PIO2_1) - n * PIO2_2) - n * PIO2_3;
    let (sin_y, cos_y) = sin_cos_reduced(y);
    // Quadrant n mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
    let swap = (0 as Bits).wrapping_sub(quadrant & 1);
    let (sb, cb) = (sin_y.to_bits(), cos_y.to_bits());
    let s = (sb & !swap) | (cb & swap);
    let c = (cb & !swap) | (sb & swap);
    let sign_s = (quadrant & 2) << (SIGN_BIT - 1);
    let sign_c = (quadrant.wrapping_add(1) & 2) << (SIGN_BIT - 1);
    (Real::from_bits(s ^ sign_s), Real::from_bits(c ^ sign_c))
}

/// Sine and cosine of `x`: the `libm` crate's `sincos` (a port of musl's; < 1 ulp). For many angles at once
/// (a configuration vector) use [`sin_cos_slice`], which is faster.
#[inline(always)]
pub fn sin_cos(x: Real) -> (Real, Real) {
    lm::sincos(x)
}

/// `sin[i], cos[i] = sin(x[i]), cos(x[i])` for every `i`, vectorised (two lanes with SSE2): the algorithms
/// take the sine and cosine of a whole configuration vector with it before their pass over the joints.
/// The three slices should have the same length (only the common length is processed).
///
/// Accuracy (tested against the standard library): absolute error ≤ 1.2e-16 and within 1.05 ulp of `std`
/// (itself < 1 ulp from exact) for |x| ≤ 10⁵; beyond that, and for infinities and NaN, the `libm` crate's
/// `sincos`. The results can differ from [`sin_cos`] in the last bit. (The sign of zero is not kept:
/// `sin(−0)` is `+0`.)
#[inline]
pub fn sin_cos_slice(x: &[Real], sin: &mut [Real], cos: &mut [Real]) {
    let n = x.len().min(sin.len()).min(cos.len());
    let (x, sin, cos) = (&x[..n], &mut sin[..n], &mut cos[..n]);
    for ((xi, si), ci) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        (*si, *ci) = sin_cos_kernel(*xi);
    }
    // Arguments for the slow path (|x| > FAST_LIMIT, inf, NaN), looked for without a branch per entry.
    let slow = x.iter().fold(false, |slow, xi| slow | !is_fast(*xi));
    if slow {
        for ((xi, si), ci) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            if !is_fast(*xi) {
                (*si, *ci) = lm::sincos(*xi);
            }
        }
    }
}

/// Square root.
#[inline(always)]
pub fn sqrt(x: Real) -> Real {
    ComplexField::sqrt(x)
}
/// Four-quadrant arctangent of `y / x` (the `libm` crate's, < 1 ulp: 40 % faster than glibc's here, and the
/// leg IK calls it six times per leg).
#[inline(always)]
pub fn atan2(y: Real, x: Real) -> Real {
    lm::atan2(y, x)
}
/// Arc cosine (argument clamped to [-1, 1] by the caller).
#[inline(always)]
pub fn acos(x: Real) -> Real {
    lm::acos(x)
}
/// Arc sine (argument clamped to [-1, 1] by the caller).
#[inline(always)]
pub fn asin(x: Real) -> Real {
    lm::asin(x)
}
/// Sine.
#[inline(always)]
pub fn sin(x: Real) -> Real {
    lm::sin(x)
}
/// Cosine.
#[inline(always)]
pub fn cos(x: Real) -> Real {
    lm::cos(x)
}
/// Absolute value.
#[inline(always)]
pub fn abs(x: Real) -> Real {
    ComplexField::abs(x)
}

/// Degrees to radians.
#[inline]
pub fn deg(x: Real) -> Real {
    x * consts::PI / 180.0
}

/// The skew-symmetric matrix `[v]×` with `[v]× w = v × w`.
#[inline]
pub fn skew(v: &Vector3) -> Matrix3 {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Rotation matrix about a unit `axis` by `angle` (Rodrigues' formula).
#[inline]
pub fn axis_angle(axis: &Vector3, angle: Real) -> Matrix3 {
    let (s, c) = sin_cos(angle);
    let k = skew(axis);
    Matrix3::identity() + k * s + k * k * (1.0 - c)
}

#[cfg(all(test, feature = "std", not(feature = "f32")))]
mod tests {
    use super::*;

    /// Distance in units of the last place of `exact` (at least the smallest normal's ulp).
    fn ulps(a: f64, exact: f64) -> f64 {
        (a - exact).abs() / (f64::EPSILON * exact.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn constants_are_the_published_doubles() {
        // fdlibm's INV_PIO2 = 6.36619772367581382433e-01 is the double nearest 2/π.
        #[allow(clippy::excessive_precision, clippy::approx_constant)]
        let fdlibm: f64 = 6.366_197_723_675_813_824_33e-1;
        assert_eq!(INV_PIO2, fdlibm);
        // The first two parts of π/2 have 33 significant bits (the low 20 mantissa bits are zero).
        assert_eq!(PIO2_1.to_bits() & 0xF_FFFF, 0);
        assert_eq!(PIO2_2.to_bits() & 0xF_FFFF, 0);
        let sum = PIO2_1 + PIO2_2;
        assert_eq!(sum, core::f64::consts::FRAC_PI_2);
    }

    #[test]
    fn sin_cos_agree_with_the_standard_library() {
        // Joint angles densely, then large arguments up to the fast path's limit and beyond.
        let mut worst_abs: f64 = 0.0;
        let mut worst_ulp: f64 = 0.0;
        let mut check = |x: f64| {
            let (mut s, mut c) = ([0.0], [0.0]);
            sin_cos_slice(&[x], &mut s, &mut c);
            let (s, c) = (s[0], c[0]);
            let (es, ec) = (x.sin(), x.cos());
            worst_abs = worst_abs.max((s - es).abs()).max((c - ec).abs());
            // Relative accuracy away from the zeros (near them the absolute error is what is bounded).
            if es.abs() > 1e-8 {
                worst_ulp = worst_ulp.max(ulps(s, es));
            }
            if ec.abs() > 1e-8 {
                worst_ulp = worst_ulp.max(ulps(c, ec));
            }
        };
        let mut x = -7.0;
        while x < 7.0 {
            check(x);
            x += 1.37e-5;
        }
        let mut x = -2.0e5;
        while x < 2.0e5 {
            check(x);
            x += 0.731;
        }
        // Near multiples of π/2, where the reduction cancels most bits.
        for k in -1000..1000 {
            let m = k as f64 * core::f64::consts::FRAC_PI_2;
            for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
                check(m + d);
            }
        }
        assert!(worst_abs <= 1.2e-16, "absolute error {worst_abs:e}");
        assert!(worst_ulp <= 1.05, "{worst_ulp} ulp");
        let x = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, 1e300, -3e7];
        let (mut s, mut c) = ([0.0; 6], [0.0; 6]);
        sin_cos_slice(&x, &mut s, &mut c);
        assert!(s[..3].iter().chain(&c[..3]).all(|v| v.is_nan()));
        assert_eq!((s[3], c[3]), (0.0, 1.0));
        for k in 4..6 {
            assert_eq!((s[k], c[k]), libm::sincos(x[k]));
        }
        // The scalar function is libm's.
        assert_eq!(sin_cos(0.7), libm::sincos(0.7));
        assert_eq!((sin(0.7), cos(0.7)), (libm::sin(0.7), libm::cos(0.7)));
    }

    #[test]
    fn the_slice_version_handles_any_length_and_mixed_paths() {
        let x: Vec<f64> = (0..37)
            .map(|i| match i {
                5 => f64::NAN,
                9 => f64::INFINITY,
                13 => -3.0e7,
                _ => 0.37 * i as f64 - 6.0,
            })
            .collect();
        for n in 0..x.len() {
            let (mut s, mut c) = (vec![9.0; n], vec![9.0; n]);
            sin_cos_slice(&x[..n], &mut s, &mut c);
            for i in 0..n {
                let (es, ec) = (x[i].sin(), x[i].cos());
                if es.is_nan() {
                    assert!(s[i].is_nan() && c[i].is_nan(), "{i}");
                } else {
                    assert!(
                        (s[i] - es).abs() <= 2.3e-16 && (c[i] - ec).abs() <= 2.3e-16,
                        "{i}"
                    );
                }
            }
        }
        // Shorter output slices: only the common length is written.
        let (mut s, mut c) = ([7.0; 2], [7.0; 3]);
        sin_cos_slice(&x[..4], &mut s, &mut c);
        assert_eq!(c[2], 7.0);
        assert!((s[1] - (0.37f64 - 6.0).sin()).abs() <= 2.3e-16);
    }
}

/// The single-precision kernel against `f64` references (the `libm` crate's double-precision sin/cos, < 1 ulp
/// of f64, exact to f32's precision).
#[cfg(all(test, feature = "f32"))]
mod tests_f32 {
    use super::*;

    /// Distance in units of the last place of `exact` as an f32 (at least the smallest normal's ulp).
    fn ulps(a: f32, exact: f64) -> f64 {
        (f64::from(a) - exact).abs()
            / (f64::from(f32::EPSILON) * exact.abs().max(f64::from(f32::MIN_POSITIVE)))
    }

    #[test]
    fn the_parts_of_pi_over_2_are_short_and_sum_to_it() {
        // 12 significant bits in the first two parts: n · part is exact for |n| < 2¹².
        assert_eq!(PIO2_1.to_bits() & 0xFFF, 0);
        assert_eq!(PIO2_2.to_bits() & 0xFFF, 0);
        let sum = f64::from(PIO2_1) + f64::from(PIO2_2) + f64::from(PIO2_3);
        assert!((sum - core::f64::consts::FRAC_PI_2).abs() < 1e-14, "{sum}");
        // The fast path's largest n.
        const { assert!(FAST_LIMIT * INV_PIO2 < 2048.0) };
    }

    #[test]
    fn sin_cos_agree_with_double_precision() {
        let mut worst_abs: f64 = 0.0;
        let mut worst_ulp: f64 = 0.0;
        let mut check = |x: f32| {
            let (mut s, mut c) = ([0.0], [0.0]);
            sin_cos_slice(&[x], &mut s, &mut c);
            let (es, ec) = libm::sincos(f64::from(x));
            worst_abs = worst_abs
                .max((f64::from(s[0]) - es).abs())
                .max((f64::from(c[0]) - ec).abs());
            if es.abs() > 1e-3 {
                worst_ulp = worst_ulp.max(ulps(s[0], es));
            }
            if ec.abs() > 1e-3 {
                worst_ulp = worst_ulp.max(ulps(c[0], ec));
            }
        };
        // Joint angles densely, then up to the fast path's limit and beyond; near multiples of π/2.
        let mut x = -7.0f32;
        while x < 7.0 {
            check(x);
            x += 1.37e-4;
        }
        let mut x = -3.0e3f32;
        while x < 3.0e3 {
            check(x);
            x += 0.0731;
        }
        for k in -1200..1200 {
            let m = (f64::from(k) * core::f64::consts::FRAC_PI_2) as f32;
            for d in [-2, -1, 0, 1, 2] {
                check(f32::from_bits((m.to_bits() as i32 + d) as u32));
            }
        }
        eprintln!("f32 kernel: absolute error {worst_abs:e}, {worst_ulp} ulp");
        assert!(worst_abs <= 1.5e-7, "absolute error {worst_abs:e}");
        assert!(worst_ulp <= 2.0, "{worst_ulp} ulp");
        let x = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 0.0, 1e30, -3e7];
        let (mut s, mut c) = ([0.0; 6], [0.0; 6]);
        sin_cos_slice(&x, &mut s, &mut c);
        assert!(s[..3].iter().chain(&c[..3]).all(|v| v.is_nan()));
        assert_eq!((s[3], c[3]), (0.0, 1.0));
        for k in 4..6 {
            assert_eq!((s[k], c[k]), libm::sincosf(x[k]));
        }
        assert_eq!(sin_cos(0.7), libm::sincosf(0.7));
        assert_eq!(atan2(0.3, -0.7), libm::atan2f(0.3, -0.7));
    }
}
