//! Joint drives (issue 20): armature in every dynamics route, friction as joint torques, the power balance
//! of forward dynamics with both, drives read and written (URDF, D-H, serde), and their typed errors.
//!
//! The routes agreeing with the armature on is checked by `dynamics_consistency.rs` (every model there also
//! runs with random drives); this file checks what the drives add, against independent routes.

use bipedyn_core::math::{DMatrix, DVector};
use bipedyn_core::model::biped11::{Biped11Params, SERVO_DRIVE};
use bipedyn_core::model::dh::{DhConvention, DhRow};
use bipedyn_core::testing::{
    count_allocations, humanoid_tree, random_configuration, random_tree, random_vector, tol,
    with_random_drives, CountingAllocator, RandomTreeOptions, SplitMix64,
};
use bipedyn_core::*;

#[global_allocator]
static ALLOC: CountingAllocator = CountingAllocator;

fn fixed_models() -> Vec<Model> {
    vec![
        random_tree(
            31,
            &RandomTreeOptions {
                joints: 9,
                prismatic_probability: 0.3,
                ..Default::default()
            },
        ),
        humanoid_tree(32),
        Biped11Params::servo_robot().build().unwrap(),
    ]
}

fn floating_model() -> Model {
    random_tree(
        33,
        &RandomTreeOptions {
            joints: 10,
            free_flyer: true,
            ..Default::default()
        },
    )
}

/// The model without its drives.
fn without_drives(m: &Model) -> Model {
    let mut b = m.to_builder();
    for j in b.joints.iter_mut() {
        j.drive = JointDrive::none();
    }
    b.build().unwrap()
}

/// The model with only the friction of its drives (no armature).
fn friction_only(m: &Model) -> Model {
    let mut b = m.to_builder();
    for j in b.joints.iter_mut() {
        j.drive.armature = 0.0;
    }
    b.build().unwrap()
}

/// Armature is a constant diagonal: `D_with − D_without = diag(Jₐ)` and `τ_with − τ_without = Jₐ q̈`, for
/// fixed and floating bases (free-flyer DOFs have no armature).
#[test]
fn armature_adds_a_diagonal_to_d_and_ja_qdd_to_rnea() {
    let mut rng = SplitMix64::new(1);
    let mut models: Vec<Model> = fixed_models()
        .iter()
        .map(|m| with_random_drives(m, 7))
        .collect();
    models.push(with_random_drives(&floating_model(), 8));
    for m in &models {
        let bare = without_drives(m);
        let nv = m.nv();
        let ja = DVector::from_column_slice(m.armature());
        assert!(ja.iter().any(|&x| x > 0.0), "{}", m.name());
        if m.has_free_flyer() {
            assert!(ja.rows(0, 6).iter().all(|&x| x == 0.0));
        }
        let (mut d1, mut d0) = (Data::new(m), Data::new(&bare));
        for _ in 0..5 {
            let q = random_configuration(m, &mut rng);
            let v = random_vector(nv, 2.0, &mut rng);
            let a = random_vector(nv, 3.0, &mut rng);
            let dm = crba(m, &mut d1, &q).unwrap() - crba(&bare, &mut d0, &q).unwrap();
            let diag = DMatrix::from_diagonal(&ja);
            assert_close!(dm, diag, tol::MACHINE.scaled(1.0), "{}", m.name());
            let t1 = rnea(m, &mut d1, &q, &v, &a).unwrap().clone();
            let t0 = rnea(&bare, &mut d0, &q, &v, &a).unwrap().clone();
            let ja_a = ja.component_mul(&DVector::from_column_slice(&a));
            assert_close!(&t1 - &t0, ja_a, tol::MACHINE.scaled(t1.amax()));
            // Gravity and nonlinear effects do not see the armature (q̈ = 0).
            assert_eq!(
                gravity_torques(m, &mut d1, &q).unwrap().clone(),
                gravity_torques(&bare, &mut d0, &q).unwrap().clone()
            );
            let n1 = nonlinear_effects(m, &mut d1, &q, &v).unwrap().clone();
            let n0 = nonlinear_effects(&bare, &mut d0, &q, &v).unwrap().clone();
            assert_close!(n1, n0, tol::MACHINE.scaled(n0.amax()));
        }
    }
}

