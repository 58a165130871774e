//! Constrained and impulse dynamics (issue 13, item 1), checked by independent routes: the KKT residuals with
//! `M`, `h`, `J` and `J̇ q̇` from the other algorithms; ABA with the contact forces applied as external forces;
//! finite differences of the constrained frame's velocity along the motion; a textbook result (a rod pivoting
//! about one end); momentum and energy in impacts; redundant contacts; bad input; no allocation per call.
//! Pinocchio itself is the peer of `python/tests/test_contact_dynamics.py`.

use bipedyn_core::algorithm::contact::se3_log;
use bipedyn_core::algorithm::jacobian::add_frame_wrench_torques;
use bipedyn_core::math::{DMatrix, DVector, Matrix3, Vector3, Vector6};
use bipedyn_core::model::biped11::{biped11, LEFT_SOLE, RIGHT_SOLE};
use bipedyn_core::testing::{
    count_allocations, humanoid_tree, random_configuration, random_vector, CountingAllocator,
    SplitMix64,
};
use bipedyn_core::*;

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

use ReferenceFrame::{Local, World};

fn biped_ff() -> Model {
    add_free_flyer(&biped11(), "base").unwrap()
}

fn tree_ff(seed: u64) -> Model {
    add_free_flyer(&humanoid_tree(seed), "base").unwrap()
}

fn tree_fixed(seed: u64) -> Model {
    humanoid_tree(seed)
}

/// A contact set: (frame, kind, reference) of each contact.
type Spec = Vec<(String, ContactKind, ReferenceFrame)>;

/// (model, contact set) cases covering both kinds, both references, fixed and floating bases.
fn cases() -> Vec<(&'static str, Model, Spec)> {
    let s = String::from;
    vec![
        (
            "biped11 + free flyer, two 6-D soles (local)",
            biped_ff(),
            vec![
                (s(LEFT_SOLE), ContactKind::Surface, Local),
                (s(RIGHT_SOLE), ContactKind::Surface, Local),
            ],
        ),
        (
            "biped11 + free flyer, 6-D world + 3-D local",
            biped_ff(),
            vec![
                (s(LEFT_SOLE), ContactKind::Surface, World),
                (s(RIGHT_SOLE), ContactKind::Point, Local),
            ],
        ),
        {
            let m = tree_ff(7);
            let l = leaves(&m, 3);
            let spec = vec![
                (l[0].clone(), ContactKind::Point, World),
                (l[1].clone(), ContactKind::Point, Local),
                (l[2].clone(), ContactKind::Point, World),
            ];
            (
                "random humanoid + free flyer, three point contacts",
                m,
                spec,
            )
        },
        {
            let m = tree_fixed(3);
            let l = leaves(&m, 2);
            let spec = vec![
                (l[0].clone(), ContactKind::Surface, World),
                (l[1].clone(), ContactKind::Point, Local),
            ];
            ("random humanoid, fixed base, surface + point", m, spec)
        },
    ]
}

/// Body frames of the `n` deepest bodies, none on another's support (so that their contacts are
/// independent).
fn leaves(model: &Model, n: usize) -> Vec<String> {
    let mut bodies: Vec<usize> = (1..model.njoints()).collect();
    bodies.sort_by_key(|&b| std::cmp::Reverse(model.support(b).len()));
    let mut picked: Vec<usize> = Vec::new();
    for b in bodies {
        if picked
            .iter()
            .all(|&p| !model.support(p).contains(&b) && !model.support(b).contains(&p))
        {
            picked.push(b);
        }
    }
    assert!(picked.len() >= n, "the tree has fewer than {n} branches");
    picked[..n]
        .iter()
        .map(|&b| model.link_names()[b].clone())
        .collect()
}

fn contacts_of(model: &Model, spec: &[(String, ContactKind, ReferenceFrame)]) -> Vec<Contact> {
    spec.iter()
        .map(|(n, k, r)| Contact::new(model, n, *k, *r).unwrap())
        .collect()
}

