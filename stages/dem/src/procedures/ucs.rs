//! `dem.ucs`: uniaxial compression between two frictionless platens moving at
//! a constant strain rate, with a quasi-static check and optional density
//! scaling.
//!
//! Measures (ISRM suggested method for UCS and deformability, 1979/2007):
//! axial stress σ = F_platen/(π·R²) (mean of both platens), axial strain
//! ε_a = ΔH/H0 from the platen gap, lateral strain ε_l = ΔR/R0 from the mean
//! radial position of the rock particles of the outer shell in the middle
//! third of the height (the skeleton, where a lab glues its gauges); E from the least-squares slope of σ(ε_a) over the brief's
//! 0.05–0.15 % window and the tangent at 50 % of peak (40–60 % band before the
//! peak); Poisson's ratio ν = −dε_l/dε_a over that band.

use crate::analysis::{main_crack_plane, slope_where};
use crate::error::DemError;
use crate::material::MaterialParams;
use crate::observer::DemObserver;
use crate::solver::bonds::BondStatus;
use crate::solver::mass_scaling::MassScaling;
use crate::solver::measure::relax;
use crate::solver::walls::{Wall, WallShape};
use crate::solver::{Crack, KernelChoice, Solver, SolverConfig};
use crate::specimen::Specimen;
use crate::vec3::Vec3;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default axial strain rate, 1/s (quasi-static for the brief's specimen: the
/// strain to peak takes hundreds of wave transits).
pub const DEFAULT_STRAIN_RATE: f64 = 1.0;
/// Default largest axial strain before stopping.
pub const DEFAULT_MAX_STRAIN: f64 = 0.03;
/// Default stop: stress fallen below this fraction of the peak after it.
pub const DEFAULT_POST_PEAK_FRACTION: f64 = 0.7;
/// Default quasi-static tolerance on the platen stress mismatch.
pub const DEFAULT_QUASI_STATIC_TOLERANCE: f64 = 0.05;
/// Largest relaxation against the platens before the loading, steps (it ends
/// earlier at an unbalanced-force ratio of 1e-3).
pub const RELAX_STEPS: u64 = 5000;
/// A stress below this share of the strongest bond strength is seating, not
/// a peak, for the post-peak stop.
pub const SEATING_FRACTION: f64 = 1e-3;
/// Default number of curve samples over the run.
pub const DEFAULT_SAMPLES: u64 = 400;

/// Parameters of `dem.ucs`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct UcsParams {
    /// Axial strain rate, 1/s.
    #[schemars(range(min = 0.0001, max = 100.0))]
    pub strain_rate_per_s: f64,
    /// Stop at this axial strain.
    #[schemars(range(min = 0.0001, max = 0.5))]
    pub max_axial_strain: f64,
    /// Stop when the stress has fallen below this fraction of the peak.
    #[schemars(range(min = 0.0, max = 0.99))]
    pub post_peak_fraction: f64,
    /// Local damping α.
    #[schemars(range(min = 0.0, max = 0.99))]
    pub damping: f64,
    /// Mass multiplier of density scaling (1 = none): the time step grows
    /// by √s, the wave speed falls by √s.
    #[schemars(range(min = 1.0, max = 1000000.0))]
    pub density_scale: f64,
    /// Time-step gain of selective mass scaling (1 = none): the particles
    /// whose own critical step is below this times the smallest (at 65,000
    /// saturated particles: the light, ice-stiffened water particles) get
    /// just enough inertial mass to reach it, so the run takes 1/gain of the
    /// steps; the added mass is reported (the DEM solver's mass scaling).
    #[schemars(range(min = 1.0, max = 4.0))]
    pub mass_scaling_gain: f64,
    /// Kernel of the solver's hot loops: `auto` (default: the fastest the
    /// CPU has), `scalar`, `avx2` or `avx512`; the same bits whichever runs.
    #[serde(skip_serializing_if = "KernelChoice::is_auto")]
    pub kernel: KernelChoice,
    /// Largest accepted platen stress mismatch |σ_top − σ_bottom|/σ before the peak.
    #[schemars(range(min = 1e-6, max = 1.0))]
    pub quasi_static_tolerance: f64,
    /// Curve samples over the run.
    #[schemars(range(min = 20, max = 100000))]
    pub samples: u64,
    /// The strain rate the test stands for in the bond strengths' rate law, 1/s. None: the lab's
    /// quasi-static test, whatever `strain_rate_per_s` the DEM loads at (a numerical
    /// device that keeps the run short while inertia stays negligible, see the quasi-static check),
    /// so the strengths keep their static values. Give it to test a dynamic loading, e.g. 100 /s
    /// with `strain_rate_per_s = 100`.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schemars(range(min = 0.0, max = 1e6))]
    pub represented_strain_rate_per_s: Option<f64>,
    /// Material to test with; None = the specimen's.
    pub material: Option<MaterialParams>,
}

