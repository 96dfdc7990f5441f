//! Parameters of `study.summary`.

use frostrock_energy::ParamError;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::targets::StudyTargets;

/// Parameters of `study.summary`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SummaryParams {
    /// Label key of the temperature axis (default `temperature_c`).
    pub temperature_key: String,
    /// Label key of the water axis (default `water`).
    pub water_key: String,
    /// Label key of the gas pressure axis (default `gas_pressure_mpa`).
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

impl SummaryParams {
    /// Check the keys (not empty) and the targets.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (k, v) in [
            ("temperature_key", &self.temperature_key),
            ("water_key", &self.water_key),
            ("pressure_key", &self.pressure_key),
        ] {
            if v.trim().is_empty() {
                return Err(ParamError {
                    field: k.into(),
                    message: "must not be empty".into(),
                });
            }
        }
        self.targets.validate()
    }
}
