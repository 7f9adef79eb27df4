//! The hybrid arcs of a recording, read back with the rerun crate: for every run `/<controller>/`,
//! the series the recorder wrote (state, q, θ, V, μ, u, |d|, distance, clearance) on the
//! timelines `t` and `j`, in the order they were logged (row ids), so that a recording exports the
//! same rows as the run it was made from.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Read;

use anyhow::{Context, Result, bail};
use rerun::log::RowId;
use rerun::{ChunkStore, ChunkStoreConfig, TimelineName};

use super::arc::{ArcTable, Column};
use crate::simulation::signals::{STATE, THETA, U, signals};

/// One series of the recording: its rows' (row id, t in ns, j, value).
type Rows = Vec<(RowId, i64, i64, f64)>;

/// Every run's arc of every recording read from `reader` (a file, or a stream of several
/// recordings such as `run --stdout` writes), by recording and controller. A stream that is not
/// complete (see `record::check_complete`) is refused unless `salvage` asks for what it holds.
pub fn arcs_from_rrd(reader: &mut dyn Read, salvage: bool) -> Result<Vec<ArcTable>> {
    let stores = crate::io::record::decode(reader, &ChunkStoreConfig::ALL_DISABLED, salvage)
        .context("nothing was exported (`--salvage` exports the runs a recording that is not complete holds, as far as they go)")?;
    let recordings: Vec<_> = stores.iter().filter(|(id, _)| id.is_recording()).collect();
    if recordings.is_empty() {
        bail!("the file holds no recording");
    }
    let mut arcs = Vec::new();
    for (id, store) in recordings {
        arcs.extend(arcs_of_store(id, store)?);
    }
    Ok(arcs)
}

/// The arcs of one recording store.
fn arcs_of_store(id: &rerun::StoreId, store: &ChunkStore) -> Result<Vec<ArcTable>> {
    let recording_id = id.recording_id().to_string();
    let (scenario, seed) = crate::io::record::scenario_and_seed(&recording_id)
        .map(|(s, seed)| (s.to_string(), seed))
        .with_context(|| format!("recording id {recording_id:?} is not synseek's `<scenario>-seed-<seed>[-<digest>]`"))?;

    let (t, j) = (TimelineName::from("t"), TimelineName::from("j"));
    let scalars = rerun::Scalars::descriptor_scalars().component;
    let mut series: BTreeMap<String, Rows> = BTreeMap::new();
    for chunk in store.iter_physical_chunks() {
        if chunk.is_static() {
            continue;
        }
        let path = chunk.entity_path().to_string();
        let (Some(tc), Some(jc)) = (chunk.timelines().get(&t), chunk.timelines().get(&j)) else { continue };
        let values: Vec<&[f64]> = chunk.iter_slices::<f64>(scalars).collect();
        if values.is_empty() {
            continue; // not a series (points, arrows, text)
        }
        // The state, θ and u are one entity each with a component per index (recordings of
        // synseek 0.1 had an entity per component, `<leaf>/<i>`, which is read as it is): the
        // components are read as the series `<leaf>/<i>` of the older layout.
        let wide = path.rsplit_once('/').is_some_and(|(run, leaf)| run.matches('/').count() == 1 && [STATE, THETA, U].contains(&leaf));
        let width = values.first().map_or(0, |v| v.len());
        if values.len() != chunk.num_rows() || values.iter().any(|v| v.len() != width) || (!wide && width != 1) {
            bail!("{path}: a series must have {} per row", if wide { "the same number of components" } else { "one value" });
        }
        for i in 0..width {
            let name = if wide { format!("{path}/{}", i + 1) } else { path.clone() };
            let rows = series.entry(name).or_default();
            for (k, row_id) in chunk.row_ids().enumerate() {
                rows.push((row_id, tc.times_raw()[k], jc.times_raw()[k], values[k][i]));
            }
        }
    }
    for rows in series.values_mut() {
        rows.sort_by_key(|r| r.0);
    }

    let controllers: BTreeSet<String> = series.keys().filter_map(|p| p.strip_suffix("/V")).filter(|c| c.matches('/').count() == 1).map(|c| c[1..].to_string()).collect();
    if controllers.is_empty() {
        bail!("the recording has no run (no series /<controller>/V)");
    }
    controllers.into_iter().map(|c| arc(&series, &scenario, seed, &recording_id, &c)).collect()
}

/// The arc of `controller`: its indexed series counted, then each column checked to have the
/// rows of `V`.
fn arc(series: &BTreeMap<String, Rows>, scenario: &str, seed: u64, recording_id: &str, controller: &str) -> Result<ArcTable> {
    let count = |leaf: &str| (1..).take_while(|i| series.contains_key(&format!("/{controller}/{leaf}/{i}"))).count();
    let clearance = series.contains_key(&format!("/{controller}/clearance"));
    let reference = &series[&format!("/{controller}/V")];
    let mut columns = Vec::new();
    for l in signals(count(STATE), count(THETA), count(U), clearance) {
        let path = match l.signal.index() {
            Some(i) => format!("/{controller}/{}/{}", l.leaf, i + 1),
            None => format!("/{controller}/{}", l.leaf),
        };
        let rows = series.get(&path).with_context(|| format!("{path} is missing"))?;
        if rows.len() != reference.len() || rows.iter().zip(reference).any(|(a, b)| (a.1, a.2) != (b.1, b.2)) {
            bail!("{path} does not have the rows (t, j) of /{controller}/V");
        }
        columns.push(Column { name: l.column, unit: l.unit, meaning: l.meaning, values: rows.iter().map(|r| r.3).collect() });
    }
    Ok(ArcTable {
        scenario: scenario.to_string(),
        seed,
        recording_id: recording_id.to_string(),
        controller: controller.to_string(),
        t_ns: reference.iter().map(|r| r.1).collect(),
        j: reference.iter().map(|r| r.2).collect(),
        columns,
    })
}
