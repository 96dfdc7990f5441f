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
    let p = &s.particles;
    let c = &s.contacts;
    // The fused pair outputs hold contact plus bond force of each pair.
    let sum = det_sum(c.pairs.len(), |k| {
        let [i, j] = c.pairs[k];
        let l = p.position_m[j as usize] - p.position_m[i as usize];
        c.out[k].force_n.dot(l)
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
    let c = &s.contacts;
    let b = &s.bonds;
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
    let p = &s.particles;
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
    let pairs = s
        .contacts
        .pairs
        .iter()
        .zip(&s.contacts.out)
        .map(|(e, o)| (*e, o.force_n));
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
