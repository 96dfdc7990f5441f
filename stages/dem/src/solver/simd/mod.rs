//! The crate's x86-specific code and all of its `unsafe`, behind a safe
//! interface: the packet pair kernel (four pairs at a time in 256-bit
//! lanes, [`pair_packet`]) in its AVX2 and AVX-512 builds, the vector
//! integrate update ([`integrate_avx2`]), the software prefetch hint
//! ([`prefetch`]), and the packet kernel's kept live-pair lists ([`live`]).
//! The rest of the crate denies `unsafe_code`.
//!
//! Safety rests on one type: a [`Packet`] is made only where the CPU was
//! found to have the features of its build, so [`pair_chunk`] and
//! [`advance_chunk`], given one, may enter the code compiled for them. The
//! unchecked indexing and the raw stores inside the packet kernel carry
//! their own `SAFETY` notes.
//!
//! Every build gives the scalar kernels' bits (the kernels' tests), so which
//! one runs is a choice of speed only ([`super::kernel`]).

#[cfg(target_arch = "x86_64")]
mod integrate_avx2;
#[cfg(target_arch = "x86_64")]
mod lanes;
pub mod live;
#[cfg(target_arch = "x86_64")]
mod packet_store;
#[cfg(target_arch = "x86_64")]
mod pair_packet;
pub mod prefetch;

pub use live::ChunkLive;
pub use prefetch::{prefetch_gather, PREFETCH_MIN_PARTICLES};

use super::leapfrog::{ChunkState, IntegrateFlags, Shared};
use super::pair_chunks::{Chunk, PairInput, PairStep};
use crate::particles::ParticleSet;

/// A build of the packet kernels that this CPU runs. Made only by
/// [`Packet::avx2`] and [`Packet::avx512`] once the CPU's features are
/// detected: holding one is the proof the safe entry points rely on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Packet(Build);

/// The builds (none on other architectures, where no [`Packet`] exists).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Build {
    /// Compiled with AVX2.
    #[cfg(target_arch = "x86_64")]
    Avx2,
    /// Compiled with AVX2, AVX-512F and AVX-512VL: the same 256-bit source
    /// with 32 vector registers, so fewer spills (1.045–1.054× the AVX2
    /// build at 65,004 particles on 2 threads of a Zen 5, medians of
    /// alternated rounds; `docs/dem-speed.md`, "The packet kernel built
    /// with AVX-512F/VL too").
    #[cfg(target_arch = "x86_64")]
    Avx512,
}

impl Packet {
    /// The AVX2 build, where the CPU has AVX2.
    pub fn avx2() -> Option<Packet> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            return Some(Packet(Build::Avx2));
        }
        None
    }

    /// The AVX-512 build, where the CPU has AVX2, AVX-512F and AVX-512VL.
    pub fn avx512() -> Option<Packet> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512vl")
        {
            return Some(Packet(Build::Avx512));
        }
        None
    }

    /// Name for reports.
    pub fn name(self) -> &'static str {
        match self.0 {
            #[cfg(target_arch = "x86_64")]
            Build::Avx2 => "packet-avx2",
            #[cfg(target_arch = "x86_64")]
            Build::Avx512 => "packet-avx512vl",
        }
    }
}

/// One chunk of the fused pair pass by the packet kernel in the build
/// `build`, with the chunk's kept live-pair list `live`.
pub fn pair_chunk(
    build: Packet,
    p: &ParticleSet,
    inp: &PairInput,
    ch: &mut Chunk,
    live: &mut ChunkLive,
) -> PairStep {
    match build.0 {
        // SAFETY: the CPU has AVX2 (a `Packet` of this build says so).
        #[cfg(target_arch = "x86_64")]
        Build::Avx2 => unsafe { pair_packet::packet_avx2(p, inp, ch, live) },
        // SAFETY: the CPU has AVX2, AVX-512F and AVX-512VL (as above).
        #[cfg(target_arch = "x86_64")]
        Build::Avx512 => unsafe { pair_packet::packet_avx512(p, inp, ch, live) },
    }
}

/// One chunk of the integrate pass by the vector update (its AVX2 build
/// serves both packet builds).
pub fn advance_chunk(build: Packet, sh: &Shared, ch: ChunkState) -> IntegrateFlags {
    match build.0 {
        // SAFETY: the CPU has AVX2 (a `Packet` of either build says so).
        #[cfg(target_arch = "x86_64")]
        Build::Avx2 | Build::Avx512 => unsafe { integrate_avx2::advance_chunk(sh, ch) },
    }
}
