//! Results of one run (report §4–5): plain data, with the column names and units the study
//! runner writes to Parquet and `trackdyn simulate` prints.

use serde::Serialize;

/// Results of one wheel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelResult {
    /// Distance behind the train front [m].
    pub offset_m: f64,
    /// Static wheel load [N].
    pub contact_force_static_n: f64,
    /// Largest contact force while the wheel is in the evaluation window [N].
    pub contact_force_max_n: f64,
    /// Smallest contact force in the window [N]; negative means the wheel would lift off.
    pub contact_force_min_n: f64,
    /// max / static − 1 in the window [-].
    pub contact_force_increase: f64,
    /// Largest contact force over the whole passage, the transients of entering and leaving the
    /// meshed track included [N].
    pub contact_force_max_whole_n: f64,
    /// Largest low-pass filtered contact force in the window [N] (NaN without a filter).
    pub contact_force_max_filtered_n: f64,
}

/// Results of one vehicle of the assembled train (a consist gives one per car).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleResult {
    /// `moving_force`, `moving_mass`, `sprung_mass`, `bogie`, `car`, `hslm_a`.
    pub kind: &'static str,
    /// Offset of its front behind the train front [m].
    pub offset_m: f64,
    /// Largest |acceleration| of its sprung body (car body at its centre of mass, or sprung
    /// mass) while the body is in the evaluation window [m/s²] (NaN when it has none): the
    /// riding-comfort indicator.
    pub sprung_acceleration_max_m_s2: f64,
    /// The same over the whole passage [m/s²].
    pub sprung_acceleration_max_whole_m_s2: f64,
    /// Largest |bounce acceleration| of its bogie frames while in the window [m/s²] (NaN when
    /// it has none).
    pub bogie_acceleration_max_m_s2: f64,
}

/// Results of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Results {
    /// Impact factor I = (R_d − R_s)/R_s at the probe [-].
    pub impact_factor: f64,
    /// R_d: largest dynamic rail deflection at the probe [m].
    pub rail_deflection_max_m: f64,
    /// R_s: largest static rail deflection at the probe under the static wheel loads over all
    /// train positions (influence line) [m].
    pub rail_deflection_static_m: f64,
    /// Largest contact force of any wheel in the evaluation window [N].
    pub contact_force_max_n: f64,
    /// Smallest contact force of any wheel in the window [N].
    pub contact_force_min_n: f64,
    /// Largest static wheel load [N].
    pub contact_force_static_n: f64,
    /// Largest per-wheel (max / static − 1) in the window [-].
    pub contact_force_increase: f64,
    /// Largest contact force over the whole passage, end transients included [N].
    pub contact_force_max_whole_n: f64,
    /// Smallest contact force over the whole passage [N].
    pub contact_force_min_whole_n: f64,
    /// Largest per-wheel (max / static − 1) over the whole passage [-].
    pub contact_force_increase_whole: f64,
    /// Largest filtered contact force in the window [N] (NaN without a filter).
    pub contact_force_max_filtered_n: f64,
    /// Largest per-wheel (filtered max / static − 1) in the window [-] (NaN without a filter).
    pub contact_force_increase_filtered: f64,
    /// True when some wheel's contact force went negative (would-be loss of contact).
    pub loss_of_contact: bool,
    /// Largest |acceleration| of a sprung body (sprung mass or car body) while its vehicle is
    /// centred in the window [m/s²].
    pub sprung_acceleration_max_m_s2: f64,
    /// The same over the whole passage [m/s²].
    pub sprung_acceleration_max_whole_m_s2: f64,
    /// Largest |bounce acceleration| of a bogie frame while it is centred in the window
    /// [m/s²] (NaN without bogies).
    pub bogie_acceleration_max_m_s2: f64,
    /// Largest compressive pad force of the pads in the window [N].
    pub pad_force_max_n: f64,
    /// Largest slab deflection of the slab nodes in the window [m].
    pub slab_deflection_max_m: f64,
    /// Largest foundation load per length (k·w + c·ẇ) of the nodes in the window [N/m].
    pub foundation_load_max_n_m: f64,
    /// Evaluation window start [m].
    pub window_start_m: f64,
    /// Evaluation window end [m].
    pub window_end_m: f64,
    /// Time steps taken.
    pub steps: u64,
    /// Time step [s].
    pub dt_s: f64,
    /// High-frequency spectral radius ρ∞ of the integrator [-]: 1 is Newmark's average
    /// acceleration, below 1 HHT-α (`solver.spectral_radius`).
    pub spectral_radius: f64,
    /// Number of track DOFs.
    pub dof: u64,
    /// Per-wheel results.
    pub wheels: Vec<WheelResult>,
    /// Per-vehicle results.
    pub vehicles: Vec<VehicleResult>,
}

/// The value of one result column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A float.
    F64(f64),
    /// A count.
    U64(u64),
    /// A flag.
    Bool(bool),
}

/// One named result column: name (with unit suffix), unit, value.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Column name, e.g. `contact_force_max_n`.
    pub name: &'static str,
    /// Unit, e.g. `N`; `1` for dimensionless.
    pub unit: &'static str,
    /// The value.
    pub value: Value,
}