impl Default for UcsParams {
    fn default() -> Self {
        UcsParams {
            strain_rate_per_s: DEFAULT_STRAIN_RATE,
            max_axial_strain: DEFAULT_MAX_STRAIN,
            post_peak_fraction: DEFAULT_POST_PEAK_FRACTION,
            damping: crate::solver::DEFAULT_DAMPING,
            density_scale: 1.0,
            mass_scaling_gain: 1.0,
            kernel: KernelChoice::Auto,
            quasi_static_tolerance: DEFAULT_QUASI_STATIC_TOLERANCE,
            samples: DEFAULT_SAMPLES,
            represented_strain_rate_per_s: None,
            material: None,
        }
    }
}

impl Validate for UcsParams {}

/// The stress-strain curve, one entry per sample.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
pub struct UcsCurve {
    /// Simulated time, s.
    pub time_s: Vec<f64>,
    /// Axial strain (shortening positive).
    pub axial_strain: Vec<f64>,
    /// Lateral strain (expansion positive).
    pub lateral_strain: Vec<f64>,
    /// Axial stress, mean of both platens, Pa (compression positive).
    pub axial_stress_pa: Vec<f64>,
    /// Top platen stress, Pa.
    pub top_stress_pa: Vec<f64>,
    /// Bottom platen stress, Pa.
    pub bottom_stress_pa: Vec<f64>,
    /// Cumulative tensile cracks.
    pub tensile_cracks: Vec<u64>,
    /// Cumulative shear cracks.
    pub shear_cracks: Vec<u64>,
}

/// Result of `dem.ucs`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct UcsResult {
    /// The curve.
    pub curve: UcsCurve,
    /// Peak axial stress, Pa.
    pub peak_stress_pa: f64,
    /// Axial strain at the peak.
    pub strain_at_peak: f64,
    /// E from the 0.05–0.15 % strain window, Pa (None: too few samples there).
    pub youngs_modulus_window_pa: Option<f64>,
    /// Tangent E at 50 % of peak, Pa.
    pub youngs_modulus_50_pa: Option<f64>,
    /// Poisson's ratio over the 40–60 % of peak band.
    pub poisson_ratio: Option<f64>,
    /// Tensile cracks at the end.
    pub tensile_cracks: u64,
    /// Shear cracks at the end.
    pub shear_cracks: u64,
    /// Angle between the main crack plane and the axis, degrees.
    pub main_crack_angle_deg: Option<f64>,
    /// Quality of the main crack plane, [0, 1]: the share of the cracks on
    /// it beyond a uniform spread ([`crate::crack_plane::find_main_crack`]).
    pub crack_planarity: Option<f64>,
    /// Largest platen stress mismatch before the peak (above 20 % of peak).
    pub platen_mismatch: f64,
    /// Whether `platen_mismatch` is within the tolerance.
    pub quasi_static: bool,
    /// Density scale used (1 = none).
    pub density_scale: f64,
    /// What selective mass scaling did (gain 1: nothing).
    #[serde(default)]
    pub mass_scaling: MassScaling,
    /// Strain rate, 1/s.
    pub strain_rate_per_s: f64,
    /// Mechanical steps of the loading.
    pub steps: u64,
    /// Steps of the relaxation against the platens before the loading
    /// (at most [`RELAX_STEPS`]; not in `steps`).
    #[serde(default)]
    pub relaxation_steps: u64,
    /// Time step, s.
    pub time_step_s: f64,
    /// Cracks (broken bonds) in order.
    pub cracks: Vec<Crack>,
    /// Notes.
    pub notes: Vec<String>,
}

