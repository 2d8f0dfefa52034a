//! `trackdyn plot`: result columns of `runs.parquet` against a swept parameter (the report's
//! Figures 6 and 7), with the eq. 5–7 resonance speeds marked on a speed axis.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::bail;
use trackdyn_solver::model::resonance::Resonance;

use crate::plot::figure::{self, Figure, LegendPosition, Panel, Series};
use crate::plot::names::or_code;
use crate::plot::units::{Shown, Units, bare_name};
use crate::plot::{axis_label, group_by_unit, legend_value, panel_label, parse_size, resonance, short_number};
use trackdyn_study::columns::{Column, Table};

/// Plot result columns of a study against a parameter, to PNG or SVG.
///
/// Reads `runs.parquet` (or the DIR that `trackdyn run STUDY --out DIR` wrote) and draws one
/// line per y column, per --group value and per input, sorted by x (a line with several y at
/// one x is refused: another parameter varies along it; --group it). Axis labels carry the
/// units stored in the file, or with --units engineering kN, mm, km/h and MN/m. Runs with
/// status `failed` are skipped and counted on stderr. Y columns of different units go into
/// stacked panels. Lines of few points get a dot at each run; the legend goes where it hides
/// no data, or outside the axes.
///
/// When x is `train.speed`, the report's loaded-track resonance estimate (eq. 5–7,
/// V_res = n·L_spr·f for n = 1, 2, 3; see `trackdyn resonance`) is drawn as dashed vertical
/// lines, in the colour of their line where the groups of --group have speeds of their own.
/// The model comes from --model FILE if given, else from the study stored in the file's
/// metadata (key `trackdyn.study`, or `trackdyn.model`); without either the lines are left out
/// with a note.
///
/// Run `trackdyn plot --help` for examples.
#[derive(clap::Args)]
#[command(after_long_help = EXAMPLES)]
pub struct Args {
    /// Results: `runs.parquet` files, or the DIRs holding them. Several inputs are drawn in one
    /// figure, one set of lines each (e.g. two slab variants run as two studies).
    #[arg(required = true, value_name = "RUNS")]
    inputs: Vec<PathBuf>,
    /// Column for the x axis, usually a swept parameter by its dotted path.
    #[arg(long, value_name = "COLUMN", default_value = "train.speed")]
    x: String,
    /// Result column for the y axis, e.g. `impact_factor`, `contact_force_increase`,
    /// `contact_force_max_n`. Repeatable.
    #[arg(long = "y", value_name = "COLUMN", required_unless_present = "peaks")]
    ys: Vec<String>,
    /// Plot the extrema the study's `refine` block located (as `trackdyn summary` reports
    /// them) against --x, another swept parameter: their location along the refined
    /// parameter (e.g. the resonant speed) and their height, in two panels. --y picks the
    /// columns (default: the `refine` columns).
    #[arg(long)]
    peaks: bool,
    /// Draw one line per distinct value of this column, e.g. a second swept parameter.
    #[arg(long, value_name = "COLUMN")]
    group: Option<String>,
    /// Legend name of each line of --group, in the order the legend lists them (by the group
    /// column's value), instead of `COLUMN = VALUE`: one per group, e.g. `--group-label "no
    /// failed pad" --group-label "1 failed pad"`.
    #[arg(long = "group-label", value_name = "NAME", requires = "group")]
    group_labels: Vec<String>,
    /// Legend name of each input, in the order given (default: the study name stored in the
    /// file, else the folder name).
    #[arg(long = "label", value_name = "NAME")]
    labels: Vec<String>,
    /// Output image; the format follows the extension: FILE.png or FILE.svg.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: PathBuf,
    /// Title (default: the y columns against x, and the study name).
    #[arg(long)]
    title: Option<String>,
    /// X axis label (default: the readable name of the x column and its unit, e.g. "Train
    /// speed [km/h]").
    #[arg(long, value_name = "TEXT")]
    xlabel: Option<String>,
    /// Y axis label (default: the readable names of the y columns and their unit, e.g. "Impact
    /// factor [–]"). Repeatable: one per stacked panel, top to bottom.
    #[arg(long = "ylabel", value_name = "TEXT")]
    ylabels: Vec<String>,
    /// Model or study file (JSON or TOML) for the resonance lines, instead of the study stored in the
    /// results.
    #[arg(long, value_name = "FILE")]
    model: Option<PathBuf>,
    /// Leave the resonance lines out.
    #[arg(long)]
    no_resonance: bool,
    /// Legend position: `auto` puts it in a corner that hides no data, else outside.
    #[arg(long, value_enum, value_name = "WHERE", default_value = "auto")]
    legend: LegendPosition,
    /// Units on the axes and in the legend: `si` as stored, `engineering` in kN, mm
    /// (deflections), km/h and MN/m.
    #[arg(long, value_enum, value_name = "UNITS", default_value = "si")]
    units: Units,
    /// Logarithmic x axis (e.g. a logspace sweep of pad stiffness); x <= 0 is left out.
    #[arg(long)]
    log_x: bool,
    /// Logarithmic y axes; y <= 0 is left out.
    #[arg(long)]
    log_y: bool,
    /// Image size in pixels [default: 1200x800, taller with stacked panels].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
}

