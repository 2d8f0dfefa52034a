//! Readable names of columns for axis labels, legends and titles: `train.speed` → "Train
//! speed", `impact_factor` → "Impact factor". A per-wheel or per-vehicle column reads as its
//! quantity followed by the wheel or vehicle (`wheel_1.contact_force_n` → "Contact force,
//! wheel 1"). A name the table does not hold comes back as it is (the code name is still
//! unambiguous); `--xlabel`/`--ylabel` replace any label.

/// Column or parameter (without the unit suffix, see [`super::units::bare_name`]) and its
/// readable name.
const NAMES: &[(&str, &str)] = &[
    // Parameters.
    ("train.speed", "Train speed"),
    ("train.start_position", "Train start position"),
    ("train.vehicles[0].load", "Static load of vehicle 0"),
    ("track.length", "Track length"),
    ("track.rail.bending_stiffness", "Rail bending stiffness"),
    ("track.rail.mass_per_length", "Rail mass per length"),
    ("track.pads.stiffness", "Pad stiffness"),
    ("track.pads.damping", "Pad damping"),
    ("track.pads.spacing", "Pad spacing"),
    ("track.slab.bending_stiffness", "Slab bending stiffness"),
    ("track.slab.mass_per_length", "Slab mass per length"),
    ("track.slab.panel_length", "Slab panel length"),
    ("track.foundation.stiffness", "Foundation stiffness"),
    ("track.foundation.damping", "Foundation damping"),
    ("track.irregularity.seed", "Roughness seed"),
    ("track.irregularity.depth", "Dip depth"),
    ("track.irregularity.length", "Dip length"),
    ("train.contact.wheel_radius", "Wheel radius"),
    ("train.contact.stiffness", "Contact stiffness"),
    ("train.contact.coefficient", "Hertz coefficient"),
    // Results (names without their unit suffix).
    ("impact_factor", "Impact factor"),
    ("rail_deflection_max", "Maximum rail deflection"),
    ("rail_deflection_static", "Static rail deflection"),
    ("contact_force_max", "Maximum contact force"),
    ("contact_force_min", "Minimum contact force"),
    ("contact_force_static", "Static wheel load"),
    ("contact_force_increase", "Contact-force increase"),
    ("contact_force_max_whole", "Maximum contact force (whole run)"),
    ("contact_force_min_whole", "Minimum contact force (whole run)"),
    ("contact_force_increase_whole", "Contact-force increase (whole run)"),
    ("contact_force_max_filtered", "Maximum filtered contact force"),
    ("contact_force_increase_filtered", "Filtered contact-force increase"),
    ("loss_of_contact", "Loss of contact"),
    ("contact_loss_duration", "Duration of contact loss"),
    ("contact_losses", "Contact losses"),
    ("irregularity_rms", "Roughness RMS"),
    ("sprung_acceleration_max", "Maximum sprung-mass acceleration"),
    ("sprung_acceleration_max_whole", "Maximum sprung-mass acceleration (whole run)"),
    ("bogie_acceleration_max", "Maximum bogie acceleration"),
    ("pad_force_max", "Maximum pad force"),
    ("slab_deflection_max", "Maximum slab deflection"),
    ("foundation_load_max", "Maximum foundation load"),
    ("steps", "Time steps"),
    ("dt", "Time step"),
    ("wall_time", "Wall time"),
    // Histories.
    ("time", "Time"),
    ("front_position", "Train front position"),
    ("rail_deflection", "Rail deflection"),
    ("contact_force", "Contact force"),
    ("sprung_acceleration", "Sprung-mass acceleration"),
];

/// The readable name of `bare` (a column name without its unit suffix); `None` if the table
/// has none.
pub fn readable(bare: &str) -> Option<String> {
    if let Some((_, r)) = NAMES.iter().find(|(n, _)| *n == bare) {
        return Some((*r).to_string());
    }
    let (owner, rest) = bare.split_once('.')?;
    let (kind, index) = owner.rsplit_once('_')?;
    if !matches!(kind, "wheel" | "vehicle") || index.parse::<usize>().is_err() {
        return None;
    }
    let quantity = NAMES.iter().find(|(n, _)| *n == rest)?.1;
    Some(format!("{quantity}, {kind} {index}"))
}

/// The readable name of `bare`, or `bare` itself.
pub fn or_code(bare: &str) -> String {
    readable(bare).unwrap_or_else(|| bare.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_from_the_table_and_per_wheel_columns() {
        assert_eq!(readable("train.speed").as_deref(), Some("Train speed"));
        assert_eq!(readable("impact_factor").as_deref(), Some("Impact factor"));
        assert_eq!(readable("wheel_1.contact_force").as_deref(), Some("Contact force, wheel 1"));
        assert_eq!(
            readable("vehicle_0.sprung_acceleration_max").as_deref(),
            Some("Maximum sprung-mass acceleration, vehicle 0")
        );
        assert_eq!(readable("wheel_x.contact_force"), None);
        assert_eq!(or_code("refine_round"), "refine_round");
    }

    #[test]
    fn every_name_is_listed_once() {
        let mut names: Vec<&str> = NAMES.iter().map(|n| n.0).collect();
        names.sort_unstable();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n, "a name is listed twice");
    }
}
