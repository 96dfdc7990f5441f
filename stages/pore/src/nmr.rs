//! `pore.nmr`: the CPMG echo train that the liquid pore water of a
//! [`FreezeState`] gives, and its true T2 distribution.
//!
//! - Relaxation in the fast-diffusion limit (Brownstein & Tarr 1979, Phys.
//!   Rev. A 19, 2446; Kleinberg 1996): 1/T2 = 1/T2,b + ρ2·S/V + 1/T2,D,
//!   S/V = a/r for liquid-filled pores, 1/h for the wall film of a frozen
//!   pore (h the film of that temperature) and for the surface pool's bound
//!   water (h_b, or the film once it is thinner); diffusion in a gradient G at echo spacing TE (Carr & Purcell
//!   1954): 1/T2,D = D·(γ·G·TE)²/12.
//! - Ice is invisible: its T2 is microseconds, far below any echo time.
//! - Curie law: the equilibrium magnetisation M0 ∝ 1/T, so the liquid's
//!   signal scales by T_ref/T (Abragam 1961, *Principles of Nuclear
//!   Magnetism*, ch. 1).
//! - Amplitude units: liquid volume per rock volume (m³/m³) at T_ref, so the
//!   zero-time amplitude of a saturated rock at T_ref is its porosity.
//! - Noise: Gaussian, σ = n/SNR: the SNR is that of the fully saturated rock
//!   at T_ref, so the noise floor is the instrument's and does not shrink
//!   with the signal (a dry rock gives pure noise).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::constants::{celsius_to_kelvin, PROTON_GYROMAGNETIC_RAD_S_T};
use crate::echo::EchoTrain;
use crate::error::{ParamError, PoreError};
use crate::freeze::FreezeState;
use crate::spectrum::{spectrum_stats, T2Spectrum};
use frostrock_params::{check_range, Validate};

/// Echo spacing of the study's instrument, ms.
pub const DEFAULT_ECHO_TIME_MS: f64 = 0.2;
/// Echo count of the study's instrument.
pub const DEFAULT_ECHO_COUNT: usize = 10_000;
/// Bulk-water T2, s (about 2.5 s for pure water near room temperature;
/// Simpson & Carr 1958, Phys. Rev. 111, 1201, give T2 ≈ T1 ≈ 2.5–3 s).
pub const DEFAULT_T2_BULK_S: f64 = 2.5;
/// Surface relaxivity ρ2, µm/s (mid range of sandstones, 3–30 µm/s;
/// Kleinberg 1996).
pub const DEFAULT_RELAXIVITY_UM_S: f64 = 10.0;
/// Reference temperature of the signal calibration, °C (the study's 20 °C).
pub const DEFAULT_REFERENCE_TEMPERATURE_C: f64 = 20.0;
/// Signal-to-noise ratio of the saturated rock at T_ref.
pub const DEFAULT_SNR: f64 = 100.0;
/// Self-diffusion coefficient of water at 25 °C, m²/s (Mills 1973, J. Phys.
/// Chem. 77, 685).
pub const DEFAULT_DIFFUSIVITY_M2_S: f64 = 2.3e-9;

/// Diffusion in a static field gradient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct DiffusionParams {
    /// Self-diffusion coefficient D, m²/s.
    #[schemars(range(min = 0.0, max = 1e-7))]
    pub diffusivity_m2_s: f64,
    /// Gradient G, T/m.
    #[schemars(range(min = 0.0, max = 100.0))]
    pub gradient_t_m: f64,
    /// Gyromagnetic ratio γ, rad/(s·T) (the default is the proton's).
    #[schemars(range(min = 1e6, max = 1e9))]
    pub gyromagnetic_rad_s_t: f64,
}

impl Default for DiffusionParams {
    fn default() -> Self {
        Self {
            diffusivity_m2_s: DEFAULT_DIFFUSIVITY_M2_S,
            gradient_t_m: 0.0,
            gyromagnetic_rad_s_t: PROTON_GYROMAGNETIC_RAD_S_T,
        }
    }
}

