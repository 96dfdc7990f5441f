//! The main crack detector on synthetic crack clouds in a Φ50 × 50 mm
//! cylinder: one plane at 30/45/60° to the axis in three times as many
//! uniformly spread cracks (recovered within 2°; the least-scatter plane of
//! all cracks is not), two conjugate planes (one of them is returned), pure
//! noise (low quality), degenerate input (None or an error), determinism.

use frostrock_dem::analysis::{least_scatter_plane, main_crack_plane};
use frostrock_dem::crack_plane::{
    find_main_crack, main_plane_of_points, quality_at_angle, CrackPlaneParams,
};
use frostrock_dem::particles::PairKind;
use frostrock_dem::solver::bonds::BondStatus;
use frostrock_dem::solver::Crack;
use frostrock_dem::{Cylinder, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const R: f64 = 0.025;
const H: f64 = 0.05;

fn crack(p: Vec3, time_s: f64) -> Crack {
    Crack {
        step: 0,
        time_s,
        position_m: p,
        normal: Vec3::new(0.0, 0.0, 1.0),
        status: BondStatus::BrokenTensile,
        kind: PairKind::RockRock,
    }
}

fn inside(p: Vec3) -> bool {
    p.x * p.x + p.y * p.y <= R * R && (0.0..=H).contains(&p.z)
}

/// `n` cracks spread uniformly through the cylinder.
fn noise(rng: &mut ChaCha8Rng, n: usize) -> Vec<Vec3> {
    let mut out = Vec::new();
    while out.len() < n {
        let p = Vec3::new(
            R * (2.0 * rng.random::<f64>() - 1.0),
            R * (2.0 * rng.random::<f64>() - 1.0),
            H * rng.random::<f64>(),
        );
        if inside(p) {
            out.push(p);
        }
    }
    out
}

/// Unit normal of a plane at `angle_deg` to the z axis whose strike is at
/// azimuth `azimuth_deg` (the plane contains the horizontal direction
/// (−sin az, cos az, 0) and the direction at angle_deg from z in the
/// vertical plane of azimuth az).
fn plane_normal(angle_deg: f64, azimuth_deg: f64) -> Vec3 {
    let (a, z) = (angle_deg.to_radians(), azimuth_deg.to_radians());
    Vec3::new(a.cos() * z.cos(), a.cos() * z.sin(), -a.sin())
}

/// `n` cracks on the plane through `centre` with normal `nv`, scattered
/// uniformly ±1 mm across it (a crack band about one particle diameter thick).
fn sheet(rng: &mut ChaCha8Rng, n: usize, nv: Vec3, centre: Vec3) -> Vec<Vec3> {
    let a = if nv.x.abs() < 0.9 {
        Vec3::new(1.0, 0.0, 0.0)
    } else {
        Vec3::new(0.0, 1.0, 0.0)
    };
    let e1 = nv.cross(a);
    let e1 = e1 * (1.0 / e1.norm());
    let e2 = nv.cross(e1);
    let mut out = Vec::new();
    while out.len() < n {
        let (u, v, w) = (
            0.08 * (rng.random::<f64>() - 0.5),
            0.08 * (rng.random::<f64>() - 0.5),
            0.002 * (rng.random::<f64>() - 0.5),
        );
        let p = centre + e1 * u + e2 * v + nv * w;
        if inside(p) {
            out.push(p);
        }
    }
    out
}

fn cracks_of(points: &[Vec3]) -> Vec<Crack> {
    points.iter().map(|&p| crack(p, 0.0)).collect()
}

fn angle_between_axes(a: Vec3, b: Vec3) -> f64 {
    (a.dot(b).abs() / (a.norm() * b.norm()))
        .min(1.0)
        .acos()
        .to_degrees()
}

#[test]
fn one_plane_in_three_times_as_much_diffuse_cracking_is_recovered_within_2_degrees() {
    let centre = Vec3::new(0.003, -0.002, 0.027);
    for (k, (angle, azimuth)) in [(30.0, 20.0), (45.0, 110.0), (60.0, 250.0)]
        .into_iter()
        .enumerate()
    {
        let mut rng = ChaCha8Rng::seed_from_u64(7 + k as u64);
        let nv = plane_normal(angle, azimuth);
        let mut pts = sheet(&mut rng, 1000, nv, centre);
        pts.extend(noise(&mut rng, 3000));
        let cracks = cracks_of(&pts);
        let m = find_main_crack(&cracks, &CrackPlaneParams::default())
            .unwrap()
            .unwrap();
        assert!(
            (m.angle_to_axis_deg - angle).abs() < 2.0,
            "{angle}°: found {:.2}°",
            m.angle_to_axis_deg
        );
        assert!(angle_between_axes(m.normal, nv) < 2.0, "normal off: {m:?}");
        // q ≈ M/(M + B) = 0.25.
        assert!((0.17..0.33).contains(&m.quality), "quality {}", m.quality);
        let (a, q) = main_crack_plane(&cracks).unwrap();
        assert_eq!((a, q), (m.angle_to_axis_deg, m.quality));
        // The geometry-given background gives the same answer.
        let g = find_main_crack(
            &cracks,
            &CrackPlaneParams {
                cylinder: Some(Cylinder {
                    radius_m: R,
                    height_m: H,
                }),
                ..Default::default()
            },
        )
        .unwrap()
        .unwrap();
        assert!((g.angle_to_axis_deg - angle).abs() < 2.0, "{g:?}");
        // The least-scatter plane of all cracks misses it.
        let (old, _) = least_scatter_plane(&cracks).unwrap();
        assert!(
            (old - angle).abs() > 5.0,
            "{angle}°: least-scatter plane {old:.2}° (expected to miss)"
        );
        eprintln!(
            "{angle}°: found {:.2}° q {:.3} ({} in slab, h {:.2} mm); least-scatter plane {old:.2}°",
            m.angle_to_axis_deg,
            m.quality,
            m.members,
            m.half_width_m * 1e3
        );
    }
}

#[test]
fn the_quality_profile_over_angles_peaks_at_the_plane() {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let nv = plane_normal(45.0, 200.0);
    let mut pts = sheet(&mut rng, 1000, nv, Vec3::new(0.0, 0.0, 0.025));
    pts.extend(noise(&mut rng, 3000));
    let cracks = cracks_of(&pts);
    let p = CrackPlaneParams::default();
    let m = find_main_crack(&cracks, &p).unwrap().unwrap();
    let q45 = quality_at_angle(&cracks, &p, 45.0).unwrap().unwrap();
    // The profile has no refinement: at the plane's angle it is within a few
    // per cent of the refined plane's figure; 20° away it is far lower.
    assert!((q45 - m.quality).abs() < 0.03, "{q45} vs {}", m.quality);
    for a in [25.0, 65.0] {
        let q = quality_at_angle(&cracks, &p, a).unwrap().unwrap();
        assert!(q < 0.5 * q45, "q({a}°) = {q}, q(45°) = {q45}");
    }
    assert!(quality_at_angle(&cracks, &p, 95.0).is_err());
    assert_eq!(quality_at_angle(&cracks[..5], &p, 45.0).unwrap(), None);
}

#[test]
fn of_two_conjugate_planes_one_is_returned() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let centre = Vec3::new(0.0, 0.0, 0.025);
    let (n1, n2) = (plane_normal(40.0, 0.0), plane_normal(40.0, 180.0));
    let mut pts = sheet(&mut rng, 800, n1, centre);
    pts.extend(sheet(&mut rng, 700, n2, centre));
    pts.extend(noise(&mut rng, 3000));
    let m = main_plane_of_points(&pts, &CrackPlaneParams::default()).unwrap();
    let (d1, d2) = (
        angle_between_axes(m.normal, n1),
        angle_between_axes(m.normal, n2),
    );
    assert!(
        d1.min(d2) < 2.0,
        "normal {:?}: {d1:.1}° / {d2:.1}°",
        m.normal
    );
    assert!((m.angle_to_axis_deg - 40.0).abs() < 2.0, "{m:?}");
    // The conjugate pair together looks, to the least-scatter plane, like
    // neither plane (their covariance is symmetric about the axis).
    let (old, _) = least_scatter_plane(&cracks_of(&pts)).unwrap();
    assert!((old - 40.0).abs() > 5.0, "least-scatter plane {old:.2}°");
}

