//! Report of `study.summary`: one table per scale, the frozen strength
//! gain, the fits, the charge factors, the brief beside ours, the notes, then
//! the plots ([`super::summary_figures`]).

use frostrock_study::rows::{ChargeRow, GAIN_AT_C};
use frostrock_study::{
    BarRow, BriefRow, Case, FitRow, PoreRow, SpecimenRow, StudySummary, StudyTargets,
};

use super::summary_figures::figures;
use crate::report::columns::{col, fixed, opt, or_dash, pair, Column, DASH};
use crate::report::{Block, Section, Table};
use crate::sections::bullets;

/// A state as `T °C water[, p MPa]`.
fn st(c: &Case) -> String {
    match c.gas_pressure_mpa {
        Some(g) => format!("{} °C {}, {g} MPa", c.temperature_c, c.water),
        None => format!("{} °C {}", c.temperature_c, c.water),
    }
}

/// `v·scale` with `digits` decimals, or a dash.
fn scaled(v: Option<f64>, scale: f64, digits: usize) -> String {
    opt(v.map(|x| x * scale), digits)
}

/// A table of `items` under `columns`.
fn table<T>(items: &[T], columns: &[Column<T>]) -> Block {
    Block::Table(Table::of_items(items, columns))
}

const PORE: &[Column<PoreRow>] = &[
    col("state", |p| st(&p.case)),
    col("ice fraction of pore water", |p| fixed(p.ice_fraction, 3)),
    col("ice saturation", |p| fixed(p.ice_saturation, 3)),
    col("unfrozen water (vol. %)", |p| {
        fixed(100.0 * p.unfrozen_water_volumetric, 3)
    }),
    col("T2 shares <10 / 10-100 / >100 ms (%)", |p| {
        or_dash(p.class_fractions.map(|f| {
            format!(
                "{:.1} / {:.1} / {:.1}",
                100.0 * f[0],
                100.0 * f[1],
                100.0 * f[2]
            )
        }))
    }),
];

const SPECIMEN: &[Column<SpecimenRow>] = &[
    col("state", |r| st(&r.case)),
    col("UCS (MPa)", |r| fixed(r.ucs_pa * 1e-6, 1)),
    col("strain at peak", |r| fixed(r.strain_at_peak, 4)),
    col("E (GPa)", |r| scaled(r.modulus_pa, 1e-9, 2)),
    col("ν", |r| opt(r.poisson_ratio, 3)),
    col("cracks tensile / shear", |r| {
        pair(r.tensile_cracks, r.shear_cracks)
    }),
    col("main crack to axis (°)", |r| {
        opt(r.main_crack_angle_deg, 0)
    }),
];

/// One of a bar test's energies (incident, reflected, transmitted, absorbed), J.
fn energy(r: &BarRow, k: usize) -> String {
    opt(r.energies_j.map(|e| e[k]), 1)
}

const BAR: &[Column<BarRow>] = &[
    col("test", |r| st(&r.case)),
    col("σ_d (MPa)", |r| fixed(r.dynamic_strength_pa * 1e-6, 1)),
    col("E_d (GPa)", |r| scaled(r.dynamic_modulus_pa, 1e-9, 2)),
    col("ε̇ (1/s)", |r| fixed(r.strain_rate_per_s, 0)),
    col("RDIF", |r| opt(r.rdif, 3)),
    col("E_i (J)", |r| energy(r, 0)),
    col("E_r (J)", |r| energy(r, 1)),
    col("E_t (J)", |r| energy(r, 2)),
    col("E_a (J)", |r| energy(r, 3)),
    col("η", |r| opt(r.absorbed_fraction, 3)),
    col("∫σdε to peak (MJ/m³)", |r| {
        scaled(r.energy_to_peak_j_m3, 1e-6, 3)
    }),
    col(
        "fragments: mean (mm) / <1 mm (%) / fines (%) / class / crack D",
        |r| {
            or_dash(r.fragments.as_ref().map(|f| {
                format!(
                    "{:.2} / {:.1} / {:.1} / {} / {}",
                    f.mean_size_m * 1e3,
                    100.0 * f.under_1mm_mass_fraction + 0.0,
                    100.0 * f.fines_mass_fraction + 0.0,
                    f.failure_class,
                    opt(f.crack_fractal_dimension, 2)
                )
            }))
        },
    ),
];

const FITS: &[Column<FitRow>] = &[
    col("state", |f| st(&f.case)),
    col("law", |f| f.law.clone()),
    col("coefficients", |f| f.coefficients.clone()),
    col("R²", |f| opt(f.r2, 4)),
];

