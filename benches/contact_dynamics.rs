//! Constrained and impulse dynamics (issue 13, item 1): biped11 on a free flyer standing on both soles
//! (two 6-D contacts, nv = 17, nc = 12), and the 31-DOF humanoid tree on a free flyer held at both feet (two
//! 6-D contacts, nv = 37). Run with `cargo bench --bench bipedyn -- contact_dynamics`.

use std::hint::black_box;
use std::time::Duration;

use bipedyn::model::biped11::{biped11, LEFT_SOLE, RIGHT_SOLE};
use bipedyn::testing::{humanoid_tree, random_configuration, random_vector, SplitMix64};
use bipedyn::*;
use criterion::measurement::Measurement;
use criterion::Criterion;

fn bench_case<M: Measurement>(
    c: &mut Criterion<M>,
    group: &str,
    label: &str,
    model: &Model,
    feet: [&str; 2],
) {
    let mut rng = SplitMix64::new(9);
    let q = random_configuration(model, &mut rng);
    let v = random_vector(model.nv(), 1.0, &mut rng);
    let tau = random_vector(model.nv(), 10.0, &mut rng);
    let mut data = Data::new(model);
    let contacts = feet
        .iter()
        .map(|f| Contact::surface(model, f, ReferenceFrame::Local).unwrap())
        .collect();
    let mut cd = ContactData::new(model, contacts).unwrap();
    let gains = Baumgarte { kp: 0.0, kd: 10.0 };
    let direct = ProximalSettings::default();
    let prox = ProximalSettings::proximal(1e-8);
    let mut g = c.benchmark_group(format!("{group}/{label}"));
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(50);
    g.bench_function("constrained_dynamics", |b| {
        b.iter(|| {
            constrained_dynamics(
                model,
                &mut data,
                &mut cd,
                black_box(&q),
                black_box(&v),
                black_box(&tau),
                &gains,
                &direct,
            )
            .unwrap();
        })
    });
    g.bench_function("constrained_dynamics_proximal", |b| {
        b.iter(|| {
            constrained_dynamics(
                model,
                &mut data,
                &mut cd,
                black_box(&q),
                black_box(&v),
                black_box(&tau),
                &gains,
                &prox,
            )
            .unwrap();
        })
    });
    g.bench_function("impulse_dynamics", |b| {
        b.iter(|| {
            impulse_dynamics(
                model,
                &mut data,
                &mut cd,
                black_box(&q),
                black_box(&v),
                0.0,
                &direct,
            )
            .unwrap();
        })
    });
    // The unconstrained forward dynamics on the same model, for scale.
    g.bench_function("aba", |b| {
        b.iter(|| {
            aba(
                model,
                &mut data,
                black_box(&q),
                black_box(&v),
                black_box(&tau),
            )
            .unwrap();
        })
    });
    g.finish();
}

fn all<M: Measurement>(c: &mut Criterion<M>, group: &str) {
    let biped = add_free_flyer(&biped11(), "base").unwrap();
    bench_case(
        c,
        group,
        "biped11_ff_two_soles",
        &biped,
        [LEFT_SOLE, RIGHT_SOLE],
    );
    let humanoid = add_free_flyer(&humanoid_tree(4), "base").unwrap();
    // The humanoid tree's two 6-DOF legs end at links hl25 and hl31.
    bench_case(
        c,
        group,
        "humanoid31_ff_two_feet",
        &humanoid,
        ["hl25", "hl31"],
    );
}

/// The contact-dynamics group (wall clock).
pub fn benches(c: &mut Criterion) {
    all(c, "contact_dynamics");
}

/// The same in another measurement: `benches/bipedyn.rs` runs it in thread CPU time
/// (`contact_dynamics_cpu/…`, the measurement of `benches/dynamics.rs`).
pub fn benches_cpu<M: Measurement>(c: &mut Criterion<M>) {
    all(c, "contact_dynamics_cpu");
}
