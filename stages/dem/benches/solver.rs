//! Criterion benchmark of the full solver step on a packed, bonded cylinder
//! (about 2,000 particles, so that setup stays short; `frostrock bench dem`
//! and the `bench_dem` example time the 8,700 and 65,000 particle cases).

use criterion::{criterion_group, criterion_main, Criterion};
use frostrock_dem::bench::bench_pack_params;
use frostrock_dem::procedures::ucs::loaded_solver;
use frostrock_dem::solver::KernelChoice;
use frostrock_dem::{pack, Vec3};

fn step(c: &mut Criterion) {
    let mut pp = bench_pack_params(2_000);
    pp.expansion_steps = 800;
    let sp = pack(&pp, 1, &mut ()).expect("pack");
    let n = sp.particles.len();
    let (mut s, _, _) =
        loaded_solver(&sp, &sp.material, 0.7, 1.0, 1.0, KernelChoice::Auto).expect("solver");
    let v = sp.cylinder.height_m;
    s.state.walls[0].velocity_m_per_s = Vec3::new(0.0, 0.0, 0.5 * v);
    s.state.walls[1].velocity_m_per_s = Vec3::new(0.0, 0.0, -0.5 * v);
    let mut g = c.benchmark_group("dem");
    g.throughput(criterion::Throughput::Elements(n as u64));
    g.bench_function(format!("step_{n}_particles"), |b| {
        b.iter(|| s.step().expect("step"))
    });
    g.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
