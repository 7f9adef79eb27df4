//! Reading a recording back with the rerun crate itself, to say what it holds: its entities and how
//! many samples each has on `t`, its timelines, and whether a layout (blueprint) came with it. This
//! is what `synseek inspect FILE` prints and what the recorder's tests check.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::Path;

use anyhow::{Context, Result};
use rerun::{ChunkStore, ChunkStoreConfig, TimelineName};

/// What a `.rrd` file holds, as the rerun crate decodes it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RecordingInfo {
    /// The Rerun application id.
    pub application_id: String,
    /// The Rerun recording id.
    pub recording_id: String,
    /// Number of recording stores in the file (one for synseek's files).
    pub recordings: usize,
    /// Every entity with data, sorted by path.
    pub entities: Vec<EntityInfo>,
    /// Timeline names, sorted.
    pub timelines: Vec<String>,
    /// Range of timeline `t` in seconds, if any data is on it.
    pub t_range: Option<(f64, f64)>,
    /// Range of timeline `j`, if any data is on it.
    pub j_range: Option<(i64, i64)>,
    /// The layout stored with the recording, if any.
    pub blueprint: Option<BlueprintInfo>,
}

/// One entity of the recording store.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EntityInfo {
    /// Entity path, e.g. `/hybrid/V`.
    pub path: String,
    /// Archetypes of its components (short names, e.g. `Scalars`, `SeriesLines`).
    pub archetypes: Vec<String>,
    /// Rows (samples) on timeline `t`.
    pub rows_on_t: u64,
    /// Rows on any timeline (equal to `rows_on_t` for synseek's data, which always carries both).
    pub temporal_rows: u64,
    /// Static rows (the scene, the whole paths, the series' styles).
    pub static_rows: u64,
    /// Values per row of its series (`Scalars`): 1 for V or q, one per component for the state,
    /// θ and u; `None` if it has no series.
    pub components: Option<usize>,
}

/// The blueprint store of the file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BlueprintInfo {
    /// Entities in the blueprint store.
    pub entity_count: usize,
    /// Its entity paths (`/viewport`, `/time_panel`, `/view/<id>`, `/container/<id>`, ...), sorted.
    pub entities: Vec<String>,
    /// The names its views and containers show (a view's title, a tab's name), sorted.
    pub names: Vec<String>,
}

impl RecordingInfo {
    /// The entity at `path`, if the recording has data there.
    pub fn entity(&self, path: &str) -> Option<&EntityInfo> {
        self.entities.iter().find(|e| e.path == path)
    }
}

/// Decodes the recording at `path` (`-` for standard input); an unreadable or non-Rerun file is
/// an error, never a panic.
pub fn inspect(path: &Path) -> Result<RecordingInfo> {
    if path == Path::new("-") {
        return inspect_reader(&mut std::io::stdin().lock(), "standard input");
    }
    let mut file = std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    inspect_reader(&mut file, &path.display().to_string())
}

/// Decodes the recording read from `reader` (named `name` in messages), and checks that it is
/// complete (see [`super::check_complete`]): a file cut short is an error, not a smaller recording.
pub fn inspect_reader(reader: &mut dyn std::io::Read, name: &str) -> Result<RecordingInfo> {
    let path = std::path::Path::new(name);
    // The caller names the file in its message (`inspect` says it once).
    let stores = super::decode(reader, &ChunkStoreConfig::DEFAULT, false)?;
    let mut recordings = stores.iter().filter(|(id, _)| id.is_recording());
    let (id, store) = recordings.next().with_context(|| format!("{} holds no recording", path.display()))?;
    let blueprint = stores.iter().find(|(id, _)| id.is_blueprint()).map(|(_, bp)| {
        let entities: Vec<String> = bp.all_entities_sorted().iter().map(|e| e.to_string()).collect();
        BlueprintInfo { entity_count: entities.len(), entities, names: blueprint_names(bp) }
    });
    let range = |name: &'static str| store.time_range(&TimelineName::from(name)).map(|r| (r.min.as_i64(), r.max.as_i64()));
    Ok(RecordingInfo {
        application_id: id.application_id().to_string(),
        recording_id: id.recording_id().to_string(),
        recordings: 1 + recordings.count(),
        entities: entities(store),
        timelines: store.schema().timelines().keys().map(|t| t.to_string()).collect(),
        t_range: range("t").map(|(a, b)| (a as f64 * 1e-9, b as f64 * 1e-9)),
        j_range: range("j"),
        blueprint,
    })
}

