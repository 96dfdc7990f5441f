//! Box-counting (Minkowski–Bouligand) dimension of a point set: cover the set
//! with a grid of cubes (squares in 2D) of side `s`, count the occupied boxes
//! `N(s)`, and fit the straight line `log N = D·log(1/s) + c` by least squares
//! over the chosen sizes (Mandelbrot, *The Fractal Geometry of Nature*, 1982;
//! Falconer, *Fractal Geometry*, 3rd ed., §3.1). `D` is the slope, R² the
//! coefficient of determination of that fit.
//!
//! The crack set of an impact is the cloud of broken-bond contact points. It
//! is sampled at one point per crack, so the smallest meaningful box is about
//! one particle diameter (below it every crack is its own box and the count
//! saturates at the number of cracks, slope 0) and the largest a fraction of
//! the specimen (above it one box holds everything). [`crack_fit_sizes`] picks
//! sizes between those two limits. The study measured the fractal dimension
//! of the fragments' cracks by box counting on photographs (brief, bar
//! section); ours is the 3D dimension of the micro-crack cloud, which is a
//! different set: compare trends, not values.

use crate::vec3::Vec3;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Result of a box-counting fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FractalFit {
    /// Box-counting dimension D (slope of log N against log 1/s).
    pub dimension: f64,
    /// Coefficient of determination of the straight-line fit, 1.
    pub r_squared: f64,
    /// Box sizes used, m (or the unit of the points), ascending.
    pub box_sizes_m: Vec<f64>,
    /// Occupied boxes at each size.
    pub box_counts: Vec<u64>,
    /// Points counted.
    pub points: u64,
}