/// A solver on a specimen with two platens touching its ends, running
/// `kernel`.
pub fn loaded_solver(
    spec: &Specimen,
    material: &MaterialParams,
    damping: f64,
    density_scale: f64,
    mass_scaling_gain: f64,
    kernel: KernelChoice,
) -> Result<(Solver, f64, f64), DemError> {
    let p = &spec.particles;
    let (zlo, zhi) = crate::specimen::body_extent_m(p, &spec.bonds);
    let e_wall = material.rock_rock.contact_modulus_gpa * 1e9;
    let walls = vec![
        Wall::new(
            WallShape::Plane {
                point_m: Vec3::new(0.0, 0.0, zlo),
                normal: Vec3::new(0.0, 0.0, 1.0),
            },
            e_wall,
        ),
        Wall::new(
            WallShape::Plane {
                point_m: Vec3::new(0.0, 0.0, zhi),
                normal: Vec3::new(0.0, 0.0, -1.0),
            },
            e_wall,
        ),
    ];
    let mut cfg = SolverConfig::for_particles(p);
    cfg.damping = damping;
    cfg.mass_scale = density_scale;
    cfg.mass_scaling_gain = mass_scaling_gain;
    cfg.kernel = kernel;
    let s = Solver::new(
        p.clone(),
        spec.bonds.clone(),
        walls,
        material.clone(),
        spec.bond_state(),
        cfg,
    )?;
    Ok((s, zlo, zhi))
}

fn platen_gap(s: &Solver) -> f64 {
    match (s.state.walls[0].shape, s.state.walls[1].shape) {
        (WallShape::Plane { point_m: a, .. }, WallShape::Plane { point_m: b, .. }) => b.z - a.z,
        _ => 0.0,
    }
}

