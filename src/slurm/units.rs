//! Splitting an expanded plan into independent units, one job-array task
//! each, and the plan hash that ties a manifest to the plan it was made of.
//!
//! - The *fan-in side* is every instance with a fan-in input
//!   ([`Wire::Many`]) and everything downstream of one: it needs the results
//!   of many units, so it runs in the final job.
//! - The *unit axes* are the matrix axes that some instance off the fan-in
//!   side varies over, in matrix order.
//! - There is one unit per combination of the unit axes (last axis fastest,
//!   as the matrix expands). A unit holds the instances off the fan-in side
//!   whose axis values agree with its combination; an instance that does not
//!   vary over an axis agrees with every value of it.
//!
//! A unit is closed under ancestors: a plain input varies over a subset of
//! the axes of the node reading it (`pipeline::check`), and an input from
//! the fan-in side would put the reader on that side. So no task waits for
//! another. An instance that several units hold (an upstream node that is
//! not swept) is computed by whichever task reaches it first while the
//! others wait on its cache-entry lock and then read it.

use std::collections::BTreeSet;

use serde_json::Value;

use crate::exec::{deps, with_ancestors};
use crate::pipeline::{Plan, Wire};

/// One independent unit of work: a job-array task.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// Its number (the array task id, before any offset).
    pub index: usize,
    /// The combination of unit-axis values it covers, in matrix order.
    pub axes: Vec<(String, Value)>,
    /// Indices into `plan.instances`, in plan order.
    pub instances: Vec<usize>,
}

/// A plan split into units and the final (fan-in) side.
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    /// The units, by index.
    pub units: Vec<Unit>,
    /// Instances on the fan-in side, in plan order (run by the final job).
    pub fan_in: Vec<usize>,
}

/// Split a plan into units.
pub fn split(plan: &Plan) -> Split {
    let n = plan.instances.len();
    let mut fan_side = vec![false; n];
    for (i, inst) in plan.instances.iter().enumerate() {
        let gathers = inst.inputs.iter().any(|(_, w)| matches!(w, Wire::Many(_)));
        // Plan order is topological, so inputs are decided before readers.
        fan_side[i] = gathers || deps(inst).iter().any(|&j| fan_side[j]);
    }
    let used: BTreeSet<&str> = plan
        .instances
        .iter()
        .zip(&fan_side)
        .filter(|(_, &f)| !f)
        .flat_map(|(inst, _)| inst.axes.iter().map(|(a, _)| a.as_str()))
        .collect();
    let axes: Vec<(String, Vec<Value>)> = plan
        .decl
        .matrix
        .iter()
        .filter(|a| used.contains(a.name.as_str()))
        .map(|a| {
            (
                a.name.clone(),
                a.values.iter().map(|v| v.to_json()).collect(),
            )
        })
        .collect();
    let mut combos: Vec<Vec<(String, Value)>> = vec![Vec::new()];
    for (name, values) in &axes {
        combos = combos
            .iter()
            .flat_map(|c| {
                values
                    .iter()
                    .map(move |v| [c.clone(), vec![(name.clone(), v.clone())]].concat())
            })
            .collect();
    }
    let units = combos
        .into_iter()
        .enumerate()
        .map(|(index, combo)| {
            let members: BTreeSet<usize> = (0..n)
                .filter(|&i| !fan_side[i])
                .filter(|&i| {
                    plan.instances[i]
                        .axes
                        .iter()
                        .all(|(a, v)| combo.iter().any(|(b, w)| a == b && v == w))
                })
                .collect();
            let closed = with_ancestors(plan, &members);
            debug_assert_eq!(closed, members, "a unit is closed under ancestors");
            Unit {
                index,
                axes: combo,
                instances: closed.into_iter().collect(),
            }
        })
        .collect();
    Split {
        units,
        fan_in: (0..n).filter(|&i| fan_side[i]).collect(),
    }
}

