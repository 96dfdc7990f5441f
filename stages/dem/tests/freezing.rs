//! The frozen-water readings of the mechanics (docs/freezing-mechanics.md):
//! the ice model does nothing without ice or without water, an all-ice
//! cylinder is as strong as ice, strength rises with the ice fraction, the
//! laws are continuous at 0 °C, the energy of a frozen specimen in the bar
//! closes, and the rate law raises the dynamic strength with the rate.

use frostrock_dem::impact::{BarCoupledSpecimen, BarCouplingParams};
use frostrock_dem::procedures::freeze::ICE_VOLUME_EXPANSION;
use frostrock_dem::*;

fn saturated(scale: f64, seed: u64) -> Specimen {
    pack(
        &PackParams {
            radius_scale: scale,
            ..Default::default()
        },
        seed,
        &mut (),
    )
    .unwrap()
}

fn to(t: f64, f: f64, pressure: Option<f64>) -> Vec<PathPoint> {
    vec![PathPoint {
        temperature_c: t,
        ice_fraction: f,
        ice_volume_expansion: ICE_VOLUME_EXPANSION,
        sustained_pressure_pa: pressure,
    }]
}

fn frozen(
    spec: &Specimen,
    path: Vec<PathPoint>,
    material: Option<MaterialParams>,
) -> FrozenSpecimen {
    freeze(
        &FreezeParams {
            start_temperature_c: 20.5,
            path,
            increments: 2,
            material,
            ..Default::default()
        },
        spec,
        &mut (),
    )
    .unwrap()
}

fn quasi_static() -> UcsParams {
    UcsParams {
        strain_rate_per_s: 2.0,
        ..Default::default()
    }
}

fn bits<T: serde::Serialize>(x: &T) -> String {
    serde_json::to_string(x).unwrap()
}

#[test]
fn without_ice_or_without_water_the_ice_model_changes_nothing() {
    let sat = saturated(3.0, 2);
    let study = MaterialParams {
        ice_mechanics: IceMechanics::Study,
        ..sat.material.clone()
    };
    // Zero ice fraction down to −10 °C: the physical reading (no ice bonds,
    // no frost growth, the weakening unchanged) gives the bits of the
    // study's reading, which only stiffens contacts with f.
    let a = frozen(&sat, to(-10.0, 0.0, Some(4e6)), None);
    let b = frozen(&sat, to(-10.0, 0.0, Some(4e6)), Some(study.clone()));
    assert_eq!(bits(&a.specimen.particles), bits(&b.specimen.particles));
    assert_eq!(bits(&a.specimen.bonds), bits(&b.specimen.bonds));
    assert_eq!(a.steps[0].ice_bonds_formed, [0, 0]);
    let ua = ucs(&quasi_static(), &a.specimen, &mut ()).unwrap();
    let ub = ucs(
        &UcsParams {
            material: Some(study.clone()),
            ..quasi_static()
        },
        &b.specimen,
        &mut (),
    )
    .unwrap();
    assert_eq!(bits(&ua.curve), bits(&ub.curve));
    // A dry skeleton at −20 °C: no mechanism of the ice model acts on it.
    let dry = drain(&DrainParams { saturation: 0.0 }, &sat).unwrap();
    assert_eq!(dry.count(Phase::Water), 0);
    let c = frozen(&dry, to(-20.0, 0.0, Some(4e6)), None);
    let d = frozen(&dry, to(-20.0, 0.0, Some(4e6)), Some(study));
    assert_eq!(bits(&c.specimen.particles), bits(&d.specimen.particles));
    assert_eq!(bits(&c.specimen.bonds), bits(&d.specimen.bonds));
    // Its weakening multiplier is 1: no liquid.
    assert_eq!(c.steps[0].weakening_multiplier, 1.0);
}

#[test]
fn an_all_ice_cylinder_is_as_strong_as_ice() {
    // Every particle water, frozen solid, fused by ice bonds of full size
    // (λ̄ = 1: in a body of ice its grains meet whole, where pore ice in a
    // rock bridges a throat).
    let mut m = MaterialParams::default();
    m.ice_bonds.bond_radius_multiplier = 1.0;
    let ice = pack(
        &PackParams {
            radius_scale: 2.5,
            rock_porosity: 1.0,
            material: m,
            ..Default::default()
        },
        7,
        &mut (),
    )
    .unwrap();
    assert_eq!(ice.count(Phase::Rock), 0);
    let mut strength = Vec::new();
    for t in [-10.0, -20.0] {
        let f = freeze(
            &FreezeParams {
                start_temperature_c: 0.0,
                path: to(t, 1.0, None),
                growth_law: GrowthLaw::StudyLinear,
                increments: 1,
                ..Default::default()
            },
            &ice,
            &mut (),
        )
        .unwrap();
        let qs = ucs(&quasi_static(), &f.specimen, &mut ()).unwrap();
        let fast = ucs(
            &UcsParams {
                represented_strain_rate_per_s: Some(100.0),
                ..quasi_static()
            },
            &f.specimen,
            &mut (),
        )
        .unwrap();
        let (q, d) = (qs.peak_stress_pa * 1e-6, fast.peak_stress_pa * 1e-6);
        eprintln!("ice at {t} °C: {q:.2} MPa quasi-static, {d:.2} MPa at 100 /s");
        // Petrovic 2003: 5–25 MPa over −10 to −20 °C, quasi-static.
        assert!((5.0..=25.0).contains(&q), "{t} °C: {q} MPa");
        // Jones 1997 (−11 °C): 8.9·ε̇^0.15 MPa, 17.8 MPa at 100 /s.
        if t == -10.0 {
            let jones = 8.9 * 100f64.powf(0.15);
            assert!((d / jones - 1.0).abs() < 0.3, "{d} MPa against {jones}");
        }
        assert!(d > 1.5 * q);
        strength.push(q);
    }
    assert!(
        strength[1] > strength[0],
        "colder ice is stronger: {strength:?}"
    );
}

