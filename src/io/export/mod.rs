//! The runs' numbers out of synseek, in the formats users load: every run as a hybrid arc
//! (`arc`: `t, j`, the state, q, θ_i, V, μ, u_i, |d|, distance, clearance, with both rows at every
//! jump), written as CSV (Python's `csv`, pandas, MATLAB) or Parquet (pandas, polars), each with a
//! JSON sidecar that names the scenario, the controller, the seed and the units. The arcs come
//! either from the runs themselves (`run --export`) or from a recording (`synseek export`), and
//! both give the same files.

pub mod arc;
pub mod arrow;
mod csv;
mod parquet;
mod readback;

use std::path::{Path, PathBuf};

use anyhow::Result;

pub use arc::{ArcTable, Sidecar};
pub use readback::arcs_from_rrd;

use crate::error::InputError;
use crate::simulation::trace::Trace;

/// A file format for hybrid arcs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values with a header row.
    Csv,
    /// Apache Parquet (columnar, typed), the sidecar also in its metadata.
    Parquet,
}

impl Format {
    /// The file name extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Parquet => "parquet",
        }
    }
}

impl std::str::FromStr for Format {
    type Err = InputError;

    fn from_str(s: &str) -> Result<Self, InputError> {
        match s {
            "csv" => Ok(Format::Csv),
            "parquet" => Ok(Format::Parquet),
            other => Err(InputError::new("format", format!("unknown format `{other}`; choose csv or parquet"))),
        }
    }
}

/// The bytes of `arc` in `format`.
pub fn encode(arc: &ArcTable, format: Format) -> Result<Vec<u8>> {
    match format {
        Format::Csv => Ok(csv::encode(arc).into_bytes()),
        Format::Parquet => parquet::encode(arc),
    }
}

/// Writes each arc to `<out>/<scenario>.<controller>.arc.<ext>` with its sidecar
/// `<scenario>.<controller>.arc.json` (both whole, through temporary files); returns the paths.
pub fn write_arcs(out: &Path, arcs: &[ArcTable], format: Format) -> Result<Vec<PathBuf>> {
    crate::io::files::create_dir(out)?;
    let mut written = Vec::new();
    for a in arcs {
        let stem = format!("{}.{}.arc", a.scenario, a.controller);
        let data = out.join(format!("{stem}.{}", format.extension()));
        crate::io::files::write_atomically(&data, &encode(a, format)?)?;
        let sidecar = out.join(format!("{stem}.json"));
        crate::io::files::write_json(&sidecar, &a.sidecar())?;
        written.extend([data, sidecar]);
    }
    Ok(written)
}

/// The arcs of the runs of `scenario` with `seed`, straight from their traces.
pub fn arcs_of_runs(scenario: &str, seed: u64, traces: &[&Trace]) -> Vec<ArcTable> {
    traces.iter().map(|t| ArcTable::from_trace(scenario, seed, t)).collect()
}

/// `synseek export`: the arcs of every recording at `path` (`-` for standard input), written to
/// `out`; returns the paths written. A recording that is not complete is refused unless
/// `salvage`.
pub fn export_recording(path: &Path, format: Format, out: &Path, salvage: bool) -> Result<Vec<PathBuf>> {
    use anyhow::Context as _;
    let arcs = if path == Path::new("-") {
        arcs_from_rrd(&mut std::io::stdin().lock(), salvage).context("standard input")?
    } else {
        let mut file = std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
        arcs_from_rrd(&mut file, salvage).with_context(|| format!("{}", path.display()))?
    };
    let mut names = std::collections::BTreeSet::new();
    for a in &arcs {
        if !names.insert((a.scenario.clone(), a.controller.clone())) {
            anyhow::bail!("{}: two recordings hold run {} of scenario {}; export them one file each", path.display(), a.controller, a.scenario);
        }
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create the output folder {}", out.display()))?;
    write_arcs(out, &arcs, format)
}
