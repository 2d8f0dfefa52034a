//! End-to-end tests of `trackdyn plot` and `trackdyn plot-history`: the binary is run on small
//! Parquet fixtures written here (the runs.parquet layout that README.md, "Reading the
//! results", describes, and histories through `trackdyn_study::history::write_history`), and its images are
//! decoded (PNG) or parsed (SVG).
//!
//! Conventions of the figure module the checks rely on (`src/plot/figure.rs`): each series is
//! one `<polyline>` of stroke width 2 holding all its points; nothing else is that wide; the
//! series take the palette colours in order; a series of few points has a `<circle>` at each;
//! the legend box is the one translucent white `<rect>`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

const BIN: &str = env!("CARGO_BIN_EXE_trackdyn");

/// The first three series colours (Okabe–Ito, `figure::PALETTE`).
const BLUE: [u8; 3] = [0x00, 0x72, 0xB2];
const ORANGE: [u8; 3] = [0xD5, 0x5E, 0x00];
const GREEN: [u8; 3] = [0x00, 0x9E, 0x73];

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plot-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn trackdyn(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("the trackdyn binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// One run of the fixture: speed, group value, status.
struct Row {
    speed: f64,
    stiffness: f64,
    ok: bool,
}

/// Write a runs.parquet as `trackdyn run` does (README.md, "Reading the results"): run_id,
/// status, error, swept parameters by dotted path, results; `unit` in every field's metadata; optionally the study
/// in the key-value metadata. Result values are a made-up smooth function of the inputs; a
/// failed run has nulls for its results.
fn write_runs(path: &Path, rows: &[Row], study: Option<&serde_json::Value>) {
    let schema = Arc::new(Schema::new(vec![
        unit_field("run_id", DataType::Utf8, false, ""),
        unit_field("status", DataType::Utf8, false, ""),
        unit_field("error", DataType::Utf8, true, ""),
        unit_field("train.speed", DataType::Float64, false, "m/s"),
        unit_field("track.pads.stiffness", DataType::Float64, false, "N/m"),
        unit_field("impact_factor", DataType::Float64, true, "1"),
        unit_field("contact_force_increase", DataType::Float64, true, "1"),
        unit_field("contact_force_max_n", DataType::Float64, true, "N"),
    ]));
    let result = |r: &Row, f: &dyn Fn(&Row) -> f64| r.ok.then(|| f(r));
    let cols: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values(rows.iter().enumerate().map(|(i, _)| format!("{i:016x}")))),
        Arc::new(StringArray::from_iter_values(rows.iter().map(|r| if r.ok { "ok" } else { "failed" }))),
        Arc::new(StringArray::from(
            rows.iter().map(|r| (!r.ok).then_some("track.pads.stiffness: must be > 0")).collect::<Vec<_>>(),
        )),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.speed))),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.stiffness))),
        Arc::new(Float64Array::from(
            rows.iter().map(|r| result(r, &|r| 0.05 + 1e-3 * r.speed + 1e-10 * r.stiffness)).collect::<Vec<_>>(),
        )),
        Arc::new(Float64Array::from(rows.iter().map(|r| result(r, &|r| 0.1 + 2e-3 * r.speed)).collect::<Vec<_>>())),
        Arc::new(Float64Array::from(rows.iter().map(|r| result(r, &|r| 1e5 + 500.0 * r.speed)).collect::<Vec<_>>())),
    ];
    let mut kv = vec![KeyValue::new("trackdyn.version".to_string(), "0.1.0".to_string())];
    if let Some(s) = study {
        kv.push(KeyValue::new("trackdyn.study".to_string(), s.to_string()));
    }
    write_parquet(path, schema, cols, Some(kv));
}

/// A field with its `unit` in the metadata, as `trackdyn run` writes every field.
fn unit_field(name: &str, t: DataType, nullable: bool, unit: &str) -> Field {
    Field::new(name, t, nullable).with_metadata(HashMap::from([("unit".to_string(), unit.to_string())]))
}

/// Write `cols` under `schema` as one Parquet file, with the key-value metadata `kv`.
fn write_parquet(path: &Path, schema: Arc<Schema>, cols: Vec<ArrayRef>, kv: Option<Vec<KeyValue>>) {
    let batch = RecordBatch::try_new(schema.clone(), cols).unwrap();
    let props = WriterProperties::builder().set_key_value_metadata(kv).build();
    let mut w = ArrowWriter::try_new(std::fs::File::create(path).unwrap(), schema, Some(props)).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
}

