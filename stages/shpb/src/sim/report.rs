//! [`ImpactReport`]: what `shpb.impact` returns — the bar record (as a lab
//! recorder would hold it, plus the ground truth) and what the simulation
//! used and assumed.

use crate::BarRecord;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The gas-gun shot, when the velocity came from the gun.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct GunReport {
    /// Reservoir gauge pressure, Pa.
    pub gas_pressure_pa: f64,
    /// Net gas work on the striker over the drive length, J.
    pub gas_work_j: f64,
    /// Kinetic energy of the striker at the muzzle, J.
    pub kinetic_energy_j: f64,
}

/// Numerical resolution actually used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ResolutionReport {
    /// Time step Δt, s (striker transit = a whole number of steps).
    pub time_step_s: f64,
    /// Number of time steps.
    pub steps: usize,
    /// Striker cells (Δx = C0·Δt).
    pub striker_cells: usize,
    /// Incident bar cells.
    pub incident_bar_cells: usize,
    /// Transmission bar cells.
    pub transmission_bar_cells: usize,
    /// Specimen cells (`wave`), delay steps (`elastic`), 0 (`lumped`).
    pub specimen_cells: usize,
    /// Specimen substeps per bar step (`wave`), else 1.
    pub specimen_substeps: usize,
}

/// Output of `shpb.impact`: contains the [`BarRecord`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ImpactReport {
    /// The record: gauge strains, set-up, specimen, and `truth`.
    pub record: BarRecord,
    /// Specimen model that ran (`elastic`, `lumped`, `wave`).
    pub model: String,
    /// Striker velocity at impact, m/s.
    pub striker_velocity_m_s: f64,
    /// The gun shot (`None` when the velocity was given).
    pub gun: Option<GunReport>,
    /// Incident strain amplitude expected for a same-impedance striker, v/(2·C0), 1.
    pub nominal_incident_strain: f64,
    /// True mean specimen strain (face displacements / length), on the record time base, 1.
    pub specimen_strain: Vec<f64>,
    /// True mean specimen strain rate, on the record time base, 1/s.
    pub specimen_strain_rate_per_s: Vec<f64>,
    /// Peak of the true mean specimen stress (N1 + N2)/(2·As), Pa.
    pub peak_stress_pa: f64,
    /// True strain rate at the peak stress, 1/s.
    pub strain_rate_at_peak_per_s: f64,
    /// Largest damage in the specimen at the end of the record, 1.
    pub final_damage: f64,
    /// Resolution used.
    pub resolution: ResolutionReport,
    /// What the model assumed and where the result and physics part.
    pub notes: Vec<String>,
    /// What a caller-supplied specimen model (`dem`) reported: fragments,
    /// crack fractal dimension, energy by mechanism. Absent for the built-in
    /// models (and then not serialised, so their artifacts keep their form).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specimen_outcome: Option<super::outcome::SpecimenOutcome>,
}
