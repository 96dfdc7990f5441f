//! Gauge channels with Pochhammer-Chree dispersion.
//!
//! The bars are linear, so a wave that leaves one point of a bar reaches
//! another a distance `x` away as `propagate(wave, Δt, x)`
//! ([`crate::signal::dispersion`], the function `shpb.process` runs with
//! `-x` to correct it). The nonlinear parts (striker contact, shaper,
//! specimen) are solved on the non-dispersive delay lines, and the
//! dispersion is put on the paths between them:
//!
//! * the wave the impact end sends into the incident bar, `R0`, drives the
//!   specimen as it arrives dispersed at the face, `P(R0, L_i)`. Up to step
//!   `2·n_i` (`n_i`: the bar's transit in steps) `R0` does not depend on the
//!   specimen (nothing it sends back has reached the impact end), so a pass
//!   of the bars alone, the face absorbing ([`super::specimen::AbsorbingFaces`]),
//!   gives it; the face needs `R0` up to `steps - n_i`, so one specimen pass
//!   is exact when `steps ≤ 3·n_i` ([`specimen_passes`]; the study's 1 ms
//!   record on 2 m bars: 1.00 ms against 1.16 ms). A longer record runs the
//!   specimen again on the previous pass's own `R0`, each pass exact over
//!   `2·n_i` more;
//! * the specimen pass gives the waves the faces send out, `L_f` (into the
//!   incident bar) and `R_f` (into the transmission bar). Where the striker
//!   has left the bar before anything comes back (no contact force from
//!   step `2·n_i` on: the study's 400 mm striker leaves after 155 µs, the
//!   first return is at 774 µs), the impact end is a free end and linear,
//!   so `L_f` comes back as `-L_f` dispersed over its whole round trip.
//!   Incident gauge: `P(R0, L_i - d_i) + P(L_f, d_i) - P(L_f, 2·L_i - d_i)`;
//!   at the face (a longer record's next pass) `P(R0, L_i) - P(L_f, 2·L_i)`.
//!   Otherwise the pass's own impact-end wave `R0'` (the contact's answer
//!   to `L_f` on the delay line) replaces both, its returning part then
//!   dispersed from the impact end only. Transmission gauge:
//!   `P(R_f, d_t) - P(R_f, 2·L_t - d_t)` (the second term: reflection from
//!   the free far end).
//!
//! What this leaves out: the specimen's second pass through reflections
//! from the far end of the transmission bar, and, while the striker is
//! still on the bar, the dispersion of a returning wave on its way up.

use super::bars::RunOutput;
use super::recorder::GaugeCells;
use crate::signal::dispersion::propagate_with_table;
use crate::signal::pochhammer::PhaseVelocityTable;
use crate::BarProps;

/// A bar with its dispersion table and gauge.
pub struct DispersiveBar<'a> {
    /// The bar (length = simulated length).
    pub props: &'a BarProps,
    /// Its phase-velocity table.
    pub table: PhaseVelocityTable,
    /// Its gauge position in cells.
    pub gauge: GaugeCells,
    /// Time step, s.
    pub dt_s: f64,
}

impl DispersiveBar<'_> {
    fn cell_m(&self) -> f64 {
        self.props.wave_speed_m_s() * self.dt_s
    }
    fn gauge_m(&self) -> f64 {
        self.gauge.to_specimen as f64 * self.cell_m()
    }
    fn length_m(&self) -> f64 {
        self.gauge.bar as f64 * self.cell_m()
    }
    fn go(&self, wave: &[f64], x: f64) -> Vec<f64> {
        propagate_with_table(wave, self.dt_s, x, self.props, &self.table)
    }
    fn strain(&self, force: Vec<f64>) -> Vec<f64> {
        let ea = self.props.modulus_pa * self.props.area_m2();
        force.into_iter().map(|f| f / ea).collect()
    }
}

/// The incident wave at the specimen face, N per step: for the first pass
/// `P(R0, L_i)` with `R0` the bars-alone wave `r0_bars`; after a pass
/// `prev`, the same plus what came back: `- P(L_f, 2·L_i)` where the impact
/// end was free, else `P(R0', L_i)` with the pass's own impact-end wave.
pub fn incident_at_face(
    r0_bars: &[f64],
    prev: Option<&RunOutput>,
    inc: &DispersiveBar,
) -> Vec<f64> {
    match prev {
        None => inc.go(r0_bars, inc.length_m()),
        Some(out) if impact_end_free(out, inc) => {
            let direct = inc.go(r0_bars, inc.length_m());
            let back = inc.go(&out.incident.left, 2.0 * inc.length_m());
            direct.iter().zip(&back).map(|(a, b)| a - b).collect()
        }
        Some(out) => inc.go(&out.incident.right, inc.length_m()),
    }
}

/// Level, relative to the drive's peak, below which the dispersed drive
/// ahead of its front is zeroed ([`quiet_front`]).
pub const QUIET_DRIVE: f64 = 1e-4;

