//! The study's figures (`docs/brief.md`) set beside the
//! study pipeline's results: the brief's value, ours, the difference, and
//! why they part. The reasons are the physics the brief itself states and
//! the models this run used; a figure we do not produce is said to be
//! missing, never filled in.

use frostrock_pore::FreezingCurve;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::summary::{BarRow, Case, FitRow, PoreRow, SpecimenRow};

/// One figure of the brief beside ours.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BriefRow {
    /// Scale (pore, specimen, bar, energy, blasting).
    pub scale: String,
    /// Quantity and state.
    pub quantity: String,
    /// The brief's figure, as text.
    pub brief: String,
    /// Ours, as text.
    pub ours: String,
    /// Difference (relative where both are numbers).
    pub difference: String,
    /// Why they part (or agree).
    pub why: String,
}

fn row(
    scale: &str,
    quantity: String,
    brief: String,
    ours: String,
    difference: String,
    why: &str,
) -> BriefRow {
    BriefRow {
        scale: scale.into(),
        quantity,
        brief,
        ours,
        difference,
        why: why.into(),
    }
}

fn rel(ours: f64, brief: f64) -> String {
    format!("{:+.1} %", 100.0 * (ours / brief - 1.0))
}

/// Static strength targets of the brief (water, °C, MPa).
pub const UCS_TARGETS: [(&str, f64, f64); 4] = [
    ("saturated", 20.0, 40.0),
    ("saturated", -20.0, 58.7),
    ("dry", 20.0, 52.3),
    ("dry", -20.0, 57.6),
];

/// The brief's gas pressure to strain rate pairs (MPa, 1/s).
pub const RATE_PAIRS: [(f64, f64); 3] = [(0.25, 200.0), (0.30, 400.0), (0.40, 600.0)];

fn state(c: &Case) -> String {
    format!("{} °C {}", c.temperature_c, c.water)
}

