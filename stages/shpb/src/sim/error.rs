//! Errors of the impact simulation: [`ParamError`] names the offending
//! parameter (its TOML key) and its allowed range; [`ImpactError`] is what
//! [`super::impact`] returns.

use thiserror::Error;

/// A parameter out of its allowed range, or two parameters that cannot
/// coexist. `field` is the TOML key (dotted for nested tables, e.g.
/// `incident_bar.diameter_mm`).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {message}")]
pub struct ParamError {
    /// TOML key of the parameter.
    pub field: String,
    /// What is wrong, with the allowed range and the value given.
    pub message: String,
}

impl ParamError {
    /// A new error for `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        ParamError {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Check that `value` is finite and in `[min, max]`.
pub fn check_range(field: &str, value: f64, min: f64, max: f64) -> Result<(), ParamError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format!("must be in [{min}, {max}], got {value}"),
        ))
    }
}

/// Why an impact could not be simulated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ImpactError {
    /// A parameter is out of range (including a gas pressure beyond the
    /// gun's rated range).
    #[error("invalid parameter {0}")]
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
