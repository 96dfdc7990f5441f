//! The solver ([`Solver`]): the state of a simulation ([`DemState`]), its
//! configuration, and the step's scratch memory ([`StepScratch`]); the time
//! step as a pipeline of named phases (neighbours, the fused pair pass,
//! walls, integrate), each timed.

use super::bonds::{BondRecord, BondSet, BondStrength};
use super::config::SolverConfig;
use super::contacts::{Coefficients, ContactSet};
use super::dissipation::Dissipation;
use super::integrate::integrate;
use super::kernel::Kernel;
use super::leapfrog::{IntegrateFlags, IntegrateInput};
use super::mass_scaling::{self, MassScaling};
use super::pair_chunks::{PairInput, PairState};
use super::pair_links::{merge_bond_pairs, PairLinks};
use super::pairs;
use super::scratch::{PhaseTimes, StepScratch};
use super::simd::{ChunkLive, PREFETCH_MIN_PARTICLES};
use super::stability;
use super::state::DemState;
use super::walls::{self, Wall, WallShape};
use crate::error::{DemError, InstabilityCause};
use crate::ice::BondState;
use crate::material::{MaterialParams, PairTable};
use crate::particles::ParticleSet;
use crate::vec3::Vec3;
use std::time::Instant;

/// The solver: the state, the knobs, the step's scratch.
pub struct Solver {
    /// What defines the simulation (serialisable; [`Solver::resume`]
    /// continues from it).
    pub state: DemState,
    /// Knobs.
    pub config: SolverConfig,
    /// The step's scratch memory, rebuilt from the state at will.
    pub(super) scratch: StepScratch,
}

impl Solver {
    /// Build a solver. Bonds are given as records (their ends index
    /// `particles`); `bond_state` sets the pair table (ice fraction,
    /// temperature, saturation, strain rate). An error when a bond does not
    /// join two of the particles or the CPU lacks the configured kernel.
    pub fn new(
        particles: ParticleSet,
        bond_records: Vec<BondRecord>,
        walls: Vec<Wall>,
        material: MaterialParams,
        bond_state: impl Into<BondState>,
        config: SolverConfig,
    ) -> Result<Self, DemError> {
        let kernel = config.kernel.resolve()?;
        let bond_state = bond_state.into();
        let n = particles.len();
        for r in &bond_records {
            if r.ends[0] as usize >= n || r.ends[1] as usize >= n || r.ends[0] == r.ends[1] {
                return Err(DemError::Input {
                    source_name: "bonds".into(),
                    line: 0,
                    message: format!("bond {:?} does not join two of the {n} particles", r.ends),
                });
            }
        }
        let table = PairTable::new(&material, &bond_state);
        let bonds = BondSet::new(bond_records, &particles, &table);
        let mass_factor = vec![config.mass_scale; n];
        let state = DemState {
            particles,
            bonds,
            contacts: ContactSet::default(),
            walls,
            material,
            table,
            bond_state,
            dt_s: 0.0,
            critical_dt_s: 0.0,
            time_s: 0.0,
            step: 0,
            cracks: Vec::new(),
            energy_budget_j: 0.0,
            mass_scaling: MassScaling::default(),
            mass_factor,
            mass_target: (0.0, Vec::new()),
            dissipation: Dissipation::default(),
            first_side: vec![[Vec3::ZERO; 2]; n],
            wall_force_n: vec![Vec3::ZERO; n],
        };
        let mut s = Solver {
            scratch: StepScratch::new(&config, kernel),
            state,
            config,
        };
        s.rebuild()?;
        if s.config.mass_scaling_gain > 1.0 {
            let st = &mut s.state;
            let own = stability::per_particle_critical_dt(st);
            let inertial: Vec<f64> = (st.particles.mass_kg.iter().zip(&st.mass_factor))
                .map(|(m, f)| m * f)
                .collect();
            let (f, rep) =
                mass_scaling::selective_factors(&own, &inertial, s.config.mass_scaling_gain);
            let base = st.mass_factor.clone();
            for (m, k) in st.mass_factor.iter_mut().zip(f) {
                *m *= k;
            }
            st.mass_scaling = rep;
            if let Some(t) = mass_scaling::target_dt(&own, s.config.mass_scaling_gain) {
                st.mass_target = (t, base);
            }
            // Only the masses changed: the pairs and walls stay, the step follows.
            s.set_time_step()?;
        }
        s.state.energy_budget_j = s.state.energy().total_j();
        s.state.dissipation.initial_j = s.state.energy_budget_j;
        Ok(s)
    }