const EXAMPLES: &str = "\
Examples:
  # Figure 6 of the report: impact factor against speed, resonance speeds marked
  trackdyn plot out/panels --y impact_factor -o fig6.png

  # Figure 7, both slab variants (two studies) in one figure
  trackdyn plot out/panels out/continuous --label \"slab panels\" --label \"continuous slab\" \\
      --y contact_force_increase -o fig7.svg

  # one line per pad stiffness of a two-parameter sweep, in kN, mm, km/h and MN/m
  trackdyn plot out/pads --y impact_factor --group track.pads.stiffness --units engineering -o pads.png

  # the same lines named for a reader: one --group-label per group, in the legend's order
  trackdyn plot out/pads --y impact_factor --group track.pads.stiffness \\
      --group-label \"soft pads\" --group-label \"stiff pads\" -o pads.svg

  # a logspace sweep of pad stiffness on a log axis
  trackdyn plot out/stiffness --x track.pads.stiffness --y contact_force_max_n --log-x -o k.svg

  # the resonance of each pad stiffness, located by `refine`: resonant speed and peak height
  trackdyn plot out/pad-stiffness --peaks --x track.pads.stiffness --log-x -o peaks.svg

  # see which columns there are: give any name, the error lists them
  trackdyn plot out/panels --y list -o x.png";

/// One input: its table, legend label and the rows that are plotted.
struct Input {
    table: Table,
    label: String,
    ok: Vec<usize>,
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    if !a.labels.is_empty() && a.labels.len() != a.inputs.len() {
        bail!("{} --label given for {} inputs: give one per input, in order, or none", a.labels.len(), a.inputs.len());
    }
    figure::Format::of(&a.output)?;
    let mut inputs = Vec::new();
    for (i, p) in a.inputs.iter().enumerate() {
        let table = Table::read(&runs_file(p)?)?;
        let ok = ok_rows(&table, p)?;
        let label = a.labels.get(i).cloned().unwrap_or_else(|| default_label(&table, p));
        inputs.push(Input { table, label, ok });
    }

    if a.peaks {
        return run_peaks(&a, &inputs);
    }
    // Check every column up front, so a typo is reported before anything is drawn.
    for inp in &inputs {
        inp.table.numeric_column(&a.x)?;
        for y in &a.ys {
            inp.table.numeric_column(y)?;
        }
        if let Some(g) = &a.group {
            inp.table.column(g)?;
        }
        warn_varying(inp, &a);
    }

