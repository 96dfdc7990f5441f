//! VTK XML PolyData (`.vtp`) writers and the `.pvd` collection that lists a
//! time series of them, so ParaView opens a stage's snapshots as one
//! animated dataset (ParaView's PVD reader takes XML datasets only, hence
//! these beside the legacy writers of [`super`]).
//!
//! Format (VTK file formats, "XML File Formats"): `<VTKFile type="PolyData"
//! header_type="UInt64">`, one `<Piece>`, each `DataArray` inline
//! `format="binary"`: base64 of an 8-byte little-endian byte count followed
//! by the little-endian values, uncompressed. Points are Float64; fields are
//! Float32 (7 significant digits, plenty to look at and half the bytes),
//! flags UInt8; connectivity and offsets Int64.

use crate::observer::Snapshot;
use crate::particles::Phase;
use crate::solver::bonds::BondStatus;
use crate::solver::Crack;
use crate::vec3::Vec3;

/// Standard base64 (RFC 4648 §4, with padding).
fn base64(bytes: &[u8], out: &mut String) {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let v = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= c.len() {
                out.push(T[((v >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
}

/// Values a data array can hold, with their VTK type name.
trait Scalar: Copy {
    const VTK: &'static str;
    fn put(self, out: &mut Vec<u8>);
}
impl Scalar for f64 {
    const VTK: &'static str = "Float64";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}
impl Scalar for f32 {
    const VTK: &'static str = "Float32";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}
impl Scalar for u8 {
    const VTK: &'static str = "UInt8";
    fn put(self, out: &mut Vec<u8>) {
        out.push(self);
    }
}
impl Scalar for i64 {
    const VTK: &'static str = "Int64";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

/// Appends one `<DataArray>` of `components` values per tuple.
fn array<T: Scalar>(
    s: &mut String,
    name: &str,
    components: usize,
    values: impl Iterator<Item = T>,
) {
    let mut raw = vec![0u8; 8];
    for v in values {
        v.put(&mut raw);
    }
    let n = (raw.len() - 8) as u64;
    raw[..8].copy_from_slice(&n.to_le_bytes());
    let name_attr = if name.is_empty() {
        String::new()
    } else {
        format!(" Name=\"{name}\"")
    };
    s.push_str(&format!(
        "<DataArray type=\"{}\"{name_attr} NumberOfComponents=\"{components}\" format=\"binary\">",
        T::VTK
    ));
    base64(&raw, s);
    s.push_str("</DataArray>\n");
}

fn header(s: &mut String, points: usize, verts: usize, lines: usize) {
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n");
    s.push_str(&format!("<Piece NumberOfPoints=\"{points}\" NumberOfVerts=\"{verts}\" NumberOfLines=\"{lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"));
}

fn footer(s: &mut String) {
    s.push_str("</Piece>\n</PolyData>\n</VTKFile>\n");
}

fn points(s: &mut String, xs: &[Vec3]) {
    s.push_str("<Points>\n");
    array(s, "", 3, xs.iter().flat_map(|x| [x.x, x.y, x.z]));
    s.push_str("</Points>\n");
}

/// One vertex cell per point.
fn verts(s: &mut String, n: usize) {
    s.push_str("<Verts>\n");
    array(s, "connectivity", 1, 0..n as i64);
    array(s, "offsets", 1, 1..=n as i64);
    s.push_str("</Verts>\n");
}

fn status_code(s: BondStatus) -> u8 {
    match s {
        BondStatus::Intact => 0,
        BondStatus::BrokenTensile => 1,
        BondStatus::BrokenShear => 2,
    }
}

/// Particles as vertices with point data `radius_m`, `phase` (0 rock, 1
/// water), `temperature_k`, `velocity_m_per_s`, `broken_bonds` (count at the
/// particle) and, when given, `stress_pa` (9 components, row-major, Pa,
/// compression positive).
pub fn particles_vtp(snap: &Snapshot) -> String {
    let p = snap.particles;
    let n = p.len();
    let mut broken = vec![0u8; n];
    for b in snap.bonds {
        if b.status != BondStatus::Intact {
            for e in b.ends {
                if let Some(c) = broken.get_mut(e as usize) {
                    *c = c.saturating_add(1);
                }
            }
        }
    }
    let mut s = String::with_capacity(100 * n + 1024);
    header(&mut s, n, n, 0);
    let tensors = if snap.stress_pa.len() == n {
        " Tensors=\"stress_pa\""
    } else {
        ""
    };
    s.push_str(&format!(
        "<PointData Scalars=\"radius_m\" Vectors=\"velocity_m_per_s\"{tensors}>\n"
    ));
    array(&mut s, "radius_m", 1, p.radius_m.iter().map(|r| *r as f32));
    array(
        &mut s,
        "phase",
        1,
        p.phase.iter().map(|ph| u8::from(*ph != Phase::Rock)),
    );
    array(
        &mut s,
        "temperature_k",
        1,
        p.temperature_k.iter().map(|t| *t as f32),
    );
    array(
        &mut s,
        "velocity_m_per_s",
        3,
        p.velocity_m_per_s
            .iter()
            .flat_map(|v| [v.x as f32, v.y as f32, v.z as f32]),
    );
    array(&mut s, "broken_bonds", 1, broken.into_iter());
    if snap.stress_pa.len() == n {
        array(
            &mut s,
            "stress_pa",
            9,
            snap.stress_pa.iter().flat_map(|t| {
                [t[0], t[3], t[5], t[3], t[1], t[4], t[5], t[4], t[2]].map(|v| v as f32)
            }),
        );
    }
    s.push_str("</PointData>\n");
    points(&mut s, &p.position_m);
    verts(&mut s, n);
    footer(&mut s);
    s
}

/// Bonds as lines between particle centres with cell data `status` (0
/// intact, 1 broken in tension, 2 broken in shear) and `normal_force_n`
/// (N, tension positive).
pub fn bonds_vtp(snap: &Snapshot) -> String {
    let p = snap.particles;
    let m = snap.bonds.len();
    let mut s = String::with_capacity(40 * m + 60 * p.len() + 1024);
    header(&mut s, p.len(), 0, m);
    s.push_str("<CellData Scalars=\"status\">\n");
    array(
        &mut s,
        "status",
        1,
        snap.bonds.iter().map(|b| status_code(b.status)),
    );
    array(
        &mut s,
        "normal_force_n",
        1,
        snap.bonds.iter().map(|b| b.normal_force_n as f32),
    );
    s.push_str("</CellData>\n");
    points(&mut s, &p.position_m);
    s.push_str("<Lines>\n");
    array(
        &mut s,
        "connectivity",
        1,
        snap.bonds.iter().flat_map(|b| b.ends.map(i64::from)),
    );
    array(&mut s, "offsets", 1, (1..=m as i64).map(|k| 2 * k));
    s.push_str("</Lines>\n");
    footer(&mut s);
    s
}

/// Cracks (broken bonds) as vertices at the bond centres with point data
/// `status` (1 tensile, 2 shear), `time_s` (when it broke) and `normal` (the
/// bond axis, normal to the crack plane).
pub fn cracks_vtp(cracks: &[Crack]) -> String {
    let n = cracks.len();
    let mut s = String::with_capacity(80 * n + 1024);
    header(&mut s, n, n, 0);
    s.push_str("<PointData Scalars=\"status\" Normals=\"normal\">\n");
    array(
        &mut s,
        "status",
        1,
        cracks.iter().map(|c| status_code(c.status)),
    );
    array(&mut s, "time_s", 1, cracks.iter().map(|c| c.time_s));
    array(
        &mut s,
        "normal",
        3,
        cracks
            .iter()
            .flat_map(|c| [c.normal.x as f32, c.normal.y as f32, c.normal.z as f32]),
    );
    s.push_str("</PointData>\n");
    let xs: Vec<Vec3> = cracks.iter().map(|c| c.position_m).collect();
    points(&mut s, &xs);
    verts(&mut s, n);
    footer(&mut s);
    s
}

/// A `.pvd` collection: one `DataSet` per `(time, file)` (file relative to
/// the `.pvd`), in the order given. Times that are not finite are written as 0.
pub fn pvd(entries: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, f) in entries {
        let t = if t.is_finite() { *t } else { 0.0 };
        let f: String = f
            .chars()
            .map(|c| match c {
                '"' | '<' | '>' | '&' => '_',
                c => c,
            })
            .collect();
        s.push_str(&format!(
            "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{f}\"/>\n"
        ));
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleSet;
    use crate::solver::bonds::BondRecord;

    fn unbase64(s: &str) -> Vec<u8> {
        let val = |c: u8| match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => panic!("not base64: {c}"),
        };
        let mut out = Vec::new();
        for q in s.as_bytes().chunks(4) {
            let pad = q.iter().filter(|c| **c == b'=').count();
            let v = q
                .iter()
                .map(|c| if *c == b'=' { 0 } else { u32::from(val(*c)) })
                .fold(0u32, |a, x| (a << 6) | x);
            out.extend_from_slice(&v.to_be_bytes()[1..4 - pad]);
        }
        out
    }

    /// (name, type, components, raw bytes) of every DataArray.
    fn arrays(s: &str) -> Vec<(String, String, usize, Vec<u8>)> {
        s.split("<DataArray ")
            .skip(1)
            .map(|a| {
                let attr = |k: &str| {
                    a.split(&format!("{k}=\""))
                        .nth(1)
                        .map(|r| r.split('"').next().unwrap().to_string())
                };
                let body = a.split('>').nth(1).unwrap().split('<').next().unwrap();
                let raw = unbase64(body);
                let n = u64::from_le_bytes(raw[..8].try_into().unwrap()) as usize;
                assert_eq!(n, raw.len() - 8, "header byte count");
                (
                    attr("Name").unwrap_or_default(),
                    attr("type").unwrap(),
                    attr("NumberOfComponents").unwrap().parse().unwrap(),
                    raw[8..].to_vec(),
                )
            })
            .collect()
    }

    #[test]
    fn base64_matches_rfc4648_test_vectors() {
        for (i, o) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foobar", "Zm9vYmFy"),
        ] {
            let mut s = String::new();
            base64(i.as_bytes(), &mut s);
            assert_eq!(s, o);
            assert_eq!(unbase64(o), i.as_bytes());
        }
    }

    #[test]
    fn particles_bonds_and_cracks_hold_their_counts_and_values() {
        let mut p = ParticleSet::default();
        p.push(Vec3::new(0.0, 0.0, 1e-3), 1e-3, 2600.0, Phase::Rock, 293.0);
        p.push(
            Vec3::new(2e-3, 0.0, 1e-3),
            0.9e-3,
            960.0,
            Phase::Water,
            253.0,
        );
        p.push(
            Vec3::new(4e-3, 0.0, 1e-3),
            1.1e-3,
            2600.0,
            Phase::Rock,
            293.0,
        );
        let mut b = BondRecord::new(1, 2);
        b.status = BondStatus::BrokenShear;
        b.normal_force_n = -3.5;
        let bonds = [BondRecord::new(0, 1), b];
        let stress = vec![[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]; 3];
        let snap = Snapshot {
            particles: &p,
            bonds: &bonds,
            cracks: &[],
            stress_pa: &stress,
        };
        let v = particles_vtp(&snap);
        assert!(v.contains("NumberOfPoints=\"3\" NumberOfVerts=\"3\""));
        let a = arrays(&v);
        let get = |n: &str| a.iter().find(|x| x.0 == n).unwrap_or_else(|| panic!("{n}"));
        assert_eq!(get("phase").3, vec![0, 1, 0]);
        assert_eq!(get("broken_bonds").3, vec![0, 1, 1]);
        let st = &get("stress_pa").3;
        assert_eq!(st.len(), 3 * 9 * 4);
        // Row-major xx xy xz / yx yy yz / zx zy zz of [xx yy zz xy yz zx].
        let f = |k: usize| f32::from_le_bytes(st[4 * k..4 * k + 4].try_into().unwrap());
        assert_eq!(
            (0..9).map(f).collect::<Vec<_>>(),
            vec![1., 4., 6., 4., 2., 5., 6., 5., 3.]
        );
        let pts = a.iter().find(|x| x.0.is_empty()).unwrap();
        assert_eq!(
            (pts.1.as_str(), pts.2, pts.3.len()),
            ("Float64", 3, 3 * 3 * 8)
        );
        let bv = bonds_vtp(&snap);
        assert!(bv.contains("NumberOfLines=\"2\""));
        let ba = arrays(&bv);
        let conn = &ba.iter().find(|x| x.0 == "connectivity").unwrap().3;
        let ends: Vec<i64> = conn
            .chunks(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(ends, vec![0, 1, 1, 2]);
        assert_eq!(ba.iter().find(|x| x.0 == "status").unwrap().3, vec![0, 2]);
        let c = Crack {
            step: 7,
            time_s: 1e-4,
            position_m: Vec3::new(3e-3, 0.0, 1e-3),
            normal: Vec3::new(1.0, 0.0, 0.0),
            status: BondStatus::BrokenShear,
            kind: crate::particles::PairKind::RockWater,
        };
        let cv = cracks_vtp(&[c]);
        assert!(cv.contains("NumberOfPoints=\"1\""));
        assert_eq!(
            arrays(&cv).iter().find(|x| x.0 == "status").unwrap().3,
            vec![2]
        );
        assert!(cracks_vtp(&[]).contains("NumberOfPoints=\"0\""));
    }

    #[test]
    fn pvd_lists_files_in_order_with_their_times() {
        let s = pvd(&[(0.0, "a_0000.vtp".into()), (2.5e-3, "a_0001.vtp".into())]);
        let files: Vec<&str> = s
            .split("file=\"")
            .skip(1)
            .map(|r| r.split('"').next().unwrap())
            .collect();
        assert_eq!(files, vec!["a_0000.vtp", "a_0001.vtp"]);
        assert!(s.contains("timestep=\"2.5e-3\""));
    }
}
