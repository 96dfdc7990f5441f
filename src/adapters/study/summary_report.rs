//! Report of `study.summary`: one table per scale, the frozen strength
//! gain, the fits, the charge factors, the brief beside ours, the notes, then
//! the plots ([`super::summary_figures`]).

use frostrock_study::rows::GAIN_AT_C;
use frostrock_study::{Case, StudySummary, StudyTargets};

use super::summary_figures::figures;
use crate::report::{Block, Section, Table};

fn opt(v: Option<f64>, scale: f64, digits: usize) -> String {
    v.map(|x| format!("{:.*}", digits, x * scale))
        .unwrap_or_else(|| "–".into())
}

fn st(c: &Case) -> String {
    match c.gas_pressure_mpa {
        Some(g) => format!("{} °C {}, {g} MPa", c.temperature_c, c.water),
        None => format!("{} °C {}", c.temperature_c, c.water),
    }
}

fn table(headers: &[&str], rows: Vec<Vec<String>>) -> Block {
    Block::Table(Table {
        headers: headers.iter().map(|h| h.to_string()).collect(),
        rows,
    })
}

/// The report section of one summary; `targets` are its node's.
pub fn section(id: &str, s: &StudySummary, targets: &StudyTargets) -> Section {
    let mut b = Vec::new();
    b.push(Block::Text(format!(
        "`{id}`: pore → specimen → bar → energy → blasting, every state of the matrix."
    )));
    b.push(Block::Text("**Pore scale.**".into()));
    b.push(table(
        &[
            "state",
            "ice fraction of pore water",
            "ice saturation",
            "unfrozen water (vol. %)",
            "T2 shares <10 / 10-100 / >100 ms (%)",
        ],
        s.pore
            .iter()
            .map(|p| {
                vec![
                    st(&p.case),
                    format!("{:.3}", p.ice_fraction),
                    format!("{:.3}", p.ice_saturation),
                    format!("{:.3}", 100.0 * p.unfrozen_water_volumetric),
                    p.class_fractions
                        .map(|f| {
                            format!(
                                "{:.1} / {:.1} / {:.1}",
                                100.0 * f[0],
                                100.0 * f[1],
                                100.0 * f[2]
                            )
                        })
                        .unwrap_or_else(|| "–".into()),
                ]
            })
            .collect(),
    ));
    b.push(Block::Text("**Specimen scale (static).**".into()));
    b.push(table(
        &[
            "state",
            "UCS (MPa)",
            "strain at peak",
            "E (GPa)",
            "ν",
            "cracks tensile / shear",
            "main crack to axis (°)",
        ],
        s.specimen
            .iter()
            .map(|r| {
                vec![
                    st(&r.case),
                    format!("{:.1}", r.ucs_pa * 1e-6),
                    format!("{:.4}", r.strain_at_peak),
                    opt(r.modulus_pa, 1e-9, 2),
                    opt(r.poisson_ratio, 1.0, 3),
                    format!("{} / {}", r.tensile_cracks, r.shear_cracks),
                    opt(r.main_crack_angle_deg, 1.0, 0),
                ]
            })
            .collect(),
    ));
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
                    opt(g.predicted_mpa[k], 1.0, 1),
                    match (g.predicted_mpa[k], lab) {
                        (Some(p), Some(l)) => format!("{:+.1} %", 100.0 * (p / l - 1.0)),
                        _ => "–".into(),
                    },
                    match f {
                        Some(f) if f.has_target => format!("{:.1}", f.peak_pa * 1e-6),
                        Some(_) => "no lab target".into(),
                        None => "–".into(),
                    },
                    match f {
                        Some(f) if f.has_target => format!(
                            "strengths ×{:.3}, moduli ×{:.3}",
                            f.strength_scale, f.modulus_scale
                        ),
                        _ => "–".into(),
                    },
                ]);
            }
            rows.push(vec![
                format!("gain 20 → −20 °C, {}", g.water),
                format!("{:+.1} %", 100.0 * g.lab_gain),
                g.predicted_gain
                    .map(|x| format!("{:+.1} %", 100.0 * x))
                    .unwrap_or_else(|| "–".into()),
                g.share_explained
                    .map(|x| format!("{:.0} % of the lab's gain explained", 100.0 * x))
                    .unwrap_or_else(|| "–".into()),
                "–".into(),
                "–".into(),
            ]);
        }
        b.push(table(
            &[
                "state",
                "lab UCS (MPa)",
                "predicted (MPa)",
                "predicted − lab",
                "per-state fit (MPa)",
                "what physics must explain",
            ],
            rows,
        ));
    }
    b.push(Block::Text("**Bar and energy scale.** Fragments only with the DEM specimen in the bar (`specimen_model = \"dem\"`); the wave/lumped models give none.".into()));
    b.push(table(
        &[
            "test",
            "σ_d (MPa)",
            "E_d (GPa)",
            "ε̇ (1/s)",
            "RDIF",
            "E_i (J)",
            "E_r (J)",
            "E_t (J)",
            "E_a (J)",
            "η",
            "∫σdε to peak (MJ/m³)",
            "fragments: mean (mm) / <1 mm (%) / fines (%) / class / crack D",
        ],
        s.bar
            .iter()
            .map(|r| {
                let e = |k: usize| opt(r.energies_j.map(|e| e[k]), 1.0, 1);
                vec![
                    st(&r.case),
                    format!("{:.1}", r.dynamic_strength_pa * 1e-6),
                    opt(r.dynamic_modulus_pa, 1e-9, 2),
                    format!("{:.0}", r.strain_rate_per_s),
                    opt(r.rdif, 1.0, 3),
                    e(0),
                    e(1),
                    e(2),
                    e(3),
                    opt(r.absorbed_fraction, 1.0, 3),
                    opt(r.energy_to_peak_j_m3, 1e-6, 3),
                    r.fragments
                        .as_ref()
                        .map(|f| {
                            format!(
                                "{:.2} / {:.1} / {:.1} / {} / {}",
                                f.mean_size_m * 1e3,
                                100.0 * f.under_1mm_mass_fraction + 0.0,
                                100.0 * f.fines_mass_fraction + 0.0,
                                f.failure_class,
                                opt(f.crack_fractal_dimension, 1.0, 2)
                            )
                        })
                        .unwrap_or_else(|| "–".into()),
                ]
            })
            .collect(),
    ));
    b.push(Block::Text("**Fits per state.**".into()));
    b.push(table(
        &["state", "law", "coefficients", "R²"],
        s.fits
            .iter()
            .map(|f| {
                vec![
                    st(&f.case),
                    f.law.clone(),
                    f.coefficients.clone(),
                    opt(f.r2, 1.0, 4),
                ]
            })
            .collect(),
    ));
    b.push(Block::Text(
        "**Charge against the reference state.**".into(),
    ));
    b.push(table(
        &["state", "ours Q/Q_ref", "rule of thumb"],
        s.charge
            .iter()
            .map(|(c, f, r)| vec![st(c), opt(*f, 1.0, 3), format!("{:.3}-{:.3}", r[0], r[1])])
            .collect(),
    ));
    b.push(Block::Text("**The brief beside ours.**".into()));
    b.push(table(
        &["scale", "quantity", "brief", "ours", "difference", "why"],
        s.brief
            .iter()
            .map(|r| {
                vec![
                    r.scale.clone(),
                    r.quantity.clone(),
                    r.brief.clone(),
                    r.ours.clone(),
                    r.difference.clone(),
                    r.why.clone(),
                ]
            })
            .collect(),
    ));
    if !s.notes.is_empty() {
        b.push(Block::Text(
            s.notes
                .iter()
                .map(|n| format!("- {n}"))
                .collect::<Vec<_>>()
                .join("\n"),
        ));
    }
    b.extend(figures(id, s, targets));
    Section {
        heading: "Study summary".into(),
        blocks: b,
    }
}
