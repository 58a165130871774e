//! Models and parameter sets to and from JSON and TOML (feature `serde`): exact round trips, infinite limits,
//! and re-validation on reading.
// f64 tolerances throughout: with the feature `f32` the check is tests/f32_check.rs.
#![cfg(not(feature = "f32"))]

mod urdf_models;

use bipedyn_core::math::Vector3;
use bipedyn_core::{FrameKind, Inertia, JointSpec, ModelBuilder, SE3};

/// `Model::to_builder` reproduces the model, user frames of every kind included (serialisation relies on it).
#[test]
fn to_builder_keeps_user_frames_of_every_kind() {
    let mut b = ModelBuilder::new("frames", "base", Inertia::zero());
    b.add_joint(JointSpec::revolute("j", 0, SE3::identity(), Vector3::z()));
    // A tilted axis: normalised once by the builder, then kept as it is.
    b.add_joint(JointSpec::prismatic(
        "k",
        1,
        SE3::rot_x(0.3),
        Vector3::new(0.3, -1.1, 0.7),
    ));
    for (name, kind) in [
        ("a_fixed", FrameKind::Fixed),
        ("a_op", FrameKind::Operational),
        ("a_body", FrameKind::Body),
        ("a_joint", FrameKind::Joint),
    ] {
        b.add_frame(name, 1, SE3::trans_x(0.25), kind);
    }
    let m = b.build().unwrap();
    let again = m.to_builder();
    assert_eq!(again.frames, b.frames);
    assert_eq!(again.build().unwrap(), m);
    assert_eq!(again.build().unwrap().to_builder(), again);
}

#[cfg(feature = "serde")]
mod with_serde {
    use super::urdf_models::{free_flyer_model, tree_model};
    use bipedyn_core::model::biped11::{biped11, Biped11Params};
    use bipedyn_core::model::dh::DhRow;
    use bipedyn_core::{Error, Inertia, JointLimits, Model, ModelBuilder};

    fn models() -> Vec<Model> {
        let mut v = vec![
            tree_model(true),
            tree_model(false),
            free_flyer_model(),
            biped11(),
        ];
        v.push(Biped11Params::servo_robot().build().unwrap());
        v.push(
            tree_model(true)
                .with_gravity(bipedyn_core::math::Vector3::new(0.1, 0.0, -9.7))
                .unwrap(),
        );
        v
    }

    #[test]
    fn model_json_round_trip_is_exact() {
        for m in models() {
            let text = serde_json::to_string_pretty(&m).unwrap();
            let back: Model = serde_json::from_str(&text).unwrap();
            assert_eq!(back, m, "{}", m.name());
        }
    }

    #[test]
    fn model_toml_round_trip_is_exact() {
        for m in models() {
            let text = toml::to_string(&m).unwrap();
            let back: Model = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
            assert_eq!(back, m, "{}", m.name());
        }
    }

    #[cfg(feature = "urdf")]
    #[test]
    fn urdf_imported_model_round_trips() {
        // Merged fixed links are Body frames added by the importer: they must survive too.
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mixed.urdf");
        let m = bipedyn_core::urdf::from_file(path, &Default::default()).unwrap();
        let json: Model = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        let toml_back: Model = toml::from_str(&toml::to_string(&m).unwrap()).unwrap();
        assert_eq!(json, m);
        assert_eq!(toml_back, m);
        assert!(json.frame_id("sole").is_ok());
    }

