//! `lumped`: uniform stress in the specimen (force balance assumed, specimen
//! inertia neglected), the damage law of [`crate::sim::law`], solved
//! implicitly (backward Euler) each bar step.
//!
//! With bar ends `N = 2a - Z1·v1 = 2b + Z2·v2` (one force on both faces) the
//! strain rate is `ε̇ = (v1 - v2)/Ls = (q - N·c)/Ls` with
//! `q = 2a/Z1 + 2b/Z2`, `c = 1/Z1 + 1/Z2`. Backward Euler
//! `ε' = ε + Δt·(q - N(ε')·c)/Ls`, `N(ε') = As·σ(ε', ε̇_f(ε'), D)` is one
//! scalar equation in `ε'`. Because `0 ≤ σ ≤ E·ε⁺`, the root lies in
//! `[ε_lo, ε*]`, `ε* = ε + Δt·q/Ls` (no force) and `ε_lo` the root with the
//! elastic bound, so a bracketed solve (Brent) always converges, whatever
//! the stiffness `E·As/Ls` against the bars: backward Euler is L-stable,
//! and a very stiff specimen simply transmits the wave. Its error is first
//! order in Δt with constant `Z/(2k)`-relaxation; see the tests.

use super::{Coupling, Faces, Specimen};
use crate::sim::law::{DamageLaw, LawState};
use crate::sim::root::brent;

/// Uniform-stress specimen.
#[derive(Debug, Clone)]
pub struct LumpedSpecimen {
    c: Coupling,
    law: DamageLaw,
    length_m: f64,
    area_m2: f64,
    filter: f64,
    strain: f64,
    state: LawState,
}

impl LumpedSpecimen {
    /// A specimen of length `length_m` and area `area_m2` with `law`.
    pub fn new(coupling: Coupling, law: DamageLaw, length_m: f64, area_m2: f64) -> Self {
        let filter = law.filter_weight(coupling.dt_s);
        LumpedSpecimen {
            c: coupling,
            law,
            length_m,
            area_m2,
            filter,
            strain: 0.0,
            state: LawState::default(),
        }
    }

    /// Force, filtered rate and damage at trial strain `x`.
    fn evaluate(&self, x: f64) -> (f64, f64, f64) {
        let rate = (x - self.strain) / self.c.dt_s;
        let rate_f = self.state.rate_per_s + self.filter * (rate - self.state.rate_per_s);
        let (s, d) = self.law.stress(x, rate_f, self.state.damage);
        (self.area_m2 * s, rate_f, d)
    }
}

impl Specimen for LumpedSpecimen {
    fn step(&mut self, a: f64, b: f64) -> Faces {
        let Coupling { z1, z2, dt_s, .. } = self.c;
        let q = 2.0 * a / z1 + 2.0 * b / z2;
        let c = 1.0 / z1 + 1.0 / z2;
        let g = self.length_m / (c * dt_s); // N per unit strain of the bar side
        let x_free = self.strain + q / c / g;
        let x = if x_free <= 0.0 {
            x_free
        } else {
            let x_lo = (q / c + g * self.strain) / (self.area_m2 * self.law.modulus_pa + g);
            let resid = |x: f64| self.evaluate(x).0 - (q / c - g * (x - self.strain));
            let tol = 1e-14 * x_free.abs().max(1e-12);
            brent(resid, x_lo, x_free, tol)
        };
        let (n, rate_f, d) = self.evaluate(x);
        self.strain = x;
        self.state = LawState {
            damage: d,
            rate_per_s: rate_f,
        };
        Faces {
            n1: n,
            v1: (2.0 * a - n) / z1,
            n2: n,
            v2: (n - 2.0 * b) / z2,
        }
    }
    fn max_damage(&self) -> f64 {
        self.state.damage
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn coupling(dt: f64) -> Coupling {
        Coupling {
            z1: 8.0e4,
            z2: 8.0e4,
            dt_s: dt,
            steps: 0,
            gauge_horizon_step: 0,
        }
    }

    /// A linear spring `k` between equal bars under a step force wave `A`:
    /// `N(t) = A·(1 - exp(-t/τ))`, `τ = Z/(2k)`.
    #[test]
    fn linear_spring_converges_first_order_to_exact_relaxation() {
        let (e, len, area) = (50e9, 0.01, 4.9e-4);
        let k = e * area / len;
        let z = 8.0e4;
        let tau = z / (2.0 * k);
        let amp = 1.0e5;
        let t_end = 3.0 * tau;
        let mut errs = Vec::new();
        for steps in [50usize, 100, 200] {
            let dt = t_end / steps as f64;
            let mut s = LumpedSpecimen::new(coupling(dt), DamageLaw::linear(e), len, area);
            let mut err: f64 = 0.0;
            for i in 1..=steps {
                let f = s.step(amp, 0.0);
                let exact = amp * (1.0 - (-(i as f64) * dt / tau).exp());
                err = err.max((f.n1 - exact).abs() / amp);
            }
            errs.push(err);
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!((order - 1.0).abs() < 0.1, "order {order} from {errs:?}");
        }
        assert!(errs[2] < 0.01, "{errs:?}");
    }

    /// A specimen 10^6 times stiffer than the bar coupling at this step:
    /// stable, no overshoot, transmits the full force within one step.
    #[test]
    fn very_stiff_specimen_is_stable_and_transmits() {
        let dt = 1e-7;
        let (e, len, area) = (1e5 * 1e9, 1e-5, 4.9e-4);
        let amp = 1.0e5;
        let mut s = LumpedSpecimen::new(coupling(dt), DamageLaw::linear(e), len, area);
        for i in 0..1000 {
            let f = s.step(amp, 0.0);
            assert!(f.n1.is_finite() && f.n1 <= amp * (1.0 + 1e-12));
            if i > 0 {
                assert!((f.n1 - amp).abs() < 1e-6 * amp, "step {i}: {}", f.n1);
            }
        }
    }

    #[test]
    fn tension_separates_the_faces() {
        let mut s = LumpedSpecimen::new(coupling(1e-7), DamageLaw::linear(4e9), 0.05, 4.9e-4);
        let f = s.step(-1.0e5, 0.0);
        assert_eq!(f.n1, 0.0);
        assert!((f.v1 + 2.0 * 1.0e5 / 8.0e4).abs() < 1e-12);
    }
}
