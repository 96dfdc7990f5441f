//! The `shpb.impact` stage function: params → striker velocity → time loop
//! (one pass, or two with dispersion) → [`ImpactReport`].
//!
//! Resolution: the step is `Δt = L_s/(C0_s·N_s)` with `N_s` the fewest
//! striker cells giving `Δt ≤ solver.time_step_ns`, so the striker pulse
//! lasts exactly `2·L_s/C0`. Each bar gets `round(L/(C0·Δt))` cells and its
//! gauge `round(d/(C0·Δt))` cells from the specimen: lengths and gauge
//! distances are rounded to `C0·Δt/2` at most, and the record's set-up holds
//! the rounded (simulated) values so that processing uses what ran.
//!
//! Dispersion: see [`super::dispersive`]; the specimen runs once where the
//! record is short enough ([`specimen_passes`]).

use super::assemble::{finish, FinishInfo};
use super::bars::{run, Line, RunOutput, RunSetup};
use super::contact::ImpactEnd;
use super::dispersive::{
    drive_change, impact_end_free, incident_at_face, incident_channel, quiet_front,
    specimen_passes, transmission_channel, DispersiveBar, QUIET_DRIVE,
};
use super::error::{ImpactError, ParamError};
use super::grid::grid_bar;
use super::gun::fire;
use super::law::DamageLaw;
use super::params::{ImpactParamsWith, SpecimenModel};
use super::recorder::{incident_gauge, transmission_gauge};
use super::report::{GunReport, ImpactReport, ResolutionReport};
use super::shaper::Shaper;
use super::specimen::{
    AbsorbingFaces, Coupling, ElasticSpecimen, LumpedSpecimen, Specimen, WaveSpecimen,
};
use crate::signal::pochhammer::PhaseVelocityTable;
use frostrock_params::Validate;

/// Largest number of time steps accepted.
const MAX_STEPS: usize = 20_000_000;
/// Largest specimen work (cells × substeps × steps) accepted.
const MAX_WAVE_WORK: f64 = 4e9;

/// A specimen model ready to run: (model, name that ran, cells, substeps, notes).
type BuiltSpecimen<'s> = (Box<dyn Specimen + 's>, String, usize, usize, Vec<String>);

/// A caller-supplied specimen factory: given the bars' impedances and step,
/// build the specimen model (called once; more often only with dispersion on
/// a record longer than [`specimen_passes`] allows for one); the model may
/// borrow what the factory borrows.
pub type SpecimenFactory<'a> = dyn FnMut(Coupling) -> Result<Box<dyn Specimen + 'a>, String> + 'a;

/// Simulate one SHPB impact with a built-in specimen model (`elastic`,
/// `lumped`, `wave`); `dem` needs [`impact_with`].
pub fn impact<M: Validate>(params: &ImpactParamsWith<M>) -> Result<ImpactReport, ImpactError> {
    simulate(params, None)
}

/// Simulate one SHPB impact with a specimen model supplied by the caller
/// (`specimen_model = "dem"`): `make` builds it from the [`Coupling`]. The
/// params' specimen table still sets what the bar side needs of the specimen
/// (length and diameter for the true strain and stress, density and modulus
/// for the record length): the caller sets it from its model. The model's
/// [`Specimen::outcome`] lands in [`ImpactReport::specimen_outcome`]; a
/// model that reports [`Specimen::error`] stops the run with
/// [`ImpactError::Specimen`].
pub fn impact_with<'a, M: Validate>(
    params: &ImpactParamsWith<M>,
    make: &mut SpecimenFactory<'a>,
) -> Result<ImpactReport, ImpactError> {
    if params.specimen_model != SpecimenModel::Dem {
        return Err(ImpactError::Param(ParamError::new(
            "specimen_model",
            format!(
                "a caller-supplied specimen runs with specimen_model = \"dem\", got \"{}\"",
                params.specimen_model.name()
            ),
        )));
    }
    simulate(params, Some(make))
}

