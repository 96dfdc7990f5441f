//! Specimen models between the incident bar (impedance `Z1`, on the left)
//! and the transmission bar (`Z2`, on the right).
//!
//! Every model sees, each bar step, the force wave `a` arriving at the
//! incident-bar end and `b` arriving at the transmission-bar end, and
//! returns the face forces and bar-end velocities. The bars close the
//! problem through their characteristics (d'Alembert; force `N`
//! compression positive, velocity `v` positive towards the transmission bar):
//! incident-bar end `N1 = 2a - Z1·v1`, transmission-bar end `N2 = 2b + Z2·v2`.

mod absorbing;
mod elastic;
mod lumped;
mod wave;

pub use absorbing::AbsorbingFaces;
pub use elastic::ElasticSpecimen;
pub use lumped::LumpedSpecimen;
pub use wave::{WaveSpecimen, MAX_SUBSTEPS};

/// Face forces (N, compression positive) and bar-end velocities (m/s,
/// positive towards the transmission bar) after one bar step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Faces {
    /// Force on the incident-bar face, N.
    pub n1: f64,
    /// Velocity of the incident-bar end, m/s.
    pub v1: f64,
    /// Force on the transmission-bar face, N.
    pub n2: f64,
    /// Velocity of the transmission-bar end, m/s.
    pub v2: f64,
}

/// Impedances of the two bars, the bar time step and the pass's length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    /// Incident bar impedance Z1 = ρ·C0·A, kg/s.
    pub z1: f64,
    /// Transmission bar impedance Z2, kg/s.
    pub z2: f64,
    /// Bar time step Δt, s.
    pub dt_s: f64,
    /// Bar steps of one pass: [`Specimen::step`] is called this many times
    /// unless the run stops early (a model may show it as its progress).
    pub steps: u64,
}

/// One specimen model advanced one bar step at a time.
pub trait Specimen {
    /// Advance one bar step with arriving force waves `a` (incident bar) and `b`
    /// (transmission bar), N.
    fn step(&mut self, a: f64, b: f64) -> Faces;
    /// Largest damage reached anywhere in the specimen, 1.
    fn max_damage(&self) -> f64;
    /// Why the model cannot go on (an externally supplied model that failed,
    /// e.g. an unstable DEM run): the time loop stops and the impact returns
    /// [`super::ImpactError::Specimen`]. None by default.
    fn error(&self) -> Option<String> {
        None
    }
    /// What the model reports after the run (fragments, energy by mechanism),
    /// taken once at the end. None by default (the built-in models).
    fn outcome(&mut self) -> Option<super::outcome::SpecimenOutcome> {
        None
    }
}
