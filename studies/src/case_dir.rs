//! The folder of one case, and the cache: the one place that knows its files and its key.
//!
//! The cache key of a case is [`case_hash`] ([`crate::case_key`]): a hash of its resolved scene
//! ([`canonical`]) and of the solver ([`SOLVER_VERSION`], with a fingerprint of the solver's
//! source).
//!
//! A case folder holds `case.toml` (the resolved scene), `history.csv`, `summary.json` and
//! `frames/`: `frame_T.svg` (fragments coloured), `frame_T_stress.svg` (von Mises stress),
//! `frame_T.vtu` (ParaView) and, for studies, `frame_T.json` (the [`Frame`] itself, read back
//! for report figures). Every file is written atomically (a temporary file, then a rename), and
//! `summary.json` last: it holds the case's content hash, so a case is cached exactly when its
//! `summary.json` exists with the current hash and the frames asked for exist
//! ([`CaseDir::cached`]). A study killed part way therefore loses no finished case.

pub use crate::case_key::{SOLVER_VERSION, canonical, case_hash};
use crate::frames::{self, SvgOptions};
use crate::study::CaseSpec;
use anyhow::{Context, Result};
use polars::prelude::{
    Column, CsvReadOptions, CsvWriter, DataFrame, DataType, SerReader, SerWriter,
};
use serde::{Deserialize, Serialize};
use solver::observer::{Frame, HistoryRow};
use solver::simulation::{Counters, Peak};
use solver::{Outcome, Scene, Status};
use std::path::{Path, PathBuf};

/// Which study case a summary belongs to (absent for `indent run`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseMeta {
    /// The study's name.
    pub study: String,
    /// The case id.
    pub id: String,
    /// The case's content hash (the cache key).
    pub hash: String,
}

/// What `summary.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The study case, if run by a study.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub case: Option<CaseMeta>,
    /// How the run ended.
    pub status: Status,
    /// Why it stopped early.
    pub reason: Option<String>,
    /// Peak average contact pressure.
    pub peak: Peak,
    /// Work and timing counters.
    pub counters: Counters,
    /// The last history row (the state at the end of the run).
    #[serde(default)]
    pub last: HistoryRow,
    /// The solver version that produced it (crate version and source fingerprint).
    pub solver_version: String,
}

impl Summary {
    /// The summary of an outcome, for the study case `case` (if any).
    pub fn of(outcome: &Outcome, case: Option<CaseMeta>) -> Self {
        Self {
            case,
            status: outcome.status,
            reason: outcome.reason.clone(),
            peak: outcome.peak,
            counters: outcome.counters,
            last: outcome.history.last().copied().unwrap_or_default(),
            solver_version: SOLVER_VERSION.to_string(),
        }
    }
}

/// The history as CSV (one header line, full precision), written by polars' CSV writer as
/// `results.csv` is. The columns are the fields of [`HistoryRow`] in declaration order, read
/// through serde, so fields the solver adds appear without a change here: float fields as f64
/// (positional, Rust's shortest round-trip form: `0.0000001`, never `1e-7`), integer fields as
/// integers. A history without rows is the header `time` alone.
pub fn history_csv(rows: &[HistoryRow]) -> Result<String> {
    let tables: Vec<toml::Table> = rows
        .iter()
        .filter_map(|r| toml::Table::try_from(r).ok())
        .collect();
    let mut columns = Vec::new();
    match tables.first() {
        None => columns.push(Column::new("time".into(), Vec::<f64>::new())),
        Some(first) => {
            for key in first.keys() {
                let values: Vec<Option<&toml::Value>> =
                    tables.iter().map(|t| t.get(key.as_str())).collect();
                columns.push(history_column(key, &values));
            }
        }
    }
    let mut df = DataFrame::new_infer_height(columns).context("the history as a table")?;
    let mut csv = Vec::new();
    CsvWriter::new(&mut csv)
        .include_header(true)
        .with_float_scientific(Some(false))
        .finish(&mut df)
        .context("encoding history.csv")?;
    String::from_utf8(csv).context("history.csv as text")
}

