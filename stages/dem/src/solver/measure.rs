//! Measures of the assembly: mean stress from the contact and bond forces,
//! unbalanced-force ratio, and a relaxation loop to static equilibrium.

use super::bonds::BondStatus;
use super::par::det_sum;
use super::Solver;
use crate::error::DemError;

/// Mean stress in volume `v_m3`, Pa, compression positive, from the
/// Love–Weber average σ_ij = (1/V)·Σ_c f_i·l_j: its trace over 3 is
/// p = (1/3V)·Σ_c F_c·l_c, with F_c the pair force on the second particle and
/// l_c the branch vector from first to second (bond tension counts negative).
pub fn mean_stress_pa(s: &Solver, v_m3: f64) -> f64 {
    let p = &s.state.particles;
    let c = &s.state.contacts;
    // The fused pair outputs hold contact plus bond force of each pair.
    let sum = det_sum(c.pairs.len(), |k| {
        let [i, j] = c.pairs[k];
        let l = p.position_m[j as usize] - p.position_m[i as usize];
        c.out[k].force().dot(l)
    });
    sum / (3.0 * v_m3)
}

/// Unbalanced-force ratio: mean |resultant force| over mean |pair force|
/// (PFC's "mean force ratio"), with contacts and intact bonds counted as
/// separate force carriers; 0 for an assembly without forces. The shear
/// force of each lies in the contact plane, so |F| = √(F_n² + |F_s|²).
pub fn unbalanced_force_ratio(s: &Solver) -> f64 {
    let f = s.force();
    let n = f.len().max(1) as f64;
    let res = det_sum(f.len(), |i| f[i].norm()) / n;
    let c = &s.state.contacts;
    let b = &s.state.bonds;
    let m = c.pairs.len() + b.records.len();
    if m == 0 {
        return 0.0;
    }
    let pair = det_sum(c.pairs.len(), |k| {
        (c.normal_n[k] * c.normal_n[k] + c.shear_n[k].norm2()).sqrt()
    }) + det_sum(b.records.len(), |k| {
        let r = &b.records[k];
        if r.status != BondStatus::Intact {
            return 0.0;
        }
        (r.normal_force_n * r.normal_force_n + r.shear_force_n.norm2()).sqrt()
    });
    let active = c.normal_n.iter().filter(|x| **x > 0.0).count() + b.intact();
    if pair == 0.0 || active == 0 {
        return 0.0;
    }
    res / (pair / active as f64)
}

/// Step until the unbalanced-force ratio falls below `ratio` (checked every 50
/// steps) or `max_steps` pass; returns the steps taken.
pub fn relax(s: &mut Solver, ratio: f64, max_steps: u64) -> Result<u64, DemError> {
    let mut k = 0;
    while k < max_steps {
        s.step()?;
        k += 1;
        if k % 50 == 0 && unbalanced_force_ratio(s) < ratio {
            break;
        }
    }
    Ok(k)
}

/// Per-particle stress tensor (Love–Weber average over the particle's own
/// volume V_i = 4/3·π·R³): σ = −(1/V_i)·Σ_c (x_c − x_i) ⊗ f_c, compression
/// positive, components [xx, yy, zz, xy, yz, zx], Pa. Uses the last step's
/// contact and bond forces.
pub fn particle_stress_pa(s: &Solver) -> Vec<[f64; 6]> {
    let p = &s.state.particles;
    let mut out = vec![[0.0; 6]; p.len()];
    let mut add = |i: usize, arm: crate::vec3::Vec3, f: crate::vec3::Vec3| {
        let v = crate::particles::sphere_volume(p.radius_m[i]);
        let o = &mut out[i];
        o[0] -= arm.x * f.x / v;
        o[1] -= arm.y * f.y / v;
        o[2] -= arm.z * f.z / v;
        o[3] -= 0.5 * (arm.x * f.y + arm.y * f.x) / v;
        o[4] -= 0.5 * (arm.y * f.z + arm.z * f.y) / v;
        o[5] -= 0.5 * (arm.z * f.x + arm.x * f.z) / v;
    };
    // The fused pair outputs hold contact plus bond force of each pair.
    let c = &s.state.contacts;
    let pairs = c.pairs.iter().zip(&c.out).map(|(e, o)| (*e, o.force()));
    for ([i, j], f) in pairs {
        if f == crate::vec3::Vec3::ZERO {
            continue;
        }
        let (i, j) = (i as usize, j as usize);
        let d = p.position_m[j] - p.position_m[i];
        let dist = d.norm().max(1e-300);
        let n = d * (1.0 / dist);
        let gap = dist - p.radius_m[i] - p.radius_m[j];
        let xc = p.position_m[i] + n * (p.radius_m[i] + 0.5 * gap);
        add(i, xc - p.position_m[i], -f);
        add(j, xc - p.position_m[j], f);
    }
    out
}

