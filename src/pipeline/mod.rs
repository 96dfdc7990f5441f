//! Pipeline files: the spanned TOML tree, the declared model, the graph
//! checks, `$axis` substitution, and the check-and-expand step that seals a
//! [`check::Plan`].
#![allow(
    clippy::result_large_err,
    reason = "a Diagnostic (file, line, key, source snippet) is returned once per bad pipeline file, never on a hot path; boxing it would buy nothing"
)]

pub mod check;
pub mod diag;
pub mod files;
pub mod graph;
pub mod limits;
pub mod model;
pub mod preset;
pub mod subst;
pub mod table;
pub mod tree;

pub use check::{check, check_with, Instance, Plan, Wire};
pub use diag::Diagnostic;
pub use files::{DiskFiles, FileSource};
pub use limits::Limits;
pub use model::{parse, PipelineDecl, Source};
#[cfg(test)]
mod fuzz_tests;
#[cfg(test)]
mod schedule_tests;
#[cfg(test)]
pub(crate) mod tests;
