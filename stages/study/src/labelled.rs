//! A fan-in as the runner hands it to a stage.

use std::sync::Arc;

/// A fan-in: (label, artifact) in matrix order.
pub type Labelled<T> = Vec<(String, Arc<T>)>;
