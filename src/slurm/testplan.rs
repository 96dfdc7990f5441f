//! Plans of the toy stages for this module's unit tests.

use std::sync::Arc;

use crate::adapters::testkit;
use crate::pipeline::{check, parse, FileSource, Plan, Source};

struct NoFiles;
impl FileSource for NoFiles {
    fn read(&self, path: &str) -> Result<Arc<[u8]>, String> {
        Err(format!("no file {path}"))
    }
}

/// The checked plan of a pipeline text of `test.*` stages (panics on a bad text).
pub fn plan_of(text: &str) -> Plan {
    let source = Source {
        path: "p.toml".into(),
        text: text.into(),
    };
    check(
        parse(&source).expect("parses"),
        &testkit::registry(),
        &NoFiles,
    )
    .expect("checks")
}
