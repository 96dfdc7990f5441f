//! Caller-supplied specimen models (`specimen_model = "dem"`): the factory
//! runs, the record is the one a built-in model with the same faces gives,
//! failures stop the run with a clear error, and `impact` alone asks for
//! the model.

use crate::sim::outcome::{EnergySplit, SpecimenOutcome};
use crate::sim::specimen::ElasticSpecimen;
use crate::sim::{
    impact, impact_with, Coupling, Faces, ImpactError, ImpactParams, Specimen, SpecimenModel,
};

/// The elastic delay line behind the external interface, failing after
/// `fail_after` steps when given, with an outcome of its step count.
struct Wrapped {
    inner: ElasticSpecimen,
    steps: u64,
    fail_after: Option<u64>,
}

impl Specimen for Wrapped {
    fn step(&mut self, a: f64, b: f64) -> Faces {
        self.steps += 1;
        self.inner.step(a, b)
    }
    fn max_damage(&self) -> f64 {
        0.0
    }
    fn error(&self) -> Option<String> {
        match self.fail_after {
            Some(n) if self.steps > n => Some("dem.time_step_safety: test failure".into()),
            _ => None,
        }
    }
    fn outcome(&mut self) -> Option<SpecimenOutcome> {
        Some(SpecimenOutcome {
            model: "wrapped".into(),
            particles: 0,
            tensile_cracks: 0,
            shear_cracks: 0,
            fragments: None,
            crack_fractal: None,
            energy: EnergySplit {
                face_work_j: 0.0,
                broken_bonds_j: 0.0,
                friction_j: 0.0,
                damping_j: 0.0,
                kinetic_j: 0.0,
                elastic_j: 0.0,
                residual_j: 0.0,
            },
            resolution: vec![("steps".into(), self.steps as f64)],
            notes: vec![],
        })
    }
}

fn params(model: SpecimenModel) -> ImpactParams {
    let mut p = ImpactParams {
        striker_velocity_m_s: Some(8.0),
        specimen_model: model,
        ..ImpactParams::default()
    };
    p.specimen.damage = false;
    p
}

#[test]
fn an_external_specimen_gives_the_record_of_the_same_builtin_model() {
    let elastic = impact(&params(SpecimenModel::Elastic)).unwrap();
    assert!(elastic.specimen_outcome.is_none());
    let sp = params(SpecimenModel::Elastic).specimen;
    let transit = sp.length_m() / sp.wave_speed_m_s();
    let mut calls = 0;
    let mut pass_steps = 0;
    let mut make = |c: Coupling| -> Result<Box<dyn Specimen>, String> {
        calls += 1;
        pass_steps = c.steps;
        let delay = (transit / c.dt_s).round() as usize;
        Ok(Box::new(Wrapped {
            inner: ElasticSpecimen::new(c, sp.impedance_kg_s(), delay),
            steps: 0,
            fail_after: None,
        }))
    };
    let dem = impact_with(&params(SpecimenModel::Dem), &mut make).unwrap();
    assert_eq!(calls, 1);
    assert_eq!(dem.model, "dem");
    assert_eq!(dem.record.incident_strain, elastic.record.incident_strain);
    assert_eq!(
        dem.record.transmitted_strain,
        elastic.record.transmitted_strain
    );
    let o = dem.specimen_outcome.as_ref().unwrap();
    assert_eq!(o.resolution[0].1 as usize, dem.resolution.steps);
    // The coupling told the model how many steps the pass has.
    assert_eq!(pass_steps, dem.resolution.steps as u64);
    // The outcome is serialised for the external model only.
    assert!(serde_json::to_string(&dem)
        .unwrap()
        .contains("specimen_outcome"));
    assert!(!serde_json::to_string(&elastic)
        .unwrap()
        .contains("specimen_outcome"));
    // With dispersion the model is built once per pass.
    let mut p = params(SpecimenModel::Dem);
    p.dispersion = true;
    calls = 0;
    let mut make2 = |c: Coupling| -> Result<Box<dyn Specimen>, String> {
        calls += 1;
        Ok(Box::new(ElasticSpecimen::new(c, sp.impedance_kg_s(), 10)))
    };
    impact_with(&p, &mut make2).unwrap();
    assert_eq!(calls, 2);
}

