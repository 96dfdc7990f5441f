//! Notes on the absorbed share η = E_a/E_i: how it moves with the incident
//! energy in each state and with temperature at each gas pressure, and why.

use crate::rows::BarRow;

/// How the absorbed share η moves with the incident energy in each state,
/// and why, read off the bar rows (a note per state with three tests or
/// more): a test that did not load its specimen to failure
/// (`ProcessedTest::loaded_to_failure`) returns most of the pulse; among the
/// broken ones η holds when the dynamic strength rises with the pulse and falls when it does not (the face force is capped at a
/// strength that does not move, so more of a larger pulse is reflected).
pub fn absorbed_share_notes(bar: &[BarRow]) -> Vec<String> {
    let mut states: Vec<(f64, String)> = Vec::new();
    for b in bar {
        let k = (b.case.temperature_c, b.case.water.clone());
        if !states.contains(&k) {
            states.push(k);
        }
    }
    let mut out = Vec::new();
    for (t, w) in states {
        let mut rows: Vec<(f64, f64, f64, bool)> = bar
            .iter()
            .filter(|b| b.case.temperature_c == t && b.case.water == w)
            .filter_map(|b| {
                let e = b.energies_j?;
                Some((
                    e[0],
                    b.absorbed_fraction?,
                    b.dynamic_strength_pa,
                    b.loaded_to_failure,
                ))
            })
            .collect();
        if rows.len() < 3 {
            continue;
        }
        rows.sort_by(|a, b| a.0.total_cmp(&b.0));
        let list = rows
            .iter()
            .map(|r| format!("{:.3}{}", r.1, if r.3 { "" } else { " (unbroken)" }))
            .collect::<Vec<_>>()
            .join(", ");
        let broken: Vec<&(f64, f64, f64, bool)> = rows.iter().filter(|r| r.3).collect();
        let why = if broken.len() < rows.len() && !broken.is_empty() {
            "a pulse that does not reach the dynamic strength leaves the specimen whole: it rebounds and returns most of the energy, so η jumps once the pulse breaks it".to_string()
        } else if broken.len() >= 2 {
            let (first, last) = (broken[0], broken[broken.len() - 1]);
            let strength_rise = last.2 / first.2 - 1.0;
            if last.1 < 0.9 * first.1 && strength_rise < 0.05 {
                format!("the dynamic strength rises by only {:.0} % over these pulses, so the face force is capped near it and a larger pulse is reflected more (η ≲ 2x − x², x = σ_d/σ_incident)", 100.0 * strength_rise)
            } else {
                format!("the dynamic strength rises with the pulse ({:+.0} % from the weakest to the strongest broken test, the rate law and the particles' inertia), so the specimen takes a steady share", 100.0 * strength_rise)
            }
        } else {
            "no test broke the specimen: η is the small loss of an elastic rebound".to_string()
        };
        out.push(format!(
            "η at {t} °C {w}, by incident energy ({:.0}-{:.0} J): {list}; {why}",
            rows[0].0,
            rows[rows.len() - 1].0
        ));
    }
    // With temperature: the warmest against the coldest state of each water
    // state at each gas pressure.
    let mut keys: Vec<(String, f64)> = Vec::new();
    for b in bar {
        if let Some(g) = b.case.gas_pressure_mpa {
            let k = (b.case.water.clone(), g);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
    }
    for (w, g) in keys {
        let at: Vec<&BarRow> = bar
            .iter()
            .filter(|b| b.case.water == w && b.case.gas_pressure_mpa == Some(g))
            .filter(|b| b.absorbed_fraction.is_some())
            .collect();
        let warm = at
            .iter()
            .max_by(|a, b| a.case.temperature_c.total_cmp(&b.case.temperature_c));
        let cold = at
            .iter()
            .min_by(|a, b| a.case.temperature_c.total_cmp(&b.case.temperature_c));
        let (Some(warm), Some(cold)) = (warm, cold) else {
            continue;
        };
        if warm.case.temperature_c == cold.case.temperature_c {
            continue;
        }
        let (ew, ec) = (
            warm.absorbed_fraction.unwrap_or(0.0),
            cold.absorbed_fraction.unwrap_or(0.0),
        );
        let (broke_w, broke_c) = (warm.loaded_to_failure, cold.loaded_to_failure);
        let why = if !broke_w && !broke_c {
            "neither breaks: both rebound whole and η is the small loss of an elastic bounce"
        } else if broke_w && !broke_c {
            "the colder specimen is too strong for this pulse and stays whole, so it absorbs little"
        } else if !broke_w && broke_c {
            "the warmer specimen stays whole and the colder one breaks, so the colder takes more"
        } else if (ec - ew).abs() < 0.02 {
            "both break and take about the same share: a stronger specimen holds a higher face force but the pulse is the same"
        } else if ec > ew {
            "the colder, stronger specimen holds a higher face force before it breaks and takes more of the pulse"
        } else {
            "the colder specimen takes less of the pulse"
        };
        out.push(format!(
            "η at {g} MPa, {w}, from {} to {} °C: {ew:.3} → {ec:.3} (dynamic strength {:.1} → {:.1} MPa): {why}",
            warm.case.temperature_c,
            cold.case.temperature_c,
            warm.dynamic_strength_pa * 1e-6,
            cold.dynamic_strength_pa * 1e-6
        ));
    }
    out
}
