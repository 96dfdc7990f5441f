//! Stability: the critical time step and the run-time checks (NaN, particles
//! leaving the domain, energy blow-up).
//!
//! Critical time step (a Gershgorin bound on the highest frequency of the
//! linearised system, in the spirit of PFC's per-particle estimate): for
//! particle i with translational stiffness k_t = Σ (k_n + k_s) over its Verlet
//! pairs, intact bonds ((k̄_n + k̄_s)·Ā) and walls, and rotational stiffness
//! k_r = Σ k_s·R_i·(R_i + R_j) + bonds' (k̄_s·Ā·R_i·(R_i+R_j) + k̄_n·Ī + k̄_s·J̄),
//! Δt_crit = min_i min(√(2·m_i/k_t), √(2·I_i/k_r)), with k_t and k_r never
//! below those of one contact with a particle like itself (so a free particle
//! is safe at its next collision).
//! For two equal masses on one normal spring k (k_s = 0) this is √(2m/k) = 2/ω,
//! the exact stability limit of the central-difference scheme.

use super::config::SolverConfig;
use super::contacts::contact_normal_stiffness;
use super::leapfrog::IntegrateFlags;
use super::state::DemState;
use crate::error::{DemError, InstabilityCause};
use crate::particles::PairKind;
use rayon::prelude::*;

/// The critical time step of the current contacts, bonds and walls, s.
pub fn critical_time_step(s: &DemState) -> f64 {
    let dt = per_particle_critical_dt(s)
        .into_par_iter()
        .with_min_len(512)
        .reduce(|| f64::INFINITY, f64::min);
    if dt.is_finite() {
        dt
    } else {
        1e-6
    }
}

/// Each particle's own critical time step min(√(2·m_i/k_t), √(2·I_i/k_r)), s
/// (see the module doc; infinite for a particle with no stiffness at all).
pub fn per_particle_critical_dt(s: &DemState) -> Vec<f64> {
    let p = &s.particles;
    let n = p.len();
    let mut wall_k = vec![0.0; n];
    for w in &s.walls {
        for &i in &w.candidates {
            wall_k[i as usize] += w.stiffness(p.radius_m[i as usize]);
        }
    }
    let c = &s.contacts;
    let b = &s.bonds;
    let table = &s.table;
    let ms = &s.mass_factor;
    (0..n)
        .into_par_iter()
        .with_min_len(512)
        .map(|i| {
            let ri = p.radius_m[i];
            let (mut kt, mut kr) = (wall_k[i], 0.0);
            for &e in c.adjacency.of(i) {
                let [a, bb] = c.pairs[(e >> 1) as usize];
                let j = if e & 1 == 0 { bb } else { a } as usize;
                let pk = &table.pairs[PairKind::of(p.phase[i], p.phase[j]).index()];
                let kn = contact_normal_stiffness(pk.contact_modulus_pa, ri, p.radius_m[j]);
                let ks = kn * pk.contact_shear_fraction;
                kt += kn + ks;
                kr += ks * ri * (ri + p.radius_m[j]);
            }
            for &e in b.adjacency.of(i) {
                let k = (e >> 1) as usize;
                if b.records[k].status != super::bonds::BondStatus::Intact {
                    continue;
                }
                let g = &b.geometry[k];
                let [a, bb] = b.records[k].ends;
                let j = if e & 1 == 0 { bb } else { a } as usize;
                kt += g.kn_area + g.ks_area;
                kr += g.ks_area * ri * (ri + p.radius_m[j]) + g.kn_inertia + g.ks_polar;
            }
            // A particle with no neighbour yet must still be safe when it meets one
            // like itself: never take less stiffness than that virtual contact.
            let own = &table.pairs[PairKind::of(p.phase[i], p.phase[i]).index()];
            let kn_own = contact_normal_stiffness(own.contact_modulus_pa, ri, ri);
            let ks_own = kn_own * own.contact_shear_fraction;
            kt = kt.max(kn_own + ks_own);
            kr = kr.max(ks_own * 2.0 * ri * ri);
            let m = p.mass_kg[i] * ms[i];
            let inertia = p.inertia(i) * ms[i];
            let dt_t = if kt > 0.0 {
                (2.0 * m / kt).sqrt()
            } else {
                f64::INFINITY
            };
            let dt_r = if kr > 0.0 {
                (2.0 * inertia / kr).sqrt()
            } else {
                f64::INFINITY
            };
            dt_t.min(dt_r)
        })
        .collect()
}

/// Run-time checks after a step.
pub fn check(s: &DemState, config: &SolverConfig, flags: IntegrateFlags) -> Result<(), DemError> {
    if flags.not_finite {
        return Err(DemError::Unstable {
            cause: InstabilityCause::NotFinite,
            step: s.step,
            parameter: "time_step_safety".into(),
            message: "a position or velocity became NaN or infinite".into(),
        });
    }
    if flags.left_domain {
        return Err(DemError::Unstable {
            cause: InstabilityCause::LeftDomain,
            step: s.step,
            parameter: "time_step_safety".into(),
            message: format!(
                "a particle left the domain box {:?}..{:?} m (an unstable step or an unconfined specimen)",
                config.domain.0, config.domain.1
            ),
        });
    }
    let every = config.energy_check_interval;
    if every > 0 && s.step.is_multiple_of(every) {
        let e = s.energy().total_j();
        let limit = s.energy_budget_j.abs() * (1.0 + config.energy_tolerance) + 1e-12;
        if !e.is_finite() || e > limit {
            return Err(DemError::Unstable {
                cause: InstabilityCause::EnergyBlowUp,
                step: s.step,
                parameter: "time_step_safety".into(),
                message: format!(
                    "mechanical energy {e:.4e} J exceeds the energy put in, {:.4e} J, by more than {:.0} %",
                    s.energy_budget_j,
                    100.0 * config.energy_tolerance
                ),
            });
        }
    }
    Ok(())
}
