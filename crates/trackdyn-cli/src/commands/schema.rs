//! `trackdyn schema`: the JSON Schema of the study or the model file format.

use std::process::ExitCode;

/// Print the JSON Schema of the study file format, or with --model of the model file format
/// (generated from the Rust types; committed as studies/study.schema.json and
/// studies/model.schema.json). Editors that read `"$schema"` keys validate and complete files
/// with them: `"$schema": "../study.schema.json"` in a study, `"../model.schema.json"` in a
/// model file.
#[derive(clap::Args)]
pub struct Args {
    /// The model file format instead of the study file format.
    #[arg(long)]
    model: bool,
}

/// Run the command.
pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    if a.model {
        print!("{}", trackdyn_study::spec::model_schema_json());
    } else {
        print!("{}", trackdyn_study::spec::schema_json());
    }
    Ok(ExitCode::SUCCESS)
}
