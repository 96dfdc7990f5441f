//! Which code runs the step's two hot loops, the fused pair pass and the
//! integrate pass: asked for in the solver configuration ([`KernelChoice`],
//! a param of every stage that runs the solver, so part of its cache key)
//! and resolved against the CPU when the solver is built ([`Kernel`]).
//!
//! Every kernel gives the same bits (the kernels' tests), so the choice is
//! one of speed: `scalar` and `avx2` are there to time the kernels side by
//! side and to test them against each other.

use super::simd::Packet;
use crate::error::{DemError, ParamError};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The kernel a solver configuration asks for.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum KernelChoice {
    /// The fastest this CPU runs: the packet kernel's AVX-512 build where
    /// the CPU has AVX2, AVX-512F and AVX-512VL, its AVX2 build where it has
    /// AVX2, else the scalar kernel.
    #[default]
    Auto,
    /// One pair and one particle at a time (any CPU).
    Scalar,
    /// The packet kernel's AVX2 build (a CPU with AVX2).
    Avx2,
    /// The packet kernel's AVX-512 build: the same 256-bit source with 32
    /// vector registers (a CPU with AVX2, AVX-512F and AVX-512VL).
    Avx512,
}

impl KernelChoice {
    /// Every choice.
    pub const ALL: [KernelChoice; 4] = [
        KernelChoice::Auto,
        KernelChoice::Scalar,
        KernelChoice::Avx2,
        KernelChoice::Avx512,
    ];

    /// The choice as the params write it.
    pub fn name(self) -> &'static str {
        match self {
            KernelChoice::Auto => "auto",
            KernelChoice::Scalar => "scalar",
            KernelChoice::Avx2 => "avx2",
            KernelChoice::Avx512 => "avx512",
        }
    }

    /// True for the default, [`KernelChoice::Auto`]: stage params leave it
    /// out of their JSON, so the cache keys of runs that do not set it stand.
    pub fn is_auto(&self) -> bool {
        *self == KernelChoice::Auto
    }

    /// The kernel this CPU runs for the choice; an error on `kernel` when
    /// the CPU lacks what an explicit choice needs.
    pub fn resolve(self) -> Result<Kernel, DemError> {
        let needs = |build: Option<Packet>, features: &str| {
            build.map(Kernel::Packet).ok_or_else(|| {
                DemError::Param(ParamError::new(
                    "kernel",
                    format!(
                        "\"{}\" needs a CPU with {features}, which this one lacks (\"auto\" takes the fastest it has)",
                        self.name()
                    ),
                ))
            })
        };
        match self {
            KernelChoice::Auto => Ok(Packet::avx512()
                .or_else(Packet::avx2)
                .map_or(Kernel::Scalar, Kernel::Packet)),
            KernelChoice::Scalar => Ok(Kernel::Scalar),
            KernelChoice::Avx2 => needs(Packet::avx2(), "AVX2"),
            KernelChoice::Avx512 => needs(Packet::avx512(), "AVX2, AVX-512F and AVX-512VL"),
        }
    }
}

impl std::str::FromStr for KernelChoice {
    type Err = String;

    /// A choice by the name the params write (`auto`, `scalar`, `avx2`,
    /// `avx512`), as a command-line option takes it.
    fn from_str(s: &str) -> Result<Self, String> {
        KernelChoice::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| format!("unknown kernel {s:?}: one of auto, scalar, avx2, avx512"))
    }
}

/// The kernel a solver runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// One pair, and one particle, at a time.
    Scalar,
    /// The packet pair kernel (four pairs at a time in 256-bit lanes) and
    /// the vector integrate update, in the build this CPU runs.
    Packet(Packet),
}

impl Kernel {
    /// Name for reports: `scalar`, `packet-avx2` or `packet-avx512vl`.
    pub fn name(self) -> &'static str {
        match self {
            Kernel::Scalar => "scalar",
            Kernel::Packet(build) => build.name(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An explicit choice resolves where the CPU has its features, and is
    /// refused with an error on `kernel` where it does not; `auto` and
    /// `scalar` always resolve.
    #[test]
    fn explicit_kernels_need_their_cpu_features() {
        assert_eq!(KernelChoice::Scalar.resolve().unwrap(), Kernel::Scalar);
        let auto = KernelChoice::Auto.resolve().unwrap();
        for (choice, build) in [
            (KernelChoice::Avx2, Packet::avx2()),
            (KernelChoice::Avx512, Packet::avx512()),
        ] {
            match (choice.resolve(), build) {
                (Ok(k), Some(b)) => assert_eq!(k, Kernel::Packet(b)),
                (Err(DemError::Param(e)), None) => {
                    assert_eq!(e.field, "kernel");
                    assert!(e.message.contains(choice.name()), "{}", e.message);
                }
                (r, b) => panic!("{choice:?}: {r:?} on a CPU with {b:?}"),
            }
        }
        let best = Packet::avx512().or_else(Packet::avx2);
        assert_eq!(auto, best.map_or(Kernel::Scalar, Kernel::Packet));
    }

    /// The params' spelling (in JSON and on a command line), and `auto` as
    /// the default.
    #[test]
    fn choices_read_as_the_params_write_them() {
        for c in KernelChoice::ALL {
            let json = serde_json::to_string(&c).unwrap();
            assert_eq!(json, format!("\"{}\"", c.name()));
            assert_eq!(serde_json::from_str::<KernelChoice>(&json).unwrap(), c);
            assert_eq!(c.name().parse::<KernelChoice>().unwrap(), c);
        }
        assert!("avx3".parse::<KernelChoice>().is_err());
        assert!(KernelChoice::default().is_auto());
        assert!(serde_json::from_str::<KernelChoice>("\"avx3\"").is_err());
    }
}
