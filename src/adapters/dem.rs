//! Adapters of the specimen-scale stages: `dem.pack`, `dem.freeze`,
//! `dem.ucs` and `dem.calibrate` (whose trials are cached `dem.ucs` runs).

pub(crate) mod observer;
mod outputs;
mod scene;

use std::sync::Arc;

use frostrock_coupling as coupling;
use frostrock_dem::{
    self as dem, CalibrateParams, CalibrationResult, DemError, FreezeParams, FrozenSpecimen,
    PackParams, Specimen, UcsParams, UcsResult,
};
use frostrock_params::Validate;
use frostrock_pore::FreezeState;

use crate::artifact::Artifact;
use crate::memo::SubNode;
use crate::report::Section;
use crate::report_ctx::ReportCtx;
use crate::sections::dem as sections;
use crate::stage::{series, Ctx, InputSpec, Inputs, Series, StageError, TypedStage};
use observer::RunnerObserver;
pub use outputs::{Snapshots, WithOutputs};

fn err(e: DemError) -> StageError {
    match e {
        DemError::Param(_) | DemError::Input { .. } | DemError::Impossible { .. } => {
            StageError::bad_input(e)
        }
        other => StageError::failed(other),
    }
}

impl From<DemError> for StageError {
    fn from(e: DemError) -> Self {
        err(e)
    }
}

/// A specimen input that may be a packed or a frozen specimen.
fn specimen_input(inputs: &Inputs, name: &str) -> Result<Arc<Specimen>, StageError> {
    match inputs.type_of(name) {
        Some("FrozenSpecimen") => Ok(Arc::new(
            inputs.one::<FrozenSpecimen>(name)?.specimen.clone(),
        )),
        _ => inputs.one::<Specimen>(name),
    }
}

const SPECIMEN_TYPES: &[&str] = &["Specimen", "FrozenSpecimen"];

/// The DEM solver's version as a literal, for `concat!` in the versions of
/// the stages that run it (here and `shpb.impact`). 2: the fused contact +
/// bond pass (same physics, another fixed summation order, so results moved
/// in the last bits). 3: `dem.pack`'s servo on the time-averaged stress and
/// `dem.ucs`'s main-crack detector (the densest-slab search). 4: `dem.pack`
/// numbers its particles in Z-order (same physics, another particle order,
/// so results moved in the last bits; the pipeline's solver runs ~2× faster
/// at 65,000 particles). 5: `UcsResult.relaxation_steps` (a v4 entry would
/// read it as 0). 6: each pair's force applied as f32, equal and opposite
/// (the held state stays f64; every chaotic run is another realization).
/// 7: selective mass scaling keeps its target step through the run (runs
/// with `mass_scaling_gain` > 1 take other steps). 8: the frozen-water
/// readings (`ice_mechanics`: ice bonds, water weakening, rate law, frost
/// growth stopped at the sustained pressure; material and specimen fields),
/// platens closing on the bonded body and the lateral gauge on the rock
/// particles. Old cache entries must not be served after any.
macro_rules! dem_solver_version {
    () => {
        "8"
    };
}
pub(crate) use dem_solver_version;

/// Version of every stage that runs the solver.
const SOLVER_VERSION: &str = dem_solver_version!();

/// The required `specimen` input (one packed or frozen specimen), `doc` its use.
const fn specimen_input_spec(doc: &'static str) -> InputSpec {
    InputSpec::one("specimen", SPECIMEN_TYPES, doc)
}

/// The optional `material` input of `dem.freeze` and `dem.ucs`.
const MATERIAL_INPUT: InputSpec = InputSpec::one("material", &["CalibrationResult"], "a calibration: its bond and contact set replaces the specimen's (as the `material` param would)").optional();

/// The bond and contact set of a connected `material` calibration, if any.
fn calibrated_material(inputs: &Inputs) -> Result<Option<dem::MaterialParams>, StageError> {
    Ok(inputs
        .optional::<CalibrationResult>("material")?
        .map(|cal| cal.material.clone()))
}

/// `dem.pack`.
pub struct Pack;

impl TypedStage for Pack {
    const KIND: &'static str = "dem.pack";
    const VERSION: &'static str = SOLVER_VERSION;
    const ABOUT: &'static str = "pack a bonded-particle cylinder of rock and pore-water particles (radius expansion, relaxation to an isotropic stress, typed parallel bonds)";
    const INPUTS: &'static [InputSpec] = &[InputSpec::one("pore", &["FreezeState"], "a pore state: when connected, its porosity and degree of saturation set the water particle share").optional()];
    const USES_SEED: bool = true;
    type Params = WithOutputs<PackParams>;
    type Output = Specimen;
    const OUTPUT: &'static str = "Specimen";
    fn run(p: &Self::Params, inputs: &Inputs, ctx: &Ctx) -> Result<Specimen, StageError> {
        let mut pp = p.params.clone();
        if let Some(state) = inputs.optional::<FreezeState>("pore")? {
            pp.rock_porosity = state.porosity;
            pp.saturation = state.degree_of_saturation;
        }
        let mut obs = RunnerObserver::new(ctx.sink, p.vtk, p.scene);
        dem::pack(&pp, ctx.seed, &mut obs).map_err(err)
    }
    fn report(outputs: &[(String, Arc<Specimen>)], _: &dyn ReportCtx) -> Vec<Section> {
        sections::packed(outputs)
    }
}

