//! Toy stage kinds for the runner's own unit tests (compiled in tests only):
//! a constant source, a scaling node (that fails on request), one that
//! starts after a scaling node on the same input, and a fan-in sum.

use std::sync::Arc;

use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::stage::{Adapter, Ctx, InputSpec, Inputs, Stage, StageError, TypedStage};

/// A number artifact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Number {
    /// The value.
    pub value: f64,
}

/// `test.const` params.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ConstParams {
    /// The value.
    #[schemars(range(min = -1e6, max = 1e6))]
    pub value: f64,
    /// A label (free text).
    pub label: String,
}
impl Validate for ConstParams {}

/// Emits its value.
pub struct Const;
impl TypedStage for Const {
    const KIND: &'static str = "test.const";
    const VERSION: &'static str = "1";
    const ABOUT: &'static str = "emit a number";
    const INPUTS: &'static [InputSpec] = &[];
    type Params = ConstParams;
    type Output = Number;
    const OUTPUT: &'static str = "Number";
    fn run(p: &ConstParams, _: &Inputs, _: &Ctx) -> Result<Number, StageError> {
        Ok(Number { value: p.value })
    }
}

/// `test.scale` params.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ScaleParams {
    /// Factor.
    pub factor: f64,
    /// Fail on purpose.
    pub fail: bool,
}
impl Validate for ScaleParams {}
impl Default for ScaleParams {
    fn default() -> Self {
        ScaleParams {
            factor: 1.0,
            fail: false,
        }
    }
}

/// Multiplies its input.
pub struct Scale;
impl TypedStage for Scale {
    const KIND: &'static str = "test.scale";
    const VERSION: &'static str = "1";
    const ABOUT: &'static str = "scale a number";
    const INPUTS: &'static [InputSpec] = &[InputSpec::one("x", &["Number"], "the number")];
    type Params = ScaleParams;
    type Output = Number;
    const OUTPUT: &'static str = "Number";
    fn run(p: &ScaleParams, inputs: &Inputs, _: &Ctx) -> Result<Number, StageError> {
        if p.fail {
            return Err(StageError::failed("asked to fail"));
        }
        Ok(Number {
            value: inputs.one::<Number>("x")?.value * p.factor,
        })
    }
}

/// Scales like `test.scale`, started after a `test.scale` node reading the
/// same artifact on `x` (as `dem.calibrate` after `dem.ucs`).
pub struct Follow;
impl TypedStage for Follow {
    const KIND: &'static str = "test.follow";
    const VERSION: &'static str = "1";
    const ABOUT: &'static str = "scale a number, after a test.scale on the same input";
    const INPUTS: &'static [InputSpec] = &[InputSpec::one("x", &["Number"], "the number")];
    const RUNS_AFTER: &'static [(&'static str, &'static str)] = &[("test.scale", "x")];
    type Params = ScaleParams;
    type Output = Number;
    const OUTPUT: &'static str = "Number";
    fn run(p: &ScaleParams, inputs: &Inputs, ctx: &Ctx) -> Result<Number, StageError> {
        Scale::run(p, inputs, ctx)
    }
}

/// `test.sum` params.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SumParams {}
impl Validate for SumParams {}

/// Labels and sum of a fan-in.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Sum {
    /// Labels of the collected inputs, in order.
    pub labels: Vec<String>,
    /// Their sum.
    pub total: f64,
}

/// Sums a fan-in.
pub struct SumStage;
impl TypedStage for SumStage {
    const KIND: &'static str = "test.sum";
    const VERSION: &'static str = "1";
    const ABOUT: &'static str = "sum across an axis";
    const INPUTS: &'static [InputSpec] = &[InputSpec::many("xs", &["Number"], "numbers")];
    type Params = SumParams;
    type Output = Sum;
    const OUTPUT: &'static str = "Sum";
    fn run(_: &SumParams, inputs: &Inputs, _: &Ctx) -> Result<Sum, StageError> {
        let xs = inputs.many::<Number>("xs")?;
        Ok(Sum {
            labels: xs.iter().map(|(l, _)| l.clone()).collect(),
            total: xs.iter().map(|(_, n)| n.value).sum(),
        })
    }
}

/// The toy registry.
pub fn registry() -> super::Registry {
    let stages: Vec<Arc<dyn Stage>> = vec![
        Arc::new(Adapter::<Const>::default()),
        Arc::new(Adapter::<Scale>::default()),
        Arc::new(Adapter::<Follow>::default()),
        Arc::new(Adapter::<SumStage>::default()),
    ];
    super::Registry::from_stages(stages)
}
