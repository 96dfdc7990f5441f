//! The state that defines a simulation ([`DemState`]): particles, bonds,
//! the contacts and their history, walls, material, time, cracks and the
//! energy account. It is what a run would save to resume; the step's
//! scratch memory ([`super::scratch`]) is rebuilt from it at will.

use super::bonds::{BondRecord, BondSet, BondStatus};
use super::contacts::ContactSet;
use super::dissipation::Dissipation;
use super::energy::EnergyReport;
use super::mass_scaling::MassScaling;
use super::par;
use super::walls::Wall;
use crate::ice::BondState;
use crate::material::{MaterialParams, PairTable};
use crate::particles::{PairKind, ParticleSet};
use crate::vec3::Vec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A broken bond (a micro-crack).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Crack {
    /// Step at which the bond broke.
    pub step: u64,
    /// Simulated time, s.
    pub time_s: f64,
    /// Position of the bond centre, m.
    pub position_m: Vec3,
    /// Unit bond axis (the crack plane normal).
    pub normal: Vec3,
    /// Tensile or shear.
    pub status: BondStatus,
    /// Pair type.
    pub kind: PairKind,
}

/// Everything that defines a simulation at a step: what it would save to
/// resume ([`super::step::Solver::resume`]), serialisable; the derived
/// tables (the SI pair table, the bonds' geometry, the contacts'
/// coefficients) come along so that a resumed run reads the same bits.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DemState {
    /// Particles.
    pub particles: ParticleSet,
    /// Bonds.
    pub bonds: BondSet,
    /// Contacts on the Verlet pairs, with their history.
    pub contacts: ContactSet,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Material (user units).
    pub material: MaterialParams,
    /// SI pair table (with the current bond state).
    pub table: PairTable,
    /// What the bonds feel: the uniform ice fraction of the water particles
    /// ∈ [0,1], temperature, saturation, the strain rate of the rate laws.
    pub bond_state: BondState,
    /// Current time step, s.
    pub dt_s: f64,
    /// Critical time step of the last rebuild, s.
    pub critical_dt_s: f64,
    /// Simulated time, s.
    pub time_s: f64,
    /// Steps taken.
    pub step: u64,
    /// Cracks in order of appearance.
    pub cracks: Vec<Crack>,
    /// Energy put into the system so far (initial + wall work + booked
    /// external changes), J; the same as `dissipation().input_j()`.
    pub energy_budget_j: f64,
    /// What selective mass scaling did (nothing unless `mass_scaling_gain` > 1).
    pub mass_scaling: MassScaling,
    /// Inertial mass over physical mass of each particle (density scaling
    /// times the selective factor).
    pub(super) mass_factor: Vec<f64>,
    /// Selective mass scaling's target time step before the safety factor,
    /// s (0 = off), and the factors before it (density scaling only).
    pub(super) mass_target: (f64, Vec<f64>),
    /// Energy put in and dissipated so far.
    pub(super) dissipation: Dissipation,
    /// Last step's first-side sums of each particle's pairs, [force N,
    /// torque N·m] (the second sides are in `contacts.out`).
    pub(super) first_side: Vec<[Vec3; 2]>,
    /// Last step's wall force on each particle, N.
    pub(super) wall_force_n: Vec<Vec3>,
}

impl DemState {
    /// Uniform ice fraction of the water particles ∈ [0,1].
    pub fn ice_fraction(&self) -> f64 {
        self.bond_state.ice_fraction
    }

    /// Change only the strain rate the strengths take: the strengths of the
    /// table follow at the next step; stiffness, geometry and the Verlet
    /// list stay (strength is read each step, so no rebuild is needed).
    pub fn set_strain_rate(&mut self, rate_per_s: f64) {
        self.bond_state.strain_rate_per_s = rate_per_s;
        let t = PairTable::new(&self.material, &self.bond_state);
        for (now, new) in self.table.pairs.iter_mut().zip(t.pairs) {
            now.tensile_pa = new.tensile_pa;
            now.cohesion_pa = new.cohesion_pa;
        }
    }

