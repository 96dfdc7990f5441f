//! Bar and energy scales: strain rate per gas pressure, the RDIF fits, the
//! failure after impact, the incident energy and the E_a trend.

use super::row::{rel, row, span, Ours};
use crate::rows::BriefRow;
use crate::targets::StudyTargets;

/// Strain rate per gas pressure (the span over states), the RDIF fits and
/// the failure classes.
pub fn rows(ours: &Ours, t: &StudyTargets, out: &mut Vec<BriefRow>) {
    let bar = ours.bar;
    let [e_lo, e_hi] = t.incident_energy_j;
    for target in &t.strain_rates {
        let (gas, rate) = (target.gas_pressure_mpa, target.strain_rate_per_s);
        let r: Vec<f64> = bar
            .iter()
            .filter(|b| b.case.gas_pressure_mpa == Some(gas))
            .map(|b| b.strain_rate_per_s)
            .collect();
        if !r.is_empty() {
            let (lo, hi) = span(&r);
            out.push(row("bar", format!("strain rate at {gas} MPa"), format!("≈ {rate:.0} 1/s"), format!("{lo:.0}-{hi:.0} 1/s"), rel(0.5 * (lo + hi), rate), &format!("with E_i of {e_lo}-{e_hi} J (striker 7-10 m/s) a 50 mm long specimen reaches ~100-200 1/s (ε̇ ≈ v/L_s); 600 1/s would need v ≈ 30 m/s and E_i ≈ 2.8 kJ (docs/shpb-impact.md)")));
        }
    }
    let rdif_fits = ours
        .fits
        .iter()
        .filter(|f| f.law.starts_with("RDIF"))
        .count();
    if rdif_fits > 0 {
        out.push(row("bar", "RDIF = 1 + k·ε̇^m per state".into(), "fitted per state (values not in the brief)".into(), format!("{rdif_fits} states fitted (fits table)"), "–".into(), "with specimen_model = \"dem\" the rate dependence comes from the DEM's inertia and bond breakage (a prediction); with wave/lumped it is the law the model is given"));
    }
    let classes: Vec<&str> = bar
        .iter()
        .filter_map(|b| b.fragments.as_ref().map(|f| f.failure_class.as_str()))
        .collect();
    if !classes.is_empty() {
        let mut kinds: Vec<&str> = classes.clone();
        kinds.sort();
        kinds.dedup();
        out.push(row("bar", "failure after impact".into(), "powdery (fragments < 1 mm) to blocky (> 5 mm), more powdery at higher pressure".into(), format!("{} of {} tests: {}", classes.len(), bar.len(), kinds.join(", ")), "–".into(), "fragment classes of the DEM specimen (rule in the impact section); the coarse packing has no fragment under 1 mm except single particles (counted as fines)"));
    }
}

/// The incident energies against the lab's range (read with 10 % slack)
/// and the R² of the E_a lines.
pub fn energy_rows(ours: &Ours, t: &StudyTargets, out: &mut Vec<BriefRow>) {
    let [e_lo, e_hi] = t.incident_energy_j;
    let ei: Vec<f64> = ours
        .bar
        .iter()
        .filter_map(|b| b.energies_j.map(|e| e[0]))
        .collect();
    if !ei.is_empty() {
        let (lo, hi) = span(&ei);
        out.push(row(
            "energy",
            "incident energy E_i".into(),
            format!("{e_lo}-{e_hi} J"),
            format!("{lo:.0}-{hi:.0} J"),
            if lo >= e_lo * 0.9 && hi <= e_hi * 1.1 {
                "in range".into()
            } else {
                "out of range".into()
            },
            "the gun model (adiabatic, 60 % efficiency) fitted to the study's energies",
        ));
    }
    let r2: Vec<f64> = ours
        .fits
        .iter()
        .filter(|f| f.law == "E_a against E_i")
        .filter_map(|f| f.r2)
        .collect();
    if !r2.is_empty() {
        let lo = r2.iter().cloned().fold(f64::MAX, f64::min);
        out.push(row(
            "energy",
            "E_a against E_i, straight line per state".into(),
            "linear, R² reported".into(),
            format!("R² ≥ {lo:.3} over {} states", r2.len()),
            "–".into(),
            "one point per gas pressure: with three pressures R² rests on three points",
        ));
    }
}
