//! The [`DemObserver`] the runner hands a DEM stage: its step counter and a
//! progress line (rate-limited) to the node's sink, and snapshots turned into ParaView
//! files and Foxglove scenes as the node's `vtk` and `scene` choices say.
//!
//! Which snapshot is the final one: the stages offer their last snapshot
//! just before reporting their phase times, so each snapshot is held until
//! the next one (then it was an intermediate one) or `phase_times` (then it
//! was the final one). An intermediate snapshot is kept when its curve
//! sample count is a multiple of the choice's `every_samples`; the final one
//! whenever the choice is not `none`; a snapshot at the time of the one just
//! written is not written twice.
//!
//! Files of a node (`<run dir>/vtk/<node>/`): `particles_NNNN.vtp`,
//! `bonds_NNNN.vtp`, `cracks_NNNN.vtp` for snapshot NNNN, and
//! `particles.pvd`, `bonds.pvd`, `cracks.pvd` listing them against simulated
//! time (rewritten after each snapshot, so a run stopped early leaves a
//! valid series).
//!
//! Phase times (wall-clock seconds per solver phase, [`phase_list`]) go to
//! the sink as they come, for the run log's node record.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use frostrock_dem::observer::Snapshot;
use frostrock_dem::solver::bonds::BondRecord;
use frostrock_dem::solver::{Crack, PhaseTimes};
use frostrock_dem::vtk::xml;
use frostrock_dem::{DemObserver, ParticleSet};

use super::outputs::Snapshots;
use super::scene::scene_message;
use crate::stage::NodeSink;

/// Shortest interval between two progress reports.
const PROGRESS_EVERY: Duration = Duration::from_millis(250);

/// A snapshot copied out of the solver, waiting to be known as final or not.
struct Held {
    stage: String,
    time_s: f64,
    samples: u64,
    particles: ParticleSet,
    bonds: Vec<BondRecord>,
    cracks: Vec<Crack>,
    stress_pa: Vec<[f64; 6]>,
}

impl Held {
    fn snapshot(&self) -> Snapshot<'_> {
        Snapshot {
            particles: &self.particles,
            bonds: &self.bonds,
            cracks: &self.cracks,
            stress_pa: &self.stress_pa,
        }
    }
}

/// Forwards a DEM stage's reports to a node sink.
pub struct RunnerObserver<'a> {
    sink: &'a dyn NodeSink,
    prefix: String,
    vtk: Snapshots,
    scene: Snapshots,
    samples: BTreeMap<String, u64>,
    last_progress: Option<Instant>,
    held: Option<Held>,
    vtk_frames: Vec<(f64, usize)>,
    last_vtk_time: Option<f64>,
    last_scene_time: Option<f64>,
}

impl<'a> RunnerObserver<'a> {
    /// An observer writing what `vtk` and `scene` ask for.
    pub fn new(sink: &'a dyn NodeSink, vtk: Snapshots, scene: Snapshots) -> Self {
        RunnerObserver {
            sink,
            prefix: String::new(),
            vtk: if sink.output_dir().is_some() {
                vtk
            } else {
                Snapshots::None
            },
            scene,
            samples: BTreeMap::new(),
            last_progress: None,
            held: None,
            vtk_frames: Vec::new(),
            last_vtk_time: None,
            last_scene_time: None,
        }
    }

    /// An observer that only shows progress, each line after `prefix`.
    pub fn progress_only(sink: &'a dyn NodeSink, prefix: String) -> Self {
        let mut o = RunnerObserver::new(sink, Snapshots::None, Snapshots::None);
        o.prefix = prefix;
        o
    }

    fn wanted(choice: Snapshots, samples: u64, last: bool) -> bool {
        match choice {
            Snapshots::None => false,
            Snapshots::Final => last,
            Snapshots::Every(n) => last || (samples > 0 && samples.is_multiple_of(n)),
        }
    }

