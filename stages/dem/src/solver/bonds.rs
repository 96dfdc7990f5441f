//! Bonds phase: the linear parallel bond of Potyondy & Cundall (2004),
//! Int. J. Rock Mech. Min. Sci. 41, 1329-1364, eqs. (7)-(12) and PFC5's
//! `linearpbond`.
//!
//! Geometry: R̄ = λ̄·min(R1,R2), Ā = π·R̄², Ī = π·R̄⁴/4, J̄ = π·R̄⁴/2, L̄ = R1+R2;
//! stiffness per area k̄_n = Ē_c/L̄, k̄_s = k̄_n/κ̄.
//! Increments each step (tension positive, n from first to second particle):
//!   ΔF̄_n = k̄_n·Ā·Δu_n,  ΔF̄_s = −k̄_s·Ā·Δu_s,
//!   ΔM̄_t = −k̄_s·J̄·Δθ_n (twist),  ΔM̄_b = −k̄_n·Ī·Δθ_s (bending),
//! with Δu the relative displacement of the contact point and Δθ = (ω2−ω1)·Δt.
//! Strength: σ̄ = F̄_n/Ā + β̄·|M̄_b|·R̄/Ī ≥ σ̄_c breaks in tension; otherwise
//! τ̄ = |F̄_s|/Ā + β̄·|M̄_t|·R̄/J̄ ≥ τ̄_c = c̄ − (F̄_n/Ā)·tan φ̄ breaks in shear.
//! A broken bond carries nothing; the linear contact of the pair remains.

use super::contacts::{rotate_into_plane, PairGeometry, PairOut};
use super::par::{det_sum, Adjacency, STEP_CHUNK};
use crate::material::PairTable;
use crate::particles::{PairKind, ParticleSet};
use crate::vec3::Vec3;
use rayon::prelude::*;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Status of a bond.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BondStatus {
    /// Carrying load.
    Intact,
    /// Broken in tension.
    BrokenTensile,
    /// Broken in shear.
    BrokenShear,
}

/// The persistent state of one bond (what an artifact stores).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[repr(C)]
pub struct BondRecord {
    /// The two particle indices, first < second.
    pub ends: [u32; 2],
    /// Bond normal force F̄_n, N (tension positive).
    pub normal_force_n: f64,
    /// Bond shear force on the second particle, N.
    pub shear_force_n: Vec3,
    /// Twisting moment on the second particle, N·m (along the bond axis).
    pub twist_moment_n_m: f64,
    /// Bending moment on the second particle, N·m.
    pub bending_moment_n_m: Vec3,
    /// Status.
    pub status: BondStatus,
}

impl BondRecord {
    /// A fresh, unloaded bond.
    pub fn new(i: u32, j: u32) -> Self {
        let (a, b) = if i < j { (i, j) } else { (j, i) };
        BondRecord {
            ends: [a, b],
            normal_force_n: 0.0,
            shear_force_n: Vec3::ZERO,
            twist_moment_n_m: 0.0,
            bending_moment_n_m: Vec3::ZERO,
            status: BondStatus::Intact,
        }
    }
}

/// Geometry and stiffness of a bond (derived, not stored in artifacts),
/// kept compact (the products the force loop needs) for memory traffic:
/// eight f64, one 64-byte cache line. The strengths are per pair type
/// ([`BondStrength`], looked up by [`BondSet::kind`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[repr(align(64))]
pub struct BondGeometry {
    /// R̄, m.
    pub radius_m: f64,
    /// Axial stiffness k̄_n·Ā, N/m.
    pub kn_area: f64,
    /// Shear stiffness k̄_s·Ā, N/m.
    pub ks_area: f64,
    /// Bending stiffness k̄_n·Ī, N·m/rad.
    pub kn_inertia: f64,
    /// Twisting stiffness k̄_s·J̄, N·m/rad.
    pub ks_polar: f64,
    /// 1/Ā, 1/m².
    pub inv_area: f64,
    /// R̄/Ī, 1/m³.
    pub r_over_i: f64,
    /// R̄/J̄, 1/m³.
    pub r_over_j: f64,
}

/// Strength of the bonds of one pair type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BondStrength {
    /// σ̄_c, Pa.
    pub tensile_pa: f64,
    /// c̄, Pa.
    pub cohesion_pa: f64,
    /// tan φ̄.
    pub tan_phi: f64,
}

impl BondStrength {
    /// No strength limit (for lanes and bonds without a pair type).
    pub const UNLIMITED: BondStrength = BondStrength {
        tensile_pa: f64::INFINITY,
        cohesion_pa: f64::INFINITY,
        tan_phi: 0.0,
    };

