//! Adapter of `study.summary` (`frostrock_study::summarise`): the whole
//! study on one page. It collects every scale's results across the matrix
//! (pore states and their freezing curve, static tests, processed bar tests,
//! energy balances and trends, RDIF fits, blast advice, the per-state
//! calibrations), hands them to the crate with each test's energy to the
//! dynamic peak, and writes one table per scale, the lab's figures beside
//! ours and the plots. Rock states are read from the fan-in labels
//! (`temperature_c=-10,water=dry,...`).

use std::sync::Arc;

use frostrock_shpb::signal::ProcessedTest;
use frostrock_study::{summarise, BarTest, Labelled, StudySummary, SummaryInputs, SummaryParams};

use crate::adapters::blast::energy_to_peak;
use crate::report::Section;
use crate::report_ctx::ReportCtx;
use crate::sections::study::summary::section;
use crate::stage::{Ctx, InputSpec, Inputs, StageError, TypedStage};

/// `study.summary`.
pub struct Summary;

/// A fan-in, or none when it is not connected.
fn many<T: serde::de::DeserializeOwned + Clone + Send + Sync + 'static>(
    inputs: &Inputs,
    name: &str,
) -> Labelled<T> {
    inputs.many::<T>(name).unwrap_or_default()
}

/// Every fan-in of the summary, each test with its energy to the peak.
fn read(inputs: &Inputs) -> SummaryInputs {
    let tests = many::<ProcessedTest>(inputs, "tests")
        .into_iter()
        .map(|(label, test)| BarTest {
            energy_to_peak_j_m3: energy_to_peak(&test),
            label,
            test,
        })
        .collect();
    SummaryInputs {
        pore: many(inputs, "pore"),
        curves: many(inputs, "curves"),
        static_tests: many(inputs, "static_tests"),
        tests,
        balances: many(inputs, "balances"),
        impacts: many(inputs, "impacts"),
        rdif: many(inputs, "rdif"),
        trends: many(inputs, "trends"),
        advice: many(inputs, "advice"),
        per_state: many(inputs, "per_state"),
    }
}

/// The params of summary node `id` (the defaults when the run does not say).
fn params_of(id: &str, ctx: &dyn ReportCtx) -> SummaryParams {
    ctx.params(id)
        .and_then(|v| serde_json::from_value(v.clone()).ok())
        .unwrap_or_default()
}

impl TypedStage for Summary {
    const KIND: &'static str = "study.summary";
    const VERSION: &'static str = "4";
    const ABOUT: &'static str = "the whole study on one page: a table per scale (pore, specimen, bar, energy), fits per state, charge factors, and each figure of the brief beside ours";
    const INPUTS: &'static [InputSpec] = &[
        InputSpec::many(
            "pore",
            &["FreezeState"],
            "pore states over temperature and water",
        ).optional(),
        InputSpec::many(
            "curves",
            &["FreezingCurve"],
            "freezing curves (pore.curve) over water",
        ).optional(),
        InputSpec::many(
            "static_tests",
            &["UcsResult"],
            "static tests over temperature and water",
        ).optional(),
        InputSpec::many(
            "tests",
            &["ProcessedTest"],
            "processed bar tests over temperature, water and gas pressure",
        ).optional(),
        InputSpec::many(
            "balances",
            &["EnergyBalance"],
            "their energy balances over the same axes",
        ).optional(),
        InputSpec::many(
            "impacts",
            &["ImpactReport"],
            "the simulated impacts over the same axes (fragments of a DEM specimen)",
        ).optional(),
        InputSpec::many(
            "rdif",
            &["RdifResult"],
            "RDIF fits over temperature and water",
        ).optional(),
        InputSpec::many(
            "trends",
            &["EnergyTrend"],
            "energy trends over temperature and water",
        ).optional(),
        InputSpec::many("advice", &["BlastAdvice"], "blast advice over gas pressure").optional(),
        InputSpec::many(
            "per_state",
            &["CalibrationResult"],
            "the study's approach beside physics: each state calibrated to its own lab UCS, over temperature and water",
        ).optional(),
    ];
    type Params = SummaryParams;
    type Output = StudySummary;
    const OUTPUT: &'static str = "StudySummary";
    fn run(p: &SummaryParams, inputs: &Inputs, _: &Ctx) -> Result<StudySummary, StageError> {
        summarise(p, &read(inputs)).map_err(|e| StageError::bad_input(e.to_string()))
    }
    fn report(outputs: &[(String, Arc<StudySummary>)], ctx: &dyn ReportCtx) -> Vec<Section> {
        outputs
            .iter()
            .map(|(id, s)| section(id, s, &params_of(id, ctx).targets))
            .collect()
    }
}
