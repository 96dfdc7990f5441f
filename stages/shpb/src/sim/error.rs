//! Errors of the impact simulation: [`ParamError`] (the params kit's) names
//! the offending parameter (its TOML key) and its allowed range;
//! [`ImpactError`] is what [`super::impact`] returns.

use thiserror::Error;

pub use frostrock_params::ParamError;

/// Why an impact could not be simulated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ImpactError {
    /// A parameter is out of range (including a gas pressure beyond the
    /// gun's rated range).
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The simulation would need more memory or time than allowed.
    #[error("simulation too large: {0}")]
    TooLarge(String),
    /// The solver produced a non-finite value (a bug or an unstable input):
    /// never returned silently as NaN.
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// An externally supplied specimen model failed (could not be built, or
    /// stopped during the run); the message names the parameter to change.
    #[error("specimen model failed: {0}")]
    Specimen(String),
}