    fn emit(&mut self, h: Held, last: bool) {
        let same = |t: Option<f64>| t == Some(h.time_s);
        if Self::wanted(self.vtk, h.samples, last) && !same(self.last_vtk_time) {
            self.last_vtk_time = Some(h.time_s);
            if let Err(e) = self.write_vtk(&h) {
                self.sink.warning(&format!("VTK files not written: {e}"));
                self.vtk = Snapshots::None;
            }
        }
        if Self::wanted(self.scene, h.samples, last) && !same(self.last_scene_time) {
            self.last_scene_time = Some(h.time_s);
            self.sink
                .scene(&scene_message(&h.stage, h.time_s, &h.snapshot()));
        }
    }

    fn write_vtk(&mut self, h: &Held) -> Result<(), String> {
        let dir: PathBuf = self.sink.output_dir().ok_or("no output folder")?;
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let k = self.vtk_frames.len();
        self.vtk_frames.push((h.time_s, k));
        let snap = h.snapshot();
        let kinds: [(&str, String); 3] = [
            ("particles", xml::particles_vtp(&snap)),
            ("bonds", xml::bonds_vtp(&snap)),
            ("cracks", xml::cracks_vtp(&h.cracks)),
        ];
        for (kind, text) in kinds {
            let file = dir.join(format!("{kind}_{k:04}.vtp"));
            std::fs::write(&file, text).map_err(|e| format!("{}: {e}", file.display()))?;
            let list: Vec<(f64, String)> = self
                .vtk_frames
                .iter()
                .map(|(t, j)| (*t, format!("{kind}_{j:04}.vtp")))
                .collect();
            let pvd = dir.join(format!("{kind}.pvd"));
            std::fs::write(&pvd, xml::pvd(&list)).map_err(|e| format!("{}: {e}", pvd.display()))?;
        }
        Ok(())
    }
}

impl DemObserver for RunnerObserver<'_> {
    fn progress(&mut self, stage: &str, step: u64, total: Option<u64>, sim_time_s: f64) {
        if !self.sink.shows_progress() {
            return;
        }
        let now = Instant::now();
        if self
            .last_progress
            .is_some_and(|t| now.duration_since(t) < PROGRESS_EVERY)
        {
            return;
        }
        self.last_progress = Some(now);
        self.sink.steps(step, total);
        self.sink
            .progress(&format!("{}{stage}, t = {sim_time_s:.4e} s", self.prefix));
    }

    fn sample(&mut self, stage: &str, _sim_time_s: f64, _values: &[(&str, f64)]) {
        *self.samples.entry(stage.to_string()).or_insert(0) += 1;
    }

    fn snapshot_interval(&self) -> u64 {
        fn gcd(a: u64, b: u64) -> u64 {
            if b == 0 {
                a
            } else {
                gcd(b, a % b)
            }
        }
        gcd(self.vtk.every(), self.scene.every())
    }

    fn wants_snapshots(&self) -> bool {
        self.vtk != Snapshots::None || self.scene != Snapshots::None
    }

    fn snapshot(&mut self, stage: &str, sim_time_s: f64, snap: &Snapshot) {
        if let Some(h) = self.held.take() {
            self.emit(h, false);
        }
        self.held = Some(Held {
            stage: stage.to_string(),
            time_s: sim_time_s,
            samples: self.samples.get(stage).copied().unwrap_or(0),
            particles: snap.particles.clone(),
            bonds: snap.bonds.to_vec(),
            cracks: snap.cracks.to_vec(),
            stress_pa: snap.stress_pa.to_vec(),
        });
    }

    fn phase_times(&mut self, stage: &str, times: &PhaseTimes) {
        if let Some(h) = self.held.take() {
            self.emit(h, true);
        }
        self.sink.phase_times(stage, &phase_list(times));
    }
}

/// The solver's phase times as named seconds, in the solver's loop order.
/// `pairs` is the fused pair pass (contacts and the bond law,
/// [`PhaseTimes::contacts_s`]); `bonds` the crack bookkeeping.
pub fn phase_list(t: &PhaseTimes) -> [(&'static str, f64); 6] {
    [
        ("neighbours", t.neighbours_s),
        ("pairs", t.contacts_s),
        ("bonds", t.bonds_s),
        ("walls", t.walls_s),
        ("thermal", t.thermal_s),
        ("integrate", t.integrate_s),
    ]
}