/// `dem.drain`.
pub struct Drain;

impl TypedStage for Drain {
    const KIND: &'static str = "dem.drain";
    const VERSION: &'static str = "1";
    const ABOUT: &'static str = "take part or all of a specimen's pore water out (water particles spread evenly), so that every water state shares one skeleton";
    const INPUTS: &'static [InputSpec] = &[
        InputSpec::one("specimen", &["Specimen"], "the packed (saturated) specimen"),
        InputSpec::one(
            "pore",
            &["FreezeState"],
            "a pore state: when connected, its degree of saturation replaces `saturation`",
        )
        .optional(),
    ];
    type Params = dem::DrainParams;
    type Output = Specimen;
    const OUTPUT: &'static str = "Specimen";
    fn run(p: &Self::Params, inputs: &Inputs, _: &Ctx) -> Result<Specimen, StageError> {
        let spec = inputs.one::<Specimen>("specimen")?;
        let mut pp = p.clone();
        if let Some(state) = inputs.optional::<FreezeState>("pore")? {
            pp.saturation = state.degree_of_saturation;
        }
        dem::drain(&pp, &spec).map_err(err)
    }
    fn report(outputs: &[(String, Arc<Specimen>)], _: &dyn ReportCtx) -> Vec<Section> {
        sections::drained(outputs)
    }
}

/// `dem.freeze`.
pub struct Freeze;

impl TypedStage for Freeze {
    const KIND: &'static str = "dem.freeze";
    const VERSION: &'static str = SOLVER_VERSION;
    const ABOUT: &'static str = "freeze a packed specimen along a temperature path (uniform or transient conduction, water growth by phase, bond thermal strain, ice-stiffened contacts)";
    const INPUTS: &'static [InputSpec] = &[
        InputSpec::one("specimen", &["Specimen"], "the packed specimen from dem.pack"),
        MATERIAL_INPUT,
        InputSpec::many("pore_states", &["FreezeState"], "pore states across temperature: when connected, the path is their temperatures (warm to cold, below the start) with their ice fractions and expansions").optional(),
    ];
    type Params = WithOutputs<FreezeParams>;
    type Output = FrozenSpecimen;
    const OUTPUT: &'static str = "FrozenSpecimen";
    fn run(w: &Self::Params, inputs: &Inputs, ctx: &Ctx) -> Result<FrozenSpecimen, StageError> {
        let spec = inputs.one::<Specimen>("specimen")?;
        let mut p = w.params.clone();
        if let Some(m) = calibrated_material(inputs)? {
            p.material = Some(m);
        }
        if let Ok(states) = inputs.many::<FreezeState>("pore_states") {
            p.path = coupling::freeze_path(states.iter().map(|(_, s)| &**s), p.start_temperature_c)
                .map_err(|e| StageError::bad_input(format!("pore_states: {e}")))?;
            p.validate()
                .map_err(|e| StageError::bad_input(format!("the path from pore_states: {e}")))?;
        }
        let mut obs = RunnerObserver::new(ctx.sink, w.vtk, w.scene);
        dem::freeze(&p, &spec, &mut obs).map_err(err)
    }
    fn series(f: &FrozenSpecimen) -> Vec<Series> {
        let t: Vec<f64> = f.steps.iter().map(|s| s.temperature_c).collect();
        let col =
            |g: fn(&dem::FreezeStepReport) -> f64| f.steps.iter().map(g).collect::<Vec<f64>>();
        vec![series(
            "freeze_steps",
            &[
                ("temperature_c", &t),
                ("ice_fraction", &col(|s| s.ice_fraction)),
                ("max_contact_force_n", &col(|s| s.max_contact_force_n)),
                ("mean_contact_force_n", &col(|s| s.mean_contact_force_n)),
                ("contact_count", &col(|s| s.contact_count as f64)),
                (
                    "bonds_broken_tensile",
                    &col(|s| s.bonds_broken_tensile as f64),
                ),
                ("bonds_broken_shear", &col(|s| s.bonds_broken_shear as f64)),
                ("specimen_volume_strain", &col(|s| s.specimen_volume_strain)),
            ],
        )]
    }
    fn report(outputs: &[(String, Arc<FrozenSpecimen>)], _: &dyn ReportCtx) -> Vec<Section> {
        sections::freezing(outputs)
    }
}

/// `dem.ucs`.
pub struct Ucs;

