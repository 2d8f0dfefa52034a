//! `trackdyn plot-history`: the time histories of one run (`simulate --history`) as stacked
//! panels, one per unit: rail deflection, contact forces, body accelerations.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;

use crate::plot::figure::{self, Figure, LegendPosition, Panel, Series};
use crate::plot::table::{Column, Table, format_number};
use crate::plot::{axis_label, group_by_unit, parse_size};

/// Columns of a history file that are axes, not histories.
const AXES: [&str; 2] = ["time_s", "front_position_m"];

/// Plot the time histories of one run, to PNG or SVG.
///
/// HIST is the Parquet file written by `trackdyn simulate MODEL --history HIST.parquet`: one
/// row per time step, columns `time_s`, `front_position_m`, `rail_deflection_m` at the probe
/// (and `rail_deflection_at_X_m` for each `output.history_points` entry),
/// `wheel_J.contact_force_n` per wheel and, per vehicle body, `vehicle_I.sprung_acceleration_m_s2`
/// (car body or sprung mass), `vehicle_I.bogie_K_acceleration_m_s2` and their pitch twins
/// `…_pitch_acceleration_rad_s2`; wheels, bogies and vehicles count from 0, and each history is
/// named like its result column in runs.parquet (`wheel_0.contact_force_max_n`).
///
/// By default every history is drawn against time, one stacked panel per unit (deflection [m],
/// force [N], acceleration [m/s^2], ...); pick some with --y. Long histories are thinned for
/// drawing so that every maximum and minimum is kept.
///
/// Run `trackdyn plot-history --help` for examples.
#[derive(clap::Args)]
#[command(after_long_help = EXAMPLES)]
pub struct Args {
    /// History file (Parquet) written by `trackdyn simulate --history`.
    #[arg(value_name = "HIST")]
    input: PathBuf,
    /// Column for the x axis: `time_s` or `front_position_m` (position of the leading wheel).
    #[arg(long, value_name = "COLUMN", default_value = "time_s")]
    x: String,
    /// History to draw, e.g. `rail_deflection_m`, `wheel_0.contact_force_n`. Repeatable;
    /// default: every column but the axes.
    #[arg(long = "y", value_name = "COLUMN")]
    ys: Vec<String>,
    /// Output image; the format follows the extension: FILE.png or FILE.svg.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: PathBuf,
    /// Title (default: the file name and the train speed stored with it).
    #[arg(long)]
    title: Option<String>,
    /// Legend position.
    #[arg(long, value_enum, value_name = "WHERE", default_value = "upper-right")]
    legend: LegendPosition,
    /// Image size in pixels [default: 1200x800, taller with stacked panels].
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    size: Option<(u32, u32)>,
}

const EXAMPLES: &str = "\
Examples:
  # one run at the first resonance speed, with its histories
  trackdyn simulate studies/seed-report/model.json --set train.speed=37 --history h37.parquet
  trackdyn plot-history h37.parquet -o h37.png

  # the leading wheel's contact force against its position on the track
  trackdyn plot-history h37.parquet --x front_position_m --y wheel_0.contact_force_n -o f37.svg";

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    figure::Format::of(&a.output)?;
    if a.input.is_dir() {
        bail!(
            "{} is a folder: give the history file written by `trackdyn simulate MODEL --history HIST.parquet`",
            a.input.display()
        );
    }
    if !a.input.exists() {
        bail!(
            "{} does not exist: write it with `trackdyn simulate MODEL --history {}`",
            a.input.display(),
            a.input.display()
        );
    }
    let table = Table::read(&a.input)?;
    if table.columns.iter().any(|c| c.name == "run_id") {
        bail!(
            "{} is a table of runs, not a history: plot it with `trackdyn plot {}`",
            a.input.display(),
            a.input.display()
        );
    }
    let x = table.numeric_column(&a.x)?;
    let ys: Vec<&Column> = if a.ys.is_empty() {
        table.columns.iter().filter(|c| c.is_numeric() && !AXES.contains(&c.name.as_str()) && c.name != a.x).collect()
    } else {
        a.ys.iter().map(|y| table.numeric_column(y)).collect::<anyhow::Result<_>>()?
    };
    if ys.is_empty() {
        bail!("{} holds no history besides the axes {}", a.input.display(), AXES.join(", "));
    }
    if table.rows == 0 {
        bail!("{} has no time steps", a.input.display());
    }

    let mut panels = Vec::new();
    let mut dropped = 0usize;
    for (unit, cols) in group_by_unit(&ys, |c| c.unit.as_str()) {
        let series = cols
            .iter()
            .map(|c| {
                let points: Vec<(f64, f64)> = (0..table.rows)
                    .filter_map(|r| Some((x.number(r)?, c.number(r)?)))
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                dropped += table.rows - points.len();
                Series { label: c.name.clone(), points }
            })
            .collect();
        panels.push(Panel { y_label: axis_label(quantity(&unit), &unit), series });
    }

    let fig = Figure {
        title: a.title.clone().unwrap_or_else(|| default_title(&table)),
        x_label: axis_label(&x.name, &x.unit),
        panels,
        markers: Vec::new(),
        marker_legend: None,
        legend: a.legend,
    };
    let size = a.size.unwrap_or_else(|| figure::default_size(fig.panels.len()));
    figure::render(&fig, &a.output, size)?;
    let n: usize = fig.panels.iter().map(|p| p.series.len()).sum();
    eprintln!(
        "wrote {}: {n} histories of {} time steps in {} panels",
        a.output.display(),
        table.rows,
        fig.panels.len()
    );
    if dropped > 0 {
        eprintln!("left out {dropped} samples with a null or non-finite value");
    }
    Ok(ExitCode::SUCCESS)
}

/// What the histories of a unit are, for the y axis (the legend names each column): column
/// names such as `vehicle_0.sprung_acceleration_m_s2` are too long for a stacked panel's axis.
fn quantity(unit: &str) -> &'static str {
    match unit {
        "m" => "deflection",
        "N" => "contact force",
        "m/s^2" => "acceleration",
        "rad/s^2" => "pitch acceleration",
        _ => "value",
    }
}

/// `time histories: FILE` and, where the file stores its model, the train speed.
fn default_title(t: &Table) -> String {
    let name = t.path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let speed = t
        .metadata
        .get("trackdyn.model")
        .and_then(|m| serde_json::from_str::<serde_json::Value>(m).ok())
        .and_then(|m| m.pointer("/train/speed")?.as_f64());
    match speed {
        Some(v) => format!("time histories: {name} (train.speed = {} m/s)", format_number(v)),
        None => format!("time histories: {name}"),
    }
}
