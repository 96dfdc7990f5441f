//! The report sections of the DEM stages: packed and drained specimens,
//! the freezing steps, uniaxial tests (with their stress–strain figure) and
//! calibrations.

use std::sync::Arc;

use frostrock_dem::{CalibrationResult, FreezeStepReport, FrozenSpecimen, Specimen, UcsResult};

use super::{line_figure, noted_by_field, section_of, table_section, Noted};
use crate::report::columns::{col, fixed, opt, or_dash, pair, sci, signed, Column};
use crate::report::{Line, LineStyle, Section, Table};

noted_by_field!(Specimen, FrozenSpecimen, UcsResult, CalibrationResult);

/// `dem.pack`'s specimens.
const PACKED: &[Column<Specimen>] = &[
    col("rock particles", |s| s.report.rock_count.to_string()),
    col("water particles", |s| s.report.water_count.to_string()),
    col("bonds rock-rock / rock-water / water-water", |s| {
        let b = &s.report.bond_counts;
        format!("{} / {} / {}", b[0], b[1], b[2])
    }),
    col("porosity (%)", |s| fixed(100.0 * s.report.porosity, 2)),
    col("coordination", |s| fixed(s.report.coordination_number, 2)),
    col("largest overlap / R", |s| {
        fixed(s.report.largest_overlap_ratio, 3)
    }),
    col("isotropic stress (MPa)", |s| {
        fixed(s.report.isotropic_stress_pa * 1e-6, 2)
    }),
    col("radius scale", |s| fixed(s.report.radius_scale, 3)),
];

/// `dem.drain`'s specimens.
const DRAINED: &[Column<Specimen>] = &[
    col("saturation", |s| fixed(s.saturation, 3)),
    col("rock particles", |s| s.report.rock_count.to_string()),
    col("water particles", |s| s.report.water_count.to_string()),
    col("rock-rock bonds", |s| s.report.bond_counts[0].to_string()),
];

/// `dem.freeze`'s steps, a row each.
const FREEZE_STEPS: &[Column<FreezeStepReport>] = &[
    col("T (°C)", |s| fixed(s.temperature_c, 1)),
    col("ice fraction", |s| fixed(s.ice_fraction, 3)),
    col("largest contact force (N)", |s| {
        fixed(s.max_contact_force_n, 2)
    }),
    col("mean contact force (N)", |s| {
        fixed(s.mean_contact_force_n, 3)
    }),
    col("contacts", |s| s.contact_count.to_string()),
    col("bonds broken tensile / shear", |s| {
        pair(s.bonds_broken_tensile, s.bonds_broken_shear)
    }),
    col("contact volume change", |s| {
        or_dash(s.contact_volume_change.map(|v| sci(v, 2)))
    }),
    col("specimen volume strain", |s| {
        sci(s.specimen_volume_strain, 2)
    }),
    col("ice bonds rock-ice / ice-ice", |s| {
        pair(s.ice_bonds_intact[0], s.ice_bonds_intact[1])
    }),
    col("frost growth taken (%)", |s| {
        or_dash(s.frost_growth_taken.map(|v| fixed(100.0 * v, 0)))
    }),
    col("rock-bond weakening multiplier", |s| {
        fixed(s.weakening_multiplier, 3)
    }),
];

/// A modulus in Pa as GPa with two decimals, or a dash.
fn gpa(v: Option<f64>) -> String {
    opt(v.map(|x| x * 1e-9), 2)
}

/// `dem.ucs`'s tests (and the static tests other kinds report).
const UCS: &[Column<UcsResult>] = &[
    col("peak (MPa)", |r| fixed(r.peak_stress_pa * 1e-6, 1)),
    col("strain at peak", |r| fixed(r.strain_at_peak, 4)),
    col("E 0.05-0.15 % (GPa)", |r| gpa(r.youngs_modulus_window_pa)),
    col("E50 (GPa)", |r| gpa(r.youngs_modulus_50_pa)),
    col("ν", |r| opt(r.poisson_ratio, 3)),
    col("cracks tensile / shear", |r| {
        pair(r.tensile_cracks, r.shear_cracks)
    }),
    col("main crack to axis (°)", |r| {
        opt(r.main_crack_angle_deg, 0)
    }),
    col("platen mismatch", |r| {
        let flag = if r.quasi_static {
            ""
        } else {
            " (not quasi-static)"
        };
        format!("{:.3}{flag}", r.platen_mismatch)
    }),
];

/// `dem.calibrate`'s calibrations.
const CALIBRATIONS: &[Column<CalibrationResult>] = &[
    col("peak (MPa)", |c| {
        opt(c.has_target.then_some(c.peak_stress_pa * 1e-6), 1)
    }),
    col("peak error (%)", |c| {
        or_dash(c.has_target.then(|| signed(100.0 * c.peak_error, 1)))
    }),
    col("E (GPa)", |c| gpa(c.youngs_modulus_pa)),
    col("E error (%)", |c| {
        or_dash(c.modulus_error.map(|e| signed(100.0 * e, 1)))
    }),
    col("modulus scale", |c| fixed(c.modulus_scale, 3)),
    col("strength scale", |c| fixed(c.strength_scale, 3)),
    col("water weakening w", |c| opt(c.water_weakening_factor, 3)),
    col("trials", |c| c.trials.len().to_string()),
    col("converged", |c| {
        match (c.has_target, c.converged, c.estimated) {
            (false, _, _) => "no lab target",
            (true, true, _) => "yes",
            (true, false, true) => "estimated: one step, not run",
            (true, false, false) => "no",
        }
        .into()
    }),
];

/// `dem.pack`'s section.
pub fn packed(outputs: &[(String, Arc<Specimen>)]) -> Vec<Section> {
    table_section(
        "DEM specimens (packed)",
        "specimen",
        outputs,
        PACKED,
        vec![],
    )
}

/// `dem.drain`'s section.
pub fn drained(outputs: &[(String, Arc<Specimen>)]) -> Vec<Section> {
    table_section(
        "DEM specimens (drained)",
        "specimen",
        outputs,
        DRAINED,
        vec![],
    )
}

/// `dem.freeze`'s section: a row a freezing step.
pub fn freezing(outputs: &[(String, Arc<FrozenSpecimen>)]) -> Vec<Section> {
    let steps = outputs
        .iter()
        .flat_map(|(id, f)| f.steps.iter().map(move |s| (id.as_str(), s)));
    let table = Table::of_rows("specimen", steps, FREEZE_STEPS);
    section_of("DEM freezing", table, vec![], outputs)
}

/// Uniaxial tests under `heading`: their table and stress–strain figure.
pub fn ucs(heading: &str, outputs: &[(String, Arc<UcsResult>)]) -> Vec<Section> {
    let lines: Vec<Line> = outputs
        .iter()
        .map(|(id, r)| {
            Line::new(
                id.clone(),
                r.curve.axial_strain.iter().map(|e| 100.0 * e).collect(),
                r.curve.axial_stress_pa.iter().map(|s| s * 1e-6).collect(),
                LineStyle::Line,
            )
        })
        .collect();
    let figure = line_figure(
        "ucs-stress-strain",
        "DEM uniaxial stress against axial strain",
        "Uniaxial compression",
        ["axial strain (%)", "axial stress (MPa)"],
        lines,
    );
    table_section(heading, "test", outputs, UCS, vec![figure])
}

/// `dem.calibrate`'s section.
pub fn calibrations(outputs: &[(String, Arc<CalibrationResult>)]) -> Vec<Section> {
    table_section(
        "DEM calibration",
        "calibration",
        outputs,
        CALIBRATIONS,
        vec![],
    )
}
