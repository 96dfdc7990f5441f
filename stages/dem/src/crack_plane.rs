//! The main crack plane of a crack cloud, robust to diffuse cracking: a Hough
//! search for the densest slab, refined by a least-squares plane of the
//! cracks inside it.
//!
//! Why: a specimen loaded to failure has cracks everywhere (diffuse
//! pre-peak microcracking, axial splitting near the surface, the crushed
//! ends) and one main fracture. The least-scatter plane of *all* crack
//! positions (smallest principal axis of their covariance,
//! [`crate::analysis::least_scatter_plane`]) is dominated by the shape of the
//! diffuse cloud, not by the fracture.
//!
//! Method (the Hough transform for planes: Hough 1962, in the (normal,
//! offset) parametrisation of Duda & Hart 1972, *Use of the Hough
//! transformation to detect lines and curves in pictures*, CACM 15(1); the 3D
//! plane version as surveyed by Borrmann et al. 2011, *The 3D Hough Transform
//! for plane detection in point clouds*, 3D Research 2(2)):
//! 1. Slab half-width h: given, or 2 × the median nearest-neighbour distance
//!    of the cracks (so the slab is a few crack spacings, about a particle
//!    diameter or two, thick at any resolution).
//! 2. Background: cracks spread uniformly through the specimen volume would
//!    put a fraction f(n, d) of themselves into the slab |n·x − d| ≤ h. The
//!    volume is the specimen's cylinder (axis z) when given, else the
//!    smallest z-axis cylinder around the cracks (each extent at least 4h);
//!    f is counted on 20,000 Halton points (bases 2, 3, 5) filling it.
//! 3. Score of a slab: the cracks in it beyond that background,
//!    S = c(n, d) − N·f(n, d). Every normal of a Fibonacci grid on the
//!    hemisphere (4,000 normals, about 2.3° apart) and every offset (bins of
//!    h/4, windows of 2h) is scored; the best 6 normals at least 8° apart are
//!    searched again on a local grid of 0.5° steps (±4°).
//! 4. The slab's score is flat while the crack band stays inside it (a
//!    plateau of a few degrees), so the plane is then refined by
//!    expectation-maximisation of a plane-plus-uniform mixture (see
//!    `refine_em`): a weighted least-squares plane (weighted principal
//!    axes) of the cracks, weighted by their probability of belonging to it.
//!    The refined plane is kept if it turned less than 10° from the slab's.
//!
//! Quality q = S/(N·(1 − f)) ∈ [0, 1]: the share of all cracks that lie on
//! the plane beyond a uniform spread (1: every crack in the slab; 0: no more
//! than a uniform cloud puts there). With M cracks on a plane and B spread
//! uniformly, q ≈ M/(M + B).
//!
//! Everything is deterministic: fixed grids, no random numbers; the parallel
//! scoring of normals is reduced in index order.

use crate::analysis::sym_eigen;
use crate::error::ParamError;
use crate::solver::Crack;
use crate::specimen::Cylinder;
use crate::vec3::Vec3;
use rayon::prelude::*;

/// Cracks needed for a plane.
pub const MIN_CRACKS: usize = 10;
/// Slab half-width per median nearest-neighbour distance of the cracks.
pub const HALF_WIDTH_PER_SPACING: f64 = 2.0;
/// Normals of the coarse hemisphere grid.
const COARSE_NORMALS: usize = 4000;
/// Coarse candidates searched again.
const CANDIDATES: usize = 6;
/// Smallest angle between two candidates, degrees.
const CANDIDATE_SEPARATION_DEG: f64 = 8.0;
/// Local grid: steps of this many degrees, ± `FINE_STEPS` of them.
const FINE_STEP_DEG: f64 = 0.5;
const FINE_STEPS: i32 = 8;
/// Largest turn of the normal by the refinement, degrees (beyond it the
/// refinement has left the slab's plane and the slab's normal is kept).
const REFINE_MAX_TURN_DEG: f64 = 10.0;
/// Halton points of the background volume.
const REFERENCE_POINTS: usize = 20_000;
/// Largest number of cracks used for the spacing estimate.
const SPACING_SAMPLE: usize = 1000;

