//! The study's lab figures (`docs/brief.md`: [`crate::targets`], and the
//! NMR table the freezing curve carries) set beside our results: the lab's value, ours,
//! the difference, and why they part. The reasons are the physics the study
//! itself states and the models this run used; a figure we do not produce is
//! said to be missing, never filled in.

mod bar;
mod blasting;
mod pore;
mod row;
mod specimen;

pub use row::Ours;

use crate::rows::BriefRow;
use crate::targets::StudyTargets;

/// All comparisons that our rows allow, scale by scale; what cannot be
/// compared goes to `notes`.
pub fn compare(ours: &Ours, targets: &StudyTargets, notes: &mut Vec<String>) -> Vec<BriefRow> {
    let mut out = Vec::new();
    pore::rows(ours, targets, &mut out, notes);
    specimen::rows(ours, targets, &mut out, notes);
    bar::rows(ours, targets, &mut out);
    bar::energy_rows(ours, targets, &mut out);
    blasting::rows(ours, targets, &mut out);
    out
}
