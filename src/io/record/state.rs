//! The closed loop's whole state p(t, j) as series `/<controller>/state/<i>` (1-based, in f64), so
//! that a recording holds the hybrid arc itself (HyEQ's `(t, j, x)`) and `synseek export` can give
//! it back exactly. No view shows these series: the spatial views draw the point, and every plot
//! names its own series.

use anyhow::{Result, bail};
use rerun::{RecordingStream, Scalars, TimeColumn};

use crate::simulation::trace::Trace;

pub use crate::simulation::signals::STATE;

/// Logs the state columns of `trace` on `times` (its rows); a trace without states (a test's
/// synthetic run) logs none.
pub(super) fn log_state(rec: &RecordingStream, trace: &Trace, times: &[TimeColumn; 2]) -> Result<()> {
    if trace.state.is_empty() {
        return Ok(());
    }
    if trace.state.len() != trace.len() {
        bail!("{}: {} states for {} samples", trace.controller, trace.state.len(), trace.len());
    }
    let n = trace.state[0].len();
    for i in 0..n {
        // Non-finite values become NaN, as in every other series (see `run::send_series`).
        let column = trace.state.iter().map(|x| x.get(i).copied().filter(|v| v.is_finite()).unwrap_or(f64::NAN));
        rec.send_columns(format!("/{}/{STATE}/{}", trace.controller, i + 1), times.clone(), Scalars::new(column).columns_of_unit_batches()?)?;
    }
    Ok(())
}
