//! Hybrid arcs out: a recording exports the same rows as the runs it was made from (CSV and
//! Parquet, byte for byte), and the rows follow HyEQ's convention at every jump: two rows at the
//! same t, j then j + 1, with the same state p (the jump maps of q (19) and of θ (14) leave p
//! where it is) and a changed q or θ.

use std::path::Path;
use std::process::Command;

use synseek::io::export::{self, ArcTable, Format};
use synseek::io::record::write_recording;
use synseek::simulation::trace::EventKind;

use crate::prepared;

/// The runs of a scenario, their recording in `dir`, and the arcs of both.
fn both_ways(name: &str, sets: &[&str], dir: &Path) -> (Vec<ArcTable>, Vec<ArcTable>, Vec<synseek::simulation::trace::Trace>) {
    let p = prepared(name, sets);
    let traces: Vec<_> = p.config.controllers.iter().map(|&l| p.run(l).trace).collect();
    let path = dir.join(format!("{name}.rrd"));
    let options = synseek::io::record::RecordOptions::of(&p);
    write_recording(&path, name, &p.scene(), &traces, &options).unwrap();
    let refs: Vec<_> = traces.iter().collect();
    let mut direct = export::arcs_of_runs(name, p.config.seed, &options.recording_id(name), &refs);
    direct.sort_by(|a, b| a.controller.cmp(&b.controller));
    let recorded = export::arcs_from_rrd(&mut std::fs::File::open(&path).unwrap(), false).unwrap();
    (direct, recorded, traces)
}

#[test]
fn a_recording_exports_the_rows_of_its_runs_exactly() {
    let dir = tempfile::tempdir().unwrap();
    // From the maximum of V_1, so that the hybrid run jumps in q as well as in θ.
    let circle = ["p0=[0.7416198487095663, -0.6708203932499369]", "t_end=8"];
    for (name, sets) in [("circle", &circle[..]), ("holonomic", &["t_end=6"][..]), ("so3", &["t_end=3"][..])] {
        let (direct, recorded, traces) = both_ways(name, sets, dir.path());
        assert_eq!(recorded.len(), traces.len(), "{name}: one arc per run");
        assert_eq!(recorded, direct, "{name}: the recording's arcs are the runs'");
        for (a, b) in direct.iter().zip(&recorded) {
            assert_eq!(a.rows(), traces.iter().find(|t| t.controller == a.controller).unwrap().len());
            for format in [Format::Csv, Format::Parquet] {
                assert_eq!(export::encode(a, format).unwrap(), export::encode(b, format).unwrap(), "{name} {} {format:?}", a.controller);
            }
            assert_eq!(serde_json::to_string(&a.sidecar()).unwrap(), serde_json::to_string(&b.sidecar()).unwrap());
        }
        let states = direct[0].columns.iter().filter(|c| c.name.starts_with('x')).count();
        assert_eq!(
            states,
            match name {
                "circle" => 2,
                "holonomic" => 3,
                _ => 9,
            },
            "{name}: the whole state"
        );
        assert_eq!(direct[0].columns.iter().any(|c| c.name == "clearance"), name == "holonomic");
    }
}

/// The layout of synseek 0.1's recordings, written from `arc`: an entity per component of the
/// state, θ and u (`state/<i>`, `theta/<i>`, `u/<i>`), one value per row.
fn write_one_entity_per_component(path: &Path, arc: &ArcTable) {
    use synseek::rerun::{Scalars, TimeColumn};
    let id = arc.recording_id.clone();
    let blueprint = synseek::rerun::blueprint::Blueprint::new(synseek::rerun::blueprint::TimeSeriesView::new("V"));
    synseek::io::record::save_atomically(path, "synseek", &id, blueprint, |rec| {
        for c in &arc.columns {
            let leaf = match c.name.split_once('_') {
                Some((leaf @ ("theta" | "u"), i)) => format!("{leaf}/{i}"),
                _ if c.name.starts_with('x') => format!("state/{}", &c.name[1..]),
                _ => c.name.clone(),
            };
            let times = [TimeColumn::new_duration_nanos("t", arc.t_ns.iter().copied()), TimeColumn::new_sequence("j", arc.j.iter().copied())];
            rec.send_columns(format!("/{}/{leaf}", arc.controller), times, Scalars::new(c.values.iter().copied()).columns_of_unit_batches()?)?;
        }
        Ok(())
    })
    .unwrap();
}

#[test]
fn a_recording_with_an_entity_per_component_still_exports() {
    let dir = tempfile::tempdir().unwrap();
    let (direct, recorded, _) = both_ways("so3", &["t_end=2"], dir.path());
    assert_eq!(recorded, direct);
    let old = dir.path().join("old.rrd");
    write_one_entity_per_component(&old, &direct[0]);
    let info = synseek::io::record::inspect(&old).unwrap();
    assert!(info.entity(&format!("/{}/state/9", direct[0].controller)).is_some(), "the old layout: {info}");
    let read = export::arcs_from_rrd(&mut std::fs::File::open(&old).unwrap(), false).unwrap();
    assert_eq!(read, direct[..1]);
}

/// Splits a CSV line (no quoting: every field is a number).
fn fields(line: &str) -> Vec<&str> {
    line.split(',').collect()
}

