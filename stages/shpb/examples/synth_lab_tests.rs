//! Writes the SYNTHETIC Hopkinson-bar tests `synthA.csv` and `synthB.csv`
//! of pipelines/lab-shpb.toml (the issue allows synthetic tests at other
//! striker speeds beside the real epoxy one). Seeded and deterministic:
//!
//! `cargo run --release -p frostrock-shpb --example synth_lab_tests [OUT_DIR]`
//!
//! Physics, not results: a steel striker of the bars' material hits the
//! incident bar at speed `v`, which launches `ε = v/(2·C0)` for `2·L_st/C0`
//! (one-dimensional impact of equal bars, Graff 1975 §2.2) with a
//! raised-cosine rise (a rounded impact face). That pulse travels to the
//! incident gauge and on to the specimen with the Pochhammer-Chree
//! dispersion of the bar (`signal::dispersion::propagate`). The specimen is
//! an epoxy-like elastic-damaging solid (literature-order values, not
//! fitted to the real test): a chain of masses and springs, elastic up to an
//! onset strain, then losing stiffness (damage `D = 1 - ε0/ε_max`, which holds
//! the stress at `E·ε0` while it crushes, and unloads along the damaged
//! secant), loaded through the bar impedances, `F1 = Z·(2·C0·ε_i - v_front)` and
//! `F2 = Z·v_back` (the characteristic relations of the bars). The faces give
//! `ε_r = ε_i - v_front/C0` and `ε_t = v_back/C0`, which travel to the gauges
//! with dispersion. The recorder then adds a baseline offset, Gaussian noise
//! of the size seen in the real file, and quantises the volts
//! (0.000501 strain per volt, compression negative, like the real file).
//! Later reflections from the bar ends are not modelled.

use frostrock_shpb::signal::dispersion::propagate;
use frostrock_shpb::BarProps;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::f64::consts::PI;
use std::fmt::Write as _;

/// Recorder sampling interval (12.5 MHz, as the real epoxy file), s.
const DT: f64 = 8e-8;
/// Samples in a record (as the real file).
const N: usize = 20_000;
/// Time of the first sample, s.
const T0: f64 = -2.0e-4;
/// Extra samples simulated before the record starts (the pulse is launched
/// at the striker end of the incident bar, before the recorder triggers).
const PRE: usize = 4_000;
/// Strain per volt of the gauge amplifiers.
const STRAIN_PER_VOLT: f64 = 0.000501;

/// One synthetic test.
struct Test {
    name: &'static str,
    striker_speed_m_s: f64,
    striker_length_m: f64,
    rise_s: f64,
    bits: u32,
    noise_v: f64,
    offsets_v: [f64; 2],
    seed: u64,
}

/// The epoxy-like specimen: Φ10 × 4 mm, as the real test.
struct Specimen {
    modulus_pa: f64,
    density_kg_m3: f64,
    length_m: f64,
    diameter_m: f64,
    onset_strain: f64,
}

fn bar() -> BarProps {
    BarProps::steel(0.02, 2.1)
}

/// Damage of a spring at compressive strain `e`: 0 up to the onset `e0`,
/// then `1 - e0/e`, so the stress `E·(1 - D)·e` stays at `E·e0` (crushing
/// without softening, which would localise in one cell of the chain).
fn damage(e: f64, s: &Specimen) -> f64 {
    if e <= s.onset_strain {
        0.0
    } else {
        1.0 - s.onset_strain / e
    }
}

/// Face strains (reflected, transmitted) for the face incident strain `ei`
/// (sampled every DT), by a chain of `cells` springs integrated with
/// `sub` sub-steps a sample; the bar dashpots are taken implicitly.
fn specimen_response(ei: &[f64], bar: &BarProps, s: &Specimen) -> (Vec<f64>, Vec<f64>) {
    let cells = 8;
    let sub = 8;
    let h = s.length_m / cells as f64;
    let area = PI * s.diameter_m * s.diameter_m / 4.0;
    let k0 = s.modulus_pa * area / h;
    let m_cell = s.density_kg_m3 * area * h;
    let mass: Vec<f64> = (0..=cells)
        .map(|j| {
            if j == 0 || j == cells {
                0.5 * m_cell
            } else {
                m_cell
            }
        })
        .collect();
    let (c0, z) = (bar.wave_speed_m_s(), bar.impedance_kg_s());
    let (mut u, mut v, mut d) = (
        vec![0.0f64; cells + 1],
        vec![0.0f64; cells + 1],
        vec![0.0f64; cells],
    );
    let dts = DT / sub as f64;
    let (mut er, mut et) = (Vec::with_capacity(ei.len()), Vec::with_capacity(ei.len()));
    for k in 0..ei.len() {
        for q in 0..sub {
            let w = q as f64 / sub as f64;
            let e_in = if k + 1 < ei.len() {
                ei[k] * (1.0 - w) + ei[k + 1] * w
            } else {
                ei[k]
            };
            let mut f = vec![0.0; cells];
            for j in 0..cells {
                let strain = (u[j] - u[j + 1]) / h;
                d[j] = d[j].max(damage(strain, s));
                f[j] = k0 * (1.0 - d[j]) * (u[j] - u[j + 1]);
            }
            for j in 0..=cells {
                let inner = if j > 0 { f[j - 1] } else { 0.0 } - if j < cells { f[j] } else { 0.0 };
                v[j] = if j == 0 {
                    (v[j] + dts / mass[j] * (inner + 2.0 * z * c0 * e_in))
                        / (1.0 + dts * z / mass[j])
                } else if j == cells {
                    (v[j] + dts / mass[j] * inner) / (1.0 + dts * z / mass[j])
                } else {
                    v[j] + dts / mass[j] * inner
                };
            }
            for j in 0..=cells {
                u[j] += v[j] * dts;
            }
        }
        er.push(ei[k] - v[0] / c0);
        et.push(v[cells] / c0);
    }
    (er, et)
}

