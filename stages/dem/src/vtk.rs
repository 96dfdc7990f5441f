//! VTK legacy (ASCII) writers for ParaView: particles (phase, radius,
//! temperature, velocity, stress), bonds as lines (status, normal force) and
//! cracks as points (mode, time, normal). Pure: they return the file text;
//! the runner writes the files. [`xml`] writes the same as VTK XML (`.vtp`)
//! with a `.pvd` collection, which ParaView animates as a time series.

pub mod xml;

use crate::observer::Snapshot;
use crate::particles::Phase;
use crate::solver::bonds::BondStatus;
use crate::solver::Crack;
use crate::vec3::Vec3;
use std::fmt::Write;

/// Particles as a POLYDATA of vertices with point data
/// `radius_m`, `phase` (0 rock, 1 water), `temperature_k`, `velocity_m_per_s`, `stress_pa` (tensor).
pub fn particles_vtk(snap: &Snapshot, title: &str) -> String {
    let p = snap.particles;
    let n = p.len();
    let mut s = polydata_points(title, p.position_m.iter());
    write_vertices(&mut s, n);
    let _ = writeln!(
        s,
        "POINT_DATA {n}\nSCALARS radius_m double 1\nLOOKUP_TABLE default"
    );
    for r in &p.radius_m {
        let _ = writeln!(s, "{r:e}");
    }
    let _ = writeln!(s, "SCALARS phase int 1\nLOOKUP_TABLE default");
    for ph in &p.phase {
        let _ = writeln!(s, "{}", if *ph == Phase::Rock { 0 } else { 1 });
    }
    let _ = writeln!(s, "SCALARS temperature_k double 1\nLOOKUP_TABLE default");
    for t in &p.temperature_k {
        let _ = writeln!(s, "{t:e}");
    }
    let _ = writeln!(s, "VECTORS velocity_m_per_s double");
    for v in &p.velocity_m_per_s {
        let _ = writeln!(s, "{:e} {:e} {:e}", v.x, v.y, v.z);
    }
    if snap.stress_pa.len() == n {
        let _ = writeln!(s, "TENSORS stress_pa double");
        for t in snap.stress_pa {
            let _ = writeln!(
                s,
                "{:e} {:e} {:e}\n{:e} {:e} {:e}\n{:e} {:e} {:e}",
                t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2]
            );
        }
    }
    s
}

/// Bonds as lines between particle centres with cell data `status`
/// (0 intact, 1 broken in tension, 2 broken in shear) and `normal_force_n`.
pub fn bonds_vtk(snap: &Snapshot, title: &str) -> String {
    let p = snap.particles;
    let m = snap.bonds.len();
    let mut s = polydata_points(title, p.position_m.iter());
    let _ = writeln!(s, "LINES {m} {}", 3 * m);
    for b in snap.bonds {
        let _ = writeln!(s, "2 {} {}", b.ends[0], b.ends[1]);
    }
    let _ = writeln!(
        s,
        "CELL_DATA {m}\nSCALARS status int 1\nLOOKUP_TABLE default"
    );
    for b in snap.bonds {
        let _ = writeln!(s, "{}", status_code(b.status));
    }
    let _ = writeln!(s, "SCALARS normal_force_n double 1\nLOOKUP_TABLE default");
    for b in snap.bonds {
        let _ = writeln!(s, "{:e}", b.normal_force_n);
    }
    s
}

/// Cracks as points with point data `status` (1 tensile, 2 shear), `time_s` and the `normal`.
pub fn cracks_vtk(cracks: &[Crack], title: &str) -> String {
    let n = cracks.len();
    let mut s = polydata_points(title, cracks.iter().map(|c| &c.position_m));
    write_vertices(&mut s, n);
    let _ = writeln!(
        s,
        "POINT_DATA {n}\nSCALARS status int 1\nLOOKUP_TABLE default"
    );
    for c in cracks {
        let _ = writeln!(s, "{}", status_code(c.status));
    }
    let _ = writeln!(s, "SCALARS time_s double 1\nLOOKUP_TABLE default");
    for c in cracks {
        let _ = writeln!(s, "{:e}", c.time_s);
    }
    let _ = writeln!(s, "NORMALS normal double");
    for c in cracks {
        let _ = writeln!(s, "{:e} {:e} {:e}", c.normal.x, c.normal.y, c.normal.z);
    }
    s
}

/// The header of a POLYDATA file titled `title` and its `POINTS`.
fn polydata_points<'a>(title: &str, points: impl ExactSizeIterator<Item = &'a Vec3>) -> String {
    let n = points.len();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# vtk DataFile Version 3.0\n{}\nASCII\nDATASET POLYDATA\nPOINTS {n} double",
        one_line(title)
    );
    for x in points {
        let _ = writeln!(s, "{:e} {:e} {:e}", x.x, x.y, x.z);
    }
    s
}

/// One `VERTICES` cell for each of the `n` points.
fn write_vertices(s: &mut String, n: usize) {
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
}

fn status_code(s: BondStatus) -> u8 {
    match s {
        BondStatus::Intact => 0,
        BondStatus::BrokenTensile => 1,
        BondStatus::BrokenShear => 2,
    }
}

fn one_line(t: &str) -> String {
    t.chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .take(255)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleSet;
    use crate::solver::bonds::BondRecord;
    use crate::vec3::Vec3;

    #[test]
    fn files_have_consistent_counts() {
        let mut p = ParticleSet::default();
        p.push(Vec3::ZERO, 1e-3, 2600.0, Phase::Rock, 293.0);
        p.push(Vec3::new(2e-3, 0.0, 0.0), 1e-3, 960.0, Phase::Water, 293.0);
        let mut b = BondRecord::new(0, 1);
        b.status = BondStatus::BrokenShear;
        let stress = vec![[1.0; 6]; 2];
        let snap = Snapshot {
            particles: &p,
            bonds: &[b],
            cracks: &[],
            stress_pa: &stress,
        };
        let v = particles_vtk(&snap, "t");
        assert!(
            v.contains("POINTS 2 double")
                && v.contains("VERTICES 2 4")
                && v.contains("TENSORS stress_pa")
        );
        let lines: Vec<&str> = v.lines().collect();
        let k = lines
            .iter()
            .position(|l| l.starts_with("SCALARS phase"))
            .unwrap();
        assert_eq!(&lines[k + 2..k + 4], &["0", "1"]);
        let bv = bonds_vtk(&snap, "t");
        assert!(
            bv.contains("LINES 1 3\n2 0 1")
                && bv.contains("CELL_DATA 1\nSCALARS status int 1\nLOOKUP_TABLE default\n2")
        );
        assert!(cracks_vtk(&[], "t").contains("POINTS 0 double"));
    }
}