#[test]
fn pure_noise_has_a_low_quality_figure() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let pts = noise(&mut rng, 4000);
    let m = main_plane_of_points(&pts, &CrackPlaneParams::default()).unwrap();
    // Uniform cracks: only fluctuations exceed the background (q ≈ 0); a
    // plane holding a fifth of them gives q ≈ 0.2.
    assert!(m.quality < 0.05, "pure noise quality {}", m.quality);
}

#[test]
fn the_time_filter_keeps_the_late_fracture() {
    // Early diffuse cracks everywhere, late cracks on a 50° plane.
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let nv = plane_normal(50.0, 70.0);
    let mut cracks: Vec<Crack> = noise(&mut rng, 3000)
        .into_iter()
        .map(|p| crack(p, 1e-3))
        .collect();
    cracks.extend(
        sheet(&mut rng, 600, nv, Vec3::new(0.0, 0.0, 0.025))
            .into_iter()
            .map(|p| crack(p, 5e-3)),
    );
    let late = find_main_crack(
        &cracks,
        &CrackPlaneParams {
            from_time_s: Some(4e-3),
            ..Default::default()
        },
    )
    .unwrap()
    .unwrap();
    assert_eq!(late.cracks_used, 600);
    assert!((late.angle_to_axis_deg - 50.0).abs() < 1.0, "{late:?}");
    assert!(late.quality > 0.9, "{late:?}");
}

