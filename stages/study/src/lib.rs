//! The study across scales: what the pore, specimen, bar, energy and
//! blasting stages found over the matrix of rock states, set beside the
//! study's lab figures, and the same case compared at several fidelity
//! levels.
//!
//! Stage kinds and their functions (see docs/stage-contract.md):
//! - `study.summary`: [`summarise`] with [`SummaryParams`] (its
//!   [`StudyTargets`] are the lab's figures) → [`StudySummary`];
//! - `study.fidelity`: [`fidelity::study`] with [`FidelityParams`] →
//!   [`FidelityStudy`]; [`fidelity::exclusive_times`] joins each level's
//!   wall time for the report.
//!
//! Layers: [`rows`], [`targets`], [`params`] and [`fidelity::types`] hold
//! types; [`case`], [`summary`], [`gain`], [`eta`], [`brief`] and the
//! fidelity functions compute from them; nothing here builds a report.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod brief;
pub mod case;
pub mod error;
pub mod eta;
pub mod fidelity;
pub mod gain;
pub mod labelled;
pub mod params;
pub mod rows;
pub mod summary;
pub mod targets;

pub use error::StudyError;
pub use fidelity::{FidelityParams, FidelityStudy, Level, Quantity};
pub use labelled::Labelled;
pub use params::SummaryParams;
pub use rows::{
    BarRow, BriefRow, Case, FitRow, Fragments, FrozenGainRow, PerStateRow, PoreRow, SpecimenRow,
    StudySummary,
};
pub use summary::{summarise, BarTest, SummaryInputs};
pub use targets::{RateTarget, StudyTargets, UcsTarget};
