//! frostrock: the runner and CLI. Pipeline files are parsed and checked into
//! a sealed plan ([`pipeline`]), run against a content-addressed [`cache`]
//! ([`exec`]), recorded into an MCAP [`log`], and summarised in a
//! [`report`]. Stage kinds plug in through [`stage::Stage`]; their adapters
//! live in [`adapters`].
#![warn(missing_docs)]

pub mod adapters;
pub mod artifact;
pub mod bench;
pub mod cache;
pub mod cli;
pub mod clock;
pub mod error;
pub mod eta;
pub mod exec;
pub mod export;
pub mod huge_pages;
pub mod inspect;
pub mod log;
pub mod memo;
pub mod observe;
pub mod pipeline;
pub mod progress;
pub mod replay;
pub mod report;
pub mod report_build;
pub mod report_ctx;
pub mod run;
pub mod sections;
#[cfg(test)]
mod seeded_runner;
pub mod slurm;
pub mod stage;
pub mod stage_error;
pub mod stages_doc;