#[test]
fn strength_rises_with_the_ice_fraction_and_nothing_breaks_at_the_limits() {
    let sat = saturated(2.5, 11);
    let mut m = sat.material.clone();
    m.water_weakening.factor = 0.78;
    let mut peaks = Vec::new();
    for f in [0.0, 0.5, 1.0] {
        let fr = frozen(&sat, to(-20.0, f, Some(4e6)), Some(m.clone()));
        let u = ucs(&quasi_static(), &fr.specimen, &mut ()).unwrap();
        assert!(u.peak_stress_pa.is_finite() && u.youngs_modulus_window_pa.is_some());
        peaks.push(u.peak_stress_pa);
    }
    eprintln!("peaks at f = 0, 0.5, 1: {peaks:?}");
    assert!(peaks[0] < peaks[1] && peaks[1] < peaks[2], "{peaks:?}");
    // At exactly 0 °C ice (f = 1) has no strength: its bonds break, nothing
    // is NaN, nothing panics.
    let fr = frozen(&sat, to(0.0, 1.0, Some(0.0)), Some(m.clone()));
    let u = ucs(&quasi_static(), &fr.specimen, &mut ()).unwrap();
    assert!(u.peak_stress_pa.is_finite() && u.peak_stress_pa > 0.0);
    assert!(bits(&fr)
        .split(|c: char| !c.is_alphanumeric())
        .all(|w| w != "NaN"));
}

fn steel_z() -> f64 {
    let (rho, e, d): (f64, f64, f64) = (7850.0, 210e9, 0.05);
    rho * (e / rho).sqrt() * std::f64::consts::PI * d * d / 4.0
}

/// A half-sine pulse of `peak` N over `steps` bar steps of 100 ns, after
/// 50 quiet ones; returns the outcome and the largest incident face force.
fn impact(spec: &Specimen, m: &MaterialParams, peak: f64, steps: usize) -> (DemImpactOutcome, f64) {
    let z = steel_z();
    let mut c =
        BarCoupledSpecimen::new(spec, m, z, z, 1e-7, &BarCouplingParams::default()).unwrap();
    let mut fmax = 0.0f64;
    for k in 0..3000 {
        let a = if (50..50 + steps).contains(&k) {
            peak * (std::f64::consts::PI * (k - 50) as f64 / steps as f64).sin()
        } else {
            0.0
        };
        let f = c.step(a, 0.0).unwrap();
        fmax = fmax.max(f.incident_force_n);
    }
    (c.finish(), fmax)
}

#[test]
fn a_frozen_specimen_in_the_bar_closes_its_energy_and_the_rate_law_raises_its_strength() {
    let sat = saturated(3.0, 5);
    let fr = frozen(&sat, to(-20.0, 0.8, Some(4e6)), None);
    let on = fr.specimen.material.clone();
    let mut off = on.clone();
    off.mechanisms.rate_dependence = false;
    let mut ratio = Vec::new();
    for (peak, steps) in [(200e3, 1200), (320e3, 800)] {
        let (o_on, f_on) = impact(&fr.specimen, &on, peak, steps);
        let (o_off, f_off) = impact(&fr.specimen, &off, peak, steps);
        // Energy by mechanism (bonds, friction, damping, kinetic, elastic)
        // closes on the face work, with the rate law as without it.
        for o in [&o_on, &o_off] {
            assert!(o.energy.relative_residual < 0.05, "{:#?}", o.energy);
        }
        assert!(o_on.rate_law_strain_rate_per_s > 10.0);
        assert!(o_on.rate_factors[0] > 1.1 && o_on.rate_factors[1] > 1.1);
        assert_eq!(o_off.rate_factors, [1.0, 1.0]);
        assert!(f_on > f_off, "rate law on {f_on} N, off {f_off} N");
        ratio.push((o_on.rate_law_strain_rate_per_s, o_on.rate_factors[0]));
    }
    // A faster pulse loads faster and takes stronger bonds.
    assert!(
        ratio[1].0 > ratio[0].0 && ratio[1].1 > ratio[0].1,
        "{ratio:?}"
    );
}
