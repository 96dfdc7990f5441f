//! The transient of `dem.freeze`: explicit conduction from the cooled surface
//! of the specimen along the chamber programme (ramp through the path at the
//! cooling rate, then hold), recording the centre-surface difference, to prove
//! that the uniform-temperature shortcut holds.

use crate::observer::DemObserver;
use crate::particles::ZERO_C_K;
use crate::solver::thermal::{IceCurve, ThermalNetwork};
use crate::solver::Solver;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The conduction transient under the chamber's cooling ramp and hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct TransientReport {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Chamber (surface) temperature, °C.
    pub surface_c: Vec<f64>,
    /// Temperature of the particle nearest the centre, °C.
    pub centre_c: Vec<f64>,
    /// Largest centre-surface difference, °C.
    pub max_difference_c: f64,
    /// Time after the ramp's end until the difference stays below the threshold, s.
    pub time_to_uniform_s: Option<f64>,
    /// Whether the field was uniform before the hold ended.
    pub uniform_before_hold_end: bool,
    /// Thermal time step, s.
    pub time_step_s: f64,
}

/// The chamber programme the transient follows (`dem.freeze`'s params).
#[derive(Debug, Clone, PartialEq)]
pub struct Programme {
    /// Chamber temperature at the start, °C.
    pub start_c: f64,
    /// The path, warm to cold: chamber temperature, °C, and the ice
    /// fraction of the pore water there.
    pub path: Vec<(f64, f64)>,
    /// Cooling rate of the ramp, °C/min.
    pub cooling_rate_c_per_min: f64,
    /// Hold at the last temperature, h.
    pub hold_h: f64,
    /// The field counts as uniform once centre and chamber differ by less, °C.
    pub uniform_threshold_c: f64,
}

/// Conduction from the cooled surface along the chamber programme.
pub fn transient(
    programme: &Programme,
    s: &mut Solver,
    r_cyl: f64,
    obs: &mut dyn DemObserver,
) -> TransientReport {
    let p = &s.state.particles;
    let rmax = p.radius_m.iter().cloned().fold(0.0, f64::max);
    let zlo = p.position_m.iter().map(|x| x.z).fold(f64::MAX, f64::min);
    let zhi = p.position_m.iter().map(|x| x.z).fold(f64::MIN, f64::max);
    let zc = 0.5 * (zlo + zhi);
    let fixed: Vec<bool> = p
        .position_m
        .iter()
        .map(|x| {
            (x.x * x.x + x.y * x.y).sqrt() > r_cyl - 1.5 * rmax
                || x.z < zlo + 0.5 * rmax
                || x.z > zhi - 0.5 * rmax
        })
        .collect();
    let centre = (0..p.len())
        .min_by(|&a, &b| {
            let d = |i: usize| {
                let x = p.position_m[i];
                x.x * x.x + x.y * x.y + (x.z - zc) * (x.z - zc)
            };
            d(a).total_cmp(&d(b))
        })
        .unwrap_or(0);
    let mut net = ThermalNetwork::build(s, fixed);
    let mut ice = IceCurve::default();
    let mut pts: Vec<(f64, f64)> = programme
        .path
        .iter()
        .map(|&(temperature_c, ice_fraction)| (temperature_c + ZERO_C_K, ice_fraction))
        .collect();
    pts.push((programme.start_c + ZERO_C_K, s.state.ice_fraction()));
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.dedup_by(|a, b| a.0 == b.0);
    ice.points = pts;
    let t_total = {
        let mut c = programme.start_c;
        let mut t = 0.0;
        for &(temperature_c, _) in &programme.path {
            t += (temperature_c - c).abs() / (programme.cooling_rate_c_per_min / 60.0);
            c = temperature_c;
        }
        t + programme.hold_h * 3600.0
    };
    // Without any conducting pipe the stable step is infinite: cap it.
    let dt = (0.5 * net.stable_time_step(s)).min((t_total / 1000.0).max(1e-3));
    let rate = programme.cooling_rate_c_per_min / 60.0;
    // Chamber programme: ramp through the path temperatures, then hold.
    let mut prog = vec![(0.0, programme.start_c)];
    for &(temperature_c, _) in &programme.path {
        let (t0, c0) = *prog.last().unwrap();
        prog.push((t0 + (temperature_c - c0).abs() / rate, temperature_c));
    }
    let ramp_end = prog.last().unwrap().0;
    let t_end = ramp_end + programme.hold_h * 3600.0;
    let chamber = |t: f64| {
        for w in prog.windows(2) {
            if t <= w[1].0 {
                let a = if w[1].0 > w[0].0 {
                    (t - w[0].0) / (w[1].0 - w[0].0)
                } else {
                    1.0
                };
                return w[0].1 + a * (w[1].1 - w[0].1);
            }
        }
        prog.last().unwrap().1
    };
    let mut rep = TransientReport {
        time_s: Vec::new(),
        surface_c: Vec::new(),
        centre_c: Vec::new(),
        max_difference_c: 0.0,
        time_to_uniform_s: None,
        uniform_before_hold_end: false,
        time_step_s: dt,
    };
    let n_steps = (t_end / dt).ceil() as u64;
    let every = (n_steps / 500).max(1);
    let mut t = 0.0;
    let mut k = 0u64;
    while t < t_end {
        t += dt;
        k += 1;
        let tc = chamber(t);
        net.step(s, dt, tc + ZERO_C_K, &ice);
        let centre_c = s.state.particles.temperature_k[centre] - ZERO_C_K;
        let diff = (centre_c - tc).abs();
        rep.max_difference_c = rep.max_difference_c.max(diff);
        if k.is_multiple_of(every) {
            rep.time_s.push(t);
            rep.surface_c.push(tc);
            rep.centre_c.push(centre_c);
            obs.sample(
                "dem.freeze.transient",
                t,
                &[("surface_c", tc), ("centre_c", centre_c)],
            );
            obs.progress("dem.freeze.transient", k, Some(n_steps), t);
        }
        if t >= ramp_end && diff < programme.uniform_threshold_c {
            rep.time_to_uniform_s = Some(t - ramp_end);
            rep.uniform_before_hold_end = true;
            break;
        }
    }
    rep
}
