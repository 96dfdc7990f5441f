//! `dem.drain`: a specimen with part of its pore water taken out, so that
//! every water state of a study shares one skeleton: the dry specimen is
//! the saturated packing without its water particles, a partly saturated
//! one keeps a share of them. The difference between the states is then
//! the water alone, not packing noise.
//!
//! Which water particles go: the pore stage fills the smallest pores first,
//! but a DEM water particle stands for pore water, not for a pore of a
//! size, so the drained ones are spread evenly through the specimen: the
//! water particles are ranked by a hash of their index (SplitMix64, Steele,
//! Lea & Flood 2014) and the first of that ranking removed.

use crate::error::{DemError, ParamError};
use crate::particles::{ParticleSet, Phase};
use crate::procedures::bonding::report;
use crate::solver::bonds::BondRecord;
use crate::specimen::Specimen;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Parameters of `dem.drain`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct DrainParams {
    /// Degree of saturation to keep, 1 (0 = dry; at most the specimen's). A connected pore state's
    /// degree of saturation replaces it.
    #[schemars(range(min = 0.0, max = 1.0))]
    pub saturation: f64,
}

impl Default for DrainParams {
    fn default() -> Self {
        DrainParams { saturation: 0.0 }
    }
}

impl Validate for DrainParams {}

fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Drain `spec` to `params.saturation` (see the module doc).
pub fn drain(params: &DrainParams, spec: &Specimen) -> Result<Specimen, DemError> {
    params.validate()?;
    let target = params.saturation;
    let now = spec.saturation;
    if target > now + 1e-12 {
        return Err(DemError::Param(ParamError::new(
            "saturation",
            format!(
                "{target} is above the specimen's saturation {now}: draining cannot add water (pack the specimen saturated and drain it to each state)"
            ),
        )));
    }
    let p = &spec.particles;
    let water: Vec<usize> = (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Water)
        .collect();
    let keep_water = if now > 0.0 {
        ((target / now) * water.len() as f64).round() as usize
    } else {
        0
    };
    let mut ranked = water.clone();
    ranked.sort_by_key(|&i| (splitmix64(i as u64), i));
    let mut removed = vec![false; p.len()];
    for &i in &ranked[..water.len() - keep_water] {
        removed[i] = true;
    }
    let mut new_index = vec![u32::MAX; p.len()];
    let mut kept = ParticleSet::default();
    for i in (0..p.len()).filter(|&i| !removed[i]) {
        new_index[i] = kept.len() as u32;
        kept.position_m.push(p.position_m[i]);
        kept.velocity_m_per_s.push(p.velocity_m_per_s[i]);
        kept.angular_velocity_rad_per_s
            .push(p.angular_velocity_rad_per_s[i]);
        kept.radius_m.push(p.radius_m[i]);
        kept.reference_radius_m.push(p.reference_radius_m[i]);
        kept.mass_kg.push(p.mass_kg[i]);
        kept.phase.push(p.phase[i]);
        kept.temperature_k.push(p.temperature_k[i]);
    }
    let bonds: Vec<BondRecord> = spec
        .bonds
        .iter()
        .filter(|b| !removed[b.ends[0] as usize] && !removed[b.ends[1] as usize])
        .map(|b| BondRecord {
            ends: [new_index[b.ends[0] as usize], new_index[b.ends[1] as usize]],
            ..*b
        })
        .collect();
    let gone = water.len() - keep_water;
    let saturation = if keep_water == 0 {
        0.0
    } else {
        now * keep_water as f64 / water.len() as f64
    };
    let mut out = spec.clone();
    out.report = report(
        &kept,
        &bonds,
        &spec.cylinder,
        spec.report.radius_scale,
        spec.report.isotropic_stress_pa,
        spec.report.steps,
    );
    out.particles = kept;
    out.bonds = bonds;
    out.saturation = saturation;
    out.notes.push(format!(
        "drained from saturation {now:.3} to {saturation:.3}: {gone} of {} water particles taken out, spread evenly (ranked by a hash of their index), with their bonds; the skeleton is the packing's",
        water.len()
    ));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::splitmix64;

    #[test]
    fn the_ranking_hash_is_splitmix64() {
        // First outputs of SplitMix64 seeded with 0 (the reference
        // implementation's state increments by the golden gamma first).
        assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
    }
}
