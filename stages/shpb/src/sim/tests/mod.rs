//! Accuracy tests of `shpb.impact` against closed-form wave solutions,
//! conservation of energy and the hard cases of issue 4.

mod elastic;
mod external;
mod models;
mod pulse;

use super::{ImpactParams, ImpactReport};

/// The simulation step the params will use (striker transit in whole steps).
pub fn time_step(p: &ImpactParams) -> f64 {
    let s = p.striker.props();
    let c0 = s.wave_speed_m_s();
    let n = (s.length_m / (c0 * p.solver.time_step_ns * 1e-9) * (1.0 - 1e-12)).ceil();
    s.length_m / (c0 * n)
}

/// Params whose recorder samples exactly every simulation step.
pub fn sampled_every_step(mut p: ImpactParams) -> ImpactParams {
    p.recorder.sample_rate_mhz = 1e-6 / time_step(&p);
    p
}

/// `A0·E0·C0·Σ ε²·Δt` over samples `range` of a strain channel, J.
pub fn energy(
    r: &ImpactReport,
    incident_bar: bool,
    eps: &[f64],
    range: std::ops::Range<usize>,
) -> f64 {
    let bar = if incident_bar {
        &r.record.setup.incident
    } else {
        &r.record.setup.transmission
    };
    let k = bar.area_m2() * bar.modulus_pa * bar.wave_speed_m_s() * r.record.sample_interval_s;
    eps[range].iter().map(|e| e * e).sum::<f64>() * k
}

/// Samples from the first gauge arrival of the incident pulse to the
/// arrival of the reflected one, and the reflected window after it (each
/// bounded by the next wave to reach the gauge).
pub fn windows(r: &ImpactReport) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
    let s = &r.record.setup;
    let dt = r.record.sample_interval_s;
    let c0 = s.incident.wave_speed_m_s();
    let d = s.incident_gauge_to_specimen_m;
    let from_impact = s.incident.length_m - d;
    let first = (from_impact / c0 / dt).round() as usize;
    let refl = ((from_impact + 2.0 * d) / c0 / dt).round() as usize;
    let back = ((from_impact + 2.0 * d + 2.0 * from_impact) / c0 / dt).round() as usize;
    let n = r.record.len();
    (
        first.saturating_sub(2)..refl.min(n),
        refl.min(n)..back.min(n),
    )
}
