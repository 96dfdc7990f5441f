//! [`DemImpactOutcome`]: what a bar-coupled DEM run leaves — fragments, the
//! crack set and its box-counting dimension, crack counts, the energy split
//! and the numbers of the run.

use super::coupled::BarCoupledSpecimen;
use super::energy::ImpactEnergy;
use crate::fractal::{box_counting_3d, crack_fit_sizes, FractalFit};
use crate::fragments::{fragment_report, FragmentReport};
use crate::particles::PairKind;
use crate::solver::bonds::BondStatus;
use crate::vec3::Vec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Fewest crack points for a fractal fit.
pub const MIN_CRACKS_FOR_FRACTAL: usize = 20;

/// Cracks (bonds broken during the impact) by mode and pair type.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CrackCounts {
    /// Broken in tension.
    pub tensile: u64,
    /// Broken in shear.
    pub shear: u64,
    /// By pair type: rock-rock, rock-water, water-water.
    pub by_pair: [u64; 3],
}

/// Outcome of a bar-coupled DEM impact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct DemImpactOutcome {
    /// Particles.
    pub particles: u64,
    /// Intact bonds when the impact began.
    pub intact_bonds_at_start: u64,
    /// Intact bonds at the end.
    pub intact_bonds_at_end: u64,
    /// Cracks formed during the impact.
    pub cracks: CrackCounts,
    /// Fragments at the end (None for a massless set, never in practice).
    pub fragments: Option<FragmentReport>,
    /// Box-counting dimension of the crack set (impact and earlier cracks).
    pub crack_fractal: Option<FractalFit>,
    /// Energy by mechanism.
    pub energy: ImpactEnergy,
    /// Largest platen force reached, N.
    pub peak_face_force_n: f64,
    /// DEM time step at the end, s.
    pub dem_time_step_s: f64,
    /// Largest DEM substeps per bar step used.
    pub substeps_per_bar_step: u64,
    /// DEM steps of the impact.
    pub dem_steps: u64,
    /// Bar steps seen.
    pub bar_steps: u64,
    /// Bar steps before the first wave arrived (skipped exactly).
    pub quiet_bar_steps: u64,
    /// Relaxation steps before the impact.
    pub relax_steps: u64,
    /// Largest mean strain rate of the specimen, (v1 − v2)/L, 1/s: the rate
    /// the strengths took (0 without a rate law).
    #[serde(default)]
    pub rate_law_strain_rate_per_s: f64,
    /// Rate factor of the rock bonds' and of the ice bonds' strength at that
    /// rate, 1.
    #[serde(default = "ones")]
    pub rate_factors: [f64; 2],
    /// What the run assumed and where the result and physics part.
    pub notes: Vec<String>,
}

fn ones() -> [f64; 2] {
    [1.0; 2]
}

impl BarCoupledSpecimen {
    /// Fragments, crack set and its fractal dimension, energy by mechanism.
    pub fn finish(self) -> DemImpactOutcome {
        outcome_of(self)
    }
}

