//! The isotropic-stress servo of `dem.pack`: from a packing grown past
//! jamming down to the target mean stress.
//!
//! The method, in two parts (Potyondy & Cundall 2004, §3.1, radius expansion
//! and an isotropic-stress servo on all radii):
//! 1. Expansion past jamming (in [`crate::procedures::pack::pack`]): the radii
//!    grow, frictionless, to solid fraction [`EXPANSION_SOLID_FRACTION`],
//!    beyond the jamming point of a frictionless packing in a cylinder, so
//!    the assembly ends firmly jammed and well above the target stress;
//!    decompressing from there is fast, while compressing through the jamming
//!    point is slow (there a packing keeps finding room and its stress decays
//!    after every growth).
//! 2. The servo (`servo`): the test quantity is the mean stress of the
//!    cylinder volume V, p = (1/3V)·Σ_c F_c·l_c (the trace over 3 of the
//!    Love–Weber average, compression positive,
//!    [`crate::solver::measure::mean_stress_pa`]), time-averaged over windows
//!    of [`SERVO_WINDOW_TRANSITS`] wave transits of the height (`transit_steps`:
//!    t = H/c, c = 2R̄·√(k_n/m̄) the long-wave speed of a chain of mean
//!    particles); the unbalanced-force ratio of a frictionless packing stays
//!    near 0.3, so it cannot serve as the test. After the expansion settles,
//!    Newton corrections of x = ln(radius factor), all radii scaled by eˣ,
//!    solve p̄(x) = target: the first estimate is affine (the stress the
//!    current pairs would carry under a uniform radius strain,
//!    [`affine_strain_for`]), later ones use the slope of the last measured
//!    change that stood out of the window noise. Each correction is measured
//!    on the second window after it; done when that mean lies within the
//!    tolerance. The details are on `servo`.

use crate::error::DemError;
use crate::observer::DemObserver;
use crate::particles::PairKind;
use crate::procedures::pack_params::PackParams;
use crate::solver::measure::{affine_mean_stress_pa, affine_strain_for, settle_mean_stress};
use crate::solver::Solver;
use crate::specimen::Cylinder;

/// Solid fraction the radius expansion grows the particles to, past the
/// jamming point of a frictionless packing in a cylinder (about 0.60–0.61
/// of the nominal fraction here, measured); the servo then takes the radii
/// back to the target stress.
pub const EXPANSION_SOLID_FRACTION: f64 = 0.63;
/// Wave transits of the specimen height in one averaging window of the servo.
pub const SERVO_WINDOW_TRANSITS: u64 = 2;
/// Largest number of servo corrections.
pub const SERVO_MAX_ROUNDS: u32 = 60;
/// Largest radius strain of one correction.
const SERVO_LARGEST_STEP: f64 = 4e-3;
/// Largest factor by which one correction aims to lower the stress.
const SERVO_DESCENT: f64 = 5.0;
/// Largest settling after the expansion, in windows.
const SERVO_MAX_WINDOWS: u64 = 20;

/// What the stress servo reached.
pub(crate) struct ServoOutcome {
    /// Time-averaged mean stress of the last window, Pa.
    pub(crate) mean_pa: f64,
    /// Relative change of the window mean over the last window.
    pub(crate) drift: f64,
    /// Product of the radius corrections.
    pub(crate) radius_factor: f64,
    /// Corrections made.
    pub(crate) rounds: u32,
    /// Window length, steps.
    pub(crate) window: u64,
    /// Whether the last window mean lies within the tolerance.
    pub(crate) reached: bool,
}

/// Steps a compression wave takes along `height_m`: the long-wave speed of a
/// chain of mean particles, c = 2R̄·√(k_n/m̄) (k_n of the linear rock-rock
/// contact law), t = H/c, over the time step.
fn transit_steps(s: &Solver, height_m: f64) -> u64 {
    let p = &s.state.particles;
    let n = p.len().max(1) as f64;
    let r = p.radius_m.iter().sum::<f64>() / n;
    let m = p.mass_kg.iter().sum::<f64>() / n;
    let e = s.state.table.pairs[PairKind::RockRock.index()].contact_modulus_pa;
    let k = crate::solver::contacts::contact_normal_stiffness(e, r, r);
    let c = 2.0 * r * (k / m).sqrt();
    ((height_m / c) / s.state.dt_s).ceil().max(1.0) as u64
}