/// Least-squares line y = a + b·x: (slope b, R²). None with fewer than 2
/// points or no spread in x. R² = 1 when y has no spread and the fit is exact.
pub fn line_fit(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let n = x.len().min(y.len());
    if n < 2 {
        return None;
    }
    let nf = n as f64;
    let mx = x[..n].iter().sum::<f64>() / nf;
    let my = y[..n].iter().sum::<f64>() / nf;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let (dx, dy) = (x[k] - mx, y[k] - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    if sxx <= 0.0 {
        return None;
    }
    let b = sxy / sxx;
    let r2 = if syy > 0.0 {
        (sxy * sxy / (sxx * syy)).min(1.0)
    } else {
        1.0
    };
    (b.is_finite() && r2.is_finite()).then_some((b, r2))
}

/// Occupied boxes of side `s` of a grid anchored at `origin` (points given as
/// integer-cell keys; sorting makes the count deterministic).
fn count_boxes<const D: usize>(points: &[[f64; D]], origin: [f64; D], s: f64) -> u64 {
    let mut keys: Vec<[i64; D]> = points
        .iter()
        .map(|p| {
            let mut k = [0i64; D];
            for d in 0..D {
                k[d] = ((p[d] - origin[d]) / s).floor() as i64;
            }
            k
        })
        .collect();
    keys.sort_unstable();
    keys.dedup();
    keys.len() as u64
}

fn fit<const D: usize>(points: &[[f64; D]], origin: [f64; D], sizes: &[f64]) -> Option<FractalFit> {
    let mut sizes: Vec<f64> = sizes
        .iter()
        .copied()
        .filter(|s| s.is_finite() && *s > 0.0)
        .collect();
    sizes.sort_by(f64::total_cmp);
    sizes.dedup();
    if points.is_empty() || sizes.len() < 2 || points.iter().flatten().any(|v| !v.is_finite()) {
        return None;
    }
    let counts: Vec<u64> = sizes
        .iter()
        .map(|&s| count_boxes(points, origin, s))
        .collect();
    let x: Vec<f64> = sizes.iter().map(|s| (1.0 / s).ln()).collect();
    let y: Vec<f64> = counts.iter().map(|&c| (c as f64).ln()).collect();
    let (dimension, r_squared) = line_fit(&x, &y)?;
    Some(FractalFit {
        dimension,
        r_squared,
        box_sizes_m: sizes,
        box_counts: counts,
        points: points.len() as u64,
    })
}

/// Box-counting fit of 2D points on a grid anchored at `origin` over the box
/// sizes `sizes` (≥ 2 distinct positive sizes; None otherwise or for an empty
/// or non-finite set).
pub fn box_counting_2d(points: &[[f64; 2]], origin: [f64; 2], sizes: &[f64]) -> Option<FractalFit> {
    fit(points, origin, sizes)
}

/// Box-counting fit of 3D points on a grid anchored at `origin` (see
/// [`box_counting_2d`]).
pub fn box_counting_3d(points: &[Vec3], origin: Vec3, sizes: &[f64]) -> Option<FractalFit> {
    let p: Vec<[f64; 3]> = points.iter().map(|&v| v.into()).collect();
    fit(&p, origin.into(), sizes)
}

/// `count` sizes in geometric progression from `min` to `max` (both included).
pub fn geometric_sizes(min: f64, max: f64, count: usize) -> Vec<f64> {
    if count < 2 || !(min > 0.0 && max > min) {
        return vec![min];
    }
    let r = (max / min).ln() / (count - 1) as f64;
    (0..count).map(|k| min * (r * k as f64).exp()).collect()
}

/// Number of box sizes of a crack fit.
pub const CRACK_FIT_SIZES: usize = 7;

/// Box sizes for the crack set of a specimen: from one mean particle diameter
/// `particle_diameter_m` (the resolution of the model: one crack point per
/// bond) to a quarter of the smallest specimen dimension `specimen_size_m`
/// (above it a handful of boxes covers the set), in geometric progression.
/// Empty when the specimen is less than 4 particle diameters across (no
/// range to fit over).
pub fn crack_fit_sizes(particle_diameter_m: f64, specimen_size_m: f64) -> Vec<f64> {
    let max = 0.25 * specimen_size_m;
    if !(particle_diameter_m > 0.0 && max >= 2.0 * particle_diameter_m) {
        return Vec::new();
    }
    geometric_sizes(particle_diameter_m, max, CRACK_FIT_SIZES)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_has_dimension_one() {
        // 100,000 points on a segment of length 1 along a diagonal (not a grid line).
        let n = 100_000;
        let p: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let t = (i as f64 + 0.5) / n as f64;
                [0.8 * t, 0.6 * t]
            })
            .collect();
        let sizes = geometric_sizes(1.0 / 512.0, 1.0 / 8.0, 7);
        let f = box_counting_2d(&p, [0.0, 0.0], &sizes).unwrap();
        assert!((f.dimension - 1.0).abs() < 0.05, "D = {}", f.dimension);
        assert!(f.r_squared > 0.99);
        // The same line in 3D.
        let p3: Vec<Vec3> = p
            .iter()
            .map(|q| Vec3::new(q[0], q[1], 0.3 * q[0]))
            .collect();
        let f3 = box_counting_3d(&p3, Vec3::ZERO, &sizes).unwrap();
        assert!((f3.dimension - 1.0).abs() < 0.05, "D3 = {}", f3.dimension);
    }

    #[test]
    fn a_filled_plane_has_dimension_two() {
        let n = 600;
        let mut p = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                p.push([(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64]);
            }
        }
        let sizes = geometric_sizes(1.0 / 128.0, 1.0 / 4.0, 6);
        let f = box_counting_2d(&p, [0.0, 0.0], &sizes).unwrap();
        assert!((f.dimension - 2.0).abs() < 0.05, "D = {}", f.dimension);
        // A plane tilted in 3D is still 2-dimensional.
        let p3: Vec<Vec3> = p
            .iter()
            .map(|q| Vec3::new(q[0], q[1], 0.5 * q[0]))
            .collect();
        let f3 = box_counting_3d(&p3, Vec3::ZERO, &sizes).unwrap();
        assert!((f3.dimension - 2.0).abs() < 0.05, "D3 = {}", f3.dimension);
    }

    /// Centres of the level-`k` cells of the Sierpinski carpet in the unit square.
    fn carpet(k: u32) -> Vec<[f64; 2]> {
        let n = 3usize.pow(k);
        let kept = |mut i: usize, mut j: usize| {
            for _ in 0..k {
                if i % 3 == 1 && j % 3 == 1 {
                    return false;
                }
                i /= 3;
                j /= 3;
            }
            true
        };
        let mut p = Vec::new();
        for i in 0..n {
            for j in 0..n {
                if kept(i, j) {
                    p.push([(i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64]);
                }
            }
        }
        p
    }

    #[test]
    fn a_sierpinski_carpet_has_dimension_log8_over_log3() {
        // Level 6 (262,144 cells); boxes on the carpet's own scales 3^-1 .. 3^-5.
        let p = carpet(6);
        assert_eq!(p.len(), 8usize.pow(6));
        let sizes: Vec<f64> = (1..=5).map(|j| 3f64.powi(-j)).collect();
        let f = box_counting_2d(&p, [0.0, 0.0], &sizes).unwrap();
        let exact = 8f64.ln() / 3f64.ln();
        assert!(
            (f.dimension - exact).abs() < 0.05,
            "D = {} vs {exact}",
            f.dimension
        );
        // On its self-similar scales the count is 8^j exactly.
        for (j, c) in f.box_counts.iter().rev().enumerate() {
            assert_eq!(*c, 8u64.pow(j as u32 + 1));
        }
        // Off those scales (and on a shifted grid) the estimate stays close.
        let off = geometric_sizes(1.0 / 200.0, 1.0 / 5.0, 8);
        let g = box_counting_2d(&p, [-0.013, -0.007], &off).unwrap();
        assert!(
            (g.dimension - exact).abs() < 0.1,
            "D off-scale = {}",
            g.dimension
        );
    }

    #[test]
    fn degenerate_inputs_give_none_not_nan() {
        assert!(box_counting_2d(&[], [0.0, 0.0], &[0.1, 0.2]).is_none());
        assert!(box_counting_2d(&[[0.0, 0.0]], [0.0, 0.0], &[0.1]).is_none());
        assert!(box_counting_2d(&[[f64::NAN, 0.0]], [0.0, 0.0], &[0.1, 0.2]).is_none());
        // A single point: count 1 at every size, slope 0, an exact fit.
        let f = box_counting_2d(&[[0.3, 0.3]], [0.0, 0.0], &[0.1, 0.2]).unwrap();
        assert_eq!(f.dimension, 0.0);
        assert!(crack_fit_sizes(2e-3, 5e-3).is_empty());
        let s = crack_fit_sizes(2e-3, 25e-3);
        assert_eq!(s.len(), CRACK_FIT_SIZES);
        assert!((s[0] - 2e-3).abs() < 1e-15 && (s[6] - 6.25e-3).abs() < 1e-12);
    }
}
