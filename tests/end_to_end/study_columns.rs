//! Every result column of `runs.parquet` against the solver's `Results` for the same model,
//! value for value, and every unit against a list written here (not taken from the production
//! code, which would make the check circular).
//!
//! The model exercises every column: a panel slab (pad force, slab deflection) on a damped
//! foundation (foundation load), a sprung mass (sprung acceleration) and a bogie (bogie
//! acceleration, two more wheels), and a contact-force low-pass (the filtered columns).

use std::path::Path;

use arrow_array::{Array, BooleanArray, Float64Array, Int64Array, RecordBatch, StringArray};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde_json::{Value, json};
use trackdyn_solver::{ModelParams, Results, simulate};
use trackdyn_study::runner::Silent;
use trackdyn_study::{RunOptions, Study, StudySpec, run_study};

/// A value the table holds for a result column.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    F(f64),
    I(u64),
    B(bool),
}

/// How a column's value is read from the solver's result type `R`.
type Field<R, V> = fn(&R) -> V;
/// A column: name, unit, field.
type Expected<R, V> = (&'static str, &'static str, Field<R, V>);

/// The result columns the study table must carry, each with its unit and the `Results` field
/// it comes from: the one place to update when a column is renamed. Written out by hand from
/// the field documentation of `Results` (units in brackets there), so a wrong unit or a value
/// put into the wrong column in the production code is caught.
fn expected_columns() -> Vec<Expected<Results, Cell>> {
    use Cell::{B, F, I};
    vec![
        ("impact_factor", "1", |r| F(r.impact_factor)),
        ("rail_deflection_max_m", "m", |r| F(r.rail_deflection_max_m)),
        ("rail_deflection_static_m", "m", |r| F(r.rail_deflection_static_m)),
        ("contact_force_max_n", "N", |r| F(r.contact_force_max_n)),
        ("contact_force_min_n", "N", |r| F(r.contact_force_min_n)),
        ("contact_force_static_n", "N", |r| F(r.contact_force_static_n)),
        ("contact_force_increase", "1", |r| F(r.contact_force_increase)),
        ("contact_force_max_whole_n", "N", |r| F(r.contact_force_max_whole_n)),
        ("contact_force_min_whole_n", "N", |r| F(r.contact_force_min_whole_n)),
        ("contact_force_increase_whole", "1", |r| F(r.contact_force_increase_whole)),
        ("contact_force_max_filtered_n", "N", |r| F(r.contact_force_max_filtered_n)),
        ("contact_force_increase_filtered", "1", |r| F(r.contact_force_increase_filtered)),
        ("loss_of_contact", "1", |r| B(r.loss_of_contact)),
        ("contact_loss_duration_s", "s", |r| F(r.contact_loss_duration_s)),
        ("contact_losses", "1", |r| I(r.contact_losses)),
        ("irregularity_rms_m", "m", |r| F(r.irregularity_rms_m)),
        ("sprung_acceleration_max_m_s2", "m/s^2", |r| F(r.sprung_acceleration_max_m_s2)),
        ("sprung_acceleration_max_whole_m_s2", "m/s^2", |r| F(r.sprung_acceleration_max_whole_m_s2)),
        ("bogie_acceleration_max_m_s2", "m/s^2", |r| F(r.bogie_acceleration_max_m_s2)),
        ("pad_force_max_n", "N", |r| F(r.pad_force_max_n)),
        ("slab_deflection_max_m", "m", |r| F(r.slab_deflection_max_m)),
        ("foundation_load_max_n_m", "N/m", |r| F(r.foundation_load_max_n_m)),
        ("window_start_m", "m", |r| F(r.window_start_m)),
        ("window_end_m", "m", |r| F(r.window_end_m)),
        ("steps", "1", |r| I(r.steps)),
        ("dt_s", "s", |r| F(r.dt_s)),
        ("spectral_radius", "1", |r| F(r.spectral_radius)),
        ("dof", "1", |r| I(r.dof)),
        ("rail_deflection_under_wheel_max_m", "m", |r| F(r.wheel_maxima.rail_deflection_under_wheel_max_m)),
        ("rail_deflection_under_wheel_max_whole_m", "m", |r| F(r.wheel_maxima.rail_deflection_under_wheel_max_whole_m)),
        ("contact_compression_max_m", "m", |r| F(r.wheel_maxima.contact_compression_max_m)),
    ]
}

/// Per-wheel columns `wheel_{j}.NAME`, with unit and field.
fn expected_wheel_columns() -> Vec<Expected<trackdyn_solver::WheelResult, f64>> {
    vec![
        ("contact_force_max_n", "N", |w| w.contact_force_max_n),
        ("contact_force_min_n", "N", |w| w.contact_force_min_n),
        ("contact_force_static_n", "N", |w| w.contact_force_static_n),
        ("contact_force_increase", "1", |w| w.contact_force_increase),
        ("contact_force_max_whole_n", "N", |w| w.contact_force_max_whole_n),
        ("contact_loss_duration_s", "s", |w| w.contact_loss_duration_s),
        ("contact_losses", "1", |w| w.contact_losses as f64),
        ("rail_deflection_under_wheel_max_m", "m", |w| w.maxima.rail_deflection_under_wheel_max_m),
        ("rail_deflection_under_wheel_max_whole_m", "m", |w| w.maxima.rail_deflection_under_wheel_max_whole_m),
        ("contact_compression_max_m", "m", |w| w.maxima.contact_compression_max_m),
    ]
}

