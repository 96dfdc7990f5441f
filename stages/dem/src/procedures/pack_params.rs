//! Parameters of `dem.pack` (geometry, radii, counts, packing targets,
//! material) with their defaults and ranges, and the count plan: how many rock
//! and water particles the porosity and the pore stage's water state ask for
//! (n·S = N_w·V̄_w / (N_r·V̄_r + N_w·V̄_w) of the particle volume φ·V_cyl), and
//! what to do when a requested count does not fit the cylinder.

use crate::error::{DemError, ParamError};
use crate::material::MaterialParams;
use crate::particles::sphere_volume;
use crate::solver::KernelChoice;
use crate::specimen::Cylinder;
use frostrock_params::{key, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default cylinder radius, mm (brief: 25 mm).
pub const DEFAULT_RADIUS_MM: f64 = 25.0;
/// Default cylinder height, mm (brief: 50 mm).
pub const DEFAULT_HEIGHT_MM: f64 = 50.0;
/// Default rock radii, mm (brief: 1.0–1.2 mm).
pub const DEFAULT_ROCK_RADII_MM: [f64; 2] = [1.0, 1.2];
/// Default water radii, mm (brief: 0.80–0.95 mm).
pub const DEFAULT_WATER_RADII_MM: [f64; 2] = [0.80, 0.95];
/// Default rock porosity (brief, helium: 8.59 %).
pub const DEFAULT_ROCK_POROSITY: f64 = 0.0859;
/// Default degree of saturation of the pores (vacuum-saturated: 1).
pub const DEFAULT_SATURATION: f64 = 1.0;
/// Default solid fraction of the particle assembly before the servo.
pub const DEFAULT_SOLID_FRACTION: f64 = 0.58;
/// Largest solid fraction a random sphere packing reaches (random close packing).
pub const MAX_SOLID_FRACTION: f64 = 0.64;
/// Default target isotropic stress, MPa (Potyondy & Cundall 2004: 0.1 MPa).
pub const DEFAULT_ISOTROPIC_STRESS_MPA: f64 = 0.1;
/// Default tolerance of the isotropic stress reached, fraction of the target
/// (±10 %: 0.01 MPa at the default target, against bond strengths of tens of MPa).
pub const DEFAULT_STRESS_TOLERANCE: f64 = 0.1;
/// Default bond gap tolerance as a fraction of the mean radius.
pub const DEFAULT_BOND_GAP_FRACTION: f64 = 0.02;
/// Default radius-expansion steps.
pub const DEFAULT_EXPANSION_STEPS: u64 = 3000;

/// A named material set of the brief, chosen instead of writing the `material` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MaterialPreset {
    /// [`MaterialParams::brief_saturated`] (rock-rock bond 9.0 GPa, 40 MPa).
    BriefSaturated,
    /// [`MaterialParams::brief_dry`] (rock-rock bond 4.23 GPa, 80 MPa).
    BriefDry,
}

/// What to do when a requested count and radii cannot fit the cylinder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RadiusPolicy {
    /// Stop with an error that names both honest choices.
    Reject,
    /// Keep the count, scale all radii down until they fit (said in the notes).
    ScaleToFit,
}

