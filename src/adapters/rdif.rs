//! Adapter of `shpb.rdif`: the dynamic increase factor RDIF = σ_d/σ_s of the
//! processed tests of one rock state and its fit RDIF = 1 + k·ε̇^m
//! (`frostrock_shpb::rdif`). The static strength is a param or comes from a
//! static test (`dem.ucs`) or a calibration (`dem.calibrate`).

use std::sync::Arc;

use frostrock_dem::{CalibrationResult, UcsResult};
use frostrock_shpb::rdif::{self, RdifParams, RdifResult};
use frostrock_shpb::signal::ProcessedTest;

use super::notes_block;
use crate::report::{Block, Figure, Line, LineStyle, Plot, Section, Table};
use crate::report_ctx::ReportCtx;
use crate::stage::{Ctx, InputSpec, Inputs, StageError, TypedStage};

/// `shpb.rdif`.
pub struct Rdif;

/// The static strength (Pa) and its source: the param first, then the input.
fn static_strength(p: &RdifParams, inputs: &Inputs) -> Result<(f64, String), StageError> {
    if let Some(s) = p.static_strength_mpa {
        return Ok((s * 1e6, format!("given: {s} MPa")));
    }
    match inputs.type_of("static_test") {
        Some("UcsResult") => {
            let u = inputs.one::<UcsResult>("static_test")?;
            Ok((u.peak_stress_pa, "static test (dem.ucs peak)".into()))
        }
        Some("CalibrationResult") => {
            let c = inputs.one::<CalibrationResult>("static_test")?;
            Ok((c.peak_stress_pa, "calibration (dem.calibrate peak)".into()))
        }
        _ => Err(StageError::bad_input(
            "shpb.rdif needs a static strength: set static_strength_mpa or connect static_test",
        )),
    }
}

impl TypedStage for Rdif {
    const KIND: &'static str = "shpb.rdif";
    const VERSION: &'static str = "2";
    const ABOUT: &'static str = "dynamic increase factor RDIF = σ_d/σ_s of processed tests and its fit RDIF = 1 + k·ε̇^m (log-linear start, least squares in linear space)";
    const INPUTS: &'static [InputSpec] = &[
        InputSpec {
            name: "tests",
            types: &["ProcessedTest"],
            many: true,
            optional: false,
            doc: "processed tests of one rock state, collected across impact speeds (e.g. gas pressure)",
        },
        InputSpec {
            name: "static_test",
            types: &["UcsResult", "CalibrationResult"],
            many: false,
            optional: true,
            doc: "the static strength σ_s: a dem.ucs peak or a dem.calibrate peak (static_strength_mpa overrides)",
        },
    ];
    type Params = RdifParams;
    type Output = RdifResult;
    const OUTPUT: &'static str = "RdifResult";
    fn run(p: &RdifParams, inputs: &Inputs, _: &Ctx) -> Result<RdifResult, StageError> {
        let (sigma_s, source) = static_strength(p, inputs)?;
        let tests: Vec<(String, ProcessedTest)> = inputs
            .many::<ProcessedTest>("tests")?
            .into_iter()
            .map(|(l, t)| (l, (*t).clone()))
            .collect();
        rdif::rdif(p, &tests, sigma_s, &source).map_err(|e| StageError::bad_input(e.to_string()))
    }
    fn report(outputs: &[(String, Arc<RdifResult>)], _: &dyn ReportCtx) -> Vec<Section> {
        vec![rdif_section(outputs)]
    }
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "–".into())
}

fn sci(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.3e}")).unwrap_or_else(|| "–".into())
}

/// A table of the fits, a table of the tests and one RDIF–strain-rate plot.
pub fn rdif_section(outputs: &[(String, Arc<RdifResult>)]) -> Section {
    let fits = outputs
        .iter()
        .map(|(id, r)| {
            let f = r.fit.as_ref();
            vec![
                format!("`{id}`"),
                format!("{:.1}", r.static_strength_pa * 1e-6),
                r.static_source.clone(),
                sci(f.map(|f| f.k)),
                sci(f.and_then(|f| f.k_std_error)),
                opt(f.map(|f| f.m), 3),
                opt(f.and_then(|f| f.m_std_error), 3),
                opt(f.and_then(|f| f.r2), 4),
                opt(f.map(|f| f.rmse), 4),
                r.points.len().to_string(),
            ]
        })
        .collect();
    let mut points = Vec::new();
    for (id, r) in outputs {
        for p in &r.points {
            points.push(vec![
                format!("`{id}`"),
                p.label.clone(),
                format!("{:.0}", p.strain_rate_per_s),
                format!("{:.1}", p.dynamic_strength_pa * 1e-6),
                format!("{:.3}", p.rdif),
                opt(p.fitted_rdif, 3),
                opt(p.residual, 4),
            ]);
        }
    }
    let h = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let mut blocks = vec![
        Block::Text("RDIF = σ_d/σ_s = 1 + k·ε̇^m (ε̇ in 1/s, k in s^m), least squares in linear space from a log-linear start.".into()),
        Block::Table(Table {
            headers: h(&["state", "σ_s (MPa)", "σ_s from", "k", "± k", "m", "± m", "R²", "RMS residual", "tests"]),
            rows: fits,
        }),
        Block::Table(Table {
            headers: h(&["state", "test", "strain rate (1/s)", "σ_d (MPa)", "RDIF", "fitted", "residual"]),
            rows: points,
        }),
    ];
    blocks.extend(notes_block(outputs.iter().map(|(id, r)| (id, &r.notes))));
    let mut lines = Vec::new();
    for (id, r) in outputs {
        let x: Vec<f64> = r.points.iter().map(|p| p.strain_rate_per_s).collect();
        lines.push(Line::new(
            id.clone(),
            x.clone(),
            r.points.iter().map(|p| p.rdif).collect(),
            LineStyle::Points,
        ));
        if let Some(f) = &r.fit {
            let (lo, hi) = x
                .iter()
                .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
            let xs: Vec<f64> = (0..=40).map(|i| lo + (hi - lo) * i as f64 / 40.0).collect();
            let ys = xs.iter().map(|v| 1.0 + f.k * v.powf(f.m)).collect();
            lines.push(Line::new(
                format!("{id} fit (m {:.2})", f.m),
                xs,
                ys,
                LineStyle::Dashed,
            ));
        }
    }
    blocks.push(Block::Figure {
        file_stem: "rdif".into(),
        caption: "Dynamic increase factor against strain rate, tests (points) and fits (dashed)"
            .into(),
        figure: Figure::Plot(Plot::linear(
            "RDIF against strain rate",
            "strain rate (1/s)",
            "RDIF = σ_d/σ_s",
            lines,
        )),
    });
    Section {
        heading: "Dynamic increase factor".into(),
        blocks,
    }
}
