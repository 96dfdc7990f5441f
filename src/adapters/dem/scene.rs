//! A DEM snapshot as a `foxglove.SceneUpdate` message: at most
//! [`MAX_PARTICLE_SPHERES`] particles and [`MAX_CRACK_SPHERES`] cracks as
//! spheres, lengths in millimetres (frame `specimen_mm`; the 50 mm specimen
//! then fills Foxglove's default view, which is sized for metres).
//!
//! Subsampling is deterministic: particle `i` is drawn when `i % k == 0`,
//! `k = ⌈n / MAX_PARTICLE_SPHERES⌉`, the same particles in every frame of a
//! stage (particles are numbered in Z-order, so every k-th one is spread over
//! the whole specimen); cracks likewise over the crack list (in order of
//! breaking). The entity metadata says how many of how many are drawn.
//!
//! Colours: rock sandstone tan, liquid water blue, water at or below 0 °C
//! (ice, or partly frozen) pale cyan; a particle that has lost a bond is
//! red. Cracks sit at the broken bonds' centres, 0.8 of the mean particle
//! diameter, red when tensile and yellow when shear.

use frostrock_dem::observer::Snapshot;
use frostrock_dem::solver::bonds::BondStatus;
use frostrock_dem::Phase;

use crate::log::scene::{scene_update, Entity, Sphere};

/// Most particle spheres in one message.
pub const MAX_PARTICLE_SPHERES: usize = 4000;
/// Most crack spheres in one message.
pub const MAX_CRACK_SPHERES: usize = 1000;

const ROCK: [f32; 4] = [0.76, 0.62, 0.45, 1.0];
const WATER: [f32; 4] = [0.20, 0.45, 0.90, 1.0];
const ICE: [f32; 4] = [0.75, 0.92, 1.0, 1.0];
const DAMAGED: [f32; 4] = [0.80, 0.10, 0.10, 1.0];
const TENSILE: [f32; 4] = [1.0, 0.15, 0.15, 1.0];
const SHEAR: [f32; 4] = [1.0, 0.85, 0.10, 1.0];
const MM: f64 = 1e3;

/// Indices `0, k, 2k, …` below `n` with `k = ⌈n / cap⌉` (at most `cap`).
pub fn stride(n: usize, cap: usize) -> impl Iterator<Item = usize> {
    let k = n.div_ceil(cap.max(1)).max(1);
    (0..n).step_by(k)
}

/// The scene message of one snapshot of `stage` at simulated `time_s`.
pub fn scene_message(stage: &str, time_s: f64, snap: &Snapshot) -> Vec<u8> {
    let p = snap.particles;
    let n = p.len();
    let mut damaged = vec![false; n];
    for b in snap.bonds {
        if b.status != BondStatus::Intact {
            for e in b.ends {
                if let Some(d) = damaged.get_mut(e as usize) {
                    *d = true;
                }
            }
        }
    }
    let particles: Vec<Sphere> = stride(n, MAX_PARTICLE_SPHERES)
        .map(|i| {
            let x = p.position_m[i];
            let rgba = if damaged[i] {
                DAMAGED
            } else {
                match p.phase[i] {
                    Phase::Rock => ROCK,
                    Phase::Water if p.temperature_k[i] <= 273.15 => ICE,
                    Phase::Water => WATER,
                }
            };
            Sphere {
                position: [x.x * MM, x.y * MM, x.z * MM],
                diameter: 2.0 * p.radius_m[i] * MM,
                rgba,
            }
        })
        .collect();
    let mean_d = 2.0 * p.radius_m.iter().sum::<f64>() / n.max(1) as f64 * MM;
    let c = snap.cracks;
    let cracks: Vec<Sphere> = stride(c.len(), MAX_CRACK_SPHERES)
        .map(|k| {
            let x = c[k].position_m;
            Sphere {
                position: [x.x * MM, x.y * MM, x.z * MM],
                diameter: 0.8 * mean_d,
                rgba: if c[k].status == BondStatus::BrokenTensile {
                    TENSILE
                } else {
                    SHEAR
                },
            }
        })
        .collect();
    let meta = |drawn: usize, of: usize, what: &str| {
        vec![
            ("stage".to_string(), stage.to_string()),
            ("sim_time_s".to_string(), format!("{time_s:e}")),
            ("units".to_string(), "mm".to_string()),
            (
                "drawn".to_string(),
                format!(
                    "{drawn} of {of} {what} (stride {})",
                    of.div_ceil(drawn.max(1)).max(1)
                ),
            ),
        ]
    };
    let entities = [
        Entity {
            id: "particles".into(),
            frame_id: "specimen_mm".into(),
            time_s,
            metadata: meta(particles.len(), n, "particles"),
            spheres: particles,
        },
        Entity {
            id: "cracks".into(),
            frame_id: "specimen_mm".into(),
            time_s,
            metadata: meta(cracks.len(), c.len(), "cracks"),
            spheres: cracks,
        },
    ];
    scene_update(&entities)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stride_draws_at_most_cap_spread_over_all() {
        assert_eq!(stride(10, 4).collect::<Vec<_>>(), vec![0, 3, 6, 9]);
        assert_eq!(stride(3, 4000).count(), 3);
        assert_eq!(stride(0, 4000).count(), 0);
        for n in [4000, 4001, 65_000, 64_638] {
            let v: Vec<usize> = stride(n, 4000).collect();
            assert!(
                v.len() <= 4000 && v.len() * 2 > 4000.min(n),
                "{n}: {}",
                v.len()
            );
            assert!(*v.last().unwrap() + n.div_ceil(4000) >= n, "covers the end");
        }
    }
}
