//! Main crack angle of a calibrated specimen at a chosen resolution.
//!
//! Run mode (pack, freeze for the −20 °C states, calibrate by the secant of
//! `dem.calibrate` from a starting guess of the scales, dump every trial's
//! UCS result as JSON):
//!
//! `cargo run --release -p frostrock-dem --example crack_angle -- run s|d RADIUS_SCALE RATE S_E20 S_SIGMA20 S_E-20 S_SIGMA-20 MAX_TRIALS OUT_PREFIX`
//!
//! `s` = saturated (−20 °C with `study_linear` growth, as
//! `pipelines/dem-saturated.toml`), `d` = dry (ice fraction 0 on the path, as
//! `pipelines/dem-dry.toml`); one packing (seed 11) serves 20 °C, then
//! −20 °C. S_E / S_SIGMA scale the brief's moduli / bond strengths of each
//! state's first trial (a guess from a coarser calibration saves trials at
//! 8,000 particles). Writes OUT_PREFIX{s20,s-20,d20,d-20}.json.
//!
//! Analyse mode (the main crack plane of every trial in a dump, by the
//! robust detector and by the old least-scatter plane of all cracks):
//!
//! `cargo run --release -p frostrock-dem --example crack_angle -- analyse OUT.json [MORE.json ...]`

use frostrock_dem::analysis::least_scatter_plane;
use frostrock_dem::crack_plane::{find_main_crack, quality_at_angle, CrackPlaneParams};
use frostrock_dem::procedures::calibrate::scaled_material;
use frostrock_dem::procedures::ucs::UcsResult;
use frostrock_dem::solver::bonds::BondStatus;
use frostrock_dem::{
    calibrate_next, freeze, pack, CalibrateParams, FreezeParams, GrowthLaw, MaterialParams, Next,
    PackParams, PathPoint, Trial, UcsParams,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// One dump: the specimen and each trial's full UCS result.
#[derive(Serialize, Deserialize)]
struct Dump {
    state: String,
    radius_scale: f64,
    particles: usize,
    bonds: usize,
    pack_s: f64,
    freeze_s: f64,
    trials: Vec<DumpTrial>,
}

#[derive(Serialize, Deserialize)]
struct DumpTrial {
    modulus_scale: f64,
    strength_scale: f64,
    ucs_s: f64,
    result: UcsResult,
}

fn cpu_s() -> f64 {
    // utime + stime of this process from /proc/self/stat (clock ticks, 100/s).
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let after = s.rsplit_once(')')?.1.to_string();
            let f: Vec<&str> = after.split_whitespace().collect();
            let u: f64 = f.get(11)?.parse().ok()?;
            let k: f64 = f.get(12)?.parse().ok()?;
            Some((u + k) / 100.0)
        })
        .unwrap_or(f64::NAN)
}

fn run(args: &[String]) {
    let water = args[0].clone();
    let num = |i: usize| -> f64 { args[i].parse().expect("number") };
    let (scale, rate) = (num(1), num(2));
    let guesses = [(num(3), num(4)), (num(5), num(6))];
    let max_trials: u64 = args[7].parse().expect("max trials");
    let prefix = args[8].clone();
    let saturated = match water.as_str() {
        "s" => true,
        "d" => false,
        _ => panic!("water state must be s (saturated) or d (dry)"),
    };
    let material = if saturated {
        MaterialParams::brief_saturated()
    } else {
        MaterialParams::brief_dry()
    };
    let t0 = Instant::now();
    let pp = PackParams {
        radius_scale: scale,
        saturation: if saturated { 1.0 } else { 0.0 },
        material: material.clone(),
        ..Default::default()
    };
    let packed = pack(&pp, 11, &mut ()).expect("pack");
    let pack_s = t0.elapsed().as_secs_f64();
    println!(
        "{water}: packed {} particles, {} bonds in {pack_s:.0} s wall, {:.0} s CPU so far",
        packed.particles.len(),
        packed.bonds.len(),
        cpu_s()
    );
    for (k, frozen) in [false, true].into_iter().enumerate() {
        let (se0, ss0) = guesses[k];
        let state = format!("{water}{}", if frozen { "-20" } else { "20" });
        let peak = match state.as_str() {
            "s20" => 40.0,
            "s-20" => 58.7,
            "d20" => 52.3,
            _ => 57.6,
        };
        let out = format!("{prefix}{state}.json");
        calibrate_state(
            &state,
            frozen,
            saturated,
            peak,
            scale,
            rate,
            (se0, ss0),
            max_trials,
            &packed,
            &material,
            pack_s,
            &out,
            t0,
        );
    }
}

