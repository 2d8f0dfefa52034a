//! `trackdyn resonance`: the report's loaded-track resonance estimate (eq. 5–7).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use trackdyn_study::model_file;

/// Print the loaded-track resonance estimate of the report (eq. 5–7).
///
/// k_tr = 2(4·EI·k_f³)^¼, m_tr = 3m(EI/k_tr)^⅓, f = √(k_tr/(m_tr + m_w))/2π with
/// k_f = K_spr/L_spr, and the resonant speeds V_res = n·L_spr·f (effective pad spacing n·L_spr)
/// beside the pad-passing harmonics V = L_spr·f/n, for n = 1, 2, 3.
#[derive(clap::Args)]
pub struct Args {
    /// Model or study file (JSON, or TOML when it ends in `.toml`).
    file: PathBuf,
    /// Override a parameter by dotted path. Repeatable.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    sets: Vec<String>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let model = model_file::load_model(&a.file, &a.sets)?;
    let Some(r) = model.resonance() else { bail!("the model has no rail pads: the estimate needs k_f = K_spr/L_spr") };
    let ns = [1u32, 2, 3];
    if a.json {
        let v = serde_json::json!({
            "k_f_n_m2": r.k_f, "k_tr_n_m": r.k_tr, "m_tr_kg": r.m_tr, "m_w_kg": r.m_w,
            "frequency_hz": r.frequency, "pad_spacing_m": r.spacing,
            "resonant_speeds_m_s": ns.iter().map(|&n| serde_json::json!({"n": n, "speed_m_s": r.speed(n), "speed_km_h": 3.6 * r.speed(n)})).collect::<Vec<_>>(),
            "pad_passing_harmonics_m_s": ns.iter().map(|&n| serde_json::json!({"n": n, "speed_m_s": r.harmonic_speed(n), "speed_km_h": 3.6 * r.harmonic_speed(n)})).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!("loaded-track resonance (report eq. 5-7)");
    println!("  k_f  = K_spr/L_spr          {:>12.5e} N/m^2", r.k_f);
    println!("  k_tr = 2(4 EI k_f^3)^(1/4)  {:>12.5e} N/m", r.k_tr);
    println!("  m_tr = 3m (EI/k_tr)^(1/3)   {:>12.3} kg", r.m_tr);
    println!("  m_w  (heaviest wheel)       {:>12.3} kg", r.m_w);
    println!("  f_w/t                       {:>12.3} Hz", r.frequency);
    println!();
    println!("  n   L_e = n L_spr [m]   V_res [m/s]   [km/h]   harmonic L_spr f/n [m/s]");
    for n in ns {
        println!(
            "  {n}   {:>17.3}   {:>11.2}   {:>6.1}   {:>24.2}",
            f64::from(n) * r.spacing,
            r.speed(n),
            3.6 * r.speed(n),
            r.harmonic_speed(n)
        );
    }
    Ok(ExitCode::SUCCESS)
}
