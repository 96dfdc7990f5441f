//! Tests of parsing, checking and expansion with the toy stages.

use std::sync::Arc;

use super::*;
use crate::adapters::testkit;
use crate::cache::Cache;
use crate::exec::{execute, ExecOptions, Status};

struct NoFiles;
impl FileSource for NoFiles {
    fn read(&self, path: &str) -> Result<Arc<[u8]>, String> {
        Err(format!("no file {path}"))
    }
}

/// The checked plan of a pipeline text of `test.*` stages (no files to read).
pub(crate) fn plan_of(text: &str) -> Result<Plan, Diagnostic> {
    let source = Source {
        path: "p.toml".into(),
        text: text.into(),
    };
    check(parse(&source)?, &testkit::registry(), &NoFiles)
}

fn err_of(text: &str) -> Diagnostic {
    match plan_of(text) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(d) => d,
    }
}

/// A sweep over two axes: a swept source, a swept label, a scaled node and a
/// fan-in over `a`.
pub(crate) const SWEEP: &str = r#"
name = "t"
[matrix]
a = [1, 2, 3]
b = ["x", "y"]
[node.src]
stage = "test.const"
value = "$a"
[node.lab]
stage = "test.const"
value = 5
label = "case-$b"
[node.twice]
stage = "test.scale"
inputs = { x = "src" }
factor = 2
[node.total]
stage = "test.sum"
inputs = { xs = { from = "twice", over = ["a"] } }
"#;

#[test]
fn nodes_expand_only_over_the_axes_they_use() {
    let p = plan_of(SWEEP).unwrap();
    let ids: Vec<&str> = p.instances.iter().map(|i| i.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "src[a=1]",
            "src[a=2]",
            "src[a=3]",
            "lab[b=x]",
            "lab[b=y]",
            "twice[a=1]",
            "twice[a=2]",
            "twice[a=3]",
            "total"
        ]
    );
    let lab = &p.instances[4];
    assert_eq!(lab.checked.canonical["label"], "case-y");
    assert_eq!(p.instances[1].checked.canonical["value"], 2.0);
}

