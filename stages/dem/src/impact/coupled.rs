//! The DEM specimen coupled to the bars ([`BarCoupledSpecimen`]): built on
//! a specimen, relaxed, its platens closed on its ends, then stepped bar
//! step by bar step (the coupling is described in the module `impact`).

use super::params::BarCouplingParams;
use crate::error::{DemError, InstabilityCause};
use crate::material::MaterialParams;
use crate::solver::measure::relax;
use crate::solver::walls::{Wall, WallShape};
use crate::solver::Dissipation;
use crate::solver::{stability, EnergyReport, Solver, SolverConfig};
use crate::specimen::Specimen;
use crate::vec3::Vec3;
use frostrock_params::Validate;
use std::time::Instant;

/// Largest k_w·Δt/Z of the explicit platen update (the stability limit is 2;
/// at 1 and below the update is monotone).
pub const WALL_COURANT_LIMIT: f64 = 1.0;
/// TOML table of these params in `shpb.impact` (prefix of the names in errors).
pub const PARAM_PREFIX: &str = "dem";
/// Damping of the relaxation before the impact (the quasi-static value).
const RELAX_DAMPING: f64 = 0.7;

/// Geometry the bar sees: the specimen's length between its end particles'
/// surfaces, its diameter and bulk density (particle mass / cylinder volume).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BarGeometry {
    /// Length along the axis (extent of the particle surfaces), m.
    pub length_m: f64,
    /// Diameter (of the packing cylinder), m.
    pub diameter_m: f64,
    /// Bulk density Σm / (π·R²·L), kg/m³.
    pub bulk_density_kg_m3: f64,
}

/// Axial extent of the particle surfaces (low, high z), m: every particle,
/// loose ones too (the bar face meets whatever stands out first).
fn extent(p: &crate::particles::ParticleSet) -> (f64, f64) {
    let mut lo = f64::MAX;
    let mut hi = f64::MIN;
    for (x, r) in p.position_m.iter().zip(&p.radius_m) {
        lo = lo.min(x.z - r);
        hi = hi.max(x.z + r);
    }
    (lo, hi)
}

/// The geometry the bar sees of a specimen (None for an empty one).
pub fn bar_geometry(spec: &Specimen) -> Option<BarGeometry> {
    let p = &spec.particles;
    if p.is_empty() {
        return None;
    }
    let (lo, hi) = extent(p);
    let r = spec.cylinder.radius_m;
    let len = hi - lo;
    let mass: f64 = p.mass_kg.iter().sum();
    let g = BarGeometry {
        length_m: len,
        diameter_m: 2.0 * r,
        bulk_density_kg_m3: mass / (std::f64::consts::PI * r * r * len),
    };
    (g.length_m > 0.0 && g.bulk_density_kg_m3.is_finite()).then_some(g)
}

/// Face forces (N, compression positive) and velocities (m/s, towards the
/// transmission bar), means over one bar step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FaceStep {
    /// Force on the incident platen, N.
    pub incident_force_n: f64,
    /// Velocity of the incident platen, m/s.
    pub incident_velocity_m_s: f64,
    /// Force on the transmission platen, N.
    pub transmission_force_n: f64,
    /// Velocity of the transmission platen, m/s.
    pub transmission_velocity_m_s: f64,
}

/// A DEM specimen advanced one bar step at a time.
pub struct BarCoupledSpecimen {
    pub(super) solver: Solver,
    pub(super) params: BarCouplingParams,
    z1: f64,
    z2: f64,
    dt_bar: f64,
    substeps: u64,
    pub(super) max_substeps_used: u64,
    started: bool,
    pub(super) bar_steps: u64,
    pub(super) skipped_steps: u64,
    pub(super) dem_steps: u64,
    pub(super) work_incident_j: f64,
    pub(super) work_transmission_j: f64,
    pub(super) peak_force_n: f64,
    pub(super) start_energy: EnergyReport,
    pub(super) start_dissipation: Dissipation,
    pub(super) start_cracks: usize,
    pub(super) intact_at_start: u64,
    pub(super) preexisting_crack_points: Vec<Vec3>,
    wall_travel_m: f64,
    pub(super) relax_steps: u64,
    wall_s: f64,
    pub(super) geometry: BarGeometry,
    /// Largest mean strain rate of the specimen so far, 1/s (the rate the
    /// strengths take, [`crate::ice::RateLaw`]).
    pub(super) peak_strain_rate_per_s: f64,
    pub(super) notes: Vec<String>,
}

