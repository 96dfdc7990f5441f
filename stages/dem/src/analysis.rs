//! Curve and crack analysis: least-squares slopes, symmetric 3×3 eigen
//! decomposition (Jacobi), main crack plane from the crack cloud (the robust
//! slab search of [`crate::crack_plane`]; the least-scatter plane of all
//! cracks kept for comparison).

use crate::solver::Crack;
use crate::vec3::Vec3;

/// Least-squares slope of y on x over the points with `keep(x, y)`; None with
/// fewer than 3 points or no spread in x.
pub fn slope_where<F: Fn(f64, f64) -> bool>(x: &[f64], y: &[f64], keep: F) -> Option<f64> {
    let pts: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .map(|(a, b)| (*a, *b))
        .filter(|(a, b)| keep(*a, *b))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let s = sxy / sxx;
    s.is_finite().then_some(s)
}

/// Eigenvalues (ascending) and unit eigenvectors of a symmetric 3×3 matrix, by
/// cyclic Jacobi rotations (Golub & Van Loan, Matrix Computations, §8.5).
pub fn sym_eigen(a: [[f64; 3]; 3]) -> ([f64; 3], [Vec3; 3]) {
    let mut a = a;
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        if off < 1e-30 * (a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2)).max(1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() < 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            for row in a.iter_mut() {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            a[p] = std::array::from_fn(|k| c * rp[k] - s * rq[k]);
            a[q] = std::array::from_fn(|k| s * rp[k] + c * rq[k]);
            for row in v.iter_mut() {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let vals = [a[idx[0]][idx[0]], a[idx[1]][idx[1]], a[idx[2]][idx[2]]];
    let vecs = idx.map(|c| Vec3::new(v[0][c], v[1][c], v[2][c]));
    (vals, vecs)
}

/// The main crack plane of a crack cloud, by the densest-slab (Hough) search
/// with a least-squares refinement of [`crate::crack_plane::find_main_crack`]
/// (automatic slab width, all cracks, background volume from the cracks).
/// Returns (angle between the plane and the specimen axis z in degrees,
/// quality ∈ [0,1] = share of the cracks on the plane beyond a uniform
/// spread); None with fewer than 10 cracks or a degenerate cloud.
pub fn main_crack_plane(cracks: &[Crack]) -> Option<(f64, f64)> {
    crate::crack_plane::find_main_crack(cracks, &Default::default())
        .ok()
        .flatten()
        .map(|m| (m.angle_to_axis_deg, m.quality))
}

/// The plane of least scatter of ALL crack positions (normal = eigenvector of
/// the smallest eigenvalue of the position covariance): the measure before
/// [`main_crack_plane`]; diffuse cracking spread through the specimen
/// dominates it, so it describes the cloud's shape, not the main fracture.
/// Returns (angle between the plane and the axis z in degrees, planarity
/// 1 − λ_min/λ_mid ∈ [0,1]); None with fewer than 10 cracks.
pub fn least_scatter_plane(cracks: &[Crack]) -> Option<(f64, f64)> {
    if cracks.len() < 10 {
        return None;
    }
    let n = cracks.len() as f64;
    let mut m = Vec3::ZERO;
    for c in cracks {
        m += c.position_m;
    }
    m = m * (1.0 / n);
    let mut cov = [[0.0; 3]; 3];
    for c in cracks {
        let d = c.position_m - m;
        let d = [d.x, d.y, d.z];
        for i in 0..3 {
            for j in 0..3 {
                cov[i][j] += d[i] * d[j] / n;
            }
        }
    }
    let (vals, vecs) = sym_eigen(cov);
    let normal = vecs[0];
    // Angle between plane and axis = 90° − angle between normal and axis.
    let angle = 90.0 - normal.z.abs().clamp(0.0, 1.0).acos().to_degrees();
    let planarity = if vals[1] > 0.0 {
        1.0 - vals[0] / vals[1]
    } else {
        0.0
    };
    Some((angle, planarity))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::PairKind;
    use crate::solver::bonds::BondStatus;

    #[test]
    fn jacobi_recovers_known_eigenpairs() {
        let (vals, vecs) = sym_eigen([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 5.0]]);
        assert!(
            (vals[0] - 1.0).abs() < 1e-12
                && (vals[1] - 3.0).abs() < 1e-12
                && (vals[2] - 5.0).abs() < 1e-12
        );
        assert!(
            (vecs[0].x.abs() - 0.5f64.sqrt()).abs() < 1e-12
                && (vecs[2].z.abs() - 1.0).abs() < 1e-12
        );
    }

    #[test]
    fn a_45_degree_crack_sheet_is_found() {
        let mut cracks = Vec::new();
        for a in 0..20 {
            for b in 0..20 {
                let (u, w) = (a as f64 * 1e-3, b as f64 * 1e-3);
                // Plane containing the y axis, at 45° to z.
                let jitter = ((a * 7 + b * 13) % 5) as f64 * 1e-6;
                cracks.push(Crack {
                    step: 0,
                    time_s: 0.0,
                    position_m: Vec3::new(u + jitter, w, u),
                    normal: Vec3::ZERO,
                    status: BondStatus::BrokenShear,
                    kind: PairKind::RockRock,
                });
            }
        }
        let (angle, quality) = main_crack_plane(&cracks).unwrap();
        assert!((angle - 45.0).abs() < 0.5, "{angle}");
        assert!(quality > 0.99, "{quality}");
        let (angle, planarity) = least_scatter_plane(&cracks).unwrap();
        assert!((angle - 45.0).abs() < 0.5, "{angle}");
        assert!(planarity > 0.99);
    }

    #[test]
    fn slope_of_a_line() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [1.0, 3.0, 5.0, 7.0];
        assert_eq!(slope_where(&x, &y, |_, _| true), Some(2.0));
        assert_eq!(slope_where(&x, &y, |a, _| a > 2.5), None);
    }
}