/// Parameters of `dem.pack`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PackParams {
    /// Cylinder radius, mm.
    #[schemars(range(min = 1.0, max = 1000.0))]
    pub radius_mm: f64,
    /// Cylinder height, mm.
    #[schemars(range(min = 1.0, max = 2000.0))]
    pub height_mm: f64,
    /// Rock radii `[min, max]`, mm, uniform (min ≤ max).
    #[schemars(inner(range(min = 1e-3, max = 100.0)))]
    pub rock_radii_mm: [f64; 2],
    /// Water radii `[min, max]`, mm, uniform (min ≤ max).
    #[schemars(inner(range(min = 1e-3, max = 100.0)))]
    pub water_radii_mm: [f64; 2],
    /// Rock porosity n as a fraction.
    #[schemars(range(min = 0.0, max = 1.0))]
    pub rock_porosity: f64,
    /// Degree of saturation S of the pores, fraction.
    #[schemars(range(min = 0.0, max = 1.0))]
    pub saturation: f64,
    /// Solid fraction φ of the assembly the counts are derived from.
    #[schemars(range(min = 0.3, max = MAX_SOLID_FRACTION))]
    pub solid_fraction: f64,
    /// Rock count; None = from geometry, radii and porosity.
    pub rock_count: Option<u64>,
    /// Water count; None = from geometry, radii and porosity.
    pub water_count: Option<u64>,
    /// What to do when given counts do not fit.
    pub radius_policy: RadiusPolicy,
    /// Multiplier on all requested radii; at most a quarter of the
    /// cylinder's radius and height for the largest particle.
    #[schemars(range(min = 0.05, max = 20.0))]
    pub radius_scale: f64,
    /// Target isotropic stress, MPa.
    #[schemars(range(min = 0.001, max = 100.0))]
    pub isotropic_stress_mpa: f64,
    /// Accepted deviation of the settled mean stress from the target, as a fraction of it.
    #[schemars(range(min = 0.01, max = 0.5))]
    pub stress_tolerance: f64,
    /// Bond gap tolerance as a fraction of the mean radius.
    #[schemars(range(min = 0.0, max = 0.5))]
    pub bond_gap_fraction: f64,
    /// Radius-expansion steps.
    #[schemars(range(min = 100, max = 1000000))]
    pub expansion_steps: u64,
    /// Kernel of the solver's hot loops: `auto` (default: the fastest the
    /// CPU has), `scalar`, `avx2` or `avx512`; the same bits whichever runs.
    #[serde(skip_serializing_if = "KernelChoice::is_auto")]
    pub kernel: KernelChoice,
    /// Material; ignored when `material_preset` is given.
    pub material: MaterialParams,
    /// A named material set (`brief_saturated` or `brief_dry`) that replaces
    /// `material`; none: `material` is used.
    pub material_preset: Option<MaterialPreset>,
}

impl Default for PackParams {
    fn default() -> Self {
        PackParams {
            radius_mm: DEFAULT_RADIUS_MM,
            height_mm: DEFAULT_HEIGHT_MM,
            rock_radii_mm: DEFAULT_ROCK_RADII_MM,
            water_radii_mm: DEFAULT_WATER_RADII_MM,
            rock_porosity: DEFAULT_ROCK_POROSITY,
            saturation: DEFAULT_SATURATION,
            solid_fraction: DEFAULT_SOLID_FRACTION,
            rock_count: None,
            water_count: None,
            radius_policy: RadiusPolicy::Reject,
            radius_scale: 1.0,
            isotropic_stress_mpa: DEFAULT_ISOTROPIC_STRESS_MPA,
            stress_tolerance: DEFAULT_STRESS_TOLERANCE,
            bond_gap_fraction: DEFAULT_BOND_GAP_FRACTION,
            expansion_steps: DEFAULT_EXPANSION_STEPS,
            kernel: KernelChoice::Auto,
            material: MaterialParams::default(),
            material_preset: None,
        }
    }
}

/// Mean volume of a sphere with radius uniform in [a, b]: (π/3)·(b⁴ − a⁴)/(b − a), m³.
pub fn mean_sphere_volume(a: f64, b: f64) -> f64 {
    if b - a < 1e-15 * b.max(1e-300) {
        return sphere_volume(a);
    }
    std::f64::consts::PI / 3.0 * (b.powi(4) - a.powi(4)) / (b - a)
}

impl Validate for PackParams {
    /// Radii ordered (min ≤ max) and particles small enough to resolve the
    /// cylinder (four largest radii across its radius and height).
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        for (k, r) in [
            ("rock_radii_mm", self.rock_radii_mm),
            ("water_radii_mm", self.water_radii_mm),
        ] {
            if r[1] < r[0] {
                return Err(ParamError::new(
                    key(at, k),
                    format!("needs min ≤ max, got {r:?}"),
                ));
            }
        }
        let largest = self.rock_radii_mm[1].max(self.water_radii_mm[1]) * self.radius_scale;
        if 4.0 * largest > self.radius_mm.min(self.height_mm) {
            return Err(ParamError::new(
                key(at, "radius_scale"),
                format!("particles of radius up to {largest} mm cannot resolve a cylinder of radius {} mm × {} mm", self.radius_mm, self.height_mm),
            ));
        }
        Ok(())
    }
}

