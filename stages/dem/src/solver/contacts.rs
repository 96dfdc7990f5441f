//! Contacts phase: the linear contact model on every Verlet pair, one force
//! record per pair (computed in parallel, no shared writes).
//!
//! Linear model (PFC5 `linear`, deformability form): k_n = E_c·π·r̄²/(R1+R2)
//! with r̄ = min(R1,R2), k_s = k_n/κ. Normal force F_n = k_n·δ for overlap
//! δ = R1 + R2 − d > 0 (no tension). Shear force incremental,
//! F_s ← F_s − k_s·Δu_s, rotated into the current contact plane each step,
//! and capped by Coulomb friction |F_s| ≤ μ·F_n.

use super::par::Adjacency;
use super::side_out::SideOut;
use crate::material::PairTable;
use crate::particles::{PairKind, ParticleSet};
use crate::vec3::Vec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Force and torques one pair exerts: `force_n` on the second particle (its
/// negative on the first), `torque_first`, `torque_second`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PairOut {
    /// Force on the second particle, N (the first gets −force).
    pub force_n: Vec3,
    /// Torque on the first particle, N·m.
    pub torque_first: Vec3,
    /// Torque on the second particle, N·m.
    pub torque_second: Vec3,
}

/// Contact state on the Verlet pairs.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ContactSet {
    /// Pairs `[i, j]`, sorted (the Verlet list merged with the intact bonds).
    pub pairs: Vec<[u32; 2]>,
    /// Shear force history on the second particle, N.
    pub shear_n: Vec<Vec3>,
    /// Normal force magnitude of the last step, N (0 when not touching).
    pub normal_n: Vec<f64>,
    /// Per-pair second-side output of the last step: the contact force plus,
    /// on a bonded pair, the parallel-bond force, and the torque on the
    /// second particle (the solver's fused pass, [`super::pairs`]).
    pub out: Vec<SideOut>,
    /// Per-particle adjacency into `pairs`.
    pub adjacency: Adjacency,
    /// Per pair k_n, N/m, from the radii and pair table of the last refresh
    /// (every Verlet rebuild, ice change or growth).
    pub normal_stiffness_n_per_m: Vec<f64>,
    /// Pair type of each pair ([`PairKind::index`]).
    pub kind: Vec<u8>,
    /// Per pair type [k_s/k_n, μ] of the last refresh.
    pub kind_factors: [[f64; 2]; 3],
}

/// The contact coefficients [k_n (N/m), k_s (N/m), μ] of the pairs, from
/// k_n per pair and the per-type factors (k_s = k_n·(k_s/k_n), the product
/// the refresh used to store), so 9 bytes a pair are read, not 24.
#[derive(Debug, Clone, Copy)]
pub struct Coefficients<'a> {
    /// k_n per pair, N/m.
    pub kn: &'a [f64],
    /// Pair type per pair.
    pub kind: &'a [u8],
    /// [k_s/k_n, μ] per pair type.
    pub factors: [[f64; 2]; 3],
}

impl<'a> Coefficients<'a> {
    /// The pairs `a..b`.
    #[inline(always)]
    pub fn slice(&self, a: usize, b: usize) -> Self {
        Coefficients {
            kn: &self.kn[a..b],
            kind: &self.kind[a..b],
            factors: self.factors,
        }
    }

    /// [k_n, k_s, μ] of pair `k`.
    #[inline(always)]
    pub fn get(&self, k: usize) -> [f64; 3] {
        let kn = self.kn[k];
        let [shear_fraction, mu] = self.factors[self.kind[k] as usize];
        [kn, kn * shear_fraction, mu]
    }
}

/// Linear contact normal stiffness k_n = E_c·π·min(R1,R2)²/(R1+R2), N/m.
#[inline]
pub fn contact_normal_stiffness(e_pa: f64, r1: f64, r2: f64) -> f64 {
    let rb = r1.min(r2);
    e_pa * std::f64::consts::PI * rb * rb / (r1 + r2)
}

/// Remove from `v` its component along unit `n`, keeping |v| (rotation of a
/// shear vector into a new contact plane; PFC does the same each cycle).
///
/// NOTE: with d = v·n and x = d²/|v|², the rescale √(1/(1−x)) is taken as
/// 1 + x/2 + 3x²/8 when x < 1e-3 (error below 1e-9 relative; per-step
/// rotations give x ~ 1e-10), which saves a square root and a division in the
/// hottest loops.
#[inline]
pub fn rotate_into_plane(v: Vec3, n: Vec3) -> Vec3 {
    let m2 = v.norm2();
    if m2 == 0.0 {
        return v;
    }
    let d = v.dot(n);
    let p = v - n * d;
    let x = d * d / m2;
    if x < 1e-3 {
        return p * (1.0 + x * (0.5 + 0.375 * x));
    }
    let p2 = p.norm2();
    if p2 == 0.0 {
        return Vec3::ZERO;
    }
    p * (m2 / p2).sqrt()
}