    /// A solver that continues from `state` (another solver's, e.g. saved
    /// and read back) with `config`. Its scratch is built afresh, as at any
    /// rebuild, so it continues as the other would after a rebuild at that
    /// step. An error when the CPU lacks the configured kernel.
    pub fn resume(state: DemState, config: SolverConfig) -> Result<Self, DemError> {
        let kernel = config.kernel.resolve()?;
        let mut s = Solver {
            scratch: StepScratch::new(&config, kernel),
            state,
            config,
        };
        s.rebuild()?;
        Ok(s)
    }

    /// Change the ice fraction (stiffens water contacts; in the `physical`
    /// reading it also sizes the ice bonds and eases the water weakening);
    /// bond geometry is refreshed and a rebuild forced.
    pub fn set_ice_fraction(&mut self, f: f64) {
        let st = BondState {
            ice_fraction: f.clamp(0.0, 1.0),
            ..self.state.bond_state
        };
        self.set_bond_state(st);
    }

    /// Change the whole bond state; bond geometry is refreshed and a
    /// rebuild forced.
    pub fn set_bond_state(&mut self, bond_state: BondState) {
        let st = &mut self.state;
        st.bond_state = bond_state;
        st.table = PairTable::new(&st.material, &st.bond_state);
        st.bonds.refresh_geometry(&st.particles, &st.table);
        self.scratch.stale = true;
    }

    /// Add bonds (records, e.g. of ice formed on the water pairs); the bond
    /// set is rebuilt with them and a rebuild forced. Records already in the
    /// set (same ends) are refused with an error naming the pair.
    pub fn add_bonds(&mut self, new: Vec<BondRecord>) -> Result<(), DemError> {
        if new.is_empty() {
            return Ok(());
        }
        let st = &mut self.state;
        let n = st.particles.len();
        let mut records = st.bonds.records.clone();
        for r in &new {
            if r.ends[0] as usize >= n || r.ends[1] as usize >= n || r.ends[0] >= r.ends[1] {
                return Err(DemError::Input {
                    source_name: "bonds".into(),
                    line: 0,
                    message: format!("bond {:?} does not join two of the {n} particles", r.ends),
                });
            }
            if st
                .bonds
                .records
                .binary_search_by_key(&r.ends, |b| b.ends)
                .is_ok()
            {
                return Err(DemError::Input {
                    source_name: "bonds".into(),
                    line: 0,
                    message: format!("bond {:?} is already in the set", r.ends),
                });
            }
        }
        records.extend(new);
        st.bonds = BondSet::new(records, &st.particles, &st.table);
        self.scratch.stale = true;
        self.scratch.moved2 = None;
        Ok(())
    }

    /// Change the material (moduli, strengths); bond geometry is refreshed.
    pub fn set_material(&mut self, m: MaterialParams) {
        let st = &mut self.state;
        st.material = m;
        st.table = PairTable::new(&st.material, &st.bond_state);
        st.bonds.refresh_geometry(&st.particles, &st.table);
        self.scratch.stale = true;
    }

