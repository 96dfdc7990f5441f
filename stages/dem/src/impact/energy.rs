//! [`ImpactEnergy`]: the work the bar faces did on the specimen, split by
//! mechanism.
//!
//! Balance over the coupled run (from the relaxed start to the end):
//!   W = ∫F1·v1·dt − ∫F2·v2·dt
//!     = ΔE_kin + ΔE_el + E_bonds + E_friction + E_damping + residual,
//! with ΔE_kin the change of translational plus rotational kinetic energy
//! (the motion of the fragments), ΔE_el the change of strain energy in
//! contacts, bonds and platen contacts, E_bonds the strain energy that bonds
//! held when they broke (locked-in packing and frost stress included, so
//! ΔE_el may be negative), E_friction the Coulomb sliding work and E_damping
//! the work of local damping. The dissipation terms come from the solver's
//! cumulative accounting ([`crate::solver::Dissipation`]); the residual is the
//! integration error of the central-difference scheme (contact onsets within
//! a step, half-step kinetic energy) and is reported, not hidden.
//! W is the absorbed energy E_a of the bar analysis (brief, energy section):
//! the bars are lossless, so E_i − E_r − E_t = W.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Energy of the coupled run by mechanism, J.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ImpactEnergy {
    /// Work of the incident face on the specimen ∫F1·v1·dt, J.
    pub incident_face_work_j: f64,
    /// Work the specimen did on the transmission face ∫F2·v2·dt, J.
    pub transmission_face_work_j: f64,
    /// Net work on the specimen W = incident − transmission, J.
    pub face_work_j: f64,
    /// Platen work as the solver booked it (a check of `face_work_j`), J.
    pub solver_wall_work_j: f64,
    /// Strain energy of the bonds that broke, J.
    pub broken_bond_j: f64,
    /// Coulomb friction at contacts, J.
    pub friction_j: f64,
    /// Local damping, J.
    pub damping_j: f64,
    /// Change of kinetic energy (translation and rotation of the fragments), J.
    pub kinetic_change_j: f64,
    /// Kinetic energy at the end, J.
    pub kinetic_end_j: f64,
    /// Change of stored strain energy (contacts, bonds, platens), J.
    pub elastic_change_j: f64,
    /// Strain energy stored at the end, J.
    pub elastic_end_j: f64,
    /// W − (ΔE_kin + ΔE_el + bonds + friction + damping), J.
    pub residual_j: f64,
    /// |residual| / max(|W|, Σ|terms|), 1 (0 when nothing happened).
    pub relative_residual: f64,
}

impl ImpactEnergy {
    /// Fill the split from the face work and the solver's terms; the residual
    /// and its relative size follow.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        incident_face_work_j: f64,
        transmission_face_work_j: f64,
        solver_wall_work_j: f64,
        broken_bond_j: f64,
        friction_j: f64,
        damping_j: f64,
        kinetic: (f64, f64),
        elastic: (f64, f64),
    ) -> Self {
        let face_work_j = incident_face_work_j - transmission_face_work_j;
        let kinetic_change_j = kinetic.1 - kinetic.0;
        let elastic_change_j = elastic.1 - elastic.0;
        let terms = [
            kinetic_change_j,
            elastic_change_j,
            broken_bond_j,
            friction_j,
            damping_j,
        ];
        let residual_j = face_work_j - terms.iter().sum::<f64>();
        let scale = face_work_j
            .abs()
            .max(terms.iter().map(|t| t.abs()).sum::<f64>());
        let relative_residual = if scale > 0.0 {
            residual_j.abs() / scale
        } else {
            0.0
        };
        ImpactEnergy {
            incident_face_work_j,
            transmission_face_work_j,
            face_work_j,
            solver_wall_work_j,
            broken_bond_j,
            friction_j,
            damping_j,
            kinetic_change_j,
            kinetic_end_j: kinetic.1,
            elastic_change_j,
            elastic_end_j: elastic.1,
            residual_j,
            relative_residual,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_residual_closes_the_split() {
        let e = ImpactEnergy::new(10.0, 4.0, 6.0, 2.0, 1.0, 0.5, (0.0, 1.5), (3.0, 3.5));
        assert_eq!(e.face_work_j, 6.0);
        assert!((e.residual_j - (6.0 - 1.5 - 0.5 - 2.0 - 1.0 - 0.5)).abs() < 1e-15);
        assert!((e.relative_residual - 0.5 / 6.0).abs() < 1e-15);
        let z = ImpactEnergy::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, (0.0, 0.0), (0.0, 0.0));
        assert_eq!(z.relative_residual, 0.0);
    }
}
