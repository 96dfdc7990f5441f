//! Plans of the toy stages for this module's unit tests.

use crate::pipeline::Plan;

/// The checked plan of a pipeline text of `test.*` stages (panics on a bad text).
pub fn plan_of(text: &str) -> Plan {
    crate::pipeline::tests::plan_of(text).expect("parses and checks")
}