/// Options of [`find_main_crack`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrackPlaneParams {
    /// Slab half-width, m; None = [`HALF_WIDTH_PER_SPACING`] × the median
    /// nearest-neighbour distance of the cracks.
    pub half_width_m: Option<f64>,
    /// Use only the cracks formed at or after this time, s (e.g. the time of
    /// the peak stress: the main fracture forms at and after the peak); None = all.
    pub from_time_s: Option<f64>,
    /// The specimen cylinder (axis z from z = 0, centred on x = y = 0) for the
    /// uniform background; None = the smallest z-axis cylinder around the
    /// cracks (their centres lie a particle radius inside the specimen, so
    /// that is the volume a uniform crack cloud fills).
    pub cylinder: Option<Cylinder>,
}

impl CrackPlaneParams {
    /// Check the values.
    pub fn validate(&self) -> Result<(), ParamError> {
        if let Some(h) = self.half_width_m {
            if !(h.is_finite() && h > 0.0) {
                return Err(ParamError::new(
                    "half_width_m",
                    format!("must be positive and finite, got {h}"),
                ));
            }
        }
        if let Some(t) = self.from_time_s {
            if !t.is_finite() {
                return Err(ParamError::new("from_time_s", "must be finite"));
            }
        }
        if let Some(c) = self.cylinder {
            if !(c.radius_m.is_finite() && c.radius_m > 0.0)
                || !(c.height_m.is_finite() && c.height_m > 0.0)
            {
                return Err(ParamError::new(
                    "cylinder",
                    format!("radius and height must be positive, got {c:?}"),
                ));
            }
        }
        Ok(())
    }
}

/// The main crack plane found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MainCrack {
    /// Unit plane normal (z component ≥ 0).
    pub normal: Vec3,
    /// Plane offset: the plane is n·x = offset_m.
    pub offset_m: f64,
    /// Angle between the plane and the axis z, degrees (0: plane contains
    /// the axis; 90: plane across it).
    pub angle_to_axis_deg: f64,
    /// Share of the cracks on the plane beyond a uniform spread, [0, 1].
    pub quality: f64,
    /// Cracks within the slab of the final plane.
    pub members: usize,
    /// Cracks used (after the time filter).
    pub cracks_used: usize,
    /// Slab half-width used, m.
    pub half_width_m: f64,
}

/// The main crack of a crack list (see the module doc). Ok(None) with fewer
/// than [`MIN_CRACKS`] usable cracks or a degenerate cloud (a point or a line).
pub fn find_main_crack(
    cracks: &[Crack],
    params: &CrackPlaneParams,
) -> Result<Option<MainCrack>, ParamError> {
    params.validate()?;
    let points: Vec<Vec3> = cracks
        .iter()
        .filter(|c| params.from_time_s.is_none_or(|t| c.time_s >= t))
        .map(|c| c.position_m)
        .collect();
    Ok(main_plane_of_points(&points, params))
}

