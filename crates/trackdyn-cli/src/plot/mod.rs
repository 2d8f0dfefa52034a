//! Plots of trackdyn's Parquet outputs: `trackdyn plot` (results against a swept parameter)
//! and `trackdyn plot-history` (a run's time histories).
//!
//! Data flow: [`trackdyn_study::columns::Table`] reads a Parquet file (columns, units, key-value metadata); the
//! command picks columns and builds a [`figure::Figure`] (panels of series, markers such as
//! the [`resonance`] speeds); [`figure::render`] draws it with plotters into PNG or SVG with
//! the embedded [`font`]. Nothing here touches the solver's internals.

pub mod bitmap;
pub mod decimate;
pub mod figure;
pub mod font;
pub mod names;
pub mod resonance;
pub mod style;
pub mod units;

/// An axis label: the name and its unit in brackets, `[–]` for dimensionless (`1`).
pub fn axis_label(name: &str, unit: &str) -> String {
    match unit {
        "" => name.to_string(),
        "1" => format!("{name} [–]"),
        u => format!("{name} [{}]", u.replace("^2", "²")),
    }
}

/// Items grouped by unit, groups in order of first appearance, items in their order: one
/// panel per unit, so that quantities of one kind share an axis.
pub fn group_by_unit<T>(items: &[T], unit: impl Fn(&T) -> &str) -> Vec<(String, Vec<&T>)> {
    let mut groups: Vec<(String, Vec<&T>)> = Vec::new();
    for it in items {
        let u = unit(it);
        match groups.iter_mut().find(|(g, _)| g == u) {
            Some((_, v)) => v.push(it),
            None => groups.push((u.to_string(), vec![it])),
        }
    }
    groups
}

/// The y label of a panel of `names` sharing `unit`: the names if short, else the unit alone
/// (the legend then tells the series apart).
pub fn panel_label(names: &[&str], unit: &str) -> String {
    let joined = names.join(", ");
    if joined.chars().count() <= 48 { axis_label(&joined, unit) } else { axis_label("value", unit) }
}

/// What the columns of a unit are, for an axis whose legend names each column.
pub fn quantity(unit: &str) -> &'static str {
    match unit {
        "m" => "deflection",
        "N" => "force",
        "m/s^2" => "acceleration",
        "rad/s^2" => "pitch acceleration",
        "m/s" => "speed",
        "N/m" => "stiffness",
        "s" => "time",
        _ => "value",
    }
}

/// A number to 4 significant digits, no trailing zeros, for legends (`53.48`, `1.177e8`).
pub fn short_number(x: f64) -> String {
    trackdyn_study::columns::significant(x, 4)
}

/// A swept value stored as text, for a legend: JSON objects and arrays without quotes, their
/// numbers as [`short_number`] writes them, null as `none` (a swept object left out, e.g. no
/// sleepers); other text as it is ([`trackdyn_study::columns::swept_text`]).
pub fn legend_value(text: &str) -> String {
    trackdyn_study::columns::swept_text(text, short_number, "none")
}

/// Parse `WIDTHxHEIGHT` in pixels, e.g. `1600x900`.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("`{s}`: expected WIDTHxHEIGHT, e.g. 1600x900"))?;
    let num = |t: &str| t.trim().parse::<u32>().map_err(|_| format!("`{s}`: expected WIDTHxHEIGHT, e.g. 1600x900"));
    Ok((num(w)?, num(h)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_and_units() {
        assert_eq!(axis_label("train.speed", "m/s"), "train.speed [m/s]");
        assert_eq!(axis_label("Impact factor", "1"), "Impact factor [–]");
        assert_eq!(axis_label("steps", ""), "steps");
        assert_eq!(panel_label(&["a_n", "b_n"], "N"), "a_n, b_n [N]");
    }

    #[test]
    fn grouping_keeps_first_appearance_order() {
        let items = [("f0", "N"), ("w", "m"), ("f1", "N")];
        let g = group_by_unit(&items, |i| i.1);
        assert_eq!(g.len(), 2);
        assert_eq!(g[0].0, "N");
        assert_eq!(g[0].1.iter().map(|i| i.0).collect::<Vec<_>>(), ["f0", "f1"]);
    }

    #[test]
    fn short_numbers() {
        assert_eq!(short_number(53.483823012), "53.48");
        assert_eq!(short_number(5.33483823012e7), "5.335e7");
        assert_eq!(short_number(1.177e8), "1.177e8");
        assert_eq!(short_number(37.0), "37");
        assert_eq!(short_number(0.6), "0.6");
    }

    #[test]
    fn swept_objects_read_as_people_write_them() {
        let sleepers = r#"{"mass":300.0,"ballast":{"stiffness":132000000.0,"damping":30000.0}}"#;
        assert_eq!(legend_value(sleepers), "{mass: 300, ballast: {stiffness: 1.32e8, damping: 30000}}");
        assert_eq!(legend_value("null"), "none");
        assert_eq!(legend_value("[1.5,2]"), "[1.5, 2]");
        // Text that is not an object, an array or null stays as it is (a quoted word too).
        assert_eq!(legend_value("hertz"), "hertz");
        assert_eq!(legend_value("\"hertz\""), "\"hertz\"");
        assert_eq!(legend_value("12"), "12");
    }

    #[test]
    fn sizes() {
        assert_eq!(parse_size("1600x900"), Ok((1600, 900)));
        assert!(parse_size("1600").is_err());
    }
}