/// Build the outcome from a finished run.
fn outcome_of(c: BarCoupledSpecimen) -> DemImpactOutcome {
    let s = &c.solver;
    let p = &s.state.particles;
    let mut cracks = CrackCounts::default();
    let mut points: Vec<Vec3> = c.preexisting_crack_points.clone();
    for cr in &s.state.cracks[c.start_cracks..] {
        if cr.status == BondStatus::BrokenTensile {
            cracks.tensile += 1;
        } else {
            cracks.shear += 1;
        }
        cracks.by_pair[PairKind::index(cr.kind)] += 1;
        points.push(cr.position_m);
    }
    let mut notes = c.notes.clone();
    let fragments = fragment_report(p, s.state.bond_records());
    if let Some(f) = &fragments {
        notes.push(format!(
            "fragments: one DEM particle is {:.2} mm across at most, so no fragment is smaller: sizes below a \
             particle (the brief's powdery < 1 mm) are a resolution limit; a particle set free counts as fines \
             (standing for that size or finer); sizes are equivalent-sphere diameters of the solid volume, not \
             sieve sizes",
            f.particle_diameter_max_m * 1e3
        ));
    }
    let mean_d = 2.0 * p.radius_m.iter().sum::<f64>() / p.len().max(1) as f64;
    let size = c.geometry.diameter_m.min(c.geometry.length_m);
    let sizes = crack_fit_sizes(mean_d, size);
    let crack_fractal = if points.len() < MIN_CRACKS_FOR_FRACTAL {
        notes.push(format!(
            "crack fractal dimension: {} crack points, fewer than {MIN_CRACKS_FOR_FRACTAL}: not fitted",
            points.len()
        ));
        None
    } else if sizes.is_empty() {
        notes.push("crack fractal dimension: the specimen is under 8 particle diameters across: no range of box sizes to fit over".into());
        None
    } else {
        let origin = points
            .iter()
            .fold(Vec3::new(f64::MAX, f64::MAX, f64::MAX), |a, x| {
                Vec3::new(a.x.min(x.x), a.y.min(x.y), a.z.min(x.z))
            });
        let fit = box_counting_3d(&points, origin, &sizes);
        if let Some(f) = &fit {
            notes.push(format!(
                "crack fractal dimension {:.3} (R² {:.3}) by box counting of {} broken-bond contact points in 3D, \
                 boxes {:.2}-{:.2} mm (one mean particle diameter to a quarter of the specimen); the study counted \
                 cracks on fragment photographs (2D): compare trends, not values",
                f.dimension,
                f.r_squared,
                f.points,
                sizes[0] * 1e3,
                sizes[sizes.len() - 1] * 1e3
            ));
        }
        fit
    };
    let end = s.state.energy();
    let d1 = s.state.dissipation();
    let d0 = c.start_dissipation;
    let e0 = c.start_energy;
    let kin = |e: &crate::solver::EnergyReport| e.kinetic_j + e.rotational_j;
    let el = |e: &crate::solver::EnergyReport| e.contact_j + e.bond_j + e.wall_j;
    let energy = ImpactEnergy::new(
        c.work_incident_j,
        c.work_transmission_j,
        d1.wall_work_j - d0.wall_work_j,
        d1.broken_bond_j - d0.broken_bond_j,
        d1.friction_j - d0.friction_j,
        d1.damping_j() - d0.damping_j(),
        (kin(&e0), kin(&end)),
        (el(&e0), el(&end)),
    );
    let m = &s.state.material;
    let rate = c.peak_strain_rate_per_s;
    let rate_factors = if m.rate_acts() {
        [m.rate.rock_factor(rate), m.ice_bonds.rate_factor(rate)]
    } else {
        [1.0; 2]
    };
    if m.rate_acts() {
        notes.push(format!(
            "rate law: bond strengths took the specimen's largest mean strain rate, {rate:.1} /s: rock bonds ×{:.3} ((ε̇/{:.3e} /s)^(1/(n+1)), n = {}), ice bonds ×{:.3} ((ε̇/{} /s)^{}); the inertia of the particles adds its own rate effect, which grows with the resolution",
            rate_factors[0],
            m.rate.reference_strain_rate_per_s,
            m.rate.stress_corrosion_index,
            rate_factors[1],
            m.ice_bonds.brittle_rate_per_s,
            m.ice_bonds.rate_exponent
        ));
    }
    if c.params.damping > 0.0 {
        notes.push(format!(
            "local damping {} in the impact takes {:.3} J: a numerical loss, not a rock mechanism",
            c.params.damping, energy.damping_j
        ));
    }
    DemImpactOutcome {
        particles: p.len() as u64,
        intact_bonds_at_start: c.intact_at_start,
        intact_bonds_at_end: s.state.bonds.intact() as u64,
        cracks,
        fragments,
        crack_fractal,
        energy,
        peak_face_force_n: c.peak_force_n,
        dem_time_step_s: s.state.dt_s,
        substeps_per_bar_step: c.max_substeps_used,
        dem_steps: c.dem_steps,
        bar_steps: c.bar_steps,
        quiet_bar_steps: c.skipped_steps,
        relax_steps: c.relax_steps,
        rate_law_strain_rate_per_s: if m.rate_acts() { rate } else { 0.0 },
        rate_factors,
        notes,
    }
}
