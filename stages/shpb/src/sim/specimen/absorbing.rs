//! `AbsorbingFaces`: a stand-in for the specimen that sends nothing back
//! into either bar (each face matched to its bar's impedance). The bars
//! alone then give the wave the impact end sends into the incident bar
//! until something a real specimen sends back could reach it, which is what
//! the dispersive run drives its one specimen pass with
//! ([`crate::sim::dispersive`]).

use super::{Coupling, Faces, Specimen};

/// Both faces absorb what arrives: `N1 = a`, `N2 = b`.
#[derive(Debug, Clone, Copy)]
pub struct AbsorbingFaces {
    c: Coupling,
}

impl AbsorbingFaces {
    /// Faces matched to the bars of `coupling`.
    pub fn new(coupling: Coupling) -> Self {
        AbsorbingFaces { c: coupling }
    }
}

impl Specimen for AbsorbingFaces {
    fn step(&mut self, a: f64, b: f64) -> Faces {
        // N1 = 2a - Z1·v1 = a and N2 = 2b + Z2·v2 = b: no reflected wave.
        Faces {
            n1: a,
            v1: a / self.c.z1,
            n2: b,
            v2: -b / self.c.z2,
        }
    }
    fn max_damage(&self) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_is_reflected_into_either_bar() {
        let c = Coupling {
            z1: 2.0,
            z2: 3.0,
            dt_s: 1e-7,
            steps: 10,
            gauge_horizon_step: 5,
        };
        let f = AbsorbingFaces::new(c).step(5.0, -1.5);
        // Outgoing waves N - a and N - b are zero; the characteristics hold.
        assert_eq!(f.n1 - 5.0, 0.0);
        assert_eq!(f.n2 + 1.5, 0.0);
        assert_eq!(2.0 * 5.0 - c.z1 * f.v1, f.n1);
        assert_eq!(2.0 * -1.5 + c.z2 * f.v2, f.n2);
    }
}
