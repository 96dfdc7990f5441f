//! A dry-run submission of a toy sweep end to end (no Slurm needed): the
//! manifest, the arrays cut below MaxArraySize, the scripts, a task's unit
//! selection through the manifest, the refusal of a changed pipeline, and
//! the status of a submission that was never sent.

use std::path::PathBuf;

use super::manifest::Manifest;
use super::scripts::SlurmOptions;
use super::submit::{submit, SubmitOptions};
use crate::adapters::testkit;
use crate::run::load_plan;

const SWEEP: &str = "name = \"toy\"\n[matrix]\na = [1, 2, 3]\nb = [10, 20]\n[node.src]\nstage = \"test.const\"\nvalue = \"$a\"\n[node.scaled]\nstage = \"test.scale\"\ninputs = { x = \"src\" }\nfactor = \"$b\"\n[node.total]\nstage = \"test.sum\"\ninputs = { xs = { from = \"scaled\", over = [\"a\", \"b\"] } }\n";

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("frostrock-slurm-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("toy.toml"), SWEEP).unwrap();
    dir
}

#[test]
fn a_dry_run_writes_a_manifest_and_scripts_that_a_task_can_use() {
    let dir = scratch("dry");
    let registry = testkit::registry();
    let pipeline = dir.join("toy.toml");
    let opts = SubmitOptions {
        slurm: SlurmOptions {
            partition: Some("debug".into()),
            time: Some("0:10:00".into()),
            cpus: Some(2),
            max_parallel: Some(3),
        },
        dry_run: true,
        cache: Some(dir.join("cache")),
        out: Some(dir.join("out")),
        max_array_size: Some(4),
        preset: None,
    };
    let s = submit(&pipeline, &registry, &opts).unwrap();
    let m = &s.manifest;
    assert_eq!(m.units.len(), 6, "3 x 2 combinations");
    assert_eq!(m.fan_in, ["total"]);
    assert_eq!(m.units[1].instances, ["src[a=1]", "scaled[a=1,b=20]"]);
    let cut: Vec<(usize, Vec<usize>)> = m
        .arrays
        .iter()
        .map(|c| (c.offset, c.tasks.clone()))
        .collect();
    assert_eq!(cut, [(0, vec![0, 1, 2, 3]), (4, vec![0, 1])]);
    assert!(s.jobs.final_job.is_none(), "a dry run submits nothing");
    assert_eq!(s.scripts.len(), 3);
    let array1 = &s.scripts[1].1;
    for line in [
        "#SBATCH --array=0-1%3",
        "#SBATCH --partition=debug",
        "#SBATCH --time=0:10:00",
        "#SBATCH --cpus-per-task=2",
        "unit=$(( SLURM_ARRAY_TASK_ID + 4 ))",
        "--unit \"$unit\" --manifest ",
    ] {
        assert!(
            array1.contains(line),
            "array script lacks {line:?}:\n{array1}"
        );
    }
    assert!(
        s.scripts[2].1.contains("--json >"),
        "the final job keeps its run summary"
    );
    assert!(m.dir.join("final.sbatch").is_file() && m.dir.join("array-0.sbatch").is_file());

    // A task finds its unit through the manifest.
    let read = Manifest::read(&m.dir).unwrap();
    assert_eq!(&read, m);
    let plan = load_plan(&pipeline, &registry).unwrap();
    let sel = super::selection(&plan, Some(5), Some(&m.dir.join("manifest.json")))
        .unwrap()
        .unwrap();
    let ids: Vec<&str> = sel.iter().map(|&i| plan.instances[i].id.as_str()).collect();
    assert_eq!(ids, ["src[a=3]", "scaled[a=3,b=20]"]);
    assert!(super::selection(&plan, Some(6), Some(&m.dir.join("manifest.json"))).is_err());

    // Nothing submitted: every unit says so.
    let st = super::status::status(&m.dir, &registry).unwrap();
    assert_eq!(st.count("not submitted"), 6);
    assert_eq!(st.final_state, "not submitted");

    // A changed pipeline is refused by its tasks and by status.
    std::fs::write(&pipeline, SWEEP.replace("b = [10, 20]", "b = [10, 30]")).unwrap();
    let changed = load_plan(&pipeline, &registry).unwrap();
    let err = super::selection(&changed, Some(0), Some(&m.dir.join("manifest.json"))).unwrap_err();
    assert!(
        err.to_string().contains("changed since it was submitted"),
        "{err}"
    );
    assert_eq!(err.exit_code(), 2);
    assert!(super::status::status(&m.dir, &registry).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cached_units_are_left_out_of_the_next_submission() {
    let dir = scratch("cached");
    let registry = testkit::registry();
    let pipeline = dir.join("toy.toml");
    let cache = crate::cache::Cache::new(dir.join("cache"));
    let plan = load_plan(&pipeline, &registry).unwrap();
    let unit2 = super::selection(&plan, Some(2), None).unwrap().unwrap();
    let opts = crate::exec::ExecOptions {
        use_cache: true,
        ..Default::default()
    };
    crate::exec::execute_only(&plan, &cache, &opts, Some(&unit2), &());
    let sub = SubmitOptions {
        dry_run: true,
        cache: Some(dir.join("cache")),
        out: Some(dir.join("out")),
        max_array_size: Some(1000),
        ..Default::default()
    };
    let s = submit(&pipeline, &registry, &sub).unwrap();
    let tasks: Vec<usize> = s
        .manifest
        .arrays
        .iter()
        .flat_map(|c| c.tasks.iter().map(move |t| c.offset + t))
        .collect();
    assert_eq!(tasks, [0, 1, 3, 4, 5], "unit 2 is all in the cache");
    assert!(s.manifest.units[2].cached_at_submit);
    assert_eq!(
        super::status::status(&s.manifest.dir, &registry)
            .unwrap()
            .units[2]
            .state,
        "done"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
