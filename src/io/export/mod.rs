//! The runs' numbers out of synseek, in the formats users load: every run as a hybrid arc
//! (`arc`: `t, j`, the state, q, θ_i, V, μ, u_i, |d|, distance, clearance, with both rows at every
//! jump), written as CSV (Python's `csv`, pandas, MATLAB) or Parquet (pandas, polars), each with a
//! JSON sidecar that names the scenario, the controller, the seed and the units. The arcs come
//! either from the runs themselves (`run --export`) or from a recording (`synseek export`), and
//! both give the same files.

pub mod arc;
pub mod arrow;
mod csv;
pub(crate) mod parquet;
mod readback;

use std::path::{Path, PathBuf};

use anyhow::Result;

pub use arc::{ArcTable, Sidecar};
pub use readback::arcs_from_rrd;

use crate::error::InputError;
use crate::io::files::OutputSet;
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
/// `<scenario>.<controller>.arc.json`, as one set (see [`OutputSet`]); returns the paths.
pub fn write_arcs(out: &Path, arcs: &[ArcTable], format: Format) -> Result<Vec<PathBuf>> {
    crate::io::files::create_dir(out)?;
    let mut set = OutputSet::new(out, |_| false);
    stage_arcs(&mut set, arcs, format)?;
    set.commit()
}

/// Writes each arc and its sidecar into `set` (under temporary names until its commit).
pub fn stage_arcs(set: &mut OutputSet, arcs: &[ArcTable], format: Format) -> Result<()> {
    for a in arcs {
        let stem = format!("{}.{}.arc", a.scenario, a.controller);
        set.write_bytes(&format!("{stem}.{}", format.extension()), &encode(a, format)?)?;
        let sidecar = format!("{stem}.json");
        // One sidecar for both formats of an arc.
        if !set.staged(&sidecar) {
            set.write_json(&sidecar, &a.sidecar())?;
        }
    }
    Ok(())
}

/// The controller of an arc's file name after `<scenario>.` (`hybrid.arc.csv` is `hybrid`), if it
/// is one: a controller's name, `.arc.`, and `csv`, `parquet` or `json`.
pub fn is_arc_of(rest: &str) -> Option<&str> {
    let (controller, ext) = rest.split_once(".arc.")?;
    let known = crate::math::controller::Law::ALL.iter().any(|l| l.name() == controller);
    (known && ["csv", "parquet", "json"].contains(&ext)).then_some(controller)
}

/// The arcs of the runs of `scenario` with `seed` (in the recording `recording_id`), straight
/// from their traces.
pub fn arcs_of_runs(scenario: &str, seed: u64, recording_id: &str, traces: &[&Trace]) -> Vec<ArcTable> {
    traces.iter().map(|t| ArcTable::from_trace(scenario, seed, recording_id, t)).collect()
}

/// The arcs of the recording at `path` (`-` for standard input), each run once (see
/// [`arcs_from_rrd`]).
pub fn read_arcs(path: &Path, salvage: bool) -> Result<Vec<ArcTable>> {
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
    Ok(arcs)
}

/// `synseek export`: the arcs of the recording at `path` written to `out`; returns the paths
/// written. A recording that is not complete is refused unless `salvage`.
pub fn export_recording(path: &Path, format: Format, out: &Path, salvage: bool) -> Result<Vec<PathBuf>> {
    export_recordings(&[path.to_path_buf()], format, Some(out), salvage)
}

/// `synseek export FILES...`: every recording is read first; the arcs of each go to `out`, or
/// else to the recording's own folder (`.` for standard input). Two recordings whose arcs would
/// have one file name in one folder are refused (bad input) before anything is written; each
/// folder's arcs are then written as one set, which replaces the earlier arcs of those scenarios
/// (an arc of the other format stays if its sidecar names the same recording, that is, the same
/// run). Returns the paths written.
pub fn export_recordings(files: &[PathBuf], format: Format, out: Option<&Path>, salvage: bool) -> Result<Vec<PathBuf>> {
    use std::collections::BTreeMap;
    if files.iter().filter(|f| f.as_path() == Path::new("-")).count() > 1 {
        return Err(InputError::new("FILES", "standard input (`-`) can be read once").into());
    }
    let mut by_dir: BTreeMap<PathBuf, Vec<(ArcTable, &Path)>> = BTreeMap::new();
    for f in files {
        let dir = out.map(Path::to_path_buf).unwrap_or_else(|| match f.parent() {
            Some(p) if !p.as_os_str().is_empty() && f != Path::new("-") => p.to_path_buf(),
            _ => ".".into(),
        });
        let key = std::path::absolute(&dir).unwrap_or(dir);
        for arc in read_arcs(f, salvage)? {
            let entry = by_dir.entry(key.clone()).or_default();
            if let Some((_, first)) = entry.iter().find(|(a, _)| a.scenario == arc.scenario && a.controller == arc.controller) {
                let name = format!("{}.{}.arc.{}", arc.scenario, arc.controller, format.extension());
                return Err(InputError::new(
                    "FILES",
                    format!(
                        "{} and {} both hold run {} of scenario {}, so both would write {}; export them into separate folders (--out), one command each",
                        first.display(),
                        f.display(),
                        arc.controller,
                        arc.scenario,
                        key.join(name).display()
                    ),
                )
                .into());
            }
            entry.push((arc, f.as_path()));
        }
    }
    let mut written = Vec::new();
    for (dir, arcs) in by_dir {
        crate::io::files::create_dir(&dir)?;
        let arcs: Vec<ArcTable> = arcs.into_iter().map(|(a, _)| a).collect();
        let family = export_family(&dir, &arcs, format);
        let mut set = OutputSet::new(&dir, family);
        stage_arcs(&mut set, &arcs, format)?;
        written.extend(set.commit()?);
    }
    Ok(written)
}

/// The earlier files in `dir` that an export of `arcs` in `format` replaces: the arcs of their
/// scenarios in this format and the sidecars, and an arc in the other format whose sidecar names
/// another recording (another run, which the new sidecar would misdescribe).
fn export_family(dir: &Path, arcs: &[ArcTable], format: Format) -> impl Fn(&str) -> bool + 'static {
    let ids: std::collections::BTreeMap<String, String> = arcs.iter().map(|a| (a.scenario.clone(), a.recording_id.clone())).collect();
    let mut stale_other: Vec<String> = Vec::new();
    for (scenario, id) in &ids {
        for law in crate::math::controller::Law::ALL {
            let stem = format!("{scenario}.{}.arc", law.name());
            let same_run = std::fs::read(dir.join(format!("{stem}.json")))
                .ok()
                .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
                .is_some_and(|v| v["recording_id"].as_str() == Some(id.as_str()));
            if !same_run {
                stale_other.extend([Format::Csv, Format::Parquet].iter().filter(|f| **f != format).map(|f| format!("{stem}.{}", f.extension())));
            }
        }
    }
    move |name: &str| {
        let Some((scenario, rest)) = ids.keys().find_map(|s| name.strip_prefix(s.as_str()).and_then(|r| r.strip_prefix('.')).map(|r| (s, r))) else { return false };
        let _ = scenario;
        match rest.rsplit_once('.') {
            Some((_, ext)) if is_arc_of(rest).is_some() && (ext == "json" || ext == format.extension()) => true,
            _ => stale_other.iter().any(|s| s == name),
        }
    }
}
