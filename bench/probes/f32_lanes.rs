//! Probe: what eight f32 lanes would give the DEM packet kernel.
//!
//! Sessions 10 and 11 read the packet kernel
//! (`stages/dem/src/solver/pair_packet.rs`) as bound by its dependency
//! chain. Session 12 built the eight-lane packet in the real kernel and
//! refuted that: 1.08x in the cache at best, 0.83x at 65,004 particles
//! (docs/dem-speed.md, "Session 12"). The probe's 2.2x holds for the chain
//! alone, not for the kernel around it. This probe
//! times that chain's arithmetic alone (pair geometry, the contact with the
//! shear rotation and the Coulomb cap, the parallel bond with its two
//! rotations and strength checks, the torques), on structure-of-arrays data
//! already in the caches, as four f64 lanes and as eight f32 lanes with the same
//! code and explicit AVX intrinsics. It then compares the two on the same
//! pairs. It leaves out the gathers, transposes and stores of the real
//! kernel, and it is not the product's physics (random data, fixed
//! strengths): it sizes the idea before anyone builds it.
//!
//! Run: `rustc --edition 2021 -O -C target-cpu=native -o /tmp/f32_lanes
//! bench/probes/f32_lanes.rs && /tmp/f32_lanes` (x86-64 with AVX2).
use std::hint::black_box;
use std::ops::*;
use std::time::Instant;

