//! Pore-size distributions: the pore shape, the ways a user describes pore
//! sizes (a mixture of log-normals in radius, or a measured T2 spectrum
//! mapped to radius by surface relaxivity), and the discrete distribution
//! ([`PoreSizeDistribution`]) that the freezing model works on.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::{ParamError, PoreError};
use crate::spectrum::T2Spectrum;
use frostrock_params::key;

/// Idealised pore shape: sets the surface-to-volume ratio S/V = a/r and the
/// volume of a wall film.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PoreShape {
    /// Sphere of radius r: S/V = 3/r.
    Sphere,
    /// Long cylinder of radius r: S/V = 2/r.
    Cylinder,
    /// Slit of half-aperture r: S/V = 1/r.
    Slit,
}

impl PoreShape {
    /// Shape factor a in S/V = a/r (sphere 3, cylinder 2, slit 1).
    pub fn surface_to_volume_factor(self) -> f64 {
        match self {
            PoreShape::Sphere => 3.0,
            PoreShape::Cylinder => 2.0,
            PoreShape::Slit => 1.0,
        }
    }

    /// Fraction of a pore's volume taken by a wall film of thickness h:
    /// sphere 1 − (1 − h/r)³, cylinder 1 − (1 − h/r)², slit h/r; 1 when h ≥ r.
    pub fn film_volume_fraction(self, radius_m: f64, film_m: f64) -> f64 {
        if film_m >= radius_m {
            return 1.0;
        }
        let core = 1.0 - film_m / radius_m;
        match self {
            PoreShape::Sphere => 1.0 - core * core * core,
            PoreShape::Cylinder => 1.0 - core * core,
            PoreShape::Slit => film_m / radius_m,
        }
    }
}

/// Default pore shape (cylinder: the geometry of the Brun et al. 1977
/// thermoporometry constants used by the freezing model).
pub const DEFAULT_PORE_SHAPE: PoreShape = PoreShape::Cylinder;

/// One log-normal component of a pore-size mixture (weights by volume).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LogNormalComponent {
    /// Median pore radius, µm.
    #[schemars(range(min = 1e-4, max = 1e4))]
    pub median_radius_um: f64,
    /// Standard deviation of ln(radius), 1 (0 = one pore size).
    #[schemars(range(min = 0.0, max = 5.0))]
    pub sigma_ln: f64,
    /// Share of the pore volume in this component, 1 (normalised over the
    /// mixture; the weights must not all be 0).
    #[schemars(range(min = 0.0, max = 1e6))]
    pub volume_weight: f64,
}

/// How the pore sizes are given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PoreSizes {
    /// A mixture of log-normal distributions in radius, weights by volume.
    LogNormal {
        /// The components (at least one).
        components: Vec<LogNormalComponent>,
        /// Number of radius bins of the discretisation.
        #[serde(default = "default_radius_bins")]
        #[schemars(range(min = 16, max = 4096))]
        radius_bins: usize,
    },
    /// From a T2 spectrum input (a `pore.invert` output): each T2 bin is a
    /// pore class of radius r = a·ρ2 / (1/T2 − 1/T2,bulk), its volume
    /// share the bin's amplitude share (Kleinberg 1996, Magn. Reson.
    /// Imaging 14, 761: fast-diffusion limit 1/T2 = 1/T2,b + ρ2·S/V).
    FromT2 {
        /// Surface relaxivity ρ2, µm/s.
        #[schemars(range(min = 0.1, max = 1000.0))]
        relaxivity_um_s: f64,
        /// Bulk-water T2 of the measurement, s.
        #[schemars(range(min = 0.01, max = 100.0))]
        t2_bulk_s: f64,
    },
}

/// Default number of radius bins of a log-normal mixture.
pub const DEFAULT_RADIUS_BINS: usize = 240;

fn default_radius_bins() -> usize {
    DEFAULT_RADIUS_BINS
}

/// Default pore sizes: the sandstone of the brief. A trimodal mixture chosen
/// (not fitted) so that, with ρ2 = 10 µm/s and cylinders, the 20 °C T2
/// spectrum falls mostly below 10 ms like the study's Table 2 (92.5 % /
/// 7.1 % / 0.2 %): medians 0.04, 0.6 and 4 µm.
pub fn default_pore_sizes() -> PoreSizes {
    PoreSizes::LogNormal {
        components: vec![
            LogNormalComponent {
                median_radius_um: 0.04,
                sigma_ln: 0.9,
                volume_weight: 0.92,
            },
            LogNormalComponent {
                median_radius_um: 0.6,
                sigma_ln: 0.5,
                volume_weight: 0.075,
            },
            LogNormalComponent {
                median_radius_um: 4.0,
                sigma_ln: 0.4,
                volume_weight: 0.005,
            },
        ],
        radius_bins: DEFAULT_RADIUS_BINS,
    }
}

