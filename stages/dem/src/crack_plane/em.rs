//! The refinement of the main crack plane: expectation-maximisation of a
//! plane-plus-uniform mixture, and the small geometry helpers it needs.

use super::slab::Domain;
use crate::eigen::sym_eigen;
use crate::vec3::Vec3;

/// Cracks needed for a plane.
pub const MIN_CRACKS: usize = 10;

/// A point or a line: the middle principal variance below 1e-12 of the largest.
pub(super) fn degenerate(pts: &[Vec3]) -> bool {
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
pub(super) fn angle_between(a: Vec3, b: Vec3) -> f64 {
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
pub(super) fn refine_em(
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
        if sw.is_nan() || sw <= MIN_CRACKS as f64 * 0.5 {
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