/// Parameters of `pore.nmr`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct NmrParams {
    /// Echo spacing TE, ms.
    #[schemars(range(min = 0.01, max = 100.0))]
    pub echo_time_ms: f64,
    /// Number of echoes.
    #[schemars(range(min = 1, max = 1_000_000))]
    pub echo_count: usize,
    /// Bulk-water T2, s.
    #[schemars(range(min = 0.01, max = 100.0))]
    pub t2_bulk_s: f64,
    /// Surface relaxivity ρ2, µm/s.
    #[schemars(range(min = 0.0, max = 1000.0))]
    pub relaxivity_um_s: f64,
    /// Diffusion in a gradient; absent = none.
    pub diffusion: Option<DiffusionParams>,
    /// Apply the Curie law T_ref/T to the signal.
    pub curie_law: bool,
    /// Reference temperature of the amplitude calibration, °C.
    #[schemars(range(min = -100.0, max = 100.0))]
    pub reference_temperature_c: f64,
    /// SNR of the saturated rock at T_ref, σ = n/SNR.
    #[schemars(range(min = 0.1, max = 1e12))]
    pub snr: f64,
}

impl Default for NmrParams {
    fn default() -> Self {
        Self {
            echo_time_ms: DEFAULT_ECHO_TIME_MS,
            echo_count: DEFAULT_ECHO_COUNT,
            t2_bulk_s: DEFAULT_T2_BULK_S,
            relaxivity_um_s: DEFAULT_RELAXIVITY_UM_S,
            diffusion: None,
            curie_law: true,
            reference_temperature_c: DEFAULT_REFERENCE_TEMPERATURE_C,
            snr: DEFAULT_SNR,
        }
    }
}

impl Validate for NmrParams {}

impl NmrParams {
    /// Echo spacing, s.
    pub fn echo_time_s(&self) -> f64 {
        self.echo_time_ms * 1e-3
    }
    /// Diffusion relaxation rate 1/T2,D = D(γ G TE)²/12, 1/s.
    pub fn diffusion_rate_per_s(&self) -> f64 {
        self.diffusion.as_ref().map_or(0.0, |d| {
            let x = d.gyromagnetic_rad_s_t * d.gradient_t_m * self.echo_time_s();
            d.diffusivity_m2_s * x * x / 12.0
        })
    }
}

/// The `pore.nmr` artifact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct NmrSimulation {
    /// The noisy echo train (input of `pore.invert`).
    pub echoes: EchoTrain,
    /// The true T2 distribution of the liquid (Curie-scaled amplitudes).
    pub true_spectrum: T2Spectrum,
    /// Curie factor applied, T_ref/T (1 when off), 1.
    pub curie_factor: f64,
    /// Noise standard deviation, m³/m³.
    pub noise_std: f64,
    /// Notes on what the instrument cannot see.
    pub notes: Vec<String>,
}

/// Checks that a (possibly hand-written) freeze state is consistent.
fn check_state(state: &FreezeState) -> Result<(), PoreError> {
    let n = state.psd.radius_m.len();
    let b = &state.bins;
    let lens = [
        state.psd.volume_fraction.len(),
        b.pore_liquid_fraction.len(),
        b.film_liquid_fraction.len(),
    ];
    if lens.iter().any(|&l| l != n) {
        return Err(PoreError::input(
            "state",
            "pore-size bins and their liquid shares differ in length",
        ));
    }
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite() && *x >= 0.0);
    if !finite(&state.psd.radius_m)
        || !finite(&state.psd.volume_fraction)
        || !finite(&b.pore_liquid_fraction)
        || !finite(&b.film_liquid_fraction)
        || state.psd.radius_m.iter().any(|r| *r <= 0.0)
    {
        return Err(PoreError::input(
            "state",
            "radii must be > 0 and the shares finite and ≥ 0",
        ));
    }
    check_range("state.temperature_c", state.temperature_c, -100.0, 100.0)?;
    check_range("state.porosity", state.porosity, 0.0, 1.0)?;
    check_range("state.film_thickness_m", state.film_thickness_m, 0.0, 1e-7)?;
    let sp = &state.surface;
    check_range(
        "state.surface.pool_liquid_fraction",
        sp.pool_liquid_fraction,
        0.0,
        1.0,
    )?;
    check_range("state.surface.bound_water_m", sp.bound_water_m, 0.0, 1e-7)?;
    Ok(())
}

/// T2 of a liquid layer of thickness `h_m` on a surface (S/V = 1/h): 1/T2 =
/// `base` (1/s) + ρ2/h, `rho_m_s` the relaxivity, m/s; the bulk rate alone
/// when h = 0.
fn layer_t2(base: f64, rho_m_s: f64, h_m: f64) -> f64 {
    if h_m > 0.0 {
        1.0 / (base + rho_m_s / h_m)
    } else {
        1.0 / base
    }
}

