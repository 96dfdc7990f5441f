//! Fragments of a broken specimen: clusters of particles still joined by
//! intact bonds (union-find with union by index, so the labels are
//! deterministic), each with its mass and the equivalent diameter
//! d = (6·V/π)^(1/3) of its solid volume V = Σ 4/3·π·R³ (the sphere of the
//! same volume). From them: the mass-fraction curve passing a set of sieve
//! sizes, the share of mass under 1 mm, the mass-weighted mean size, the
//! count, and a failure class.
//!
//! Failure classes follow the brief's bar section ("failure ranges from
//! powdery (fragments < 1 mm) to blocky (> 5 mm)"), made a rule here:
//! - `intact`: the largest fragment holds ≥ [`INTACT_SHARE`] of the mass (the
//!   specimen did not break up);
//! - `powdery`: the fines (below [`FINES_LIMIT_M`], and every single-particle
//!   fragment, see below) hold ≥ [`POWDERY_FINES_SHARE`] of the mass;
//! - `blocky`: fragments above [`BLOCK_LIMIT_M`] hold ≥ [`BLOCKY_SHARE`] of the mass;
//! - `blocky_powdery`: everything in between.
//!
//! Resolution: a DEM particle is itself about 2 mm across (radius 1.0-1.2 mm
//! in the brief), so no fragment can be smaller than one particle and
//! "under 1 mm" is below what the model resolves. A single particle set free
//! stands for material crushed to that size or finer: it counts as a fine.
//! The equivalent-sphere diameter is not the sieve size of a lab analysis
//! (which passes an elongated fragment by its intermediate dimension): the
//! curve is an equivalent-volume grading.

use crate::particles::{sphere_volume, ParticleSet};
use crate::solver::bonds::{BondRecord, BondStatus};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Fines limit of the brief (powdery: fragments < 1 mm), m.
pub const FINES_LIMIT_M: f64 = 1e-3;
/// Block limit of the brief (blocky: fragments > 5 mm), m.
pub const BLOCK_LIMIT_M: f64 = 5e-3;
/// Largest-fragment mass share at or above which the specimen counts as intact.
pub const INTACT_SHARE: f64 = 0.9;
/// Fines mass share at or above which the failure counts as powdery.
pub const POWDERY_FINES_SHARE: f64 = 0.5;
/// Share of mass in blocks at or above which the failure counts as blocky.
pub const BLOCKY_SHARE: f64 = 0.75;
/// Sieve sizes of the grading curve, m (a common rock-fragment series, mm: 0.5-40).
pub const SIEVE_SIZES_M: [f64; 9] = [0.5e-3, 1e-3, 2e-3, 5e-3, 10e-3, 15e-3, 20e-3, 30e-3, 40e-3];
/// Fragments listed individually in a report, largest first.
pub const LISTED_FRAGMENTS: usize = 10;

/// The failure class (rule in the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FailureClass {
    /// The largest fragment holds nearly all the mass.
    Intact,
    /// Mostly fines.
    Powdery,
    /// Blocks with a large share of fines.
    BlockyPowdery,
    /// Mostly blocks.
    Blocky,
}

impl FailureClass {
    /// The name used in reports.
    pub fn name(self) -> &'static str {
        match self {
            FailureClass::Intact => "intact",
            FailureClass::Powdery => "powdery",
            FailureClass::BlockyPowdery => "blocky-powdery",
            FailureClass::Blocky => "blocky",
        }
    }
}

/// One fragment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Fragment {
    /// Particles in it.
    pub particles: u64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Equivalent diameter (6·V/π)^(1/3) of its solid volume, m.
    pub equivalent_diameter_m: f64,
}

/// The fragments of a specimen and their statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FragmentReport {
    /// Number of fragments (single particles included).
    pub count: u64,
    /// Fragments of a single particle.
    pub single_particles: u64,
    /// The largest fragments (by mass, ties by first particle), at most [`LISTED_FRAGMENTS`].
    pub largest: Vec<Fragment>,
    /// Mass share of the largest fragment, 1.
    pub largest_mass_fraction: f64,
    /// Mass-weighted mean equivalent diameter Σ m·d / Σ m, m.
    pub mean_size_m: f64,
    /// Mass share with equivalent diameter under 1 mm, 1 (0 unless particles are under 1 mm).
    pub under_1mm_mass_fraction: f64,
    /// Mass share of fines: under 1 mm or single particles, 1.
    pub fines_mass_fraction: f64,
    /// Mass share of fragments above 5 mm, 1.
    pub block_mass_fraction: f64,
    /// Sieve sizes, m.
    pub sieve_sizes_m: Vec<f64>,
    /// Mass share passing each sieve (equivalent diameter below it), 1.
    pub passing_mass_fraction: Vec<f64>,
    /// The failure class.
    pub failure_class: FailureClass,
    /// Equivalent diameter of the largest single particle, m (the resolution).
    pub particle_diameter_max_m: f64,
}