/// A model whose drives have friction but no armature computes the plain algorithms bit for bit as the
/// model without drives: friction enters only through the `_with_friction` functions.
#[test]
fn friction_alone_leaves_the_rigid_body_algorithms_bit_identical() {
    let mut rng = SplitMix64::new(2);
    for base in fixed_models() {
        let m = friction_only(&with_random_drives(&base, 9));
        assert!(m.has_drives() && m.armature().iter().all(|&x| x == 0.0));
        let bare = without_drives(&m);
        let nv = m.nv();
        let (mut d1, mut d0) = (Data::new(&m), Data::new(&bare));
        for _ in 0..3 {
            let q = random_configuration(&m, &mut rng);
            let v = random_vector(nv, 2.0, &mut rng);
            let a = random_vector(nv, 3.0, &mut rng);
            assert_eq!(
                crba(&m, &mut d1, &q).unwrap(),
                crba(&bare, &mut d0, &q).unwrap()
            );
            assert_eq!(
                rnea(&m, &mut d1, &q, &v, &a).unwrap(),
                rnea(&bare, &mut d0, &q, &v, &a).unwrap()
            );
            assert_eq!(
                aba(&m, &mut d1, &q, &v, &a).unwrap(),
                aba(&bare, &mut d0, &q, &v, &a).unwrap()
            );
            assert_eq!(
                kinetic_energy(&m, &mut d1, &q, &v).unwrap(),
                kinetic_energy(&bare, &mut d0, &q, &v).unwrap()
            );
        }
    }
}

/// The friction torques are `B q̇ + T_c σ(q̇)` entry by entry, `rnea_with_friction = rnea + them` (sign
/// law, `sign(0) = 0`), and `aba_with_friction` inverts `rnea + friction(tanh)` (smooth law).
#[test]
fn friction_torques_and_their_inverse_dynamics() {
    let mut rng = SplitMix64::new(3);
    for base in fixed_models() {
        let m = with_random_drives(&base, 10);
        let nv = m.nv();
        let mut d = Data::new(&m);
        for trial in 0..4 {
            let q = random_configuration(&m, &mut rng);
            let mut v = random_vector(nv, 2.0, &mut rng);
            if trial == 0 {
                v[0] = 0.0; // at rest: the centre of the Coulomb set
                v[1] = -0.0;
            }
            let a = random_vector(nv, 3.0, &mut rng);
            let f = friction_torques(&m, &mut d, &v, CoulombModel::SetValued)
                .unwrap()
                .clone();
            for k in 0..nv {
                let s = if v[k] > 0.0 {
                    1.0
                } else if v[k] < 0.0 {
                    -1.0
                } else {
                    0.0
                };
                let expect = m.damping()[k] * v[k] + m.friction()[k] * s;
                assert_eq!(f[k], expect);
                // Friction only dissipates.
                assert!(f[k] * v[k] >= 0.0);
            }
            let plain = rnea(&m, &mut d, &q, &v, &a).unwrap().clone();
            let with = rnea_with_friction(&m, &mut d, &q, &v, &a).unwrap().clone();
            assert_close!(with, &plain + &f, tol::MACHINE.scaled(with.amax()));
            assert_eq!(d.friction_torque, f);
            // Smooth law: aba_with_friction(rnea + f_tanh) = a.
            let eps = 0.05;
            let ft = friction_torques(&m, &mut d, &v, CoulombModel::Smooth { epsilon: eps })
                .unwrap()
                .clone();
            for k in 0..nv {
                let expect = m.damping()[k] * v[k] + m.friction()[k] * (v[k] / eps).tanh();
                assert_close!(ft[k], expect, tol::MACHINE);
            }
            let tau: Vec<f64> = (&plain + &ft).iter().copied().collect();
            let ddq = aba_with_friction(&m, &mut d, &q, &v, &tau, eps)
                .unwrap()
                .clone();
            assert_close!(ddq, a, tol::ALGORITHM.scaled(3.0), "{}", m.name());
        }
    }
}

