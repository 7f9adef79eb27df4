//! Which SIMD instructions the lanes' arithmetic is compiled for, chosen when the program runs:
//! the binary is built for any x86-64 (SSE2), and the lane kernels of the two default widths are
//! compiled a second time, 16 lanes for AVX-512F and 8 for AVX2, taken only where the CPU reports
//! them (see [`compiled_for`]). The arithmetic is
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

/// The instruction sets a kernel of `width` lanes is compiled for: the set whose default ensemble
/// that width is (two registers' worth, [`Isa::default_lanes`]: 16 lanes for AVX-512F, 8 for AVX2),
/// and the baseline, which every CPU runs; other widths on the baseline only. Each copy is the
/// whole kernel inlined (every example's formulas, RK4's stages, the guards), so compiling every
/// width for every set made twelve copies of each example's kernel where six are used.
pub fn compiled_for(width: usize) -> &'static [Isa] {
    match width {
        16 => &[Isa::Avx512, Isa::Baseline],
        8 => &[Isa::Avx2, Isa::Baseline],
        _ => &[Isa::Baseline],
    }
}

/// The instruction set that `width` lanes asked for on `isa` run on: the widest of
/// [`compiled_for`]`(width)` that is at most `isa` and that the CPU has.
pub fn effective(width: usize, isa: Isa) -> Isa {
    let have = Isa::detect();
    compiled_for(width).iter().copied().find(|&set| set.register_doubles() <= isa.register_doubles() && set.register_doubles() <= have.register_doubles()).unwrap_or(Isa::Baseline)
}

/// Runs `k`, a kernel of `W` lanes, compiled for `isa` if `W` is compiled for it (see
/// [`compiled_for`]) and the CPU has it, else for the next narrower set that is: the arithmetic is
/// the same, so the set changes the speed, never a result.
#[inline]
pub fn run<const W: usize, K: Kernel>(isa: Isa, k: &mut K) {
    #[cfg(target_arch = "x86_64")]
    {
        // A match on the constant `W`, not on `compiled_for`: the arms another width does not
        // take are not compiled for it.
        match (W, effective(W, isa)) {
            // SAFETY: `effective` chose AVX-512F only where the CPU reports it.
            (16, Isa::Avx512) => return unsafe { on_avx512(k) },
            // SAFETY: `effective` chose AVX2 only where the CPU reports it.
            (8, Isa::Avx2) => return unsafe { on_avx2(k) },
            _ => {}
        }
    }
    let _ = isa;
    k.compute()
}