    #[test]
    fn infinite_limits_encoding() {
        let inf = f64::INFINITY;
        let l = JointLimits {
            lower: -inf,
            upper: 1.5,
            velocity: inf,
            effort: 2.0,
        };
        let json = serde_json::to_string(&l).unwrap();
        assert_eq!(
            json,
            r#"{"lower":"-inf","upper":1.5,"velocity":"inf","effort":2.0}"#
        );
        assert_eq!(serde_json::from_str::<JointLimits>(&json).unwrap(), l);
        let t = toml::to_string(&l).unwrap();
        assert!(t.contains("lower = \"-inf\""), "{t}");
        assert_eq!(toml::from_str::<JointLimits>(&t).unwrap(), l);
        // TOML's native infinities, other spellings, integers and omitted fields are read too.
        let native: JointLimits =
            toml::from_str("lower = -inf\nupper = 2\nvelocity = +inf\n").unwrap();
        assert_eq!(
            native,
            JointLimits {
                lower: -inf,
                upper: 2.0,
                velocity: inf,
                effort: inf
            }
        );
        let spelled: JointLimits =
            serde_json::from_str(r#"{"lower": "-Infinity", "upper": "+inf"}"#).unwrap();
        assert_eq!(spelled, JointLimits::unlimited());
        assert_eq!(
            serde_json::from_str::<JointLimits>("{}").unwrap(),
            JointLimits::unlimited()
        );
        assert_eq!(
            toml::from_str::<JointLimits>("").unwrap(),
            JointLimits::unlimited()
        );
        // Anything else is an error.
        assert!(serde_json::from_str::<JointLimits>(r#"{"lower": "big"}"#).is_err());
        assert!(serde_json::from_str::<JointLimits>(r#"{"lower": null}"#).is_err());
    }

    #[test]
    fn reading_a_model_revalidates_it() {
        let m = tree_model(true);
        let mut v: serde_json::Value = serde_json::to_value(&m).unwrap();
        v["joints"][2]["inertia"]["mass"] = serde_json::json!(-1.0);
        let link = v["joints"][2]["link"].as_str().unwrap().to_string();
        let err = serde_json::from_value::<Model>(v.clone())
            .unwrap_err()
            .to_string();
        // The same message as the builder gives.
        let b: ModelBuilder = serde_json::from_value(v).unwrap();
        let expected = b.build().unwrap_err();
        assert!(matches!(expected, Error::InvalidInertia { ref body, .. } if *body == link));
        assert!(err.contains(&expected.to_string()), "{err:?} vs {expected}");

        // Structural errors too: a parent that does not precede its child.
        let mut v = serde_json::to_value(&m).unwrap();
        v["joints"][0]["parent"] = serde_json::json!(5);
        let err = serde_json::from_value::<Model>(v).unwrap_err().to_string();
        assert!(err.contains("does not precede"), "{err}");

        // And in TOML.
        let mut b = m.to_builder();
        b.root_inertia = Inertia {
            mass: -3.0,
            ..b.root_inertia
        };
        let text = toml::to_string(&b).unwrap();
        let err = toml::from_str::<Model>(&text).unwrap_err().to_string();
        assert!(err.contains("invalid inertia of body 'torso'"), "{err}");
    }

    #[test]
    fn biped11_parameters_round_trip_json_and_toml() {
        for p in [
            Biped11Params::default(),
            Biped11Params::human(1.62, 55.0),
            Biped11Params::servo_robot(),
        ] {
            let json: Biped11Params =
                serde_json::from_str(&serde_json::to_string_pretty(&p).unwrap()).unwrap();
            assert_eq!(json, p);
            let text = toml::to_string(&p).unwrap();
            let t: Biped11Params = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
            assert_eq!(t, p);
            assert_eq!(t.build().unwrap(), p.build().unwrap());
        }
    }

    #[test]
    fn dh_rows_round_trip() {
        let rows = Biped11Params::default().left_leg_rows();
        let json: Vec<DhRow> =
            serde_json::from_str(&serde_json::to_string(&rows).unwrap()).unwrap();
        assert_eq!(json, rows);
        #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
        struct Table {
            rows: Vec<DhRow>,
        }
        let table = Table {
            rows: rows.to_vec(),
        };
        let t: Table = toml::from_str(&toml::to_string(&table).unwrap()).unwrap();
        assert_eq!(t, table);
    }
}