    /// The strengths of the three pair types of `table`, by [`PairKind::index`].
    pub fn of_table(table: &PairTable) -> [BondStrength; 3] {
        table.pairs.map(|pk| BondStrength {
            tensile_pa: pk.tensile_pa,
            cohesion_pa: pk.cohesion_pa,
            tan_phi: pk.tan_phi,
        })
    }
}

impl BondGeometry {
    /// Geometry from the reference radii and the pair table.
    pub fn new(r1: f64, r2: f64, modulus_pa: f64, shear_fraction: f64, lambda: f64) -> Self {
        let [rb, kn] = Self::radius_and_stiffness(r1, r2, modulus_pa, lambda);
        Self::from_parts(rb, kn, shear_fraction)
    }

    /// [R̄ = λ·min(R1, R2), m; k̄_n = Ē/(R1 + R2), Pa/m] of a bond between
    /// particles of radii `r1`, `r2`, m.
    pub fn radius_and_stiffness(r1: f64, r2: f64, modulus_pa: f64, lambda: f64) -> [f64; 2] {
        [lambda * r1.min(r2), modulus_pa / (r1 + r2)]
    }

    /// Geometry from the bond radius R̄ `rb`, m, the normal stiffness k̄_n
    /// `kn`, Pa/m, and k̄_s/k̄_n (the packet kernel derives it the same way
    /// from [`BondSet::stiffness`]).
    pub fn from_parts(rb: f64, kn: f64, shear_fraction: f64) -> Self {
        let ks = kn * shear_fraction;
        let area = PI * rb * rb;
        let inertia = PI * rb.powi(4) / 4.0;
        let polar = PI * rb.powi(4) / 2.0;
        BondGeometry {
            radius_m: rb,
            kn_area: kn * area,
            ks_area: ks * area,
            kn_inertia: kn * inertia,
            ks_polar: ks * polar,
            inv_area: 1.0 / area,
            r_over_i: rb / inertia,
            r_over_j: rb / polar,
        }
    }

    /// Ā = π·R̄², m².
    pub fn area_m2(&self) -> f64 {
        PI * self.radius_m * self.radius_m
    }

    /// Ī = π·R̄⁴/4, m⁴.
    pub fn inertia_m4(&self) -> f64 {
        PI * self.radius_m.powi(4) / 4.0
    }

    /// J̄ = π·R̄⁴/2, m⁴.
    pub fn polar_m4(&self) -> f64 {
        PI * self.radius_m.powi(4) / 2.0
    }

    /// k̄_n, Pa/m.
    pub fn kn_pa_per_m(&self) -> f64 {
        self.kn_area * self.inv_area
    }

    /// k̄_s, Pa/m.
    pub fn ks_pa_per_m(&self) -> f64 {
        self.ks_area * self.inv_area
    }
}

/// All bonds: records, derived geometry, per-step output.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct BondSet {
    /// Persistent state.
    pub records: Vec<BondRecord>,
    /// Derived geometry (same order).
    pub geometry: Vec<BondGeometry>,
    /// Pair type of each bond ([`PairKind::index`], same order).
    pub kind: Vec<u8>,
    /// [R̄ (m), k̄_n (Pa/m)] of each bond from the last refresh (same order):
    /// with [`BondSet::shear_fraction`] they give the whole geometry
    /// ([`BondGeometry::from_parts`]), 16 B a bond instead of 64, which the
    /// packet kernel reads instead of `geometry`.
    pub stiffness: Vec<[f64; 2]>,
    /// k̄_s/k̄_n per pair type at the last refresh.
    pub shear_fraction: [f64; 3],
    /// Last step's output.
    pub out: Vec<PairOut>,
    /// Per-particle adjacency.
    pub adjacency: Adjacency,
    /// Set by `compute` for bonds that broke in the last step.
    pub broke_now: Vec<bool>,
    /// Strain energy of the bonds that broke in the last `compute`, J
    /// (see [`super::dissipation`]).
    pub broken_energy_j: f64,
}

impl BondSet {
    /// Build from records (sorted by ends) for `p`.
    pub fn new(records: Vec<BondRecord>, p: &ParticleSet, table: &PairTable) -> Self {
        let mut records = records;
        records.sort_by_key(|r| r.ends);
        let ends: Vec<[u32; 2]> = records.iter().map(|r| r.ends).collect();
        let n = records.len();
        let mut s = BondSet {
            records,
            geometry: vec![BondGeometry::default(); n],
            kind: vec![0; n],
            stiffness: vec![[0.0; 2]; n],
            shear_fraction: [0.0; 3],
            out: vec![PairOut::default(); n],
            adjacency: Adjacency::build(p.len(), &ends),
            broke_now: vec![false; n],
            broken_energy_j: 0.0,
        };
        s.refresh_geometry(p, table);
        s
    }

