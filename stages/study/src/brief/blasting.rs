//! Blasting: our charge factor against the rule of thumb, for the
//! saturated states across the rule's threshold from the reference.

use super::row::{row, Ours};
use crate::case::state_name;
use crate::rows::BriefRow;
use crate::targets::StudyTargets;

fn why(f: Option<f64>, rule: [f64; 2]) -> &'static str {
    match f {
        Some(f) if f > rule[1] => "ours keeps the absorbed energy per volume in step with the energy to the dynamic peak, which is not lower in this state; the rule counts on frozen rock breaking more easily (brittleness), which that demand does not carry",
        Some(f) if f < rule[0] => "ours needs less charge than the rule: the state's energy to the dynamic peak is lower, or its absorbed share η higher",
        Some(_) => "within the rule of thumb",
        None => "no charge factor at this pressure: the specimen of this state or of the reference stayed whole (or absorbed nothing), see the advice",
    }
}

fn difference(f: f64, rule: [f64; 2]) -> String {
    if f >= rule[0] && f <= rule[1] {
        return "within".to_string();
    }
    let edge = if f > rule[1] { rule[1] } else { rule[0] };
    format!("{:+.1} % from the range", 100.0 * (f / edge - 1.0))
}

/// One row per saturated state and gas pressure whose rule factor is not 1.
pub fn rows(ours: &Ours, t: &StudyTargets, out: &mut Vec<BriefRow>) {
    let th = t.rule_threshold_c;
    for (c, f, rule) in ours.charge {
        if c.water != "saturated" || *rule == [1.0, 1.0] {
            continue;
        }
        let b = if c.temperature_c < th {
            let [lo, hi] = t.rule_cut_percent;
            format!("cut {lo}-{hi} % below {th} °C")
        } else {
            let [lo, hi] = t.rule_raise_percent;
            format!("raise {lo}-{hi} % above {th} °C")
        };
        out.push(row(
            "blasting",
            format!(
                "charge change, {}{}",
                state_name(c),
                c.gas_pressure_mpa
                    .map(|g| format!(" at {g} MPa"))
                    .unwrap_or_default()
            ),
            format!("{b}: ×{:.3}-{:.3} against the reference", rule[0], rule[1]),
            f.map(|f| format!("×{f:.3} ({:+.1} %)", 100.0 * (f - 1.0)))
                .unwrap_or_else(|| "–".into()),
            f.map(|f| difference(f, *rule)).unwrap_or_default(),
            why(*f, *rule),
        ));
    }
}