/// The constraint Jacobian assembled from `frame_jacobian` in each contact's own reference (independent of
/// the rotations done inside the contact module).
fn reference_jacobian(model: &Model, data: &mut Data, q: &[f64], contacts: &[Contact]) -> DMatrix {
    let nc: usize = contacts.iter().map(|c| c.dim()).sum();
    let mut j = DMatrix::zeros(nc, model.nv());
    let mut o = 0;
    for c in contacts {
        let jf = frame_jacobian(model, data, q, c.frame(), c.reference())
            .unwrap()
            .clone();
        for r in 0..c.dim() {
            j.row_mut(o + r).copy_from(&jf.row(r));
        }
        o += c.dim();
    }
    j
}

/// `J̇ q̇` from `frame_jacobian_dot_times_v`: classical (3-D) or spatial (6-D, local; rotated for World).
fn reference_drift(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    contacts: &[Contact],
) -> DVector {
    let nc: usize = contacts.iter().map(|c| c.dim()).sum();
    let mut g = DVector::zeros(nc);
    let mut o = 0;
    for c in contacts {
        let f = c.frame();
        let rot = frame_placement(model, data, q, f).unwrap().rotation;
        let x: Vector6 = match c.kind() {
            ContactKind::Point => {
                let a = frame_jacobian_dot_times_v(model, data, q, v, f, World).unwrap();
                let lin = Vector3::new(a[0], a[1], a[2]);
                let lin = if c.reference() == Local {
                    rot.transpose() * lin
                } else {
                    lin
                };
                Vector6::new(lin.x, lin.y, lin.z, 0.0, 0.0, 0.0)
            }
            ContactKind::Surface => {
                let a = frame_jacobian_dot_times_v(model, data, q, v, f, Local).unwrap();
                if c.reference() == World {
                    let l = rot * Vector3::new(a[0], a[1], a[2]);
                    let w = rot * Vector3::new(a[3], a[4], a[5]);
                    Vector6::new(l.x, l.y, l.z, w.x, w.y, w.z)
                } else {
                    a
                }
            }
        };
        for r in 0..c.dim() {
            g[o + r] = x[r];
        }
        o += c.dim();
    }
    g
}

fn amax(x: &DVector) -> f64 {
    x.amax()
}

#[test]
fn kkt_residuals_vanish_and_match_the_reference_jacobian() {
    for (what, model, spec) in cases() {
        let contacts = contacts_of(&model, &spec);
        let mut data = Data::new(&model);
        let mut cd = ContactData::new(&model, contacts.clone()).unwrap();
        let mut rng = SplitMix64::new(11);
        for _ in 0..20 {
            let q = random_configuration(&model, &mut rng);
            let v = random_vector(model.nv(), 2.0, &mut rng);
            let tau = random_vector(model.nv(), 20.0, &mut rng);
            constrained_dynamics(
                &model,
                &mut data,
                &mut cd,
                &q,
                &v,
                &tau,
                &Baumgarte::default(),
                &ProximalSettings::default(),
            )
            .unwrap();
            let (a, lam) = (cd.ddq().clone(), cd.forces().clone());
            let j = reference_jacobian(&model, &mut data, &q, &contacts);
            assert!((cd.jacobian() - &j).amax() < 1e-12, "{what}: J");
            let gamma = reference_drift(&model, &mut data, &q, &v, &contacts);
            assert!(
                (cd.drift() - &gamma).amax() < 1e-10 * (1.0 + gamma.amax()),
                "{what}: drift"
            );
            let m = crba(&model, &mut data, &q).unwrap().clone();
            let h = nonlinear_effects(&model, &mut data, &q, &v)
                .unwrap()
                .clone();
            let dyn_res = &m * &a + &h - DVector::from_column_slice(&tau) - j.transpose() * &lam;
            let scale = 1.0 + (&m * &a).amax() + h.amax() + (j.transpose() * &lam).amax();
            assert!(
                amax(&dyn_res) < 1e-10 * scale,
                "{what}: dynamics residual {}",
                amax(&dyn_res)
            );
            let con_res = &j * &a + &gamma;
            assert!(
                amax(&con_res) < 1e-9 * (1.0 + gamma.amax() + (&j * &a).amax()),
                "{what}: constraint residual {}",
                amax(&con_res)
            );
        }
    }
}