impl PackParams {
    /// The material the packing uses: the preset's when one is named, else `material`.
    pub fn effective_material(&self) -> MaterialParams {
        match self.material_preset {
            Some(MaterialPreset::BriefSaturated) => MaterialParams::brief_saturated(),
            Some(MaterialPreset::BriefDry) => MaterialParams::brief_dry(),
            None => self.material.clone(),
        }
    }

    /// The cylinder in SI.
    pub fn cylinder(&self) -> Cylinder {
        Cylinder {
            radius_m: self.radius_mm * 1e-3,
            height_m: self.height_mm * 1e-3,
        }
    }
}

/// Counts and radius scale after the fit rule; notes say what was decided.
pub fn plan_counts(p: &PackParams, notes: &mut Vec<String>) -> Result<(u64, u64, f64), DemError> {
    let v = p.cylinder().volume_m3();
    let mv = |r: [f64; 2], s: f64| mean_sphere_volume(r[0] * 1e-3 * s, r[1] * 1e-3 * s);
    let ns = p.rock_porosity * p.saturation;
    let derived = |s: f64| {
        let vp = p.solid_fraction * v;
        let nw = (ns * vp / mv(p.water_radii_mm, s)).round() as u64;
        let nr = ((1.0 - ns) * vp / mv(p.rock_radii_mm, s)).round() as u64;
        (nr, nw)
    };
    if p.rock_count.is_none() && p.water_count.is_none() {
        let (nr, nw) = derived(p.radius_scale);
        notes.push(format!(
            "counts derived from geometry, radii, solid fraction {} and water volume share n·S = {:.4}: {nr} rock, {nw} water",
            p.solid_fraction, ns
        ));
        return Ok((nr, nw, p.radius_scale));
    }
    let (dr, dw) = derived(p.radius_scale);
    let nr = p.rock_count.unwrap_or(dr);
    let nw = p.water_count.unwrap_or(dw);
    let need =
        |s: f64| (nr as f64 * mv(p.rock_radii_mm, s) + nw as f64 * mv(p.water_radii_mm, s)) / v;
    let phi = need(p.radius_scale);
    if phi <= MAX_SOLID_FRACTION {
        if phi > p.solid_fraction * 1.05 || phi < p.solid_fraction * 0.7 {
            notes.push(format!(
                "the requested counts give a solid fraction {phi:.3} (requested {})",
                p.solid_fraction
            ));
        }
        return Ok((nr, nw, p.radius_scale));
    }
    let scale = p.radius_scale * (p.solid_fraction / phi).cbrt();
    let msg = format!(
        "{nr} rock and {nw} water particles with these radii need a solid fraction {phi:.2} of the {:.0} mm³ cylinder, above the {MAX_SOLID_FRACTION} of random close packing. \
         Honest choices: keep the radii and take about {} particles ({dr} rock, {dw} water), or keep the count and scale all radii by {scale:.3} (1/{:.2}); \
         set radius_policy = \"scale_to_fit\" for the second",
        v * 1e9,
        dr + dw,
        p.radius_scale / scale
    );
    match p.radius_policy {
        RadiusPolicy::Reject => Err(DemError::Impossible {
            parameter: "rock_count".into(),
            message: msg,
        }),
        RadiusPolicy::ScaleToFit => {
            notes.push(format!(
                "requested count kept, radii scaled by {scale:.4} (1/{:.3}) to fit at solid fraction {}; the study's radii would give about {} particles",
                p.radius_scale / scale,
                p.solid_fraction,
                dr + dw
            ));
            Ok((nr, nw, scale))
        }
    }
}
