//! Units on the axes: SI as stored, or the engineering units railway engineers read (kN, mm,
//! km/h, MN/m), and column names without their unit suffix for labels.

/// The units a plot shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Units {
    /// As stored: N, m, m/s, N/m.
    Si,
    /// kN, mm (deflections), km/h, MN/m, MN/m² (foundations), kN·s/m (dampers).
    Engineering,
}

/// How a column's values are shown: the factor from stored to shown, and the shown unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    /// Shown value = stored value × factor.
    pub factor: f64,
    /// The unit of the shown value (`1` for dimensionless, empty for none).
    pub unit: String,
}

impl Units {
    /// How column `name` of unit `unit` is shown. Lengths become mm only for deflections
    /// (positions and lengths stay in m).
    pub fn show(self, name: &str, unit: &str) -> Shown {
        let keep = Shown { factor: 1.0, unit: unit.to_string() };
        if self == Units::Si {
            return keep;
        }
        let (factor, u) = match unit {
            "N" => (1e-3, "kN"),
            "m" if name.contains("deflection") => (1e3, "mm"),
            "m/s" => (3.6, "km/h"),
            "N/m" => (1e-6, "MN/m"),
            "N/m^2" | "N/m²" => (1e-6, "MN/m²"),
            "N·s/m" | "N*s/m" => (1e-3, "kN·s/m"),
            _ => return keep,
        };
        Shown { factor, unit: u.to_string() }
    }
}

/// A column name without the unit suffix its name carries (`time_s` -> `time`,
/// `wheel_0.contact_force_max_n` -> `wheel_0.contact_force_max`), for labels that give the
/// unit beside it; names without such a suffix come back as they are.
pub fn bare_name<'a>(name: &'a str, unit: &str) -> &'a str {
    let suffix = match unit {
        "s" => "_s",
        "m" => "_m",
        "N" => "_n",
        "m/s" => "_m_s",
        "m/s^2" => "_m_s2",
        "rad/s^2" => "_rad_s2",
        "N/m" => "_n_m",
        "Hz" => "_hz",
        _ => return name,
    };
    name.strip_suffix(suffix).filter(|b| !b.is_empty()).unwrap_or(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engineering_units_scale_by_their_definitions() {
        let e = Units::Engineering;
        // 1 kN = 1000 N; 1 mm = 1e-3 m; 1 km/h = 1/3.6 m/s; 1 MN/m = 1e6 N/m.
        assert_eq!(e.show("contact_force_max_n", "N"), Shown { factor: 1e-3, unit: "kN".into() });
        assert_eq!(e.show("rail_deflection_max_m", "m"), Shown { factor: 1e3, unit: "mm".into() });
        assert_eq!(e.show("front_position_m", "m"), Shown { factor: 1.0, unit: "m".into() });
        assert_eq!(e.show("train.speed", "m/s"), Shown { factor: 3.6, unit: "km/h".into() });
        assert_eq!(e.show("track.pads.stiffness", "N/m"), Shown { factor: 1e-6, unit: "MN/m".into() });
        assert_eq!(e.show("impact_factor", "1").factor, 1.0);
        assert_eq!(Units::Si.show("contact_force_max_n", "N").unit, "N");
    }

    #[test]
    fn bare_names_drop_the_unit_suffix_only() {
        assert_eq!(bare_name("time_s", "s"), "time");
        assert_eq!(bare_name("wheel_0.contact_force_n", "N"), "wheel_0.contact_force");
        assert_eq!(bare_name("vehicle_0.sprung_acceleration_m_s2", "m/s^2"), "vehicle_0.sprung_acceleration");
        assert_eq!(bare_name("train.speed", "m/s"), "train.speed");
        assert_eq!(bare_name("impact_factor", "1"), "impact_factor");
    }
}