/// Per-vehicle columns `vehicle_{i}.NAME` for this test's train (vehicle 0 a sprung mass,
/// vehicle 1 a bogie), with unit and field.
fn expected_vehicle_columns() -> Vec<(usize, &'static str, &'static str, Field<trackdyn_solver::VehicleResult, f64>)> {
    vec![
        (0, "sprung_acceleration_max_m_s2", "m/s^2", |v| v.sprung_acceleration_max_m_s2),
        (0, "sprung_acceleration_max_whole_m_s2", "m/s^2", |v| v.sprung_acceleration_max_whole_m_s2),
        (1, "bogie_acceleration_max_m_s2", "m/s^2", |v| v.bogie_acceleration_max_m_s2),
    ]
}

/// Hertz contact over a cosine dip, so that the contact and irregularity columns are set too.
fn base_model() -> Value {
    json!({
        "track": {"length": 7.2,
                  "rail": {"bending_stiffness": 1.26e7, "mass_per_length": 60.0},
                  "pads": {"stiffness": 1.177e8, "damping": 5.0e4, "spacing": 0.6},
                  "slab": {"bending_stiffness": 3.0e7, "mass_per_length": 1200.0, "panel_length": 2.4},
                  "foundation": {"stiffness": 1.0e8, "damping": 2.0e5},
                  "irregularity": {"kind": "cosine_dip", "depth": 5.0e-4, "length": 1.0, "centre": 3.6}},
        "train": {"speed": 50.0, "contact": {"law": "hertz", "wheel_radius": 0.43}, "vehicles": [
            {"type": "sprung_mass", "load": 99939.375, "sprung_mass": 1520.0, "stiffness": 1.18e6,
             "damping": 3.92e4, "wheel_mass": 1780.0},
            {"type": "bogie", "offset": 3.0, "load": 1.2e5, "mass": 2400.0, "pitch_inertia": 1500.0,
             "wheelbase": 2.5, "primary_stiffness": 1.2e6, "primary_damping": 2.0e4, "wheel_mass": 1800.0}]},
        "output": {"contact_force_lowpass": 100.0}
    })
}

const SPEEDS: [f64; 2] = [45.0, 80.0];

fn read(path: &Path) -> RecordBatch {
    let f = std::fs::File::open(path).expect("open table");
    let r = ParquetRecordBatchReaderBuilder::try_new(f).expect("parquet").build().expect("reader");
    let batches: Vec<RecordBatch> = r.map(|b| b.expect("batch")).collect();
    assert_eq!(batches.len(), 1, "two runs come back as one batch");
    batches[0].clone()
}

/// The table's cell, `None` for null (the table writes NaN as null).
fn cell(t: &RecordBatch, name: &str, row: usize) -> Option<Cell> {
    let c = t.column_by_name(name).unwrap_or_else(|| panic!("the table has no column {name}"));
    if c.is_null(row) {
        return None;
    }
    let any = c.as_any();
    if let Some(a) = any.downcast_ref::<Float64Array>() {
        Some(Cell::F(a.value(row)))
    } else if let Some(a) = any.downcast_ref::<Int64Array>() {
        Some(Cell::I(u64::try_from(a.value(row)).expect("counts are >= 0")))
    } else if let Some(a) = any.downcast_ref::<BooleanArray>() {
        Some(Cell::B(a.value(row)))
    } else {
        panic!("column {name} has unexpected type {}", c.data_type())
    }
}

/// Equal bit for bit (the table stores the f64 as computed), NaN as null.
fn assert_cell(t: &RecordBatch, name: &str, row: usize, want: Cell) {
    let got = cell(t, name, row);
    match want {
        Cell::F(x) if x.is_nan() => assert_eq!(got, None, "{name}, row {row}: NaN must be written as null"),
        Cell::F(x) => match got {
            Some(Cell::F(y)) => assert_eq!(y.to_bits(), x.to_bits(), "{name}, row {row}: table {y:e}, solver {x:e}"),
            other => panic!("{name}, row {row}: table {other:?}, solver {x:e}"),
        },
        _ => assert_eq!(got, Some(want), "{name}, row {row}"),
    }
}