/// The main plane of a point cloud (as [`find_main_crack`]; the time filter
/// does not apply). Non-finite points are dropped.
pub fn main_plane_of_points(points: &[Vec3], params: &CrackPlaneParams) -> Option<MainCrack> {
    if params.validate().is_err() {
        return None;
    }
    let pts: Vec<Vec3> = points.iter().copied().filter(|p| p.is_finite()).collect();
    if pts.len() < MIN_CRACKS || degenerate(&pts) {
        return None;
    }
    let h = match params.half_width_m {
        Some(h) => h,
        None => HALF_WIDTH_PER_SPACING * median_spacing(&pts),
    };
    let domain = Domain::new(&pts, params.cylinder, h);
    // A spacing of zero (coincident cracks) still needs a slab.
    let h = h.max(1e-6 * domain.size());
    let refs = domain.halton_points(REFERENCE_POINTS);
    let n = pts.len() as f64;
    let score = |normal: Vec3| slab_search(&pts, &refs, &domain, normal, h);
    // Coarse hemisphere grid, scored in parallel, reduced in index order.
    let grid = hemisphere(COARSE_NORMALS);
    let coarse: Vec<(f64, f64)> = grid.par_iter().map(|&nv| score(nv)).collect();
    let mut order: Vec<usize> = (0..grid.len()).collect();
    order.sort_by(|&a, &b| coarse[b].0.total_cmp(&coarse[a].0).then(a.cmp(&b)));
    let cos_sep = CANDIDATE_SEPARATION_DEG.to_radians().cos();
    let mut cands: Vec<usize> = Vec::new();
    for &i in &order {
        if cands.len() == CANDIDATES {
            break;
        }
        if cands.iter().all(|&j| grid[i].dot(grid[j]).abs() < cos_sep) {
            cands.push(i);
        }
    }
    let mut best = (f64::NEG_INFINITY, Vec3::new(0.0, 0.0, 1.0), 0.0);
    for &c in &cands {
        let local = local_grid(grid[c]);
        let fine: Vec<(f64, f64)> = local.par_iter().map(|&nv| score(nv)).collect();
        for (k, &(s, d)) in fine.iter().enumerate() {
            if s > best.0 {
                best = (s, local[k], d);
            }
        }
    }
    let (mut s_best, mut nv, mut d) = best;
    // Mixture-model refinement around the best slab.
    if let Some((rn, rd)) = refine_em(&pts, &domain, nv, d, h, s_best / n) {
        if angle_between(rn, nv) <= REFINE_MAX_TURN_DEG {
            (nv, d) = (rn, rd);
            s_best = excess(&pts, &refs, nv, d, h);
        }
    }
    let members = pts.iter().filter(|p| (nv.dot(**p) - d).abs() <= h).count();
    let f = refs.iter().filter(|p| (nv.dot(**p) - d).abs() <= h).count() as f64 / refs.len() as f64;
    let quality = if f < 1.0 {
        (s_best / (n * (1.0 - f))).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (nv, d) = if nv.z < 0.0 { (nv * -1.0, -d) } else { (nv, d) };
    let angle = 90.0 - nv.z.abs().clamp(0.0, 1.0).acos().to_degrees();
    Some(MainCrack {
        normal: nv,
        offset_m: d,
        angle_to_axis_deg: angle,
        quality,
        members,
        cracks_used: pts.len(),
        half_width_m: h,
    })
}

/// A point or a line: the middle principal variance below 1e-12 of the largest.
fn degenerate(pts: &[Vec3]) -> bool {
    let (_, vals) = centroid_cov(pts);
    let (vals, _) = sym_eigen(vals);
    !(vals[2] > 0.0 && vals[1] > 1e-12 * vals[2])
}

/// Mean and covariance of points.
fn centroid_cov(pts: &[Vec3]) -> (Vec3, [[f64; 3]; 3]) {
    let n = pts.len() as f64;
    let mut m = Vec3::ZERO;
    for p in pts {
        m += *p;
    }
    m = m * (1.0 / n);
    let mut cov = [[0.0; 3]; 3];
    for p in pts {
        let d = *p - m;
        let d = [d.x, d.y, d.z];
        for i in 0..3 {
            for j in 0..3 {
                cov[i][j] += d[i] * d[j] / n;
            }
        }
    }
    (m, cov)
}

/// Angle between two axes, degrees.
fn angle_between(a: Vec3, b: Vec3) -> f64 {
    (a.dot(b).abs() / (a.norm() * b.norm()))
        .min(1.0)
        .acos()
        .to_degrees()
}

/// Expectation-maximisation of a plane-plus-uniform mixture (MLESAC's
/// likelihood, Torr & Zisserman 2000, *Computer Vision and Image
/// Understanding* 78): a crack belongs to the plane with probability π and
/// then lies at a Gaussian distance (σ) from it, spread evenly over the
/// plane's section A of the volume V; else it is uniform in V. E-step:
/// r_i = π·g_i/(π·g_i + (1 − π)/V), g_i = exp(−d_i²/2σ²)/(√(2π)·σ·A). M-step:
/// the plane is the least-squares plane of the r-weighted cracks (weighted
/// principal axes), σ² = Σ r_i·d_i²/Σ r_i, π = Σ r_i/N. Starts from the best
/// slab (σ = h/2, π = its excess share), up to 100 rounds.
fn refine_em(
    pts: &[Vec3],
    dom: &Domain,
    n0: Vec3,
    d0: f64,
    h: f64,
    share: f64,
) -> Option<(Vec3, f64)> {
    let vol = dom.volume();
    let area = dom.section_area(n0, d0, h);
    if !(vol > 0.0 && area > 0.0) {
        return None;
    }
    let (mut nv, mut d) = (n0, d0);
    let mut sigma = 0.5 * h;
    let mut pi = share.clamp(0.01, 0.99);
    let norm = (2.0 * std::f64::consts::PI).sqrt();
    for _ in 0..100 {
        let (mut sw, mut m) = (0.0, Vec3::ZERO);
        let r: Vec<f64> = pts
            .iter()
            .map(|p| {
                let di = nv.dot(*p) - d;
                let g = (-0.5 * (di / sigma).powi(2)).exp() / (norm * sigma * area);
                let a = pi * g;
                a / (a + (1.0 - pi) / vol)
            })
            .collect();
        for (p, &w) in pts.iter().zip(&r) {
            sw += w;
            m += *p * w;
        }
        if !(sw > MIN_CRACKS as f64 * 0.5) {
            return None;
        }
        m = m * (1.0 / sw);
        let mut cov = [[0.0; 3]; 3];
        for (p, &w) in pts.iter().zip(&r) {
            let q = *p - m;
            let q = [q.x, q.y, q.z];
            for i in 0..3 {
                for j in 0..3 {
                    cov[i][j] += w * q[i] * q[j] / sw;
                }
            }
        }
        let (_, vecs) = sym_eigen(cov);
        let n1 = if vecs[0].dot(nv) < 0.0 {
            vecs[0] * -1.0
        } else {
            vecs[0]
        };
        let d1 = n1.dot(m);
        let s2: f64 = pts
            .iter()
            .zip(&r)
            .map(|(p, &w)| w * (n1.dot(*p) - d1).powi(2))
            .sum::<f64>()
            / sw;
        let turned = angle_between(n1, nv);
        (nv, d) = (n1, d1);
        sigma = s2.sqrt().clamp(0.02 * h, 2.0 * h);
        pi = (sw / pts.len() as f64).clamp(1e-3, 0.999);
        if turned < 1e-9 {
            break;
        }
    }
    (nv.is_finite() && d.is_finite()).then_some((nv, d))
}

/// Score S = c − N·f of the slab |n·x − d| ≤ h.
fn excess(pts: &[Vec3], refs: &[Vec3], nv: Vec3, d: f64, h: f64) -> f64 {
    let c = pts.iter().filter(|p| (nv.dot(**p) - d).abs() <= h).count() as f64;
    let r = refs.iter().filter(|p| (nv.dot(**p) - d).abs() <= h).count() as f64;
    c - pts.len() as f64 * r / refs.len() as f64
}

/// Best offset for one normal: (score, offset of the slab centre).
fn slab_search(pts: &[Vec3], refs: &[Vec3], dom: &Domain, nv: Vec3, h: f64) -> (f64, f64) {
    let (lo, hi) = dom.projection_range(nv, h);
    let bins_per_window = 8usize;
    let mut bw = 2.0 * h / bins_per_window as f64;
    let mut nb = ((hi - lo) / bw).ceil() as usize + 1;
    if nb > 8000 {
        nb = 8000;
        bw = (hi - lo) / (nb - 1) as f64;
    }
    let w = ((2.0 * h / bw).round() as usize).clamp(1, nb);
    let mut hc = vec![0.0f64; nb + 1];
    let mut hr = vec![0.0f64; nb + 1];
    let bin = |s: f64| (((s - lo) / bw).floor().max(0.0) as usize).min(nb - 1);
    for p in pts {
        hc[bin(nv.dot(*p)) + 1] += 1.0;
    }
    for p in refs {
        hr[bin(nv.dot(*p)) + 1] += 1.0;
    }
    for k in 1..=nb {
        hc[k] += hc[k - 1];
        hr[k] += hr[k - 1];
    }
    let scale = pts.len() as f64 / refs.len() as f64;
    let mut best = (f64::NEG_INFINITY, 0.0);
    for k in 0..=(nb - w) {
        let s = (hc[k + w] - hc[k]) - scale * (hr[k + w] - hr[k]);
        if s > best.0 {
            best = (s, lo + (k as f64 + 0.5 * w as f64) * bw);
        }
    }
    best
}

/// Median nearest-neighbour distance of up to [`SPACING_SAMPLE`] cracks
/// (every k-th) to all others.
fn median_spacing(pts: &[Vec3]) -> f64 {
    let stride = pts.len().div_ceil(SPACING_SAMPLE).max(1);
    let mut d: Vec<f64> = (0..pts.len())
        .step_by(stride)
        .collect::<Vec<_>>()
        .par_iter()
        .map(|&i| {
            let mut best = f64::INFINITY;
            for (j, q) in pts.iter().enumerate() {
                if j != i {
                    best = best.min((*q - pts[i]).norm2());
                }
            }
            best.sqrt()
        })
        .collect();
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// Fibonacci grid of unit normals on the hemisphere z > 0 (equal areas).
fn hemisphere(n: usize) -> Vec<Vec3> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = (i as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).max(0.0).sqrt();
            let phi = golden * i as f64;
            Vec3::new(r * phi.cos(), r * phi.sin(), z)
        })
        .collect()
}