/// The world wrench (force, moment about the frame origin) of contact `k`'s force vector `x`.
fn world_wrench(cd: &ContactData, k: usize, x: &DVector) -> Force {
    let c = &cd.contacts()[k];
    let rows = cd.rows(k);
    let r = if c.reference() == Local {
        cd.placement(k).rotation
    } else {
        Matrix3::identity()
    };
    let f = r * Vector3::new(x[rows.start], x[rows.start + 1], x[rows.start + 2]);
    let m = if c.kind() == ContactKind::Surface {
        r * Vector3::new(x[rows.start + 3], x[rows.start + 4], x[rows.start + 5])
    } else {
        Vector3::zeros()
    };
    Force::new(f, m)
}

#[test]
fn aba_with_the_contact_forces_as_external_forces_gives_the_same_accelerations() {
    for (what, model, spec) in cases() {
        let mut data = Data::new(&model);
        let mut cd = ContactData::new(&model, contacts_of(&model, &spec)).unwrap();
        let mut rng = SplitMix64::new(12);
        for _ in 0..20 {
            let q = random_configuration(&model, &mut rng);
            let v = random_vector(model.nv(), 2.0, &mut rng);
            let tau = random_vector(model.nv(), 20.0, &mut rng);
            let gains = Baumgarte { kp: 0.0, kd: 3.0 };
            constrained_dynamics(
                &model,
                &mut data,
                &mut cd,
                &q,
                &v,
                &tau,
                &gains,
                &ProximalSettings::default(),
            )
            .unwrap();
            let mut tau_ext = tau.clone();
            for k in 0..cd.contacts().len() {
                let w = world_wrench(&cd, k, cd.forces());
                add_frame_wrench_torques(
                    &model,
                    &mut data,
                    &q,
                    cd.contacts()[k].frame(),
                    &w,
                    &mut tau_ext,
                )
                .unwrap();
            }
            let a = aba(&model, &mut data, &q, &v, &tau_ext).unwrap();
            let diff = (a - cd.ddq()).amax();
            assert!(
                diff < 1e-9 * (1.0 + a.amax()),
                "{what}: ABA differs by {diff:e}"
            );
        }
    }
}

/// The quantity a contact holds still: the world velocity of the origin (3-D) or the body twist (6-D).
fn held_velocity(model: &Model, data: &mut Data, q: &[f64], v: &[f64], c: &Contact) -> Vector6 {
    let reference = if c.kind() == ContactKind::Point {
        World
    } else {
        Local
    };
    let j = frame_jacobian(model, data, q, c.frame(), reference).unwrap();
    j * DVector::from_column_slice(v)
}

#[test]
fn finite_differences_of_the_contact_velocity_follow_the_constraint() {
    // Along q(t) = q ⊕ t v, v(t) = v + t q̈: d/dt of the held velocity is −Kd (held velocity) − Kp e, with e
    // the world position error (3-D) or log₆(M*⁻¹ M) (6-D); zero without gains.
    for (what, model, spec) in cases() {
        let mut data = Data::new(&model);
        let mut rng = SplitMix64::new(13);
        for (kp, kd) in [(0.0, 0.0), (40.0, 9.0)] {
            for _ in 0..5 {
                let q = random_configuration(&model, &mut rng);
                let v = random_vector(model.nv(), 1.5, &mut rng);
                let tau = random_vector(model.nv(), 10.0, &mut rng);
                // Anchors: each frame's placement moved a little, so that e ≠ 0.
                let contacts: Vec<Contact> = contacts_of(&model, &spec)
                    .into_iter()
                    .map(|c| {
                        let m = frame_placement(&model, &mut data, &q, c.frame()).unwrap();
                        let nudge = SE3::rot_axis(&rng.unit_vector(), 0.05)
                            * SE3::from_translation(rng.vector3(-0.02, 0.02));
                        c.with_anchor(m * nudge).unwrap()
                    })
                    .collect();
                let mut cd = ContactData::new(&model, contacts.clone()).unwrap();
                let gains = Baumgarte { kp, kd };
                constrained_dynamics(
                    &model,
                    &mut data,
                    &mut cd,
                    &q,
                    &v,
                    &tau,
                    &gains,
                    &ProximalSettings::default(),
                )
                .unwrap();
                let a = cd.ddq().clone();
                let h = 1e-6;
                for (k, c) in contacts.iter().enumerate() {
                    let mut at = |t: f64| {
                        let mut qt = vec![0.0; model.nq()];
                        let dq: Vec<f64> = v.iter().map(|x| x * t).collect();
                        integrate(&model, &q, &dq, 1.0, &mut qt).unwrap();
                        let vt: Vec<f64> = v.iter().zip(a.iter()).map(|(x, y)| x + t * y).collect();
                        held_velocity(&model, &mut data, &qt, &vt, c)
                    };
                    let deriv = (at(h) - at(-h)) / (2.0 * h);
                    let now = at(0.0);
                    let m = *cd.placement(k);
                    let anchor = c.anchor().unwrap();
                    let expected = match c.kind() {
                        ContactKind::Point => {
                            let e = m.translation - anchor.translation;
                            let x = -now.fixed_rows::<3>(0) * kd - e * kp;
                            Vector6::new(x.x, x.y, x.z, 0.0, 0.0, 0.0)
                        }
                        ContactKind::Surface => -now * kd - se3_log(&(anchor.inverse() * m)) * kp,
                    };
                    let dim = c.dim();
                    let err = (deriv - expected).rows(0, dim).amax();
                    assert!(
                        err < 1e-5 * (1.0 + expected.amax() + a.amax()),
                        "{what}, contact {k} (kp {kp}, kd {kd}): d/dt {:?} vs {:?}",
                        deriv.rows(0, dim),
                        expected.rows(0, dim)
                    );
                }
            }
        }
    }
}