#[test]
fn csv_rows_follow_the_hybrid_arc_convention_at_every_jump() {
    let dir = tempfile::tempdir().unwrap();
    let (direct, _, traces) = both_ways("circle", &["p0=[0.7416198487095663, -0.6708203932499369]", "t_end=8"], dir.path());
    for arc in &direct {
        let trace = traces.iter().find(|t| t.controller == arc.controller).unwrap();
        let text = String::from_utf8(export::encode(arc, Format::Csv).unwrap()).unwrap();
        let mut lines = text.lines();
        let header = fields(lines.next().unwrap());
        assert_eq!(&header[..4], ["t", "j", "x1", "x2"]);
        for name in ["q", "theta_1", "V", "mu", "u_1", "perturbation", "distance"] {
            assert!(header.contains(&name), "{name} in {header:?}");
        }
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
        let rows: Vec<Vec<&str>> = lines.map(fields).collect();
        assert_eq!(rows.len(), trace.len());
        assert!(rows.iter().all(|r| r.len() == header.len()));
        let mut jumps = 0;
        for w in rows.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let (ja, jb): (i64, i64) = (a[1].parse().unwrap(), b[1].parse().unwrap());
            assert!(jb == ja || jb == ja + 1, "j steps by one at most: {ja} -> {jb}");
            let (ta, tb): (f64, f64) = (a[0].parse().unwrap(), b[0].parse().unwrap());
            assert!(tb >= ta, "t never decreases");
            if jb == ja + 1 {
                jumps += 1;
                assert_eq!(a[0], b[0], "a jump's two rows share t");
                assert_eq!((a[col("x1")], a[col("x2")]), (b[col("x1")], b[col("x2")]), "a jump leaves p where it is");
                let changed = |name: &str| a[col(name)] != b[col(name)];
                assert!(changed("q") || header.iter().filter(|h| h.starts_with("theta_")).any(|h| changed(h)), "a jump changes q or θ at t = {}", a[0]);
            }
        }
        let expected = trace.events.iter().filter(|e| !matches!(e.kind, EventKind::Collision)).count();
        assert_eq!(jumps, expected, "{}: one row pair per jump", arc.controller);
        if arc.controller == "hybrid" {
            assert!(trace.events.iter().any(|e| matches!(e.kind, EventKind::QJump { .. })), "the hybrid run jumps in q");
        }
    }
}

/// The binary: `run --export` writes the same files as `export` of the recording it wrote.
#[test]
fn run_export_and_export_of_the_recording_write_the_same_files() {
    let bin = env!("CARGO_BIN_EXE_synseek");
    let dir = tempfile::tempdir().unwrap();
    for format in ["csv", "parquet"] {
        let o = Command::new(bin).args(["run", "circle", "--t-end", "5", "--out", "run", "--export", format]).current_dir(dir.path()).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let o = Command::new(bin).args(["export", "run/circle.rrd", "--format", format, "--out", "exported"]).current_dir(dir.path()).output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        for c in ["hybrid", "nonhybrid", "averaged"] {
            for ext in [format, "json"] {
                let name = format!("circle.{c}.arc.{ext}");
                let a = std::fs::read(dir.path().join("run").join(&name)).unwrap();
                let b = std::fs::read(dir.path().join("exported").join(&name)).unwrap();
                assert!(a == b && !a.is_empty(), "{name} differs");
            }
        }
        let sidecar: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join("run/circle.hybrid.arc.json")).unwrap()).unwrap();
        assert_eq!((sidecar["scenario"].as_str(), sidecar["controller"].as_str(), sidecar["seed"].as_u64()), (Some("circle"), Some("hybrid"), Some(1)));
        assert_eq!(sidecar["columns"][0]["unit"], "s");
    }
    let o = Command::new(bin).args(["export", "run/circle.rrd", "--format", "xlsx"]).current_dir(dir.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("csv or parquet"), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A Parquet arc reads back with the parquet crate's own reader: the CSV's columns and rows, the
/// same values, and the sidecar in the file's metadata.
#[test]
fn parquet_arcs_read_back_with_the_csv_values() {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    use rerun::external::arrow::array::{Array as _, Float64Array, Int64Array};
    let dir = tempfile::tempdir().unwrap();
    let (direct, _, _) = both_ways("holonomic", &["t_end=4"], dir.path());
    let arc = &direct[0];
    let path = dir.path().join("arc.parquet");
    std::fs::write(&path, export::encode(arc, Format::Parquet).unwrap()).unwrap();
    let builder = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&path).unwrap()).unwrap();
    let meta = builder.metadata().file_metadata().key_value_metadata().cloned().unwrap_or_default();
    let sidecar = meta.iter().find(|kv| kv.key == "synseek.arc").and_then(|kv| kv.value.clone()).expect("the sidecar in the metadata");
    assert_eq!(serde_json::from_str::<serde_json::Value>(&sidecar).unwrap()["controller"], arc.controller);
    let csv = String::from_utf8(export::encode(arc, Format::Csv).unwrap()).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let mut read = 0;
    for batch in builder.build().unwrap() {
        let batch = batch.unwrap();
        let names: Vec<String> = batch.schema().fields().iter().map(|f| f.name().clone()).collect();
        assert_eq!(names, header);
        let j = batch.column(1).as_any().downcast_ref::<Int64Array>().unwrap();
        for (c, name) in header.iter().enumerate().skip(2) {
            let values = batch.column(c).as_any().downcast_ref::<Float64Array>().unwrap();
            for k in 0..batch.num_rows() {
                let expected: f64 = rows[read + k][c].parse().unwrap();
                assert!(values.value(k) == expected || (values.value(k).is_nan() && expected.is_nan()), "{name} row {}", read + k);
            }
        }
        for k in 0..batch.num_rows() {
            assert_eq!(j.value(k).to_string(), rows[read + k][1]);
        }
        read += batch.num_rows();
    }
    assert_eq!(read, rows.len());
}