    /// Rebuild the Verlet list, walls' candidates and the time step.
    fn rebuild(&mut self) -> Result<(), DemError> {
        let (st, sc) = (&mut self.state, &mut self.scratch);
        sc.verlet
            .rebuild(&st.particles.position_m, &st.particles.radius_m);
        let n = st.particles.len();
        let pairs = merge_bond_pairs(&sc.verlet.pairs, &st.bonds.records);
        sc.links = PairLinks::build(n, &pairs, &st.bonds.records);
        sc.live = vec![ChunkLive::default(); sc.links.chunk_count()];
        sc.reach_m = 0.0;
        st.contacts.set_pairs(n, pairs);
        st.contacts.refresh_coefficients(&st.particles, &st.table);
        let reach = self.config.skin_m;
        for w in &mut st.walls {
            w.refresh(&st.particles, reach);
        }
        sc.wall_ref = st.walls.iter().map(wall_point).collect();
        st.wall_force_n.iter_mut().for_each(|f| *f = Vec3::ZERO);
        relift_mass_scaling(st);
        self.set_time_step()?;
        self.scratch.stale = false;
        Ok(())
    }

    /// The critical time step of the current state and the step taken from
    /// it (the fixed one, checked against it, or `time_step_safety` of it).
    fn set_time_step(&mut self) -> Result<(), DemError> {
        let st = &mut self.state;
        st.critical_dt_s = stability::critical_time_step(st);
        match self.config.fixed_time_step_s {
            Some(dt) => {
                if dt > st.critical_dt_s && !self.config.skip_time_step_check {
                    return Err(DemError::Unstable {
                        cause: InstabilityCause::TimeStepOverCritical,
                        step: st.step,
                        parameter: "time_step_s".into(),
                        message: format!(
                            "time step {dt:.4e} s exceeds the critical time step {:.4e} s of the current contacts and bonds",
                            st.critical_dt_s
                        ),
                    });
                }
                st.dt_s = dt;
            }
            None => st.dt_s = self.config.time_step_safety * st.critical_dt_s,
        }
        Ok(())
    }

    /// One time step through all phases.
    pub fn step(&mut self) -> Result<(), DemError> {
        let t0 = Instant::now();
        self.neighbours_phase()?;
        let t1 = Instant::now();
        // Prefetch only where the data does not fit the caches (`simd::prefetch`).
        let prefetch = self.state.particles.len() >= PREFETCH_MIN_PARTICLES;
        let broken = self.pair_phase(prefetch);
        let t2 = Instant::now();
        if let Some((broken, energy_j)) = broken {
            self.state.dissipation.broken_bond_j += energy_j;
            self.state.record_cracks(&broken);
        }
        let t3 = Instant::now();
        self.wall_phase();
        let t4 = Instant::now();
        let flags = self.integrate_phase(prefetch);
        let st = &mut self.state;
        st.dissipation.damping_translational_j += flags.damping_translational_j;
        st.dissipation.damping_rotational_j += flags.damping_rotational_j;
        st.step += 1;
        st.time_s += st.dt_s;
        let res = stability::check(st, &self.config, flags);
        let t5 = Instant::now();
        let times = &mut self.scratch.times;
        times.neighbours_s += (t1 - t0).as_secs_f64();
        times.contacts_s += (t2 - t1).as_secs_f64();
        times.bonds_s += (t3 - t2).as_secs_f64();
        times.walls_s += (t4 - t3).as_secs_f64();
        times.integrate_s += (t5 - t4).as_secs_f64();
        res
    }

    /// Rebuild the Verlet list where it may miss a pair (or the state
    /// changed from outside), else widen the kept live lists' reach.
    fn neighbours_phase(&mut self) -> Result<(), DemError> {
        let (st, verlet) = (&self.state, &self.scratch.verlet);
        let travel = verlet.travel(
            self.scratch.moved2,
            &st.particles.position_m,
            &st.particles.radius_m,
        );
        let complete = travel.is_some_and(|t| verlet.holds(t));
        if self.scratch.stale || self.wall_travel() >= 0.5 * self.config.skin_m || !complete {
            self.rebuild()?;
        } else if let Some((d, g)) = travel {
            let sc = &mut self.scratch;
            sc.reach_m = sc.reach_m.max(2.0 * (d + g.max(0.0)));
        }
        Ok(())
    }

