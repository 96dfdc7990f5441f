//! Why a stage failed: the error every stage kind returns, below the
//! artifact, the cache and the stage trait that all use it.

/// Why a stage failed.
#[derive(Debug, Clone, PartialEq)]
pub enum StageError {
    /// The input was bad (a malformed file, an impossible value): exit code 2.
    BadInput(String),
    /// The computation failed (instability, non-convergence): exit code 1.
    Failed(String),
}

impl std::fmt::Display for StageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StageError::BadInput(m) | StageError::Failed(m) => f.write_str(m),
        }
    }
}
