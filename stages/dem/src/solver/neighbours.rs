//! Neighbours phase: a cell grid builds a Verlet list of candidate pairs
//! (gap below a skin), rebuilt only when particles have moved or grown enough
//! that a pair outside the list could touch.
//!
//! Rebuild rule: a pair outside the list had gap > s at the build. Its gap
//! can close by at most 2·d_max (centre displacements) + 2·g_max (radius
//! growth), so the list stays complete while 2·(d_max + g_max) < s.

use super::par::{det_max, CHUNK};
use crate::vec3::Vec3;
use rayon::prelude::*;

/// The Verlet list and the reference state it was built from.
#[derive(Debug, Clone, Default)]
pub struct VerletList {
    /// Candidate pairs `[i, j]`, i < j, sorted lexicographically.
    pub pairs: Vec<[u32; 2]>,
    /// Skin distance s, m.
    pub skin_m: f64,
    /// Positions at the last build, m.
    ref_position: Vec<Vec3>,
    /// Radii at the last build, m.
    ref_radius: Vec<f64>,
    /// Number of builds so far.
    pub builds: u64,
}

impl VerletList {
    /// An empty list with skin `skin_m`.
    pub fn new(skin_m: f64) -> Self {
        VerletList {
            skin_m,
            ..Default::default()
        }
    }

    /// True when the list may be incomplete (see the module rule) or was never built.
    pub fn needs_rebuild(&self, position: &[Vec3], radius: &[f64]) -> bool {
        !self
            .travel(None, position, radius)
            .is_some_and(|t| self.holds(t))
    }

    /// Positions at the last build, m.
    pub fn reference_positions(&self) -> &[Vec3] {
        &self.ref_position
    }

    /// Radii at the last build, m.
    pub fn reference_radii(&self) -> &[f64] {
        &self.ref_radius
    }

    /// The largest centre displacement d, m, and radius growth g, m, since
    /// the build, `moved2` being d² when known (the integrate pass computes
    /// it from the same positions,
    /// [`super::integrate::IntegrateFlags::moved2_m2`]); None when never
    /// built for this many particles.
    pub fn travel(
        &self,
        moved2: Option<f64>,
        position: &[Vec3],
        radius: &[f64],
    ) -> Option<(f64, f64)> {
        if self.ref_position.len() != position.len() || self.ref_radius.len() != radius.len() {
            return None;
        }
        let d = match moved2 {
            Some(m2) => m2,
            None => det_max(position.len(), |i| {
                (position[i] - self.ref_position[i]).norm2()
            }),
        }
        .sqrt();
        let g = det_max(radius.len(), |i| radius[i] - self.ref_radius[i]);
        Some((d, g))
    }

    /// True when the list is complete after travel `(d, g)` ([`Self::travel`]).
    pub fn holds(&self, (d, g): (f64, f64)) -> bool {
        2.0 * (d + g) < self.skin_m && d.is_finite()
    }

    /// Rebuild from the current state with a cell grid of cell size 2·R_max + s.
    pub fn rebuild(&mut self, position: &[Vec3], radius: &[f64]) {
        self.pairs = find_pairs(position, radius, |ri, rj| ri + rj + self.skin_m);
        self.ref_position = position.to_vec();
        self.ref_radius = radius.to_vec();
        self.builds += 1;
    }
}

