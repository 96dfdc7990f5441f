//! Tests of the order the runner starts nodes in: a stage's `RUNS_AFTER`.

use std::sync::Mutex;

use super::tests::plan_of;
use super::Instance;
use crate::cache::Cache;
use crate::exec::{execute, ExecOptions, NodeResult, RunObserver, Status};

/// Keeps "started ID" and "finished ID" in the order they happened.
#[derive(Default)]
struct Events(Mutex<Vec<String>>);

impl RunObserver for Events {
    fn node_started(&self, inst: &Instance) {
        self.0.lock().unwrap().push(format!("started {}", inst.id));
    }
    fn node_finished(&self, inst: &Instance, _: &NodeResult) {
        self.0.lock().unwrap().push(format!("finished {}", inst.id));
    }
}

/// `follow` is declared before `scale`, so one worker thread would start it
/// first; it reads the artifact `scale` reads (`other` a different one).
const PIPELINE: &str = r#"
name = "s"
[node.a]
stage = "test.const"
value = 3
[node.b]
stage = "test.const"
value = 4
[node.follow]
stage = "test.follow"
inputs = { x = "a" }
[node.other]
stage = "test.follow"
inputs = { x = "b" }
[node.scale]
stage = "test.scale"
inputs = { x = "a" }
factor = 2
"#;

fn events(text: &str, name: &str) -> (Vec<String>, Vec<NodeResult>) {
    let dir = std::env::temp_dir().join(format!("frostrock-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let obs = Events::default();
    let r = execute(
        &plan_of(text).unwrap(),
        &Cache::new(&dir),
        &ExecOptions {
            use_cache: true,
            jobs: 1,
            ..Default::default()
        },
        &obs,
    );
    let _ = std::fs::remove_dir_all(&dir);
    (obs.0.into_inner().unwrap(), r)
}

fn at(ev: &[String], what: &str) -> usize {
    ev.iter()
        .position(|e| e == what)
        .unwrap_or_else(|| panic!("no `{what}` in {ev:?}"))
}

#[test]
fn a_node_starts_after_the_node_it_runs_after_on_the_same_input() {
    let (ev, r) = events(PIPELINE, "runs-after");
    assert!(r.iter().all(|x| x.status == Status::Miss), "{ev:?}");
    assert!(
        at(&ev, "started follow") > at(&ev, "finished scale"),
        "{ev:?}"
    );
}

#[test]
fn a_node_with_nothing_to_wait_for_runs_in_its_wave() {
    let text = PIPELINE.replace(
        "[node.scale]\nstage = \"test.scale\"",
        "[node.scale]\nstage = \"test.follow\"",
    );
    let (ev, r) = events(&text, "runs-after-alone");
    assert!(r.iter().all(|x| x.status == Status::Miss), "{ev:?}");
    // Three `test.follow` nodes and no `test.scale`: declaration order.
    assert!(
        at(&ev, "started follow") < at(&ev, "started scale"),
        "{ev:?}"
    );
}