#[test]
fn a_horizontal_rod_pinned_at_one_end_starts_as_the_textbook_says() {
    // A uniform rod (mass m, length L) on a free flyer, its end held by a point contact, released
    // horizontally from rest: α = 3g/(2L), the centre drops with 3g/4 and the pin carries m g / 4 (e.g.
    // Meriam & Kraige, Engineering Mechanics: Dynamics, sample problem 6/3).
    let (m, l, g) = (2.0, 0.8, 9.81);
    let mut b = ModelBuilder::new("rod", "world", Inertia::zero());
    b.gravity = Vector3::new(0.0, 0.0, -g);
    let rod = Inertia::cylinder(m, 1e-3, l, 0, Vector3::new(l / 2.0, 0.0, 0.0));
    b.add_joint(
        JointSpec {
            kind: JointKind::FreeFlyer,
            ..JointSpec::revolute("base", 0, SE3::identity(), Vector3::z())
        }
        .with_link("rod", rod),
    );
    b.add_frame("end", 1, SE3::identity(), FrameKind::Operational);
    let model = b.build().unwrap();
    let mut data = Data::new(&model);
    let mut cd =
        ContactData::new(&model, vec![Contact::point(&model, "end", World).unwrap()]).unwrap();
    let q = model.neutral();
    let zero = vec![0.0; model.nv()];
    constrained_dynamics(
        &model,
        &mut data,
        &mut cd,
        &q,
        &zero,
        &zero,
        &Baumgarte::default(),
        &ProximalSettings::default(),
    )
    .unwrap();
    let lam = cd.forces();
    // Thin rod: the radius contributes m r²/4 to the transverse inertia (relative 1e-5 here).
    let tol = 1e-4;
    assert!(
        (lam[2] - m * g / 4.0).abs() < tol * m * g,
        "pin force {lam}"
    );
    assert!(lam[0].abs() < 1e-12 && lam[1].abs() < 1e-12);
    // Body-frame angular acceleration about y (the rod along x falls towards −z: ω̇_y = +3g/(2L)).
    let a = cd.ddq();
    assert!(
        (a[4] - 3.0 * g / (2.0 * l)).abs() < tol * 3.0 * g / (2.0 * l),
        "α = {}",
        a[4]
    );
    // Centre of mass: a_c = a_o + α × c (at rest) = −3g/4 along z.
    let ac = Vector3::new(a[0], a[1], a[2])
        + Vector3::new(a[3], a[4], a[5]).cross(&Vector3::new(l / 2.0, 0.0, 0.0));
    assert!((ac.z + 0.75 * g).abs() < tol * g, "a_c = {ac}");
}

