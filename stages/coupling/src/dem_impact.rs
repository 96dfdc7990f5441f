//! `shpb.impact` with a DEM specimen between the bar faces: the bar's
//! specimen geometry taken from the DEM cylinder, the DEM coupled to the
//! bars through their characteristic impedances ([`crate::DemInBar`]).

use frostrock_params::Validate;
use std::cell::RefCell;
use std::sync::{Arc, Mutex};

use frostrock_dem::impact::{bar_geometry, BarCoupledSpecimen, BarCouplingParams};
use frostrock_dem::solver::PhaseTimes;
use frostrock_dem::{DemObserver, MaterialParams, Specimen};
use frostrock_shpb::sim::{self, ImpactError, ImpactParamsWith, ImpactReport};

/// The `shpb.impact` params of a bar that may hold a DEM specimen: its `dem`
/// table is the DEM crate's [`BarCouplingParams`].
pub type DemImpactParams = ImpactParamsWith<BarCouplingParams>;

use crate::DemInBar;

/// Why a coupled run could not be made or did not finish.
#[derive(Debug, thiserror::Error)]
pub enum CouplingError {
    /// A bad specimen, material or param: the user's to mend.
    #[error("{0}")]
    BadInput(String),
    /// The bar simulation's own error (a DEM failure arrives through it).
    #[error(transparent)]
    Impact(#[from] ImpactError),
}

/// The impact of `p` with `spec` (bonds and contacts of `material`) between
/// the bar faces. The specimen table's length, diameter and density are
/// replaced by the DEM cylinder's (its modulus only sets the record length),
/// and the `dem` table's knobs are the coupling's. The bar steps of each
/// pass go to `obs` as its progress (stage `shpb.impact`; the count starts
/// again for a further pass, which a long dispersive record needs). Returns the report and
/// the DEM solver's wall-clock phase times (for the run log, not the
/// artifact).
pub fn dem_impact(
    p: &DemImpactParams,
    spec: &Specimen,
    material: &MaterialParams,
    obs: &mut dyn DemObserver,
) -> Result<(ImpactReport, PhaseTimes), CouplingError> {
    let bad = CouplingError::BadInput;
    material
        .validate_at("dem_material")
        .map_err(|e| bad(format!("dem material: {e}")))?;
    let g = bar_geometry(spec)
        .ok_or_else(|| bad("dem_specimen: the specimen has no particles".into()))?;
    let mut p = p.clone();
    p.specimen.length_mm = g.length_m * 1e3;
    p.specimen.diameter_mm = g.diameter_m * 1e3;
    p.specimen.density_kg_m3 = g.bulk_density_kg_m3;
    p.validate().map_err(|e| {
        bad(format!(
            "the specimen taken from dem_specimen: {}: {}",
            e.field, e.message
        ))
    })?;
    let bp = p.dem.clone().unwrap_or_default();
    bp.validate_at("dem").map_err(|e| bad(e.to_string()))?;
    let times = Arc::new(Mutex::new(PhaseTimes::default()));
    let obs = RefCell::new(obs);
    let report = |done: u64, steps: u64, bar_time_s: f64| {
        obs.borrow_mut()
            .progress("shpb.impact", done, Some(steps), bar_time_s)
    };
    let mut make = |c: sim::Coupling| -> Result<Box<dyn sim::Specimen + '_>, String> {
        BarCoupledSpecimen::new(spec, material, c.z1, c.z2, c.dt_s, &bp)
            .map(|s| {
                Box::new(
                    DemInBar::new(s, times.clone(), c)
                        .reporting(&report)
                        .stop_at_gauge_horizon(bp.stop_at_gauge_horizon),
                ) as Box<dyn sim::Specimen>
            })
            .map_err(|e| e.to_string())
    };
    let mut r = sim::impact_with(&p, &mut make)?;
    let t = *times.lock().unwrap_or_else(|e| e.into_inner());
    r.notes.push(format!(
        "the specimen table's length, diameter and density were replaced by the DEM specimen's ({:.2} mm, Φ{:.2} mm, {:.0} kg/m³); its modulus {} GPa only sets the record length",
        p.specimen.length_mm, p.specimen.diameter_mm, p.specimen.density_kg_m3, p.specimen.modulus_gpa
    ));
    Ok((r, t))
}