/// Central difference of `f` along the state velocity `(q̇, q̈)` of a fixed-base model.
fn energy_rate(m: &Model, d: &mut Data, q: &[f64], v: &[f64], ddq: &[f64], h: f64) -> f64 {
    let mut step = |s: f64| {
        let qs: Vec<f64> = q.iter().zip(v).map(|(x, y)| x + s * y).collect();
        let vs: Vec<f64> = v.iter().zip(ddq).map(|(x, y)| x + s * y).collect();
        mechanical_energy(m, d, &qs, &vs).unwrap()
    };
    (step(h) - step(-h)) / (2.0 * h)
}

/// Power balance, by finite differences of the energy (armature included in it): along forward dynamics,
/// `d(K + P)/dt = q̇ᵀ τ` without friction (energy conserved at `τ = 0`) and `q̇ᵀ (τ − τ_f)` with it, so
/// friction takes exactly `q̇ᵀ τ_f ≥ 0` out. Checks the armature of ABA against that of the energy, an
/// independent route (a wrong armature in either breaks the balance).
#[test]
fn forward_dynamics_power_balance_with_armature_and_friction() {
    let mut rng = SplitMix64::new(4);
    for base in fixed_models() {
        let m = with_random_drives(&base, 11);
        let nv = m.nv();
        let mut d = Data::new(&m);
        for _ in 0..4 {
            let q = random_configuration(&m, &mut rng);
            let v = random_vector(nv, 1.5, &mut rng);
            let tau = random_vector(nv, 0.5, &mut rng);
            let h = 1e-6;
            // Without friction: d(K + P)/dt = q̇ᵀ τ.
            let ddq: Vec<f64> = aba(&m, &mut d, &q, &v, &tau)
                .unwrap()
                .iter()
                .copied()
                .collect();
            let rate = energy_rate(&m, &mut d, &q, &v, &ddq, h);
            let power: f64 = v.iter().zip(&tau).map(|(a, b)| a * b).sum();
            let scale = ddq.iter().chain(&v).fold(1.0f64, |s, x| s.max(x.abs()));
            assert_close!(rate, power, tol::FD.scaled(scale), "{} rate", m.name());
            // Free motion conserves energy.
            let zero = vec![0.0; nv];
            let ddq0: Vec<f64> = aba(&m, &mut d, &q, &v, &zero)
                .unwrap()
                .iter()
                .copied()
                .collect();
            let rate0 = energy_rate(&m, &mut d, &q, &v, &ddq0, h);
            assert_close!(rate0, 0.0, tol::FD.scaled(scale), "{} free", m.name());
            // With friction: the loss is q̇ᵀ τ_f ≥ 0.
            let ddqf: Vec<f64> = aba_with_friction(&m, &mut d, &q, &v, &zero, 0.02)
                .unwrap()
                .iter()
                .copied()
                .collect();
            let loss: f64 = v
                .iter()
                .zip(d.friction_torque.iter())
                .map(|(a, b)| a * b)
                .sum();
            assert!(loss > 0.0);
            let ratef = energy_rate(&m, &mut d, &q, &v, &ddqf, h);
            assert_close!(ratef, -loss, tol::FD.scaled(scale), "{} friction", m.name());
        }
    }
}