use std::arch::x86_64::*;
/// A register of lanes with explicit AVX intrinsics.
pub trait Reg: Copy {
    const N: usize;
    fn sp(x: f64) -> Self;
    fn add(self, o: Self) -> Self;
    fn sub(self, o: Self) -> Self;
    fn mul(self, o: Self) -> Self;
    fn div(self, o: Self) -> Self;
    fn sqrt(self) -> Self;
    fn abs(self) -> Self;
    fn neg(self) -> Self;
    fn lt(self, o: Self) -> Self;
    fn le(self, o: Self) -> Self;
    fn and(self, o: Self) -> Self;
    fn or(self, o: Self) -> Self;
    fn not(self) -> Self;
    fn any(self) -> bool;
    /// self as mask: a where set, else b.
    fn sel(self, a: Self, b: Self) -> Self;
    fn sum(self) -> f64;
    fn set(&mut self, l: usize, v: f64);
    fn get(self, l: usize) -> f64;
}
#[derive(Clone, Copy)]
pub struct D4(__m256d);
#[derive(Clone, Copy)]
pub struct F8(__m256);
impl Reg for D4 {
    const N: usize = 4;
    #[inline(always)]
    fn sp(x: f64) -> Self {
        unsafe { D4(_mm256_set1_pd(x)) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        unsafe { D4(_mm256_add_pd(self.0, o.0)) }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        unsafe { D4(_mm256_sub_pd(self.0, o.0)) }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        unsafe { D4(_mm256_mul_pd(self.0, o.0)) }
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        unsafe { D4(_mm256_div_pd(self.0, o.0)) }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        unsafe { D4(_mm256_sqrt_pd(self.0)) }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        unsafe { D4(_mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0)) }
    }
    #[inline(always)]
    fn neg(self) -> Self {
        unsafe { D4(_mm256_xor_pd(_mm256_set1_pd(-0.0), self.0)) }
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self {
        unsafe { D4(_mm256_cmp_pd::<_CMP_LT_OQ>(self.0, o.0)) }
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self {
        unsafe { D4(_mm256_cmp_pd::<_CMP_LE_OQ>(self.0, o.0)) }
    }
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        unsafe { D4(_mm256_and_pd(self.0, o.0)) }
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        unsafe { D4(_mm256_or_pd(self.0, o.0)) }
    }
    #[inline(always)]
    fn not(self) -> Self {
        unsafe {
            D4(_mm256_xor_pd(
                self.0,
                _mm256_castsi256_pd(_mm256_set1_epi64x(-1)),
            ))
        }
    }
    #[inline(always)]
    fn any(self) -> bool {
        unsafe { _mm256_movemask_pd(self.0) != 0 }
    }
    #[inline(always)]
    fn sel(self, a: Self, b: Self) -> Self {
        unsafe { D4(_mm256_blendv_pd(b.0, a.0, self.0)) }
    }
    fn sum(self) -> f64 {
        let mut a = [0.0; 4];
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
        a.iter().sum()
    }
    fn set(&mut self, l: usize, v: f64) {
        let mut a = [0.0; 4];
        unsafe {
            _mm256_storeu_pd(a.as_mut_ptr(), self.0);
            a[l] = v;
            self.0 = _mm256_loadu_pd(a.as_ptr())
        }
    }
    fn get(self, l: usize) -> f64 {
        let mut a = [0.0; 4];
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), self.0) };
        a[l]
    }
}
impl Reg for F8 {
    const N: usize = 8;
    #[inline(always)]
    fn sp(x: f64) -> Self {
        unsafe { F8(_mm256_set1_ps(x as f32)) }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        unsafe { F8(_mm256_add_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        unsafe { F8(_mm256_sub_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        unsafe { F8(_mm256_mul_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        unsafe { F8(_mm256_div_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        unsafe { F8(_mm256_sqrt_ps(self.0)) }
    }
    #[inline(always)]
    fn abs(self) -> Self {
        unsafe { F8(_mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0)) }
    }
    #[inline(always)]
    fn neg(self) -> Self {
        unsafe { F8(_mm256_xor_ps(_mm256_set1_ps(-0.0), self.0)) }
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Self {
        unsafe { F8(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0)) }
    }
    #[inline(always)]
    fn le(self, o: Self) -> Self {
        unsafe { F8(_mm256_cmp_ps::<_CMP_LE_OQ>(self.0, o.0)) }
    }
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        unsafe { F8(_mm256_and_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        unsafe { F8(_mm256_or_ps(self.0, o.0)) }
    }
    #[inline(always)]
    fn not(self) -> Self {
        unsafe {
            F8(_mm256_xor_ps(
                self.0,
                _mm256_castsi256_ps(_mm256_set1_epi32(-1)),
            ))
        }
    }
    #[inline(always)]
    fn any(self) -> bool {
        unsafe { _mm256_movemask_ps(self.0) != 0 }
    }
    #[inline(always)]
    fn sel(self, a: Self, b: Self) -> Self {
        unsafe { F8(_mm256_blendv_ps(b.0, a.0, self.0)) }
    }
    fn sum(self) -> f64 {
        let mut a = [0.0f32; 8];
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
        a.iter().map(|&x| x as f64).sum()
    }
    fn set(&mut self, l: usize, v: f64) {
        let mut a = [0.0f32; 8];
        unsafe {
            _mm256_storeu_ps(a.as_mut_ptr(), self.0);
            a[l] = v as f32;
            self.0 = _mm256_loadu_ps(a.as_ptr())
        }
    }
    fn get(self, l: usize) -> f64 {
        let mut a = [0.0f32; 8];
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
        a[l] as f64
    }
}
#[derive(Clone, Copy)]
pub struct S<R: Reg>(R);
macro_rules! bin {
    ($tr:ident, $m:ident) => {
        impl<R: Reg> $tr for S<R> {
            type Output = Self;
            #[inline(always)]
            fn $m(self, o: Self) -> Self {
                S(self.0.$m(o.0))
            }
        }
    };
}
bin!(Add, add);
bin!(Sub, sub);
bin!(Mul, mul);
bin!(Div, div);
#[derive(Clone, Copy)]
pub struct M<R: Reg>(R);
impl<R: Reg> S<R> {
    #[inline(always)]
    fn sp(x: f64) -> Self {
        S(R::sp(x))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        S(self.0.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        S(self.0.abs())
    }
    #[inline(always)]
    fn neg(self) -> Self {
        S(self.0.neg())
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M<R> {
        M(self.0.lt(o.0))
    }
    #[inline(always)]
    fn le(self, o: Self) -> M<R> {
        M(self.0.le(o.0))
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M<R> {
        o.lt(self)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M<R> {
        o.le(self)
    }
}
impl<R: Reg> M<R> {
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        M(self.0.and(o.0))
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        M(self.0.or(o.0))
    }
    #[inline(always)]
    fn not(self) -> Self {
        M(self.0.not())
    }
    #[inline(always)]
    fn any(self) -> bool {
        self.0.any()
    }
    #[inline(always)]
    fn sel(self, a: S<R>, b: S<R>) -> S<R> {
        S(self.0.sel(a.0, b.0))
    }
    #[inline(always)]
    fn sel3(self, a: V<R>, b: V<R>) -> V<R> {
        V {
            x: self.sel(a.x, b.x),
            y: self.sel(a.y, b.y),
            z: self.sel(a.z, b.z),
        }
    }
}
#[derive(Clone, Copy)]
pub struct V<R: Reg> {
    x: S<R>,
    y: S<R>,
    z: S<R>,
}
impl<R: Reg> V<R> {
    #[inline(always)]
    fn dot(self, o: Self) -> S<R> {
        self.x * o.x + self.y * o.y + self.z * o.z
    }
    #[inline(always)]
    fn n2(self) -> S<R> {
        self.dot(self)
    }
    #[inline(always)]
    fn sc(self, s: S<R>) -> Self {
        V {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
    #[inline(always)]
    fn cross(self, o: Self) -> Self {
        V {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }
}
impl<R: Reg> Add for V<R> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        V {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}
impl<R: Reg> Sub for V<R> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        V {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

#[inline(always)]
fn rotate<R: Reg>(v: V<R>, n: V<R>) -> V<R> {
    let zero = S::sp(0.0);
    let m2 = v.n2();
    let d = v.dot(n);
    let p = v - n.sc(d);
    let x = d * d / m2;
    let small = x.lt(S::sp(1e-3));
    let approx = p.sc(S::sp(1.0) + x * (S::sp(0.5) + S::sp(0.375) * x));
    let r = if small.not().and(m2.gt(zero)).any() {
        let p2 = p.n2();
        small.sel3(approx, p.sc((m2 / p2).sqrt()))
    } else {
        approx
    };
    m2.gt(zero).sel3(r, v)
}

/// Structure of arrays, one entry a packet of N lanes.
struct Data<R: Reg> {
    f: Vec<Vec<S<R>>>,
}
const NIN: usize = 36;
const NOUT: usize = 24;

#[inline(always)]
fn v3<R: Reg>(f: &[Vec<S<R>>], a: usize, q: usize) -> V<R> {
    V {
        x: g(f, a, q),
        y: g(f, a + 1, q),
        z: g(f, a + 2, q),
    }
}
#[inline(always)]
fn g<R: Reg>(f: &[Vec<S<R>>], a: usize, q: usize) -> S<R> {
    unsafe { *f.get_unchecked(a).get_unchecked(q) }
}
#[inline(always)]
fn p<R: Reg>(f: &mut [Vec<S<R>>], a: usize, q: usize, v: S<R>) {
    unsafe { *f.get_unchecked_mut(a).get_unchecked_mut(q) = v }
}

#[inline(never)]
fn run<R: Reg>(inp: &Data<R>, out: &mut Data<R>, dt: f64, gap_given: bool) -> f64 {
    let f = &inp.f;
    let (dt, beta) = (S::<R>::sp(dt), S::<R>::sp(1.0));
    let zero = S::<R>::sp(0.0);
    let mut loss = S::<R>::sp(0.0);
    for q in 0..f[0].len() {
        let xi = v3(f, 0, q);
        let xj = v3(f, 3, q);
        let vi = v3(f, 6, q);
        let vj = v3(f, 9, q);
        let wi = v3(f, 12, q);
        let wj = v3(f, 15, q);
        let (ri, rj) = (g(f, 18, q), g(f, 19, q));
        let shear = v3(f, 20, q);
        let (fn_old, mt_old) = (g(f, 23, q), g(f, 24, q));
        let fs_old = v3(f, 25, q);
        let mb_old = v3(f, 28, q);
        let (rb, knb, sf) = (g(f, 31, q), g(f, 32, q), g(f, 33, q));
        let kn = g(f, 34, q);
        // geometry
        let d = xj - xi;
        let d2 = d.n2();
        let dist = d2.sqrt();
        let n = d.sc(S::sp(1.0) / dist);
        // The gap from the lanes, or (`gap_given`) as taken in f64 and
        // rounded once, to tell its cancellation from the rest.
        let gap = if gap_given {
            g(f, 35, q)
        } else {
            dist - ri - rj
        };
        let li = ri + S::sp(0.5) * gap;
        let lj = rj + S::sp(0.5) * gap;
        let w = wj.sc(lj) + wi.sc(li);
        let vrel = vj - vi - w.cross(n);
        let vn = vrel.dot(n);
        let vs = vrel - n.sc(vn);
        let dw = wj - wi;
        let touching = gap.lt(zero);
        // contact
        let ks = kn * S::sp(0.5);
        let mu = S::sp(0.5);
        let fnc = kn * gap.neg();
        let f_rot = rotate(shear, n);
        let trial = f_rot - vs.sc(ks * dt);
        let cap = mu * fnc;
        let m2 = trial.n2();
        let slide = m2.gt(cap * cap).and(touching);
        let fs = if slide.any() {
            let m = m2.sqrt();
            let capped = trial.sc(cap / m);
            loss = loss
                + slide.sel(
                    (f_rot + capped).dot(trial - capped) / (S::sp(2.0) * ks),
                    zero,
                );
            slide.sel3(capped, trial)
        } else {
            trial
        };
        // bond geometry
        let pi = S::sp(std::f64::consts::PI);
        let ksb = knb * sf;
        let area = pi * rb * rb;
        let r4 = rb * rb * rb * rb;
        let inertia = pi * r4 * S::sp(0.25);
        let polar = pi * r4 * S::sp(0.5);
        let (kn_area, ks_area, kn_i, ks_j) = (knb * area, ksb * area, knb * inertia, ksb * polar);
        let inv_area = S::sp(1.0) / area;
        let r_i = rb / inertia;
        let r_j = rb / polar;
        // bond
        let dth = dw.sc(dt);
        let dth_n = dth.dot(n);
        let dth_s = dth - n.sc(dth_n);
        let fs_o = rotate(fs_old, n);
        let mb_o = rotate(mb_old, n);
        let fn_new = fn_old + kn_area * vn * dt;
        let fs_new = fs_o - vs.sc(ks_area * dt);
        let mt_new = mt_old - ks_j * dth_n;
        let mb_new = mb_o - dth_s.sc(kn_i);
        let sigma = fn_new * inv_area;
        let a = S::sp(2e6) - sigma;
        let bm = beta * r_i;
        let tensile = a.le(zero).or((bm * bm * mb_new.n2()).ge(a * a));
        let b = S::sp(3e6) - sigma * S::sp(0.6) - beta * mt_new.abs() * r_j;
        let shearb = b.le(zero).or((inv_area * inv_area * fs_new.n2()).ge(b * b));
        let carries = tensile.or(shearb).not();
        let bforce = n.sc(fn_new.neg()) + fs_new;
        let bmom = n.sc(mt_new) + mb_new;
        let force = n.sc(fnc.neg())
            + fs
            + V {
                x: carries.sel(bforce.x, zero),
                y: carries.sel(bforce.y, zero),
                z: carries.sel(bforce.z, zero),
            };
        let tj = n.cross(force).sc(lj) + bmom;
        let ti = n.cross(force).sc(li) - bmom;
        let o = &mut out.f;
        let st = |o: &mut Vec<Vec<S<R>>>, a: usize, v: V<R>| {
            p(o, a, q, v.x);
            p(o, a + 1, q, v.y);
            p(o, a + 2, q, v.z);
        };
        st(o, 0, force);
        st(o, 3, tj);
        st(o, 6, ti);
        st(o, 9, fs);
        st(o, 12, fs_new);
        st(o, 15, mb_new);
        p(o, 18, q, fn_new);
        p(o, 19, q, mt_new);
        p(o, 20, q, fnc);
        p(o, 21, q, carries.sel(S::sp(1.0), zero));
        p(o, 22, q, d2);
        p(o, 23, q, slide.sel(S::sp(1.0), zero));
    }
    loss.0.sum()
}

struct Rng(u64);
impl Rng {
    fn u(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn make<R: Reg>(packets: usize, rng: &mut Rng) -> (Data<R>, Data<R>) {
    let mut f = vec![vec![S::<R>::sp(0.0); packets]; NIN];
    for q in 0..packets {
        for l in 0..R::N {
            let r = 2.5e-4;
            let mut put = |a: usize, v: f64| f[a][q].0.set(l, v);
            let (ux, uy, uz) = (rng.u() - 0.5, rng.u() - 0.5, rng.u() - 0.5);
            let nn = (ux * ux + uy * uy + uz * uz).sqrt();
            let dist = 2.0 * r * (1.0 + 0.01 * (rng.u() - 0.6));
            for (a, v) in [
                (0, 0.0),
                (1, 0.0),
                (2, 0.0),
                (3, ux / nn * dist),
                (4, uy / nn * dist),
                (5, uz / nn * dist),
            ] {
                put(a, v);
            }
            for a in 6..18 {
                put(a, (rng.u() - 0.5) * 1e-2);
            }
            put(18, r);
            put(19, r);
            // Held vectors (contact shear, bond shear force, bending moment)
            // in last step's plane: the current one tilted by ~1e-3 rad, so
            // the rotation takes its series (as in the bench, where the
            // exact form almost never runs). Shear sizes so ~30 % slide.
            let n = [ux / nn, uy / nn, uz / nn];
            let mut in_plane = |size: f64| {
                let size = size * rng.u();
                let v = [rng.u() - 0.5, rng.u() - 0.5, rng.u() - 0.5];
                let vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
                let t = 1e-3 * (rng.u() - 0.5);
                [0, 1, 2].map(|c| (v[c] - n[c] * vn + n[c] * t) * size)
            };
            let (shear, fs, mb) = (in_plane(3.0), in_plane(1e-3), in_plane(1e-3));
            for c in 0..3 {
                put(20 + c, shear[c]);
                put(25 + c, fs[c]);
                put(28 + c, mb[c]);
            }
            put(23, (rng.u() - 0.5) * 10.0);
            put(24, (rng.u() - 0.5) * 1e-4);
            put(31, r);
            put(32, 1e14);
            put(33, 0.4);
            put(34, 1e6);
            put(35, dist - 2.0 * r);
        }
    }
    (
        Data { f },
        Data {
            f: vec![vec![S::<R>::sp(0.0); packets]; NOUT],
        },
    )
}

fn time<R: Reg>(name: &str, pairs: usize, reps: usize) -> (f64, [Vec<[f64; NOUT]>; 2]) {
    let mut rng = Rng(0x9E3779B97F4A7C15);
    let (inp, mut out) = make::<R>(pairs / R::N, &mut rng);
    let mut best = f64::MAX;
    let mut sink = 0.0;
    for _ in 0..reps {
        let t = Instant::now();
        for _ in 0..200 {
            sink += run(
                black_box(&inp),
                &mut out,
                black_box(8.9e-8),
                black_box(false),
            );
        }
        let ns = t.elapsed().as_secs_f64() * 1e9 / (200 * pairs) as f64;
        best = best.min(ns);
    }
    println!("{name}: {best:.2} ns/pair (best of {reps}; {pairs} pairs in cache) sink {sink:.3e}");
    // One fresh pass, the outputs per pair (pair p = packet p / N, lane p % N).
    // Both ways of taking the gap.
    let per = [false, true].map(|gap_given| {
        let mut o2 = make::<R>(pairs / R::N, &mut Rng(0x9E3779B97F4A7C15)).1;
        run(&inp, &mut o2, 8.9e-8, gap_given);
        (0..pairs)
            .map(|p| std::array::from_fn(|a| o2.f[a][p / R::N].0.get(p % R::N)))
            .collect()
    });
    (best, per)
}

fn main() {
    // 2,048 pairs x 36 inputs x 8 B = 590 KB of f64 inputs (L2 and L3);
    // 1,024 pairs, all in L2, give the same ratio (2.13).
    let pairs = 2048;
    for _ in 0..3 {
        let (a, oa) = time::<D4>("f64 x 4", pairs, 15);
        let (b, ob) = time::<F8>("f32 x 8", pairs, 15);
        println!("ratio f64x4/f32x8 {:.2}", a / b);
        // f32 against f64 on the same pairs: the largest error of the force
        // on the second particle relative to its size, of the bond normal
        // force relative to its own, and flags that disagree.
        for (k, how) in ["gap in the lanes", "gap from f64"].iter().enumerate() {
            let (mut ef, mut en, mut flags) = (0.0f64, 0.0f64, 0);
            for (x, y) in oa[k].iter().zip(&ob[k]) {
                let fmag = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
                for c in 0..3 {
                    ef = ef.max((x[c] - y[c]).abs() / fmag);
                }
                en = en.max((x[18] - y[18]).abs() / x[18].abs().max(1e-30));
                flags += (x[21] != y[21]) as usize + (x[23] != y[23]) as usize;
            }
            println!("f32 vs f64, {how}: force {ef:.2e}, bond normal force {en:.2e} (largest relative), flags differing {flags} of {}", 2 * pairs);
        }
    }
}
