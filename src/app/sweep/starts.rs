//! Where a study's initial states come from (`[start]` of the scenario, `--start`): uniform on the
//! manifold (the Haar measure, by the example's own sampler), uniform in a ball around a point
//! (p*, p#, or any), or the rows of a file. Start i is a pure function of (scenario, seed, i), so
//! that a study split into shards merges back to the same result.
//!
//! The ball is the example's uniform starts within the radius of its centre (rejection), so it is
//! uniform in the ball for the manifold's own measure on every manifold, the user's too; the
//! distance is the ambient one in the coordinates `p0` is written in, as the pull's radius is
//! measured (a chord of 0.2 on S1 is an angle of 2 asin(0.1) = 0.2003 rad).

use std::path::Path;

use crate::error::InputError;
use crate::example::Initial;
use crate::math::uncertainty::Rng;
use crate::simulation::scenario::{Prepared, StartCenter, StartConfig};

/// The most uniform draws a ball may take for one start: a ball that holds fewer than one in a
/// million of the uniform starts is refused (it is too small for rejection, or off the region the
/// example draws from).
pub const MAX_TRIES: usize = 1_000_000;

/// The most rows a file of starts may have (the Monte Carlo's own limit).
pub const MAX_ROWS: usize = super::monte_carlo::MAX_RUNS;

/// A study's start distribution, resolved against its scenario (the ball's centre found, the
/// file read and checked).
#[derive(Debug, Clone, PartialEq)]
pub enum Starts {
    /// Uniform on the manifold, q(0) uniform.
    Uniform,
    /// Uniform in the ball, q(0) uniform.
    Ball {
        /// The centre, as `p0` is written.
        center: Vec<f64>,
        /// The ambient radius.
        radius: f64,
    },
    /// The file's rows, in order (q(0) drawn where a row has none).
    File(Vec<(Initial, Option<usize>)>),
}

impl Starts {
    /// The distribution `config` says for the scenario `base` (absent: uniform). The centre and
    /// every row of a file are checked as starts of the scenario (on the manifold, off the
    /// obstacle, as `p0` is checked) before any run.
    pub fn resolve(base: &Prepared, config: Option<&StartConfig>) -> Result<Starts, InputError> {
        let example = &base.example;
        let p0_len = example.start_of(&example.initial_state()).len();
        match config {
            None | Some(StartConfig::Uniform) => Ok(Starts::Uniform),
            Some(StartConfig::Ball { center, radius }) => {
                if !(radius.is_finite() && *radius > 0.0) {
                    return Err(InputError::new("start.radius", format!("must be a finite number > 0, got {radius}")));
                }
                let center = match center {
                    StartCenter::Named(n) if n == "target" => example.start_of(&example.target_state()),
                    StartCenter::Named(n) if n == "bad" => example.start_of(&example.bad_state()),
                    StartCenter::Named(n) => return Err(InputError::new("start.center", format!("must be \"target\", \"bad\" or a point of {p0_len} numbers, got {n:?}"))),
                    StartCenter::Point(p) => {
                        if p.len() != p0_len || p.iter().any(|x| !x.is_finite()) {
                            return Err(InputError::new("start.center", format!("a point is {p0_len} finite numbers, as p0 is written, got {p:?}")));
                        }
                        check_start(base, "start.center", &Initial { p0: p.clone(), psi0: None }, None)?;
                        p.clone()
                    }
                };
                Ok(Starts::Ball { center, radius: *radius })
            }
            Some(StartConfig::File { path }) => {
                let rows = read_starts(Path::new(path), p0_len)?;
                for (k, (init, q0)) in rows.iter().enumerate() {
                    check_start(base, &format!("{path}: row {}", k + 1), init, *q0)?;
                }
                Ok(Starts::File(rows))
            }
        }
    }

    /// How many starts the distribution has (a file's rows), if it is finite.
    pub fn len(&self) -> Option<usize> {
        match self {
            Starts::File(rows) => Some(rows.len()),
            _ => None,
        }
    }

