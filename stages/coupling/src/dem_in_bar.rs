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
///
/// With [`DemInBar::stop_at_gauge_horizon`] the DEM is computed up to
/// the coupling's gauge horizon only ([`Coupling::gauge_horizon_step`]):
/// no face wave after it reaches a gauge within the record (but for the
/// dispersion filter's faint reach into the record's last ~25 µs), and the
/// faces then hold their last forces (their velocities from the bars'
/// characteristics). The fragments, cracks and energy by mechanism are then
/// those at the horizon.
pub struct DemInBar<'a> {
    inner: Option<BarCoupledSpecimen>,
    error: Option<String>,
    damage: f64,
    times: Arc<Mutex<PhaseTimes>>,
    coupling: Coupling,
    /// Bar steps done of the pass.
    done: u64,
    /// Stop computing the DEM after the gauge horizon.
    stop_at_horizon: bool,
    /// The face forces of the last computed step, N.
    last_forces: (f64, f64),
    /// Face forces held after the stop, N (incident face, transmission face).
    held: Option<(f64, f64)>,
    /// Where steps are reported.
    report: Option<StepReport<'a>>,
}

impl<'a> DemInBar<'a> {
    /// Wrap a coupled specimen for a pass of `coupling`; its solver's phase
    /// times are copied into `times` when the outcome is taken (wall-clock,
    /// for the run log only). The DEM runs every bar step of the pass.
    pub fn new(
        inner: BarCoupledSpecimen,
        times: Arc<Mutex<PhaseTimes>>,
        coupling: Coupling,
    ) -> Self {
        DemInBar {
            inner: Some(inner),
            error: None,
            damage: 0.0,
            times,
            coupling,
            done: 0,
            stop_at_horizon: false,
            last_forces: (0.0, 0.0),
            held: None,
            report: None,
        }
    }

    /// Report each bar step of the pass to `report`.
    pub fn reporting(mut self, report: StepReport<'a>) -> Self {
        self.report = Some(report);
        self
    }

    /// When `stop`, compute the DEM up to the gauge horizon only (see the
    /// type's doc); else every bar step of the pass.
    pub fn stop_at_gauge_horizon(mut self, stop: bool) -> Self {
        self.stop_at_horizon = stop;
        self
    }
}

impl Specimen for DemInBar<'_> {
    fn step(&mut self, a: f64, b: f64) -> Faces {
        let c = self.coupling;
        let step = self.done;
        self.done += 1;
        if let Some(report) = self.report {
            report(self.done, c.steps, self.done as f64 * c.dt_s);
        }
        if self.error.is_some() || self.inner.is_none() {
            return Faces::default();
        }
        if self.stop_at_horizon && step > c.gauge_horizon_step && self.held.is_none() {
            self.held = Some(self.last_forces);
        }
        if let Some((n1, n2)) = self.held {
            return Faces {
                n1,
                v1: (2.0 * a - n1) / c.z1,
                n2,
                v2: (n2 - 2.0 * b) / c.z2,
            };
        }
        let Some(s) = self.inner.as_mut() else {
            return Faces::default();
        };
        match s.step(a, b) {
            Ok(f) => {
                self.damage = s.broken_bond_fraction();
                self.last_forces = (f.incident_force_n, f.transmission_force_n);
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
        let c = self.coupling;
        let held = self.held.is_some();
        self.inner.take().map(|s| {
            *self.times.lock().unwrap_or_else(|e| e.into_inner()) = s.solver().times();
            let mut o = outcome(s.finish());
            if held {
                let until_s = (c.gauge_horizon_step + 1) as f64 * c.dt_s;
                o.resolution.push(("dem_end_time_s".into(), until_s));
                o.notes.push(format!(
                    "the DEM specimen was computed to {:.1} µs, the gauge horizon (the last moment a face's \
                     wave reaches a gauge within the {:.1} µs record): its fragments, cracks and energy by \
                     mechanism are those at that time; after it the faces hold their last forces (the truth \
                     histories show them; the gauges do not see them but for a faint trace in the record's \
                     last ~25 µs through the dispersion filter); they need not be final, as a block may \
                     still split while the faces load it (dem.stop_at_gauge_horizon = false: to the record's end)",
                    until_s * 1e6,
                    c.steps as f64 * c.dt_s * 1e6
                ));
            }
            o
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