/// The launched pulse: `v/(2·C0)` for `2·L_st/C0` with raised-cosine edges.
fn launched_pulse(t: &Test, bar: &BarProps, start: usize, len: usize) -> Vec<f64> {
    let c0 = bar.wave_speed_m_s();
    let (amp, dur, rise) = (
        t.striker_speed_m_s / (2.0 * c0),
        2.0 * t.striker_length_m / c0,
        t.rise_s,
    );
    (0..len)
        .map(|k| {
            let x = (k as f64 - start as f64) * DT;
            let edge = |y: f64| 0.5 - 0.5 * (PI * (y / rise).clamp(0.0, 1.0)).cos();
            if x < 0.0 || x > dur + rise {
                0.0
            } else {
                amp * edge(x).min(edge(dur + rise - x))
            }
        })
        .collect()
}

fn write_test(t: &Test, out_dir: &std::path::Path) -> std::io::Result<()> {
    let b = bar();
    let specimen = Specimen {
        modulus_pa: 5.0e9,
        density_kg_m3: 1200.0,
        length_m: 0.004,
        diameter_m: 0.010,
        onset_strain: 0.035,
    };
    let (gauge_i, gauge_t) = (1.018, 0.741);
    let impact_to_gauge = b.length_m - gauge_i;
    let m = PRE + N;
    // Launch so that the pulse reaches the incident gauge near t = -30 µs.
    let arrive = PRE + ((-3.0e-5 - T0) / DT) as usize;
    let launch = arrive - (impact_to_gauge / b.wave_speed_m_s() / DT) as usize;
    let p = launched_pulse(t, &b, launch, m);
    let g_inc = propagate(&p, DT, impact_to_gauge, &b);
    let f_inc = propagate(&g_inc, DT, gauge_i, &b);
    let (f_ref, f_tr) = specimen_response(&f_inc, &b, &specimen);
    let g_ref = propagate(&f_ref, DT, gauge_i, &b);
    let g_tr = propagate(&f_tr, DT, gauge_t, &b);
    let mut rng = ChaCha8Rng::seed_from_u64(t.seed);
    let noise = Normal::new(0.0, t.noise_v).expect("noise sigma is positive");
    let step = 10.0 / (1u64 << t.bits) as f64; // ±5 V range
    let quantise = |v: f64| (v.clamp(-5.0, 5.0 - step) / step).round() * step;
    let mut s = String::new();
    writeln!(
        s,
        "# SYNTHETIC split Hopkinson bar test `{}`: NOT a measurement.",
        t.name
    )
    .unwrap();
    writeln!(
        s,
        "# Written by stages/shpb/examples/synth_lab_tests.rs (seed {}): striker {:.1} m/s, {:.0} mm long, steel bars as the real epoxy test,",
        t.seed,
        t.striker_speed_m_s,
        t.striker_length_m * 1e3
    )
    .unwrap();
    writeln!(s, "# epoxy-like elastic-damaging specimen 10 x 4 mm, Pochhammer-Chree dispersion, noise {:.3} V, {}-bit +-5 V recorder,", t.noise_v, t.bits).unwrap();
    writeln!(
        s,
        "# {STRAIN_PER_VOLT} strain per volt, compression negative. See pipelines/data/README.md."
    )
    .unwrap();
    writeln!(
        s,
        "Time/s,incident_bar_signal/voltage,transmission_bar_signal/voltage"
    )
    .unwrap();
    for k in 0..N {
        let j = PRE + k;
        let vi = -(g_inc[j] + g_ref[j]) / STRAIN_PER_VOLT + t.offsets_v[0] + noise.sample(&mut rng);
        let vt = -g_tr[j] / STRAIN_PER_VOLT + t.offsets_v[1] + noise.sample(&mut rng);
        writeln!(
            s,
            "{:.5e},{:.6},{:.6}",
            T0 + k as f64 * DT,
            quantise(vi),
            quantise(vt)
        )
        .unwrap();
    }
    std::fs::write(out_dir.join(format!("{}.csv", t.name)), s)
}

fn main() -> std::io::Result<()> {
    let out = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../pipelines/data")
        });
    let tests = [
        Test {
            name: "synthA",
            striker_speed_m_s: 7.0,
            striker_length_m: 0.6,
            rise_s: 15e-6,
            bits: 12,
            noise_v: 0.015,
            offsets_v: [0.012, -0.008],
            seed: 1,
        },
        Test {
            name: "synthB",
            striker_speed_m_s: 10.0,
            striker_length_m: 0.6,
            rise_s: 12e-6,
            bits: 16,
            noise_v: 0.012,
            offsets_v: [-0.006, 0.010],
            seed: 2,
        },
    ];
    for t in &tests {
        write_test(t, &out)?;
        println!("wrote {}", out.join(format!("{}.csv", t.name)).display());
    }
    Ok(())
}