#[test]
fn a_failing_or_missing_external_model_is_an_error() {
    let p = params(SpecimenModel::Dem);
    match impact(&p) {
        Err(ImpactError::Param(e)) => {
            assert_eq!(e.field, "specimen_model");
            assert!(e.message.contains("dem_specimen"), "{}", e.message);
        }
        other => panic!("expected a param error, got {other:?}"),
    }
    let mut refuse = |_: Coupling| -> Result<Box<dyn Specimen>, String> {
        Err("dem.max_substeps: too few".into())
    };
    match impact_with(&p, &mut refuse) {
        Err(ImpactError::Specimen(m)) => assert!(m.contains("dem.max_substeps")),
        other => panic!("expected a specimen error, got {other:?}"),
    }
    let mut failing = |c: Coupling| -> Result<Box<dyn Specimen>, String> {
        Ok(Box::new(Wrapped {
            inner: ElasticSpecimen::new(c, 1e4, 5),
            steps: 0,
            fail_after: Some(1000),
        }))
    };
    match impact_with(&p, &mut failing) {
        Err(ImpactError::Specimen(m)) => {
            assert!(
                m.contains("at step 1000") && m.contains("dem.time_step_safety"),
                "{m}"
            )
        }
        other => panic!("expected a specimen error, got {other:?}"),
    }
    // impact_with insists on the model that says so.
    assert!(matches!(
        impact_with(&params(SpecimenModel::Lumped), &mut failing),
        Err(ImpactError::Param(_))
    ));
}

/// The elastic delay line, noting the first step whose drive is not zero.
struct FirstDrive {
    inner: ElasticSpecimen,
    step: usize,
    first: std::rc::Rc<std::cell::Cell<Option<usize>>>,
}

impl Specimen for FirstDrive {
    fn step(&mut self, a: f64, b: f64) -> Faces {
        if (a != 0.0 || b != 0.0) && self.first.get().is_none() {
            self.first.set(Some(self.step));
        }
        self.step += 1;
        self.inner.step(a, b)
    }
    fn max_damage(&self) -> f64 {
        0.0
    }
    fn error(&self) -> Option<String> {
        None
    }
    fn outcome(&mut self) -> Option<SpecimenOutcome> {
        None
    }
}

#[test]
fn a_dispersed_drive_is_zero_until_its_front_nears_the_face() {
    // The first-mode phase filter leaves a tail ahead of the front; a DEM
    // specimen steps whenever its drive is not exactly zero, so the tail
    // would have it stepping from t = 0 (`quiet_front`).
    let mut p = params(SpecimenModel::Dem);
    p.dispersion = true;
    let sp = p.specimen.clone();
    let first = std::rc::Rc::new(std::cell::Cell::new(None));
    let mut dt = 0.0;
    let mut make = |c: Coupling| -> Result<Box<dyn Specimen>, String> {
        dt = c.dt_s;
        Ok(Box::new(FirstDrive {
            inner: ElasticSpecimen::new(c, sp.impedance_kg_s(), 10),
            step: 0,
            first: first.clone(),
        }))
    };
    let r = impact_with(&p, &mut make).unwrap();
    let bar = p.incident_bar.props();
    let transit = (bar.length_m / (bar.wave_speed_m_s() * dt)).round();
    let front = first.get().expect("the pulse reaches the face") as f64;
    assert!(
        front > 0.85 * transit && front <= transit,
        "first drive at step {front}, C0 arrival at {transit}"
    );
    assert!(
        r.notes
            .iter()
            .any(|n| n.contains("stays below 1e-4 of its peak")),
        "{:?}",
        r.notes
    );
}
