//! The mechanical energy stored in the assembly now, term by term
//! ([`EnergyReport`]; what went in and out over the run is
//! [`super::dissipation`]).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Energy terms, J.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct EnergyReport {
    /// Translational kinetic energy (half-step velocities), J.
    pub kinetic_j: f64,
    /// Rotational kinetic energy, J.
    pub rotational_j: f64,
    /// Elastic energy in contacts, J.
    pub contact_j: f64,
    /// Elastic energy in intact bonds, J.
    pub bond_j: f64,
    /// Elastic energy in wall contacts, J.
    pub wall_j: f64,
}

impl EnergyReport {
    /// Sum of all terms, J.
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.rotational_j + self.contact_j + self.bond_j + self.wall_j
    }
}