/// Find with path halving.
fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let g = parent[parent[i as usize] as usize];
        parent[i as usize] = g;
        i = g;
    }
    i
}

/// Fragment label of every particle: the smallest particle index of its
/// cluster of intact bonds. Bonds naming particles outside the set are ignored.
pub fn fragment_labels(n: usize, bonds: &[BondRecord]) -> Vec<u32> {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for b in bonds {
        let (i, j) = (b.ends[0], b.ends[1]);
        if b.status != BondStatus::Intact || i as usize >= n || j as usize >= n {
            continue;
        }
        let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
        // Union by index: the smaller root wins, so the root is the cluster's minimum.
        if ri < rj {
            parent[rj as usize] = ri;
        } else if rj < ri {
            parent[ri as usize] = rj;
        }
    }
    (0..n as u32).map(|i| find(&mut parent, i)).collect()
}

/// All fragments, in order of their smallest particle index.
pub fn fragments(p: &ParticleSet, bonds: &[BondRecord]) -> Vec<Fragment> {
    let n = p.len();
    let labels = fragment_labels(n, bonds);
    let mut slot = vec![u32::MAX; n];
    let mut acc: Vec<(u64, f64, f64)> = Vec::new();
    for (i, &l) in labels.iter().enumerate() {
        let l = l as usize;
        if slot[l] == u32::MAX {
            slot[l] = acc.len() as u32;
            acc.push((0, 0.0, 0.0));
        }
        let a = &mut acc[slot[l] as usize];
        a.0 += 1;
        a.1 += p.mass_kg[i];
        a.2 += sphere_volume(p.radius_m[i]);
    }
    acc.into_iter()
        .map(|(k, m, v)| Fragment {
            particles: k,
            mass_kg: m,
            equivalent_diameter_m: (6.0 * v / std::f64::consts::PI).cbrt(),
        })
        .collect()
}

