//! Curve and crack analysis: least-squares slopes, main crack plane from
//! the crack cloud (the robust slab search of [`crate::crack_plane`]; the
//! least-scatter plane of all cracks kept for comparison).

use crate::eigen::sym_eigen;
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