    /// Recompute geometry and stiffness (after a material change).
    pub fn refresh_geometry(&mut self, p: &ParticleSet, table: &PairTable) {
        self.shear_fraction = table.pairs.map(|pk| pk.bond_shear_fraction);
        for (((g, kind), st), r) in self
            .geometry
            .iter_mut()
            .zip(&mut self.kind)
            .zip(&mut self.stiffness)
            .zip(&self.records)
        {
            let (i, j) = (r.ends[0] as usize, r.ends[1] as usize);
            let k = PairKind::of(p.phase[i], p.phase[j]).index();
            *kind = k as u8;
            let pk = &table.pairs[k];
            *st = BondGeometry::radius_and_stiffness(
                p.reference_radius_m[i],
                p.reference_radius_m[j],
                pk.bond_modulus_pa,
                pk.radius_multiplier,
            );
            *g = BondGeometry::from_parts(st[0], st[1], self.shear_fraction[k]);
        }
    }

    /// True when the pair `[i, j]` (i < j) has an intact bond.
    pub fn is_bonded(&self, pair: [u32; 2]) -> bool {
        match self.records.binary_search_by_key(&pair, |r| r.ends) {
            Ok(k) => self.records[k].status == BondStatus::Intact,
            Err(_) => false,
        }
    }

    /// Number of intact bonds.
    pub fn intact(&self) -> usize {
        self.records
            .iter()
            .filter(|r| r.status == BondStatus::Intact)
            .count()
    }

    /// Advance every intact bond by one step `dt_s`; returns whether any broke
    /// and sets `broken_energy_j` to the strain energy of the bonds that broke
    /// (see [`super::dissipation`]), summed over fixed chunks in order.
    pub fn compute(&mut self, p: &ParticleSet, table: &PairTable, dt_s: f64) -> bool {
        let beta = table.moment_contribution;
        let strength = BondStrength::of_table(table);
        let parts: Vec<(bool, f64)> = self
            .records
            .par_chunks_mut(STEP_CHUNK)
            .zip(self.out.par_chunks_mut(STEP_CHUNK))
            .zip(self.geometry.par_chunks(STEP_CHUNK))
            .zip(self.kind.par_chunks(STEP_CHUNK))
            .zip(self.broke_now.par_chunks_mut(STEP_CHUNK))
            .map(|((((rec, out), g), kind), broke)| {
                let mut any = false;
                let mut energy = 0.0;
                for ((((rec, out), g), kind), broke) in rec
                    .iter_mut()
                    .zip(out.iter_mut())
                    .zip(g.iter())
                    .zip(kind.iter())
                    .zip(broke.iter_mut())
                {
                    *broke = false;
                    if rec.status != BondStatus::Intact {
                        continue;
                    }
                    let g = (g, &strength[*kind as usize]);
                    if let Some(e) = bond_force(p, beta, dt_s, rec, out, g) {
                        *broke = true;
                        any = true;
                        energy += e;
                    }
                }
                (any, energy)
            })
            .collect();
        let (any, energy) = parts
            .iter()
            .fold((false, 0.0), |(a, e), (b, f)| (a || *b, e + f));
        self.broken_energy_j = energy;
        any
    }

    /// Elastic energy of the intact bonds, J:
    /// Σ F̄_n²/(2k̄_nĀ) + |F̄_s|²/(2k̄_sĀ) + M̄_t²/(2k̄_sJ̄) + |M̄_b|²/(2k̄_nĪ).
    pub fn strain_energy(&self) -> f64 {
        det_sum(self.records.len(), |k| {
            let r = &self.records[k];
            if r.status != BondStatus::Intact {
                return 0.0;
            }
            let g = &self.geometry[k];
            0.5 * (r.normal_force_n * r.normal_force_n / g.kn_area
                + r.shear_force_n.norm2() / g.ks_area
                + r.twist_moment_n_m * r.twist_moment_n_m / g.ks_polar
                + r.bending_moment_n_m.norm2() / g.kn_inertia)
        })
    }
}