    let Built { mut panels, first_series, dropped } = build_panels(&inputs, &a)?;
    if a.ylabels.len() > panels.len() {
        bail!("{} --ylabel given for {} panels (one per unit of the y columns)", a.ylabels.len(), panels.len());
    }
    for (p, l) in panels.iter_mut().zip(&a.ylabels) {
        p.y_label = l.clone();
        p.y_label_short = l.clone();
    }
    let x_col = inputs[0].table.column(&a.x)?;
    let x_shown = a.units.show(&a.x, &x_col.unit);
    let estimates =
        if a.x == "train.speed" && !a.no_resonance { resonance_estimates(&inputs, &a)? } else { Vec::new() };
    let coloured: Vec<(Option<usize>, Resonance)> = estimates
        .into_iter()
        .map(|(key, r)| (first_series.iter().find(|(k, _)| *k == key).map(|(_, i)| *i), r))
        .collect();
    let markers = resonance::markers(&coloured, &x_shown);
    let fig = Figure {
        title: a.title.clone().unwrap_or_else(|| default_title(&inputs, &a)),
        x_label: a.xlabel.clone().unwrap_or_else(|| axis_label(&or_code(bare_name(&a.x, &x_col.unit)), &x_shown.unit)),
        marker_legend: (!markers.is_empty()).then(|| marker_legend(&markers)),
        markers,
        bands: Vec::new(),
        panels,
        legend: a.legend,
        log_x: a.log_x,
        log_y: a.log_y,
    };
    let size = a.size.unwrap_or_else(|| figure::default_size(fig.panels.len()));
    let read: Vec<&Path> = inputs.iter().map(|i| i.table.path.as_path()).collect();
    figure::render(&fig, &a.output, size, &read)?;

    let n_series: usize = fig.panels.iter().map(|p| p.series.len()).sum();
    let runs: usize = inputs.iter().map(|i| i.ok.len()).sum();
    let failed: usize = inputs.iter().map(|i| i.table.rows - i.ok.len()).sum();
    eprintln!("wrote {}: {n_series} series from {runs} runs", a.output.display());
    if failed > 0 {
        eprintln!("skipped {failed} runs whose status is not `ok` (see their `error` column)");
    }
    if dropped > 0 {
        eprintln!("left out {dropped} points with a null or non-finite value");
    }
    Ok(ExitCode::SUCCESS)
}

/// `--peaks`: the refined extrema of the (one) input against --x.
fn run_peaks(a: &Args, inputs: &[Input]) -> anyhow::Result<ExitCode> {
    if inputs.len() != 1 {
        bail!("--peaks draws one study: give one results DIR, not {}", inputs.len());
    }
    let (mut panels, title) =
        crate::commands::plot_peaks::panels(&a.inputs[0], &inputs[0].table, &a.x, &a.ys, a.units)?;
    for (p, l) in panels.iter_mut().zip(&a.ylabels) {
        p.y_label = l.clone();
        p.y_label_short = l.clone();
    }
    let x_col = inputs[0].table.column(&a.x)?;
    let x_shown = a.units.show(&a.x, &x_col.unit);
    let fig = Figure {
        title: a.title.clone().unwrap_or(title),
        x_label: a.xlabel.clone().unwrap_or_else(|| axis_label(&or_code(bare_name(&a.x, &x_col.unit)), &x_shown.unit)),
        marker_legend: None,
        markers: Vec::new(),
        bands: Vec::new(),
        panels,
        legend: a.legend,
        log_x: a.log_x,
        log_y: a.log_y,
    };
    let size = a.size.unwrap_or_else(|| figure::default_size(fig.panels.len()));
    figure::render(&fig, &a.output, size, &[inputs[0].table.path.as_path()])?;
    let n: usize = fig.panels[0].series.iter().map(|s| s.points.len()).sum();
    eprintln!("wrote {}: {n} extrema against {}", a.output.display(), a.x);
    Ok(ExitCode::SUCCESS)
}

fn marker_legend(markers: &[figure::Marker]) -> String {
    let base = "resonance estimate V = n·L_spr·f (report eq. 5–7)";
    if markers.iter().any(|m| m.series.is_some()) {
        format!("{base}, coloured like its line")
    } else {
        base.to_string()
    }
}

/// (input index, group label) of a line, to match resonance estimates with their line.
type LineKey = (usize, Option<String>);

/// The panels (one per unit of the y columns), the index in the first panel of each line's
/// first series, and the number of points left out.
struct Built {
    panels: Vec<Panel>,
    first_series: Vec<(LineKey, usize)>,
    dropped: usize,
}