/// One history field as a column: f64 if every row has a float there, i64 if every row has an
/// integer, else the values' TOML text (a missing value is a null, an empty field).
fn history_column(key: &str, values: &[Option<&toml::Value>]) -> Column {
    use toml::Value;
    if let Some(v) = values
        .iter()
        .map(|v| match v {
            Some(Value::Float(f)) => Some(*f),
            _ => None,
        })
        .collect::<Option<Vec<f64>>>()
    {
        return Column::new(key.into(), v);
    }
    if let Some(v) = values
        .iter()
        .map(|v| match v {
            Some(Value::Integer(i)) => Some(*i),
            _ => None,
        })
        .collect::<Option<Vec<i64>>>()
    {
        return Column::new(key.into(), v);
    }
    let text: Vec<Option<String>> = values
        .iter()
        .map(|v| match v {
            Some(Value::Float(f)) => Some(format!("{f}")),
            Some(Value::Integer(i)) => Some(i.to_string()),
            Some(v) => Some(v.to_string()),
            None => None,
        })
        .collect();
    Column::new(key.into(), text)
}

/// Writes `contents` to `path` atomically: a temporary file in the same folder, then a rename.
/// The temporary name is unique to this process and call (host, process id, counter), so that
/// two processes writing the same case at once (two nodes over a shared file system) never write
/// into one temporary file: each rename installs a complete file, and the last one wins.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_default();
    let name = path
        .file_name()
        .map_or("file".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(
        "{name}.{}-{}-{n}{TMP_SUFFIX}",
        crate::study::sanitise(host.trim()),
        std::process::id()
    ));
    std::fs::write(&tmp, contents).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming to {}", path.display()))?;
    Ok(())
}

/// The suffix of [`write_atomic`]'s temporary files (a killed writer leaves one behind; it is
/// never read, and a rerun of the case removes it).
pub const TMP_SUFFIX: &str = ".tmp";

/// The folder of one case.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CaseDir {
    path: PathBuf,
}

