//! Coupling between the scales, where one stage crate's model runs inside
//! another's: the DEM specimen between the Hopkinson bars
//! ([`dem_in_bar`], [`dem_impact`]), a static test's modulus and strength
//! as the bar's continuum specimen ([`static_specimen`]), and the pore
//! stage's states as the DEM freezing path ([`pore_path`]). The stage
//! crates know nothing of each other; this crate knows them, and nothing of
//! the runner.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod dem_impact;
pub mod dem_in_bar;
pub mod pore_path;
pub mod static_specimen;

pub use dem_impact::{dem_impact, CouplingError, DemImpactParams};
pub use dem_in_bar::{outcome, DemInBar};
pub use pore_path::freeze_path;
pub use static_specimen::specimen_from_static_test;
