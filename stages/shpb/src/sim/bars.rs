//! Striker, incident and transmission bars as exact delay lines.
//!
//! A uniform elastic bar carries d'Alembert waves without change of shape,
//! so with cells `Δx = C0·Δt` (CFL 1) the force wave leaving one end at
//! step `n` arrives at the other end at step `n + cells`: no numerical
//! dispersion, no damping, and the cost per step is independent of the
//! number of cells. Each bar stores the waves its two ends emit; the force
//! and velocity anywhere are `N = R + L`, `v = (R - L)/Z` (Z = ρ·C0·A), with
//! `R` the right-going (towards the specimen) and `L` the left-going wave.
//!
//! The time loop ([`run`]) advances, each step, the four ends that the waves
//! reach: striker free end (`N = 0`), impact end ([`super::contact`]),
//! specimen ([`super::specimen`]), transmission-bar far end (free).

use super::contact::ImpactEnd;
use super::specimen::{Faces, Specimen};

/// One bar: its transit time in steps and impedance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    /// Transit time in steps (cells at CFL 1), ≥ 1.
    pub cells: usize,
    /// Impedance Z = ρ·C0·A, kg/s.
    pub impedance_kg_s: f64,
}

/// Waves emitted by the two ends of a bar, one value per step, N.
#[derive(Debug, Clone, Default)]
pub struct Waves {
    /// Right-going wave emitted at the left end at step n.
    pub right: Vec<f64>,
    /// Left-going wave emitted at the right end at step n.
    pub left: Vec<f64>,
}

impl Waves {
    fn with_capacity(n: usize) -> Self {
        Waves {
            right: Vec::with_capacity(n),
            left: Vec::with_capacity(n),
        }
    }
}

/// Value emitted at step `i` (`before` for steps before the start).
#[inline]
pub fn at(v: &[f64], i: isize, before: f64) -> f64 {
    if i < 0 {
        before
    } else {
        v[i as usize]
    }
}

/// Inputs of one run of the time loop.
#[derive(Debug, Clone, Copy)]
pub struct RunSetup<'a> {
    /// The striker.
    pub striker: Line,
    /// The incident bar.
    pub incident: Line,
    /// The transmission bar.
    pub transmission: Line,
    /// Striker velocity at impact, m/s.
    pub striker_velocity_m_s: f64,
    /// Number of steps.
    pub steps: usize,
    /// Time step, s.
    pub dt_s: f64,
    /// When given, the force wave arriving at the specimen from the incident
    /// bar at each step (a dispersed incident pulse) replaces the delay line.
    pub incident_at_face: Option<&'a [f64]>,
}

/// What one run produced, per step.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// Waves of the incident bar.
    pub incident: Waves,
    /// Waves of the transmission bar.
    pub transmission: Waves,
    /// Specimen faces.
    pub faces: Vec<Faces>,
    /// Force between striker and incident bar, N.
    pub contact_force_n: Vec<f64>,
    /// Largest damage in the specimen at the end.
    pub max_damage: f64,
    /// Why the specimen stopped the loop early (see [`Specimen::error`]).
    pub specimen_error: Option<String>,
}

/// Advance the whole bar system `setup.steps` steps.
pub fn run(setup: &RunSetup, end: &mut ImpactEnd, specimen: &mut dyn Specimen) -> RunOutput {
    let n = setup.steps;
    let (ns, ni, nt) = (
        setup.striker.cells as isize,
        setup.incident.cells as isize,
        setup.transmission.cells as isize,
    );
    let (zs, zi) = (setup.striker.impedance_kg_s, setup.incident.impedance_kg_s);
    // Striker in free flight before impact: N = 0, v = v0 → R = -L = Zs·v0/2.
    let r0 = 0.5 * zs * setup.striker_velocity_m_s;
    let mut st = Waves::with_capacity(n);
    let mut inc = Waves::with_capacity(n);
    let mut tr = Waves::with_capacity(n);
    let mut faces = Vec::with_capacity(n);
    let mut contact = Vec::with_capacity(n);
    for step in 0..n {
        let s = step as isize;
        // Striker free end: N = 0.
        st.right.push(-at(&st.left, s - ns, -r0));
        // Impact end.
        let a_st = at(&st.right, s - ns, r0);
        let b_in = at(&inc.left, s - ni, 0.0);
        let nc = end.step(a_st, b_in, zs, zi, setup.dt_s);
        st.left.push(nc - a_st);
        inc.right.push(nc - b_in);
        contact.push(nc);
        // Specimen.
        let a = match setup.incident_at_face {
            Some(w) => w.get(step).copied().unwrap_or(0.0),
            None => at(&inc.right, s - ni, 0.0),
        };
        let b = at(&tr.left, s - nt, 0.0);
        let f = specimen.step(a, b);
        if let Some(e) = specimen.error() {
            return RunOutput {
                incident: inc,
                transmission: tr,
                faces,
                contact_force_n: contact,
                max_damage: specimen.max_damage(),
                specimen_error: Some(format!(
                    "at step {step} (t = {:.2} µs): {e}",
                    step as f64 * setup.dt_s * 1e6
                )),
            };
        }
        inc.left.push(f.n1 - a);
        tr.right.push(f.n2 - b);
        faces.push(f);
        // Transmission bar far end: free.
        tr.left.push(-at(&tr.right, s - nt, 0.0));
    }
    RunOutput {
        incident: inc,
        transmission: tr,
        faces,
        contact_force_n: contact,
        max_damage: specimen.max_damage(),
        specimen_error: None,
    }
}
