//! Pore scale: the NMR table against the freezing curve, and the liquid
//! porosity of the coldest saturated state.

use super::row::{row, Ours};
use crate::case::state_name;
use crate::rows::BriefRow;
use crate::targets::StudyTargets;

fn shares(f: [f64; 3]) -> String {
    format!(
        "{:.1} / {:.1} / {:.1} %",
        100.0 * f[0],
        100.0 * f[1],
        100.0 * f[2]
    )
}

/// The NMR table's T2 shares and area changes (the table the freezing curve
/// was compared with: `pore.curve`'s `study` param, the study's Table 2 by
/// default) and the liquid porosity.
pub fn rows(ours: &Ours, t: &StudyTargets, out: &mut Vec<BriefRow>, notes: &mut Vec<String>) {
    let curves = ours.curves;
    // Saturated: the study's specimens.
    if let Some((_, cv)) = curves
        .iter()
        .find(|(l, _)| l.contains("saturated"))
        .or(curves.first())
    {
        for s in &cv.study {
            let b = s.study_class_fractions;
            out.push(row(
                "pore",
                format!("T2 peak shares <10 / 10-100 / >100 ms, {} °C", s.temperature_c),
                shares(b),
                s.predicted_class_fractions.map(shares).unwrap_or_else(|| "–".into()),
                s.predicted_class_fractions.map(|f| format!("{:+.1} points (peak 1)", 100.0 * (f[0] - b[0]))).unwrap_or_default(),
                "the liquid left below 0 °C sits in the smallest pores (Gibbs-Thomson) and wall films, so the spectrum shifts to short T2",
            ));
            if s.temperature_c != 20.0 {
                out.push(row(
                    "pore",
                    format!("spectral area change, {} °C", s.temperature_c),
                    format!("{:+.1} %", 100.0 * s.study_area_change),
                    s.predicted_area_change.map(|v| format!("{:+.1} %", 100.0 * v)).unwrap_or_else(|| "–".into()),
                    s.predicted_area_change.map(|v| format!("{:+.1} points", 100.0 * (v - s.study_area_change))).unwrap_or_default(),
                    "ice is invisible to this NMR and the Curie gain (~16 %) cannot offset the lost liquid: a rising area cannot come from pore physics",
                ));
            }
        }
    } else {
        notes
            .push("no freezing curve connected: the NMR table of the brief is not compared".into());
    }
    let [warm, cold] = t.liquid_porosity_percent;
    if let Some(p) = ours
        .pore
        .iter()
        .filter(|p| p.case.water == "saturated")
        .min_by(|a, b| a.case.temperature_c.total_cmp(&b.case.temperature_c))
    {
        out.push(row(
            "pore",
            format!("effective (liquid) porosity, {}", state_name(&p.case)),
            format!("{warm:.2} → {cold:.2} %"),
            format!("{warm:.2} → {:.2} %", 100.0 * p.unfrozen_water_volumetric),
            format!("{:+.2} points", 100.0 * p.unfrozen_water_volumetric - cold),
            "most pore water freezes by -10 °C in this pore-size model; only films and pores of a few nm stay liquid",
        ));
    }
}