fn bad(field: &str, value: f64) -> DemError {
    DemError::Param(crate::error::ParamError::new(
        field,
        format!("must be finite and positive, got {value}"),
    ))
}

/// Force the particles exert on a platen at the current positions, N
/// (compression positive; the sum of the wall springs in index order, as
/// the walls phase sums it).
fn platen_force(w: &Wall, p: &crate::particles::ParticleSet) -> f64 {
    let mut f = 0.0;
    for &i in &w.candidates {
        let i = i as usize;
        let (g, _) = w.gap(p.position_m[i], p.radius_m[i]);
        if g < 0.0 {
            f += -g * w.stiffness(p.radius_m[i]);
        }
    }
    f
}

impl BarCoupledSpecimen {
    /// Build the coupled specimen: a solver with the material, relaxed free,
    /// platens closed on its ends, substeps chosen. `z1_kg_s`, `z2_kg_s` are
    /// the bar impedances ρ·C0·A, `dt_bar_s` the bar step.
    pub fn new(
        specimen: &Specimen,
        material: &MaterialParams,
        z1_kg_s: f64,
        z2_kg_s: f64,
        dt_bar_s: f64,
        params: &BarCouplingParams,
    ) -> Result<Self, DemError> {
        params.validate_at(PARAM_PREFIX)?;
        material.validate_at("material")?;
        for (k, v) in [
            ("z1_kg_s", z1_kg_s),
            ("z2_kg_s", z2_kg_s),
            ("dt_bar_s", dt_bar_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(k, v));
            }
        }
        let geometry = bar_geometry(specimen).ok_or_else(|| DemError::Input {
            source_name: "specimen".into(),
            line: 0,
            message: "the specimen has no particles".into(),
        })?;
        let p = &specimen.particles;
        let (lo, hi) = extent(p);
        let mean_r = p.radius_m.iter().sum::<f64>() / p.len() as f64;
        // Platens start clear of the specimen so it relaxes free.
        let clear = 2.0 * mean_r;
        let e_wall = material.rock_rock.contact_modulus_gpa * 1e9;
        let plane = |z: f64, nz: f64| {
            Wall::new(
                WallShape::Plane {
                    point_m: Vec3::new(0.0, 0.0, z),
                    normal: Vec3::new(0.0, 0.0, nz),
                },
                e_wall,
            )
        };
        let walls = vec![plane(lo - clear, 1.0), plane(hi + clear, -1.0)];
        let mut cfg = SolverConfig::for_particles(p);
        cfg.damping = RELAX_DAMPING;
        cfg.kernel = params.kernel;
        let mut s = Solver::new(
            p.clone(),
            specimen.bonds.clone(),
            walls,
            material.clone(),
            specimen.bond_state(),
            cfg,
        )?;
        let relax_steps = if params.relax_steps > 0 {
            relax(&mut s, params.relax_ratio, params.relax_steps)?
        } else {
            0
        };
        // Close the platens on the relaxed ends: touching, force-free.
        let (lo, hi) = extent(&s.state.particles);
        s.state.walls[0].shape = WallShape::Plane {
            point_m: Vec3::new(0.0, 0.0, lo),
            normal: Vec3::new(0.0, 0.0, 1.0),
        };
        s.state.walls[1].shape = WallShape::Plane {
            point_m: Vec3::new(0.0, 0.0, hi),
            normal: Vec3::new(0.0, 0.0, -1.0),
        };
        let reach = s.config.skin_m;
        for w in &mut s.state.walls {
            w.refresh(&s.state.particles, reach);
        }
        s.config.damping = params.damping;
        let preexisting_crack_points = broken_bond_points(&s);
        let mut notes = vec![format!(
            "DEM specimen in the bar: {} particles, {} intact bonds, platens driven by the bar characteristics \
             (v1 = (2a - F1)/Z1, v2 = (F2 - 2b)/Z2), face values are means over each bar step; damping {}, \
             relaxed {} steps before the impact",
            s.state.particles.len(),
            s.state.bonds.intact(),
            params.damping,
            relax_steps
        )];
        if !preexisting_crack_points.is_empty() {
            notes.push(format!(
                "{} bonds were already broken before the impact (freezing or an earlier test): they count in the \
                 fragments and the crack set",
                preexisting_crack_points.len()
            ));
        }
        let mut me = BarCoupledSpecimen {
            start_energy: s.state.energy(),
            start_dissipation: s.state.dissipation(),
            start_cracks: s.state.cracks.len(),
            intact_at_start: s.state.bonds.intact() as u64,
            solver: s,
            params: params.clone(),
            z1: z1_kg_s,
            z2: z2_kg_s,
            dt_bar: dt_bar_s,
            substeps: 0,
            max_substeps_used: 0,
            started: false,
            bar_steps: 0,
            skipped_steps: 0,
            dem_steps: 0,
            work_incident_j: 0.0,
            work_transmission_j: 0.0,
            peak_force_n: 0.0,
            preexisting_crack_points,
            wall_travel_m: 0.0,
            relax_steps,
            wall_s: 0.0,
            geometry,
            peak_strain_rate_per_s: 0.0,
            notes,
        };
        me.choose_substeps(stability::critical_time_step(&me.solver.state))?;
        Ok(me)
    }

    /// Pick n = substeps per bar step from the critical step `dt_crit` and the
    /// platen condition; error when more than `max_substeps` are needed.
    fn choose_substeps(&mut self, dt_crit: f64) -> Result<(), DemError> {
        let s = &self.solver;
        let n_dem = (self.dt_bar / (self.params.time_step_safety * dt_crit))
            .ceil()
            .max(1.0);
        let k_wall = |w: &Wall| -> f64 {
            w.candidates
                .iter()
                .map(|&i| w.stiffness(s.state.particles.radius_m[i as usize]))
                .sum()
        };
        let c1 = k_wall(&s.state.walls[0]) * self.dt_bar / self.z1;
        let c2 = k_wall(&s.state.walls[1]) * self.dt_bar / self.z2;
        let n_wall = (c1.max(c2) / WALL_COURANT_LIMIT).ceil().max(1.0);
        let n = n_dem.max(n_wall);
        if !n.is_finite() || n > self.params.max_substeps as f64 {
            let why = if n_wall > n_dem {
                format!(
                    "the platen coupling needs k_w·Δt/Z ≤ {WALL_COURANT_LIMIT} (k_w·Δt_bar/Z = {:.3e}: a stiff \
                     specimen face on a bar of low impedance)",
                    c1.max(c2)
                )
            } else {
                format!(
                    "the DEM step must not exceed {} × the critical step {:.3e} s",
                    self.params.time_step_safety, dt_crit
                )
            };
            return Err(DemError::Unstable {
                cause: InstabilityCause::TimeStepOverCritical,
                step: s.state.step,
                parameter: format!("{PARAM_PREFIX}.max_substeps"),
                message: format!(
                    "a bar step of {:.3e} s needs {n:.0} DEM substeps, more than max_substeps = {}: {why}",
                    self.dt_bar, self.params.max_substeps
                ),
            });
        }
        let n = n as u64;
        if n != self.substeps {
            let dt = self.dt_bar / n as f64;
            self.solver.config.fixed_time_step_s = Some(dt);
            self.solver.state.dt_s = dt;
            self.substeps = n;
            self.max_substeps_used = self.max_substeps_used.max(n);
        }
        Ok(())
    }

    /// Largest mean strain rate of the specimen so far, 1/s.
    pub fn peak_strain_rate_per_s(&self) -> f64 {
        self.peak_strain_rate_per_s
    }

    /// The geometry the bar sees.
    pub fn geometry(&self) -> BarGeometry {
        self.geometry
    }

    /// DEM substeps per bar step now.
    pub fn substeps(&self) -> u64 {
        self.substeps
    }

    /// Share of the bonds intact at the start that have broken since, 1 (a
    /// global damage measure of the specimen).
    pub fn broken_bond_fraction(&self) -> f64 {
        if self.intact_at_start == 0 {
            return 0.0;
        }
        1.0 - self.solver.state.bonds.intact() as f64 / self.intact_at_start as f64
    }

    /// The solver (read-only: particles, bonds, cracks, energy).
    pub fn solver(&self) -> &Solver {
        &self.solver
    }

    /// Advance one bar step with the force waves `a_n` (arriving from the
    /// incident bar) and `b_n` (from the transmission bar), N.
    pub fn step(&mut self, a_n: f64, b_n: f64) -> Result<FaceStep, DemError> {
        self.bar_steps += 1;
        if !(a_n.is_finite() && b_n.is_finite()) {
            return Err(DemError::Unstable {
                cause: InstabilityCause::NotFinite,
                step: self.solver.state.step,
                parameter: "bar waves".into(),
                message: format!("the arriving waves are not finite (a = {a_n}, b = {b_n})"),
            });
        }
        if !self.started {
            if a_n == 0.0 && b_n == 0.0 {
                self.skipped_steps += 1;
                return Ok(FaceStep::default());
            }
            self.started = true;
        }
        let t0 = Instant::now();
        let safety = self.params.time_step_safety;
        if self.solver.state.dt_s > safety * self.solver.state.critical_dt_s * (1.0 + 1e-9) {
            // Contacts formed since the last choice: take more substeps.
            self.choose_substeps(self.solver.state.critical_dt_s)?;
        }
        let n = self.substeps;
        let dt = self.dt_bar / n as f64;
        let skin = self.solver.config.skin_m;
        let mut acc = FaceStep::default();
        for _ in 0..n {
            let s = &mut self.solver;
            let f1 = platen_force(&s.state.walls[0], &s.state.particles);
            let f2 = platen_force(&s.state.walls[1], &s.state.particles);
            let v1 = (2.0 * a_n - f1) / self.z1;
            let v2 = (f2 - 2.0 * b_n) / self.z2;
            s.state.walls[0].velocity_m_per_s = Vec3::new(0.0, 0.0, v1);
            s.state.walls[1].velocity_m_per_s = Vec3::new(0.0, 0.0, v2);
            self.work_incident_j += f1 * v1 * dt;
            self.work_transmission_j += f2 * v2 * dt;
            self.peak_force_n = self.peak_force_n.max(f1).max(f2);
            acc.incident_force_n += f1;
            acc.incident_velocity_m_s += v1;
            acc.transmission_force_n += f2;
            acc.transmission_velocity_m_s += v2;
            s.step().map_err(rename_step_error)?;
            self.dem_steps += 1;
            // Platens move without the Verlet list noticing: refresh their
            // candidates before they can travel a skin into a non-candidate.
            self.wall_travel_m += (v1.abs() + v2.abs()) * dt;
            if self.wall_travel_m > 0.5 * skin {
                for w in &mut s.state.walls {
                    w.refresh(&s.state.particles, skin);
                }
                self.wall_travel_m = 0.0;
            }
        }
        let inv = 1.0 / n as f64;
        let out = FaceStep {
            incident_force_n: acc.incident_force_n * inv,
            incident_velocity_m_s: acc.incident_velocity_m_s * inv,
            transmission_force_n: acc.transmission_force_n * inv,
            transmission_velocity_m_s: acc.transmission_velocity_m_s * inv,
        };
        // The rate law: strengths take the largest mean strain rate of the
        // specimen so far, ε̇ = (v1 − v2)/L (the rate it has been loaded at;
        // its strength does not fall back as the pulse passes).
        let rate =
            (out.incident_velocity_m_s - out.transmission_velocity_m_s) / self.geometry.length_m;
        if self.solver.state.material.rate_acts() && rate > self.peak_strain_rate_per_s {
            self.peak_strain_rate_per_s = rate;
            self.solver.state.set_strain_rate(rate);
        }
        self.wall_s += t0.elapsed().as_secs_f64();
        Ok(out)
    }

    /// Wall-clock seconds spent in [`Self::step`] so far (not deterministic:
    /// never put it into an artifact).
    pub fn wall_time_s(&self) -> f64 {
        self.wall_s
    }
}

