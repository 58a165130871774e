//! Kinematics of biped11: FK of all frames, one foot Jacobian, CoM Jacobian.

use std::hint::black_box;

use bipedyn::model::biped11::{self, LEFT_SOLE};
use bipedyn::{com_jacobian, forward_kinematics, frame_jacobian, Data, ReferenceFrame};
use criterion::Criterion;
use rand::{RngExt, SeedableRng};

/// Seeded configurations within the joint limits.
pub fn configurations(model: &bipedyn::Model, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            (0..model.nq())
                .map(|i| rng.random_range(model.lower_limits()[i]..=model.upper_limits()[i]))
                .collect()
        })
        .collect()
}

pub fn benches(c: &mut Criterion) {
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let qs = configurations(&model, 64, 42);
    let sole = model.frame_id(LEFT_SOLE).unwrap();
    let mut g = c.benchmark_group("kinematics");
    let mut k = 0usize;
    g.bench_function("fk_all_frames", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            forward_kinematics(&model, &mut data, black_box(&qs[k])).unwrap();
        })
    });
    g.bench_function("foot_jacobian", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            frame_jacobian(
                &model,
                &mut data,
                black_box(&qs[k]),
                sole,
                ReferenceFrame::World,
            )
            .unwrap();
        })
    });
    g.bench_function("com_jacobian", |b| {
        b.iter(|| {
            k = (k + 1) & 63;
            com_jacobian(&model, &mut data, black_box(&qs[k])).unwrap();
        })
    });
    g.finish();
}

/// The floor under FK: eleven sin/cos pairs, one at a time and in one vectorised call (what FK does).
pub fn sincos_floor(c: &mut Criterion) {
    let xs: Vec<f64> = (0..11).map(|i| 0.1 * i as f64).collect();
    c.bench_function("kinematics/floor_11_sin_cos", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &x in black_box(&xs) {
                let (a, c) = bipedyn::math::sin_cos(x);
                s += a + c;
            }
            s
        })
    });
    let (mut sin, mut cos) = (vec![0.0; 11], vec![0.0; 11]);
    c.bench_function("kinematics/floor_11_sin_cos_slice", |b| {
        b.iter(|| {
            bipedyn::math::sin_cos_slice(black_box(&xs), &mut sin, &mut cos);
            black_box(sin[3] + cos[7])
        })
    });
    c.bench_function("kinematics/floor_11_sin_cos_libm", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for &x in black_box(&xs) {
                let (a, c) = libm::sincos(x);
                s += a + c;
            }
            s
        })
    });
}