impl Results {
    /// The scalar results as named columns, in a fixed order.
    pub fn columns(&self) -> Vec<Column> {
        use Value::*;
        let c = |name, unit, value| Column { name, unit, value };
        vec![
            c("impact_factor", "1", F64(self.impact_factor)),
            c("rail_deflection_max_m", "m", F64(self.rail_deflection_max_m)),
            c("rail_deflection_static_m", "m", F64(self.rail_deflection_static_m)),
            c("contact_force_max_n", "N", F64(self.contact_force_max_n)),
            c("contact_force_min_n", "N", F64(self.contact_force_min_n)),
            c("contact_force_static_n", "N", F64(self.contact_force_static_n)),
            c("contact_force_increase", "1", F64(self.contact_force_increase)),
            c("contact_force_max_whole_n", "N", F64(self.contact_force_max_whole_n)),
            c("contact_force_min_whole_n", "N", F64(self.contact_force_min_whole_n)),
            c("contact_force_increase_whole", "1", F64(self.contact_force_increase_whole)),
            c("contact_force_max_filtered_n", "N", F64(self.contact_force_max_filtered_n)),
            c("contact_force_increase_filtered", "1", F64(self.contact_force_increase_filtered)),
            c("loss_of_contact", "1", Bool(self.loss_of_contact)),
            c("sprung_acceleration_max_m_s2", "m/s^2", F64(self.sprung_acceleration_max_m_s2)),
            c("sprung_acceleration_max_whole_m_s2", "m/s^2", F64(self.sprung_acceleration_max_whole_m_s2)),
            c("bogie_acceleration_max_m_s2", "m/s^2", F64(self.bogie_acceleration_max_m_s2)),
            c("pad_force_max_n", "N", F64(self.pad_force_max_n)),
            c("slab_deflection_max_m", "m", F64(self.slab_deflection_max_m)),
            c("foundation_load_max_n_m", "N/m", F64(self.foundation_load_max_n_m)),
            c("window_start_m", "m", F64(self.window_start_m)),
            c("window_end_m", "m", F64(self.window_end_m)),
            c("steps", "1", U64(self.steps)),
            c("dt_s", "s", F64(self.dt_s)),
            c("spectral_radius", "1", F64(self.spectral_radius)),
            c("dof", "1", U64(self.dof)),
        ]
    }

    /// Per-wheel and per-vehicle results as named columns: `wheel_{j}.contact_force_max_n`
    /// etc., then, for vehicles with bodies, `vehicle_{i}.sprung_acceleration_max_m_s2` (car
    /// body or sprung mass; riding comfort) and, for vehicles with bogies,
    /// `vehicle_{i}.bogie_acceleration_max_m_s2`. Their number depends on the train, so a table
    /// over runs with different trains takes the union of the names.
    pub fn extra_columns(&self) -> Vec<(String, &'static str, f64)> {
        let mut v = Vec::with_capacity(self.wheels.len() * 5);
        for (j, w) in self.wheels.iter().enumerate() {
            v.push((format!("wheel_{j}.contact_force_max_n"), "N", w.contact_force_max_n));
            v.push((format!("wheel_{j}.contact_force_min_n"), "N", w.contact_force_min_n));
            v.push((format!("wheel_{j}.contact_force_static_n"), "N", w.contact_force_static_n));
            v.push((format!("wheel_{j}.contact_force_increase"), "1", w.contact_force_increase));
            v.push((format!("wheel_{j}.contact_force_max_whole_n"), "N", w.contact_force_max_whole_n));
        }
        for (i, r) in self.vehicles.iter().enumerate() {
            if matches!(r.kind, "sprung_mass" | "car") {
                v.push((format!("vehicle_{i}.sprung_acceleration_max_m_s2"), "m/s^2", r.sprung_acceleration_max_m_s2));
                v.push((
                    format!("vehicle_{i}.sprung_acceleration_max_whole_m_s2"),
                    "m/s^2",
                    r.sprung_acceleration_max_whole_m_s2,
                ));
            }
            if matches!(r.kind, "bogie" | "car") {
                v.push((format!("vehicle_{i}.bogie_acceleration_max_m_s2"), "m/s^2", r.bogie_acceleration_max_m_s2));
            }
        }
        v
    }

    /// Names and units of [`Results::columns`], without running anything.
    pub fn column_names() -> Vec<(&'static str, &'static str)> {
        let empty = Results {
            impact_factor: 0.0,
            rail_deflection_max_m: 0.0,
            rail_deflection_static_m: 0.0,
            contact_force_max_n: 0.0,
            contact_force_min_n: 0.0,
            contact_force_static_n: 0.0,
            contact_force_increase: 0.0,
            contact_force_max_whole_n: 0.0,
            contact_force_min_whole_n: 0.0,
            contact_force_increase_whole: 0.0,
            contact_force_max_filtered_n: 0.0,
            contact_force_increase_filtered: 0.0,
            loss_of_contact: false,
            sprung_acceleration_max_m_s2: 0.0,
            sprung_acceleration_max_whole_m_s2: 0.0,
            bogie_acceleration_max_m_s2: 0.0,
            pad_force_max_n: 0.0,
            slab_deflection_max_m: 0.0,
            foundation_load_max_n_m: 0.0,
            window_start_m: 0.0,
            window_end_m: 0.0,
            steps: 0,
            dt_s: 0.0,
            spectral_radius: 1.0,
            dof: 0,
            wheels: vec![],
            vehicles: vec![],
        };
        empty.columns().into_iter().map(|c| (c.name, c.unit)).collect()
    }
}