impl PoreSizes {
    /// The rules of a log-normal mixture: at least one component, and
    /// weights that do not all vanish; `at` is this table's key.
    pub fn rules(&self, at: &str) -> Result<(), ParamError> {
        if let PoreSizes::LogNormal { components, .. } = self {
            if components.is_empty() {
                return Err(ParamError::new(
                    key(at, "components"),
                    "needs at least one component",
                ));
            }
            if components.iter().map(|c| c.volume_weight).sum::<f64>() <= 0.0 {
                return Err(ParamError::new(
                    key(at, "components"),
                    "volume weights sum to zero",
                ));
            }
        }
        Ok(())
    }
}

/// A discrete pore-size distribution: classes of radius with their share of
/// the pore volume, sorted by radius (ascending). An artifact field, kept
/// for plotting the unfrozen-water curve against pore size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PoreSizeDistribution {
    /// Pore shape the radii refer to.
    pub shape: PoreShape,
    /// Class radius (half-aperture for slits), m, ascending.
    pub radius_m: Vec<f64>,
    /// Share of the pore volume in each class, 1 (sums to 1).
    pub volume_fraction: Vec<f64>,
    /// Where the distribution came from.
    pub source: String,
}

/// Standard normal CDF Φ(x) = erfc(−x/√2)/2.
fn normal_cdf(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// Complementary error function, fractional error < 1.2e-7 (Chebyshev
/// fit, Press et al., *Numerical Recipes* 3rd ed., §6.2 `erfcc`).
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// Discretises a log-normal mixture. Components with σ = 0 become one class
/// at exactly their median; the others share a log-spaced grid over
/// median·e^(±4σ), each bin's weight the exact log-normal mass in it.
pub fn from_log_normal(
    components: &[LogNormalComponent],
    bins: usize,
    shape: PoreShape,
) -> PoreSizeDistribution {
    let total: f64 = components.iter().map(|c| c.volume_weight).sum();
    let mut classes: Vec<(f64, f64)> = Vec::new();
    let spread: Vec<&LogNormalComponent> = components
        .iter()
        .filter(|c| c.sigma_ln > 0.0 && c.volume_weight > 0.0)
        .collect();
    if !spread.is_empty() {
        let lo = spread
            .iter()
            .map(|c| (c.median_radius_um * 1e-6).ln() - 4.0 * c.sigma_ln)
            .fold(f64::INFINITY, f64::min);
        let hi = spread
            .iter()
            .map(|c| (c.median_radius_um * 1e-6).ln() + 4.0 * c.sigma_ln)
            .fold(f64::NEG_INFINITY, f64::max);
        let step = (hi - lo) / bins as f64;
        for b in 0..bins {
            let a = lo + step * b as f64;
            let e = a + step;
            let mut w = 0.0;
            for c in &spread {
                let mu = (c.median_radius_um * 1e-6).ln();
                w += c.volume_weight
                    * (normal_cdf((e - mu) / c.sigma_ln) - normal_cdf((a - mu) / c.sigma_ln));
            }
            if w > 0.0 {
                classes.push(((a + 0.5 * step).exp(), w));
            }
        }
        // Renormalise the ±4σ truncation so each component keeps its weight.
        let kept: f64 = classes.iter().map(|c| c.1).sum();
        let wanted: f64 = spread.iter().map(|c| c.volume_weight).sum();
        for c in &mut classes {
            c.1 *= wanted / kept;
        }
    }
    for c in components
        .iter()
        .filter(|c| c.sigma_ln == 0.0 && c.volume_weight > 0.0)
    {
        classes.push((c.median_radius_um * 1e-6, c.volume_weight));
    }
    classes.sort_by(|a, b| a.0.total_cmp(&b.0));
    PoreSizeDistribution {
        shape,
        radius_m: classes.iter().map(|c| c.0).collect(),
        volume_fraction: classes.iter().map(|c| c.1 / total).collect(),
        source: format!(
            "mixture of {} log-normal component(s) in radius",
            components.len()
        ),
    }
}

/// Maps a T2 spectrum to pore radii: r = a·ρ2/(1/T2 − 1/T2,b) (fast
/// diffusion, Kleinberg 1996). Bins with T2 ≥ T2,b (bulk-like) take
/// r = a·ρ2·T2 and are counted in the returned note.
pub fn from_t2_spectrum(
    spectrum: &T2Spectrum,
    relaxivity_um_s: f64,
    t2_bulk_s: f64,
    shape: PoreShape,
) -> Result<(PoreSizeDistribution, Option<String>), PoreError> {
    let rho = relaxivity_um_s * 1e-6;
    let a = shape.surface_to_volume_factor();
    if spectrum.t2_s.len() != spectrum.amplitude.len() {
        return Err(PoreError::input(
            "t2_spectrum",
            format!(
                "{} T2 values but {} amplitudes",
                spectrum.t2_s.len(),
                spectrum.amplitude.len()
            ),
        ));
    }
    if let Some(i) = spectrum
        .t2_s
        .iter()
        .zip(&spectrum.amplitude)
        .position(|(t, v)| !(t.is_finite() && *t > 0.0 && v.is_finite()))
    {
        return Err(PoreError::input(
            "t2_spectrum",
            format!("bin {i}: T2 must be finite and > 0 and the amplitude finite"),
        ));
    }
    let total: f64 = spectrum.amplitude.iter().filter(|v| **v > 0.0).sum();
    if !(total > 0.0) {
        return Err(PoreError::input(
            "t2_spectrum",
            "the spectrum has no positive amplitude: no pore sizes can be derived from it",
        ));
    }
    let mut bulk_like = 0usize;
    let mut classes: Vec<(f64, f64)> = Vec::new();
    for (&t2, &amp) in spectrum.t2_s.iter().zip(&spectrum.amplitude) {
        if amp <= 0.0 {
            continue;
        }
        let surface_rate = 1.0 / t2 - 1.0 / t2_bulk_s;
        let r = if surface_rate > 0.0 {
            a * rho / surface_rate
        } else {
            bulk_like += 1;
            a * rho * t2
        };
        classes.push((r, amp / total));
    }
    classes.sort_by(|x, y| x.0.total_cmp(&y.0));
    let note = (bulk_like > 0).then(|| {
        format!(
            "{bulk_like} T2 bin(s) at or above T2,bulk = {t2_bulk_s} s: radius taken as a·ρ2·T2 (no bulk correction)"
        )
    });
    Ok((
        PoreSizeDistribution {
            shape,
            radius_m: classes.iter().map(|c| c.0).collect(),
            volume_fraction: classes.iter().map(|c| c.1).collect(),
            source: format!(
                "T2 spectrum via ρ2 = {relaxivity_um_s} µm/s, T2,bulk = {t2_bulk_s} s, {shape:?}"
            ),
        },
        note,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_normal_mass_and_median() {
        let c = [LogNormalComponent {
            median_radius_um: 1.0,
            sigma_ln: 0.5,
            volume_weight: 1.0,
        }];
        let d = from_log_normal(&c, 400, PoreShape::Cylinder);
        let sum: f64 = d.volume_fraction.iter().sum();
        assert!((sum - 1.0).abs() < 1e-12);
        // Half the volume lies below the median.
        let below: f64 = d
            .radius_m
            .iter()
            .zip(&d.volume_fraction)
            .filter(|(r, _)| **r < 1e-6)
            .map(|(_, w)| w)
            .sum();
        assert!((below - 0.5).abs() < 0.01, "{below}");
    }

    #[test]
    fn erfc_values() {
        assert!((erfc(0.0) - 1.0).abs() < 1e-7);
        assert!((erfc(1.0) - 0.157_299_207).abs() < 1e-7);
        assert!((erfc(-1.0) - 1.842_700_793).abs() < 1e-7);
    }

    #[test]
    fn film_fractions() {
        assert_eq!(PoreShape::Cylinder.film_volume_fraction(1.0, 2.0), 1.0);
        assert!((PoreShape::Cylinder.film_volume_fraction(10.0, 1.0) - 0.19).abs() < 1e-12);
        assert!((PoreShape::Slit.film_volume_fraction(10.0, 1.0) - 0.1).abs() < 1e-12);
        assert!((PoreShape::Sphere.film_volume_fraction(10.0, 1.0) - 0.271).abs() < 1e-12);
    }
}
