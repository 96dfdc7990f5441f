//! [`SpecimenOutcome`]: what an externally supplied specimen model (the DEM
//! specimen of `specimen_model = "dem"`) reports after the impact, as plain
//! data, so that the [`super::ImpactReport`] can carry it without this crate
//! knowing the model: fragments, the crack set's fractal dimension, the
//! energy by mechanism, crack counts and notes.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One fragment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FragmentRow {
    /// Particles in it.
    pub particles: u64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Equivalent diameter (6V/π)^(1/3) of its solid volume, m.
    pub equivalent_diameter_m: f64,
}

/// Fragments after the impact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FragmentSummary {
    /// Number of fragments.
    pub count: u64,
    /// Fragments of one particle.
    pub single_particles: u64,
    /// The largest fragments, largest first.
    pub largest: Vec<FragmentRow>,
    /// Mass share of the largest fragment, 1.
    pub largest_mass_fraction: f64,
    /// Mass-weighted mean equivalent diameter, m.
    pub mean_size_m: f64,
    /// Mass share under 1 mm, 1.
    pub under_1mm_mass_fraction: f64,
    /// Mass share of fines (under 1 mm or below the model's resolution), 1.
    pub fines_mass_fraction: f64,
    /// Mass share above 5 mm, 1.
    pub block_mass_fraction: f64,
    /// Sieve sizes, m.
    pub sieve_sizes_m: Vec<f64>,
    /// Mass share passing each sieve, 1.
    pub passing_mass_fraction: Vec<f64>,
    /// Failure class (`intact`, `powdery`, `blocky-powdery`, `blocky`).
    pub failure_class: String,
}

/// Box-counting fit of the crack set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FractalSummary {
    /// Box-counting dimension, 1.
    pub dimension: f64,
    /// R² of the log-log fit.
    pub r_squared: f64,
    /// Smallest box, m.
    pub min_box_m: f64,
    /// Largest box, m.
    pub max_box_m: f64,
    /// Points counted (crack points).
    pub points: u64,
}

/// Work done on the specimen by the two faces and where it went, J.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct EnergySplit {
    /// Net work of the faces ∫F1·v1·dt − ∫F2·v2·dt (the absorbed energy E_a), J.
    pub face_work_j: f64,
    /// Strain energy of the bonds that broke, J.
    pub broken_bonds_j: f64,
    /// Friction, J.
    pub friction_j: f64,
    /// Numerical (local) damping, J.
    pub damping_j: f64,
    /// Change of kinetic energy (the fragments' motion), J.
    pub kinetic_j: f64,
    /// Change of stored elastic energy, J.
    pub elastic_j: f64,
    /// Face work minus the sum of the mechanisms, J.
    pub residual_j: f64,
}

/// The outcome of an externally supplied specimen model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SpecimenOutcome {
    /// Model that produced it (e.g. `dem`).
    pub model: String,
    /// Particles (0 for a continuum model).
    pub particles: u64,
    /// Tensile cracks formed in the impact.
    pub tensile_cracks: u64,
    /// Shear cracks formed in the impact.
    pub shear_cracks: u64,
    /// Fragments, when the model has them.
    pub fragments: Option<FragmentSummary>,
    /// Fractal dimension of the crack set, when fitted.
    pub crack_fractal: Option<FractalSummary>,
    /// Energy by mechanism.
    pub energy: EnergySplit,
    /// Numbers of the run (name, value), e.g. substeps and time step.
    pub resolution: Vec<(String, f64)>,
    /// What the model assumed and where the result and physics part.
    pub notes: Vec<String>,
}
