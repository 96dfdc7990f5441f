//! Coupling between the scales, where one stage crate's model runs inside
//! another's: the DEM specimen between the Hopkinson bars
//! ([`dem_in_bar`], [`dem_impact`]), and a static test's modulus and
//! strength as the bar's continuum specimen ([`static_specimen`]). The DEM
//! and bar crates know nothing of each other; this crate knows both, and
//! nothing of the runner.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod dem_impact;
pub mod dem_in_bar;
pub mod static_specimen;

pub use dem_impact::{dem_impact, CouplingError};
pub use dem_in_bar::{outcome, DemInBar};
pub use static_specimen::specimen_from_static_test;