/// The report's example study (base model `studies/seed-report/model.json`), as `trackdyn run`
/// stores it.
fn seed_study() -> serde_json::Value {
    let text = std::fs::read_to_string(repo().join("studies/seed-report/model.json")).unwrap();
    let model: serde_json::Value = serde_json::from_str(&text).unwrap();
    serde_json::json!({"name": "seed-report", "model": model, "sweep": {"grid": {"train.speed": [10, 150, 10]}}})
}

/// Speeds 10, 20, …, 150 m/s, one failed run at 80 m/s.
fn speed_sweep(stiffness: f64) -> Vec<Row> {
    (1..=15).map(|i| Row { speed: 10.0 * f64::from(i), stiffness, ok: i != 8 }).collect()
}

/// Series of an SVG: (stroke colour, number of points) of each `<polyline>` of width 2.
fn svg_series(svg: &str) -> Vec<(String, usize)> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("2"))
        .map(|n| {
            let pts = n.attribute("points").unwrap_or_default().split_whitespace().count();
            (n.attribute("stroke").unwrap_or_default().to_ascii_uppercase(), pts)
        })
        .collect()
}

/// All text of an SVG, one string per `<text>` element.
fn svg_texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| {
            n.descendants().filter(|d| d.is_text()).filter_map(|d| d.text()).collect::<String>().trim().to_string()
        })
        .collect()
}

/// Whether pixel `p` is colour `c` drawn with coverage of at least one half over white:
/// plotters anti-aliases lines, so a line's pixels are `255 − a·(255 − c)` per channel for one
/// coverage `a`. A tolerance of 3 levels absorbs the rounding of the blend; grey text and grid
/// lines (equal channels) do not match a coloured series.
fn is_colour(p: &[u8], c: [u8; 3]) -> bool {
    let k = (0..3).max_by_key(|&i| 255 - c[i]).unwrap();
    let a = f64::from(255 - p[k]) / f64::from(255 - c[k]);
    a >= 0.5 && (0..3).all(|i| (f64::from(p[i]) - (255.0 - a * f64::from(255 - c[i]))).abs() <= 3.0)
}

/// A decoded RGB(A) PNG: width, height and the number of pixels of each of `colours`.
fn png_colour_counts(path: &Path, colours: &[[u8; 3]]) -> (u32, u32, Vec<usize>) {
    let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = dec.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).expect("decodable PNG data");
    let channels = info.color_type.samples();
    assert!(channels >= 3, "colour PNG");
    let mut counts = vec![0; colours.len()];
    for px in buf[..info.buffer_size()].chunks(channels) {
        for (c, n) in colours.iter().zip(counts.iter_mut()) {
            if is_colour(px, *c) {
                *n += 1;
            }
        }
    }
    (info.width, info.height, counts)
}

