//! A DEM specimen between the bars of a split Hopkinson pressure bar.
//!
//! The cylinder's axis (z) is the bar axis; the incident bar is at the low-z
//! end, the transmission bar at the high-z end, velocities are positive
//! towards the transmission bar and forces compression positive. Two rigid
//! frictionless platen walls at the ends stand for the bar faces and are
//! driven by the bars' characteristics (d'Alembert: an elastic bar of
//! impedance Z = ρ·C0·A carrying the arriving force wave `a` has at its end
//! N = 2a − Z·v; Kolsky 1949, Graff *Wave Motion in Elastic Solids* §2.4):
//!   incident face      v1 = (2a − F1)/Z1  (= C0·(2ε_i − F1/(A·E))),
//!   transmission face  v2 = (F2 − 2b)/Z2  (= F2/(ρ·C0·A) when b = 0),
//! with F1, F2 the forces the particles exert on the two platens. No bar
//! particles are needed and the bars stay exact.
//!
//! Time: each bar step Δt_bar runs a whole number n of DEM substeps
//! Δt = Δt_bar/n ≤ safety·Δt_crit. Each substep first sums the platen forces
//! at the current positions, sets the platen velocities from them
//! (explicit), then steps the solver, which moves the platens by v·Δt. A
//! massless platen on the specimen's wall springs (total stiffness k_w) and
//! the bar's dashpot Z obeys Z·ẋ = −k_w·x + 2a; the explicit (forward Euler)
//! update x ← x·(1 − k_w·Δt/Z) is stable for k_w·Δt/Z < 2 and monotone for
//! k_w·Δt/Z < 1. n is chosen so that k_w·Δt/Z ≤ [`WALL_COURANT_LIMIT`] with
//! k_w the stiffness of every particle within reach of the platen (an upper
//! bound of the touching ones), so the coupling never rings.
//!
//! Returned face values are the means over the substeps of the bar step.
//! Why means: the bar takes the face force as constant over its step, and the
//! mean is the one value that hands the bar exactly the impulse ∫F·dt the
//! platen received (momentum is conserved across the coupling); with `a`
//! constant over the step, v1 = (2a − F1)/Z1 is linear in F1, so the mean
//! velocity satisfies the characteristic relation exactly too. An end-of-step
//! value would sample the specimen's sub-µs rattling (aliasing).
//!
//! Before the first wave arrives the specimen is relaxed (damping 0.7,
//! platens clear) and the platens are then placed at its ends, touching and
//! force-free; bar steps with no arriving wave before the first one are
//! skipped exactly (nothing moves). Work done on the specimen by the faces
//! is W = ∫F1·v1·dt − ∫F2·v2·dt, summed per substep.

mod coupled;
mod energy;
mod outcome;
mod params;

pub use coupled::{
    bar_geometry, BarCoupledSpecimen, BarGeometry, FaceStep, PARAM_PREFIX, WALL_COURANT_LIMIT,
};
pub use energy::ImpactEnergy;
pub use outcome::{CrackCounts, DemImpactOutcome};
pub use params::{
    BarCouplingParams, DEFAULT_IMPACT_DAMPING, DEFAULT_IMPACT_RELAX_RATIO,
    DEFAULT_IMPACT_RELAX_STEPS, DEFAULT_IMPACT_TIME_STEP_SAFETY, DEFAULT_MAX_SUBSTEPS,
};
