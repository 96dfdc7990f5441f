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

use crate::error::ParamError;
use crate::solver::Crack;
use crate::specimen::Cylinder;
use crate::vec3::Vec3;
use rayon::prelude::*;

/// Slab half-width per median nearest-neighbour distance of the cracks.
pub const HALF_WIDTH_PER_SPACING: f64 = 2.0;
/// Normals of the coarse hemisphere grid.
const COARSE_NORMALS: usize = 4000;
/// Coarse candidates searched again.
const CANDIDATES: usize = 6;
/// Smallest angle between two candidates, degrees.
const CANDIDATE_SEPARATION_DEG: f64 = 8.0;
/// Largest turn of the normal by the refinement, degrees (beyond it the
/// refinement has left the slab's plane and the slab's normal is kept).
const REFINE_MAX_TURN_DEG: f64 = 10.0;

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
            let positive = |v: f64| v.is_finite() && v > 0.0;
            if !(positive(c.radius_m) && positive(c.height_m)) {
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
    /// Angle to the axis of the densest slab before the refinement, degrees.
    pub slab_angle_to_axis_deg: f64,
    /// Quality figure of that slab.
    pub slab_quality: f64,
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
    Ok(main_plane_of_points(&used_points(cracks, params), params))
}

/// The main plane of a point cloud (as [`find_main_crack`]; the time filter
/// does not apply). Non-finite points are dropped.
pub fn main_plane_of_points(points: &[Vec3], params: &CrackPlaneParams) -> Option<MainCrack> {
    let p = Prepared::new(points, params)?;
    let (pts, h) = (&p.pts, p.h);
    let score = |normal: Vec3| slab_search(pts, &p.refs, &p.domain, normal, h);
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
    let (_, mut nv, mut d) = best;
    let (slab_angle, slab_quality) = (angle_to_axis(nv), p.quality(nv, d));
    // Mixture-model refinement around the best slab.
    let share = slab_quality;
    if let Some((rn, rd)) = refine_em(pts, &p.domain, nv, d, h, share) {
        if angle_between(rn, nv) <= REFINE_MAX_TURN_DEG {
            (nv, d) = (rn, rd);
        }
    }
    let members = pts.iter().filter(|q| (nv.dot(**q) - d).abs() <= h).count();
    let quality = p.quality(nv, d);
    let (nv, d) = if nv.z < 0.0 { (nv * -1.0, -d) } else { (nv, d) };
    Some(MainCrack {
        normal: nv,
        offset_m: d,
        angle_to_axis_deg: angle_to_axis(nv),
        quality,
        slab_angle_to_axis_deg: slab_angle,
        slab_quality,
        members,
        cracks_used: pts.len(),
        half_width_m: h,
    })
}

/// The best quality figure of the planes at a given angle to the axis (every
/// strike, 0.5° apart, every offset; no refinement): how strongly the crack
/// cloud holds a plane at that angle, to compare with the main crack's.
/// Ok(None) as [`find_main_crack`]; an angle outside [0, 90]° is an error.
pub fn quality_at_angle(
    cracks: &[Crack],
    params: &CrackPlaneParams,
    angle_deg: f64,
) -> Result<Option<f64>, ParamError> {
    params.validate()?;
    frostrock_params::check_range("angle_deg", angle_deg, 0.0, 90.0)?;
    let points = used_points(cracks, params);
    let Some(p) = Prepared::new(&points, params) else {
        return Ok(None);
    };
    let nz = angle_deg.to_radians().sin();
    let r = (1.0 - nz * nz).max(0.0).sqrt();
    let best = (0..720)
        .map(|k| {
            let az = (k as f64 * 0.5).to_radians();
            let nv = Vec3::new(r * az.cos(), r * az.sin(), nz);
            let (_, d) = slab_search(&p.pts, &p.refs, &p.domain, nv, p.h);
            p.quality(nv, d)
        })
        .fold(0.0, f64::max);
    Ok(Some(best))
}

/// Angle between the plane of unit normal n and the axis z, degrees.
fn angle_to_axis(nv: Vec3) -> f64 {
    90.0 - nv.z.abs().clamp(0.0, 1.0).acos().to_degrees()
}

/// The positions of the cracks the time filter keeps.
fn used_points(cracks: &[Crack], params: &CrackPlaneParams) -> Vec<Vec3> {
    cracks
        .iter()
        .filter(|c| params.from_time_s.is_none_or(|t| c.time_s >= t))
        .map(|c| c.position_m)
        .collect()
}

/// The cloud ready for slab scoring: finite points, slab half-width,
/// background volume and its Halton points.
struct Prepared {
    pts: Vec<Vec3>,
    h: f64,
    domain: Domain,
    refs: Vec<Vec3>,
}

impl Prepared {
    /// None for bad options, fewer than [`MIN_CRACKS`] finite points or a
    /// degenerate cloud.
    fn new(points: &[Vec3], params: &CrackPlaneParams) -> Option<Self> {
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
        Some(Prepared {
            pts,
            h,
            domain,
            refs,
        })
    }

    /// q = (c − N·f)/(N·(1 − f)) of the slab |n·x − d| ≤ h, clamped to [0, 1].
    fn quality(&self, nv: Vec3, d: f64) -> f64 {
        let n = self.pts.len() as f64;
        let inside = |q: &&Vec3| (nv.dot(**q) - d).abs() <= self.h;
        let c = self.pts.iter().filter(inside).count() as f64;
        let f = self.refs.iter().filter(inside).count() as f64 / self.refs.len() as f64;
        if f < 1.0 {
            ((c - n * f) / (n * (1.0 - f))).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }
}

mod em;
mod slab;

pub use em::MIN_CRACKS;
use em::{angle_between, degenerate, refine_em};
use slab::{hemisphere, local_grid, median_spacing, slab_search, Domain, REFERENCE_POINTS};
