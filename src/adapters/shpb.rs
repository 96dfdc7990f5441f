//! Adapters of the bar-scale stages: `shpb.import` (measured lab records),
//! `shpb.process` (three-wave processing) and `shpb.impact` (simulation).

use std::sync::Arc;

use frostrock_coupling as coupling;
use frostrock_shpb::signal::{self, ImportParams};
use frostrock_shpb::sim::{self, ImpactReport};
use frostrock_shpb::BarRecord;

use crate::report::Section;
use crate::report_ctx::ReportCtx;
use crate::sections::shpb as sections;
use crate::stage::{series, Ctx, FileParam, InputSpec, Inputs, Series, StageError, TypedStage};

/// `shpb.import`.
pub struct Import;

impl TypedStage for Import {
    const KIND: &'static str = "shpb.import";
    const VERSION: &'static str = "1";
    const ABOUT: &'static str = "read a measured Hopkinson-bar record (CSV or workbook; volts or strain) with its bar set-up";
    const INPUTS: &'static [InputSpec] = &[];
    type Params = ImportParams;
    type Output = BarRecord;
    const OUTPUT: &'static str = "BarRecord";
    fn files(p: &ImportParams) -> Vec<FileParam> {
        vec![FileParam {
            key: "file",
            path: p.file.clone(),
        }]
    }
    fn run(p: &ImportParams, _: &Inputs, ctx: &Ctx) -> Result<BarRecord, StageError> {
        let f = &ctx.files[0];
        signal::import(p, &f.path, &f.bytes)
            .map_err(|e| StageError::bad_input(format!("{}: {e}", f.path)))
    }
    fn series(r: &BarRecord) -> Vec<Series> {
        vec![gauge_series(r)]
    }
    fn report(outputs: &[(String, Arc<BarRecord>)], _: &dyn ReportCtx) -> Vec<Section> {
        sections::records("Bar records (imported)", outputs)
    }
}

/// A bar record input that may be a lab record or a simulated test.
pub fn record_input(inputs: &Inputs, name: &str) -> Result<Arc<BarRecord>, StageError> {
    match inputs.type_of(name) {
        Some("ImpactReport") => Ok(Arc::new(inputs.one::<ImpactReport>(name)?.record.clone())),
        _ => inputs.one::<BarRecord>(name),
    }
}

/// The two gauge channels of a record against time.
pub fn gauge_series(r: &BarRecord) -> Series {
    let t: Vec<f64> = (0..r.len()).map(|i| r.time_s(i)).collect();
    series(
        "gauges",
        &[
            ("time_s", &t),
            ("incident_strain", &r.incident_strain),
            ("transmitted_strain", &r.transmitted_strain),
        ],
    )
}

/// `shpb.process`.
pub struct Process;

impl TypedStage for Process {
    const KIND: &'static str = "shpb.process";
    const VERSION: &'static str = "1";
    const ABOUT: &'static str = "three-wave and two-wave processing of a bar record: stress, strain, strain rate, force balance, peak, dynamic modulus";
    const INPUTS: &'static [InputSpec] = &[InputSpec {
        name: "record",
        types: &["BarRecord", "ImpactReport"],
        many: false,
        optional: false,
        doc: "a bar record from shpb.import, or a simulated test from shpb.impact",
    }];
    type Params = signal::ProcessParams;
    type Output = signal::ProcessedTest;
    const OUTPUT: &'static str = "ProcessedTest";
    fn run(
        p: &signal::ProcessParams,
        inputs: &Inputs,
        _: &Ctx,
    ) -> Result<signal::ProcessedTest, StageError> {
        let record = record_input(inputs, "record")?;
        signal::process(p, &record)
            .map_err(|e| StageError::bad_input(format!("{}: {e}", record.source)))
    }
    fn series(t: &signal::ProcessedTest) -> Vec<Series> {
        let c = &t.curves;
        let p = &t.pulses;
        vec![
            series(
                "pulses",
                &[
                    ("time_s", &p.time_s),
                    ("incident_strain", &p.incident_strain),
                    ("reflected_strain", &p.reflected_strain),
                    ("transmitted_strain", &p.transmitted_strain),
                ],
            ),
            series(
                "specimen",
                &[
                    ("time_s", &c.time_s),
                    ("stress_3wave_pa", &c.stress_3wave_pa),
                    ("strain_3wave", &c.strain_3wave),
                    ("strain_rate_3wave_per_s", &c.strain_rate_3wave_per_s),
                    ("stress_2wave_pa", &c.stress_2wave_pa),
                    ("strain_2wave", &c.strain_2wave),
                    ("strain_rate_2wave_per_s", &c.strain_rate_2wave_per_s),
                    ("front_force_n", &c.front_force_n),
                    ("back_force_n", &c.back_force_n),
                ],
            ),
            series(
                "stress_strain",
                &[
                    ("strain_3wave", &c.strain_3wave),
                    ("stress_3wave_pa", &c.stress_3wave_pa),
                ],
            ),
            series(
                "force_balance",
                &[("time_s", &t.balance.time_s), ("index", &t.balance.index)],
            ),
        ]
    }
    fn report(outputs: &[(String, Arc<signal::ProcessedTest>)], _: &dyn ReportCtx) -> Vec<Section> {
        sections::processed(outputs)
    }
}

/// `shpb.impact`.
pub struct Impact;