#[test]
fn every_result_column_of_a_study_row_equals_the_solver_result() {
    let spec: StudySpec = serde_json::from_value(json!({
        "name": "columns", "model": base_model(),
        "sweep": {"parameter": "train.speed", "values": SPEEDS}
    }))
    .unwrap();
    let study = Study::from_spec(spec, &base_model()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let opts = RunOptions { jobs: Some(2), ..RunOptions::default() };
    let sum = run_study(&study, dir.path(), &opts, &mut Silent).unwrap();
    assert_eq!((sum.ok, sum.failed), (2, 0));
    let t = read(&sum.table);
    let schema = t.schema();
    let unit = |n: &str| {
        let f = schema.field_with_name(n).unwrap_or_else(|_| panic!("the table has no column {n}"));
        f.metadata().get("unit").cloned()
    };
    let speed = t.column_by_name("train.speed").unwrap().as_any().downcast_ref::<Float64Array>().unwrap().clone();
    let status = t.column_by_name("status").unwrap().as_any().downcast_ref::<StringArray>().unwrap().clone();

    let mut checked = 0;
    for row in 0..t.num_rows() {
        assert_eq!(status.value(row), "ok");
        // The same model built here, not through the study crate's parameter paths.
        let mut v = base_model();
        v["train"]["speed"] = json!(speed.value(row));
        let m = ModelParams::from_json_value(&v).unwrap().validate().unwrap();
        let r = simulate(&m).unwrap().results;
        for (name, u, field) in expected_columns() {
            assert_eq!(unit(name).as_deref(), Some(u), "unit of {name}");
            assert_cell(&t, name, row, field(&r));
            checked += 1;
        }
        assert_eq!(r.wheels.len(), 3, "sprung mass + two bogie wheelsets");
        for (j, w) in r.wheels.iter().enumerate() {
            for (name, u, field) in expected_wheel_columns() {
                let col = format!("wheel_{j}.{name}");
                assert_eq!(unit(&col).as_deref(), Some(u), "unit of {col}");
                assert_cell(&t, &col, row, Cell::F(field(w)));
                checked += 1;
            }
        }
        for (i, name, u, field) in expected_vehicle_columns() {
            let col = format!("vehicle_{i}.{name}");
            assert_eq!(unit(&col).as_deref(), Some(u), "unit of {col}");
            assert_cell(&t, &col, row, Cell::F(field(&r.vehicles[i])));
            checked += 1;
        }
        // Every value this model produces is finite and set: a NaN/null here would make the
        // comparison above weaker than it looks.
        for (name, _, _) in expected_columns() {
            assert!(cell(&t, name, row).is_some(), "{name} is null in row {row}");
        }
    }
    assert_eq!(checked, 2 * (31 + 3 * 10 + 3));
    // No result column the list does not know: a new or renamed column must be added above.
    let known: Vec<String> = expected_columns()
        .iter()
        .map(|c| c.0.to_string())
        .chain((0..3).flat_map(|j| expected_wheel_columns().into_iter().map(move |c| format!("wheel_{j}.{}", c.0))))
        .chain(expected_vehicle_columns().iter().map(|c| format!("vehicle_{}.{}", c.0, c.1)))
        .collect();
    for f in schema.fields() {
        let role = f.metadata().get("trackdyn.role").map(String::as_str);
        if role != Some("run") && role != Some("parameter") {
            assert!(known.iter().any(|k| k == f.name()), "result column {} is not in the expected list", f.name());
        }
    }
}

/// A study whose `outputs` leave out the peaks over the window's pads and nodes does not
/// watch them at every step, and every column it keeps is the solver's result of the run that
/// watches everything, bit for bit.
#[test]
fn a_study_keeping_fewer_columns_watches_less_and_keeps_the_same_bits() {
    let spec: StudySpec = serde_json::from_value(json!({
        "name": "fewer", "model": base_model(),
        "sweep": {"parameter": "train.speed", "values": SPEEDS},
        "outputs": ["impact_factor", "rail_deflection_*", "contact_force_*", "sprung_*"]
    }))
    .unwrap();
    let study = Study::from_spec(spec, &base_model()).unwrap();
    let w = study.watch();
    assert!(!(w.pad_force || w.slab_deflection || w.foundation_load || w.parts), "{w:?}");
    let dir = tempfile::tempdir().unwrap();
    let sum = run_study(&study, dir.path(), &RunOptions::default(), &mut Silent).unwrap();
    assert_eq!((sum.ok, sum.failed), (2, 0));
    let t = read(&sum.table);
    let speed = t.column_by_name("train.speed").unwrap().as_any().downcast_ref::<Float64Array>().unwrap().clone();
    let kept = |n: &str| {
        n == "impact_factor" || ["rail_deflection_", "contact_force_", "sprung_"].iter().any(|p| n.starts_with(p))
    };
    for row in 0..t.num_rows() {
        let mut v = base_model();
        v["train"]["speed"] = json!(speed.value(row));
        let r = simulate(&ModelParams::from_json_value(&v).unwrap().validate().unwrap()).unwrap().results;
        let mut checked = 0;
        for (name, _, field) in expected_columns() {
            if kept(name) {
                assert_cell(&t, name, row, field(&r));
                checked += 1;
            } else if !["steps", "dt_s"].contains(&name) {
                assert!(t.column_by_name(name).is_none(), "{name} is not kept");
            }
        }
        assert!(checked >= 10, "{checked} columns compared");
    }
}