    /// Start `i` of a study: p(0) (and ψ(0)) and q(0), drawn with `rng` (the start's own).
    pub fn draw(&self, base: &Prepared, i: usize, rng: &mut Rng) -> Result<(Initial, usize), InputError> {
        let example = &base.example;
        let modes = example.modes();
        match self {
            // The uniform draw, then q(0): the order of the study's draws since its first version.
            Starts::Uniform => {
                let init = example.draw_initial(rng);
                Ok((init, 1 + rng.below(modes)))
            }
            Starts::Ball { center, radius } => {
                for _ in 0..MAX_TRIES {
                    let init = example.draw_initial(rng);
                    let d2: f64 = init.p0.iter().zip(center).map(|(a, b)| (a - b) * (a - b)).sum();
                    if d2.sqrt() <= *radius {
                        return Ok((init, 1 + rng.below(modes)));
                    }
                }
                Err(InputError::new(
                    "start.radius",
                    format!(
                        "the ball of radius {radius} around {center:?} holds fewer than 1 in {MAX_TRIES} of the example's uniform starts (start {i}); give a larger radius or a centre inside the region the example draws from"
                    ),
                ))
            }
            Starts::File(rows) => {
                let (init, q0) = rows.get(i).ok_or_else(|| InputError::new("--runs", format!("the file of starts has {} rows, fewer than start {}", rows.len(), i + 1)))?;
                Ok((init.clone(), q0.unwrap_or_else(|| 1 + rng.below(modes))))
            }
        }
    }
}

/// Refuses a start the scenario would refuse as its `p0` (and `q0`).
fn check_start(base: &Prepared, field: &str, init: &Initial, q0: Option<usize>) -> Result<(), InputError> {
    let mut config = base.config.clone();
    config.set_system_vector("p0", &init.p0);
    if let Some(psi0) = &init.psi0 {
        config.set_system_vector("psi0", psi0);
    }
    if let Some(q0) = q0 {
        config.q0 = q0;
    }
    let source = crate::simulation::scenario::Source { config, origin: base.origin.clone(), registry: base.registry.clone(), stop: Default::default() };
    crate::simulation::scenario::prepare(source).map(drop).map_err(|e| InputError::new(field, format!("not a start of the scenario: {e}")))
}

/// The rows of a CSV or Parquet file of starts (by its extension), each `p0` of `p0_len` numbers.
pub fn read_starts(path: &Path, p0_len: usize) -> Result<Vec<(Initial, Option<usize>)>, InputError> {
    let field = path.display().to_string();
    let rows = match path.extension().and_then(|e| e.to_str()) {
        Some("parquet") => read_parquet(path).map_err(|e| InputError::new(&field, format!("cannot read the starts: {e}")))?,
        Some("csv") => read_csv(path).map_err(|e| InputError::new(&field, e))?,
        _ => return Err(InputError::new(&field, "a file of starts ends in .csv or .parquet")),
    };
    if rows.is_empty() || rows.len() > MAX_ROWS {
        return Err(InputError::new(&field, format!("a file of starts has 1 to {MAX_ROWS} rows, got {}", rows.len())));
    }
    for (k, (init, _)) in rows.iter().enumerate() {
        if init.p0.len() != p0_len || init.p0.iter().any(|x| !x.is_finite()) {
            return Err(InputError::new(&field, format!("row {}: p0 is {p0_len} finite numbers for this example, got {:?}", k + 1, init.p0)));
        }
    }
    Ok(rows)
}

/// Numbers separated by spaces (the way synseek's CSV writes `p0`).
fn numbers(text: &str) -> Result<Vec<f64>, String> {
    text.split_whitespace().map(|x| x.parse::<f64>().map_err(|_| format!("{x:?} is not a number"))).collect()
}