impl CaseDir {
    /// The case folder at `path` (`indent run --out`).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into() }
    }

    /// The folder of a study case: `out/cases/<id>`.
    pub fn of(out: &Path, spec: &CaseSpec) -> Self {
        Self::new(out.join("cases").join(&spec.id))
    }

    /// Its path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn frames_dir(&self) -> PathBuf {
        self.path.join("frames")
    }

    /// Creates the folder and writes `case.toml`, the resolved scene.
    pub fn write_scene(&self, scene: &Scene) -> Result<()> {
        std::fs::create_dir_all(&self.path)
            .with_context(|| format!("creating {}", self.path.display()))?;
        let resolved = toml::to_string_pretty(scene).context("serialising the scene")?;
        write_atomic(&self.path.join("case.toml"), resolved.as_bytes())
    }

    /// Removes what a rerun rewrites, so that a stale summary or frame cannot survive a rerun
    /// that stops part way.
    /// Temporary files a killed run left are removed too; only those older than a minute, since
    /// a live writer renames its own within milliseconds.
    pub fn clear_results(&self) {
        let _ = std::fs::remove_file(self.path.join("summary.json"));
        let _ = std::fs::remove_dir_all(self.frames_dir());
        if let Ok(rd) = std::fs::read_dir(&self.path) {
            for e in rd.flatten() {
                let stale = e
                    .metadata()
                    .and_then(|m| m.modified())
                    .ok()
                    .and_then(|t| t.elapsed().ok())
                    .is_some_and(|age| age.as_secs() >= 60);
                if stale && e.file_name().to_string_lossy().ends_with(TMP_SUFFIX) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }

    /// Writes one frame as `frames/<stem>.svg` (fragments), `<stem>_stress.svg` (von Mises),
    /// `<stem>.vtu` and, if `json`, `<stem>.json`, zoomed on a few indenter half-widths `b` around
    /// the punch. Returns the files written.
    pub fn write_frame(
        &self,
        frame: &Frame,
        stem: &str,
        b: f64,
        json: bool,
    ) -> Result<Vec<PathBuf>> {
        let dir = self.frames_dir();
        std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
        let top = crate::frames::top(frame);
        let opts = SvgOptions {
            viewport: Some([-6.0 * b, top - 6.0 * b, 6.0 * b, top + 1.0 * b]),
            mirror: true,
            title: Some(format!("t = {:.4} s", frame.time)),
            ..SvgOptions::default()
        };
        let svg = dir.join(format!("{stem}.svg"));
        write_atomic(&svg, frames::svg(frame, &opts).as_bytes())?;
        let stress_opts = SvgOptions {
            colouring: frames::Colouring::StressVonMises,
            ..opts
        };
        let stress = dir.join(format!("{stem}_stress.svg"));
        write_atomic(&stress, frames::svg(frame, &stress_opts).as_bytes())?;
        let vtu = dir.join(format!("{stem}.vtu"));
        write_atomic(&vtu, frames::vtu(frame).as_bytes())?;
        let mut written = vec![svg, stress, vtu];
        if json {
            let path = dir.join(format!("{stem}.json"));
            let text = serde_json::to_string(frame).context("frame as JSON")?;
            write_atomic(&path, text.as_bytes())?;
            written.push(path);
        }
        Ok(written)
    }

    /// Writes `history.csv`.
    pub fn write_history(&self, rows: &[HistoryRow]) -> Result<()> {
        write_atomic(
            &self.path.join("history.csv"),
            history_csv(rows)?.as_bytes(),
        )
    }

    /// Writes `summary.json` (last: its presence marks a finished case).
    pub fn write_summary(&self, summary: &Summary) -> Result<()> {
        let text = serde_json::to_string_pretty(summary).context("summary")?;
        write_atomic(&self.path.join("summary.json"), text.as_bytes())
    }

    /// `summary.json`, if it exists and parses.
    pub fn read_summary(&self) -> Option<Summary> {
        let text = std::fs::read_to_string(self.path.join("summary.json")).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// The cached summary of `spec`, if the folder holds a complete run of it: `summary.json`
    /// with its hash, `history.csv`, a frame for each of `frame_times` the run reached (a run
    /// that stopped before a frame time cannot take it, and a rerun would stop there again), and
    /// the final frame if `final_frame` (unless the case diverged, which takes none).
    pub fn cached(
        &self,
        spec: &CaseSpec,
        frame_times: &[f64],
        final_frame: bool,
    ) -> Option<Summary> {
        let summary = self.read_summary()?;
        if summary.case.as_ref()?.hash != spec.hash || !self.path.join("history.csv").is_file() {
            return None;
        }
        let json = self.frame_files("json");
        let has_final = json
            .iter()
            .any(|p| p.file_stem().is_some_and(|s| s == "frame_final"));
        let timed = json.len() - usize::from(has_final);
        let reached = frame_times
            .iter()
            .filter(|&&t| t < summary.last.time)
            .count();
        let final_missing = final_frame && summary.status != Status::Diverged && !has_final;
        if timed < reached || final_missing {
            return None;
        }
        Some(summary)
    }

    /// `history.csv` as a table with every column as f64 (CSV inference would read a column of
    /// zeros as integers in one case and as floats in another); `None` if there is none. The
    /// types are inferred from every row, not the first hundred: a column can stay at zero
    /// through a long elastic start (the plastic dissipation) and only then turn fractional.
    pub fn read_history(&self) -> Result<Option<DataFrame>> {
        let path = self.path.join("history.csv");
        if !path.is_file() {
            return Ok(None);
        }
        let df = CsvReadOptions::default()
            .with_has_header(true)
            .with_infer_schema_length(None)
            .try_into_reader_with_file_path(Some(path.clone()))
            .and_then(|r| r.finish())
            .with_context(|| format!("reading {}", path.display()))?;
        let cols = df
            .columns()
            .iter()
            .map(|c| c.cast(&DataType::Float64))
            .collect::<Result<Vec<_>, _>>()
            .with_context(|| format!("{}: non-numeric history", path.display()))?;
        Ok(Some(DataFrame::new_infer_height(cols)?))
    }

    /// Frame files with this extension, sorted by name (= by time; `frame_final` last).
    pub fn frame_files(&self, ext: &str) -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = std::fs::read_dir(self.frames_dir())
            .map(|rd| {
                rd.flatten()
                    .map(|e| e.path())
                    .filter(|p| {
                        p.extension().is_some_and(|e| e == ext)
                            && p.file_name()
                                .is_some_and(|n| n.to_string_lossy().starts_with("frame_"))
                    })
                    .collect()
            })
            .unwrap_or_default();
        v.sort();
        v
    }

    /// The last frame taken (from its JSON), if any.
    pub fn last_frame(&self) -> Result<Option<Frame>> {
        match self.frame_files("json").pop() {
            Some(last) => read_frame(&last).map(Some),
            None => Ok(None),
        }
    }

    /// Every frame taken (from their JSON), in time order (`frame_final` last).
    pub fn frames(&self) -> Result<Vec<Frame>> {
        self.frame_files("json")
            .iter()
            .map(|p| read_frame(p))
            .collect()
    }
}

/// A frame from its JSON file.
fn read_frame(path: &Path) -> Result<Frame> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fmt::Write as _;

    /// The history as the earlier hand-written CSV wrote it (through `toml::Table`, floats with
    /// `{}`), kept here to hold [`history_csv`] to the same bytes, so that every `history.csv`
    /// in a cached case folder is what a fresh run writes.
    fn history_csv_by_hand(rows: &[HistoryRow]) -> String {
        let tables: Vec<toml::Table> = rows
            .iter()
            .filter_map(|r| toml::Table::try_from(r).ok())
            .collect();
        let Some(first) = tables.first() else {
            return String::from("time\n");
        };
        let keys: Vec<&String> = first.keys().collect();
        let mut s = keys
            .iter()
            .map(|k| k.as_str())
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        for t in &tables {
            let line: Vec<String> = keys
                .iter()
                .map(|k| match t.get(k.as_str()) {
                    Some(toml::Value::Float(f)) => format!("{f}"),
                    Some(toml::Value::Integer(i)) => i.to_string(),
                    Some(v) => v.to_string(),
                    None => String::new(),
                })
                .collect();
            let _ = writeln!(s, "{}", line.join(","));
        }
        s
    }

    /// polars' CSV writer gives the very bytes of the hand-written one: tiny and huge floats
    /// positional, negative zero, non-finite values, integers; no rows is the header `time`.
    #[test]
    fn history_csv_keeps_the_bytes_of_the_hand_written_csv() {
        let mut rows = Vec::new();
        for (k, v) in [
            0.0,
            -0.0,
            1e-7,
            2.5e-300,
            1e20,
            -123.456,
            0.1 + 0.2,
            f64::NAN,
            f64::INFINITY,
        ]
        .into_iter()
        .enumerate()
        {
            rows.push(HistoryRow {
                time: k as f64 * 1e-4,
                pressure: v,
                plastic: -v / 3.0,
                balance_error: v * 1e-9,
                bonds_broken: k as u64 * 1_000_003,
                splits: k as u64,
                ..HistoryRow::default()
            });
        }
        assert_eq!(history_csv(&rows).unwrap(), history_csv_by_hand(&rows));
        assert_eq!(history_csv(&[]).unwrap(), history_csv_by_hand(&[]));
        assert_eq!(history_csv(&[]).unwrap(), "time\n");
        // And it reads back as the values written.
        let dir = std::env::temp_dir().join(format!("indent-history-rt-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let case = CaseDir::new(&dir);
        case.write_history(&rows).unwrap();
        let df = case.read_history().unwrap().unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let p: Vec<u64> = df
            .column("pressure")
            .unwrap()
            .f64()
            .unwrap()
            .iter()
            .map(|v| v.unwrap().to_bits())
            .collect();
        let want: Vec<u64> = rows.iter().map(|r| r.pressure.to_bits()).collect();
        assert_eq!(p[..7], want[..7]);
        assert!(f64::from_bits(p[7]).is_nan() && f64::from_bits(p[8]) == f64::INFINITY);
    }

    /// A history column that stays at zero for more rows than CSV type inference samples (here
    /// 300 rows, the plastic dissipation of an elastic start) and then turns fractional is read
    /// as f64 with its values (exact: the text is written with full precision).
    #[test]
    fn history_columns_zero_at_first_read_as_floats() {
        let dir = std::env::temp_dir().join(format!("indent-history-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut csv = String::from("time,plastic\n");
        for i in 0..300 {
            let _ = writeln!(csv, "{i},0");
        }
        csv.push_str("300,0.4680912502748422\n");
        std::fs::write(dir.join("history.csv"), csv).unwrap();
        let df = CaseDir::new(&dir).read_history().unwrap().unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        let plastic = df.column("plastic").unwrap().f64().unwrap();
        assert_eq!(plastic.len(), 301);
        assert_eq!(plastic.get(300), Some(0.4680912502748422));
        assert_eq!(plastic.get(0), Some(0.0));
    }
}
