//! Which machine code the integration loop runs as, chosen at run time.
//! The loop is compiled twice (`super::sampling`): once for the target's
//! baseline and once inside a `#[target_feature(enable = "avx2,fma")]`
//! function, which a processor with both takes.

/// The machine code a simulation's integration loop runs as. The loop
/// (stepper, right-hand side, sampling, statistics) is compiled twice, for
/// the x86-64 baseline and for AVX2 with FMA, and the second is taken where
/// the processor has both: four balls to a register in the contact kernel
/// instead of two. The AVX2 copy's contact kernel is written out in AVX2
/// intrinsics (`crate::rigid_ring`'s `kernel_avx2`): left to the
/// vectoriser, its aligned-grooves kernel came out scalar. The arithmetic
/// is the same operation for operation (nothing is fused or reordered:
/// Rust contracts no `a * b + c` into an FMA by itself, and the
/// intrinsics add the lanes in the portable kernel's order), so both give
/// the same results bit for bit; the tests hold them to that.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InstructionSet {
    /// The target's baseline: SSE2 on x86-64, which every x86-64 processor
    /// runs; the only set on other targets.
    Baseline,
    /// AVX2 and FMA (x86-64-v3: Intel since 2013, AMD since 2015).
    Avx2Fma,
}

impl InstructionSet {
    /// The fastest set this processor runs.
    pub fn detected() -> Self {
        if Self::Avx2Fma.is_available() {
            Self::Avx2Fma
        } else {
            Self::Baseline
        }
    }

    /// Whether this processor runs the set.
    pub fn is_available(self) -> bool {
        match self {
            Self::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Self::Avx2Fma => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            Self::Avx2Fma => false,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Avx2Fma => "avx2+fma",
        }
    }
}