/// Fragment statistics of a particle set with its bonds (None when the set has no mass).
pub fn fragment_report(p: &ParticleSet, bonds: &[BondRecord]) -> Option<FragmentReport> {
    let all = fragments(p, bonds);
    let total: f64 = all.iter().map(|f| f.mass_kg).sum();
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    // (+ 0.0: an empty f64 sum is −0.0, which would print as "-0.0")
    let share = |keep: &dyn Fn(&Fragment) -> bool| -> f64 {
        all.iter()
            .filter(|f| keep(f))
            .map(|f| f.mass_kg)
            .sum::<f64>()
            / total
            + 0.0
    };
    let mut order: Vec<usize> = (0..all.len()).collect();
    order.sort_by(|&a, &b| all[b].mass_kg.total_cmp(&all[a].mass_kg).then(a.cmp(&b)));
    let largest: Vec<Fragment> = order
        .iter()
        .take(LISTED_FRAGMENTS)
        .map(|&k| all[k].clone())
        .collect();
    let largest_mass_fraction = largest.first().map_or(0.0, |f| f.mass_kg / total);
    let mean_size_m = all
        .iter()
        .map(|f| f.mass_kg * f.equivalent_diameter_m)
        .sum::<f64>()
        / total;
    let under_1mm = share(&|f| f.equivalent_diameter_m < FINES_LIMIT_M);
    let fines = share(&|f| f.equivalent_diameter_m < FINES_LIMIT_M || f.particles == 1);
    let blocks = share(&|f| f.equivalent_diameter_m > BLOCK_LIMIT_M);
    let passing = SIEVE_SIZES_M
        .iter()
        .map(|&s| share(&|f| f.equivalent_diameter_m < s))
        .collect();
    let failure_class = if largest_mass_fraction >= INTACT_SHARE {
        FailureClass::Intact
    } else if fines >= POWDERY_FINES_SHARE {
        FailureClass::Powdery
    } else if blocks >= BLOCKY_SHARE {
        FailureClass::Blocky
    } else {
        FailureClass::BlockyPowdery
    };
    Some(FragmentReport {
        count: all.len() as u64,
        single_particles: all.iter().filter(|f| f.particles == 1).count() as u64,
        largest,
        largest_mass_fraction,
        mean_size_m,
        under_1mm_mass_fraction: under_1mm,
        fines_mass_fraction: fines,
        block_mass_fraction: blocks,
        sieve_sizes_m: SIEVE_SIZES_M.to_vec(),
        passing_mass_fraction: passing,
        failure_class,
        particle_diameter_max_m: 2.0 * p.radius_m.iter().cloned().fold(0.0, f64::max),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Phase;
    use crate::vec3::Vec3;

    /// A row of `n` touching rock particles of radius `r`, neighbours bonded.
    fn row(n: usize, r: f64) -> (ParticleSet, Vec<BondRecord>) {
        let mut p = ParticleSet::default();
        for i in 0..n {
            p.push(
                Vec3::new(2.0 * r * i as f64, 0.0, 0.0),
                r,
                2600.0,
                Phase::Rock,
                293.15,
            );
        }
        let b = (0..n as u32 - 1)
            .map(|i| BondRecord::new(i, i + 1))
            .collect();
        (p, b)
    }

    #[test]
    fn intact_bonds_make_one_fragment_of_the_whole_volume() {
        let (p, b) = row(64, 1e-3);
        let r = fragment_report(&p, &b).unwrap();
        assert_eq!(r.count, 1);
        assert_eq!(r.largest[0].particles, 64);
        assert!((r.largest_mass_fraction - 1.0).abs() < 1e-12);
        // 64 spheres of 2 mm diameter: V = 64·(π/6)·d³ → d_eq = 4·2 mm.
        assert!((r.largest[0].equivalent_diameter_m - 8e-3).abs() < 1e-12);
        assert_eq!(r.failure_class, FailureClass::Intact);
    }

    #[test]
    fn all_bonds_broken_make_every_particle_a_fragment() {
        let (p, mut b) = row(50, 1e-3);
        for x in &mut b {
            x.status = BondStatus::BrokenTensile;
        }
        let r = fragment_report(&p, &b).unwrap();
        assert_eq!(r.count, 50);
        assert_eq!(r.single_particles, 50);
        assert!((r.mean_size_m - 2e-3).abs() < 1e-12);
        assert!((r.fines_mass_fraction - 1.0).abs() < 1e-12);
        assert_eq!(r.under_1mm_mass_fraction.to_bits(), 0.0f64.to_bits());
        assert_eq!(r.failure_class, FailureClass::Powdery);
        // 2 mm particles pass the 5 mm sieve and not the 1 mm one.
        assert_eq!(r.passing_mass_fraction[1], 0.0);
        assert!((r.passing_mass_fraction[3] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn two_blocks_are_blocky_and_labels_are_cluster_minima() {
        let (p, mut b) = row(100, 1e-3);
        b[39].status = BondStatus::BrokenShear; // splits 0..=39 | 40..=99
        let labels = fragment_labels(100, &b);
        assert!(labels[..40].iter().all(|&l| l == 0));
        assert!(labels[40..].iter().all(|&l| l == 40));
        let r = fragment_report(&p, &b).unwrap();
        assert_eq!(r.count, 2);
        assert!((r.largest_mass_fraction - 0.6).abs() < 1e-12);
        assert_eq!(r.failure_class, FailureClass::Blocky);
        // Mass-weighted mean of the two equivalent diameters.
        let d = |k: f64| (k * 8e-9_f64).cbrt();
        let mean = 0.4 * d(40.0) + 0.6 * d(60.0);
        assert!((r.mean_size_m - mean).abs() < 1e-12);
    }

    #[test]
    fn blocks_with_many_fines_are_blocky_powdery() {
        let (p, mut b) = row(100, 1e-3);
        // 0..=59 one block, 60..=99 loose particles: 40 % fines.
        for x in &mut b[59..] {
            x.status = BondStatus::BrokenTensile;
        }
        let r = fragment_report(&p, &b).unwrap();
        assert_eq!(r.count, 41);
        assert!((r.fines_mass_fraction - 0.4).abs() < 1e-12);
        assert_eq!(r.failure_class, FailureClass::BlockyPowdery);
        assert!(fragment_report(&ParticleSet::default(), &[]).is_none());
    }
}