    /// The fused pair pass of contacts and bonds; books the friction loss
    /// and returns the bonds that broke with their strain energy, J (None
    /// when none broke).
    fn pair_phase(&mut self, prefetch: bool) -> Option<(Vec<u32>, f64)> {
        let (st, sc) = (&mut self.state, &mut self.scratch);
        // NOTE: the stored velocity is v(t − Δt/2) = (x(t) − x(t − Δt))/Δt. On the
        // first step x(t − Δt) is not part of the history the bonds and shear
        // springs were made from, so their increments start at zero.
        let dt_incr = if st.step == 0 { 0.0 } else { st.dt_s };
        let c = &mut st.contacts;
        let step = pairs::compute(
            &st.particles,
            &PairInput {
                pairs: &c.pairs,
                coefficients: Coefficients {
                    kn: &c.normal_stiffness_n_per_m,
                    kind: &c.kind,
                    factors: c.kind_factors,
                },
                geometry: &st.bonds.geometry,
                stiffness: &st.bonds.stiffness,
                shear_fraction: st.bonds.shear_fraction,
                bond_kind: &st.bonds.kind,
                strength: BondStrength::of_table(&st.table),
                links: &sc.links,
                beta: st.table.moment_contribution,
                dt_s: dt_incr,
                prefetch,
                reference: Some((sc.verlet.reference_positions(), sc.verlet.reference_radii())),
                reach_m: sc.reach_m,
            },
            PairState {
                out: &mut c.out,
                first_side: &mut st.first_side,
                shear: &mut c.shear_n,
                normal: &mut c.normal_n,
                records: &mut st.bonds.records,
            },
            &mut sc.live,
            sc.kernel,
        );
        st.dissipation.friction_j += step.friction_j;
        (!step.broken.is_empty()).then_some((step.broken, step.broken_bond_j))
    }

    /// Wall forces on the particles, the walls' work and their motion.
    fn wall_phase(&mut self) {
        let st = &mut self.state;
        walls::apply_walls(&mut st.walls, &st.particles, &mut st.wall_force_n);
        for w in &mut st.walls {
            let work = -w.force_on_wall_n.dot(w.velocity_m_per_s) * st.dt_s;
            st.energy_budget_j += work;
            st.dissipation.wall_work_j += work;
            w.advance(st.dt_s);
        }
    }

    /// Gather, damp and advance every particle; keeps the largest
    /// displacement for the next Verlet check.
    fn integrate_phase(&mut self, prefetch: bool) -> IntegrateFlags {
        let (st, sc) = (&mut self.state, &mut self.scratch);
        let inp = IntegrateInput {
            pairs: (&sc.links, &st.contacts.out, &st.first_side),
            wall_force_n: &st.wall_force_n,
            dt_s: st.dt_s,
            damping: self.config.damping,
            domain: self.config.domain,
            mass_factor: &st.mass_factor,
            verlet_ref: sc.verlet.reference_positions(),
            prefetch: prefetch && sc.integrate_prefetch.next(),
        };
        let t_integrate = Instant::now();
        let flags = integrate(&mut st.particles, &inp, sc.kernel);
        if prefetch {
            sc.integrate_prefetch
                .record(t_integrate.elapsed().as_secs_f64());
        }
        sc.moved2 = (inp.verlet_ref.len() == st.particles.len()).then_some(flags.moved2_m2);
        flags
    }

    /// Apply an external change of the state (growth, thermal bond force),
    /// booking its energy change into the budget so the energy check stays fair.
    pub fn external_change<F: FnOnce(&mut Solver)>(&mut self, change: F) {
        let before = self.state.energy().total_j();
        change(self);
        self.scratch.stale = true;
        self.scratch.moved2 = None;
        let after = self.state.energy().total_j();
        self.state.energy_budget_j += after - before;
        self.state.dissipation.external_j += after - before;
    }