/// Run the uniaxial compression test.
pub fn ucs(
    params: &UcsParams,
    spec: &Specimen,
    obs: &mut dyn DemObserver,
) -> Result<UcsResult, DemError> {
    params.validate()?;
    let material = params
        .material
        .clone()
        .unwrap_or_else(|| spec.material.clone());
    let (mut s, _, _) = loaded_solver(
        spec,
        &material,
        params.damping,
        params.density_scale,
        params.mass_scaling_gain,
        params.kernel,
    )?;
    let mut notes = Vec::new();
    if let Some(r) = params.represented_strain_rate_per_s {
        s.state.set_strain_rate(r);
        if material.rate_acts() {
            notes.push(format!(
                "bond strengths at the rate law's value for {r} /s (rock ×{:.3}, ice ×{:.3})",
                material.rate.rock_factor(r),
                material.ice_bonds.rate_factor(r)
            ));
        }
    } else if material.rate_acts() {
        notes.push("quasi-static: the bond strengths keep their static values (the test stands for the lab's, whatever rate the DEM loads at)".into());
    }
    // Let the locked-in packing stress settle against the platens first.
    let relaxation_steps = relax(&mut s, 1e-3, RELAX_STEPS)?;
    let h0 = platen_gap(&s);
    let r0 = spec.cylinder.radius_m;
    let area = std::f64::consts::PI * r0 * r0;
    // Lateral gauge: outer shell, middle third.
    let radii = &s.state.particles.radius_m;
    let r_max = radii.iter().cloned().fold(0.0, f64::max);
    let zmid = match s.state.walls[0].shape {
        WallShape::Plane { point_m, .. } => point_m.z + 0.5 * h0,
        _ => 0.5 * h0,
    };
    let rho = |x: Vec3| (x.x * x.x + x.y * x.y).sqrt();
    // Gauged on the skeleton, as strain gauges glued to the rock are: pore
    // water particles (liquid ones carry no shear and are squeezed out at
    // the surface) do not count.
    let shell: Vec<usize> = (0..s.state.particles.len())
        .filter(|&i| {
            let x = s.state.particles.position_m[i];
            s.state.particles.phase[i] == crate::particles::Phase::Rock
                && rho(x) > r0 - 2.5 * r_max
                && (x.z - zmid).abs() < h0 / 6.0
        })
        .collect();
    let shell_r0 = shell
        .iter()
        .map(|&i| rho(s.state.particles.position_m[i]))
        .sum::<f64>()
        / shell.len().max(1) as f64;
    let v = params.strain_rate_per_s * h0;
    s.state.walls[0].velocity_m_per_s = Vec3::new(0.0, 0.0, 0.5 * v);
    s.state.walls[1].velocity_m_per_s = Vec3::new(0.0, 0.0, -0.5 * v);
    let t_end = params.max_axial_strain / params.strain_rate_per_s;
    let seating_pa = SEATING_FRACTION
        * s.state.table.pairs[0]
            .tensile_pa
            .max(s.state.table.pairs[2].tensile_pa);
    let est_steps = (t_end / s.state.dt_s).ceil() as u64;
    let every = (est_steps / params.samples).max(1);
    let mut c = UcsCurve::default();
    let mut peak = 0.0f64;
    let mut peak_k = 0usize;
    let start = s.state.step;
    let mut cursor = 0usize;
    let (mut nt, mut ns) = (0u64, 0u64);
    loop {
        s.step()?;
        let k = s.state.step - start;
        if k % every != 0 {
            continue;
        }
        for cr in &s.state.cracks[cursor..] {
            if cr.status == BondStatus::BrokenTensile {
                nt += 1
            } else {
                ns += 1
            }
        }
        cursor = s.state.cracks.len();
        let eps = (h0 - platen_gap(&s)) / h0;
        let top = s.state.walls[1].normal_force_n / area;
        let bot = s.state.walls[0].normal_force_n / area;
        let sig = 0.5 * (top + bot);
        let rl = shell
            .iter()
            .map(|&i| rho(s.state.particles.position_m[i]))
            .sum::<f64>()
            / shell.len().max(1) as f64;
        let lat = if shell.is_empty() {
            0.0
        } else {
            (rl - shell_r0) / shell_r0
        };
        c.time_s.push(s.state.time_s);
        c.axial_strain.push(eps);
        c.lateral_strain.push(lat);
        c.axial_stress_pa.push(sig);
        c.top_stress_pa.push(top);
        c.bottom_stress_pa.push(bot);
        c.tensile_cracks.push(nt);
        c.shear_cracks.push(ns);
        if sig > peak {
            peak = sig;
            peak_k = c.axial_stress_pa.len() - 1;
        }
        obs.sample(
            "dem.ucs",
            s.state.time_s,
            &[
                ("axial_strain", eps),
                ("lateral_strain", lat),
                ("axial_stress_pa", sig),
                ("tensile_cracks", nt as f64),
                ("shear_cracks", ns as f64),
            ],
        );
        obs.progress("dem.ucs", k, Some(est_steps), s.state.time_s);
        let every_snap = obs.snapshot_interval();
        if every_snap > 0 && (c.time_s.len() as u64).is_multiple_of(every_snap) {
            crate::observer::offer_snapshot(obs, "dem.ucs", &s);
        }
        // A peak counts once it is more than seating: a loose particle
        // pushed in by a platen gives kPa where a rock's peak is MPa.
        if eps >= params.max_axial_strain
            || (peak > seating_pa
                && sig < params.post_peak_fraction * peak
                && eps > 1.2 * c.axial_strain[peak_k])
        {
            break;
        }
    }
    crate::observer::offer_snapshot(obs, "dem.ucs", &s);
    obs.phase_times("dem.ucs", &s.times());
    let pre = &c.axial_stress_pa[..=peak_k];
    let mismatch = (0..=peak_k)
        .filter(|&k| pre[k] > 0.2 * peak)
        .map(|k| (c.top_stress_pa[k] - c.bottom_stress_pa[k]).abs() / pre[k])
        .fold(0.0, f64::max);
    let quasi = mismatch <= params.quasi_static_tolerance;
    if !quasi {
        notes.push(format!(
            "not quasi-static: platen stresses differ by up to {:.1} % before the peak (tolerance {:.1} %); lower strain_rate_per_s",
            100.0 * mismatch,
            100.0 * params.quasi_static_tolerance
        ));
    }
    if peak_k + 1 >= c.axial_stress_pa.len() {
        notes.push(
            "the run ended before the stress fell after its peak: raise max_axial_strain".into(),
        );
    }
    let e_pre = &c.axial_strain[..=peak_k];
    let e_win = slope_where(e_pre, pre, |e, _| (5e-4..=1.5e-3).contains(&e));
    if e_win.is_none() {
        notes.push("too few samples in the 0.05–0.15 % window for E; raise samples".into());
    }
    let e50 = slope_where(e_pre, pre, |_, sg| sg >= 0.4 * peak && sg <= 0.6 * peak);
    let band: Vec<usize> = (0..=peak_k)
        .filter(|&k| pre[k] >= 0.4 * peak && pre[k] <= 0.6 * peak)
        .collect();
    let ea: Vec<f64> = band.iter().map(|&k| c.axial_strain[k]).collect();
    let el: Vec<f64> = band.iter().map(|&k| c.lateral_strain[k]).collect();
    let nu = slope_where(&ea, &el, |_, _| true);
    let plane = main_crack_plane(&s.state.cracks);
    if let Some((angle, q)) = plane {
        notes.push(crack_note(angle, q));
    }
    notes.extend(crate::solver::mass_scaling::note(&s.state.mass_scaling));
    if params.density_scale > 1.0 {
        notes.push(format!(
            "density scaled by {} (time step ×{:.2})",
            params.density_scale,
            params.density_scale.sqrt()
        ));
    }
    Ok(UcsResult {
        peak_stress_pa: peak,
        strain_at_peak: c.axial_strain[peak_k],
        youngs_modulus_window_pa: e_win,
        youngs_modulus_50_pa: e50,
        poisson_ratio: nu,
        tensile_cracks: nt,
        shear_cracks: ns,
        main_crack_angle_deg: plane.map(|p| p.0),
        crack_planarity: plane.map(|p| p.1),
        platen_mismatch: mismatch,
        quasi_static: quasi,
        density_scale: params.density_scale,
        mass_scaling: s.state.mass_scaling,
        strain_rate_per_s: params.strain_rate_per_s,
        steps: s.state.step - start,
        relaxation_steps,
        time_step_s: s.state.dt_s,
        cracks: s.state.cracks.clone(),
        curve: c,
        notes,
    })
}

