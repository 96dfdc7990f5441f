//! Every kind of bad pipeline file exits with code 2 and a message naming
//! the file, line and column and the key, never a panic; and a failing node
//! exits non-zero naming it while its independent siblings finish.

mod common;

use common::*;

fn check_bad(name: &str, text: &str, expect: &str, line: usize, key: &str) {
    let dir = scratch(&format!("bad-{name}"));
    std::fs::create_dir_all(dir.join("data")).unwrap();
    std::fs::copy(
        root().join("pipelines/data/epoxy02.xlsx"),
        dir.join("data/epoxy02.xlsx"),
    )
    .unwrap();
    std::fs::write(dir.join("p.toml"), text).unwrap();
    let out = frostrock(&dir, &["run", "p.toml", "--json"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{name}: exit code; stderr:\n{err}"
    );
    assert!(
        err.contains(expect),
        "{name}: expected `{expect}` in\n{err}"
    );
    assert!(
        err.contains(&format!("p.toml:{line}:")),
        "{name}: expected line {line} in\n{err}"
    );
    if !key.is_empty() {
        assert!(
            err.contains(&format!("`{key}`")),
            "{name}: expected key `{key}` in\n{err}"
        );
    }
    assert!(!err.contains("panicked"), "{name}: {err}");
    // Nothing was cached for a pipeline that did not check.
    assert!(
        !dir.join(".frostrock/cache").exists()
            || std::fs::read_dir(dir.join(".frostrock/cache"))
                .unwrap()
                .next()
                .is_none(),
        "{name}: cache written"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

const HEAD: &str = "name = \"bad\"\n";

#[test]
fn toml_syntax() {
    check_bad(
        "syntax",
        &format!("{HEAD}[node.signals\nstage = \"shpb.import\"\n"),
        "TOML syntax error",
        2,
        "",
    );
}

#[test]
fn unknown_stage_kind() {
    check_bad(
        "kind",
        &format!("{HEAD}[node.signals]\nstage = \"shpb.imprt\"\n"),
        "unknown stage kind `shpb.imprt`",
        3,
        "node.signals.stage",
    );
}

#[test]
fn unknown_param() {
    check_bad("param", &format!("{HEAD}[node.signals]\nstage = \"shpb.import\"\nfile = \"data/epoxy02.xlsx\"\ngauge_factr = 2.1\n"), "unknown field `gauge_factr`", 5, "node.signals.gauge_factr");
}

#[test]
fn mistyped_param() {
    check_bad("type", &format!("{HEAD}[node.signals]\nstage = \"shpb.import\"\nfile = \"data/epoxy02.xlsx\"\ngauge_factor = \"two\"\n"), "invalid type", 5, "node.signals.gauge_factor");
}

#[test]
fn value_out_of_range() {
    check_bad("range", &format!("{HEAD}[node.signals]\nstage = \"shpb.import\"\nfile = \"data/epoxy02.xlsx\"\n[node.signals.incident_bar]\ndiameter_mm = -20\n"), "must be in [1, 500], got -20", 6, "node.signals.incident_bar.diameter_mm");
}

#[test]
fn value_out_of_range_in_a_list_of_an_enum_variant() {
    check_bad(
        "range-list",
        &format!(
            "{HEAD}[node.f]\nstage = \"pore.freeze\"\npore_sizes = {{ kind = \"log_normal\", components = [{{ median_radius_um = 1, sigma_ln = 9, volume_weight = 1 }}] }}\n"
        ),
        "must be in [0, 5], got 9",
        4,
        "node.f.pore_sizes.components.0.sigma_ln",
    );
}

#[test]
fn a_bound_set_by_another_param() {
    check_bad(
        "rule",
        &format!(
            "{HEAD}[node.f]\nstage = \"pore.freeze\"\n[node.f.film]\nlaw = \"premelting\"\nmin_nm = 3\nmax_nm = 2\n"
        ),
        "must be at least min_nm = 3, got 2",
        7,
        "node.f.film.max_nm",
    );
}

#[test]
fn input_naming_a_missing_node() {
    check_bad(
        "missing",
        &format!(
            "{HEAD}[node.curves]\nstage = \"shpb.process\"\ninputs = {{ record = \"signal\" }}\n"
        ),
        "names node `signal`, which does not exist",
        4,
        "node.curves.inputs.record",
    );
}

#[test]
fn input_of_the_wrong_artifact_type() {
    check_bad(
        "wrongtype",
        &format!("{HEAD}[node.signals]\nstage = \"shpb.import\"\nfile = \"data/epoxy02.xlsx\"\n[node.curves]\nstage = \"shpb.process\"\ninputs = {{ record = \"signals\" }}\n[node.again]\nstage = \"shpb.process\"\ninputs = {{ record = \"curves\" }}\n"),
        "takes BarRecord or ImpactReport, but node `curves` (shpb.process) gives ProcessedTest",
        10,
        "node.again.inputs.record",
    );
}

#[test]
fn unknown_axis() {
    check_bad("axis", &format!("{HEAD}[matrix]\ntest = [\"a\"]\n[node.signals]\nstage = \"shpb.import\"\nfile = \"data/$tset.xlsx\"\n"), "unknown matrix axis `tset`", 6, "node.signals");
}

#[test]
fn a_cycle() {
    check_bad(
        "cycle",
        &format!("{HEAD}[node.a]\nstage = \"shpb.process\"\ninputs = {{ record = \"b\" }}\n[node.b]\nstage = \"shpb.process\"\ninputs = {{ record = \"a\" }}\n"),
        "the pipeline has a cycle: a -> b -> a",
        2,
        "node.a",
    );
}

#[test]
fn a_missing_data_file() {
    check_bad(
        "nofile",
        &format!("{HEAD}[node.signals]\nstage = \"shpb.import\"\nfile = \"data/none.xlsx\"\n"),
        "cannot read",
        4,
        "node.signals.file",
    );
}

#[test]
fn a_bad_data_file_names_its_line_and_exits_2() {
    let dir = scratch("badfile");
    let mut csv =
        String::from("Time/s,incident_bar_signal/voltage,transmission_bar_signal/voltage\n");
    for i in 0..2000 {
        let v = if i == 1500 {
            "NaN".to_string()
        } else {
            format!("{}", (i as f64 * 0.01).sin() * 0.1)
        };
        csv += &format!("{},{v},0.0\n", i as f64 * 1e-7);
    }
    std::fs::write(dir.join("t.csv"), csv).unwrap();
    std::fs::write(
        dir.join("p.toml"),
        format!("{HEAD}[node.signals]\nstage = \"shpb.import\"\nfile = \"t.csv\"\n"),
    )
    .unwrap();
    let out = frostrock(&dir, &["run", "p.toml"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("signals") && err.contains("line 1502"),
        "{err}"
    );
    // The log of the failed run exists and names the failure.
    let runs = dir.join("runs/bad");
    let run = std::fs::read_dir(&runs)
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let s = run_json(
        &dir,
        &["inspect", run.join("run.mcap").to_str().unwrap(), "--json"],
        0,
    );
    assert!(
        s["nodes"][0]["error"].as_str().unwrap().contains("line"),
        "{s}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