/// All pairs `[i, j]` (i < j, sorted) with centre distance < `reach(R_i, R_j)`,
/// by a cell grid whose cell is at least the largest reach. Deterministic:
/// each particle's list is sorted and lists are concatenated in particle order.
pub fn find_pairs<F: Fn(f64, f64) -> f64 + Sync>(
    position: &[Vec3],
    radius: &[f64],
    reach: F,
) -> Vec<[u32; 2]> {
    let n = position.len();
    if n < 2 {
        return Vec::new();
    }
    let r_max = radius.iter().cloned().fold(0.0, f64::max);
    let mut lo = position[0];
    let mut hi = position[0];
    for p in position {
        lo = Vec3::new(lo.x.min(p.x), lo.y.min(p.y), lo.z.min(p.z));
        hi = Vec3::new(hi.x.max(p.x), hi.y.max(p.y), hi.z.max(p.z));
    }
    let mut h = reach(r_max, r_max).max(1e-12);
    // Keep the grid at most ~2 cells per particle, however spread the particles are.
    let dims = |h: f64| {
        let e = hi - lo;
        [
            (e.x / h) as usize + 1,
            (e.y / h) as usize + 1,
            (e.z / h) as usize + 1,
        ]
    };
    while {
        let d = dims(h);
        (d[0] as f64) * (d[1] as f64) * (d[2] as f64) > 2.0 * n as f64 + 27.0
    } {
        h *= 1.5;
    }
    let [nx, ny, nz] = dims(h);
    let cell_of = |p: Vec3| {
        let cx = (((p.x - lo.x) / h) as usize).min(nx - 1);
        let cy = (((p.y - lo.y) / h) as usize).min(ny - 1);
        let cz = (((p.z - lo.z) / h) as usize).min(nz - 1);
        [cx, cy, cz]
    };
    let cells: Vec<[usize; 3]> = position.par_iter().map(|p| cell_of(*p)).collect();
    let flat = |c: [usize; 3]| (c[2] * ny + c[1]) * nx + c[0];
    let ncell = nx * ny * nz;
    let mut start = vec![0u32; ncell + 1];
    for c in &cells {
        start[flat(*c) + 1] += 1;
    }
    for k in 0..ncell {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut sorted = vec![0u32; n];
    for (i, c) in cells.iter().enumerate() {
        let k = flat(*c);
        sorted[fill[k] as usize] = i as u32;
        fill[k] += 1;
    }
    let chunks: Vec<Vec<[u32; 2]>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|ch| {
            let mut out = Vec::new();
            let mut mine: Vec<u32> = Vec::new();
            for i in ch * CHUNK..((ch + 1) * CHUNK).min(n) {
                mine.clear();
                let c = cells[i];
                for dz in -1i64..=1 {
                    let z = c[2] as i64 + dz;
                    if z < 0 || z >= nz as i64 {
                        continue;
                    }
                    for dy in -1i64..=1 {
                        let y = c[1] as i64 + dy;
                        if y < 0 || y >= ny as i64 {
                            continue;
                        }
                        for dx in -1i64..=1 {
                            let x = c[0] as i64 + dx;
                            if x < 0 || x >= nx as i64 {
                                continue;
                            }
                            let k = flat([x as usize, y as usize, z as usize]);
                            for &j in &sorted[start[k] as usize..start[k + 1] as usize] {
                                if (j as usize) <= i {
                                    continue;
                                }
                                let ju = j as usize;
                                let r = reach(radius[i], radius[ju]);
                                if (position[ju] - position[i]).norm2() < r * r {
                                    mine.push(j);
                                }
                            }
                        }
                    }
                }
                mine.sort_unstable();
                out.extend(mine.iter().map(|&j| [i as u32, j]));
            }
            out
        })
        .collect();
    let mut pairs = Vec::with_capacity(chunks.iter().map(|c| c.len()).sum());
    for c in chunks {
        pairs.extend(c);
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_finds_the_same_pairs_as_brute_force() {
        let mut pos = Vec::new();
        let mut rad = Vec::new();
        let mut rng = crate::solver::test_rng::Lcg(12345);
        let mut rnd = || rng.next();
        for _ in 0..500 {
            pos.push(Vec3::new(rnd() * 0.02, rnd() * 0.02, rnd() * 0.05));
            rad.push(0.0008 + 0.0004 * rnd());
        }
        let reach = |a: f64, b: f64| a + b + 0.0002;
        let grid = find_pairs(&pos, &rad, reach);
        let mut brute = Vec::new();
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                let r = reach(rad[i], rad[j]);
                if (pos[j] - pos[i]).norm2() < r * r {
                    brute.push([i as u32, j as u32]);
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(grid, brute);
    }
}
