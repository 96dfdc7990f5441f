//! What the comparisons read ([`Ours`]) and how a row of them is written.

use frostrock_pore::FreezingCurve;

use crate::labelled::Labelled;
use crate::rows::{BarRow, BriefRow, ChargeRow, FitRow, PoreRow, SpecimenRow};

/// Our rows of every scale, as the summary built them.
pub struct Ours<'a> {
    /// Pore scale.
    pub pore: &'a [PoreRow],
    /// The freezing curves (with the NMR table they were compared with).
    pub curves: &'a Labelled<FreezingCurve>,
    /// Specimen scale.
    pub specimen: &'a [SpecimenRow],
    /// Bar and energy scale.
    pub bar: &'a [BarRow],
    /// Fits per state.
    pub fits: &'a [FitRow],
    /// Charge factors.
    pub charge: &'a [ChargeRow],
}

/// One row.
pub fn row(
    scale: &str,
    quantity: String,
    brief: String,
    ours: String,
    difference: String,
    why: &str,
) -> BriefRow {
    BriefRow {
        scale: scale.into(),
        quantity,
        brief,
        ours,
        difference,
        why: why.into(),
    }
}

/// Relative difference of ours against the brief's, as text.
pub fn rel(ours: f64, brief: f64) -> String {
    format!("{:+.1} %", 100.0 * (ours / brief - 1.0))
}

/// The smallest and largest of the values ((MAX, MIN) for none).
pub fn span(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)))
}
