//! The frozen strength gain of each water state: the lab's (from the
//! targets), ours (the static tests of the matrix) and the share of the
//! lab's gain ours explains.

use crate::rows::{FrozenGainRow, SpecimenRow, FROZEN_C, GAIN_AT_C, WARM_C};
use crate::targets::StudyTargets;

/// The frozen gain of each water state with lab values at 20 and −20 °C
/// ([`WARM_C`], [`FROZEN_C`]), predicted at [`GAIN_AT_C`].
pub fn frozen_gain(specimen: &[SpecimenRow], targets: &StudyTargets) -> Vec<FrozenGainRow> {
    let at = |w: &str, t: f64| {
        specimen
            .iter()
            .find(|s| s.case.water == w && s.case.temperature_c == t)
            .map(|s| s.ucs_pa * 1e-6)
    };
    let mut out = Vec::new();
    for w in ["saturated", "dry"] {
        let (Some(l20), Some(l_20)) = (targets.ucs_mpa(w, WARM_C), targets.ucs_mpa(w, FROZEN_C))
        else {
            continue;
        };
        let predicted = GAIN_AT_C.map(|t| at(w, t));
        if predicted.iter().all(Option::is_none) {
            continue;
        }
        let lab_gain = l_20 / l20 - 1.0;
        let predicted_gain = match (predicted[0], predicted[2]) {
            (Some(a), Some(b)) if a > 0.0 => Some(b / a - 1.0),
            _ => None,
        };
        out.push(FrozenGainRow {
            water: w.into(),
            lab_mpa: [l20, l_20],
            predicted_mpa: predicted,
            lab_gain,
            predicted_gain,
            share_explained: predicted_gain.map(|g| g / lab_gain),
        });
    }
    out
}
