//! The DEM specimen in the bar: the DEM crate's [`BarCoupledSpecimen`]
//! behind the bar crate's [`Specimen`] trait (neither crate knows the other),
//! and its outcome turned into the bar crate's plain [`SpecimenOutcome`].
//! Its progress is the bar step count of the pass ([`DemInBar::reporting`]).

use std::sync::{Arc, Mutex};

use frostrock_dem::impact::{BarCoupledSpecimen, DemImpactOutcome};
use frostrock_dem::solver::PhaseTimes;
use frostrock_shpb::sim::specimen::{Coupling, Faces, Specimen};
use frostrock_shpb::sim::{
    EnergySplit, FractalSummary, FragmentRow, FragmentSummary, SpecimenOutcome,
};

/// Told the bar steps done of a pass: (done, steps of the pass, bar time
/// reached in s).
pub type StepReport<'a> = &'a dyn Fn(u64, u64, f64);

/// A bar-coupled DEM specimen as a bar-side specimen model. A DEM failure is
/// kept and reported through [`Specimen::error`] (the bar loop then stops);
/// the faces of that step are zero.
pub struct DemInBar<'a> {
    inner: Option<BarCoupledSpecimen>,
    error: Option<String>,
    damage: f64,
    times: Arc<Mutex<PhaseTimes>>,
    /// Where steps are reported, the pass's coupling and the steps done.
    report: Option<(StepReport<'a>, Coupling, u64)>,
}

impl<'a> DemInBar<'a> {
    /// Wrap a coupled specimen; its solver's phase times are copied into
    /// `times` when the outcome is taken (wall-clock, for the run log only).
    pub fn new(inner: BarCoupledSpecimen, times: Arc<Mutex<PhaseTimes>>) -> Self {
        DemInBar {
            inner: Some(inner),
            error: None,
            damage: 0.0,
            times,
            report: None,
        }
    }

    /// Report each bar step of the pass of `c` to `report`.
    pub fn reporting(mut self, report: StepReport<'a>, c: Coupling) -> Self {
        self.report = Some((report, c, 0));
        self
    }
}

impl Specimen for DemInBar<'_> {
    fn step(&mut self, a: f64, b: f64) -> Faces {
        if let Some((report, c, done)) = &mut self.report {
            *done += 1;
            report(*done, c.steps, *done as f64 * c.dt_s);
        }
        let Some(s) = self.inner.as_mut() else {
            return Faces::default();
        };
        if self.error.is_some() {
            return Faces::default();
        }
        match s.step(a, b) {
            Ok(f) => {
                self.damage = s.broken_bond_fraction();
                Faces {
                    n1: f.incident_force_n,
                    v1: f.incident_velocity_m_s,
                    n2: f.transmission_force_n,
                    v2: f.transmission_velocity_m_s,
                }
            }
            Err(e) => {
                self.error = Some(e.to_string());
                Faces::default()
            }
        }
    }
    /// The share of bonds broken (the DEM has no continuum damage variable).
    fn max_damage(&self) -> f64 {
        self.damage
    }
    fn error(&self) -> Option<String> {
        self.error.clone()
    }
    fn outcome(&mut self) -> Option<SpecimenOutcome> {
        self.inner.take().map(|s| {
            *self.times.lock().unwrap_or_else(|e| e.into_inner()) = s.solver().times();
            outcome(s.finish())
        })
    }
}

/// The DEM outcome as the bar crate's plain data.
pub fn outcome(o: DemImpactOutcome) -> SpecimenOutcome {
    let fragments = o.fragments.map(|f| FragmentSummary {
        count: f.count,
        single_particles: f.single_particles,
        largest: f
            .largest
            .iter()
            .map(|g| FragmentRow {
                particles: g.particles,
                mass_kg: g.mass_kg,
                equivalent_diameter_m: g.equivalent_diameter_m,
            })
            .collect(),
        largest_mass_fraction: f.largest_mass_fraction,
        mean_size_m: f.mean_size_m,
        under_1mm_mass_fraction: f.under_1mm_mass_fraction,
        fines_mass_fraction: f.fines_mass_fraction,
        block_mass_fraction: f.block_mass_fraction,
        sieve_sizes_m: f.sieve_sizes_m.clone(),
        passing_mass_fraction: f.passing_mass_fraction.clone(),
        failure_class: f.failure_class.name().into(),
    });
    let crack_fractal = o.crack_fractal.map(|f| FractalSummary {
        dimension: f.dimension,
        r_squared: f.r_squared,
        min_box_m: f.box_sizes_m.first().copied().unwrap_or(0.0),
        max_box_m: f.box_sizes_m.last().copied().unwrap_or(0.0),
        points: f.points,
    });
    let e = &o.energy;
    let mut notes = o.notes;
    notes.push(format!(
        "DEM energy split closes to {:.2} % of the face work (residual {:.4} J: integration error of the \
         central-difference scheme)",
        100.0 * e.relative_residual,
        e.residual_j
    ));
    SpecimenOutcome {
        model: "dem".into(),
        particles: o.particles,
        tensile_cracks: o.cracks.tensile,
        shear_cracks: o.cracks.shear,
        fragments,
        crack_fractal,
        energy: EnergySplit {
            face_work_j: e.face_work_j,
            broken_bonds_j: e.broken_bond_j,
            friction_j: e.friction_j,
            damping_j: e.damping_j,
            kinetic_j: e.kinetic_change_j,
            elastic_j: e.elastic_change_j,
            residual_j: e.residual_j,
        },
        resolution: vec![
            ("dem_time_step_s".into(), o.dem_time_step_s),
            (
                "substeps_per_bar_step".into(),
                o.substeps_per_bar_step as f64,
            ),
            ("dem_steps".into(), o.dem_steps as f64),
            ("quiet_bar_steps".into(), o.quiet_bar_steps as f64),
            ("relax_steps".into(), o.relax_steps as f64),
            (
                "intact_bonds_at_start".into(),
                o.intact_bonds_at_start as f64,
            ),
            ("intact_bonds_at_end".into(), o.intact_bonds_at_end as f64),
            ("peak_face_force_n".into(), o.peak_face_force_n),
        ],
        notes,
    }
}