#[test]
fn fan_in_collects_in_matrix_order_and_reruns_nothing_twice() {
    let p = plan_of(SWEEP).unwrap();
    let dir = std::env::temp_dir().join(format!("frostrock-exec-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cache = Cache::new(&dir);
    let opts = ExecOptions {
        use_cache: true,
        ..Default::default()
    };
    let r = execute(&p, &cache, &opts, &());
    let total = r
        .last()
        .unwrap()
        .output
        .as_ref()
        .unwrap()
        .decode::<testkit::Sum>()
        .unwrap();
    assert_eq!(total.labels, ["a=1", "a=2", "a=3"]);
    assert_eq!(total.total, 12.0);
    // lab[b=x] and lab[b=y] differ only in label, so they are different keys;
    // a rerun is all hits.
    assert!(r.iter().all(|x| x.status == Status::Miss));
    let r2 = execute(&p, &cache, &opts, &());
    assert!(r2.iter().all(|x| x.status == Status::Hit));
    // Editing one param reruns that node and its descendants only; an
    // unchanged output stops the wave (backdating): factor 2 -> 2.0 is the
    // same canonical params, so nothing reruns at all.
    let edited = SWEEP.replace("factor = 2", "factor = 2.0");
    let r3 = execute(&plan_of(&edited).unwrap(), &cache, &opts, &());
    assert!(r3.iter().all(|x| x.status == Status::Hit));
    let edited = SWEEP.replace("value = \"$a\"", "value = \"$a\"\nlabel = \"new\"");
    let p4 = plan_of(&edited).unwrap();
    let r4 = execute(&p4, &cache, &opts, &());
    let reran: Vec<&str> = r4
        .iter()
        .filter(|x| x.status == Status::Miss)
        .map(|x| p4.instances[x.index].id.as_str())
        .collect();
    // src changed params, but its output (the value) is the same bytes, so
    // twice and total hit the cache.
    assert_eq!(reran, ["src[a=1]", "src[a=2]", "src[a=3]"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn identical_expanded_nodes_compute_once() {
    let text = r#"
name = "d"
[matrix]
k = [1, 2]
[node.a]
stage = "test.const"
value = 3
label = "case $k"
[node.b]
stage = "test.scale"
inputs = { x = "a" }
[node.c]
stage = "test.sum"
inputs = { xs = { from = "b", over = "k" } }
"#;
    let p = plan_of(text).unwrap();
    let dir = std::env::temp_dir().join(format!("frostrock-dedup-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let r = execute(
        &p,
        &Cache::new(&dir),
        &ExecOptions {
            use_cache: true,
            ..Default::default()
        },
        &(),
    );
    let ids = |s: Status| {
        r.iter()
            .filter(|x| x.status == s)
            .map(|x| p.instances[x.index].id.clone())
            .collect::<Vec<_>>()
    };
    // a[k=1] and a[k=2] differ by label; b[k=1] and b[k=2] have equal inputs
    // and params, so whichever is ready second is served from the other in
    // the same run (the two a nodes end in either order).
    let hits = ids(Status::Hit);
    assert!(hits == ["b[k=1]"] || hits == ["b[k=2]"], "{hits:?}");
    assert_eq!(ids(Status::Miss).len(), 4, "a[k=1], a[k=2], one b and c");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failure_stops_descendants_only() {
    let text = r#"
name = "f"
[node.a]
stage = "test.const"
value = 1
[node.bad]
stage = "test.scale"
inputs = { x = "a" }
fail = true
[node.after]
stage = "test.scale"
inputs = { x = "bad" }
[node.ok]
stage = "test.scale"
inputs = { x = "a" }
factor = 3
"#;
    let p = plan_of(text).unwrap();
    let dir = std::env::temp_dir().join(format!("frostrock-fail-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let cache = Cache::new(&dir);
    let r = execute(
        &p,
        &cache,
        &ExecOptions {
            use_cache: true,
            ..Default::default()
        },
        &(),
    );
    let st: Vec<(String, Status)> = r
        .iter()
        .map(|x| (p.instances[x.index].id.clone(), x.status.clone()))
        .collect();
    assert_eq!(st[1], ("bad".into(), Status::Failed));
    assert_eq!(st[2], ("after".into(), Status::Skipped("bad".into())));
    assert_eq!(st[3], ("ok".into(), Status::Miss));
    // Nothing of the failed node was cached.
    assert!(cache.meta(r[1].key.as_ref().unwrap()).is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn results_do_not_depend_on_thread_count() {
    let p = plan_of(SWEEP).unwrap();
    let hashes = |jobs| {
        let dir =
            std::env::temp_dir().join(format!("frostrock-threads-{}-{jobs}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let r = execute(
            &p,
            &Cache::new(&dir),
            &ExecOptions {
                use_cache: false,
                jobs,
                ..Default::default()
            },
            &(),
        );
        r.iter()
            .map(|x| x.output.as_ref().unwrap().hash.clone())
            .collect::<Vec<_>>()
    };
    let one = hashes(1);
    assert_eq!(one, hashes(2));
    assert_eq!(one, hashes(4));
}

fn line_of(d: &Diagnostic) -> usize {
    d.line_col(d.span.start).0
}

#[test]
fn a_cycle_is_named_before_types_are_checked() {
    let d = err_of("name = \"c\"\n[node.a]\nstage = \"no.such\"\ninputs = { x = \"b\" }\n[node.b]\nstage = \"test.scale\"\ninputs = { x = \"a\" }\n");
    assert!(d.message.contains("cycle: a -> b -> a"), "{}", d.message);
    assert_eq!(line_of(&d), 2);
    let d = err_of("name = \"c\"\n[node.a]\nstage = \"test.scale\"\ninputs = { x = \"a\" }\n");
    assert!(d.message.contains("cycle: a -> a"), "{}", d.message);
}

#[test]
fn each_bad_pipeline_names_its_line_and_key() {
    let cases: &[(&str, &str, usize, &str)] = &[
        ("name = \"x\"\n[node.a\nstage = 1\n", "TOML syntax", 2, ""),
        ("name = \"x\"\n[node.a]\nstage = \"test.nope\"\n", "unknown stage kind `test.nope`", 3, "node.a.stage"),
        ("name = \"x\"\n[node.a]\nstage = \"test.const\"\nvalu = 3\n", "unknown field `valu`", 4, "node.a.valu"),
        ("name = \"x\"\n[node.a]\nstage = \"test.const\"\nvalue = \"three\"\n", "invalid type", 4, "node.a.value"),
        ("name = \"x\"\n[node.a]\nstage = \"test.const\"\nvalue = 2e7\n", "must be in [-1e6, 1e6]", 4, "node.a.value"),
        ("name = \"x\"\n[node.a]\nstage = \"test.scale\"\ninputs = { x = \"zz\" }\n", "names node `zz`, which does not exist", 4, "node.a.inputs.x"),
        ("name = \"x\"\n[node.s]\nstage = \"test.sum\"\ninputs = { xs = { from = \"t\", over = [\"k\"] } }\n[node.t]\nstage = \"test.const\"\n[node.a]\nstage = \"test.scale\"\ninputs = { x = \"s\" }\n", "takes Number, but node `s` (test.sum) gives Sum", 9, "node.a.inputs.x"),
        ("name = \"x\"\n[node.a]\nstage = \"test.const\"\nlabel = \"$nope\"\n", "unknown matrix axis `nope`", 4, "node.a"),
        ("name = \"x\"\n[node.a]\nstage = \"test.scale\"\n", "needs input `x`", 2, "node.a.inputs"),
        ("name = \"x\"\nbogus = 1\n[node.a]\nstage = \"test.const\"\n", "unknown top-level key `bogus`", 2, "bogus"),
    ];
    for (text, msg, line, key) in cases {
        let d = err_of(text);
        assert!(
            d.message.contains(msg),
            "expected `{msg}` in `{}`",
            d.message
        );
        assert_eq!(line_of(&d), *line, "line for `{msg}`: {d}");
        if !key.is_empty() {
            assert_eq!(d.key.as_deref(), Some(*key), "key for `{msg}`");
        }
        let shown = d.to_string();
        assert!(shown.contains(&format!("p.toml:{line}:")), "{shown}");
    }
}