#[allow(clippy::too_many_arguments)]
fn calibrate_state(
    state: &str,
    frozen: bool,
    saturated: bool,
    peak: f64,
    scale: f64,
    rate: f64,
    (se0, ss0): (f64, f64),
    max_trials: u64,
    packed: &frostrock_dem::Specimen,
    material: &MaterialParams,
    pack_s: f64,
    out: &str,
    t0: Instant,
) {
    let mut sp = packed.clone();
    let t1 = Instant::now();
    if frozen {
        let mut fp = FreezeParams {
            growth_law: GrowthLaw::StudyLinear,
            ..Default::default()
        };
        if !saturated {
            fp.path = [0.0, -10.0, -20.0]
                .iter()
                .map(|&t| PathPoint {
                    temperature_c: t,
                    ice_fraction: 0.0,
                    ice_volume_expansion: frostrock_dem::procedures::freeze::ICE_VOLUME_EXPANSION,
                    sustained_pressure_pa: None,
                })
                .collect();
        }
        sp = freeze(&fp, &sp, &mut ()).expect("freeze").specimen;
    }
    let freeze_s = t1.elapsed().as_secs_f64();
    let cp = CalibrateParams {
        target_peak_mpa: peak,
        target_modulus_gpa: 4.0,
        max_trials,
        ucs: UcsParams {
            strain_rate_per_s: rate,
            ..Default::default()
        },
        ..Default::default()
    };
    let base = scaled_material(material, se0, ss0);
    let mut history: Vec<Trial> = Vec::new();
    let mut dump = Dump {
        state: state.to_string(),
        radius_scale: scale,
        particles: sp.particles.len(),
        bonds: sp.bonds.len(),
        pack_s,
        freeze_s,
        trials: Vec::new(),
    };
    loop {
        match calibrate_next(&cp, &base, &history).expect("calibrate") {
            Next::Done(r) => {
                println!(
                    "{state}: done, converged {}, peak {:.2} MPa (err {:+.1} %), E {:.3} GPa, {:.0} s wall, {:.0} s CPU",
                    r.converged,
                    r.peak_stress_pa * 1e-6,
                    100.0 * r.peak_error,
                    r.youngs_modulus_pa.unwrap_or(f64::NAN) * 1e-9,
                    t0.elapsed().as_secs_f64(),
                    cpu_s()
                );
                break;
            }
            Next::Run {
                modulus_scale,
                strength_scale,
                material,
            } => {
                let t2 = Instant::now();
                let up = UcsParams {
                    material: Some(material),
                    ..cp.ucs.clone()
                };
                let r = frostrock_dem::ucs(&up, &sp, &mut ()).expect("ucs");
                let ucs_s = t2.elapsed().as_secs_f64();
                println!(
                    "{state}: trial s_E {:.4} s_σ {:.4} (×{se0}, ×{ss0}): peak {:.2} MPa, E {:.3} GPa, cracks t{} s{}, reported main crack angle {:?}, {ucs_s:.0} s wall, {:.0} s CPU",
                    modulus_scale * se0,
                    strength_scale * ss0,
                    r.peak_stress_pa * 1e-6,
                    r.youngs_modulus_window_pa.unwrap_or(f64::NAN) * 1e-9,
                    r.tensile_cracks,
                    r.shear_cracks,
                    r.main_crack_angle_deg,
                    cpu_s()
                );
                history.push(Trial::from_ucs(
                    modulus_scale,
                    strength_scale,
                    &r,
                    cp.modulus_measure,
                ));
                dump.trials.push(DumpTrial {
                    modulus_scale: modulus_scale * se0,
                    strength_scale: strength_scale * ss0,
                    ucs_s,
                    result: r,
                });
                std::fs::write(out, serde_json::to_string(&dump).expect("json")).expect("write");
            }
        }
    }
}