    /// Largest travel of a plane wall along its normal since the last refresh
    /// of the wall candidates, m. A particle that was not a candidate had a
    /// gap ≥ skin; it stays out of reach while its own motion (< skin/2 by the
    /// Verlet rule) plus the wall's travel stays below the skin, so a travel
    /// of skin/2 forces a rebuild.
    fn wall_travel(&self) -> f64 {
        self.state
            .walls
            .iter()
            .zip(&self.scratch.wall_ref)
            .map(|(w, r)| match w.shape {
                WallShape::Plane { point_m, normal } => (point_m - *r).dot(normal).abs(),
                WallShape::Cylinder { .. } => 0.0,
            })
            .fold(0.0, f64::max)
    }

    /// The kernel the pair and integrate passes run.
    pub fn kernel(&self) -> Kernel {
        self.scratch.kernel
    }

    /// Whether the integrate pass prefetches, as chosen by timing it on the
    /// CPU at hand ([`super::prefetch_choice`]): None below
    /// [`PREFETCH_MIN_PARTICLES`] (no pass is timed there) or while the
    /// trial runs. The state is the same either way.
    pub fn integrate_prefetch(&self) -> Option<bool> {
        self.scratch.integrate_prefetch.chosen()
    }

    /// Wall-clock seconds spent in each phase since the solver was built or
    /// [`Solver::reset_times`].
    pub fn times(&self) -> PhaseTimes {
        self.scratch.times
    }

    /// Start the phase times again from zero.
    pub fn reset_times(&mut self) {
        self.scratch.times = PhaseTimes::default();
    }

    /// Last step's resultant force on each particle (pairs and walls,
    /// before damping), N. Gathered on demand from the step's stored pair
    /// outputs and wall forces in the integrate pass's order, so it has the
    /// bits of the force the step used; the step itself does not write it
    /// (that saved 48 B a particle of memory traffic a step). Zero before
    /// the first step.
    pub fn force(&self) -> Vec<Vec3> {
        let st = &self.state;
        let out = &st.contacts.out;
        (0..st.particles.len())
            .map(|i| {
                let (mut f, mut t) = (st.wall_force_n[i], Vec3::ZERO);
                self.scratch
                    .links
                    .gather(out, &st.first_side[i], i, &mut f, &mut t);
                f
            })
            .collect()
    }

    /// Number of Verlet list builds.
    pub fn rebuilds(&self) -> u64 {
        self.scratch.verlet.builds
    }
}

/// Selective mass scaling kept at its target, at each neighbour rebuild of
/// `s`: contacts and wall candidates found since the last rebuild can put a
/// particle's own step below the target, so its inertial mass is raised to
/// reach it again (factors only grow). Its velocities stay, as in PFC's density
/// scaling, and the kinetic energy this adds is booked as an external
/// change, so the energy balance stays closed.
fn relift_mass_scaling(s: &mut DemState) {
    let target = s.mass_target.0;
    if target <= 0.0 {
        return;
    }
    let own = stability::per_particle_critical_dt(s);
    let p = &s.particles;
    let mut added_j = 0.0;
    let mut lifted = false;
    for (i, &d) in own.iter().enumerate() {
        // Below the target by more than the rounding of the last lift.
        if d.is_finite() && d > 0.0 && d < target * (1.0 - 1e-12) {
            let r = target / d;
            let k = r * r;
            let m = p.mass_kg[i] * s.mass_factor[i];
            let e = 0.5 * m * p.velocity_m_per_s[i].norm2()
                + 0.5 * p.inertia(i) * s.mass_factor[i] * p.angular_velocity_rad_per_s[i].norm2();
            added_j += (k - 1.0) * e;
            s.mass_factor[i] *= k;
            lifted = true;
        }
    }
    if lifted {
        s.energy_budget_j += added_j;
        s.dissipation.external_j += added_j;
        s.mass_scaling = mass_scaling::report(
            &p.mass_kg,
            &s.mass_target.1,
            &s.mass_factor,
            s.mass_scaling.gain,
        );
    }
}

/// Reference point of a wall (its plane point; the origin for the cylinder).
fn wall_point(w: &Wall) -> Vec3 {
    match w.shape {
        WallShape::Plane { point_m, .. } => point_m,
        WallShape::Cylinder { .. } => Vec3::ZERO,
    }
}
