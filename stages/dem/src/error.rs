//! Error types: [`ParamError`] (the params kit's) for a bad parameter,
//! [`DemError`] for everything a DEM stage can fail with (bad input, an
//! unstable run).

use thiserror::Error;

pub use frostrock_params::ParamError;

/// Why a run was stopped as unstable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InstabilityCause {
    /// The time step exceeds the critical time step of the current contacts.
    TimeStepOverCritical,
    /// Mechanical energy grew beyond the energy put into the system.
    EnergyBlowUp,
    /// A position, velocity or force became NaN or infinite.
    NotFinite,
    /// A particle left the simulation domain.
    LeftDomain,
}

/// Everything a DEM stage can fail with.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DemError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The input (a packing text, a specimen) is malformed.
    #[error("input `{source_name}` line {line}: {message}")]
    Input {
        /// Display name of the input (file name or artifact).
        source_name: String,
        /// 1-based line number (0 when not line-oriented).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The run became unstable; `parameter` names the knob to change.
    #[error("unstable run at step {step} ({cause:?}): {message}; change `{parameter}`")]
    Unstable {
        /// What went wrong.
        cause: InstabilityCause,
        /// Step at which it was detected.
        step: u64,
        /// The parameter the user should change.
        parameter: String,
        /// Details with numbers.
        message: String,
    },
    /// The requested physical configuration cannot exist (e.g. a particle
    /// count that does not fit the cylinder with the requested radii).
    #[error("impossible request, parameter `{parameter}`: {message}")]
    Impossible {
        /// The parameter at fault.
        parameter: String,
        /// Explanation, with the honest alternatives.
        message: String,
    },
}