/// The solver names its own knob (`time_step_s`) when the fixed step exceeds
/// the critical one; in the bar that step comes from `dem.time_step_safety`.
fn rename_step_error(e: DemError) -> DemError {
    match e {
        DemError::Unstable {
            cause,
            step,
            parameter,
            message,
        } => {
            let parameter = if parameter == "time_step_s" || parameter == "time_step_safety" {
                format!("{PARAM_PREFIX}.time_step_safety")
            } else {
                parameter
            };
            DemError::Unstable {
                cause,
                step,
                parameter,
                message: format!("DEM specimen in the bar: {message}"),
            }
        }
        other => other,
    }
}

/// Contact points of the bonds already broken (between the two particle surfaces).
fn broken_bond_points(s: &Solver) -> Vec<Vec3> {
    let p = &s.state.particles;
    s.state
        .bond_records()
        .iter()
        .filter(|b| b.status != crate::solver::bonds::BondStatus::Intact)
        .map(|b| {
            let (i, j) = (b.ends[0] as usize, b.ends[1] as usize);
            let d = p.position_m[j] - p.position_m[i];
            let dist = d.norm().max(1e-300);
            let gap = dist - p.radius_m[i] - p.radius_m[j];
            p.position_m[i] + d * ((p.radius_m[i] + 0.5 * gap) / dist)
        })
        .collect()
}
