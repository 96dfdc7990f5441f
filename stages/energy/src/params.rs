//! Parameters of `energy.balance` and `energy.trend`.

use crate::integral::IntegrationRule;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default window: the whole processing window.
pub const DEFAULT_BALANCE_WINDOW: BalanceWindow = BalanceWindow::Whole;
/// Default integration rule: trapezoid (exact for band-limited samples).
pub const DEFAULT_INTEGRATION_RULE: IntegrationRule = IntegrationRule::Trapezoid;
/// Default for fitting trend lines through the origin: no.
pub const DEFAULT_THROUGH_ORIGIN: bool = false;

/// Over which part of the face window the energies are integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BalanceWindow {
    /// The whole window of `shpb.process` (incident pulse foot to its end,
    /// or `window_us`): the energy split of the full loading.
    Whole,
    /// From the window start to the three-wave peak stress: the energy taken
    /// up until failure begins.
    ToPeakStress,
}

/// Parameters of `energy.balance`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct BalanceParams {
    /// Integration window.
    pub window: BalanceWindow,
    /// Integration rule.
    pub rule: IntegrationRule,
}

impl Default for BalanceParams {
    fn default() -> Self {
        Self {
            window: DEFAULT_BALANCE_WINDOW,
            rule: DEFAULT_INTEGRATION_RULE,
        }
    }
}

/// Every field is an enum, so every deserialised value is valid.
impl Validate for BalanceParams {}

/// Parameters of `energy.trend`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct TrendParams {
    /// Fit `y = b·E_i` (no intercept) instead of `y = a + b·E_i`. R² is
    /// `1 - SS_res/SS_tot` about the mean either way.
    pub through_origin: bool,
}

impl Default for TrendParams {
    fn default() -> Self {
        Self {
            through_origin: DEFAULT_THROUGH_ORIGIN,
        }
    }
}

/// No numeric fields: always valid.
impl Validate for TrendParams {}