/// Normals within ±`FINE_STEPS` steps of `FINE_STEP_DEG` around n0.
fn local_grid(n0: Vec3) -> Vec<Vec3> {
    let a = if n0.x.abs() < 0.9 {
        Vec3::new(1.0, 0.0, 0.0)
    } else {
        Vec3::new(0.0, 1.0, 0.0)
    };
    let e1 = n0.cross(a);
    let e1 = e1 * (1.0 / e1.norm());
    let e2 = n0.cross(e1);
    let mut out = Vec::new();
    for i in -FINE_STEPS..=FINE_STEPS {
        for j in -FINE_STEPS..=FINE_STEPS {
            let (u, v) = (
                (i as f64 * FINE_STEP_DEG).to_radians().tan(),
                (j as f64 * FINE_STEP_DEG).to_radians().tan(),
            );
            let nv = n0 + e1 * u + e2 * v;
            out.push(nv * (1.0 / nv.norm()));
        }
    }
    out
}

/// The background volume: a z-axis cylinder.
struct Domain {
    cx: f64,
    cy: f64,
    r: f64,
    z0: f64,
    z1: f64,
}

impl Domain {
    fn new(pts: &[Vec3], cyl: Option<Cylinder>, h: f64) -> Self {
        if let Some(c) = cyl {
            return Domain {
                cx: 0.0,
                cy: 0.0,
                r: c.radius_m,
                z0: 0.0,
                z1: c.height_m,
            };
        }
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        let (mut z0, mut z1) = (f64::MAX, f64::MIN);
        for p in pts {
            (x0, x1, y0, y1) = (x0.min(p.x), x1.max(p.x), y0.min(p.y), y1.max(p.y));
            (z0, z1) = (z0.min(p.z), z1.max(p.z));
        }
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let r = pts
            .iter()
            .map(|p| ((p.x - cx).powi(2) + (p.y - cy).powi(2)).sqrt())
            .fold(0.0, f64::max);
        // A flat or thin cloud still needs room for a slab on each side:
        // every extent is at least 4h (real crack clouds are far larger).
        let hmin = h.max(1e-9 * r.max(z1 - z0)).max(1e-12);
        let zc = 0.5 * (z0 + z1);
        let hz = (0.5 * (z1 - z0)).max(2.0 * hmin);
        Domain {
            cx,
            cy,
            r: r.max(2.0 * hmin),
            z0: zc - hz,
            z1: zc + hz,
        }
    }