/// Zero the drive ahead of its front: every step before the first whose
/// magnitude reaches [`QUIET_DRIVE`] of the drive's peak. Returns that step
/// (0 for a drive without any, or one that starts loud).
///
/// The first-mode dispersion is a phase filter on each frequency, so the
/// propagated pulse has a tail running ahead of its front: on the study's
/// 2 m bar it is 4.5e-6 of the peak 50 µs before the C0 arrival and smooth
/// from ~10 µs before it. Left in, that tail starts a coupled specimen at
/// the first step (a DEM specimen steps whenever its drive is not exactly
/// zero), 35 % of an impact's steps spent on a specimen at rest. Cut at
/// 1e-4 of the peak it stands still until the front.
pub fn quiet_front(drive: &mut [f64]) -> usize {
    let peak = drive.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if peak == 0.0 {
        return 0;
    }
    let front = drive
        .iter()
        .position(|x| x.abs() >= QUIET_DRIVE * peak)
        .unwrap_or(0);
    drive[..front].iter_mut().for_each(|x| *x = 0.0);
    front
}

/// Whether the impact end was a free end for everything the specimen sent
/// back: no contact force from the first step a wave from the face can
/// reach it (`2·n_i`) on. The striker has then left the bar, and the wave
/// `L_f` comes back as `-P(L_f, 2·L_i)` at the face, exactly.
pub fn impact_end_free(out: &RunOutput, inc: &DispersiveBar) -> bool {
    out.contact_force_n
        .iter()
        .skip(2 * inc.gauge.bar)
        .all(|&n| n == 0.0)
}

/// How many specimen passes make the face's drive exact for a record of
/// `steps` on an incident bar of `transit_steps`: the face needs the
/// impact end's wave over `steps - transit_steps`, and each pass makes
/// `2·transit_steps` more of it exact (what the specimen sends back reaches
/// the impact end a round trip later).
pub fn specimen_passes(steps: usize, transit_steps: usize) -> usize {
    let need = steps.saturating_sub(transit_steps);
    need.div_ceil(2 * transit_steps.max(1)).max(1)
}

/// Largest change between two drives of the face, relative to the peak of
/// `after` (0 for identical waves): how far the drive was from settled.
pub fn drive_change(before: &[f64], after: &[f64]) -> f64 {
    let peak = after.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if peak == 0.0 {
        return 0.0;
    }
    let d = before
        .iter()
        .zip(after)
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    d / peak
}

/// Incident-gauge strain per step from the specimen pass `out` and the
/// bars-alone wave `r0_bars`: `P(R0, L_i - d_i) + P(L_f, d_i)`, and for a
/// free impact end `- P(L_f, 2·L_i - d_i)`, the wave the face sent back
/// dispersed over its whole round trip; otherwise `R0` is the pass's own
/// (its returning part dispersed from the impact end only).
pub fn incident_channel(out: &RunOutput, r0_bars: &[f64], inc: &DispersiveBar) -> Vec<f64> {
    let (l, d) = (inc.length_m(), inc.gauge_m());
    let up = inc.go(&out.incident.left, d);
    let sum: Vec<f64> = if impact_end_free(out, inc) {
        let down = inc.go(r0_bars, l - d);
        let back = inc.go(&out.incident.left, 2.0 * l - d);
        down.iter()
            .zip(&up)
            .zip(&back)
            .map(|((a, b), c)| a + b - c)
            .collect()
    } else {
        let down = inc.go(&out.incident.right, l - d);
        down.iter().zip(&up).map(|(a, b)| a + b).collect()
    };
    inc.strain(sum)
}

/// Transmission-gauge strain per step from the specimen pass (`R_f`).
pub fn transmission_channel(out: &RunOutput, tr: &DispersiveBar) -> Vec<f64> {
    let r = &out.transmission.right;
    let d = tr.gauge_m();
    let direct = tr.go(r, d);
    let back = tr.go(r, 2.0 * tr.length_m() - d);
    tr.strain(direct.iter().zip(&back).map(|(a, b)| a - b).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_pass_while_the_record_ends_before_the_first_return_reaches_the_face() {
        // 2 m bar at 100 ns steps: 3,868 steps of transit.
        assert_eq!(specimen_passes(10_000, 3_868), 1, "the study's 1 ms record");
        assert_eq!(
            specimen_passes(3 * 3_868, 3_868),
            1,
            "the last exact length"
        );
        assert_eq!(specimen_passes(3 * 3_868 + 1, 3_868), 2);
        assert_eq!(specimen_passes(5 * 3_868 + 1, 3_868), 3);
        assert_eq!(specimen_passes(100, 3_868), 1);
    }

    #[test]
    fn quiet_front_zeroes_only_what_lies_below_the_level_ahead_of_the_front() {
        let mut d = vec![1e-7, -2e-6, 5e-5, 2e-4, 1.0, 3e-5, -1e-6, 0.0];
        assert_eq!(quiet_front(&mut d), 3);
        assert_eq!(
            d,
            vec![0.0, 0.0, 0.0, 2e-4, 1.0, 3e-5, -1e-6, 0.0],
            "the tail behind the front stays"
        );
        let mut loud = vec![0.5, 1.0];
        assert_eq!(quiet_front(&mut loud), 0);
        assert_eq!(loud, vec![0.5, 1.0]);
        let mut silent = vec![0.0; 4];
        assert_eq!(quiet_front(&mut silent), 0);
    }

    #[test]
    fn drive_change_is_relative_to_the_peak() {
        let a = [0.0, 1.0, 2.0, 4.0];
        let b = [0.0, 1.0, 2.5, 3.0];
        assert_eq!(drive_change(&a, &b), 1.0 / 3.0);
        assert_eq!(drive_change(&a, &a), 0.0);
    }
}
