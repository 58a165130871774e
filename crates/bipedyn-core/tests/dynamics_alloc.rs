//! No dynamics algorithm allocates after `Data::new` (and `Data::reserve_christoffel` for the nv³ workspace),
//! and `Data::new` itself allocates no nv³ buffer (counting global allocator, per thread).
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

use bipedyn_core::math::Vector3;
use bipedyn_core::model::biped11::biped11;
use bipedyn_core::testing::{
    self, count_allocations, random_configuration, random_tree, random_vector, CountingAllocator,
    RandomTreeOptions, SplitMix64,
};
use bipedyn_core::*;

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

fn allocations<F: FnMut()>(f: F) -> usize {
    count_allocations(f).0
}

#[test]
fn dynamics_algorithms_do_not_allocate() {
    let models = [
        biped11(),
        random_tree(
            3,
            &RandomTreeOptions {
                joints: 10,
                free_flyer: true,
                ..Default::default()
            },
        ),
    ];
    // The counter does count.
    assert!(
        allocations(|| {
            std::hint::black_box(vec![1.0f64; 10]);
        }) >= 1
    );
    for model in &models {
        let mut rng = SplitMix64::new(1);
        let q = random_configuration(model, &mut rng);
        let v = random_vector(model.nv(), 1.0, &mut rng);
        let a = random_vector(model.nv(), 1.0, &mut rng);
        let mut out_q = vec![0.0; model.nq()];
        let mut out_v = vec![0.0; model.nv()];
        let mut d = Data::new(model);
        d.reserve_christoffel().unwrap();
        let ff = model.has_free_flyer();
        let n = allocations(|| {
            rnea(model, &mut d, &q, &v, &a).unwrap();
            crba(model, &mut d, &q).unwrap();
            aba(model, &mut d, &q, &v, &a).unwrap();
            forward_dynamics_cholesky(model, &mut d, &q, &v, &a).unwrap();
            nonlinear_effects(model, &mut d, &q, &v).unwrap();
            gravity_torques(model, &mut d, &q).unwrap();
            coriolis_matrix(model, &mut d, &q, &v).unwrap();
            mass_matrix_time_derivative(model, &mut d, &q, &v).unwrap();
            mass_matrix_derivatives(model, &mut d, &q).unwrap();
            if !ff {
                christoffel_symbols(model, &mut d, &q).unwrap();
                coriolis_matrix_from_christoffel(model, &mut d, &q, &v).unwrap();
                simplified_torques_eq26(model, &mut d, &q, &v, &a).unwrap();
            }
            kinetic_energy(model, &mut d, &q, &v).unwrap();
            potential_energy(model, &mut d, &q).unwrap();
            integrate(model, &q, &v, 0.01, &mut out_q).unwrap();
            difference(model, &q, &out_q, &mut out_v).unwrap();
        });
        assert_eq!(n, 0, "{}: {n} allocations", model.name());
    }
}

fn allocated_bytes<F: FnMut()>(mut f: F) -> usize {
    let before = testing::allocated_bytes();
    f();
    testing::allocated_bytes() - before
}

/// A 1,500-joint chain: `Data::new` asked for two nv³ arrays (2 × 27 GB) and aborted. Now it takes the nv²
/// matrices only (4 × 18 MB and the njoints·nv scratch), RNEA runs, and the Christoffel workspace is
/// allocated by the first call that needs it.
#[test]
fn data_new_allocates_no_nv_cubed_workspace() {
    let n = 1500;
    let mut b = ModelBuilder::new("chain", "base", Inertia::zero());
    for k in 0..n {
        b.add_joint(
            JointSpec::revolute(&format!("j{k}"), k, SE3::trans_x(0.01), Vector3::z()).with_link(
                &format!("l{k}"),
                Inertia::point_mass(0.1, Vector3::new(0.005, 0.0, 0.0)),
            ),
        );
    }
    let model = b.build().unwrap();
    let mut data = None;
    let bytes = allocated_bytes(|| data = Some(Data::new(&model)));
    let mut data = data.unwrap();
    // nv³ · 8 bytes alone would be 27 GB; the nv² and njoints·nv buffers are ≈ 290 MB.
    let nv = model.nv();
    assert!(bytes < 64 * nv * nv, "Data::new allocated {bytes} bytes");
    assert!(data.christoffel.is_empty() && data.dmass_dq.is_empty());
    let q = vec![0.1; nv];
    let zero = vec![0.0; nv];
    let rnea_bytes = allocated_bytes(|| {
        rnea(&model, &mut data, &q, &zero, &zero).unwrap();
    });
    assert_eq!(rnea_bytes, 0);
}

/// The size of a buffer that cannot exist is a typed error, not an abort.
#[test]
fn impossible_allocation_is_a_typed_error() {
    let e = bipedyn_core::error::try_vec("test buffer", usize::MAX / 4, 0.0f64).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Allocation {
                what: "test buffer",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("cannot allocate"), "{e}");
}