    /// All energy terms now (deterministic sums).
    pub fn energy(&self) -> EnergyReport {
        let p = &self.particles;
        let ms = &self.mass_factor;
        let kinetic_j = par::det_sum(p.len(), |i| {
            0.5 * p.mass_kg[i] * ms[i] * p.velocity_m_per_s[i].norm2()
        });
        let rotational_j = par::det_sum(p.len(), |i| {
            0.5 * p.inertia(i) * ms[i] * p.angular_velocity_rad_per_s[i].norm2()
        });
        let mut wall_j = 0.0;
        for w in &self.walls {
            for &i in &w.candidates {
                let i = i as usize;
                let (g, _) = w.gap(p.position_m[i], p.radius_m[i]);
                if g < 0.0 {
                    wall_j += 0.5 * w.stiffness(p.radius_m[i]) * g * g;
                }
            }
        }
        EnergyReport {
            kinetic_j,
            rotational_j,
            contact_j: self.contacts.strain_energy(p, &self.table),
            bond_j: self.bonds.strain_energy(),
            wall_j,
        }
    }

    /// Book the bonds `broken` of this step as cracks.
    pub(super) fn record_cracks(&mut self, broken: &[u32]) {
        let p = &self.particles;
        for &k in broken {
            let r = &self.bonds.records[k as usize];
            let (i, j) = (r.ends[0] as usize, r.ends[1] as usize);
            let d = p.position_m[j] - p.position_m[i];
            let dist = d.norm().max(1e-300);
            let n = d * (1.0 / dist);
            let gap = dist - p.radius_m[i] - p.radius_m[j];
            self.cracks.push(Crack {
                step: self.step,
                time_s: self.time_s,
                position_m: p.position_m[i] + n * (p.radius_m[i] + 0.5 * gap),
                normal: n,
                status: r.status,
                kind: PairKind::of(p.phase[i], p.phase[j]),
            });
        }
    }

    /// Cumulative energy put in and dissipated since the solver was built
    /// (see [`dissipation`] for the definitions and the balance).
    pub fn dissipation(&self) -> Dissipation {
        self.dissipation
    }

    /// Every value a step writes, as the bits of its numbers in a fixed
    /// order: the particles' positions, velocities and angular velocities,
    /// each Verlet pair's held contact forces and second-side output, each
    /// bond's forces, moments and status, the friction and broken-bond
    /// losses, the simulated time and the step count. Two solvers with equal
    /// words are in the same state to the bit (the benchmark's digest and
    /// the kernels' tests compare them).
    pub fn state_words(&self) -> Vec<u64> {
        let v3 = |v: &Vec3| [v.x, v.y, v.z].map(f64::to_bits);
        let p = &self.particles;
        let mut words: Vec<u64> = [
            &p.position_m,
            &p.velocity_m_per_s,
            &p.angular_velocity_rad_per_s,
        ]
        .iter()
        .flat_map(|a| a.iter().flat_map(v3))
        .collect();
        let c = &self.contacts;
        words.extend(c.shear_n.iter().flat_map(v3));
        words.extend(c.normal_n.iter().map(|f| f.to_bits()));
        words.extend(
            c.out
                .iter()
                .flat_map(|o| v3(&o.force()).into_iter().chain(v3(&o.torque()))),
        );
        for r in &self.bonds.records {
            words.extend([r.normal_force_n, r.twist_moment_n_m].map(f64::to_bits));
            words.extend(
                v3(&r.shear_force_n)
                    .into_iter()
                    .chain(v3(&r.bending_moment_n_m)),
            );
            words.push(r.status as u64);
        }
        words.push(self.dissipation.friction_j.to_bits());
        words.push(self.dissipation.broken_bond_j.to_bits());
        words.push(self.time_s.to_bits());
        words.push(self.step);
        words
    }

    /// Recompute contact stiffnesses from the current radii (after changing
    /// radii directly, as the packing's radius expansion does).
    pub fn refresh_contact_coefficients(&mut self) {
        self.contacts
            .refresh_coefficients(&self.particles, &self.table);
    }

    /// Number of Verlet pairs in touch (normal force > 0).
    pub fn contact_count(&self) -> usize {
        self.contacts.normal_n.iter().filter(|f| **f > 0.0).count()
    }

    /// Bond records (persistent state).
    pub fn bond_records(&self) -> &[BondRecord] {
        &self.bonds.records
    }
}
