//! The DEM specimen in the real bars: an elastic, unbreakable DEM cylinder
//! gives the `elastic` impedance model's reflected and transmitted pulses,
//! and the bar record's energy balance E_i − E_r − E_t equals the work the
//! faces did on the DEM, which the mechanism split accounts for.

use std::cell::Cell;

use frostrock_dem::impact::{bar_geometry, BarCoupledSpecimen, BarCouplingParams};
use frostrock_dem::{pack, ucs, MaterialParams, PackParams, PairKind, Specimen, UcsParams};
use frostrock_energy::{wave_energy_j, IntegrationRule, WaveBar};
use frostrock_shpb::sim::{self, ImpactParams, ImpactReport, SpecimenModel};

use frostrock_coupling::DemInBar;

fn specimen() -> Specimen {
    let p = PackParams {
        radius_scale: 3.0,
        ..Default::default()
    };
    pack(&p, 7, &mut ()).unwrap()
}

/// Bonds that never break and contacts that never slide: a linear elastic body.
fn elastic(m: &MaterialParams) -> MaterialParams {
    let mut m = m.clone();
    for k in [
        PairKind::RockRock,
        PairKind::RockWater,
        PairKind::WaterWater,
    ] {
        let p = m.pair_mut(k);
        p.bond_tensile_strength_mpa = 1e4;
        p.bond_cohesion_mpa = 1e4;
        p.friction_coefficient = 10.0;
    }
    m
}

/// Params of a 6 m/s shot on the specimen, recorded every simulation step.
fn params(spec: &Specimen, modulus_pa: f64, model: SpecimenModel) -> ImpactParams {
    let g = bar_geometry(spec).unwrap();
    let mut p = ImpactParams {
        striker_velocity_m_s: Some(6.0),
        specimen_model: model,
        ..ImpactParams::default()
    };
    p.specimen.length_mm = g.length_m * 1e3;
    p.specimen.diameter_mm = g.diameter_m * 1e3;
    p.specimen.density_kg_m3 = g.bulk_density_kg_m3;
    p.specimen.modulus_gpa = modulus_pa * 1e-9;
    p.specimen.damage = false;
    // A copper pulse shaper ramps the pulse (as rock tests do, for equilibrium).
    p.pulse_shaper = Some(Default::default());
    // Sample every step (Δt = L_s/(C0·N)): no anti-alias filter between the waves and the record.
    let s = p.striker.props();
    let c0 = s.wave_speed_m_s();
    let n = (s.length_m / (c0 * p.solver.time_step_ns * 1e-9) * (1.0 - 1e-12)).ceil();
    p.recorder.sample_rate_mhz = 1e-6 * c0 * n / s.length_m;
    p
}

/// The impact of `p` on `spec`; checks that every bar step of the pass
/// reached the progress report, with the pass's step count and bar time.
fn run_dem(p: &ImpactParams, spec: &Specimen, m: &MaterialParams) -> ImpactReport {
    run_dem_until(p, spec, m, false)
}

/// [`run_dem`], the DEM stopping at the gauge horizon when `horizon`.
fn run_dem_until(
    p: &ImpactParams,
    spec: &Specimen,
    m: &MaterialParams,
    horizon: bool,
) -> ImpactReport {
    let last = Cell::new((0u64, 0u64, 0.0f64));
    let report = |done: u64, steps: u64, bar_time_s: f64| last.set((done, steps, bar_time_s));
    let mut make = |c: sim::Coupling| -> Result<Box<dyn sim::Specimen + '_>, String> {
        BarCoupledSpecimen::new(spec, m, c.z1, c.z2, c.dt_s, &BarCouplingParams::default())
            .map(|s| {
                Box::new(
                    DemInBar::new(s, Default::default(), c)
                        .reporting(&report)
                        .stop_at_gauge_horizon(horizon),
                ) as Box<dyn sim::Specimen>
            })
            .map_err(|e| e.to_string())
    };
    let r = sim::impact_with(p, &mut make).unwrap();
    let (done, steps, bar_time_s) = last.get();
    let n = r.resolution.steps as u64;
    assert_eq!((done, steps), (n, n));
    let want_s = n as f64 * r.resolution.time_step_s;
    assert!(
        (bar_time_s - want_s).abs() <= 1e-12 * want_s,
        "{bar_time_s} vs {want_s}"
    );
    r
}