/// A free swing of the servo robot with friction loses energy at every step and comes to rest; without
/// friction it keeps its energy (semi-implicit Euler is not exactly conservative: to its O(h) drift).
#[test]
fn friction_dissipates_energy_in_a_simulated_swing() {
    let m = Biped11Params::servo_robot().build().unwrap();
    let nv = m.nv();
    let mut d = Data::new(&m);
    let simulate = |m: &Model, d: &mut Data, with_friction: bool| {
        let mut q = m.neutral();
        q[2] = 0.6; // left hip pitch raised: the leg swings under gravity
        let mut v = vec![0.0; nv];
        let zero = vec![0.0; nv];
        let h = 2e-4;
        let e0 = mechanical_energy(m, d, &q, &v).unwrap();
        let mut energies = vec![e0];
        for step in 0..10_000 {
            let ddq: Vec<f64> = if with_friction {
                aba_with_friction(m, d, &q, &v, &zero, 0.01).unwrap()
            } else {
                aba(m, d, &q, &v, &zero).unwrap()
            }
            .iter()
            .copied()
            .collect();
            for k in 0..nv {
                v[k] += h * ddq[k];
                q[k] += h * v[k];
            }
            if step % 50 == 49 {
                energies.push(mechanical_energy(m, d, &q, &v).unwrap());
            }
        }
        (energies, v)
    };
    let (e, v) = simulate(&m, &mut d, true);
    for w in e.windows(2) {
        assert!(w[1] <= w[0] + 1e-12, "energy rose: {} → {}", w[0], w[1]);
    }
    assert!(e[0] - e[e.len() - 1] > 1e-3, "{e:?}");
    assert!(v.iter().all(|x| x.abs() < 0.05), "not at rest: {v:?}");
    // The same robot, armature kept, friction removed.
    let mut b = m.to_builder();
    for j in b.joints.iter_mut() {
        j.drive.damping = 0.0;
        j.drive.friction = 0.0;
    }
    let m0 = b.build().unwrap();
    let (e0, _) = simulate(&m0, &mut d, false);
    let spread = e0.iter().fold(0.0f64, |s, x| s.max((x - e0[0]).abs()));
    assert!(spread < 0.02 * (e[0] - e[e.len() - 1]), "{spread}");
}

#[test]
fn from_motor_and_joint_side_limits() {
    // RTB Puma560 joint 2: Jm = 2e-4, G = 107.815, B = 8.17e-4, Tc = 0.126.
    let d = JointDrive::from_motor(2e-4, 107.815, 8.17e-4, 0.126).with_motor_limits(300.0, 0.5);
    assert_close!(d.armature, 107.815f64.powi(2) * 2e-4, tol::MACHINE);
    assert_close!(d.damping, 107.815f64.powi(2) * 8.17e-4, tol::MACHINE);
    assert_close!(d.friction, 107.815 * 0.126, tol::MACHINE);
    assert_close!(d.joint_velocity_limit(), 300.0 / 107.815, tol::MACHINE);
    assert_close!(d.joint_effort_limit(), 0.5 * 107.815, tol::MACHINE);
    assert!(JointDrive::none().is_none() && JointDrive::default().is_none());
    assert_eq!(JointDrive::none().joint_velocity_limit(), f64::INFINITY);
    // The servo preset: the motor limits give back the servo's joint limits.
    assert_close!(SERVO_DRIVE.joint_velocity_limit(), 5.2, tol::MACHINE);
    assert_close!(SERVO_DRIVE.joint_effort_limit(), 1.5, tol::MACHINE);
    let m = Biped11Params::servo_robot().build().unwrap();
    assert!(m.joints()[1..].iter().all(|j| j.drive == SERVO_DRIVE));
    assert!(m.armature().iter().all(|&x| x == SERVO_DRIVE.armature));
    // The human has no drives: biped11 unchanged.
    assert!(!bipedyn_core::model::biped11::biped11().has_drives());
}

#[test]
fn dh_rows_carry_their_drives() {
    let drive = JointDrive::new(0.3, 0.1, 0.05);
    let rows = [
        DhRow::revolute("a", 0.3, 0.2, 0.1, 0.0).with_drive(drive),
        DhRow::prismatic("b", -0.4, 0.1, 0.2, 0.5),
    ];
    let m =
        bipedyn_core::model::dh::chain_model("dh", DhConvention::Standard, SE3::identity(), &rows)
            .unwrap();
    assert_eq!(m.joints()[1].drive, drive);
    assert!(m.joints()[2].drive.is_none());
    assert_eq!(m.armature(), &[0.3, 0.0]);
    assert_eq!(m.damping(), &[0.1, 0.0]);
    assert_eq!(m.friction(), &[0.05, 0.0]);
}