/// Runs `pore.nmr` on `state` with noise from `seed`.
pub fn nmr(params: &NmrParams, state: &FreezeState, seed: u64) -> Result<NmrSimulation, PoreError> {
    params.validate()?;
    check_state(state)?;
    let t_k = celsius_to_kelvin(state.temperature_c);
    let curie = if params.curie_law {
        celsius_to_kelvin(params.reference_temperature_c) / t_k
    } else {
        1.0
    };
    let rho = params.relaxivity_um_s * 1e-6;
    let base = 1.0 / params.t2_bulk_s + params.diffusion_rate_per_s();
    let a = state.psd.shape.surface_to_volume_factor();
    let n = state.porosity;
    // (T2, amplitude) of every liquid component.
    let mut comps: Vec<(f64, f64)> = Vec::new();
    let mut film_amp = 0.0;
    for (i, (&r, &v)) in state
        .psd
        .radius_m
        .iter()
        .zip(&state.psd.volume_fraction)
        .enumerate()
    {
        let pore = v * n * state.bins.pore_liquid_fraction[i] * curie;
        if pore > 0.0 {
            comps.push((1.0 / (base + rho * a / r), pore));
        }
        film_amp += v * n * state.bins.film_liquid_fraction[i] * curie;
    }
    let mut notes = Vec::new();
    if film_amp > 0.0 {
        let t2_film = layer_t2(base, rho, state.film_thickness_m);
        comps.push((t2_film, film_amp));
        notes.push(format!(
            "wall films of frozen pores: {:.4} m³/m³ of liquid at T2 = {:.3e} s (S/V = 1/h, h the film now)",
            film_amp / curie,
            t2_film
        ));
    }
    // The surface pool: bound water on the extra surface, S/V = 1/h with h
    // its thickness now (h_b, or the film where that is thinner).
    let sp = &state.surface;
    let pool_amp = sp.pool_liquid_fraction * n * curie;
    if pool_amp > 0.0 {
        let h = if state.temperature_c < 0.0 {
            sp.bound_water_m.min(state.film_thickness_m)
        } else {
            sp.bound_water_m
        };
        let t2_pool = layer_t2(base, rho, h);
        comps.push((t2_pool, pool_amp));
        notes.push(format!(
            "surface pool (bound water on the clay or extra surface): {:.4} m³/m³ of liquid at T2 = {:.3e} s (S/V = 1/h, h = {:.2} nm)",
            pool_amp / curie,
            t2_pool,
            h * 1e9
        ));
    }
    comps.sort_by(|x, y| x.0.total_cmp(&y.0));
    let te = params.echo_time_s();
    let hidden: f64 = comps.iter().filter(|c| c.0 < te).map(|c| c.1).sum();
    let total: f64 = comps.iter().map(|c| c.1).sum();
    if hidden > 0.0 && total > 0.0 {
        notes.push(format!(
            "{:.1} % of the liquid signal has T2 below the echo time {} ms: it has decayed before the first echoes and an inversion cannot recover it",
            100.0 * hidden / total,
            params.echo_time_ms
        ));
    }
    if total == 0.0 {
        notes.push("no liquid water: the echo train is noise only".into());
    }
    notes.push("ice is invisible (T2 of microseconds)".into());
    let sigma = n / params.snr;
    let normal = Normal::new(0.0, sigma).map_err(|e| ParamError::new("snr", e.to_string()))?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let time_s: Vec<f64> = (1..=params.echo_count).map(|k| k as f64 * te).collect();
    let amplitude: Vec<f64> = time_s
        .iter()
        .map(|&t| {
            comps.iter().map(|c| c.1 * (-t / c.0).exp()).sum::<f64>() + normal.sample(&mut rng)
        })
        .collect();
    let t2_s: Vec<f64> = comps.iter().map(|c| c.0).collect();
    let amp: Vec<f64> = comps.iter().map(|c| c.1).collect();
    let stats = spectrum_stats(&t2_s, &amp);
    let units = "m³/m³ (liquid volume per rock volume at T_ref)".to_string();
    Ok(NmrSimulation {
        echoes: EchoTrain {
            time_s,
            amplitude,
            noise_std: Some(sigma),
            signal_units: units.clone(),
            source: "pore.nmr".into(),
            notes: notes.clone(),
        },
        true_spectrum: T2Spectrum {
            t2_s,
            amplitude: amp,
            signal_units: units,
            stats,
            fit: None,
            notes: vec!["true distribution of the liquid (not an inversion)".into()],
        },
        curie_factor: curie,
        noise_std: sigma,
        notes,
    })
}
