//! Why a study could not be built.

use thiserror::Error;

/// The inputs do not make a study (a label without a state, levels that do
/// not compare, an energy balance that cannot be taken); the message says
/// which input and why.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{0}")]
pub struct StudyError(pub String);