#[test]
fn degenerate_input_gives_none_or_an_error() {
    let p = CrackPlaneParams::default();
    assert_eq!(find_main_crack(&[], &p).unwrap(), None);
    let few: Vec<Crack> = (0..9)
        .map(|i| crack(Vec3::new(i as f64 * 1e-3, (i * i) as f64 * 1e-4, 0.0), 0.0))
        .collect();
    assert_eq!(find_main_crack(&few, &p).unwrap(), None);
    assert_eq!(main_crack_plane(&few), None);
    let same: Vec<Crack> = (0..50)
        .map(|_| crack(Vec3::new(1e-3, 2e-3, 3e-3), 0.0))
        .collect();
    assert_eq!(find_main_crack(&same, &p).unwrap(), None);
    let line: Vec<Crack> = (0..50)
        .map(|i| crack(Vec3::new(0.0, 0.0, i as f64 * 1e-3), 0.0))
        .collect();
    assert_eq!(find_main_crack(&line, &p).unwrap(), None);
    // Non-finite positions are dropped; the rest still give a plane.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut pts = sheet(
        &mut rng,
        200,
        plane_normal(45.0, 0.0),
        Vec3::new(0.0, 0.0, 0.025),
    );
    pts.push(Vec3::new(f64::NAN, 0.0, 0.0));
    pts.push(Vec3::new(0.0, f64::INFINITY, 0.0));
    let m = main_plane_of_points(&pts, &p).unwrap();
    assert_eq!(m.cracks_used, 200);
    assert!(m.angle_to_axis_deg.is_finite() && m.quality.is_finite());
    // A flat sheet (no height to the cloud) is still a plane.
    let flat: Vec<Crack> = (0..400)
        .map(|i| {
            crack(
                Vec3::new((i % 20) as f64 * 1e-3, (i / 20) as f64 * 1e-3, 0.01),
                0.0,
            )
        })
        .collect();
    let (a, q) = main_crack_plane(&flat).unwrap();
    assert!((a - 90.0).abs() < 0.5 && q > 0.9, "{a} {q}");
    // Bad options are errors.
    for bad in [
        CrackPlaneParams {
            half_width_m: Some(-1.0),
            ..Default::default()
        },
        CrackPlaneParams {
            half_width_m: Some(f64::NAN),
            ..Default::default()
        },
        CrackPlaneParams {
            from_time_s: Some(f64::INFINITY),
            ..Default::default()
        },
        CrackPlaneParams {
            cylinder: Some(Cylinder {
                radius_m: 0.0,
                height_m: 0.05,
            }),
            ..Default::default()
        },
    ] {
        assert!(find_main_crack(&flat, &bad).is_err(), "{bad:?}");
    }
}

#[test]
fn the_detector_is_deterministic_at_any_thread_count() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut pts = sheet(
        &mut rng,
        500,
        plane_normal(35.0, 300.0),
        Vec3::new(0.0, 0.0, 0.02),
    );
    pts.extend(noise(&mut rng, 1500));
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| main_plane_of_points(&pts, &CrackPlaneParams::default()).unwrap())
    };
    let a = run(1);
    for t in [2, 4] {
        let b = run(t);
        assert_eq!(
            (
                a.normal.x.to_bits(),
                a.normal.y.to_bits(),
                a.normal.z.to_bits()
            ),
            (
                b.normal.x.to_bits(),
                b.normal.y.to_bits(),
                b.normal.z.to_bits()
            )
        );
        assert_eq!(a.quality.to_bits(), b.quality.to_bits());
    }
}