#[test]
fn plot_svg_has_one_series_per_group_with_the_ok_points_labelled_axes_and_resonance_lines() {
    let d = scratch("svg_groups");
    let runs = d.join("runs.parquet");
    let mut rows = speed_sweep(1.177e8);
    rows.extend(speed_sweep(2.0e8));
    write_runs(&runs, &rows, Some(&seed_study()));
    let out = d.join("fig.svg");
    let o = trackdyn(&[
        "plot",
        runs.to_str().unwrap(),
        "--x",
        "train.speed",
        "--y",
        "impact_factor",
        "--group",
        "track.pads.stiffness",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();

    // Two groups, each with the 14 ok runs of its 15 (the failed one skipped), in distinct
    // colours.
    let series = svg_series(&svg);
    assert_eq!(series.len(), 2, "{series:?}");
    assert!(series.iter().all(|s| s.1 == 14), "{series:?}");
    assert_ne!(series[0].0, series[1].0);
    assert!(stderr(&o).contains("skipped 2 runs whose status is not `ok`"), "{}", stderr(&o));

    let texts = svg_texts(&svg);
    let has = |t: &str| texts.iter().any(|s| s.contains(t));
    assert!(has("Train speed [m/s]"), "x label with unit: {texts:?}");
    assert!(has("Impact factor [–]"), "y label, dimensionless: {texts:?}");
    assert!(has("Pad stiffness = 1.177e8 N/m") && has("Pad stiffness = 2e8 N/m"), "legend: {texts:?}");
    assert!(has("Impact factor vs train speed"), "title: {texts:?}");
    // Resonance speeds of the report's eq. 5–7 for each pad stiffness: the report gives 37.17,
    // 74.33, 111.50 m/s for its 1.177e8 N/m; the stiffer pads get their own (higher) speeds,
    // each line in the colour of its group's series.
    assert!(has("n=1: 37.2 m/s") && has("n=2: 74.3 m/s") && has("n=3: 111.5 m/s"), "{texts:?}");
    let marker_labels = texts.iter().filter(|t| t.starts_with("n=")).count();
    assert_eq!(marker_labels, 6, "{texts:?}");
    let dashed = |c: &str| svg_lines_of_width_1(&svg).iter().filter(|s| s.as_str() == c).count();
    assert!(dashed("#0072B2") > 0 && dashed("#D55E00") > 0, "resonance lines in the series colours");
    // 14 points per line: a marker at each, circles on the first line and squares on the
    // second (and one of each on the legend's swatches); the first line solid, the second
    // dashed, so that they stay apart in greyscale print.
    assert_eq!(svg_circles(&svg), 14 + 1);
    let squares = roxmltree::Document::parse(&svg)
        .unwrap()
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("fill").is_some_and(|f| f.eq_ignore_ascii_case("#D55E00")))
        .count();
    assert!(squares > 14, "{squares} orange squares: one per point and the legend's");
    assert_eq!(svg_dash_arrays(&svg), [None, Some("14.0 7.0".to_string())]);
}

#[test]
fn plot_group_labels_name_the_lines_in_the_order_of_their_values() {
    let d = scratch("group_labels");
    let runs = d.join("runs.parquet");
    // The stiffer group first in the file: the labels follow the groups sorted by value.
    let mut rows = speed_sweep(2.0e8);
    rows.extend(speed_sweep(1.177e8));
    write_runs(&runs, &rows, Some(&seed_study()));
    let out = d.join("fig.svg");
    let args = |labels: &[&str]| {
        let mut v = vec!["plot", runs.to_str().unwrap(), "--y", "impact_factor", "--group", "track.pads.stiffness"];
        for l in labels {
            v.extend(["--group-label", l]);
        }
        v.extend(["-o", out.to_str().unwrap()]);
        trackdyn(&v)
    };
    let o = args(&["soft pads", "stiff pads"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let texts = svg_texts(&std::fs::read_to_string(&out).unwrap());
    let at = |t: &str| texts.iter().position(|s| s == t);
    let (soft, stiff) = (at("soft pads"), at("stiff pads"));
    assert!(soft.is_some() && stiff.is_some() && soft < stiff, "legend in value order: {texts:?}");
    assert!(!texts.iter().any(|t| t.contains("Pad stiffness =")), "the default names replaced: {texts:?}");
    // One label for two groups: refused, naming the groups' values in order.
    let o = args(&["soft pads"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("1 --group-label given for the 2 groups of `track.pads.stiffness`"), "{e}");
    assert!(e.contains("(1.177e8, 2e8)"), "the values in the legend's order: {e}");
}

/// The `stroke-dasharray` of each series polyline (stroke width 2), in order.
fn svg_dash_arrays(svg: &str) -> Vec<Option<String>> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("2"))
        .map(|n| n.attribute("stroke-dasharray").map(str::to_string))
        .collect()
}

/// Stroke colours of the width-1 lines and polylines of an SVG (markers, dashes).
fn svg_lines_of_width_1(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| (n.has_tag_name("polyline") || n.has_tag_name("line")) && n.attribute("stroke-width") == Some("1"))
        .map(|n| n.attribute("stroke").unwrap_or_default().to_ascii_uppercase())
        .collect()
}

fn svg_circles(svg: &str) -> usize {
    roxmltree::Document::parse(svg).unwrap().descendants().filter(|n| n.has_tag_name("circle")).count()
}

/// The legend box of an SVG: (x, y, width, height) of the translucent white rectangle.
fn svg_legend_box(svg: &str) -> Option<(f64, f64, f64, f64)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let r = doc.descendants().find(|n| {
        n.has_tag_name("rect")
            && n.attribute("fill").is_some_and(|f| f.eq_ignore_ascii_case("#FFFFFF"))
            && n.attribute("opacity").and_then(|o| o.parse::<f64>().ok()).is_some_and(|o| o < 1.0)
    })?;
    let num = |a: &str| r.attribute(a).and_then(|v| v.parse::<f64>().ok());
    Some((num("x")?, num("y")?, num("width")?, num("height")?))
}

