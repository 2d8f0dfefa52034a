//! # trackdyn-study
//!
//! Parametric studies over the trackdyn solver: study files, dotted parameter paths, sweep
//! expansion, stable run ids, the parallel runner, Parquet output with checkpoints and resume,
//! shards and merge. It knows no element matrices: a run is a model JSON value handed to
//! [`trackdyn_solver`], and its results come back as named columns.
//!
//! Data flow: a study file ([`spec::StudySpec`]) is checked and expanded into a
//! [`sweep::Study`] (runs built by [`run::Run::new`], with stable [`run::RunId`]s);
//! [`runner::run_study`] executes the runs not yet recorded in the output directory
//! ([`outdir::OutDir`]), checkpoints them as part files and writes `runs.parquet` ([`table`]);
//! [`merge::merge`] combines shard directories; [`refine::run_refined`] adds the refinement
//! rounds of a study with a `refine` block; [`summary`] says what a results table holds; [`estimate`] what a study will cost.
//! Every Parquet file is written and read through [`parquet_file`].
#![deny(rustdoc::broken_intra_doc_links)]

pub mod columns;
mod decimal;
pub mod error;
pub mod estimate;
pub mod history;
pub mod input;
pub mod lhs;
pub mod merge;
pub mod model_file;
pub mod outdir;
pub mod parquet_file;
pub mod path;
pub mod plan;
pub mod profile;
pub mod provenance;
pub mod refine;
pub mod run;
pub mod runner;
pub mod set_block;
pub mod shard;
pub mod single;
pub mod spec;
pub mod strict_json;
pub mod summary;
pub mod summary_text;
pub mod sweep;
pub mod table;
pub mod tally;
#[cfg(test)]
mod test_model;

pub use error::StudyError;
pub use merge::merge;
pub use refine::run_refined;
pub use run::RunId;
pub use runner::{Batch, Progress, RunOptions, Summary, run_study};
pub use shard::Shard;
pub use single::{Single, SingleOutcome};
pub use spec::StudySpec;
pub use sweep::Study;
