//! The slab search of the main crack detector: the background volume (a
//! z-axis cylinder filled with Halton points), the hemisphere and local
//! grids of normals, the densest slab for one normal, the crack spacing.

use crate::specimen::Cylinder;
use crate::vec3::Vec3;
use rayon::prelude::*;

/// Local grid: steps of this many degrees, ± `FINE_STEPS` of them.
const FINE_STEP_DEG: f64 = 0.5;
const FINE_STEPS: i32 = 8;
/// Halton points of the background volume.
pub(super) const REFERENCE_POINTS: usize = 20_000;
/// Largest number of cracks used for the spacing estimate.
const SPACING_SAMPLE: usize = 1000;

/// Best offset for one normal: (score, offset of the slab centre).
pub(super) fn slab_search(
    pts: &[Vec3],
    refs: &[Vec3],
    dom: &Domain,
    nv: Vec3,
    h: f64,
) -> (f64, f64) {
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
pub(super) fn median_spacing(pts: &[Vec3]) -> f64 {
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
pub(super) fn hemisphere(n: usize) -> Vec<Vec3> {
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
pub(super) fn local_grid(n0: Vec3) -> Vec<Vec3> {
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
pub(super) struct Domain {
    cx: f64,
    cy: f64,
    r: f64,
    z0: f64,
    z1: f64,
}

impl Domain {
    pub(super) fn new(pts: &[Vec3], cyl: Option<Cylinder>, h: f64) -> Self {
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

    pub(super) fn volume(&self) -> f64 {
        std::f64::consts::PI * self.r * self.r * (self.z1 - self.z0)
    }

    /// Area of the plane n·x = d inside the cylinder, from the Halton share
    /// of the slab of half-width h around it: A ≈ f·V/(2h).
    pub(super) fn section_area(&self, nv: Vec3, d: f64, h: f64) -> f64 {
        let refs = self.halton_points(REFERENCE_POINTS / 4);
        let f =
            refs.iter().filter(|p| (nv.dot(**p) - d).abs() <= h).count() as f64 / refs.len() as f64;
        f * self.volume() / (2.0 * h)
    }

    pub(super) fn size(&self) -> f64 {
        self.r.max(self.z1 - self.z0)
    }

    /// Range of n·x over the cylinder, widened by h.
    pub(super) fn projection_range(&self, nv: Vec3, h: f64) -> (f64, f64) {
        let c = nv.dot(Vec3::new(self.cx, self.cy, 0.5 * (self.z0 + self.z1)));
        let half =
            self.r * (1.0 - nv.z * nv.z).max(0.0).sqrt() + 0.5 * (self.z1 - self.z0) * nv.z.abs();
        (c - half - h, c + half + h)
    }

    /// The first `n` Halton points (bases 2, 3, 5) of the bounding box that
    /// fall inside the cylinder.
    pub(super) fn halton_points(&self, n: usize) -> Vec<Vec3> {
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
pub(super) fn halton(mut i: u64, b: u64) -> f64 {
    let (mut f, mut r) = (1.0, 0.0);
    while i > 0 {
        f /= b as f64;
        r += f * (i % b) as f64;
        i /= b;
    }
    r
}
