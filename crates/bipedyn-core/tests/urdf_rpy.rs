//! Roll-pitch-yaw conversion (`SE3::from_rpy_xyz` / `SE3::rpy`), the URDF orientation convention
//! `R = Rz(yaw) Ry(pitch) Rx(roll)`, including the neighbourhood of gimbal lock (pitch = ±π/2).
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::SE3;
use core::f64::consts::FRAC_PI_2;

/// The rotation rebuilt from `rpy()` equals the original rotation to a few ulps everywhere.
fn round_trip_error(rpy: [f64; 3]) -> f64 {
    let m = SE3::from_rpy_xyz(rpy, [0.0; 3]);
    let back = SE3::from_rpy_xyz(m.rpy(), [0.0; 3]);
    m.max_abs_diff(&back)
}

#[test]
fn rpy_round_trip_regular_angles() {
    let angles = [-3.1, -2.0, -1.2, -0.3, 0.0, 0.4, 1.1, 2.5, 3.1];
    let pitches = [-1.5, -0.9, -0.2, 0.0, 0.3, 0.8, 1.5];
    for r in angles {
        for p in pitches {
            for y in angles {
                let m = SE3::from_rpy_xyz([r, p, y], [0.0; 3]);
                let got = m.rpy();
                // Away from gimbal lock the angles themselves are unique (|pitch| < π/2, roll/yaw in (−π, π]).
                for (a, b) in got.iter().zip([r, p, y]) {
                    assert!((a - b).abs() < 1e-12, "rpy {:?} -> {:?}", [r, p, y], got);
                }
                assert!(round_trip_error([r, p, y]) < 1e-14);
            }
        }
    }
}

#[test]
fn rpy_round_trip_near_gimbal_lock() {
    // Distances from pitch = ±π/2 down to zero: the rebuilt rotation must stay accurate to ~1e-15 even though
    // roll and yaw individually become ill-defined.
    for eps in [1e-3, 1e-6, 1e-8, 1e-9, 1e-10, 1e-11, 1e-13, 1e-15, 0.0] {
        for sign in [1.0, -1.0] {
            for (r, y) in [(0.3, -0.7), (2.9, 1.3), (-1.0, 3.0), (0.0, 0.0)] {
                let p = sign * (FRAC_PI_2 - eps);
                let e = round_trip_error([r, p, y]);
                assert!(e < 1e-14, "pitch π/2−{eps:e} roll {r} yaw {y}: error {e:e}");
            }
        }
    }
}

#[test]
fn rpy_of_exact_gimbal_lock_matrix() {
    // Rz(y) Ry(π/2) with an exactly zero first column entries: the decomposition must still rebuild it.
    let m = SE3::rot_z(0.8) * SE3::rot_y(FRAC_PI_2) * SE3::rot_x(-0.2);
    let back = SE3::from_rpy_xyz(m.rpy(), [0.0; 3]);
    assert!(m.max_abs_diff(&back) < 1e-14);
}

#[test]
fn rpy_at_gimbal_lock_has_zero_yaw() {
    // cos(π/2) is 6e-17 in floating point: the yaw must not be made of that noise.
    for (p, r) in [(FRAC_PI_2, 0.7), (-FRAC_PI_2, -1.9)] {
        let m = SE3::rot_y(p) * SE3::rot_x(r);
        let got = m.rpy();
        assert_eq!(got[2], 0.0, "{got:?}");
        assert!(
            (got[1] - p).abs() < 1e-15 && (got[0] - r).abs() < 1e-12,
            "{got:?}"
        );
        assert!(SE3::from_rpy_xyz(got, [0.0; 3]).max_abs_diff(&m) < 1e-15);
    }
}
