//! The report's resonance estimate (eq. 5–7) as vertical markers on a speed axis.
//!
//! The estimate needs the model (rail EI and mass, pad stiffness and spacing, wheel mass). It
//! comes, in this order, from:
//! 1. `--model FILE` (a model or study file, as for `trackdyn resonance`);
//! 2. the Parquet file's key-value metadata: `trackdyn.study` (the study JSON that
//!    `trackdyn run` stores; its `model` object is the base model) or `trackdyn.model` (a model
//!    JSON, as `simulate --history` stores).
//!
//! When the series are grouped by a model parameter (`--group track.pads.stiffness`), the
//! group's value is set on the base model first, so each group gets its own speeds; identical
//! speeds are drawn once.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, bail};
use serde_json::Value;
use trackdyn_solver::ModelParams;
use trackdyn_solver::resonance::Resonance;
use trackdyn_study::model_file;

use super::figure::Marker;
use super::units::Shown;
use trackdyn_study::columns::format_number;

/// Metadata keys searched for the model, in order.
pub const METADATA_KEYS: [&str; 2] = ["trackdyn.study", "trackdyn.model"];

/// The base model JSON stored in a file's metadata, with the key it came from; `Ok(None)` when
/// no key is there.
pub fn model_from_metadata(meta: &BTreeMap<String, String>) -> anyhow::Result<Option<(Value, &'static str)>> {
    for key in METADATA_KEYS {
        let Some(text) = meta.get(key) else { continue };
        let v: Value = serde_json::from_str(text).with_context(|| format!("metadata `{key}` is not valid JSON"))?;
        if v.get("track").is_some() || v.get("train").is_some() {
            return Ok(Some((v, key)));
        }
        match v.get("model") {
            Some(Value::Object(_)) => return Ok(Some((v["model"].clone(), key))),
            Some(Value::String(p)) => {
                bail!(
                    "metadata `{key}` names its model by the path `{p}`, which cannot be resolved from the results file"
                )
            }
            _ => bail!("metadata `{key}` holds neither a model nor a study with a `model` object"),
        }
    }
    Ok(None)
}

/// The model JSON of a model or study file given with `--model`.
pub fn model_from_file(path: &Path) -> anyhow::Result<Value> {
    Ok(model_file::model_value(path)?)
}

/// The estimate for `model` with `sets` (`PATH=VALUE`) applied; `None` for a track without
/// pads.
pub fn estimate(model: &Value, sets: &[String]) -> anyhow::Result<Option<Resonance>> {
    let mut v = model.clone();
    model_file::apply_overrides(&mut v, sets)?;
    let m = ModelParams::from_json_value(&v)?.validate()?;
    Ok(m.resonance())
}

/// Markers for V_res = n·L_spr·f (n = 1, 2, 3) of each estimate, at the speed shown on the
/// axis (`shown`: m/s or km/h). Each estimate carries the series its line is drawn in: where
/// the estimates differ, every marker takes the colour of its series; where they are all the
/// same, the lines are grey. Speeds equal within 1e-9 relative are drawn once.
pub fn markers(estimates: &[(Option<usize>, Resonance)], shown: &Shown) -> Vec<Marker> {
    let mut out: Vec<Marker> = Vec::new();
    let distinct = estimates
        .windows(2)
        .any(|w| !same(w[0].1.frequency, w[1].1.frequency) || !same(w[0].1.spacing, w[1].1.spacing));
    for (series, r) in estimates {
        for n in 1..=3 {
            let x = r.speed(n) * shown.factor;
            if out.iter().any(|m| same(m.x, x)) {
                continue;
            }
            let label = format!("n={n}: {} {}", format_number((x * 10.0).round() / 10.0), shown.unit);
            out.push(Marker { x, label, series: if distinct { *series } else { None } });
        }
    }
    out
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed_model() -> Value {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/seed-report/model.json");
        model_from_file(&dir).unwrap()
    }

    #[test]
    fn report_speeds_from_a_study_in_metadata() {
        let study = serde_json::json!({"name": "seed", "model": seed_model(), "sweep": {}});
        let meta = BTreeMap::from([("trackdyn.study".to_string(), study.to_string())]);
        let (model, key) = model_from_metadata(&meta).unwrap().unwrap();
        assert_eq!(key, "trackdyn.study");
        let r = estimate(&model, &[]).unwrap().unwrap();
        let m = markers(&[(None, r.clone())], &Shown { factor: 1.0, unit: "m/s".into() });
        let xs: Vec<f64> = m.iter().map(|m| (m.x * 100.0).round() / 100.0).collect();
        // The report's eq. 5–7 values (the loaded-track frequency met by the pad-passing frequency
        // V/L_spr at the effective spacings n·L_spr, as `trackdyn resonance` gives them): 37.17,
        // 74.33, 111.50 m/s.
        assert_eq!(xs, [37.17, 74.33, 111.5]);
        assert_eq!(m[0].label, "n=1: 37.2 m/s");
        // In km/h (1 m/s = 3.6 km/h): 37.17 m/s is 133.8 km/h.
        let kmh = markers(&[(None, r)], &Shown { factor: 3.6, unit: "km/h".into() });
        assert_eq!(kmh[0].label, "n=1: 133.8 km/h");
    }

    #[test]
    fn groups_by_a_model_parameter_get_their_own_speeds() {
        let base = seed_model();
        let a = estimate(&base, &["track.pads.stiffness=1.177e8".into()]).unwrap().unwrap();
        let b = estimate(&base, &["track.pads.stiffness=2e8".into()]).unwrap().unwrap();
        let si = Shown { factor: 1.0, unit: "m/s".into() };
        let same_twice = markers(&[(Some(0), a.clone()), (Some(1), a.clone())], &si);
        assert_eq!(same_twice.len(), 3);
        assert!(same_twice.iter().all(|m| m.series.is_none()), "one estimate: grey lines");
        let m = markers(&[(Some(0), a), (Some(1), b)], &si);
        assert_eq!(m.len(), 6);
        assert_eq!(
            m.iter().map(|m| m.series).collect::<Vec<_>>(),
            [Some(0), Some(0), Some(0), Some(1), Some(1), Some(1)]
        );
    }

    #[test]
    fn metadata_without_model_is_none_and_a_path_is_explained() {
        assert!(model_from_metadata(&BTreeMap::new()).unwrap().is_none());
        let meta = BTreeMap::from([("trackdyn.study".to_string(), r#"{"model": "model.json"}"#.to_string())]);
        let e = model_from_metadata(&meta).unwrap_err().to_string();
        assert!(e.contains("model.json"), "{e}");
    }
}