/// Advance one intact bond; on breaking, set its status, zero its output and
/// return its strain energy at breaking (see [`bond_part`]), J.
#[inline]
fn bond_force(
    p: &ParticleSet,
    beta: f64,
    dt_s: f64,
    rec: &mut BondRecord,
    out: &mut PairOut,
    (g, strength): (&BondGeometry, &BondStrength),
) -> Option<f64> {
    let (i, j) = (rec.ends[0] as usize, rec.ends[1] as usize);
    let d = p.position_m[j] - p.position_m[i];
    let pg = PairGeometry::new(&super::contacts::Kin::new(p), i, j, d, d.norm2());
    let dth = (p.angular_velocity_rad_per_s[j] - p.angular_velocity_rad_per_s[i]) * dt_s;
    match bond_part(rec, (g, strength), beta, &pg, dth, dt_s) {
        BondPart::Broke(e) => {
            *out = PairOut::default();
            Some(e)
        }
        BondPart::Carries(f, m) => {
            *out = pg.output(f, m);
            None
        }
    }
}

/// What one bond increment gave.
pub(crate) enum BondPart {
    /// Intact: force on the second particle, N, and moment on it, N·m.
    Carries(Vec3, Vec3),
    /// Broke in this step (status set): strain energy at breaking, J.
    Broke(f64),
}

/// Advance the intact bond `rec` by one step with pair kinematics `pg` and
/// relative rotation increment `dth` = (ω2 − ω1)·Δt; set its status when it
/// breaks. The energy at breaking is the bilinear mean of the spring state
/// before and after the increment, Σ_c F_c⁻·F_c⁺/(2·k_c) (see
/// [`super::dissipation`]).
#[inline(always)]
pub(crate) fn bond_part(
    rec: &mut BondRecord,
    (g, strength): (&BondGeometry, &BondStrength),
    beta: f64,
    pg: &PairGeometry,
    dth: Vec3,
    dt_s: f64,
) -> BondPart {
    let n = pg.n;
    let dth_n = dth.dot(n);
    let dth_s = dth - n * dth_n;
    let fn_old = rec.normal_force_n;
    let fs_old = rotate_into_plane(rec.shear_force_n, n);
    let mt_old = rec.twist_moment_n_m;
    let mb_old = rotate_into_plane(rec.bending_moment_n_m, n);
    let fn_new = fn_old + g.kn_area * pg.vn * dt_s;
    let fs_new = fs_old - pg.vs * (g.ks_area * dt_s);
    let mt_new = mt_old - g.ks_polar * dth_n;
    let mb_new = mb_old - dth_s * g.kn_inertia;
    rec.normal_force_n = fn_new;
    rec.shear_force_n = fs_new;
    rec.twist_moment_n_m = mt_new;
    rec.bending_moment_n_m = mb_new;
    let sigma_n = fn_new * g.inv_area;
    // σ̄ = σ̄_n + β̄·|M̄_b|·R̄/Ī ≥ σ̄_c and τ̄ = |F̄_s|/Ā + β̄·|M̄_t|·R̄/J̄ ≥ τ̄_c, each
    // tested as "the norm term reaches the rest" on squares (no square root).
    let a = strength.tensile_pa - sigma_n;
    let bm = beta * g.r_over_i;
    let tensile = a <= 0.0 || bm * bm * mb_new.norm2() >= a * a;
    let b = strength.cohesion_pa - sigma_n * strength.tan_phi - beta * mt_new.abs() * g.r_over_j;
    let shear = b <= 0.0 || g.inv_area * g.inv_area * fs_new.norm2() >= b * b;
    let status = if tensile {
        BondStatus::BrokenTensile
    } else if shear {
        BondStatus::BrokenShear
    } else {
        // Force on the second particle: the tensile normal force pulls it back.
        return BondPart::Carries(n * -fn_new + fs_new, n * mt_new + mb_new);
    };
    rec.status = status;
    BondPart::Broke(break_energy(
        g,
        [fn_old, mt_old, fn_new, mt_new],
        [fs_old, mb_old, fs_new, mb_new],
    ))
}

/// Strain energy of a bond at breaking, J: the bilinear mean of the spring
/// state before and after the increment, with scalars `[F̄_n⁻, M̄_t⁻, F̄_n⁺,
/// M̄_t⁺]` and vectors `[F̄_s⁻, M̄_b⁻, F̄_s⁺, M̄_b⁺]` (shared by the scalar and
/// the packet kernel, so both give the same bits).
#[inline(always)]
pub(crate) fn break_energy(g: &BondGeometry, s: [f64; 4], v: [Vec3; 4]) -> f64 {
    let [fn_old, mt_old, fn_new, mt_new] = s;
    let [fs_old, mb_old, fs_new, mb_new] = v;
    0.5 * (fn_old * fn_new / g.kn_area
        + fs_old.dot(fs_new) / g.ks_area
        + mt_old * mt_new / g.ks_polar
        + mb_old.dot(mb_new) / g.kn_inertia)
}
