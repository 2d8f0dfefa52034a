//! `trackdyn plot DIR --peaks --x PARAM`: the extrema a study's `refine` block located (as
//! `trackdyn summary` reports them), drawn against another swept parameter: where each
//! extremum is along the refined parameter (top panel, e.g. the resonant speed) and how high
//! it is (bottom panel, e.g. the peak impact factor), one line per result column and kind.
//! Where a combination of the parameters has several extrema (`top` > 1), the most extreme
//! one is drawn.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::bail;
use serde_json::Value;

use crate::commands::summary::peaks_of;
use crate::plot::figure::{Panel, Series};
use crate::plot::names::or_code;
use crate::plot::units::{Units, bare_name};
use crate::plot::{axis_label, short_number};
use trackdyn_study::columns::Table;

/// A line of the figure: result column, kind (`max`, `min`) and the other parameters' values;
/// it maps the bits of each x value to (x, location, height), the most extreme kept.
type LineKey = (String, String, String);

/// The two panels (location, height) and the title of the peaks of `dir` against `x`.
pub fn panels(dir: &Path, table: &Table, x: &str, ys: &[String], units: Units) -> anyhow::Result<(Vec<Panel>, String)> {
    let peaks = peaks_of(dir, ys)?;
    let Some(refined) = peaks.first().and_then(|p| p["parameter"].as_str()).map(str::to_string) else {
        bail!("{} has no refined extrema: --peaks needs a study with a `refine` block", dir.display());
    };
    if x == refined {
        bail!("--x {x} is the refined parameter: give another swept parameter, e.g. --x track.pads.stiffness");
    }
    let x_col = table.numeric_column(x)?;
    let x_shown = units.show(x, &x_col.unit);
    let loc_col = table.numeric_column(&refined)?;
    let loc_shown = units.show(&refined, &loc_col.unit);
    let mut lines: BTreeMap<LineKey, BTreeMap<u64, (f64, f64, f64)>> = BTreeMap::new();
    for p in &peaks {
        let (Some(col), Some(kind)) = (p["column"].as_str(), p["kind"].as_str()) else { continue };
        let at = p["at"].as_object().cloned().unwrap_or_default();
        let Some(xv) = at.get(x).and_then(Value::as_f64) else {
            bail!(
                "--x {x} is not a swept parameter beside {refined} (the peaks are per {:?})",
                at.keys().collect::<Vec<_>>()
            );
        };
        let rest: Vec<String> =
            at.iter().filter(|(k, _)| *k != x).map(|(k, v)| format!("{} = {v}", or_code(k))).collect();
        let (Some(loc), Some(h)) = (p["location"].as_f64(), p["height"].as_f64()) else { continue };
        let slot = lines.entry((col.to_string(), kind.to_string(), rest.join(", "))).or_default();
        let better = |old: f64| if kind == "min" { h < old } else { h > old };
        match slot.get(&xv.to_bits()) {
            Some(&(_, _, old)) if !better(old) => {}
            _ => {
                slot.insert(xv.to_bits(), (xv, loc, h));
            }
        }
    }
    let (mut at_series, mut height_series) = (Vec::new(), Vec::new());
    let mut height_unit = String::new();
    for ((col, kind, rest), pts) in &lines {
        let c = table.numeric_column(col)?;
        let h_shown = units.show(col, &c.unit);
        height_unit = h_shown.unit.clone();
        let mut label = format!("{} ({kind})", or_code(bare_name(col, &c.unit)));
        if !rest.is_empty() {
            label.push_str(&format!(", {rest}"));
        }
        let mut loc: Vec<(f64, f64)> =
            pts.values().map(|&(x, l, _)| (x * x_shown.factor, l * loc_shown.factor)).collect();
        let mut hgt: Vec<(f64, f64)> =
            pts.values().map(|&(x, _, h)| (x * x_shown.factor, h * h_shown.factor)).collect();
        loc.sort_by(|a, b| a.0.total_cmp(&b.0));
        hgt.sort_by(|a, b| a.0.total_cmp(&b.0));
        at_series.push(Series { label: label.clone(), points: loc });
        height_series.push(Series { label, points: hgt });
    }
    let loc_name = format!("{} of the extremum", or_code(bare_name(&refined, &loc_col.unit)));
    let loc_label = axis_label(&loc_name, &loc_shown.unit);
    let h_label = axis_label("Height of the extremum", &height_unit);
    let title = format!(
        "Refined extrema against {} ({} of them)",
        or_code(bare_name(x, &x_col.unit)).to_lowercase(),
        short_number(peaks.len() as f64)
    );
    Ok((
        vec![
            Panel { y_label: loc_label.clone(), y_label_short: loc_label, series: at_series },
            Panel { y_label: h_label.clone(), y_label_short: h_label, series: height_series },
        ],
        title,
    ))
}