impl ContactSet {
    /// Take a new pair list, carrying the shear history of pairs present in both.
    pub fn set_pairs(&mut self, n_particles: usize, pairs: Vec<[u32; 2]>) {
        let mut shear = vec![Vec3::ZERO; pairs.len()];
        let mut k = 0;
        for (m, p) in pairs.iter().enumerate() {
            while k < self.pairs.len() && self.pairs[k] < *p {
                k += 1;
            }
            if k < self.pairs.len() && self.pairs[k] == *p {
                shear[m] = self.shear_n[k];
            }
        }
        self.adjacency = Adjacency::build(n_particles, &pairs);
        self.normal_n = vec![0.0; pairs.len()];
        self.out = vec![SideOut::default(); pairs.len()];
        self.shear_n = shear;
        self.pairs = pairs;
    }

    /// Recompute k_n, k_s and μ of every pair from the current radii.
    pub fn refresh_coefficients(&mut self, p: &ParticleSet, table: &PairTable) {
        self.kind = self
            .pairs
            .par_iter()
            .with_min_len(4096)
            .map(|&[i, j]| PairKind::of(p.phase[i as usize], p.phase[j as usize]).index() as u8)
            .collect();
        self.normal_stiffness_n_per_m = self
            .pairs
            .par_iter()
            .zip(&self.kind)
            .with_min_len(4096)
            .map(|(&[i, j], &k)| {
                let (i, j) = (i as usize, j as usize);
                let pk = &table.pairs[k as usize];
                contact_normal_stiffness(pk.contact_modulus_pa, p.radius_m[i], p.radius_m[j])
            })
            .collect();
        self.kind_factors = table
            .pairs
            .map(|pk| [pk.contact_shear_fraction, pk.friction]);
    }

    /// The coefficients of the last refresh.
    pub fn coefficients(&self) -> Coefficients<'_> {
        Coefficients {
            kn: &self.normal_stiffness_n_per_m,
            kind: &self.kind,
            factors: self.kind_factors,
        }
    }

    /// Elastic energy stored in the contacts, J: Σ k_n·δ²/2 + |F_s|²/(2·k_s).
    pub fn strain_energy(&self, p: &ParticleSet, table: &PairTable) -> f64 {
        super::par::det_sum(self.pairs.len(), |k| {
            let [i, j] = self.pairs[k];
            let (i, j) = (i as usize, j as usize);
            let (ri, rj) = (p.radius_m[i], p.radius_m[j]);
            let overlap = ri + rj - (p.position_m[j] - p.position_m[i]).norm();
            if overlap <= 0.0 {
                return 0.0;
            }
            let pk = &table.pairs[PairKind::of(p.phase[i], p.phase[j]).index()];
            let kn = contact_normal_stiffness(pk.contact_modulus_pa, ri, rj);
            let ks = kn * pk.contact_shear_fraction;
            0.5 * kn * overlap * overlap + 0.5 * self.shear_n[k].norm2() / ks
        })
    }
}

/// The contact part of a touching pair with geometry `g`: updates the shear
/// history `shear` and the normal force `fnorm`, returns the contact force on
/// the second particle and adds the friction loss of the step (see
/// [`super::dissipation`]) to `loss`.
#[inline(always)]
pub(crate) fn contact_part(
    g: &PairGeometry,
    coef: &[f64; 3],
    dt_s: f64,
    shear: &mut Vec3,
    fnorm: &mut f64,
    loss: &mut f64,
) -> Vec3 {
    let [kn, ks, mu] = *coef;
    let fn_ = kn * -g.gap;
    let f_rot = rotate_into_plane(*shear, g.n);
    let mut fs = f_rot - g.vs * (ks * dt_s);
    let cap = mu * fn_;
    let m2 = fs.norm2();
    if m2 > cap * cap {
        let m = m2.sqrt();
        let fc = if m > 0.0 { fs * (cap / m) } else { Vec3::ZERO };
        if ks > 0.0 {
            *loss += slide_loss(f_rot, fc, fs, ks);
        }
        fs = fc;
    }
    *shear = fs;
    *fnorm = fn_;
    g.n * fn_ + fs
}