/// The panels of the figure: see [`Built`].
fn build_panels(inputs: &[Input], a: &Args) -> anyhow::Result<Built> {
    let first = &inputs[0].table;
    let x_unit = first.column(&a.x)?.unit.clone();
    let x_shown = a.units.show(&a.x, &x_unit);
    let y_cols: Vec<&Column> = a.ys.iter().map(|y| first.column(y)).collect::<Result<_, _>>()?;
    let mut panels = Vec::new();
    let mut first_series = Vec::new();
    let mut dropped = 0usize;
    for (unit, cols) in group_by_unit(&y_cols, |c| c.unit.as_str()) {
        let names: Vec<&str> = cols.iter().map(|c| c.name.as_str()).collect();
        let y_shown = a.units.show(names[0], &unit);
        let mut series = Vec::new();
        for (ii, inp) in inputs.iter().enumerate() {
            let x = inp.table.column(&a.x)?;
            for (glabel, rows) in groups(inp, a.group.as_deref(), &a.group_labels, a.units)? {
                if panels.is_empty() {
                    first_series.push(((ii, glabel.clone()), series.len()));
                }
                for y in &names {
                    let yc = inp.table.column(y)?;
                    let y_shown = a.units.show(y, &yc.unit);
                    let mut points: Vec<(f64, f64)> = rows
                        .iter()
                        .filter_map(|&r| Some((x.number(r)? * x_shown.factor, yc.number(r)? * y_shown.factor)))
                        .filter(|p| p.0.is_finite() && p.1.is_finite())
                        .collect();
                    dropped += rows.len() - points.len();
                    points.sort_by(|p, q| p.0.total_cmp(&q.0));
                    let label = series_label(inputs.len() > 1, &inp.label, glabel.as_deref(), y, &yc.unit, names.len());
                    check_one_y_per_x(&points, &label, inp, a)?;
                    series.push(Series { label, points });
                }
            }
        }
        let bare: Vec<String> = names.iter().map(|n| or_code(bare_name(n, &unit))).collect();
        let bare: Vec<&str> = bare.iter().map(String::as_str).collect();
        panels.push(Panel {
            y_label: panel_label(&bare, &y_shown.unit),
            y_label_short: axis_label(if unit == "1" { "value" } else { crate::plot::quantity(&unit) }, &y_shown.unit),
            series,
        });
    }
    Ok(Built { panels, first_series, dropped })
}

/// The legend label of a line: the input (with several), the group, the y column (with
/// several, or when nothing else names it).
fn series_label(multi_input: bool, input: &str, group: Option<&str>, y: &str, unit: &str, n_y: usize) -> String {
    let mut parts = Vec::new();
    if multi_input {
        parts.push(input.to_string());
    }
    if let Some(g) = group {
        parts.push(g.to_string());
    }
    if n_y > 1 || parts.is_empty() {
        parts.push(or_code(bare_name(y, unit)));
    }
    parts.join(", ")
}

/// Refuse a line that has several y values at one x: another parameter varies along it, and
/// sorted by x it would draw a sawtooth.
fn check_one_y_per_x(points: &[(f64, f64)], label: &str, inp: &Input, a: &Args) -> anyhow::Result<()> {
    let repeated = points.windows(2).filter(|w| w[0].0 == w[1].0 && w[0].1 != w[1].1).count();
    if repeated == 0 {
        return Ok(());
    }
    let varying = varying_parameters(inp, a);
    let hint = match varying.first() {
        Some(v) => {
            let verb = if varying.len() > 1 { "vary" } else { "varies" };
            format!("`{}` {verb} too: pass --group {v} to draw one line per value", varying.join("`, `"))
        }
        None => "pass --group COLUMN with the column that tells these runs apart".to_string(),
    };
    bail!(
        "the line `{label}` of {} has several y values at {repeated} of its x values, so it would zig-zag: {hint}",
        inp.table.path.display()
    )
}

/// The `runs.parquet` of an argument: the file itself, or DIR/runs.parquet.
fn runs_file(p: &Path) -> anyhow::Result<PathBuf> {
    if p.is_dir() {
        let f = p.join("runs.parquet");
        if !f.is_file() {
            bail!("{} has no runs.parquet: run `trackdyn run STUDY --out {}` first", p.display(), p.display());
        }
        return Ok(f);
    }
    if !p.exists() {
        bail!(
            "{} does not exist: give the results DIR of `trackdyn run STUDY --out DIR` or its runs.parquet",
            p.display()
        );
    }
    Ok(p.to_path_buf())
}

