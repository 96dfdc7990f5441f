//! Specimen scale: the static strengths, E, ν and the crack angle against
//! the lab's, and whether freezing moved the static strength beyond scatter.

use super::row::{rel, row, span, Ours};
use crate::case::state_name;
use crate::rows::{BriefRow, SpecimenRow};
use crate::targets::StudyTargets;
use frostrock_dem::procedures::ucs::CLEAR_PLANE_QUALITY;

/// A change smaller than this (relative) is within the static tests' scatter.
const SCATTER: f64 = 0.05;

fn gain_text(t: &StudyTargets, water: &str) -> Option<String> {
    t.frozen_gain(water).map(|g| format!("{:+.0} %", 100.0 * g))
}

/// Why our UCS parts from (or agrees with) the lab's.
fn ucs_why(t: &StudyTargets, water: &str, temperature_c: f64, ratio: f64) -> String {
    if (ratio - 1.0).abs() <= t.calibration_tolerance() {
        format!(
            "within the study's {} % calibration tolerance",
            t.calibration_tolerance_percent
        )
    } else if temperature_c < 0.0 && water == "dry" {
        let gain = gain_text(t, water).unwrap_or_else(|| "gain".into());
        format!("predicted: a dry skeleton has no pore water to freeze, so the physical model changes it only by thermal strain; the lab's {gain} is a gain of the dry rock itself (residual moisture, or the slower crack growth of cold rock), which the model does not carry, and no factor is fitted to it")
    } else if temperature_c < 0.0 {
        "predicted from the 20 °C calibration (no node calibrated at -20 °C): the pore stage's ice fraction eases the water weakening of the rock bonds, ice bonds the pore water to the grains and to itself, frost growth loads the skeleton; the study calibrated each state to its lab value, so its frozen gain is an input of its model, not a result".into()
    } else {
        "outside the calibration tolerance: connect a dem.calibrate node as the `material` input of dem.freeze/dem.ucs, or its trials did not converge (see the calibration table)".into()
    }
}

/// The UCS of every lab state, then E, ν and the crack angle of every static test.
pub fn rows(ours: &Ours, t: &StudyTargets, out: &mut Vec<BriefRow>, notes: &mut Vec<String>) {
    for u in &t.ucs {
        let (water, temp, target) = (u.water.as_str(), u.temperature_c, u.ucs_mpa);
        match ours
            .specimen
            .iter()
            .find(|s| s.case.water == water && s.case.temperature_c == temp)
        {
            Some(s) => out.push(row(
                "specimen",
                format!("UCS, {} °C {water}", temp),
                format!("{target:.1} MPa"),
                format!("{:.1} MPa", s.ucs_pa * 1e-6),
                rel(s.ucs_pa * 1e-6, target),
                &ucs_why(t, water, temp, s.ucs_pa * 1e-6 / target),
            )),
            None => notes.push(format!(
                "no static test at {temp} °C {water}: its UCS target is not compared"
            )),
        }
    }
    for s in ours.specimen {
        properties(s, t, out);
    }
    scatter_note(ours.specimen, t, notes);
}

fn properties(s: &SpecimenRow, t: &StudyTargets, out: &mut Vec<BriefRow>) {
    let [e_lab, e_scatter] = t.youngs_modulus_gpa;
    if let Some(e) = s.modulus_pa {
        let within = (e * 1e-9 / e_lab - 1.0).abs() <= t.calibration_tolerance();
        out.push(row(
            "specimen",
            format!("E (0.05-0.15 %), {}", state_name(&s.case)),
            format!("{e_lab:.1} ± {e_scatter:.1} GPa"),
            format!("{:.2} GPa", e * 1e-9),
            rel(e * 1e-9, e_lab),
            &if within {
                format!(
                    "within the study's {} % calibration tolerance",
                    t.calibration_tolerance_percent
                )
            } else if s.case.temperature_c < 20.0 {
                "predicted by freezing the 20 °C calibration: ice bonds, ice-stiffened water contacts and thermal strain move E".into()
            } else {
                "outside the calibration tolerance (no calibrated material connected, or trials not converged)".into()
            },
        ));
    }
    let [nu_lab, nu_scatter] = t.poisson_ratio;
    if let Some(nu) = s.poisson_ratio {
        out.push(row("specimen", format!("ν, {}", state_name(&s.case)), format!("{nu_lab:.2} ± {nu_scatter:.2}"), format!("{nu:.3}"), format!("{:+.3}", nu - nu_lab), "ν of a bonded sphere packing follows k_s/k_n and the packing, not a calibration target here"));
    }
    let angle = t.main_crack_angle_deg;
    if let Some(a) = s.main_crack_angle_deg {
        out.push(row(
            "specimen",
            format!("main crack to axis, {}", state_name(&s.case)),
            format!("≈ {angle}°"),
            format!("{a:.0}°"),
            format!("{:+.0}°", a - angle),
            &crack_why(a, s.crack_planarity),
        ));
    }
}

/// Why the main crack angle `a` (°) parts from the brief's: a weakly
/// defined plane (quality below `CLEAR_PLANE_QUALITY`), the low friction
/// angle of a bonded sphere packing (Mohr-Coulomb: 45° − φ/2 to the axis),
/// or a plane steeper than 45°, which no φ > 0 gives (docs/dem.md, "Main
/// crack plane").
fn crack_why(a: f64, planarity: Option<f64>) -> String {
    const DOC: &str = "(docs/dem.md, \"Main crack plane\")";
    match planarity {
        Some(q) if q < CLEAR_PLANE_QUALITY => format!(
            "weakly defined: the cracks spread through the specimen and no single plane stands out {DOC}"
        ),
        _ if a <= 45.0 => format!(
            "Mohr-Coulomb's 45° − φ/2 to the axis gives φ ≈ {:.0}°: a bonded sphere packing has a low friction angle, so its shear band lies below 45° {DOC}",
            90.0 - 2.0 * a
        ),
        _ => format!(
            "steeper than 45°, which Mohr-Coulomb gives with no φ > 0: one specimen's crack path {DOC}"
        ),
    }
}

/// Freezing's effect on the saturated static strength: a note when it is
/// within scatter.
fn scatter_note(specimen: &[SpecimenRow], t: &StudyTargets, notes: &mut Vec<String>) {
    let w = "saturated";
    let u: Vec<f64> = specimen
        .iter()
        .filter(|s| s.case.water == w)
        .map(|s| s.ucs_pa)
        .collect();
    if u.len() < 2 {
        return;
    }
    let (lo, hi) = span(&u);
    if hi / lo - 1.0 < SCATTER {
        let lab = gain_text(t, w).unwrap_or_else(|| "no lab value".into());
        notes.push(format!("{w}: the static strength changes by only {:.1} % across temperature (the study: {lab}); charge factors between temperatures then follow the bar's scatter, not a frozen-rock trend", 100.0 * (hi / lo - 1.0)));
    }
}

#[cfg(test)]
mod tests {
    use super::crack_why;

    #[test]
    fn the_crack_angle_s_why_follows_the_plane() {
        // 33° with a clear plane: φ = 90 − 2·33 = 24°.
        assert!(crack_why(33.0, Some(0.3)).contains("φ ≈ 24°"));
        assert!(crack_why(33.0, None).contains("φ ≈ 24°"));
        assert!(crack_why(33.0, Some(0.05)).starts_with("weakly defined"));
        assert!(crack_why(87.0, Some(0.05)).starts_with("weakly defined"));
        assert!(crack_why(49.0, Some(0.2)).starts_with("steeper than 45°"));
    }
}
