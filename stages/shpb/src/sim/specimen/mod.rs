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
    /// The gauge horizon: the last bar step (from 0) whose face values can
    /// still reach a gauge within the record, `steps − 1 − g` with `g` the
    /// nearer gauge's distance from its face in steps. Waves travel at C0 at
    /// most, so on the delay lines what a face does after it changes no
    /// recorded sample; with dispersion the band-limited filter of the paths
    /// lets the record's last ~25 µs see it faintly (`docs/shpb-impact.md`,
    /// "After the pulses"). A model whose later state only shapes its own
    /// outcome (fragments, energy by mechanism) may stop computing there.
    pub gauge_horizon_step: u64,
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
