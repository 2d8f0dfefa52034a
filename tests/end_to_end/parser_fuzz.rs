//! Property-based fuzzing of the study and model readers: random documents built from the
//! format's own key names, random edits of valid study files (as text, byte by byte, and as
//! JSON, leaf by leaf), and random `--set` overrides. The property is that each input is either
//! accepted or refused with an error: never a panic (which proptest reports as a failure).
//!
//! Validation of the physical values (`ModelParams::validate`, which builds the mesh) is
//! reached too, for the first run of each accepted study and for each accepted override: the
//! solver's limits are checked before it allocates, so a random value is refused cheaply. The
//! case counts are bounded so that the file takes seconds; the expansion sizes are bounded by
//! the generated numbers (at most a few values per sweep node, or more than the run limit).

use proptest::prelude::*;
use serde_json::{Map, Value, json};
use trackdyn_solver::ModelParams;
use trackdyn_study::{Study, StudySpec, model_file, path, strict_json};

const KEYS: &[&str] = &[
    "name",
    "model",
    "sweep",
    "parameter",
    "values",
    "range",
    "linspace",
    "logspace",
    "grid",
    "zip",
    "start",
    "stop",
    "step",
    "num",
    "outputs",
    "description",
    "track",
    "train",
    "speed",
    "length",
    "rail",
    "pads",
    "stiffness",
    "spacing",
    "vehicles",
    "type",
    "load",
    "solver",
    "output",
    "mesh",
    "slab",
    "ends",
    "kind",
];

fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        prop::sample::select(vec![0.0, -0.0, -1.0, 1e-300, 1e300, 0.5, 37.0, 4.8, 1.177e8, -2.5e-5])
            .prop_map(|x| json!(x)),
        prop::sample::select(vec![0i64, 1, 2, 3, 7, -1, 10_000_001, i64::MAX, i64::MIN]).prop_map(Value::from),
        "[a-z._*\\[\\]0-9/]{0,14}".prop_map(Value::from),
        prop::sample::select(vec![
            "train.speed",
            "track.pads.stiffness",
            "train.vehicles[0].load",
            "track.length",
            "x"
        ])
        .prop_map(Value::from),
    ]
}

fn document() -> impl Strategy<Value = Value> {
    leaf().prop_recursive(5, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::btree_map(prop::sample::select(KEYS), inner, 0..6)
                .prop_map(|m| Value::Object(m.into_iter().map(|(k, v)| (k.to_string(), v)).collect::<Map<_, _>>())),
        ]
    })
}

fn model() -> Value {
    json!({
        "track": {"length": 6.0,
                  "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                  "pads": {"stiffness": 1.177e8, "spacing": 0.6}},
        "train": {"speed": 40.0, "vehicles": [{"type": "moving_force", "load": 1.0e5}]}
    })
}

fn valid_study() -> Value {
    json!({
        "name": "fuzz", "model": model(), "outputs": ["impact_factor", "wheel_*"],
        "sweep": {"grid": [
            {"parameter": "train.speed", "range": {"start": 10, "stop": 30, "step": 10}},
            {"zip": [{"parameter": "track.pads.stiffness", "linspace": {"start": 1e8, "stop": 2e8, "num": 2}},
                     {"parameter": "track.pads.spacing", "values": [0.6, 0.65]}]}]}
    })
}

/// Check and expand a study document: accepted or refused, whichever.
fn study_of(v: &Value) {
    if let Ok(spec) = serde_json::from_value::<StudySpec>(v.clone()) {
        let base = if spec.model.is_object() { spec.model.clone() } else { model() };
        if let Ok(study) = Study::from_spec(spec, &base)
            && let Some(run) = study.runs.first()
        {
            let _ = run.params.validate();
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_documents_are_accepted_or_refused(doc in document()) {
        study_of(&doc);
        let _ = ModelParams::from_json_value(&doc);
        let mut study = valid_study();
        study["sweep"] = doc.clone();
        study_of(&study);
        let mut m = model();
        m["train"] = doc;
        let _ = ModelParams::from_json_value(&m);
    }

    #[test]
    fn valid_studies_with_one_leaf_replaced_are_accepted_or_refused(k in any::<prop::sample::Index>(), val in document()) {
        let mut v = valid_study();
        let leaves = path::leaf_paths(&v);
        let p = &leaves[k.index(leaves.len())];
        let reference = v.clone();
        path::set(&mut v, &reference, p, val).unwrap();
        study_of(&v);
    }

    #[test]
    fn edited_study_text_is_accepted_or_refused(edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..6)) {
        let mut bytes = serde_json::to_vec_pretty(&valid_study()).unwrap();
        for (at, b, op) in edits {
            let i = at.index(bytes.len());
            match op {
                0 => bytes[i] = b,
                1 => bytes.insert(i, b),
                _ => { bytes.remove(i); }
            }
        }
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("study.json");
        std::fs::write(&file, &bytes).unwrap();
        let _ = Study::load(&file);
        let _ = model_file::model_value(&file);
        if let Ok(text) = std::str::from_utf8(&bytes) {
            let _ = strict_json::from_str(text);
            let _ = ModelParams::from_json_str(text);
        }
    }

    #[test]
    fn random_overrides_are_accepted_or_refused(p in "[a-z._\\[\\]0-9]{0,24}", val in "[-+0-9.eEa-z\"\\[\\]{}:,]{0,12}") {
        let mut v = model();
        let _ = model_file::apply_overrides(&mut v, &[format!("{p}={val}")]);
        let _ = model_file::apply_overrides(&mut v, &[format!("train.speed={val}")]);
        if let Ok(m) = ModelParams::from_json_value(&v) {
            let _ = m.validate();
        }
    }
}