impl TypedStage for Impact {
    const KIND: &'static str = "shpb.impact";
    /// Own version 3 (with dispersion the specimen runs once, on the bars'
    /// own impact-end wave), plus the DEM solver's (the `dem` specimen model
    /// runs it).
    const VERSION: &'static str = concat!("3-dem", super::dem::dem_solver_version!());
    const ABOUT: &'static str = "simulate a Hopkinson-bar impact: gas gun, striker, exact elastic bars, elastic/lumped/wave specimen; gives a lab-shaped bar record plus the true face history";
    const INPUTS: &'static [InputSpec] = &[
        InputSpec {
            name: "static_test",
            types: &["UcsResult"],
            many: false,
            optional: true,
            doc: "a static test (dem.ucs): when connected, its modulus (0.05-0.15 % window), peak strength and strain at peak replace the specimen's",
        },
        InputSpec {
            name: "dem_specimen",
            types: &["Specimen", "FrozenSpecimen"],
            many: false,
            optional: true,
            doc: "the DEM specimen of specimen_model = \"dem\" (dem.pack or dem.freeze): its length, diameter and bulk density replace the specimen table's",
        },
        InputSpec {
            name: "dem_material",
            types: &["CalibrationResult"],
            many: false,
            optional: true,
            doc: "a calibration (dem.calibrate): its material replaces the DEM specimen's own",
        },
    ];
    type Params = coupling::DemImpactParams;
    type Output = ImpactReport;
    const OUTPUT: &'static str = "ImpactReport";
    fn run(
        p: &coupling::DemImpactParams,
        inputs: &Inputs,
        ctx: &Ctx,
    ) -> Result<ImpactReport, StageError> {
        let mut p = p.clone();
        if let Some(u) = inputs.optional::<frostrock_dem::UcsResult>("static_test")? {
            coupling::specimen_from_static_test(&mut p, &u).map_err(coupling_error)?;
        }
        let dem_connected = inputs.type_of("dem_specimen").is_some();
        if p.specimen_model != sim::SpecimenModel::Dem {
            if dem_connected || inputs.type_of("dem_material").is_some() {
                return Err(StageError::bad_input(format!(
                    "dem_specimen/dem_material are connected but specimen_model = \"{}\": set specimen_model = \"dem\" or disconnect them",
                    p.specimen_model.name()
                )));
            }
            return sim::impact(&p).map_err(impact_error);
        }
        dem_impact(&p, inputs, ctx.sink)
    }
    fn series(r: &ImpactReport) -> Vec<Series> {
        let mut v = vec![gauge_series(&r.record)];
        if let Some(t) = &r.record.truth {
            let time: Vec<f64> = (0..r.record.len()).map(|i| r.record.time_s(i)).collect();
            v.push(series(
                "truth",
                &[
                    ("time_s", &time),
                    ("incident_face_force_n", &t.incident_face_force_n),
                    ("transmission_face_force_n", &t.transmission_face_force_n),
                    ("incident_face_velocity_m_s", &t.incident_face_velocity_m_s),
                    (
                        "transmission_face_velocity_m_s",
                        &t.transmission_face_velocity_m_s,
                    ),
                    ("specimen_strain", &r.specimen_strain),
                    ("specimen_strain_rate_per_s", &r.specimen_strain_rate_per_s),
                ],
            ));
        }
        v
    }
    fn report(outputs: &[(String, Arc<ImpactReport>)], _: &dyn ReportCtx) -> Vec<Section> {
        sections::impacts(outputs)
    }
}

/// A coupling error as the runner reports it: bad input (exit code 2) or
/// the bar simulation's failure.
fn coupling_error(e: coupling::CouplingError) -> StageError {
    match e {
        coupling::CouplingError::BadInput(m) => StageError::bad_input(m),
        coupling::CouplingError::Impact(e) => impact_error(e),
    }
}

fn impact_error(e: sim::ImpactError) -> StageError {
    match e {
        sim::ImpactError::Param(_) => StageError::bad_input(e),
        other => StageError::failed(other),
    }
}

/// `shpb.impact` with the DEM specimen of the `dem_specimen` input (and the
/// material of `dem_material` when connected) coupled to the bars
/// ([`coupling::dem_impact`]). Its bar step count goes to `sink` as the
/// node's progress, the DEM solver's phase times to the run log, never into
/// the report.
fn dem_impact(
    p: &coupling::DemImpactParams,
    inputs: &Inputs,
    sink: &dyn crate::stage::NodeSink,
) -> Result<ImpactReport, StageError> {
    let spec = match inputs.type_of("dem_specimen") {
        None => return Err(StageError::bad_input(
            "specimen_model = \"dem\" needs the `dem_specimen` input: connect a dem.pack or dem.freeze node (inputs = { dem_specimen = \"freeze\" })",
        )),
        Some("FrozenSpecimen") => Arc::new(
            inputs
                .one::<frostrock_dem::FrozenSpecimen>("dem_specimen")?
                .specimen
                .clone(),
        ),
        Some(_) => inputs.one::<frostrock_dem::Specimen>("dem_specimen")?,
    };
    let material = match inputs.optional::<frostrock_dem::CalibrationResult>("dem_material")? {
        Some(c) => c.material.clone(),
        None => spec.material.clone(),
    };
    let mut obs = super::dem::observer::RunnerObserver::progress_only(sink, String::new());
    let (r, times) = coupling::dem_impact(p, &spec, &material, &mut obs).map_err(coupling_error)?;
    sink.phase_times("dem.impact", &super::dem::observer::phase_list(&times));
    Ok(r)
}
