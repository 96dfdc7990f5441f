//! Cumulative energy accounting: what went into the assembly (initial energy,
//! wall work, booked external changes) and what left it (Coulomb friction,
//! local damping, broken bonds), each term summed in a fixed order so that
//! it has the same bits at any thread count.
//!
//! Balance (closed by the leapfrog scheme up to the integration error of
//! contact onsets and of the half-step kinetic energy, see the tests):
//!   initial + wall work + external
//!     = kinetic + rotational + contact strain + bond strain + wall strain
//!       + friction + damping + broken-bond energy.
//!
//! Discrete definitions (each is the exact discrete work of the central
//! difference scheme, whose kinetic energy changes in a step by
//! ΔE_k = (F + F_d)·(v⁻ + v⁺)/2·Δt):
//! - damping: W_d = −Σ_i [F_d,i·(v⁻ + v⁺)/2 + M_d,i·(ω⁻ + ω⁺)/2]·Δt, the
//!   work of the local damping force over the step's mean velocity;
//! - friction: a spring F ← F_rot − k_s·Δu_s whose trial value exceeds the
//!   Coulomb cap μ·F_n is scaled back to F_cap; the step dissipates
//!   D = (F_rot + F_cap)·(F_trial − F_cap)/(2·k_s), the mean shear force over
//!   the step times the slip increment (F_trial − F_cap)/k_s. This is the
//!   elastic energy the cap removes from the spring, evaluated so that the
//!   trapezoidal spring work telescopes exactly. A contact that opens drops
//!   its shear spring: its energy |F_s|²/(2·k_s) (at most μ·F_n of the step
//!   before, so tiny) is booked as friction too;
//! - broken bond: for each spring part c (normal, shear, twist, bending) of
//!   stiffness k_c, the bilinear mean F_c⁻·F_c⁺/(2·k_c) of the state before
//!   and after the breaking step's increment: the stored energy to first
//!   order in the increment, and the value that closes the discrete balance;
//! - wall work: W = −Σ_w F_{particles→wall}·v_w·Δt (a static wall does none).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::energy::EnergyReport;

/// Cumulative energy put into and dissipated by the assembly since the solver
/// was built, J. All terms are sums in a fixed order (bit-identical at any
/// thread count). Get it with `DemState::dissipation`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Dissipation {
    /// Mechanical energy (kinetic + rotational + all strain terms) when the solver was built, J.
    pub initial_j: f64,
    /// Work done by the moving walls (platens) on the particles, J
    /// (−Σ F_{particles→wall}·v_wall·Δt; positive when the platens compress).
    pub wall_work_j: f64,
    /// Energy booked by `Solver::external_change` (thermal growth,
    /// thermal bond forces; the change of the stored energy it caused), J.
    pub external_j: f64,
    /// Energy dissipated by Coulomb sliding at contacts, J (incl. the shear
    /// spring energy dropped when a contact opens).
    pub friction_j: f64,
    /// Work of local non-viscous damping, translational part, J.
    pub damping_translational_j: f64,
    /// Work of local non-viscous damping, rotational part, J.
    pub damping_rotational_j: f64,
    /// Strain energy of bonds at the moment they broke (normal, shear,
    /// twist and bending springs), J.
    pub broken_bond_j: f64,
}

impl Dissipation {
    /// Total damping work (translational + rotational), J.
    pub fn damping_j(&self) -> f64 {
        self.damping_translational_j + self.damping_rotational_j
    }

    /// Everything put in: initial energy + wall work + external changes, J.
    pub fn input_j(&self) -> f64 {
        self.initial_j + self.wall_work_j + self.external_j
    }

    /// Everything dissipated: friction + damping + broken bonds, J.
    pub fn dissipated_j(&self) -> f64 {
        self.friction_j + self.damping_j() + self.broken_bond_j
    }

    /// Balance residual input − (stored + dissipated), J, for the stored
    /// energy `stored` (from `DemState::energy`).
    pub fn residual_j(&self, stored: &EnergyReport) -> f64 {
        self.input_j() - stored.total_j() - self.dissipated_j()
    }
}