/// Friction loss of a slip from the rotated force `f_rot` through the trial
/// force `trial` to the capped force `cap`, J: D = (F_rot + F_cap)·(F_trial −
/// F_cap)/(2·k_s) (mean force × slip; shared by the scalar and the packet kernel).
#[inline(always)]
pub(crate) fn slide_loss(f_rot: Vec3, cap: Vec3, trial: Vec3, ks: f64) -> f64 {
    (f_rot + cap).dot(trial - cap) / (2.0 * ks)
}

/// Energy of a dropped shear spring holding `shear` at stiffness `ks`, J.
#[inline(always)]
pub(crate) fn open_loss(shear: Vec3, ks: f64) -> f64 {
    0.5 * shear.norm2() / ks
}

/// A contact that is not touching: drop its shear spring (its energy is
/// booked as friction into `loss`) and zero its normal force.
#[inline(always)]
pub(crate) fn contact_open(coef: &[f64; 3], shear: &mut Vec3, fnorm: &mut f64, loss: &mut f64) {
    if *shear != Vec3::ZERO && coef[1] > 0.0 {
        *loss += open_loss(*shear, coef[1]);
    }
    *shear = Vec3::ZERO;
    *fnorm = 0.0;
}

/// Kinematics of a pair `[i, j]` at the current state: unit normal from the
/// first to the second particle, surface gap, contact-point arm lengths
/// (from each centre to the mid-gap point: a_i = l_i·n, a_j = −l_j·n),
/// relative velocity of the contact points (second minus first) and its
/// normal and tangential parts.
///
/// With the arms along n, v_rel = v_j − v_i − (l_j·ω_j + l_i·ω_i) × n and
/// the pair torques are −l_i·(n × F) − M and −l_j·(n × F) + M (one cross
/// product each instead of two).
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairGeometry {
    /// Unit normal (0, 0, 1 when the centres coincide).
    pub n: Vec3,
    /// Surface gap d − R1 − R2, m (negative = overlap).
    pub gap: f64,
    /// Arm length of the first particle l_i = R_i + gap/2, m.
    pub li: f64,
    /// Arm length of the second particle l_j = R_j + gap/2, m.
    pub lj: f64,
    /// Normal relative velocity, m/s.
    pub vn: f64,
    /// Tangential relative velocity, m/s.
    pub vs: Vec3,
}

/// The particle arrays the pair laws read, cut to one length, so that one
/// bounds check per particle index covers all of them.
#[derive(Clone, Copy)]
pub(crate) struct Kin<'a> {
    /// Positions, m.
    pub x: &'a [Vec3],
    /// Velocities, m/s.
    pub v: &'a [Vec3],
    /// Angular velocities, rad/s.
    pub w: &'a [Vec3],
    /// Radii, m.
    pub r: &'a [f64],
}

impl<'a> Kin<'a> {
    /// View of `p` (panics only if its arrays disagree in length, a bug).
    #[inline]
    pub fn new(p: &'a ParticleSet) -> Self {
        let n = p.len();
        Kin {
            x: &p.position_m[..n],
            v: &p.velocity_m_per_s[..n],
            w: &p.angular_velocity_rad_per_s[..n],
            r: &p.radius_m[..n],
        }
    }
}

impl PairGeometry {
    /// Geometry of `[i, j]` with centre offset `d` (of squared length `d2`).
    #[inline(always)]
    pub fn new(p: &Kin, i: usize, j: usize, d: Vec3, d2: f64) -> Self {
        let dist = d2.sqrt();
        let n = if dist > 0.0 {
            d * (1.0 / dist)
        } else {
            Vec3::new(0.0, 0.0, 1.0)
        };
        let (ri, rj) = (p.r[i], p.r[j]);
        let gap = dist - ri - rj;
        let li = ri + 0.5 * gap;
        let lj = rj + 0.5 * gap;
        let w = p.w[j] * lj + p.w[i] * li;
        let vrel = p.v[j] - p.v[i] - w.cross(n);
        let vn = vrel.dot(n);
        PairGeometry {
            n,
            gap,
            li,
            lj,
            vn,
            vs: vrel - n * vn,
        }
    }

    /// Pair output for force `f` and moment `m` on the second particle.
    #[inline(always)]
    pub fn output(&self, f: Vec3, m: Vec3) -> PairOut {
        let c = self.n.cross(f);
        PairOut {
            force_n: f,
            torque_first: c * -self.li - m,
            torque_second: c * -self.lj + m,
        }
    }
}
