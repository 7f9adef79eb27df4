//! Scratch buffers for the work done at every integrator stage: on the stack up to a capacity
//! (no allocation in the hot loop of the paper's examples), on the heap beyond (so that no size
//! is a limit).

/// Runs `f` on `n` copies of `fill`: on the stack for up to `CAP`, on the heap beyond.
#[inline(always)]
pub fn with_scratch<const CAP: usize, T: Copy, R>(n: usize, fill: T, f: impl FnOnce(&mut [T]) -> R) -> R {
    if n <= CAP {
        let mut a = [fill; CAP];
        f(&mut a[..n])
    } else {
        f(&mut vec![fill; n])
    }
}