/// Sample windows: incident pulse, reflected pulse (both at the incident
/// gauge) and transmitted pulse, each up to the next wave's arrival.
fn windows(r: &ImpactReport) -> [std::ops::Range<usize>; 3] {
    let s = &r.record.setup;
    let dt = r.record.sample_interval_s;
    let c0 = s.incident.wave_speed_m_s();
    let (l, d) = (s.incident.length_m, s.incident_gauge_to_specimen_m);
    let (lt, dtr) = (s.transmission.length_m, s.transmission_gauge_to_specimen_m);
    let i = |x: f64| ((x / c0 / dt).round() as usize).min(r.record.len());
    let first = i(l - d).saturating_sub(2);
    let refl = i(l + d);
    let back = i(3.0 * (l - d) + 2.0 * d);
    let t0 = i(l + dtr).saturating_sub(2);
    let t1 = i(l + dtr + 2.0 * (lt - dtr));
    [first..refl, refl..back, t0..t1]
}

/// Normalised RMS difference of `a` against `b`.
fn nrms(a: &[f64], b: &[f64]) -> f64 {
    let num: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
    let den: f64 = b.iter().map(|y| y * y).sum();
    (num / den).sqrt()
}

#[test]
fn an_elastic_dem_specimen_gives_the_elastic_models_pulses() {
    let spec = specimen();
    let m = elastic(&spec.material);
    // The DEM cylinder's own modulus, from a static test to 0.2 % strain.
    let u = UcsParams {
        strain_rate_per_s: 2.0,
        max_axial_strain: 2e-3,
        material: Some(m.clone()),
        ..Default::default()
    };
    let e = ucs(&u, &spec, &mut ())
        .unwrap()
        .youngs_modulus_window_pa
        .unwrap();
    let el = sim::impact(&params(&spec, e, SpecimenModel::Elastic)).unwrap();
    let dem = run_dem(&params(&spec, e, SpecimenModel::Dem), &spec, &m);
    let [_, refl, tr] = windows(&el);
    let r = nrms(
        &dem.record.incident_strain[refl.clone()],
        &el.record.incident_strain[refl],
    );
    let t = nrms(
        &dem.record.transmitted_strain[tr.clone()],
        &el.record.transmitted_strain[tr],
    );
    println!(
        "E = {:.3} GPa, reflected NRMS {r:.4}, transmitted NRMS {t:.4}",
        e * 1e-9
    );
    // Stated error: both pulses within 7 % normalised RMS. The sources are
    // the DEM's lateral inertia and dispersion, its platen contacts, and the
    // quasi-static E (0.05-0.15 % window) against the 1D bonded delay line.
    // Measured with the packer of solver version 3 (servo from above
    // jamming), pack seeds 7 / 8 / 9 / 11: 4.5 / 2.7 / 5.7 / 3.3 %
    // (reflected), 4.7 / 2.6 / 6.0 / 3.1 % (transmitted). The error falls
    // as the static E rises (5.18 → 5.92 GPa): these ~400-particle packings
    // stiffen after small strains, so their window E is below the modulus
    // the waves see. The packer of version 2 gave about 1 %. Without the
    // shaper the square pulse's sharp front gives about 10-12 %: the exact
    // delay line answers in a staircase of specimen round trips that the
    // DEM's dispersed fronts smooth out.
    assert!(r < 0.07, "reflected NRMS {r}");
    assert!(t < 0.07, "transmitted NRMS {t}");
    let o = dem.specimen_outcome.as_ref().unwrap();
    assert_eq!(o.tensile_cracks + o.shear_cracks, 0);
}

#[test]
fn the_bar_energy_balance_equals_the_face_work_and_its_split() {
    let spec = specimen();
    let mut p = params(&spec, 4e9, SpecimenModel::Dem);
    p.striker_velocity_m_s = Some(15.0);
    let r = run_dem(&p, &spec, &spec.material);
    let o = r.specimen_outcome.as_ref().unwrap();
    let [inc, refl, tr] = windows(&r);
    let s = &r.record.setup;
    let dt = r.record.sample_interval_s;
    let en = |eps: &[f64], b: &frostrock_shpb::BarProps| {
        wave_energy_j(eps, dt, WaveBar::of(b), IntegrationRule::Trapezoid)
    };
    let ei = en(&r.record.incident_strain[inc], &s.incident);
    let er = en(&r.record.incident_strain[refl], &s.incident);
    let et = en(&r.record.transmitted_strain[tr], &s.transmission);
    let ea = ei - er - et;
    let w = o.energy.face_work_j;
    println!(
        "E_i {ei:.3} E_r {er:.3} E_t {et:.3} E_a {ea:.4} W {w:.4} {:?}",
        o.energy
    );
    assert!(
        o.tensile_cracks + o.shear_cracks > 0,
        "the shot should crack the specimen"
    );
    // E_a from the gauges against the face work: 0.2 % of E_i.
    assert!((ea - w).abs() < 2e-3 * ei, "E_a {ea} vs W {w} (E_i {ei})");
    // The mechanisms sum to the face work within 5 % of it.
    let e = &o.energy;
    let sum = e.broken_bonds_j + e.friction_j + e.damping_j + e.kinetic_j + e.elastic_j;
    assert!((w - sum).abs() < 0.05 * w.abs(), "split {sum} vs W {w}");
    assert!((w - sum - e.residual_j).abs() < 1e-9 * w.abs());
}