fn simulate<'a, M: Validate>(
    params: &ImpactParamsWith<M>,
    mut external: Option<&mut SpecimenFactory<'a>>,
) -> Result<ImpactReport, ImpactError> {
    params.validate()?;
    let mut notes = Vec::new();
    let striker = params.striker.props();
    let (v0, gun) = match params.striker_velocity_m_s {
        Some(v) => {
            notes.push(format!(
                "striker velocity {v} m/s given directly (gun not modelled)"
            ));
            (v, None)
        }
        None => {
            let shot = fire(
                &params.gun,
                params.gas_pressure_pa(),
                params.striker.mass_kg(),
            );
            if let Some(n) = &shot.note {
                notes.push(format!("gun: {n}"));
            }
            notes.push(format!(
                "gun ({:?} expansion, η = {}, friction {} N): {} MPa → {:.3} m/s",
                params.gun.expansion,
                params.gun.efficiency,
                params.gun.friction_force_n,
                params.gas_pressure_mpa,
                shot.velocity_m_s
            ));
            let report = GunReport {
                gas_pressure_pa: params.gas_pressure_pa(),
                gas_work_j: shot.gas_work_j,
                kinetic_energy_j: shot.kinetic_energy_j,
            };
            (shot.velocity_m_s, Some(report))
        }
    };
    // Time step from the striker.
    let cs0 = striker.wave_speed_m_s();
    let dt_max = params.solver.time_step_ns * 1e-9;
    let striker_cells = (striker.length_m / (cs0 * dt_max) * (1.0 - 1e-12))
        .ceil()
        .max(1.0) as usize;
    let dt = striker.length_m / (cs0 * striker_cells as f64);
    let st_line = Line {
        cells: striker_cells,
        impedance_kg_s: striker.impedance_kg_s(),
    };
    let inc = grid_bar(&params.incident_bar, dt, "incident_bar", &mut notes);
    let tr = grid_bar(&params.transmission_bar, dt, "transmission_bar", &mut notes);

    // Record length.
    let sp = &params.specimen;
    let transit = sp.length_m() / sp.wave_speed_m_s();
    let pulse = 2.0 * striker.length_m / cs0;
    let stretch = 2.0 * pulse
        + 4.0 * transit
        + if params.pulse_shaper.is_some() {
            pulse
        } else {
            0.0
        };
    let t_inc = (inc.line.cells + inc.gauge.to_specimen) as f64 * dt + stretch;
    let t_tr = (inc.line.cells + tr.gauge.to_specimen) as f64 * dt + transit + stretch;
    // With dispersion the record runs on long enough that the leading
    // ripple of its end step, once processing moves the channel back by the
    // gauge distance d, stays clear of the pulses (first mode: ≤ 3.3·d/C0).
    let ripple = if params.dispersion {
        3.5 * (inc.gauge.to_specimen.max(tr.gauge.to_specimen)) as f64 * dt
    } else {
        0.0
    };
    let duration = params
        .recorder
        .duration_us
        .map_or(1.1 * t_inc.max(t_tr) + ripple, |d| d * 1e-6);
    let steps = (duration / dt).ceil() as usize + 2;
    if steps > MAX_STEPS {
        return Err(ImpactError::TooLarge(format!(
            "{steps} time steps (record {:.0} µs at Δt = {:.3} ns); raise solver.time_step_ns or shorten recorder.duration_us",
            duration * 1e6,
            dt * 1e9
        )));
    }
    let interval = params.sample_interval_s();
    let count = (duration / interval).floor() as usize + 1;
    if interval < dt {
        notes.push(format!(
            "recorder interval {:.1} ns is below the simulation step {:.1} ns: samples are interpolated",
            interval * 1e9,
            dt * 1e9
        ));
    }

    // Specimen model.
    let coupling = Coupling {
        z1: inc.line.impedance_kg_s,
        z2: tr.line.impedance_kg_s,
        dt_s: dt,
        steps: steps as u64,
        gauge_horizon_step: (steps - 1)
            .saturating_sub(inc.gauge.to_specimen.min(tr.gauge.to_specimen))
            as u64,
    };
    let mut build = || -> Result<BuiltSpecimen<'a>, ImpactError> {
        let mut n = Vec::new();
        let area = sp.area_m2();
        Ok(match params.specimen_model {
            SpecimenModel::Elastic => {
                let delay = (transit / dt).round() as usize;
                n.push(format!(
                    "elastic specimen: linear, bonded faces, impedance {:.4e} kg/s (ratio to incident bar {:.4}), no damage",
                    sp.impedance_kg_s(),
                    sp.impedance_kg_s() / coupling.z1
                ));
                if delay == 0 {
                    n.push(format!(
                        "specimen transit {:.3} ns is below half a step: solved as a massless spring (uniform stress), which is exact in that limit",
                        transit * 1e9
                    ));
                    let law = DamageLaw::linear(sp.modulus_gpa * 1e9);
                    (
                        Box::new(LumpedSpecimen::new(coupling, law, sp.length_m(), area)),
                        "lumped".into(),
                        0,
                        1,
                        n,
                    )
                } else {
                    if ((delay as f64) * dt - transit).abs() > 1e-3 * transit {
                        n.push(format!(
                            "specimen transit {:.3} µs rounded to {} steps ({:.3} µs)",
                            transit * 1e6,
                            delay,
                            delay as f64 * dt * 1e6
                        ));
                    }
                    (
                        Box::new(ElasticSpecimen::new(coupling, sp.impedance_kg_s(), delay)),
                        "elastic".into(),
                        delay,
                        1,
                        n,
                    )
                }
            }
            SpecimenModel::Lumped => {
                n.push(format!(
                    "lumped specimen: uniform stress (force balance and no inertia assumed; transit {:.2} µs vs pulse {:.1} µs), \
                     Weibull damage, RDIF = 1 + {}·ε̇^{}, rate relaxation {} µs, backward-Euler implicit",
                    transit * 1e6,
                    pulse * 1e6,
                    sp.rate_coefficient,
                    sp.rate_exponent,
                    sp.rate_time_us
                ));
                let law = DamageLaw::from_params(sp);
                (
                    Box::new(LumpedSpecimen::new(coupling, law, sp.length_m(), area)),
                    "lumped".into(),
                    0,
                    1,
                    n,
                )
            }
            SpecimenModel::Wave => {
                let cells = params.solver.specimen_cells;
                let law = DamageLaw::from_params(sp);
                let w = WaveSpecimen::new(coupling, law, sp.length_m(), area, sp.density_kg_m3, cells).ok_or_else(|| {
                    ImpactError::Param(ParamError::new(
                        "solver.specimen_cells",
                        format!(
                            "{cells} cells of a specimen with transit {:.3} ns need more than {} substeps of Δt = {:.2} ns; \
                             use fewer cells or specimen_model = \"lumped\"",
                            transit * 1e9,
                            super::specimen::MAX_SUBSTEPS,
                            dt * 1e9
                        ),
                    ))
                })?;
                let sub = w.substeps();
                let cells = w.cells();
                if cells as f64 * sub as f64 * steps as f64 > MAX_WAVE_WORK {
                    return Err(ImpactError::TooLarge(format!(
                        "wave specimen: {cells} cells × {sub} substeps × {steps} steps; use fewer cells"
                    )));
                }
                n.push(format!(
                    "wave specimen: {cells} finite-volume cells, {sub} substeps, Courant {:.3}, Weibull damage, \
                     RDIF = 1 + {}·ε̇^{}; compression-only faces; post-peak softening localises (mesh-dependent)",
                    w.courant(),
                    sp.rate_coefficient,
                    sp.rate_exponent
                ));
                (Box::new(w), "wave".into(), cells, sub, n)
            }
            SpecimenModel::Dem => {
                let make = external.as_mut().ok_or_else(|| {
                    ImpactError::Param(ParamError::new(
                        "specimen_model",
                        "\"dem\" runs a DEM specimen supplied by the caller: in a pipeline connect the \
                         `dem_specimen` input of shpb.impact (a dem.pack or dem.freeze node); in Rust call \
                         sim::impact_with",
                    ))
                })?;
                let spec = make(coupling).map_err(ImpactError::Specimen)?;
                n.push(format!(
                    "dem specimen: supplied by the caller, {:.2} mm long, Φ{:.2} mm, bulk density {:.0} kg/m³ \
                     (from the DEM specimen; they replace the specimen table's geometry)",
                    sp.length_mm, sp.diameter_mm, sp.density_kg_m3
                ));
                (spec, "dem".into(), 0, 1, n)
            }
        })
    };
    let new_end = || match &params.pulse_shaper {
        Some(s) => ImpactEnd::Shaped(Shaper::new(s)),
        None => ImpactEnd::Direct { gap_m: 0.0 },
    };
    let setup = RunSetup {
        striker: st_line,
        incident: inc.line,
        transmission: tr.line,
        striker_velocity_m_s: v0,
        steps,
        dt_s: dt,
        incident_at_face: None,
    };
    let (mut specimen, model, spec_cells, substeps, mut model_notes) = build()?;
    notes.append(&mut model_notes);
    let mut end = new_end();
    let d_in = inc.gauge.to_specimen as f64 * inc.props.wave_speed_m_s() * dt;
    let d_tr = tr.gauge.to_specimen as f64 * tr.props.wave_speed_m_s() * dt;
    let (out, eps_i, eps_t, outcome): (RunOutput, Vec<f64>, Vec<f64>, _) = if params.dispersion {
        let dinc = DispersiveBar {
            props: &inc.props,
            table: PhaseVelocityTable::new(inc.props.poisson_ratio),
            gauge: inc.gauge,
            dt_s: dt,
        };
        let dtr = DispersiveBar {
            props: &tr.props,
            table: PhaseVelocityTable::new(tr.props.poisson_ratio),
            gauge: tr.gauge,
            dt_s: dt,
        };
        // The impact end's wave before anything the specimen sends back
        // reaches it: the bars alone, the specimen face absorbing.
        let r0 = run(&setup, &mut new_end(), &mut AbsorbingFaces::new(coupling))
            .incident
            .right;
        let passes = specimen_passes(steps, inc.line.cells);
        let mut at_face = incident_at_face(&r0, None, &dinc);
        let front = quiet_front(&mut at_face);
        let mut k = 0;
        let (out, settled) = loop {
            end = new_end();
            let out = run(
                &RunSetup {
                    incident_at_face: Some(&at_face),
                    ..setup
                },
                &mut end,
                specimen.as_mut(),
            );
            if let Some(e) = &out.specimen_error {
                return Err(ImpactError::Specimen(e.clone()));
            }
            let mut next = incident_at_face(&r0, Some(&out), &dinc);
            quiet_front(&mut next);
            let settled = drive_change(&at_face, &next);
            k += 1;
            if k == passes {
                break (out, settled);
            }
            at_face = next;
            specimen = build()?.0;
        };
        let free = impact_end_free(&out, &dinc);
        let outcome = specimen.outcome();
        let eps_i = incident_channel(&out, &r0, &dinc);
        let eps_t = transmission_channel(&out, &dtr);
        notes.push(format!(
            "Pochhammer-Chree dispersion on the bar paths (impact end to face {:.0} mm, faces to gauges {:.1} / {:.1} mm, \
             far-end reflection of the transmission bar); {}",
            inc.props.length_m * 1e3,
            d_in * 1e3,
            d_tr * 1e3,
            if free {
                "the striker had left the bar before anything came back, so the waves the specimen sent back are \
                 dispersed over their whole round trip through the free impact end"
            } else {
                "the striker was still on the bar when the specimen's waves came back: after their second arrival \
                 at the impact end they are dispersed only from the impact end to the gauge"
            }
        ));
        notes.push(format!(
            "dispersion: the dispersed incident pulse stays below {QUIET_DRIVE:.0e} of its peak until {:.1} µs \
             (its C0 arrival {:.1} µs), zero before: the specimen stands still until then",
            front as f64 * dt * 1e6,
            inc.line.cells as f64 * dt * 1e6
        ));
        notes.push(format!(
            "dispersion: the specimen ran {k} time{} on the dispersed incident pulse; what it sent back would change \
             that pulse by {:.1e} of its peak within the record{}",
            if k == 1 { "" } else { "s" },
            settled,
            if k == 1 {
                " (nothing it sent back reaches the face before the record ends)"
            } else {
                ""
            }
        ));
        (out, eps_i, eps_t, outcome)
    } else {
        let first = run(&setup, &mut end, specimen.as_mut());
        if let Some(e) = &first.specimen_error {
            return Err(ImpactError::Specimen(e.clone()));
        }
        notes.push("no dispersion: bars are exact 1D waveguides".into());
        let eps_i = incident_gauge(&first, inc.gauge, &inc.props);
        let eps_t = transmission_gauge(&first, tr.gauge, &tr.props);
        (first, eps_i, eps_t, specimen.outcome())
    };
    if let (Some(s), ImpactEnd::Shaped(shaper)) = (&params.pulse_shaper, &end) {
        notes.push(format!(
            "pulse shaper flattened by {:.3} mm of {} mm{}",
            shaper.plastic_compression_m() * 1e3,
            s.thickness_mm,
            if shaper.crushed {
                " (fully crushed: force no longer physical)"
            } else {
                ""
            }
        ));
        notes.push(format!(
            "pulse shaper: {} mm × Φ{} mm disc, σ = {} + {}·ε_p^{} MPa, massless, incompressible flow",
            s.thickness_mm, s.diameter_mm, s.yield_stress_mpa, s.hardening_mpa, s.hardening_exponent
        ));
    }
    finish(
        params,
        out,
        eps_i,
        eps_t,
        FinishInfo {
            dt,
            interval,
            count,
            v0,
            gun,
            model,
            inc,
            tr,
            d_in,
            d_tr,
            resolution: ResolutionReport {
                time_step_s: dt,
                steps,
                striker_cells,
                incident_bar_cells: 0,
                transmission_bar_cells: 0,
                specimen_cells: spec_cells,
                specimen_substeps: substeps,
            },
            notes,
            outcome,
        },
    )
}