const CHARGE: &[Column<ChargeRow>] = &[
    col("state", |(c, _, _)| st(c)),
    col("ours Q/Q_ref", |(_, f, _)| opt(*f, 3)),
    col("rule of thumb", |(_, _, r)| {
        format!("{:.3}-{:.3}", r[0], r[1])
    }),
];

const BRIEF: &[Column<BriefRow>] = &[
    col("scale", |r| r.scale.clone()),
    col("quantity", |r| r.quantity.clone()),
    col("brief", |r| r.brief.clone()),
    col("ours", |r| r.ours.clone()),
    col("difference", |r| r.difference.clone()),
    col("why", |r| r.why.clone()),
];

/// The report section of one summary; `targets` are its node's.
pub fn section(id: &str, s: &StudySummary, targets: &StudyTargets) -> Section {
    let mut b = Vec::new();
    b.push(Block::Text(format!(
        "`{id}`: pore → specimen → bar → energy → blasting, every state of the matrix."
    )));
    b.push(Block::Text("**Pore scale.**".into()));
    b.push(table(&s.pore, PORE));
    b.push(Block::Text("**Specimen scale (static).**".into()));
    b.push(table(&s.specimen, SPECIMEN));
    if !s.frozen_gain.is_empty() {
        b.push(Block::Text("**Frozen strength: physics, the study's per-state fit and the lab.** The prediction is the 20 °C calibration frozen by physics (no node calibrated at −10 or −20 °C); the per-state fit is the study's approach, each lab state calibrated to its own UCS; its strength scale on the physical bond set is what physics must still explain.".into()));
        let fit = |w: &str, t: f64| {
            s.per_state
                .iter()
                .find(|r| r.case.water == w && r.case.temperature_c == t)
        };
        let mut rows = Vec::new();
        for g in &s.frozen_gain {
            for (k, t) in GAIN_AT_C.into_iter().enumerate() {
                let lab = match k {
                    0 => Some(g.lab_mpa[0]),
                    2 => Some(g.lab_mpa[1]),
                    _ => None,
                };
                let f = fit(&g.water, t);
                rows.push(vec![
                    format!("{t} °C {}", g.water),
                    lab.map(|v| format!("{v:.1}"))
                        .unwrap_or_else(|| "no lab value".into()),
                    opt(g.predicted_mpa[k], 1),
                    match (g.predicted_mpa[k], lab) {
                        (Some(p), Some(l)) => format!("{:+.1} %", 100.0 * (p / l - 1.0)),
                        _ => DASH.into(),
                    },
                    match f {
                        Some(f) if f.has_target && f.estimated => {
                            "not run (one secant step)".into()
                        }
                        Some(f) if f.has_target => format!("{:.1}", f.peak_pa * 1e-6),
                        Some(_) => "no lab target".into(),
                        None => DASH.into(),
                    },
                    match f {
                        Some(f) if f.has_target => format!(
                            "strengths ×{:.3}, moduli ×{:.3}{}",
                            f.strength_scale,
                            f.modulus_scale,
                            if f.estimated { " (estimated)" } else { "" }
                        ),
                        _ => DASH.into(),
                    },
                ]);
            }
            rows.push(vec![
                format!("gain 20 → −20 °C, {}", g.water),
                format!("{:+.1} %", 100.0 * g.lab_gain),
                g.predicted_gain
                    .map(|x| format!("{:+.1} %", 100.0 * x))
                    .unwrap_or_else(|| DASH.into()),
                g.share_explained
                    .map(|x| format!("{:.0} % of the lab's gain explained", 100.0 * x))
                    .unwrap_or_else(|| DASH.into()),
                DASH.into(),
                DASH.into(),
            ]);
        }
        let headers = [
            "state",
            "lab UCS (MPa)",
            "predicted (MPa)",
            "predicted − lab",
            "per-state fit (MPa)",
            "what physics must explain",
        ];
        b.push(Block::Table(Table {
            headers: headers.map(String::from).to_vec(),
            rows,
        }));
    }
    b.push(Block::Text("**Bar and energy scale.** Fragments only with the DEM specimen in the bar (`specimen_model = \"dem\"`); the wave/lumped models give none.".into()));
    b.push(table(&s.bar, BAR));
    b.push(Block::Text("**Fits per state.**".into()));
    b.push(table(&s.fits, FITS));
    b.push(Block::Text(
        "**Charge against the reference state.**".into(),
    ));
    b.push(table(&s.charge, CHARGE));
    b.push(Block::Text("**The brief beside ours.**".into()));
    b.push(table(&s.brief, BRIEF));
    b.extend(bullets(s.notes.iter().cloned()));
    b.extend(figures(id, s, targets));
    Section {
        heading: "Study summary".into(),
        blocks: b,
    }
}