/// The isotropic-stress servo on the time-averaged mean stress p̄ (means over
/// windows of [`SERVO_WINDOW_TRANSITS`] wave transits, [`settle_mean_stress`];
/// the unbalanced-force ratio of a frictionless packing stays near 0.3, so it
/// cannot serve as the test). The expansion left the packing jammed well
/// above the target; after it settles (window means within 5 %), Newton
/// corrections of ln(radius factor) take p̄ down: the first from the affine
/// estimate of the current pairs ([`affine_strain_for`]), then with the
/// slope of the last measured change that stood out of the window noise
/// (|Δp̄| > 2 × tolerance), halved when a step moved p̄ less than half way
/// (the branch softens toward jamming); from above, each correction aims at
/// most a factor [`SERVO_DESCENT`] down (a shrink that unjams the packing
/// costs several rounds to undo: seen at 65,000 particles). Each correction is measured on the
/// second window after it (the first holds its transient); done when that
/// mean lies within the tolerance. Near jamming the stress keeps creeping
/// down at fixed radii (measured at 8,000 particles: 20–35 % a window at
/// 0.1 MPa, frictionless or not), so the drift of the last window is reported.
/// Its steps go to `obs` after each window (stage `dem.pack.servo`, no total
/// known ahead).
pub(crate) fn servo(
    s: &mut Solver,
    params: &PackParams,
    cyl: Cylinder,
    obs: &mut dyn DemObserver,
) -> Result<ServoOutcome, DemError> {
    let start = s.state.step;
    let mut report =
        |s: &Solver| obs.progress("dem.pack.servo", s.state.step - start, None, s.state.time_s);
    let v = cyl.volume_m3();
    let target = params.isotropic_stress_mpa * 1e6;
    let tol = params.stress_tolerance * target;
    let window = (SERVO_WINDOW_TRANSITS * transit_steps(s, cyl.height_m)).max(50);
    let first = settle_mean_stress(s, v, window, target, 0.0, f64::INFINITY, window)?;
    report(s);
    let band = 0.05 * first.mean_pa.max(target);
    let cap = SERVO_MAX_WINDOWS * window;
    let mut st = settle_mean_stress(s, v, window, target, band, f64::INFINITY, cap)?;
    report(s);
    let mut x = 0.0f64; // ln of the radius factor applied so far
    let mut rounds = 0u32;
    let mut last: Option<(f64, f64, f64)> = None; // (ln f, p̄, aimed p̄)
    let mut slope: Option<f64> = None;
    let reached = loop {
        let p = st.mean_pa;
        if (p - target).abs() <= tol {
            break true;
        }
        if rounds >= SERVO_MAX_ROUNDS {
            break false;
        }
        rounds += 1;
        if let Some((xp, pp, ap)) = last {
            let k = (p - pp) / (x - xp);
            if (p - pp).abs() > 2.0 * tol && k.is_finite() && k > 0.0 {
                slope = Some(k);
            } else if (p - pp) / (ap - pp) < 0.5 && (p < target) == (pp < target) {
                slope = slope.map(|k| 0.5 * k);
            }
        }
        // From above, at most a factor SERVO_DESCENT down a correction: a
        // shrink that unjams the packing costs several rounds to undo.
        let aim = if p > target {
            target.max(p / SERVO_DESCENT)
        } else {
            target
        };
        let lim = SERVO_LARGEST_STEP;
        let dx = match slope {
            Some(k) => ((aim - p) / k).clamp(-lim, lim),
            None => {
                let now = affine_mean_stress_pa(s, v, 0.0);
                let goal = (now + aim - p).max(0.02 * target);
                affine_strain_for(s, v, goal, -lim, lim).ln_1p()
            }
        };
        last = Some((x, p, aim));
        x += dx;
        let eps = dx.exp_m1();
        for r in s.state.particles.radius_m.iter_mut() {
            *r *= 1.0 + eps;
        }
        s.state.refresh_contact_coefficients();
        // Two windows, never "settled" (band −1): the second is the measure.
        st = settle_mean_stress(s, v, window, target, -1.0, f64::INFINITY, 2 * window)?;
        report(s);
    };
    Ok(ServoOutcome {
        mean_pa: st.mean_pa,
        drift: if st.previous_pa.is_finite() && st.mean_pa != 0.0 {
            (st.mean_pa - st.previous_pa) / st.mean_pa
        } else {
            0.0
        },
        radius_factor: x.exp(),
        rounds,
        window,
        reached,
    })
}