/// A CSV file with a header: `p0` (numbers separated by spaces, quoted) or `p0_1`, `p0_2`, ...,
/// and optionally `q0` and `psi0` (or `psi0_1`, ...). Quotes hold no commas here, so a line is
/// split at its commas outside quotes.
fn read_csv(path: &Path) -> Result<Vec<(Initial, Option<usize>)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read the starts: {e}"))?;
    let split = |line: &str| -> Vec<String> {
        let mut cells = vec![String::new()];
        let mut quoted = false;
        for c in line.chars() {
            match c {
                '"' => quoted = !quoted,
                ',' if !quoted => cells.push(String::new()),
                c => cells.last_mut().expect("one cell").push(c),
            }
        }
        cells.into_iter().map(|c| c.trim().to_string()).collect()
    };
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = split(lines.next().ok_or("the file of starts is empty")?);
    let column = |name: &str| header.iter().position(|h| h == name);
    let numbered = |name: &str| -> Vec<usize> { (1..).map_while(|k| column(&format!("{name}_{k}"))).collect() };
    let (p0, p0_parts) = (column("p0"), numbered("p0"));
    let (psi0, psi0_parts) = (column("psi0"), numbered("psi0"));
    let q0 = column("q0");
    if p0.is_none() && p0_parts.is_empty() {
        return Err(format!("the header names no column p0 (or p0_1, p0_2, ...): {header:?}"));
    }
    let vector = |cells: &[String], whole: Option<usize>, parts: &[usize], line: usize| -> Result<Option<Vec<f64>>, String> {
        let cell = |k: usize| cells.get(k).ok_or_else(|| format!("line {line} has {} cells, fewer than the header", cells.len()));
        match whole {
            Some(k) => numbers(cell(k)?).map(Some).map_err(|e| format!("line {line}: {e}")),
            None if parts.is_empty() => Ok(None),
            None => parts.iter().map(|&k| cell(k)?.parse::<f64>().map_err(|_| format!("line {line}: {:?} is not a number", cells[k]))).collect::<Result<Vec<_>, _>>().map(Some),
        }
    };
    lines
        .enumerate()
        .map(|(k, line)| {
            let n = k + 2;
            let cells = split(line);
            let p = vector(&cells, p0, &p0_parts, n)?.expect("a p0 column");
            let psi = vector(&cells, psi0, &psi0_parts, n)?;
            let q = match q0 {
                Some(c) => Some(cells.get(c).and_then(|v| v.parse::<usize>().ok()).ok_or_else(|| format!("line {n}: q0 is a mode 1, 2, ..."))?),
                None => None,
            };
            Ok((Initial { p0: p, psi0: psi }, q))
        })
        .collect()
}

/// A Parquet file with a list column `p0` (as synseek's Monte Carlo export writes it), optional
/// `q0` (integers) and `psi0` (a list).
fn read_parquet(path: &Path) -> anyhow::Result<Vec<(Initial, Option<usize>)>> {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    use rerun::external::arrow;
    use rerun::external::arrow::array::{Array, AsArray};
    let file = std::fs::File::open(path)?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)?.build()?;
    let mut rows = Vec::new();
    for batch in reader {
        let batch = batch?;
        let list = |name: &str| -> anyhow::Result<Option<Vec<Vec<f64>>>> {
            let Some(col) = batch.column_by_name(name) else { return Ok(None) };
            let list = col.as_list_opt::<i32>().ok_or_else(|| anyhow::anyhow!("column {name} is not a list of numbers"))?;
            (0..list.len())
                .map(|k| {
                    let values = list.value(k);
                    let f = values.as_primitive_opt::<arrow::datatypes::Float64Type>().ok_or_else(|| anyhow::anyhow!("column {name} is not a list of Float64"))?;
                    Ok(f.values().to_vec())
                })
                .collect::<anyhow::Result<Vec<_>>>()
                .map(Some)
        };
        let p0 = list("p0")?.ok_or_else(|| anyhow::anyhow!("no list column p0"))?;
        let psi0 = list("psi0")?;
        let q0: Option<Vec<usize>> = match batch.column_by_name("q0") {
            None => None,
            // Unsigned as synseek writes it, or signed as pandas does (no general cast: its
            // kernels for every pair of types are megabytes of the binary).
            Some(col) => match (col.as_primitive_opt::<arrow::datatypes::UInt64Type>(), col.as_primitive_opt::<arrow::datatypes::Int64Type>()) {
                (Some(c), _) => Some(c.values().iter().map(|&v| v as usize).collect()),
                (None, Some(c)) => Some(c.values().iter().map(|&v| usize::try_from(v).map_err(|_| anyhow::anyhow!("q0 {v} is not a mode"))).collect::<anyhow::Result<_>>()?),
                _ => return Err(anyhow::anyhow!("column q0 is not integers")),
            },
        };
        for (k, p) in p0.into_iter().enumerate() {
            rows.push((Initial { p0: p, psi0: psi0.as_ref().map(|v| v[k].clone()) }, q0.as_ref().map(|v| v[k])));
        }
    }
    Ok(rows)
}