fn analyse(path: &str) {
    let dump: Dump =
        serde_json::from_str(&std::fs::read_to_string(path).expect("read")).expect("json");
    println!(
        "{}: {} particles, {} bonds, radius_scale {}, pack {:.0} s, freeze {:.0} s",
        dump.state, dump.particles, dump.bonds, dump.radius_scale, dump.pack_s, dump.freeze_s
    );
    for (k, t) in dump.trials.iter().enumerate() {
        let r = &t.result;
        let c = &r.curve;
        let kp = (0..c.axial_stress_pa.len())
            .max_by(|&a, &b| c.axial_stress_pa[a].total_cmp(&c.axial_stress_pa[b]))
            .unwrap_or(0);
        let t_peak = c.time_s.get(kp).copied().unwrap_or(0.0);
        let post = r.cracks.iter().filter(|x| x.time_s >= t_peak).count();
        println!(
            "  trial {k}: s_E {:.4} s_σ {:.4}: peak {:.2} MPa at {:.3} %, E {:.3} GPa, cracks {} (t{} s{}), {post} after the peak, ucs {:.0} s",
            t.modulus_scale,
            t.strength_scale,
            r.peak_stress_pa * 1e-6,
            100.0 * r.strain_at_peak,
            r.youngs_modulus_window_pa.unwrap_or(f64::NAN) * 1e-9,
            r.cracks.len(),
            r.tensile_cracks,
            r.shear_cracks,
            t.ucs_s
        );
        let old = least_scatter_plane(&r.cracks);
        let old_post: Vec<_> = r
            .cracks
            .iter()
            .filter(|x| x.time_s >= t_peak)
            .cloned()
            .collect();
        println!(
            "    least-scatter plane of all cracks: {:?}; of post-peak cracks: {:?}",
            old.map(|o| (round2(o.0), round2(o.1))),
            least_scatter_plane(&old_post).map(|o| (round2(o.0), round2(o.1)))
        );
        let auto = find_main_crack(&r.cracks, &CrackPlaneParams::default()).expect("params");
        let profile: Vec<String> = (4..=13)
            .map(|k| {
                let a = 5.0 * k as f64;
                let q = quality_at_angle(&r.cracks, &CrackPlaneParams::default(), a)
                    .expect("params")
                    .unwrap_or(f64::NAN);
                format!("{a:.0}°: {q:.3}")
            })
            .collect();
        println!(
            "    best quality of the planes at each angle to the axis: {}",
            profile.join(", ")
        );
        let h0 = auto.map(|m| m.half_width_m).unwrap_or(1e-3);
        for (label, p) in [
            ("all cracks, auto h", CrackPlaneParams::default()),
            (
                "post-peak cracks, auto h",
                CrackPlaneParams {
                    from_time_s: Some(t_peak),
                    ..Default::default()
                },
            ),
            (
                "all cracks, h/2",
                CrackPlaneParams {
                    half_width_m: Some(0.5 * h0),
                    ..Default::default()
                },
            ),
            (
                "all cracks, 2h",
                CrackPlaneParams {
                    half_width_m: Some(2.0 * h0),
                    ..Default::default()
                },
            ),
        ] {
            let t0 = Instant::now();
            match find_main_crack(&r.cracks, &p).expect("params") {
                Some(m) => {
                    let members: Vec<_> = r
                        .cracks
                        .iter()
                        .filter(|x| p.from_time_s.is_none_or(|t| x.time_s >= t))
                        .filter(|x| {
                            (m.normal.dot(x.position_m) - m.offset_m).abs() <= m.half_width_m
                        })
                        .collect();
                    let shear = members
                        .iter()
                        .filter(|x| x.status == BondStatus::BrokenShear)
                        .count();
                    println!(
                        "    main crack ({label}): {:.2}° to the axis, quality {:.3} (densest slab before the refinement {:.2}°, {:.3}), {} of {} cracks in the slab (h {:.2} mm, {:.0} % shear), normal ({:.3}, {:.3}, {:.3}), offset {:.2} mm, {:.2} s",
                        m.angle_to_axis_deg,
                        m.quality,
                        m.slab_angle_to_axis_deg,
                        m.slab_quality,
                        m.members,
                        m.cracks_used,
                        m.half_width_m * 1e3,
                        100.0 * shear as f64 / members.len().max(1) as f64,
                        m.normal.x,
                        m.normal.y,
                        m.normal.z,
                        m.offset_m * 1e3,
                        t0.elapsed().as_secs_f64()
                    );
                }
                None => println!("    main crack ({label}): none"),
            }
        }
    }
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("run") if args.len() >= 10 => run(&args[1..]),
        Some("analyse") if args.len() >= 2 => {
            for a in &args[1..] {
                analyse(a)
            }
        }
        _ => eprintln!("usage: crack_angle run s|d RADIUS_SCALE RATE S_E20 S_SIGMA20 S_E-20 S_SIGMA-20 MAX_TRIALS OUT_PREFIX"),
    }
}