/// A value of the specimen outcome's resolution list.
fn resolution(r: &ImpactReport, key: &str) -> f64 {
    let o = r.specimen_outcome.as_ref().unwrap();
    o.resolution
        .iter()
        .find(|(k, _)| k == key)
        .map(|(_, v)| *v)
        .unwrap_or_else(|| panic!("no {key} in {:?}", o.resolution))
}

#[test]
fn stopping_at_the_gauge_horizon_keeps_the_record() {
    // A shot that cracks the specimen, recorded every step; on the exact
    // delay lines no face value after the horizon reaches a gauge within the
    // record, so the record is the same to the bit, and the DEM runs the
    // horizon's steps only.
    let spec = specimen();
    let mut p = params(&spec, 4e9, SpecimenModel::Dem);
    p.striker_velocity_m_s = Some(15.0);
    let all = run_dem(&p, &spec, &spec.material);
    let cut = run_dem_until(&p, &spec, &spec.material, true);
    assert_eq!(cut.record.incident_strain, all.record.incident_strain);
    assert_eq!(cut.record.transmitted_strain, all.record.transmitted_strain);
    let (dt, steps) = (all.resolution.time_step_s, all.resolution.steps as f64);
    let g = (all.record.setup.incident_gauge_to_specimen_m)
        .min(all.record.setup.transmission_gauge_to_specimen_m)
        / (all.record.setup.incident.wave_speed_m_s() * dt);
    let until = resolution(&cut, "dem_end_time_s");
    // The horizon: the record's last step less the nearer gauge's transit.
    assert!(
        (until / dt - (steps - g.round())).abs() < 1.5,
        "DEM to {until} s, record {steps} steps of {dt} s, gauge {g} steps"
    );
    let whole = all.specimen_outcome.as_ref().unwrap();
    assert!(whole.resolution.iter().all(|(k, _)| k != "dem_end_time_s"));
    let (n_all, n_cut) = (resolution(&all, "dem_steps"), resolution(&cut, "dem_steps"));
    let quiet = resolution(&all, "quiet_bar_steps");
    let sub = resolution(&all, "substeps_per_bar_step");
    // The DEM steps the cut saves are the bar steps after the horizon.
    assert_eq!(
        n_all - n_cut,
        sub * (steps - until / dt).round(),
        "quiet {quiet}"
    );
    let o = cut.specimen_outcome.as_ref().unwrap();
    assert!(o.notes.iter().any(|n| n.contains("gauge horizon")));
    // The cracks at the horizon are at most those at the record's end.
    let a = all.specimen_outcome.as_ref().unwrap();
    assert!(o.tensile_cracks + o.shear_cracks <= a.tensile_cracks + a.shear_cracks);
    assert!(o.tensile_cracks + o.shear_cracks > 0);
}

#[test]
fn with_dispersion_the_horizon_touches_only_the_records_last_microseconds() {
    // The dispersion filter of the paths is band-limited, so the faces held
    // after the horizon leave a faint trace: in the record's last ~25 µs
    // (the study's 18 quick impacts, 1 MHz samples: at most 2.6e-3 of the
    // peak there, nothing above 1e-6 before; here, sampled every step,
    // 1e-8 of the peak before the last 40 µs and 1.3e-4 in them).
    let spec = specimen();
    let mut p = params(&spec, 4e9, SpecimenModel::Dem);
    p.striker_velocity_m_s = Some(15.0);
    p.dispersion = true;
    // The study's 1,100 µs: one specimen pass. A longer record runs the
    // specimen again on a drive that carries the previous pass's faces,
    // and with them the held faces' precursor (~1e-10 of the drive), which
    // a cracking DEM carries on like any change of its realization.
    p.recorder.duration_us = Some(1100.0);
    let all = run_dem(&p, &spec, &spec.material);
    let cut = run_dem_until(&p, &spec, &spec.material, true);
    let dt = all.record.sample_interval_s;
    let tail = (40e-6 / dt).round() as usize;
    for (a, c) in [
        (&all.record.incident_strain, &cut.record.incident_strain),
        (
            &all.record.transmitted_strain,
            &cut.record.transmitted_strain,
        ),
    ] {
        let peak = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let n = a.len();
        let diff = |r: std::ops::Range<usize>| {
            r.map(|i| (a[i] - c[i]).abs()).fold(0.0_f64, f64::max) / peak
        };
        let (before, last) = (diff(0..n - tail), diff(n - tail..n));
        println!("before the last 40 µs {before:.1e}, in them {last:.1e} of the peak");
        assert!(before < 1e-6, "{before}");
        assert!(last < 1e-2, "{last}");
    }
}