/// Mean stress, Pa, that the current pairs would carry if every radius were
/// scaled by (1 + ε) with the centres held (an affine radius strain): each
/// Verlet pair in the linear law, F_n = k_n(ε)·max(0, (R_i + R_j)(1 + ε) − d)
/// with k_n(ε) = (1 + ε)·k_n (k_n ∝ R, `contacts::contact_normal_stiffness`),
/// and p = (1/3V)·Σ F_n·d (the Love–Weber trace of [`mean_stress_pa`] with
/// the normal forces only, as in a frictionless packing). Pairs beyond the
/// Verlet list (gaps over the skin) are not counted, so ε should stay below
/// skin / (R_i + R_j).
pub fn affine_mean_stress_pa(s: &Solver, v_m3: f64, eps: f64) -> f64 {
    let p = &s.state.particles;
    let c = &s.state.contacts;
    let sum = det_sum(c.pairs.len(), |k| {
        let [i, j] = c.pairs[k];
        let (i, j) = (i as usize, j as usize);
        let d = (p.position_m[j] - p.position_m[i]).norm();
        let reach = (p.radius_m[i] + p.radius_m[j]) * (1.0 + eps);
        if reach <= d {
            return 0.0;
        }
        let kind = crate::particles::PairKind::of(p.phase[i], p.phase[j]);
        let kn = super::contacts::contact_normal_stiffness(
            s.state.table.pairs[kind.index()].contact_modulus_pa,
            p.radius_m[i],
            p.radius_m[j],
        ) * (1.0 + eps);
        kn * (reach - d) * d
    });
    sum / (3.0 * v_m3)
}

/// The radius strain ε ∈ [lo, hi] at which [`affine_mean_stress_pa`] equals
/// `goal_pa` (bisection, 60 halvings; the function is non-decreasing in ε);
/// `lo` or `hi` when the goal lies outside their range.
pub fn affine_strain_for(s: &Solver, v_m3: f64, goal_pa: f64, lo: f64, hi: f64) -> f64 {
    let (mut a, mut b) = (lo, hi);
    if affine_mean_stress_pa(s, v_m3, b) <= goal_pa {
        return b;
    }
    if affine_mean_stress_pa(s, v_m3, a) >= goal_pa {
        return a;
    }
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        if affine_mean_stress_pa(s, v_m3, m) < goal_pa {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Outcome of [`settle_mean_stress`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settled {
    /// Mean stress averaged over the last window, Pa.
    pub mean_pa: f64,
    /// Mean of the window before it, Pa (NaN after a single window).
    pub previous_pa: f64,
    /// Steps taken.
    pub steps: u64,
    /// Whether two consecutive window means agreed within the band.
    pub settled: bool,
}

/// Step in windows of `window` steps, averaging the mean stress over each
/// (20 samples a window), until two consecutive window means differ by at
/// most `band_pa`, or a window mean lies farther than `far_pa` from
/// `target_pa` (no need to settle a state that will be corrected anyway), or
/// until `max_steps` would be passed. A time average over
/// a window of a few wave transits is the settling test of a packing whose
/// unbalanced-force ratio never falls (a frictionless assembly rattles: the
/// ratio stays near 0.3 while its mean stress is steady).
pub fn settle_mean_stress(
    s: &mut Solver,
    v_m3: f64,
    window: u64,
    target_pa: f64,
    band_pa: f64,
    far_pa: f64,
    max_steps: u64,
) -> Result<Settled, DemError> {
    let window = window.max(20);
    let every = window / 20;
    let mut prev = f64::NAN;
    let mut k = 0;
    loop {
        let (mut sum, mut n) = (0.0, 0u32);
        for i in 0..window {
            s.step()?;
            if (i + 1) % every == 0 {
                sum += mean_stress_pa(s, v_m3);
                n += 1;
            }
        }
        k += window;
        let mean = sum / f64::from(n.max(1));
        let settled = (mean - prev).abs() <= band_pa;
        if settled || (mean - target_pa).abs() > far_pa || k + window > max_steps {
            return Ok(Settled {
                mean_pa: mean,
                previous_pa: prev,
                steps: k,
                settled,
            });
        }
        prev = mean;
    }
}