#[test]
fn bad_drives_are_typed_errors_naming_the_field() {
    let param = |r: Result<Model>| match r {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    let spec = |drive: JointDrive| {
        let mut b = ModelBuilder::new("m", "base", Inertia::zero());
        b.add_joint(
            JointSpec::revolute("j", 0, SE3::identity(), math::Vector3::z())
                .with_link("l", Inertia::point_mass(1.0, math::Vector3::x()))
                .with_drive(drive),
        );
        b.build()
    };
    let d = JointDrive::none;
    for (drive, field) in [
        (
            JointDrive {
                armature: -1.0,
                ..d()
            },
            "j.drive.armature",
        ),
        (
            JointDrive {
                armature: f64::NAN,
                ..d()
            },
            "j.drive.armature",
        ),
        (
            JointDrive {
                armature: 1e12,
                ..d()
            },
            "j.drive.armature",
        ),
        (
            JointDrive {
                damping: -0.1,
                ..d()
            },
            "j.drive.damping",
        ),
        (
            JointDrive {
                friction: f64::INFINITY,
                ..d()
            },
            "j.drive.friction",
        ),
        (
            JointDrive {
                gear_ratio: 0.0,
                ..d()
            },
            "j.drive.gear_ratio",
        ),
        (
            JointDrive {
                gear_ratio: -3.0,
                ..d()
            },
            "j.drive.gear_ratio",
        ),
        (
            JointDrive {
                motor_velocity_limit: 0.0,
                ..d()
            },
            "j.drive.motor_velocity_limit",
        ),
        (
            JointDrive {
                motor_effort_limit: f64::NAN,
                ..d()
            },
            "j.drive.motor_effort_limit",
        ),
    ] {
        assert_eq!(param(spec(drive)), field);
    }
    spec(JointDrive::new(0.1, 0.2, 0.3)).unwrap();
    // No drive on a free-flyer.
    let mut b = ModelBuilder::new("m", "world", Inertia::zero());
    b.add_joint(JointSpec {
        kind: JointKind::FreeFlyer,
        ..JointSpec::revolute("ff", 0, SE3::identity(), math::Vector3::z())
            .with_drive(JointDrive::new(0.1, 0.0, 0.0))
    });
    assert!(matches!(b.build(), Err(Error::InvalidModel { .. })));
    // The preset's drive is validated with its parameters.
    let p = Biped11Params {
        drive: JointDrive {
            damping: -1.0,
            ..d()
        },
        ..Biped11Params::servo_robot()
    };
    assert_eq!(param(p.build()), "Biped11Params.drive.damping");
    // Bad ε of the smooth Coulomb law.
    let m = Biped11Params::servo_robot().build().unwrap();
    let mut data = Data::new(&m);
    let (q, v) = (m.neutral(), vec![0.1; m.nv()]);
    for eps in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        match aba_with_friction(&m, &mut data, &q, &v, &v, eps) {
            Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "epsilon"),
            other => panic!("{other:?}"),
        }
        assert!(
            friction_torques(&m, &mut data, &v, CoulombModel::Smooth { epsilon: eps }).is_err()
        );
    }
    assert!(rnea_with_friction(&m, &mut data, &q, &v[1..], &v).is_err());
    assert!(friction_torques(&m, &mut data, &[f64::NAN; 11], CoulombModel::SetValued).is_err());
}

#[test]
fn friction_dynamics_do_not_allocate() {
    let m = Biped11Params::servo_robot().build().unwrap();
    let mut d = Data::new(&m);
    let (q, v) = (m.neutral(), vec![0.3; m.nv()]);
    let (n, _) = count_allocations(|| {
        for _ in 0..10 {
            aba_with_friction(&m, &mut d, &q, &v, &v, 0.01).unwrap();
            rnea_with_friction(&m, &mut d, &q, &v, &v).unwrap();
            friction_torques(&m, &mut d, &v, CoulombModel::SetValued).unwrap();
            crba(&m, &mut d, &q).unwrap();
            kinetic_energy(&m, &mut d, &q, &v).unwrap();
        }
    });
    assert_eq!(n, 0);
}

