//! Errors of the energy stages.

use thiserror::Error;

pub use frostrock_params::ParamError;

/// Why an energy balance or trend could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EnergyError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The processed test cannot be integrated (empty, ragged or non-finite pulses, bad bars).
    #[error("bad processed test: {0}")]
    BadInput(String),
    /// The incident pulse carries no energy, so no share of it is defined.
    #[error("no incident energy in the window ({0}); the split E_a/E_i is undefined")]
    NoIncidentEnergy(String),
    /// A trend needs at least two tests.
    #[error("a trend needs at least 2 tests, got {0}")]
    TooFewPoints(usize),
    /// All tests have the same incident energy: the line against E_i has no slope.
    #[error("all {count} tests have the same incident energy {incident_j} J: no line against E_i can be fitted (vary the striker speed)")]
    IdenticalIncident {
        /// Number of tests.
        count: usize,
        /// Their common incident energy, J.
        incident_j: f64,
    },
}
