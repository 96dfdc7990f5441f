//! Bond installation and the packing report of `dem.pack`: bonds typed by
//! pair within a gap tolerance; porosity, coordination, floaters, overlaps.

use crate::material::MaterialParams;
use crate::particles::{sphere_volume, PairKind, ParticleSet, Phase};
use crate::solver::bonds::BondRecord;
use crate::specimen::{Cylinder, PackReport};

/// Bonds between every pair of a kind bonded at packing
/// ([`MaterialParams::bonds_at_packing`]) whose surface gap is at most
/// `gap_fraction` × the mean radius (overlapping pairs included).
pub fn install_bonds(p: &ParticleSet, m: &MaterialParams, gap_fraction: f64) -> Vec<BondRecord> {
    close_pairs(p, gap_fraction, |k| m.bonds_at_packing(k))
        .into_iter()
        .map(|[i, j]| BondRecord::new(i, j))
        .collect()
}

/// Pairs `[i, j]` (i < j, ascending) of a kind `keep` accepts whose surface
/// gap is at most `gap_fraction` × the mean radius.
pub fn close_pairs(
    p: &ParticleSet,
    gap_fraction: f64,
    keep: impl Fn(PairKind) -> bool,
) -> Vec<[u32; 2]> {
    let mean_r = p.radius_m.iter().sum::<f64>() / p.len().max(1) as f64;
    let tol = gap_fraction * mean_r;
    let mut pairs: Vec<[u32; 2]> =
        crate::solver::neighbours::find_pairs(&p.position_m, &p.radius_m, |a, b| a + b + tol)
            .into_iter()
            .filter(|&[i, j]| keep(PairKind::of(p.phase[i as usize], p.phase[j as usize])))
            .collect();
    pairs.sort_unstable();
    pairs
}

/// The packing report: counts, porosity 1 − ΣV_p/V_cyl, coordination (touching
/// pairs ∪ bonds, each counted at both ends), floaters (< 3 links), overlaps,
/// the mean stress `p_now` reached and the radius scale applied.
pub fn report(
    p: &ParticleSet,
    bonds: &[BondRecord],
    cyl: &Cylinder,
    scale: f64,
    p_now: f64,
    steps: u64,
) -> PackReport {
    let pairs = crate::solver::neighbours::find_pairs(&p.position_m, &p.radius_m, |a, b| a + b);
    let mut degree = vec![0u32; p.len()];
    let mut largest = 0.0f64;
    let mut largest_ratio = 0.0f64;
    for &[i, j] in &pairs {
        let (i, j) = (i as usize, j as usize);
        let ov = p.radius_m[i] + p.radius_m[j] - (p.position_m[j] - p.position_m[i]).norm();
        largest = largest.max(ov);
        largest_ratio = largest_ratio.max(ov / p.radius_m[i].min(p.radius_m[j]));
    }
    // Coordination: union of touching pairs and bonds.
    let mut links: Vec<[u32; 2]> = pairs.clone();
    links.extend(bonds.iter().map(|b| b.ends));
    links.sort_unstable();
    links.dedup();
    for [i, j] in &links {
        degree[*i as usize] += 1;
        degree[*j as usize] += 1;
    }
    let mut bc = [0u64; 3];
    for b in bonds {
        bc[PairKind::of(p.phase[b.ends[0] as usize], p.phase[b.ends[1] as usize]).index()] += 1;
    }
    let vs: f64 = p.radius_m.iter().map(|r| sphere_volume(*r)).sum();
    PackReport {
        rock_count: p.count(Phase::Rock) as u64,
        water_count: p.count(Phase::Water) as u64,
        bond_counts: bc,
        porosity: 1.0 - vs / cyl.volume_m3(),
        coordination_number: 2.0 * links.len() as f64 / p.len().max(1) as f64,
        floater_count: degree.iter().filter(|d| **d < 3).count() as u64,
        largest_overlap_m: largest,
        largest_overlap_ratio: largest_ratio,
        isotropic_stress_pa: p_now,
        radius_scale: scale,
        steps,
    }
}