impl TypedStage for Ucs {
    const KIND: &'static str = "dem.ucs";
    const VERSION: &'static str = SOLVER_VERSION;
    const ABOUT: &'static str = "uniaxial compression of a DEM specimen between platens at a constant strain rate (quasi-static check, E, ν, peak, cracks)";
    const INPUTS: &'static [InputSpec] = &[
        specimen_input_spec("a packed or frozen specimen"),
        MATERIAL_INPUT,
    ];
    type Params = WithOutputs<UcsParams>;
    type Output = UcsResult;
    const OUTPUT: &'static str = "UcsResult";
    fn run(p: &Self::Params, inputs: &Inputs, ctx: &Ctx) -> Result<UcsResult, StageError> {
        let spec = specimen_input(inputs, "specimen")?;
        let mut params = p.params.clone();
        if let Some(m) = calibrated_material(inputs)? {
            params.material = Some(m);
        }
        let mut obs = RunnerObserver::new(ctx.sink, p.vtk, p.scene);
        dem::ucs(&params, &spec, &mut obs).map_err(err)
    }
    fn series(r: &UcsResult) -> Vec<Series> {
        let c = &r.curve;
        let t: Vec<f64> = c.tensile_cracks.iter().map(|x| *x as f64).collect();
        let s: Vec<f64> = c.shear_cracks.iter().map(|x| *x as f64).collect();
        vec![series(
            "ucs",
            &[
                ("time_s", &c.time_s),
                ("axial_strain", &c.axial_strain),
                ("lateral_strain", &c.lateral_strain),
                ("axial_stress_pa", &c.axial_stress_pa),
                ("top_stress_pa", &c.top_stress_pa),
                ("bottom_stress_pa", &c.bottom_stress_pa),
                ("tensile_cracks", &t),
                ("shear_cracks", &s),
            ],
        )]
    }
    fn report(outputs: &[(String, Arc<UcsResult>)], _: &dyn ReportCtx) -> Vec<Section> {
        sections::ucs("DEM uniaxial compression", outputs)
    }
}

/// `dem.calibrate`.
pub struct Calibrate;

impl TypedStage for Calibrate {
    const KIND: &'static str = "dem.calibrate";
    const VERSION: &'static str = SOLVER_VERSION;
    const ABOUT: &'static str = "find bond moduli and strengths that reproduce a target peak strength and E, or the water weakening factor that reproduces a target peak (secant iteration; each trial a cached dem.ucs run)";
    const INPUTS: &'static [InputSpec] = &[
        specimen_input_spec("the packed or frozen specimen to calibrate on"),
        InputSpec::one("material", &["CalibrationResult"], "an earlier calibration to start from (as `start_material`): e.g. the dry state's, whose moduli and strengths the saturated state's water weakening is fitted on").optional(),
    ];
    // A trial on the specimen's own material is a plain `dem.ucs` node's
    // entry (below): start after such a node on the same specimen.
    const RUNS_AFTER: &'static [(&'static str, &'static str)] = &[(Ucs::KIND, "specimen")];
    type Params = CalibrateParams;
    type Output = CalibrationResult;
    const OUTPUT: &'static str = "CalibrationResult";
    fn run(
        p: &CalibrateParams,
        inputs: &Inputs,
        ctx: &Ctx,
    ) -> Result<CalibrationResult, StageError> {
        let spec = specimen_input(inputs, "specimen")?;
        let spec_hash = inputs.hash_of("specimen").unwrap_or_default().to_string();
        let base = match calibrated_material(inputs)? {
            Some(m) => m,
            None => p
                .start_material
                .clone()
                .unwrap_or_else(|| spec.material.clone()),
        };
        dem::calibrate_by(p, &base, |material, k| {
            // The specimen's own material is no override, and the trial is
            // keyed with a plain node's default output choices (which do
            // not change the artifact): a trial of the specimen's own
            // material then shares its entry with a plain dem.ucs node on
            // that specimen (the study's `ucs` and `per_state` run the same
            // first UCS test once).
            let ucs = UcsParams {
                material: (material != spec.material).then_some(material),
                ..p.ucs.clone()
            };
            let canonical = serde_json::to_value(WithOutputs::new(&ucs))
                .map_err(|e| StageError::failed(e.to_string()))?;
            let (a, _hit) = ctx.memo.node(
                &SubNode {
                    kind: Ucs::KIND,
                    version: Ucs::VERSION,
                    type_name: Ucs::OUTPUT,
                    params: &canonical,
                    inputs: &[("specimen", &spec_hash)],
                },
                &mut || {
                    let mut obs =
                        RunnerObserver::progress_only(ctx.sink, format!("trial {}: ", k + 1));
                    let r = dem::ucs(&ucs, &spec, &mut obs).map_err(err)?;
                    Artifact::from_value(Ucs::OUTPUT, r).map_err(StageError::failed)
                },
            )?;
            a.decode::<UcsResult>()
        })
    }
    fn report(outputs: &[(String, Arc<CalibrationResult>)], _: &dyn ReportCtx) -> Vec<Section> {
        sections::calibrations(outputs)
    }
}
