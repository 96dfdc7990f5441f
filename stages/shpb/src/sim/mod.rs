//! Impact simulation (`shpb.impact`): gas gun, striker, incident and
//! transmission bars as exact delay lines, an optional pulse shaper, and a
//! specimen model (`elastic`, `lumped`, `wave`, or a caller-supplied `dem`), producing the same
//! [`crate::BarRecord`] as a lab recorder plus the ground truth at the
//! specimen faces.
//!
//! Entry point: [`impact`] with [`ImpactParams`], returning an
//! [`ImpactReport`] that contains the record.

mod assemble;
mod bars;
pub mod components;
mod contact;
mod dispersive;
pub mod error;
mod grid;
pub mod gun;
mod impact;
pub mod law;
pub mod outcome;
pub mod params;
mod recorder;
pub mod report;
mod root;
mod shaper;
pub mod specimen;

pub use components::{Expansion, GunParams, RecorderParams, RodParams, ShaperParams, SolverParams};
pub use error::{ImpactError, ParamError};
pub use impact::{impact, impact_with, SpecimenFactory};
pub use outcome::{EnergySplit, FractalSummary, FragmentRow, FragmentSummary, SpecimenOutcome};
pub use params::{ImpactParams, ImpactParamsWith, NoModel, SpecimenModel, SpecimenParams};
pub use report::{GunReport, ImpactReport, ResolutionReport};
pub use specimen::{Coupling, Faces, Specimen};

#[cfg(test)]
mod tests;