/// Rows whose `status` is `ok` (all rows if the file has no `status` column).
fn ok_rows(t: &Table, p: &Path) -> anyhow::Result<Vec<usize>> {
    let Some(status) = t.columns.iter().find(|c| c.name == "status") else { return Ok((0..t.rows).collect()) };
    let ok: Vec<usize> = (0..t.rows).filter(|&r| status.label(r) == "ok").collect();
    if ok.is_empty() && t.rows > 0 {
        bail!(
            "every one of the {} runs in {} failed: read their `error` column, fix the study and run it again",
            t.rows,
            p.display()
        );
    }
    Ok(ok)
}

/// The study name from the stored study, else the folder (or file) name.
fn default_label(t: &Table, p: &Path) -> String {
    if let Some(name) = study_name(t) {
        return name;
    }
    let p = if p.is_dir() { p } else { p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(p) };
    p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| p.display().to_string())
}

fn study_name(t: &Table) -> Option<String> {
    let v: serde_json::Value = serde_json::from_str(t.metadata.get("trackdyn.study")?).ok()?;
    v.get("name")?.as_str().map(str::to_string)
}

/// The plotted rows of an input split by the group column: (legend part, rows), groups sorted
/// by value, named `COLUMN = VALUE` or by `names` (one per group, in that order); one
/// unlabelled group without --group.
fn groups(
    inp: &Input,
    group: Option<&str>,
    names: &[String],
    units: Units,
) -> anyhow::Result<Vec<(Option<String>, Vec<usize>)>> {
    let Some(g) = group else { return Ok(vec![(None, inp.ok.clone())]) };
    let col = inp.table.column(g)?;
    let mut keys: Vec<(Option<f64>, String, Vec<usize>)> = Vec::new();
    for &r in &inp.ok {
        let label = col.label(r);
        match keys.iter_mut().find(|k| k.1 == label) {
            Some(k) => k.2.push(r),
            None => keys.push((col.number(r), label, vec![r])),
        }
    }
    keys.sort_by(|a, b| match (a.0, b.0) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        _ => a.1.cmp(&b.1),
    });
    if !names.is_empty() {
        if names.len() != keys.len() {
            let values: Vec<String> = keys.iter().map(|k| legend_value(&k.1)).collect();
            bail!(
                "{} --group-label given for the {} groups of `{g}` in {} ({}): give one per group, in this order, or none",
                names.len(),
                keys.len(),
                inp.table.path.display(),
                values.join(", ")
            );
        }
        return Ok(keys.into_iter().zip(names).map(|((_, _, rows), n)| (Some(n.clone()), rows)).collect());
    }
    let shown = units.show(g, &col.unit);
    Ok(keys.into_iter().map(|(v, l, rows)| (Some(group_label(g, v, &l, &shown)), rows)).collect())
}

/// `track.pads.stiffness = 53.48 MN/m`: the value in the shown unit, to 4 significant digits.
fn group_label(g: &str, value: Option<f64>, text: &str, shown: &Shown) -> String {
    let v = value.map_or_else(|| legend_value(text), |v| short_number(v * shown.factor));
    let g = or_code(g);
    match shown.unit.as_str() {
        "" | "1" => format!("{g} = {v}"),
        u => format!("{g} = {v} {u}"),
    }
}

/// Note swept parameters that vary inside one line: the line would zig-zag. Parameters are the
/// fields with role `parameter` (or, in tables without roles, the dotted column names; per-wheel
/// and per-vehicle results such as `wheel_0.contact_force_max_n` have role `result`).
fn warn_varying(inp: &Input, a: &Args) {
    for name in varying_parameters(inp, a) {
        eprintln!(
            "note: `{name}` takes several values in {} and is not on an axis: pass --group {name} to draw one line per value",
            inp.table.path.display()
        );
    }
}