/// A hash of everything in a plan that decides its results: the name,
/// seed, and per instance its id, stage kind and version, canonical
/// params, wiring, and the bytes of the files it reads. A manifest records
/// it; a task of a changed pipeline refuses to run.
pub fn plan_hash(plan: &Plan) -> String {
    let mut h = blake3::Hasher::new();
    let mut field = |bytes: &[u8]| {
        h.update(&(bytes.len() as u64).to_le_bytes());
        h.update(bytes);
    };
    field(b"frostrock-plan-v1");
    field(plan.decl.name.as_bytes());
    field(&plan.decl.seed.to_le_bytes());
    for inst in &plan.instances {
        field(inst.id.as_bytes());
        field(inst.stage.kind().as_bytes());
        field(inst.stage.version().as_bytes());
        field(inst.checked.canonical.to_string().as_bytes());
        for (name, wire) in &inst.inputs {
            field(name.as_bytes());
            let from: Vec<usize> = match wire {
                Wire::One(j) => vec![*j],
                Wire::Many(list) => list.iter().map(|(_, j)| *j).collect(),
            };
            for j in from {
                field(plan.instances[j].id.as_bytes());
            }
        }
        for f in &inst.files {
            field(f.path.as_bytes());
            field(blake3::hash(&f.bytes).as_bytes());
        }
    }
    h.finalize().to_hex().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slurm::testplan::plan_of;

    /// The pipeline tests' sweep with an un-swept branch: `base` and `after`.
    fn sweep() -> String {
        let branch = r#"[node.base]
stage = "test.const"
value = 1
[node.after]
stage = "test.scale"
inputs = { x = "base" }
"#;
        format!("{}{branch}", crate::pipeline::tests::SWEEP)
    }

    fn ids(plan: &Plan, list: &[usize]) -> Vec<String> {
        list.iter().map(|&i| plan.instances[i].id.clone()).collect()
    }

    #[test]
    fn one_unit_per_combination_of_the_swept_axes_with_shared_upstream_in_each() {
        let p = plan_of(&sweep());
        let s = split(&p);
        assert_eq!(s.units.len(), 6, "axes a (3 values) and b (2 values)");
        assert_eq!(ids(&p, &s.fan_in), ["total"]);
        let u = &s.units[3];
        assert_eq!(
            u.axes,
            vec![
                ("a".to_string(), serde_json::json!(2)),
                ("b".to_string(), serde_json::json!("y"))
            ]
        );
        assert_eq!(
            ids(&p, &u.instances),
            ["src[a=2]", "lab[b=y]", "twice[a=2]", "base", "after"]
        );
        // Every off-fan-in instance is in some unit; the un-swept ones in all.
        let all: BTreeSet<usize> = s
            .units
            .iter()
            .flat_map(|u| u.instances.iter().copied())
            .collect();
        assert_eq!(all.len() + s.fan_in.len(), p.instances.len());
        let base = p.instances.iter().position(|i| i.id == "base").unwrap();
        assert!(s.units.iter().all(|u| u.instances.contains(&base)));
        for u in &s.units {
            assert_eq!(
                with_ancestors(&p, &u.instances.iter().copied().collect()).len(),
                u.instances.len()
            );
        }
    }

    #[test]
    fn a_plan_without_a_matrix_is_one_unit() {
        let p = plan_of("name = \"t\"\n[node.a]\nstage = \"test.const\"\nvalue = 3\n[node.b]\nstage = \"test.scale\"\ninputs = { x = \"a\" }\n");
        let s = split(&p);
        assert_eq!(s.units.len(), 1);
        assert_eq!(ids(&p, &s.units[0].instances), ["a", "b"]);
        assert!(s.fan_in.is_empty());
    }

    #[test]
    fn the_plan_hash_follows_params_but_not_comments() {
        let h = plan_hash(&plan_of(&sweep()));
        assert_eq!(h, plan_hash(&plan_of(&format!("# a comment\n{}", sweep()))));
        assert_ne!(
            h,
            plan_hash(&plan_of(&sweep().replace("factor = 2", "factor = 3")))
        );
        assert_ne!(
            h,
            plan_hash(&plan_of(&sweep().replace("a = [1, 2, 3]", "a = [1, 2, 4]")))
        );
    }
}
