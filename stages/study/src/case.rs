//! Rock states read from fan-in labels (`temperature_c=-10,water=dry,...`).

use crate::error::StudyError;
use crate::params::SummaryParams;
use crate::rows::Case;

/// The value of `key` in a fan-in label `a=1,b=x`.
pub fn label_value<'a>(label: &'a str, key: &str) -> Option<&'a str> {
    label
        .split(',')
        .filter_map(|kv| kv.split_once('='))
        .find(|(k, _)| k.trim() == key)
        .map(|(_, v)| v.trim())
}

/// The state (and gas pressure, when the label has one) of a label.
pub fn case(p: &SummaryParams, label: &str) -> Result<Case, StudyError> {
    let t = label_value(label, &p.temperature_key)
        .and_then(|v| v.parse::<f64>().ok())
        .ok_or_else(|| {
            StudyError(format!(
                "label `{label}` has no numeric `{}`",
                p.temperature_key
            ))
        })?;
    let w = label_value(label, &p.water_key)
        .ok_or_else(|| StudyError(format!("label `{label}` has no `{}`", p.water_key)))?;
    Ok(Case {
        temperature_c: t,
        water: w.to_string(),
        gas_pressure_mpa: label_value(label, &p.pressure_key).and_then(|v| v.parse().ok()),
    })
}

/// Whether two cases are the same rock state (gas pressure aside).
pub fn same_state(a: &Case, b: &Case) -> bool {
    a.temperature_c == b.temperature_c && a.water == b.water
}

/// `20 °C dry`: the state of a case, as the comparisons name it.
pub fn state_name(c: &Case) -> String {
    format!("{} °C {}", c.temperature_c, c.water)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_label_gives_its_state_and_pressure() {
        let p = SummaryParams::default();
        let c = case(&p, "temperature_c=-10,water=dry,gas_pressure_mpa=0.3").unwrap();
        assert_eq!((c.temperature_c, c.water.as_str()), (-10.0, "dry"));
        assert_eq!(c.gas_pressure_mpa, Some(0.3));
        assert_eq!(state_name(&c), "-10 °C dry");
        assert!(case(&p, "water=dry").is_err());
        assert_eq!(label_value("a=1, b = x", "b"), Some("x"));
    }
}