/// The brief's main crack: "near 45° to the axis".
pub const BRIEF_MAIN_CRACK_DEG: f64 = 45.0;

/// What the main crack's angle θ to the axis means: Mohr–Coulomb puts the
/// shear plane at 45° − φ/2 to σ1 (the Coulomb criterion; Jaeger, Cook & Zimmerman 2007), so
/// θ reads as an effective internal friction angle φ = 90° − 2θ, and the
/// brief's 45° as φ = 0.
pub fn crack_note(angle_deg: f64, quality: f64) -> String {
    let mut n = format!("main crack at {angle_deg:.1}° to the axis (quality {quality:.2})");
    if quality < CLEAR_PLANE_QUALITY {
        n += &format!(
            "; no single plane stands out (quality below {CLEAR_PLANE_QUALITY}: the cracks spread through the specimen), so the angle is weakly defined"
        );
    }
    if angle_deg <= 45.0 {
        let phi = 90.0 - 2.0 * angle_deg;
        n += &format!(
            "; Mohr–Coulomb (plane at 45° − φ/2 to σ1) reads it as an effective friction angle φ ≈ {phi:.0}°"
        );
    } else {
        n += "; steeper than 45° to σ1 it is no Coulomb shear plane (that would need a negative friction angle): an end or splitting fracture";
    }
    if (angle_deg - BRIEF_MAIN_CRACK_DEG).abs() > 5.0 {
        n += &format!(
            "; the study reports ~{BRIEF_MAIN_CRACK_DEG:.0}°, which needs φ = 0 (a frictionless shear plane): the model's angle is the physics of its friction, not fitted to the figure"
        );
    }
    n
}

/// Below this quality ([`UcsResult::crack_planarity`]) no crack plane stands
/// out of the background: pure noise gives below 0.05 and one plane among
/// three times as many uniform cracks 0.25 (`tests/crack_plane.rs`).
pub const CLEAR_PLANE_QUALITY: f64 = 0.1;

#[cfg(test)]
mod crack_note_tests {
    use super::crack_note;

    #[test]
    fn the_note_reads_the_angle_as_a_friction_angle_and_flags_the_study_gap() {
        let n = crack_note(35.0, 0.25);
        assert!(n.contains("35.0°") && n.contains("φ ≈ 20°"), "{n}");
        assert!(n.contains("study reports ~45°"), "{n}");
        let n = crack_note(44.0, 0.3);
        assert!(n.contains("φ ≈ 2°") && !n.contains("study reports"), "{n}");
        assert!(!n.contains("weakly defined"), "{n}");
        let n = crack_note(70.0, 0.29);
        assert!(
            !n.contains("φ ≈") && n.contains("no Coulomb shear plane"),
            "{n}"
        );
        let n = crack_note(37.8, 0.05);
        assert!(n.contains("weakly defined") && n.contains("φ ≈ 14°"), "{n}");
    }
}