/// Every string of a `*name` component in the blueprint store (views' and containers' names).
fn blueprint_names(bp: &ChunkStore) -> Vec<String> {
    use rerun::external::arrow::array::{Array as _, StringArray};
    let mut names = BTreeSet::new();
    for chunk in bp.iter_physical_chunks() {
        for d in chunk.component_descriptors() {
            if !d.component.to_string().ends_with("name") {
                continue;
            }
            if let Some(strings) = chunk.raw_component_array(d.component).and_then(|a| a.as_any().downcast_ref::<StringArray>()) {
                names.extend(strings.iter().flatten().map(str::to_string));
            }
        }
    }
    names.into_iter().collect()
}

fn entities(store: &ChunkStore) -> Vec<EntityInfo> {
    let t = TimelineName::from("t");
    let scalars = rerun::Scalars::descriptor_scalars().component;
    let mut by_path: BTreeMap<String, (BTreeSet<String>, EntityInfo)> = BTreeMap::new();
    for chunk in store.iter_physical_chunks() {
        let path = chunk.entity_path().to_string();
        let (archetypes, info) = by_path.entry(path.clone()).or_insert_with(|| {
            let info = EntityInfo { path, archetypes: Vec::new(), rows_on_t: 0, temporal_rows: 0, static_rows: 0, components: None };
            (BTreeSet::new(), info)
        });
        archetypes.extend(chunk.component_descriptors().filter_map(|d| d.archetype).map(|a| a.short_name().to_string()));
        let rows = chunk.num_rows() as u64;
        if let Some(width) = chunk.iter_slices::<f64>(scalars).map(|v| v.len()).max() {
            info.components = Some(info.components.map_or(width, |w| w.max(width)));
        }
        if chunk.is_static() {
            info.static_rows += rows;
        } else {
            info.temporal_rows += rows;
            if chunk.timelines().contains_key(&t) {
                info.rows_on_t += rows;
            }
        }
    }
    by_path
        .into_values()
        .map(|(archetypes, mut info)| {
            info.archetypes = archetypes.into_iter().collect();
            info
        })
        .collect()
}

impl fmt::Display for RecordingInfo {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "application {}, recording {}", self.application_id, self.recording_id)?;
        if self.recordings > 1 {
            writeln!(f, "({} recordings in the file; this is the first)", self.recordings)?;
        }
        write!(f, "timelines: {}", self.timelines.join(", "))?;
        if let Some((a, b)) = self.t_range {
            write!(f, "; t from {a:.3} s to {b:.3} s")?;
        }
        if let Some((a, b)) = self.j_range {
            write!(f, "; j from {a} to {b}")?;
        }
        writeln!(f)?;
        match &self.blueprint {
            Some(bp) => writeln!(f, "blueprint: {} entities", bp.entity_count)?,
            None => writeln!(f, "blueprint: none (the viewer will choose a layout)")?,
        }
        let width = self.entities.iter().map(|e| e.path.len()).max().unwrap_or(0);
        writeln!(f, "{} entities:", self.entities.len())?;
        for e in &self.entities {
            let rows = match (e.static_rows, e.temporal_rows) {
                (_, 0) => "static".to_string(),
                (0, _) => format!("{} rows on t", e.rows_on_t),
                (_, _) => format!("{} rows on t + static", e.rows_on_t),
            };
            let wide = match e.components {
                Some(n) if n > 1 => format!(" ({n} components)"),
                _ => String::new(),
            };
            writeln!(f, "  {:width$}  {:>22}  {}{wide}", e.path, rows, e.archetypes.join(", "))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::written_circle;
    use super::*;

    #[test]
    fn files_that_are_not_recordings_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        for (name, bytes) in [("text.rrd", b"not a recording at all\n".as_slice()), ("empty.rrd", b"")] {
            let path = dir.path().join(name);
            std::fs::write(&path, bytes).unwrap();
            assert!(inspect(&path).is_err(), "{name}");
        }
        assert!(inspect(&dir.path().join("missing.rrd")).is_err());
    }

    #[test]
    fn a_truncated_recording_does_not_panic() {
        let dir = tempfile::tempdir().unwrap();
        let path = written_circle(dir.path());
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
        let _ = inspect(&path); // an error or a partial recording, but no panic
    }

    #[test]
    fn summary_lists_entities_and_ranges() {
        let dir = tempfile::tempdir().unwrap();
        let path = written_circle(dir.path());
        let info = inspect(&path).unwrap();
        assert_eq!(info.recordings, 1);
        let (t0, t1) = info.t_range.unwrap();
        assert!(t0.abs() < 1e-9 && (t1 - 10.0).abs() < 1e-9, "{t0} {t1}");
        assert_eq!(info.j_range, Some((0, 2)));
        assert_eq!(info.entity("/hybrid/V").unwrap().archetypes, ["Scalars", "SeriesLines"]);
        let text = info.to_string();
        assert!(text.contains("recording circle-seed-0"), "{text}");
        assert!(text.lines().any(|l| l.contains("/hybrid/V") && l.contains("100 rows on t")), "{text}");
        assert!(text.contains("blueprint: "), "{text}");
    }
}