#[cfg(feature = "urdf")]
#[test]
fn urdf_reads_and_writes_damping_and_friction() {
    let text = r#"<robot name="r">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="3"/><dynamics damping="0.7" friction="0.25"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/></joint>
</robot>"#;
    let m = urdf::from_str(text, &urdf::UrdfOptions::default()).unwrap();
    assert_eq!(m.damping(), &[0.7, 0.0]);
    assert_eq!(m.friction(), &[0.25, 0.0]);
    assert_eq!(m.armature(), &[0.0, 0.0]);
    let out = urdf::to_string(&m).unwrap();
    assert_eq!(out.matches("<dynamics").count(), 1, "{out}");
    assert!(
        out.contains(r#"<dynamics damping="0.7" friction="0.25"/>"#),
        "{out}"
    );
    let back = urdf::from_str(&out, &urdf::UrdfOptions::default()).unwrap();
    assert_eq!(back.damping(), m.damping());
    assert_eq!(back.friction(), m.friction());
    // Negative values are refused naming the joint and the field.
    let bad = text.replace(r#"damping="0.7""#, r#"damping="-0.7""#);
    match urdf::from_str(&bad, &urdf::UrdfOptions::default()) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "j1.drive.damping"),
        other => panic!("{other:?}"),
    }
}

#[cfg(feature = "serde")]
#[test]
fn drives_survive_serde_and_old_files_read_without_them() {
    let m = with_random_drives(&humanoid_tree(5), 12);
    let json = serde_json::to_string(&m).unwrap();
    let back: Model = serde_json::from_str(&json).unwrap();
    assert_eq!(back, m);
    let p = Biped11Params::servo_robot();
    let text = toml::to_string(&p).unwrap();
    assert_eq!(toml::from_str::<Biped11Params>(&text).unwrap(), p);
    // A drive with only some fields, and a joint spec without one.
    let d: JointDrive = serde_json::from_str(r#"{"armature": 0.5}"#).unwrap();
    assert_eq!(d, JointDrive::new(0.5, 0.0, 0.0));
    let d: JointDrive = serde_json::from_str(r#"{"motor_velocity_limit": "inf"}"#).unwrap();
    assert!(d.is_none());
    assert!(serde_json::from_str::<JointDrive>(r#"{"Jm": 0.5}"#).is_err());
    let mut spec = serde_json::to_value(JointSpec::revolute(
        "j",
        0,
        SE3::identity(),
        math::Vector3::z(),
    ))
    .unwrap();
    spec.as_object_mut().unwrap().remove("drive");
    let s: JointSpec = serde_json::from_value(spec).unwrap();
    assert!(s.drive.is_none());
}

/// `Model::with_drive_terms` (for URDF models, which carry no armature): per-DOF values land on their joints,
/// `None` keeps the current ones, gear ratios stay, and the free-flyer's DOFs take none.
#[test]
fn with_drive_terms_sets_per_dof_values() {
    let m = with_random_drives(&floating_model(), 13);
    let nv = m.nv();
    let ja: Vec<f64> = (0..nv)
        .map(|k| if k < 6 { 0.0 } else { 0.01 * k as f64 })
        .collect();
    let m2 = m.with_drive_terms(Some(&ja), None, None).unwrap();
    assert_eq!(m2.armature(), ja.as_slice());
    assert_eq!(m2.damping(), m.damping());
    assert_eq!(m2.friction(), m.friction());
    for (a, b) in m.joints().iter().zip(m2.joints()) {
        assert_eq!(a.drive.gear_ratio, b.drive.gear_ratio);
    }
    let mut bad = ja.clone();
    bad[2] = 0.5; // a free-flyer DOF
    assert!(matches!(
        m.with_drive_terms(Some(&bad), None, None),
        Err(Error::InvalidModel { .. })
    ));
    assert!(matches!(
        m.with_drive_terms(None, Some(&ja[1..]), None),
        Err(Error::SizeMismatch { .. })
    ));
    let mut neg = ja.clone();
    neg[7] = -1.0;
    match m.with_drive_terms(None, None, Some(&neg)) {
        Err(Error::InvalidParameter { name, .. }) => {
            assert!(name.ends_with(".drive.friction"), "{name}")
        }
        other => panic!("{other:?}"),
    }
}
