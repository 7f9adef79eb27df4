//! Which SIMD instructions the lanes' arithmetic is compiled for, chosen when the program runs:
//! the binary is built for any x86-64 (SSE2), and the lane kernels are compiled a second and a
//! third time for AVX2 and AVX-512F, taken only where the CPU reports them. The arithmetic is
//! the same IEEE operations in each, so the choice changes the speed, never a bit of a result.

/// An instruction set the lane kernels are compiled for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// 512-bit registers, 8 doubles each.
    Avx512,
    /// 256-bit registers, 4 doubles each.
    Avx2,
    /// What every x86-64 has (128-bit, 2 doubles), or whatever another CPU gives by default.
    Baseline,
}

impl Isa {
    /// The widest this CPU runs.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }

    /// Doubles per register.
    pub fn register_doubles(self) -> usize {
        match self {
            Isa::Avx512 => 8,
            Isa::Avx2 => 4,
            Isa::Baseline => 2,
        }
    }

    /// The lanes an ensemble uses by default: two registers' worth, so that two independent
    /// chains of dependent operations (the sines of RK4's stages) are in flight at once.
    pub fn default_lanes(self) -> usize {
        2 * self.register_doubles()
    }

    /// The name the benchmark prints.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "AVX-512F",
            Isa::Avx2 => "AVX2",
            Isa::Baseline => "baseline (SSE2 on x86-64)",
        }
    }
}

/// A piece of lane arithmetic to compile once per instruction set: `compute` must be
/// `#[inline(always)]` (with everything it calls), so that it is compiled into each of the
/// target-feature functions below.
pub trait Kernel {
    /// Does the work.
    fn compute(&mut self);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn on_avx512<K: Kernel>(k: &mut K) {
    k.compute()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn on_avx2<K: Kernel>(k: &mut K) {
    k.compute()
}

/// Runs `k` compiled for `isa`, which must be at most [`Isa::detect`]'s (a wider one is run on
/// the baseline instead).
#[inline]
pub fn run<K: Kernel>(isa: Isa, k: &mut K) {
    #[cfg(target_arch = "x86_64")]
    {
        let have = Isa::detect();
        let allowed = |want: Isa| match (want, have) {
            (Isa::Avx512, Isa::Avx512) | (Isa::Avx2, Isa::Avx512 | Isa::Avx2) => true,
            _ => false,
        };
        if isa == Isa::Avx512 && allowed(Isa::Avx512) {
            // SAFETY: the CPU reports AVX-512F.
            return unsafe { on_avx512(k) };
        }
        if isa == Isa::Avx2 && allowed(Isa::Avx2) {
            // SAFETY: the CPU reports AVX2.
            return unsafe { on_avx2(k) };
        }
    }
    let _ = isa;
    k.compute()
}
