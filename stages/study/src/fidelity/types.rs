//! Params and artifact of `study.fidelity`.

use frostrock_energy::BalanceParams;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Bar slots in fidelity order (coarse to fine).
pub const BAR_SLOTS: [&str; 3] = ["lumped", "wave", "dem"];
/// The UCS slot.
pub const UCS_SLOT: &str = "ucs";

/// Params of `study.fidelity`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct FidelityParams {
    /// Label of the reference level, as the report lists it
    /// (`slot: axis=value,...`, e.g. `wave: specimen_cells=200`); default
    /// empty: the last level of the finest connected slot.
    pub reference: String,
    /// Energy balance of each bar level (same params as `energy.balance`).
    pub energy: BalanceParams,
}

impl frostrock_params::Validate for FidelityParams {}

/// One compared quantity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Quantity {
    /// Short name, e.g. `dynamic strength`.
    pub name: String,
    /// Unit of the values (SI), e.g. `Pa`; `1` for a fraction.
    pub unit: String,
}

/// One fidelity level's values and errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Level {
    /// `slot: fan-in label` (see [`level_label`]).
    pub label: String,
    /// The input slot it came through.
    pub slot: String,
    /// One value per quantity, SI (None: the upstream result has none).
    pub values: Vec<Option<f64>>,
    /// Signed relative error against the reference, one per quantity
    /// (None: undefined, see the module docs).
    pub errors: Vec<Option<f64>>,
}

/// Output of `study.fidelity`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FidelityStudy {
    /// The quantities compared, in the order of each level's values.
    pub quantities: Vec<Quantity>,
    /// Label of the reference level.
    pub reference: String,
    /// The levels, coarse to fine.
    pub levels: Vec<Level>,
    /// What to know when reading the errors.
    pub notes: Vec<String>,
}