    fn volume(&self) -> f64 {
        std::f64::consts::PI * self.r * self.r * (self.z1 - self.z0)
    }

    /// Area of the plane n·x = d inside the cylinder, from the Halton share
    /// of the slab of half-width h around it: A ≈ f·V/(2h).
    fn section_area(&self, nv: Vec3, d: f64, h: f64) -> f64 {
        let refs = self.halton_points(REFERENCE_POINTS / 4);
        let f =
            refs.iter().filter(|p| (nv.dot(**p) - d).abs() <= h).count() as f64 / refs.len() as f64;
        f * self.volume() / (2.0 * h)
    }

    fn size(&self) -> f64 {
        self.r.max(self.z1 - self.z0)
    }

    /// Range of n·x over the cylinder, widened by h.
    fn projection_range(&self, nv: Vec3, h: f64) -> (f64, f64) {
        let c = nv.dot(Vec3::new(self.cx, self.cy, 0.5 * (self.z0 + self.z1)));
        let half =
            self.r * (1.0 - nv.z * nv.z).max(0.0).sqrt() + 0.5 * (self.z1 - self.z0) * nv.z.abs();
        (c - half - h, c + half + h)
    }

    /// The first `n` Halton points (bases 2, 3, 5) of the bounding box that
    /// fall inside the cylinder.
    fn halton_points(&self, n: usize) -> Vec<Vec3> {
        let mut out = Vec::with_capacity(n);
        let mut i = 1u64;
        while out.len() < n {
            let (u, v, w) = (halton(i, 2), halton(i, 3), halton(i, 5));
            i += 1;
            let (x, y) = ((2.0 * u - 1.0) * self.r, (2.0 * v - 1.0) * self.r);
            if x * x + y * y <= self.r * self.r {
                out.push(Vec3::new(
                    self.cx + x,
                    self.cy + y,
                    self.z0 + w * (self.z1 - self.z0),
                ));
            }
        }
        out
    }
}

/// The radical inverse of i in base b (van der Corput; Halton 1960).
fn halton(mut i: u64, b: u64) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= b as f64;
        r += f * (i % b) as f64;
        i /= b;
    }
    r
}
