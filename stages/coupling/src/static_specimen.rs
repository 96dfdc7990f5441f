//! A static test as the bar's continuum specimen: its modulus, peak stress
//! and strain at peak become the `lumped`/`wave` specimen's (the `static_test`
//! input of `shpb.impact`).

use frostrock_dem::UcsResult;
use frostrock_params::Validate;
use frostrock_shpb::sim::ImpactParamsWith;

use crate::CouplingError;

/// Replace the specimen table's modulus (the 0.05–0.15 % window E, else
/// E50), strength and strain at peak by the static test's, and check the
/// result.
pub fn specimen_from_static_test<M: Validate>(
    p: &mut ImpactParamsWith<M>,
    u: &UcsResult,
) -> Result<(), CouplingError> {
    let e = u
        .youngs_modulus_window_pa
        .or(u.youngs_modulus_50_pa)
        .ok_or_else(|| {
            CouplingError::BadInput(
                "static_test: the static test has no modulus (see its notes)".into(),
            )
        })?;
    p.specimen.modulus_gpa = e * 1e-9;
    p.specimen.strength_mpa = u.peak_stress_pa * 1e-6;
    p.specimen.strain_at_peak = u.strain_at_peak;
    p.validate().map_err(|e| {
        CouplingError::BadInput(format!(
            "the specimen taken from static_test: {}: {}",
            e.field, e.message
        ))
    })
}