/// `--start TEXT` as the scenario override it stands for (`start={kind = "ball", ...}`).
pub fn start_override(text: &str) -> Result<String, InputError> {
    let config = parse_start(text)?;
    let value = toml::Value::try_from(&config).map_err(|e| InputError::new("--start", e.to_string()))?;
    Ok(format!("start={value}"))
}

/// Parses `--start`: `uniform`, `ball:CENTER:RADIUS` (CENTER `target`, `bad`, or numbers separated
/// by commas), or `file:PATH`.
pub fn parse_start(text: &str) -> Result<StartConfig, InputError> {
    let bad = |why: &str| InputError::new("--start", format!("{why}; expected uniform, ball:CENTER:RADIUS (CENTER target, bad or x,y,...) or file:PATH, got {text:?}"));
    if text == "uniform" {
        return Ok(StartConfig::Uniform);
    }
    if let Some(path) = text.strip_prefix("file:") {
        return Ok(StartConfig::File { path: path.to_string() });
    }
    let rest = text.strip_prefix("ball:").ok_or_else(|| bad("unknown distribution"))?;
    let (center, radius) = rest.rsplit_once(':').ok_or_else(|| bad("a ball is ball:CENTER:RADIUS"))?;
    let radius: f64 = radius.trim().parse().map_err(|_| bad("the radius is not a number"))?;
    let center = match center.trim() {
        c @ ("target" | "bad") => StartCenter::Named(c.to_string()),
        c => StartCenter::Point(c.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad("the centre is target, bad, or numbers separated by commas"))?),
    };
    Ok(StartConfig::Ball { center, radius })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::scenario;

    fn circle() -> Prepared {
        scenario::prepare(scenario::load(Some("circle"), None, &[]).unwrap()).unwrap()
    }

    /// Every start of a ball lies in it, and the ball's starts spread over it: on S1 a chord
    /// ball of radius r is the arc of half-angle 2 asin(r/2) (a closed form), and uniform starts
    /// in it have mean angle about the centre 0 and mean |angle| half the arc's.
    #[test]
    fn ball_starts_on_the_circle_are_uniform_on_the_arc_around_the_centre() {
        let base = circle();
        let bad = base.example.start_of(&base.example.bad_state());
        let starts = Starts::resolve(&base, Some(&StartConfig::Ball { center: StartCenter::Named("bad".into()), radius: 0.2 })).unwrap();
        let half = 2.0 * (0.1f64).asin();
        let c = bad[1].atan2(bad[0]);
        let n = 4000;
        let angles: Vec<f64> = (0..n)
            .map(|i| {
                let (init, q0) = starts.draw(&base, i, &mut Rng::new(i as u64)).unwrap();
                assert!((1..=base.example.modes()).contains(&q0));
                let a = init.p0[1].atan2(init.p0[0]) - c;
                (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
            })
            .collect();
        assert!(angles.iter().all(|a| a.abs() <= half + 1e-12), "a start outside the arc");
        let mean = angles.iter().sum::<f64>() / n as f64;
        let mean_abs = angles.iter().map(|a| a.abs()).sum::<f64>() / n as f64;
        // Uniform on [-h, h]: mean 0 and E|a| = h/2, each with standard error h/sqrt(3n) or less;
        // 5 standard errors.
        let se = half / (3.0 * n as f64).sqrt();
        assert!(mean.abs() < 5.0 * se, "mean angle {mean}");
        assert!((mean_abs - half / 2.0).abs() < 5.0 * se, "mean |angle| {mean_abs} vs {}", half / 2.0);
    }

    #[test]
    fn bad_distributions_are_refused_with_the_field_named() {
        let base = circle();
        let ball = |center: StartCenter, radius: f64| Starts::resolve(&base, Some(&StartConfig::Ball { center, radius })).unwrap_err().to_string();
        assert!(ball(StartCenter::Named("bad".into()), 0.0).contains("start.radius"));
        assert!(ball(StartCenter::Named("middle".into()), 0.2).contains("start.center"));
        assert!(ball(StartCenter::Point(vec![1.0, 0.0, 0.0]), 0.2).contains("start.center"));
        // Off the manifold: the scenario refuses it as a p0.
        assert!(ball(StartCenter::Point(vec![2.0, 0.0]), 0.2).contains("start.center"));
        // A ball that holds no uniform start.
        let tiny = Starts::resolve(&base, Some(&StartConfig::Ball { center: StartCenter::Named("bad".into()), radius: 1e-9 })).unwrap();
        assert!(tiny.draw(&base, 0, &mut Rng::new(1)).unwrap_err().to_string().contains("start.radius"));
        for text in ["ball:bad", "ball:bad:x", "ball:1,a:0.2", "gauss"] {
            assert!(parse_start(text).unwrap_err().to_string().contains("--start"), "{text}");
        }
        assert_eq!(parse_start("ball:1,0:0.5").unwrap(), StartConfig::Ball { center: StartCenter::Point(vec![1.0, 0.0]), radius: 0.5 });
        // The override reads back as the distribution it stands for.
        let set = start_override("ball:bad:0.25").unwrap();
        let source = scenario::load(Some("circle"), None, &[set]).unwrap();
        assert_eq!(source.config.start, Some(StartConfig::Ball { center: StartCenter::Named("bad".into()), radius: 0.25 }));
    }

    #[test]
    fn a_csv_of_starts_is_read_and_checked_row_by_row() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("starts.csv");
        std::fs::write(&good, "p0_1,p0_2,q0\n1,0,2\n0,1,1\n").unwrap();
        let base = circle();
        let starts = Starts::resolve(&base, Some(&StartConfig::File { path: good.display().to_string() })).unwrap();
        assert_eq!(starts.len(), Some(2));
        let (init, q0) = starts.draw(&base, 1, &mut Rng::new(0)).unwrap();
        assert_eq!((init.p0, q0), (vec![0.0, 1.0], 1));
        let off = dir.path().join("off.csv");
        std::fs::write(&off, "index,p0\n0,\"1 0\"\n1,\"3 0\"\n").unwrap();
        let e = Starts::resolve(&base, Some(&StartConfig::File { path: off.display().to_string() })).unwrap_err().to_string();
        assert!(e.contains("row 2"), "{e}");
    }

    /// A Monte Carlo's own table, saved as Parquet (as a Python user saves it), gives back its
    /// starts, and a study from it runs those starts in order.
    #[test]
    fn a_monte_carlos_table_as_parquet_is_a_file_of_its_starts() {
        let source = scenario::load(Some("circle"), None, &["controllers=[\"hybrid\"]".into()]).unwrap();
        let mc = crate::app::sweep::monte_carlo::monte_carlo(&source, 5, crate::app::sweep::monte_carlo::Shard::WHOLE, &|| ()).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("starts.parquet");
        std::fs::write(&path, crate::io::export::parquet::encode_batch(&crate::app::sweep::monte_carlo::batch(&mc), Vec::new()).unwrap()).unwrap();
        let rows = read_starts(&path, 2).unwrap();
        assert_eq!(rows.len(), 5);
        for (r, (init, q0)) in mc.runs.iter().zip(&rows) {
            assert_eq!((&init.p0[..], *q0), (&r.p0[..], Some(r.q0)));
        }
        let set = format!("start={{kind = \"file\", path = \"{}\"}}", path.display());
        let again = scenario::load(Some("circle"), None, &["controllers=[\"hybrid\"]".into(), set]).unwrap();
        let replay = crate::app::sweep::monte_carlo::monte_carlo(&again, 5, crate::app::sweep::monte_carlo::Shard::WHOLE, &|| ()).unwrap();
        for (a, b) in mc.runs.iter().zip(&replay.runs) {
            assert_eq!((&a.p0, a.q0), (&b.p0, b.q0));
        }
        let e = crate::app::sweep::monte_carlo::monte_carlo(&again, 6, crate::app::sweep::monte_carlo::Shard::WHOLE, &|| ()).unwrap_err().to_string();
        assert!(e.contains("--runs") && e.contains("5 rows"), "{e}");
    }
}