/// Points of every series polyline of an SVG, in pixels.
fn svg_points(svg: &str) -> Vec<(f64, f64)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("2"))
        .flat_map(|n| {
            n.attribute("points")
                .unwrap_or_default()
                .split_whitespace()
                .filter_map(|p| p.split_once(','))
                .map(|(x, y)| (x.parse().unwrap(), y.parse().unwrap()))
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn plot_legend_hides_no_point_units_engineering_and_log_axes() {
    let d = scratch("legend_units");
    let runs = d.join("runs.parquet");
    // A line that rises to the right: the legend must not go upper right.
    write_runs(&runs, &speed_sweep(1.177e8), Some(&seed_study()));
    let out = d.join("fig.svg");
    let o = trackdyn(&[
        "plot",
        runs.to_str().unwrap(),
        "--y",
        "contact_force_max_n",
        "--y",
        "impact_factor",
        "--units",
        "engineering",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();
    let (x, y, w, h) = svg_legend_box(&svg).expect("a legend box");
    let inside: Vec<_> =
        svg_points(&svg).into_iter().filter(|p| p.0 >= x && p.0 <= x + w && p.1 >= y && p.1 <= y + h).collect();
    assert!(inside.is_empty(), "the legend at {x},{y} {w}x{h} covers {inside:?}");
    let texts = svg_texts(&svg);
    let has = |t: &str| texts.iter().any(|s| s == t);
    // 1 km/h = 1/3.6 m/s: the report's 37.17 m/s is 133.8 km/h; forces in kN.
    assert!(has("Train speed [km/h]") && has("Maximum contact force [kN]") && has("n=1: 133.8 km/h"), "{texts:?}");
    // The fixture's forces run from 105 to 175 kN: ticks in kN, not 1.2e5.
    assert!(texts.iter().any(|t| t == "120" || t == "120.0") && !texts.iter().any(|t| t.contains("e5")), "{texts:?}");

    let o = trackdyn(&[
        "plot",
        runs.to_str().unwrap(),
        "--x",
        "train.speed",
        "--y",
        "impact_factor",
        "--log-x",
        "--no-resonance",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let texts = svg_texts(&std::fs::read_to_string(&out).unwrap());
    // 10..150 m/s on a log axis: ticks at 10, 20, 50, 100.
    for t in ["10", "20", "50", "100"] {
        assert!(texts.iter().any(|s| s == t), "log tick {t}: {texts:?}");
    }
}

#[test]
fn plot_refuses_a_line_with_several_y_at_one_x() {
    let d = scratch("sawtooth");
    let runs = d.join("runs.parquet");
    let mut rows = speed_sweep(1.177e8);
    rows.extend(speed_sweep(2.0e8));
    write_runs(&runs, &rows, None);
    let out = d.join("fig.svg");
    let o = trackdyn(&["plot", runs.to_str().unwrap(), "--y", "impact_factor", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("would zig-zag") && stderr(&o).contains("--group track.pads.stiffness"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}

/// A sweep of a parameter whose values are objects (a ballasted track's `track.sleepers`
/// against none: JSON text and null, as `trackdyn run` stores them) at five speeds each.
fn write_object_parameter_runs(path: &Path) {
    let schema = Arc::new(Schema::new(vec![
        unit_field("run_id", DataType::Utf8, false, ""),
        unit_field("status", DataType::Utf8, false, ""),
        unit_field("track.sleepers", DataType::Utf8, true, ""),
        unit_field("train.speed", DataType::Float64, false, "m/s"),
        unit_field("impact_factor", DataType::Float64, true, "1"),
    ]));
    let sleepers = r#"{"mass":300.0,"ballast":{"stiffness":1.32e8,"damping":3.0e4}}"#;
    let rows: Vec<(Option<&str>, f64)> =
        [Some(sleepers), None].into_iter().flat_map(|s| (1..=5).map(move |i| (s, 10.0 * f64::from(i)))).collect();
    let cols: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from_iter_values((0..rows.len()).map(|i| format!("{i:016x}")))),
        Arc::new(StringArray::from_iter_values(rows.iter().map(|_| "ok"))),
        Arc::new(StringArray::from(rows.iter().map(|r| r.0).collect::<Vec<_>>())),
        Arc::new(Float64Array::from_iter_values(rows.iter().map(|r| r.1))),
        Arc::new(Float64Array::from_iter_values(
            rows.iter().map(|r| 0.05 + 1e-3 * r.1 + if r.0.is_some() { 0.02 } else { 0.0 }),
        )),
    ];
    write_parquet(path, schema, cols, None);
}

#[test]
fn plot_names_a_swept_object_parameter_as_the_group_to_pass() {
    let d = scratch("object_parameter");
    let runs = d.join("runs.parquet");
    write_object_parameter_runs(&runs);
    let out = d.join("fig.svg");
    let args = ["plot", runs.to_str().unwrap(), "--y", "impact_factor", "--no-resonance", "-o", out.to_str().unwrap()];
    let o = trackdyn(&args);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("would zig-zag: `track.sleepers` varies too: pass --group track.sleepers"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    // The hint works as given: one line per value of the object, five points each.
    let o = trackdyn(&[&args[..], &["--group", "track.sleepers"]].concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();
    let series = svg_series(&svg);
    assert_eq!(series.iter().map(|s| s.1).collect::<Vec<_>>(), [5, 5], "{series:?}");
    // The legend writes the object as people do, and its absence as none.
    let texts = svg_texts(&svg);
    for t in ["track.sleepers = none", "track.sleepers = {mass: 300, ballast: {stiffness: 1.32e8, damping: 30000}}"] {
        assert!(texts.iter().any(|s| s == t), "{t}: {texts:?}");
    }
}

#[test]
fn plot_png_decodes_with_one_colour_per_y_column() {
    let d = scratch("png_two_y");
    let runs = d.join("runs.parquet");
    write_runs(&runs, &speed_sweep(1.177e8), Some(&seed_study()));
    let out = d.join("fig.png");
    let o = trackdyn(&[
        "plot",
        runs.to_str().unwrap(),
        "--y",
        "impact_factor",
        "--y",
        "contact_force_increase",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, counts) = png_colour_counts(&out, &[BLUE, ORANGE, GREEN]);
    assert_eq!((w, h), (1200, 800));
    // Two series of one unit share a panel: the first two palette colours are drawn (a line
    // of width 2 across the plot and its legend swatch are hundreds of pixels), the third not.
    assert!(counts[0] > 500 && counts[1] > 500, "{counts:?}");
    assert_eq!(counts[2], 0, "{counts:?}");
}

#[test]
fn plot_puts_columns_of_different_units_into_stacked_panels() {
    let d = scratch("svg_panels");
    let runs = d.join("runs.parquet");
    write_runs(&runs, &speed_sweep(1.177e8), None);
    let out = d.join("fig.svg");
    let o = trackdyn(&[
        "plot",
        runs.to_str().unwrap(),
        "--y",
        "impact_factor",
        "--y",
        "contact_force_max_n",
        "--no-resonance",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(svg_series(&svg).len(), 2);
    let texts = svg_texts(&svg);
    assert!(
        texts.iter().any(|t| t == "Impact factor [–]") && texts.iter().any(|t| t == "Maximum contact force [N]"),
        "{texts:?}"
    );
    assert!(!texts.iter().any(|t| t.starts_with("n=")), "--no-resonance: {texts:?}");
}

#[test]
fn plot_takes_the_model_for_resonance_lines_from_model_option_when_the_file_has_none() {
    let d = scratch("model_option");
    let runs = d.join("runs.parquet");
    write_runs(&runs, &speed_sweep(1.177e8), None);
    let out = d.join("fig.svg");
    let o = trackdyn(&["plot", runs.to_str().unwrap(), "--y", "impact_factor", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("pass --model MODEL.json"), "{}", stderr(&o));
    let without = svg_texts(&std::fs::read_to_string(&out).unwrap());
    assert!(!without.iter().any(|t| t.starts_with("n=")));

    let model = repo().join("studies/seed-report/model.json");
    let o = trackdyn(&[
        "plot",
        runs.to_str().unwrap(),
        "--y",
        "impact_factor",
        "--model",
        model.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let with = svg_texts(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(with.iter().filter(|t| t.starts_with("n=")).count(), 3, "{with:?}");
}

#[test]
fn plot_missing_column_lists_the_available_ones() {
    let d = scratch("missing_column");
    let runs = d.join("runs.parquet");
    write_runs(&runs, &speed_sweep(1.177e8), None);
    let out = d.join("fig.png");
    let o = trackdyn(&["plot", runs.to_str().unwrap(), "--y", "impact_facor", "-o", out.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("no column `impact_facor`"), "{e}");
    assert!(e.contains("did you mean `impact_factor`"), "{e}");
    let listed = e.split("available columns:").nth(1).unwrap_or_else(|| panic!("{e}"));
    for c in ["run_id", "status", "error", "train.speed", "impact_factor", "contact_force_increase"] {
        assert!(listed.contains(c), "{c} not listed: {e}");
    }
    assert!(!out.exists(), "no image on error");

    let o = trackdyn(&[
        "plot",
        runs.to_str().unwrap(),
        "--x",
        "status",
        "--y",
        "impact_factor",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(stderr(&o).contains("holds text, not numbers; numeric columns: train.speed"), "{}", stderr(&o));
}

#[test]
fn plot_errors_say_what_to_do_next() {
    let d = scratch("errors");
    let png = d.join("x.png");
    let png = png.to_str().unwrap();
    let o = trackdyn(&["plot", d.to_str().unwrap(), "--y", "impact_factor", "-o", png]);
    assert!(stderr(&o).contains("has no runs.parquet: run `trackdyn run STUDY --out"), "{}", stderr(&o));
    let runs = d.join("runs.parquet");
    write_runs(&runs, &speed_sweep(1.177e8), None);
    // The folder is accepted as well as the file.
    let o = trackdyn(&["plot", d.to_str().unwrap(), "--y", "impact_factor", "-o", png]);
    assert!(o.status.success() && Path::new(png).is_file(), "{}", stderr(&o));
    let o = trackdyn(&["plot", d.to_str().unwrap(), "--y", "impact_factor", "-o", "x.jpg"]);
    assert!(stderr(&o).contains("name the output FILE.png or FILE.svg"), "{}", stderr(&o));
    std::fs::remove_file(png).unwrap();
    let failed: Vec<Row> = speed_sweep(1.0).into_iter().map(|r| Row { ok: false, ..r }).collect();
    write_runs(&runs, &failed, None);
    let o = trackdyn(&["plot", runs.to_str().unwrap(), "--y", "impact_factor", "-o", png]);
    assert!(stderr(&o).contains("read their `error` column"), "{}", stderr(&o));
    let o = trackdyn(&["plot-history", runs.to_str().unwrap(), "-o", png]);
    assert!(stderr(&o).contains("plot it with `trackdyn plot"), "{}", stderr(&o));
}

/// A history as `simulate --history` writes it: two wheels under one sprung mass.
fn write_fixture_history(path: &Path, steps: usize) {
    let dt = 1e-4;
    let t: Vec<f64> = (0..steps).map(|i| i as f64 * dt).collect();
    let f = |phase: f64| t.iter().map(|t| 1e5 * (1.0 + 0.1 * (380.0 * t + phase).sin())).collect::<Vec<_>>();
    let columns = vec![
        ("time_s".to_string(), "s", t.clone()),
        ("front_position_m".to_string(), "m", t.iter().map(|t| 37.0 * t).collect()),
        ("rail_deflection_m".to_string(), "m", t.iter().map(|t| 5e-4 * (-(t - 0.05).powi(2) / 1e-4).exp()).collect()),
        ("wheel_0.contact_force_n".to_string(), "N", f(0.0)),
        ("wheel_1.contact_force_n".to_string(), "N", f(1.0)),
        ("vehicle_0.sprung_acceleration_m_s2".to_string(), "m/s^2", t.iter().map(|t| (60.0 * t).sin()).collect()),
    ];
    let model = serde_json::json!({"train": {"speed": 37.0}});
    // The evaluation window as `simulate` stores it: the front passes 0.925..1.48 m at
    // 0.025..0.04 s.
    let results = serde_json::json!({"window_start_m": 0.925, "window_end_m": 1.48});
    let meta =
        [("trackdyn.model".to_string(), model.to_string()), ("trackdyn.results".to_string(), results.to_string())];
    trackdyn_study::history::write_history(path, &columns, &meta).unwrap();
}

#[test]
fn plot_history_draws_one_panel_per_unit_and_every_history() {
    let d = scratch("history_fixture");
    let hist = d.join("h.parquet");
    write_fixture_history(&hist, 1000);
    let svg_path = d.join("h.svg");
    let o = trackdyn(&["plot-history", hist.to_str().unwrap(), "-o", svg_path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let series = svg_series(&svg);
    // Deflection, two contact forces, one acceleration; 1000 samples fit under the thinning
    // threshold (3 per pixel column), so every sample is drawn.
    assert_eq!(series.len(), 4, "{series:?}");
    assert!(series.iter().all(|s| s.1 == 1000), "{series:?}");
    let texts = svg_texts(&svg);
    // Axes by quantity and unit, the legend naming every column (its unit is on the axis).
    for label in [
        "Time [s]",
        "Deflection [m]",
        "Force [N]",
        "Acceleration [m/s²]",
        "Rail deflection",
        "Contact force, wheel 0",
        "Contact force, wheel 1",
        "Sprung-mass acceleration, vehicle 0",
        "evaluation window of the maxima (train front)",
    ] {
        assert!(texts.iter().any(|t| t == label), "{label}: {texts:?}");
    }
    // The window shaded in each of the three panels, from 0.025 s to 0.04 s.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let bands = doc.descendants().filter(|n| n.has_tag_name("rect") && n.attribute("fill") == Some("#E8E8E8")).count();
    assert!(bands >= 3, "{bands} bands");
    assert!(texts.iter().any(|t| t.contains("train.speed = 37 m/s")), "title: {texts:?}");

    let png_path = d.join("h.png");
    let o = trackdyn(&["plot-history", hist.to_str().unwrap(), "-o", png_path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, counts) = png_colour_counts(&png_path, &[BLUE, ORANGE, GREEN]);
    // Three panels stacked: the default height grows with them (figure::default_size).
    assert_eq!((w, h), (1200, 120 + 320 * 3));
    // The force panel holds two series (blue, orange); no panel has a third.
    assert!(counts[0] > 500 && counts[1] > 100, "{counts:?}");
    assert_eq!(counts[2], 0, "{counts:?}");

    let o = trackdyn(&[
        "plot-history",
        hist.to_str().unwrap(),
        "--y",
        "wheel_2.contact_force_n",
        "-o",
        svg_path.to_str().unwrap(),
    ]);
    let e = stderr(&o);
    assert!(!o.status.success());
    assert!(e.contains("did you mean `wheel_0.contact_force_n`") || e.contains("wheel_1.contact_force_n"), "{e}");
    assert!(e.contains("available columns: time_s, front_position_m, rail_deflection_m"), "{e}");
}

#[test]
fn plot_history_of_a_real_simulation_keeps_its_extremes() {
    let d = scratch("history_simulate");
    let hist = d.join("h.parquet");
    let model = repo().join("studies/seed-report/model.json");
    let o = trackdyn(&[
        "simulate",
        model.to_str().unwrap(),
        "--set",
        "train.speed=150",
        "--history",
        hist.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg_path = d.join("h.svg");
    let o = trackdyn(&[
        "plot-history",
        hist.to_str().unwrap(),
        "--x",
        "front_position_m",
        "--y",
        "rail_deflection_m",
        "-o",
        svg_path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    let series = svg_series(&svg);
    assert_eq!(series.len(), 1, "{series:?}");
    // Thinned to at most 3 points per pixel column (+1 for the last point) of the 1200 px image.
    assert!(series[0].1 > 100 && series[0].1 <= 3 * 1200 + 1, "{series:?}");
    let texts = svg_texts(&svg);
    assert!(texts.iter().any(|t| t == "Train front position [m]"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "Rail deflection"), "legend: {texts:?}");
    assert!(texts.iter().any(|t| t.contains("train.speed = 150 m/s")), "{texts:?}");
}

#[test]
fn help_lists_the_plot_commands_with_examples() {
    let o = trackdyn(&["--help"]);
    let h = String::from_utf8_lossy(&o.stdout);
    assert!(h.contains("plot ") && h.contains("plot-history") && h.contains("A first session"), "{h}");
    for cmd in ["plot", "plot-history"] {
        let o = trackdyn(&[cmd, "--help"]);
        let h = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success() && h.contains("Examples:") && h.contains("-o, --output <FILE>"), "{h}");
    }
}
