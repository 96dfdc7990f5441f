//! Parameters of `study.summary`.

use frostrock_params::{check_not_blank, key, ParamError, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::targets::StudyTargets;

/// Parameters of `study.summary`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SummaryParams {
    /// Label key of the temperature axis.
    pub temperature_key: String,
    /// Label key of the water axis.
    pub water_key: String,
    /// Label key of the gas pressure axis.
    pub pressure_key: String,
    /// The lab's figures set beside ours (each default is the study's value).
    pub targets: StudyTargets,
}

impl Default for SummaryParams {
    fn default() -> Self {
        SummaryParams {
            temperature_key: "temperature_c".into(),
            water_key: "water".into(),
            pressure_key: "gas_pressure_mpa".into(),
            targets: StudyTargets::default(),
        }
    }
}

impl Validate for SummaryParams {
    /// The label keys are named; the targets' pairs are in order.
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        check_not_blank(
            at,
            [
                ("temperature_key", self.temperature_key.as_str()),
                ("water_key", &self.water_key),
                ("pressure_key", &self.pressure_key),
            ],
        )?;
        self.targets.rules(&key(at, "targets"))
    }
}