#[test]
fn impulses_enforce_restitution_change_momentum_by_the_impulse_and_never_add_energy() {
    for (what, model, spec) in cases() {
        let contacts = contacts_of(&model, &spec);
        let mut data = Data::new(&model);
        let mut cd = ContactData::new(&model, contacts.clone()).unwrap();
        let mut rng = SplitMix64::new(14);
        for e in [0.0, 0.4, 1.0] {
            for _ in 0..10 {
                let q = random_configuration(&model, &mut rng);
                let v = random_vector(model.nv(), 2.0, &mut rng);
                impulse_dynamics(
                    &model,
                    &mut data,
                    &mut cd,
                    &q,
                    &v,
                    e,
                    &ProximalSettings::default(),
                )
                .unwrap();
                let (vp, imp) = (cd.v_after().clone(), cd.impulses().clone());
                let vm = DVector::from_column_slice(&v);
                let j = reference_jacobian(&model, &mut data, &q, &contacts);
                let m = crba(&model, &mut data, &q).unwrap().clone();
                let r1 = &m * (&vp - &vm) - j.transpose() * &imp;
                assert!(
                    r1.amax() < 1e-10 * (1.0 + (&m * &vm).amax()),
                    "{what}: M Δv ≠ Jᵀ Λ"
                );
                let r2 = &j * &vp + &j * &vm * e;
                assert!(
                    r2.amax() < 1e-9 * (1.0 + (&j * &vm).amax()),
                    "{what}: J v⁺ ≠ −e J v⁻"
                );
                let k0 = kinetic_energy(&model, &mut data, &q, &v).unwrap();
                let k1 = kinetic_energy(&model, &mut data, &q, vp.as_slice()).unwrap();
                assert!(
                    k1 <= k0 * (1.0 + 1e-12) + 1e-12,
                    "{what}: energy grew {k0} → {k1}"
                );
                if e == 1.0 {
                    assert!(
                        (k1 - k0).abs() < 1e-9 * (1.0 + k0),
                        "{what}: elastic impact {k0} → {k1}"
                    );
                }
                if e == 0.0 {
                    // A plastic impact loses ½ (J v⁻)ᵀ G⁻¹ (J v⁻) > 0.
                    assert!(k1 < k0, "{what}");
                }
                if model.has_free_flyer() {
                    // Linear momentum: m (ċ⁺ − ċ⁻) = Σ of the impulses' forces (world axes).
                    let jc = com_jacobian(&model, &mut data, &q).unwrap().clone();
                    let dp = jc * (&vp - &vm) * model.total_mass();
                    let mut sum = Vector3::zeros();
                    for k in 0..cd.contacts().len() {
                        sum += world_wrench(&cd, k, &imp).linear;
                    }
                    assert!(
                        (dp - sum).amax() < 1e-9 * (1.0 + sum.amax()),
                        "{what}: momentum {dp} vs {sum}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_free_body_keeps_its_momentum_apart_from_the_impulse() {
    // One free body hitting a point contact: linear and angular momentum (about the contact point) change by
    // exactly the impulse (and the angular momentum about the contact point not at all).
    let mut b = ModelBuilder::new("box", "world", Inertia::zero());
    let ine = Inertia::new(
        1.7,
        Vector3::new(0.1, -0.05, 0.2),
        Matrix3::new(0.05, 0.001, 0.0, 0.001, 0.07, 0.002, 0.0, 0.002, 0.04),
    );
    b.add_joint(
        JointSpec {
            kind: JointKind::FreeFlyer,
            ..JointSpec::revolute("base", 0, SE3::identity(), Vector3::z())
        }
        .with_link("box", ine),
    );
    b.add_frame(
        "corner",
        1,
        SE3::from_translation(Vector3::new(0.2, 0.1, -0.1)),
        FrameKind::Operational,
    );
    let model = b.build().unwrap();
    let mut data = Data::new(&model);
    let mut cd = ContactData::new(
        &model,
        vec![Contact::point(&model, "corner", Local).unwrap()],
    )
    .unwrap();
    let mut rng = SplitMix64::new(15);
    for _ in 0..20 {
        let q = random_configuration(&model, &mut rng);
        let v = random_vector(6, 2.0, &mut rng);
        impulse_dynamics(
            &model,
            &mut data,
            &mut cd,
            &q,
            &v,
            0.5,
            &ProximalSettings::default(),
        )
        .unwrap();
        let vp = cd.v_after().clone();
        // Spatial momentum in the body frame: I v (body-frame twist at the body origin).
        let h = |x: &[f64]| -> (Vector3, Vector3) {
            let tw = Motion::new(
                Vector3::new(x[0], x[1], x[2]),
                Vector3::new(x[3], x[4], x[5]),
            );
            let f = ine.mul_motion(&tw);
            (f.linear, f.angular)
        };
        let (l0, a0) = h(&v);
        let (l1, a1) = h(vp.as_slice());
        let m = frame_placement(&model, &mut data, &q, 1).unwrap();
        let _ = m;
        let r = Vector3::new(0.2, 0.1, -0.1);
        let imp = Vector3::new(cd.impulses()[0], cd.impulses()[1], cd.impulses()[2]);
        // Body axes: the corner frame has the body's orientation, so Λ is already in body axes.
        assert!((l1 - l0 - imp).amax() < 1e-10, "linear momentum");
        assert!(
            (a1 - a0 - r.cross(&imp)).amax() < 1e-10,
            "angular momentum about the body origin"
        );
        // Angular momentum about the corner is unchanged.
        assert!(((a1 - r.cross(&l1)) - (a0 - r.cross(&l0))).amax() < 1e-10);
    }
}

#[test]
fn redundant_contacts_are_an_error_directly_and_the_least_norm_forces_proximally() {
    // The left sole held twice by a point contact (world and local rows: the same constraint), the right
    // sole by a surface contact.
    let model = biped_ff();
    let mut data = Data::new(&model);
    let single = vec![
        Contact::point(&model, LEFT_SOLE, World).unwrap(),
        Contact::surface(&model, RIGHT_SOLE, Local).unwrap(),
    ];
    let twice = vec![
        Contact::point(&model, LEFT_SOLE, World).unwrap(),
        Contact::point(&model, LEFT_SOLE, Local).unwrap(),
        Contact::surface(&model, RIGHT_SOLE, Local).unwrap(),
    ];
    let mut cd1 = ContactData::new(&model, single).unwrap();
    let mut cd2 = ContactData::new(&model, twice).unwrap();
    let mut rng = SplitMix64::new(16);
    let q = random_configuration(&model, &mut rng);
    let v = random_vector(model.nv(), 1.0, &mut rng);
    let tau = random_vector(model.nv(), 10.0, &mut rng);
    let gains = Baumgarte { kp: 0.0, kd: 2.0 };
    let direct = ProximalSettings::default();
    let err = constrained_dynamics(&model, &mut data, &mut cd2, &q, &v, &tau, &gains, &direct)
        .unwrap_err();
    match &err {
        Error::Singular { what } => assert!(
            what.contains("Delassus")
                && what.contains("left_sole (3-D)")
                && what.contains("mu > 0"),
            "{what}"
        ),
        other => panic!("{other:?}"),
    }
    let err = impulse_dynamics(&model, &mut data, &mut cd2, &q, &v, 0.0, &direct).unwrap_err();
    assert!(matches!(err, Error::Singular { .. }));
    constrained_dynamics(&model, &mut data, &mut cd1, &q, &v, &tau, &gains, &direct).unwrap();
    let prox = ProximalSettings {
        mu: 1e-6,
        tolerance: 1e-11,
        max_iterations: 200,
    };
    constrained_dynamics(&model, &mut data, &mut cd2, &q, &v, &tau, &gains, &prox).unwrap();
    assert!(cd2.iterations() > 1);
    let diff = (cd2.ddq() - cd1.ddq()).amax();
    assert!(
        diff < 1e-8 * (1.0 + cd1.ddq().amax()),
        "ddq differs by {diff:e}"
    );
    // Least norm: the left sole's force splits evenly between its two contacts; the right sole's is unchanged.
    let (f2, f1) = (cd2.forces().clone(), cd1.forces().clone());
    let rt = cd2.placement(1).rotation.transpose();
    let half = Vector3::new(f1[0], f1[1], f1[2]) / 2.0;
    let half_local = rt * half;
    let tol = 1e-8 * (1.0 + f1.amax());
    for r in 0..3 {
        assert!((f2[r] - half[r]).abs() < tol, "{f2} vs {f1}");
        assert!((f2[3 + r] - half_local[r]).abs() < tol, "{f2} vs {f1}");
    }
    for r in 0..6 {
        assert!((f2[6 + r] - f1[3 + r]).abs() < tol);
    }
    // Impulses likewise.
    impulse_dynamics(&model, &mut data, &mut cd1, &q, &v, 0.3, &direct).unwrap();
    impulse_dynamics(&model, &mut data, &mut cd2, &q, &v, 0.3, &prox).unwrap();
    assert!((cd2.v_after() - cd1.v_after()).amax() < 1e-8 * (1.0 + cd1.v_after().amax()));
    // The proximal resolution of well-posed contacts agrees with the direct one.
    let mut cd3 = cd1.clone();
    constrained_dynamics(
        &model,
        &mut data,
        &mut cd3,
        &q,
        &v,
        &tau,
        &gains,
        &ProximalSettings::proximal(1e-8),
    )
    .unwrap();
    constrained_dynamics(&model, &mut data, &mut cd1, &q, &v, &tau, &gains, &direct).unwrap();
    assert!((cd3.ddq() - cd1.ddq()).amax() < 1e-10 * (1.0 + cd1.ddq().amax()));
    assert!((cd3.forces() - cd1.forces()).amax() < 1e-10 * (1.0 + cd1.forces().amax()));
    // A budget too small: NotConverged, not a wrong answer.
    let tight = ProximalSettings {
        mu: 1.0,
        tolerance: 1e-14,
        max_iterations: 2,
    };
    let err = constrained_dynamics(&model, &mut data, &mut cd2, &q, &v, &tau, &gains, &tight)
        .unwrap_err();
    assert!(
        matches!(err, Error::NotConverged { iterations: 2, .. }),
        "{err:?}"
    );
    // Inconsistent redundant rows (a 6-D and a 3-D contact on one moving sole ask for different linear
    // accelerations: spatial vs classical) have no solution: the proximal iteration reports it.
    let clash = vec![
        Contact::surface(&model, LEFT_SOLE, World).unwrap(),
        Contact::point(&model, LEFT_SOLE, World).unwrap(),
    ];
    let mut cd4 = ContactData::new(&model, clash).unwrap();
    let err =
        constrained_dynamics(&model, &mut data, &mut cd4, &q, &v, &tau, &gains, &prox).unwrap_err();
    assert!(matches!(err, Error::NotConverged { .. }), "{err:?}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let model = biped_ff();
    let mut data = Data::new(&model);
    match Contact::point(&model, "left_toe", World).unwrap_err() {
        Error::UnknownName { kind, name } => {
            assert_eq!((kind, name.as_str()), ("frame", "left_toe"))
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        ContactData::new(&model, vec![]).unwrap_err(),
        Error::InvalidParameter { .. }
    ));
    let c = Contact::surface(&model, LEFT_SOLE, Local).unwrap();
    let mut bad = SE3::identity();
    bad.translation.x = f64::NAN;
    assert!(matches!(
        c.clone().with_anchor(bad).unwrap_err(),
        Error::NonFinite { .. }
    ));
    let mut cd = ContactData::new(&model, vec![c.clone()]).unwrap();
    let q = model.neutral();
    let v = vec![0.0; model.nv()];
    let ok = ProximalSettings::default();
    let g = Baumgarte::default();
    let mut qn = q.clone();
    qn[8] = f64::NAN;
    assert!(matches!(
        constrained_dynamics(&model, &mut data, &mut cd, &qn, &v, &v, &g, &ok).unwrap_err(),
        Error::NonFinite {
            what: "q",
            index: 8,
            ..
        }
    ));
    let mut vn = v.clone();
    vn[3] = f64::INFINITY;
    assert!(matches!(
        constrained_dynamics(&model, &mut data, &mut cd, &q, &v, &vn, &g, &ok).unwrap_err(),
        Error::NonFinite {
            what: "tau",
            index: 3,
            ..
        }
    ));
    assert!(matches!(
        impulse_dynamics(&model, &mut data, &mut cd, &q, &vn, 0.0, &ok).unwrap_err(),
        Error::NonFinite {
            what: "v_before",
            ..
        }
    ));
    assert!(matches!(
        constrained_dynamics(&model, &mut data, &mut cd, &q[1..], &v, &v, &g, &ok).unwrap_err(),
        Error::SizeMismatch { what: "q", .. }
    ));
    assert!(matches!(
        constrained_dynamics(&model, &mut data, &mut cd, &q, &v[1..], &v, &g, &ok).unwrap_err(),
        Error::SizeMismatch { what: "v", .. }
    ));
    for e in [-0.1, 1.5, f64::NAN] {
        match impulse_dynamics(&model, &mut data, &mut cd, &q, &v, e, &ok).unwrap_err() {
            Error::InvalidParameter { name, .. } => assert_eq!(name, "restitution"),
            other => panic!("{other:?}"),
        }
    }
    for (gains, name) in [
        (Baumgarte { kp: -1.0, kd: 0.0 }, "Baumgarte.kp"),
        (
            Baumgarte {
                kp: 0.0,
                kd: f64::NAN,
            },
            "Baumgarte.kd",
        ),
    ] {
        match constrained_dynamics(&model, &mut data, &mut cd, &q, &v, &v, &gains, &ok).unwrap_err()
        {
            Error::InvalidParameter { name: n, .. } => assert_eq!(n, name),
            other => panic!("{other:?}"),
        }
    }
    for (prox, name) in [
        (ProximalSettings { mu: -1.0, ..ok }, "ProximalSettings.mu"),
        (
            ProximalSettings {
                tolerance: 0.0,
                ..ok
            },
            "ProximalSettings.tolerance",
        ),
        (
            ProximalSettings {
                max_iterations: 0,
                ..ok
            },
            "ProximalSettings.max_iterations",
        ),
    ] {
        match constrained_dynamics(&model, &mut data, &mut cd, &q, &v, &v, &g, &prox).unwrap_err() {
            Error::InvalidParameter { name: n, .. } => assert_eq!(n, name),
            other => panic!("{other:?}"),
        }
    }
    // Another model's Data or ContactData.
    let other = biped11();
    let mut other_data = Data::new(&other);
    assert!(matches!(
        constrained_dynamics(&model, &mut other_data, &mut cd, &q, &v, &v, &g, &ok).unwrap_err(),
        Error::ModelDataMismatch { .. }
    ));
    let mut other_cd = ContactData::new(
        &other,
        vec![Contact::surface(&other, LEFT_SOLE, Local).unwrap()],
    )
    .unwrap();
    assert!(matches!(
        constrained_dynamics(&model, &mut data, &mut other_cd, &q, &v, &v, &g, &ok).unwrap_err(),
        Error::ModelDataMismatch { .. }
    ));
    // Overflowing inputs: a typed error, never NaN.
    let huge = vec![1e300; model.nv()];
    let err =
        constrained_dynamics(&model, &mut data, &mut cd, &q, &huge, &huge, &g, &ok).unwrap_err();
    assert!(matches!(err, Error::NonFiniteResult { .. }), "{err:?}");
}

#[test]
fn the_contact_solvers_do_not_allocate() {
    let model = biped_ff();
    let mut data = Data::new(&model);
    let contacts = vec![
        Contact::surface(&model, LEFT_SOLE, Local).unwrap(),
        Contact::point(&model, RIGHT_SOLE, World)
            .unwrap()
            .with_anchor(SE3::identity())
            .unwrap(),
    ];
    let mut cd = ContactData::new(&model, contacts).unwrap();
    let mut rng = SplitMix64::new(17);
    let q = random_configuration(&model, &mut rng);
    let v = random_vector(model.nv(), 1.0, &mut rng);
    let tau = random_vector(model.nv(), 10.0, &mut rng);
    let gains = Baumgarte { kp: 10.0, kd: 2.0 };
    for prox in [
        ProximalSettings::default(),
        ProximalSettings::proximal(1e-6),
    ] {
        // Warm up, then count.
        constrained_dynamics(&model, &mut data, &mut cd, &q, &v, &tau, &gains, &prox).unwrap();
        let (n, r) = count_allocations(|| {
            constrained_dynamics(&model, &mut data, &mut cd, &q, &v, &tau, &gains, &prox)
        });
        r.unwrap();
        assert_eq!(n, 0, "constrained_dynamics allocated");
        let (n, r) =
            count_allocations(|| impulse_dynamics(&model, &mut data, &mut cd, &q, &v, 0.2, &prox));
        r.unwrap();
        assert_eq!(n, 0, "impulse_dynamics allocated");
    }
}