/// All comparisons that the inputs allow.
pub fn compare(
    pore: &[PoreRow],
    curves: &[(String, std::sync::Arc<FreezingCurve>)],
    specimen: &[SpecimenRow],
    bar: &[BarRow],
    fits: &[FitRow],
    charge: &[(Case, Option<f64>, [f64; 2])],
    notes: &mut Vec<String>,
) -> Vec<BriefRow> {
    let mut out = Vec::new();
    // Pore: Table 2 against the freezing curve (saturated: the study's specimens).
    if let Some((_, cv)) = curves
        .iter()
        .find(|(l, _)| l.contains("saturated"))
        .or(curves.first())
    {
        for s in &cv.study {
            let ours = s.predicted_class_fractions.map(|f| {
                format!(
                    "{:.1} / {:.1} / {:.1} %",
                    100.0 * f[0],
                    100.0 * f[1],
                    100.0 * f[2]
                )
            });
            let b = s.study_class_fractions;
            out.push(row(
                "pore",
                format!("T2 peak shares <10 / 10-100 / >100 ms, {} °C", s.temperature_c),
                format!("{:.1} / {:.1} / {:.1} %", 100.0 * b[0], 100.0 * b[1], 100.0 * b[2]),
                ours.unwrap_or_else(|| "–".into()),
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
    if let Some(p) = pore
        .iter()
        .filter(|p| p.case.water == "saturated")
        .min_by(|a, b| a.case.temperature_c.total_cmp(&b.case.temperature_c))
    {
        out.push(row(
            "pore",
            format!("effective (liquid) porosity, {}", state(&p.case)),
            "8.59 → 6.15 %".into(),
            format!("8.59 → {:.2} %", 100.0 * p.unfrozen_water_volumetric),
            format!("{:+.2} points", 100.0 * p.unfrozen_water_volumetric - 6.15),
            "most pore water freezes by -10 °C in this pore-size model; only films and pores of a few nm stay liquid",
        ));
    }
    // Specimen.
    for (water, t, target) in UCS_TARGETS {
        match specimen.iter().find(|s| s.case.water == water && s.case.temperature_c == t) {
            Some(s) => out.push(row(
                "specimen",
                format!("UCS, {} °C {water}", t),
                format!("{target:.1} MPa"),
                format!("{:.1} MPa", s.ucs_pa * 1e-6),
                rel(s.ucs_pa * 1e-6, target),
                if (s.ucs_pa * 1e-6 / target - 1.0).abs() <= 0.05 {
                    "within the study's 5 % calibration tolerance"
                } else if t < 0.0 && water == "dry" {
                    "predicted: a dry skeleton has no pore water to freeze, so the physical model changes it only by thermal strain; the lab's +10 % is a gain of the dry rock itself (residual moisture, or the slower crack growth of cold rock), which the model does not carry, and no factor is fitted to it"
                } else if t < 0.0 {
                    "predicted from the 20 °C calibration (no node calibrated at -20 °C): the pore stage's ice fraction eases the water weakening of the rock bonds, ice bonds the pore water to the grains and to itself, frost growth loads the skeleton; the study calibrated each state to its lab value, so its frozen gain is an input of its model, not a result"
                } else {
                    "outside the calibration tolerance: connect a dem.calibrate node as the `material` input of dem.freeze/dem.ucs, or its trials did not converge (see the calibration table)"
                },
            )),
            None => notes.push(format!("no static test at {t} °C {water}: its UCS target is not compared")),
        }
    }
    for s in specimen {
        if let Some(e) = s.modulus_pa {
            out.push(row(
                "specimen",
                format!("E (0.05-0.15 %), {}", state(&s.case)),
                "4.0 ± 0.2 GPa".into(),
                format!("{:.2} GPa", e * 1e-9),
                rel(e * 1e-9, 4.0),
                if (e * 1e-9 / 4.0 - 1.0).abs() <= 0.05 {
                    "within the study's 5 % calibration tolerance"
                } else if s.case.temperature_c < 20.0 {
                    "predicted by freezing the 20 °C calibration: ice bonds, ice-stiffened water contacts and thermal strain move E"
                } else {
                    "outside the calibration tolerance (no calibrated material connected, or trials not converged)"
                },
            ));
        }
        if let Some(nu) = s.poisson_ratio {
            out.push(row("specimen", format!("ν, {}", state(&s.case)), "0.20 ± 0.02".into(), format!("{nu:.3}"), format!("{:+.3}", nu - 0.20), "ν of a bonded sphere packing follows k_s/k_n and the packing, not a calibration target here"));
        }
        if let Some(a) = s.main_crack_angle_deg {
            out.push(row(
                "specimen",
                format!("main crack to axis, {}", state(&s.case)),
                "≈ 45°".into(),
                format!("{a:.0}°"),
                format!("{:+.0}°", a - 45.0),
                "a coarse packing makes a coarse crack cloud (docs/dem.md)",
            ));
        }
    }
    // Bar: strain rate per gas pressure (mean over states).
    for (gas, rate) in RATE_PAIRS {
        let r: Vec<f64> = bar
            .iter()
            .filter(|b| b.case.gas_pressure_mpa == Some(gas))
            .map(|b| b.strain_rate_per_s)
            .collect();
        if !r.is_empty() {
            let (lo, hi) = r
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
            out.push(row("bar", format!("strain rate at {gas} MPa"), format!("≈ {rate:.0} 1/s"), format!("{lo:.0}-{hi:.0} 1/s"), rel(0.5 * (lo + hi), rate), "with E_i of 100-300 J (striker 7-10 m/s) a 50 mm long specimen reaches ~100-200 1/s (ε̇ ≈ v/L_s); 600 1/s would need v ≈ 30 m/s and E_i ≈ 2.8 kJ (docs/shpb-impact.md)"));
        }
    }
    let rdif_fits = fits.iter().filter(|f| f.law.starts_with("RDIF")).count();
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
    // Freezing's effect on static strength: say when it is within scatter.
    for w in ["dry", "saturated"] {
        let u: Vec<f64> = specimen
            .iter()
            .filter(|s| s.case.water == w)
            .map(|s| s.ucs_pa)
            .collect();
        if u.len() > 1 {
            let (lo, hi) = u
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
            if hi / lo - 1.0 < 0.05 && w == "saturated" {
                notes.push(format!("{w}: the static strength changes by only {:.1} % across temperature (the study: {}); charge factors between temperatures then follow the bar's scatter, not a frozen-rock trend", 100.0 * (hi / lo - 1.0), if w == "dry" { "+10 %" } else { "+47 %" }));
            }
        }
    }
    // Energy.
    let ei: Vec<f64> = bar
        .iter()
        .filter_map(|b| b.energies_j.map(|e| e[0]))
        .collect();
    if !ei.is_empty() {
        let (lo, hi) = ei
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        out.push(row(
            "energy",
            "incident energy E_i".into(),
            "100-300 J".into(),
            format!("{lo:.0}-{hi:.0} J"),
            if lo >= 100.0 * 0.9 && hi <= 300.0 * 1.1 {
                "in range".into()
            } else {
                "out of range".into()
            },
            "the gun model (adiabatic, 60 % efficiency) fitted to the study's energies",
        ));
    }
    let r2: Vec<f64> = fits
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
    // Blasting: the rule against the reference, for states across the threshold from it.
    for (c, f, rule) in charge {
        if c.water != "saturated" || *rule == [1.0, 1.0] {
            continue;
        }
        let b = if c.temperature_c < -10.0 {
            "cut 15-20 % below -10 °C"
        } else {
            "raise 8-10 % above -10 °C"
        };
        let why = match f {
            Some(f) if *f > rule[1] => "ours keeps the absorbed energy per volume in step with the energy to the dynamic peak, which is not lower in this state; the rule counts on frozen rock breaking more easily (brittleness), which that demand does not carry",
            Some(f) if *f < rule[0] => "ours needs less charge than the rule: the state's energy to the dynamic peak is lower, or its absorbed share η higher",
            Some(_) => "within the rule of thumb",
            None => "no charge factor at this pressure: the specimen of this state or of the reference stayed whole (or absorbed nothing), see the advice",
        };
        out.push(row(
            "blasting",
            format!(
                "charge change, {}{}",
                state(c),
                c.gas_pressure_mpa
                    .map(|g| format!(" at {g} MPa"))
                    .unwrap_or_default()
            ),
            format!("{b}: ×{:.3}-{:.3} against the reference", rule[0], rule[1]),
            f.map(|f| format!("×{f:.3} ({:+.1} %)", 100.0 * (f - 1.0)))
                .unwrap_or_else(|| "–".into()),
            f.map(|f| {
                if f >= rule[0] && f <= rule[1] {
                    "within".to_string()
                } else {
                    format!(
                        "{:+.1} % from the range",
                        100.0
                            * (if f > rule[1] {
                                f / rule[1]
                            } else {
                                f / rule[0]
                            } - 1.0)
                    )
                }
            })
            .unwrap_or_default(),
            why,
        ));
    }
    out
}