/// The parameters that take several values among the plotted rows and are neither x nor the
/// group: numbers, and text such as a swept object (`track.sleepers` as JSON, or null), which
/// --group takes as well.
fn varying_parameters(inp: &Input, a: &Args) -> Vec<String> {
    // Within one line: among the rows of one value of the group column (a zipped parameter
    // that changes with the group, as a slab with its sleepers, draws no zig-zag).
    let group = a.group.as_ref().and_then(|g| inp.table.column(g).ok());
    let mut out = Vec::new();
    for c in &inp.table.columns {
        let parameter = if c.role.is_empty() { c.name.contains('.') } else { c.role == "parameter" };
        if !parameter || c.name == a.x || Some(&c.name) == a.group.as_ref() {
            continue;
        }
        let mut vals: Vec<(String, String)> =
            inp.ok.iter().map(|&r| (group.map_or_else(String::new, |g| g.label(r)), c.label(r))).collect();
        vals.sort();
        vals.dedup();
        if vals.windows(2).any(|w| w[0].0 == w[1].0) {
            out.push(c.name.clone());
        }
    }
    out
}

/// `Impact factor vs train speed (figures-6-7)`: the readable names of the y columns and of x.
fn default_title(inputs: &[Input], a: &Args) -> String {
    let table = &inputs[0].table;
    let readable = |c: &str| {
        let unit = table.column(c).map(|c| c.unit.clone()).unwrap_or_default();
        or_code(bare_name(c, &unit))
    };
    let ys: Vec<String> = a.ys.iter().map(|y| readable(y)).collect();
    let x = readable(&a.x);
    let x = if x == a.x { x } else { lower_first(&x) };
    let mut t = format!("{} vs {x}", ys.join(", "));
    let mut names: Vec<String> = inputs.iter().filter_map(|i| study_name(&i.table)).collect();
    names.dedup();
    if !names.is_empty() {
        t.push_str(&format!(" ({})", names.join(", ")));
    }
    t
}

/// `Train speed` → `train speed`, for the middle of a title.
fn lower_first(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_lowercase().chain(c).collect()).unwrap_or_default()
}

/// The resonance estimates of every line (input and group, where the group column is a model
/// parameter; else one per input), or none with a note on stderr saying how to get them.
fn resonance_estimates(inputs: &[Input], a: &Args) -> anyhow::Result<Vec<(LineKey, Resonance)>> {
    let explicit = match &a.model {
        Some(p) => Some(resonance::model_from_file(p)?),
        None => None,
    };
    let mut estimates = Vec::new();
    for (ii, inp) in inputs.iter().enumerate() {
        let model = match &explicit {
            Some(m) => m.clone(),
            None => match resonance::model_from_metadata(&inp.table.metadata) {
                Ok(Some((m, _key))) => m,
                Ok(None) => {
                    eprintln!(
                        "note: {} stores no model (metadata keys {}): resonance lines left out; pass --model MODEL.json to draw them",
                        inp.table.path.display(),
                        resonance::METADATA_KEYS.join(", ")
                    );
                    continue;
                }
                Err(e) => {
                    eprintln!(
                        "note: {}: {e:#}; resonance lines left out; pass --model MODEL.json to draw them",
                        inp.table.path.display()
                    );
                    continue;
                }
            },
        };
        let mut per_group = Vec::new();
        if let Some(g) = a.group.as_deref().filter(|g| g.contains('.')) {
            for (label, rows) in groups(inp, Some(g), &a.group_labels, a.units)? {
                let v = inp.table.column(g)?.label(rows[0]);
                // A group column that is not a model path (or an invalid value) falls back to the
                // base model below.
                if let Ok(Some(r)) = resonance::estimate(&model, &[format!("{g}={v}")]) {
                    per_group.push(((ii, label), r));
                }
            }
        }
        if per_group.is_empty() {
            match resonance::estimate(&model, &[]) {
                Ok(Some(r)) => {
                    // Without groups the input's one line is the key; with groups that are not
                    // model paths, the estimate belongs to no single line.
                    let key = if a.group.is_none() { (ii, None) } else { (ii, Some(String::new())) };
                    per_group.push((key, r));
                }
                Ok(None) => {
                    eprintln!("note: the model of {} has no rail pads: no resonance estimate", inp.table.path.display())
                }
                Err(e) => eprintln!(
                    "note: the model of {} is not valid ({e:#}): resonance lines left out",
                    inp.table.path.display()
                ),
            }
        }
        estimates.extend(per_group);
    }
    Ok(estimates)
}
