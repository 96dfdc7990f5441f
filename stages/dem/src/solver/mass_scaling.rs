//! Selective mass scaling: raise the inertial mass of only those particles
//! whose own critical time step is below a target, so that the global time
//! step (the smallest of the particles' own steps) grows by a chosen gain.
//!
//! Each particle's own step is min(√(2·m_i/k_t), √(2·I_i/k_r)) with
//! I_i = 2/5·m_i·R_i² ([`super::stability`]); both parts go as √m_i, so
//! multiplying m_i (and with it I_i) by f_i = (Δt_target/Δt_i)² lifts that
//! particle's step to Δt_target exactly. The Gershgorin bound behind the
//! per-particle steps holds for any masses, so the scaled system is stable at
//! the target step. This is the selective mass scaling of explicit finite
//! elements (mass added only to the elements that limit the step, the added
//! mass reported; e.g. LS-DYNA's `*CONTROL_TIMESTEP` with DT2MS) applied to
//! particles; in DEM it is a local form of density scaling (PFC).
//!
//! The target is kept through the run: at each neighbour rebuild a particle
//! whose own step new contacts or wall candidates have put below it gets
//! the inertia to reach it again (factors only grow; velocities stay, as in
//! PFC's density scaling, and the kinetic energy added is booked as an
//! external change). Factors fixed at the start would not hold the gain:
//! as contacts form the step falls (to 1.36–1.42× where 1.6× was asked for).
//!
//! What it changes: inertia only (the particles' physical mass, used for heat
//! capacity and reports, stays). Quasi-static results (static equilibrium)
//! do not depend on inertia; the dynamic response does, so a stage that
//! models waves (the bar impact) must not use it. The stages report the
//! scaled count and the added inertial mass.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// What selective mass scaling did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct MassScaling {
    /// Requested time-step gain g ≥ 1 (1 = none).
    pub gain: f64,
    /// Particles whose inertial mass was raised.
    pub scaled_particles: u64,
    /// Added inertial mass over the total inertial mass before the scaling
    /// (the physical mass unless density scaling is on too).
    pub added_mass_fraction: f64,
    /// Largest mass factor applied.
    pub largest_factor: f64,
}

impl MassScaling {
    /// No scaling: gain 1, nothing added.
    pub const NONE: MassScaling = MassScaling {
        gain: 1.0,
        scaled_particles: 0,
        added_mass_fraction: 0.0,
        largest_factor: 1.0,
    };
}

impl Default for MassScaling {
    fn default() -> Self {
        MassScaling::NONE
    }
}

/// Mass factors (≥ 1, one a particle) that lift every particle's own
/// critical step `own_dt_s` to at least `gain` × the smallest of them, with
/// what they add to the total of `mass_kg` (the inertial masses before).
/// Particles with an infinite step (no stiffness) are left alone; `gain` ≤ 1
/// or no finite step scales nothing.
pub fn selective_factors(own_dt_s: &[f64], mass_kg: &[f64], gain: f64) -> (Vec<f64>, MassScaling) {
    let mut f = vec![1.0; own_dt_s.len()];
    let mut rep = MassScaling {
        gain: gain.max(1.0),
        ..MassScaling::NONE
    };
    let Some(target) = target_dt(own_dt_s, gain) else {
        return (f, rep);
    };
    let total: f64 = mass_kg.iter().sum();
    let mut added = 0.0;
    for ((fi, &d), &m) in f.iter_mut().zip(own_dt_s).zip(mass_kg) {
        if d.is_finite() && d > 0.0 && d < target {
            let r = target / d;
            *fi = r * r;
            added += m * (*fi - 1.0);
            rep.scaled_particles += 1;
            rep.largest_factor = rep.largest_factor.max(*fi);
        }
    }
    rep.added_mass_fraction = if total > 0.0 { added / total } else { 0.0 };
    (f, rep)
}

/// The target step of gain `gain` over the smallest finite own step
/// `own_dt_s`, s; None when nothing is scaled.
pub fn target_dt(own_dt_s: &[f64], gain: f64) -> Option<f64> {
    let dt_min = own_dt_s
        .iter()
        .cloned()
        .filter(|d| d.is_finite() && *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    (gain > 1.0 && dt_min.is_finite()).then_some(gain * dt_min)
}

/// What the factors `factor` did against `base` (the factors before any
/// selective scaling) for physical masses `mass_kg` at gain `gain`.
pub fn report(mass_kg: &[f64], base: &[f64], factor: &[f64], gain: f64) -> MassScaling {
    let mut rep = MassScaling {
        gain,
        ..MassScaling::NONE
    };
    let (mut total, mut added) = (0.0, 0.0);
    for ((&m, &b), &f) in mass_kg.iter().zip(base).zip(factor) {
        total += m * b;
        if f > b {
            added += m * (f - b);
            rep.scaled_particles += 1;
            rep.largest_factor = rep.largest_factor.max(f / b);
        }
    }
    rep.added_mass_fraction = if total > 0.0 { added / total } else { 0.0 };
    rep
}

/// The stage note for `m`, or None when nothing was scaled.
pub fn note(m: &MassScaling) -> Option<String> {
    (m.scaled_particles > 0).then(|| {
        format!(
            "selective mass scaling (target time step ×{:.2} the unscaled one at the start, kept through the run: a particle that new contacts put below it gets more inertia at the next neighbour rebuild): the inertial mass of {} particles raised by up to ×{:.2}, +{:.2} % of the specimen's mass; quasi-static results do not depend on inertia",
            m.gain,
            m.scaled_particles,
            m.largest_factor,
            100.0 * m.added_mass_fraction
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_lift_slow_particles_to_the_target() {
        let dt = [1.0, 1.5, 2.0, f64::INFINITY];
        let m = [1.0, 2.0, 3.0, 4.0];
        let (f, r) = selective_factors(&dt, &m, 1.8);
        // target 1.8: dt·√f = 1.8 for the first two, the others untouched.
        assert!((dt[0] * f[0].sqrt() - 1.8).abs() < 1e-12);
        assert!((dt[1] * f[1].sqrt() - 1.8).abs() < 1e-12);
        assert_eq!((f[2], f[3]), (1.0, 1.0));
        assert_eq!(r.scaled_particles, 2);
        let added = 1.0 * (3.24 - 1.0) + 2.0 * (1.44 - 1.0);
        assert!((r.added_mass_fraction - added / 10.0).abs() < 1e-12);
        assert!((r.largest_factor - 3.24).abs() < 1e-12);
    }

    #[test]
    fn no_gain_scales_nothing() {
        let (f, r) = selective_factors(&[1.0, 2.0], &[1.0, 1.0], 1.0);
        assert_eq!(f, vec![1.0, 1.0]);
        assert_eq!(r.scaled_particles, 0);
        assert!(note(&r).is_none());
    }
}
