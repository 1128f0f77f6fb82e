//! Study files: a base scene plus axes over dotted scene paths, expanded into validated cases.
//!
//! A study file (TOML) looks like this:
//!
//! ```toml
//! description = "The paper's three indenter widths"
//! findings = "What the results show (Markdown, optional): the report's last section."
//! # ...with its numbers as placeholders rendered from the results, e.g.
//! # "B = 0.6 m peaks at {p_peak_mpa[width=0.6]:.2} MPa" (see crate::findings)
//! preset = "paper-b1.0"            # base scene (optional; default: the default scene)
//!
//! [scene]                          # inline changes to the base scene: any scene key
//! run.end_time = 0.3
//!
//! [axes]                           # crossed with each other (cartesian product)
//! indenter.width = [1.0, 0.6, 0.2]
//!
//! [[zip]]                          # axes in one zip group vary together
//! numerics.safety_factor = [0.5, 0.9]
//! bond.penalty_factor = [20.0, 50.0]
//!
//! [[exclude]]                      # combinations left out: a case whose axis values match
//! indenter.width = 0.2             # every key of one table is not run (each key an axis,
//! numerics.safety_factor = 0.9     # each value one of its values)
//!
//! [report]
//! figures = [{ kind = "pressure-time" }, { kind = "pressure-area" }]
//! ```
//!
//! [`StudyDef`] is the raw-to-resolved step: parsing checks the file's own keys, every scene path
//! and every axis value against the scene (unknown keys, wrong types), and [`StudyDef::expand`]
//! gives [`CaseSpec`]s whose scenes are validated. Nothing downstream re-validates.
//!
//! How paths are resolved: the base scene is serialised to a TOML table, each dotted path is set in
//! it, and the table is deserialised back into a [`Scene`] (serde with `deny_unknown_fields`), so
//! every scene field is an axis without a list of names here, including fields the solver adds
//! later. A value that is a table replaces the whole sub-table (that is how tagged enums such as
//! `numerics.damping = { kind = "local", alpha = 0.8 }` are switched).

pub use crate::case_key::{SOLVER_VERSION, canonical, case_hash};
use serde::Deserialize;
use solver::InvalidField;
use solver::Scene;
use std::path::Path;
use toml::{Table, Value};

/// A study file could not be used. Every variant names the file (or origin) and the key.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The file.
        file: String,
        /// Why.
        source: std::io::Error,
    },
    /// TOML syntax, or an unknown key or wrong type among the study file's own keys.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// Where and what (line, column, key, toml's message).
        message: String,
    },
    /// A dotted path that is not a scene field.
    #[error("unknown key `{key}` in study {file}{hint}")]
    UnknownKey {
        /// The dotted path as written.
        key: String,
        /// The file.
        file: String,
        /// What the scene expected there, if known (`: expected one of ...`).
        hint: String,
    },
    /// A value of the wrong type for its scene field.
    #[error("study {file}: `{key}` = {value}: {message}")]
    Type {
        /// The dotted path.
        key: String,
        /// The offending value (TOML).
        value: String,
        /// The file.
        file: String,
        /// What was expected (serde's message, e.g. `invalid type: string "ten", expected f64`).
        message: String,
    },
    /// An axis with an empty list of values.
    #[error("study {file}: axis `{key}` has no values")]
    EmptyAxis {
        /// The axis.
        key: String,
        /// The file.
        file: String,
    },
    /// An axis whose value is not an array.
    #[error("study {file}: axis `{key}` must be an array of values, found {found}")]
    NotAnArray {
        /// The axis.
        key: String,
        /// The file.
        file: String,
        /// What was there.
        found: String,
    },
    /// An `[[exclude]]` table that names something other than an axis value, or that leaves
    /// no case.
    #[error("study {file}: exclude table {table}: {message}")]
    Exclude {
        /// 1-based index of the `[[exclude]]` table.
        table: usize,
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// A zip group whose axes have different lengths.
    #[error("study {file}: zip group {group} has axes of different lengths: {lengths}")]
    ZipLength {
        /// 1-based index of the `[[zip]]` group.
        group: usize,
        /// The file.
        file: String,
        /// `key: n` for each axis.
        lengths: String,
    },
    /// The same path twice among the axes, or an override of an axis.
    #[error("study {file}: `{key}` {what}")]
    Duplicate {
        /// The path.
        key: String,
        /// The file.
        file: String,
        /// How it was duplicated.
        what: &'static str,
    },
    /// An unknown preset.
    #[error("study {file}: unknown preset `{preset}`: expected one of {expected}")]
    UnknownPreset {
        /// The preset asked for.
        preset: String,
        /// The file.
        file: String,
        /// The presets there are.
        expected: String,
    },
    /// A case whose scene fails validation (a value out of range, NaN).
    #[error("study {file}: case `{case}`: {source}")]
    Invalid {
        /// The file.
        file: String,
        /// The case id.
        case: String,
        /// The field.
        source: InvalidField,
    },
    /// A findings placeholder that cannot be rendered (bad syntax, an unknown column or value).
    #[error("{file}: {source}")]
    Findings {
        /// The file.
        file: String,
        /// The study and the placeholder.
        source: FindingsError,
    },
    /// A report figure that names something the study does not have.
    #[error("study {file}: report figure `{figure}`: {message}")]
    Figure {
        /// The file.
        file: String,
        /// The figure kind.
        figure: &'static str,
        /// What is wrong.
        message: String,
    },
}

pub use crate::report_spec::{Figure, ReportSpec};

/// A placeholder in a study's findings could not be rendered. It is the findings' error
/// ([`crate::findings`] renders and checks them); it lives here because [`StudyError`] carries it.
#[derive(Debug, thiserror::Error)]
#[error("study `{study}`: findings placeholder `{{{placeholder}}}`: {message}")]
pub struct FindingsError {
    /// The study.
    pub study: String,
    /// The placeholder, without its braces.
    pub placeholder: String,
    /// What is wrong.
    pub message: String,
}

/// The file as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    name: Option<String>,
    description: Option<String>,
    findings: Option<String>,
    preset: Option<String>,
    #[serde(default)]
    scene: Table,
    #[serde(default)]
    axes: Table,
    #[serde(default)]
    zip: Vec<Table>,
    #[serde(default)]
    exclude: Vec<Table>,
    #[serde(default)]
    failures_expected: bool,
    #[serde(default)]
    report: Option<ReportSpec>,
}

/// One axis: a dotted scene path and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Dotted scene path, e.g. `indenter.width`.
    pub key: String,
    /// Its values, in the order written.
    pub values: Vec<Value>,
}

/// A parsed and checked study: base scene, axes, report. [`StudyDef::expand`] gives its cases.
#[derive(Clone, Debug)]
pub struct StudyDef {
    /// Name (the file stem or the built-in's name); names the output folders.
    pub name: String,
    /// What the study covers.
    pub description: String,
    /// What its results show, in Markdown (the report's closing section; optional).
    pub findings: String,
    /// Where it came from (a path, or `built-in study NAME`), for messages.
    pub origin: String,
    /// The base preset, if any.
    pub preset: Option<String>,
    /// The base scene (preset + inline changes + overrides).
    pub base: Scene,
    /// The study's inline `[scene]` keys, as `key = value` lines.
    pub scene_keys: Vec<String>,
    base_table: Table,
    /// Dimensions of the grid, slowest first: a single axis, or the axes of one zip group.
    pub dims: Vec<Vec<Axis>>,
    /// Combinations left out of the grid (`[[exclude]]`): a case whose axis values match every
    /// `(key, value)` of one entry is not run.
    pub exclude: Vec<Vec<(String, Value)>>,
    /// Diverged cases are the point of the study (e.g. `stability`): they do not make the exit
    /// code 1.
    pub failures_expected: bool,
    /// Base-scene overrides applied after parsing (`--set`), as `key = value` lines.
    pub overrides: Vec<String>,
    /// The report's figures.
    pub report: ReportSpec,
}

/// One resolved case of a study.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSpec {
    /// Position in the expansion (the row order of the results table).
    pub index: usize,
    /// Stable, filename-safe id built from the varying axes (`width-0.6`).
    pub id: String,
    /// Content hash ([`case_hash`]): 16 hex digits of FNV-1a over the canonical scene and
    /// [`SOLVER_VERSION`]; the cache key of its [`crate::case_dir::CaseDir`].
    pub hash: String,
    /// The validated scene.
    pub scene: Scene,
    /// The value of every axis for this case, in axis order.
    pub params: Vec<(String, Value)>,
}

impl StudyDef {
    /// Reads a study file; its stem is the default name.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| StudyError::Read {
            file: file.clone(),
            source,
        })?;
        let stem = path
            .file_stem()
            .map_or("study".into(), |s| s.to_string_lossy().into_owned());
        Self::parse(&text, &file, &stem)
    }

    /// Parses study TOML and checks it against the scene and itself: keys, types, axes,
    /// exclusions and the axes the report's figures name. `origin` names it in errors;
    /// `default_name` is used when the file has no `name`.
    ///
    /// The findings' placeholders name results columns and figure values, which belong to
    /// higher layers: [`crate::findings::checked`] checks them, and every command that reads a
    /// study calls it before anything runs.
    pub fn parse(text: &str, origin: &str, default_name: &str) -> Result<Self, StudyError> {
        let file = origin.to_string();
        let raw: RawStudy = toml::from_str(text).map_err(|e| StudyError::Parse {
            file: file.clone(),
            message: located(text, &e),
        })?;
        let base = match &raw.preset {
            None => Scene::default(),
            Some(p) => match crate::presets::preset(p) {
                Ok(Some(scene)) => scene,
                Ok(None) => {
                    return Err(StudyError::UnknownPreset {
                        preset: p.clone(),
                        file: file.clone(),
                        expected: crate::presets::PRESETS.join(", "),
                    });
                }
                Err(e) => {
                    return Err(StudyError::Parse {
                        file: file.clone(),
                        message: format!("preset `{p}`: {e}"),
                    });
                }
            },
        };
        let mut base_table = Table::try_from(&base).map_err(|e| StudyError::Parse {
            file: file.clone(),
            message: format!("cannot serialise the base scene: {e}"),
        })?;
        let mut leaves = Vec::new();
        flatten_leaves(&raw.scene, "", &mut leaves);
        let scene_keys = leaves.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        for (key, value) in leaves {
            set_checked(&mut base_table, &key, value, &format!("scene.{key}"), &file)?;
        }
        let base = to_scene(&base_table).map_err(|e| StudyError::Parse {
            file: file.clone(),
            message: e.message().to_string(),
        })?;

        let mut dims = Vec::new();
        for axis in flatten_axes(&raw.axes, "", &file)? {
            dims.push(vec![axis]);
        }
        for (g, group) in raw.zip.iter().enumerate() {
            let axes = flatten_axes(group, "", &file)?;
            if axes.is_empty() {
                continue;
            }
            let n = axes[0].values.len();
            if axes.iter().any(|a| a.values.len() != n) {
                return Err(StudyError::ZipLength {
                    group: g + 1,
                    file,
                    lengths: axes
                        .iter()
                        .map(|a| format!("`{}`: {}", a.key, a.values.len()))
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            }
            dims.push(axes);
        }
        let mut seen = std::collections::HashSet::new();
        for axis in dims.iter().flatten() {
            if !seen.insert(axis.key.as_str()) {
                return Err(StudyError::Duplicate {
                    key: axis.key.clone(),
                    file,
                    what: "is given twice among the axes",
                });
            }
            for v in &axis.values {
                let mut t = base_table.clone();
                set_checked(&mut t, &axis.key, v.clone(), &axis.key, &file)?;
            }
        }
        let mut exclude = Vec::new();
        for (t, table) in raw.exclude.iter().enumerate() {
            let bad = |message: String| StudyError::Exclude {
                table: t + 1,
                file: file.clone(),
                message,
            };
            let mut pairs = Vec::new();
            flatten_leaves(table, "", &mut pairs);
            if pairs.is_empty() {
                return Err(bad("names no axis".into()));
            }
            for (key, value) in &pairs {
                let axis = dims
                    .iter()
                    .flatten()
                    .find(|a| a.key == *key)
                    .ok_or_else(|| bad(format!("`{key}` is not an axis of the study")))?;
                if !axis.values.iter().any(|v| same_value(v, value)) {
                    return Err(bad(format!(
                        "`{key} = {value}` is not one of the axis's values"
                    )));
                }
            }
            exclude.push(pairs);
        }
        let report = raw.report.unwrap_or_else(|| ReportSpec {
            figures: vec![Figure::PressureTime],
        });
        let study = Self {
            name: raw.name.unwrap_or_else(|| default_name.to_string()),
            description: raw.description.unwrap_or_default(),
            findings: raw.findings.unwrap_or_default(),
            origin: file,
            preset: raw.preset,
            base,
            scene_keys,
            base_table,
            dims,
            exclude,
            failures_expected: raw.failures_expected,
            overrides: Vec::new(),
            report,
        };
        study.check_figures()?;
        Ok(study)
    }

    /// Every report figure names axes the study has ([`Figure::check`]).
    fn check_figures(&self) -> Result<(), StudyError> {
        for fig in &self.report.figures {
            fig.check(|key| self.axis(key).is_some())
                .map_err(|message| StudyError::Figure {
                    file: self.origin.clone(),
                    figure: fig.kind(),
                    message,
                })?;
        }
        Ok(())
    }

    /// Changes the base scene (`--set key=value`); an axis cannot be overridden.
    pub fn set(&mut self, key: &str, value: Value) -> Result<(), StudyError> {
        if self.axis(key).is_some() {
            return Err(StudyError::Duplicate {
                key: key.to_string(),
                file: self.origin.clone(),
                what: "is an axis of this study; --set changes the base scene only",
            });
        }
        let mut t = self.base_table.clone();
        let line = format!("{key} = {value}");
        set_checked(&mut t, key, value, key, &self.origin)?;
        for axis in self.dims.iter().flatten() {
            for v in &axis.values {
                let mut c = t.clone();
                set_checked(&mut c, &axis.key, v.clone(), &axis.key, &self.origin)?;
            }
        }
        self.base = to_scene(&t).map_err(|e| StudyError::Parse {
            file: self.origin.clone(),
            message: e.message().to_string(),
        })?;
        self.base_table = t;
        self.overrides.push(line);
        Ok(())
    }

    /// The axis with this key.
    pub fn axis(&self, key: &str) -> Option<&Axis> {
        self.axes().find(|a| a.key == key)
    }

    /// All axes, in grid order.
    pub fn axes(&self) -> impl Iterator<Item = &Axis> {
        self.dims.iter().flatten()
    }

    /// Axes with more than one value (they make the case ids).
    pub fn varying_axes(&self) -> Vec<&Axis> {
        self.axes().filter(|a| a.values.len() > 1).collect()
    }

    /// Number of grid points (the product of the dimension lengths): the number of cases, or an
    /// upper bound of it when `[[exclude]]` leaves some out.
    pub fn len(&self) -> usize {
        self.dims.iter().map(|d| d[0].values.len()).product()
    }

    /// True if the grid has no cases (never: an empty axis is an error).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Short names of the varying axes for ids and labels: the shortest dotted suffix that is
    /// unique among them (`indenter.width` → `width`).
    pub fn short_names(&self) -> Vec<(String, String)> {
        let keys: Vec<&str> = self.varying_axes().iter().map(|a| a.key.as_str()).collect();
        keys.iter()
            .map(|k| (k.to_string(), short_name(k, &keys)))
            .collect()
    }

    /// Expands the grid (first dimension slowest) into validated cases with ids and hashes.
    pub fn expand(&self) -> Result<Vec<CaseSpec>, StudyError> {
        let short = self.short_names();
        let mut cases = Vec::with_capacity(self.len());
        let lens: Vec<usize> = self.dims.iter().map(|d| d[0].values.len()).collect();
        for index in 0..self.len() {
            // Mixed-radix digits of `index`, last dimension fastest.
            let mut rem = index;
            let mut digits = vec![0; lens.len()];
            for (d, &n) in lens.iter().enumerate().rev() {
                digits[d] = rem % n;
                rem /= n;
            }
            let mut table = self.base_table.clone();
            let mut params = Vec::new();
            let mut pieces = Vec::new();
            for (dim, &i) in self.dims.iter().zip(&digits) {
                for axis in dim {
                    let v = axis.values[i].clone();
                    if let Some((_, s)) = short.iter().find(|(k, _)| *k == axis.key) {
                        pieces.push(format!("{s}-{}", id_value(&v)));
                    }
                    set_path(&mut table, &axis.key, v.clone()).map_err(|what| {
                        StudyError::UnknownKey {
                            key: axis.key.clone(),
                            file: self.origin.clone(),
                            hint: format!(": {what}"),
                        }
                    })?;
                    params.push((axis.key.clone(), v));
                }
            }
            let id = if pieces.is_empty() {
                "base".to_string()
            } else {
                sanitise(&pieces.join("_"))
            };
            let scene = to_scene(&table).map_err(|e| StudyError::Type {
                key: params
                    .iter()
                    .map(|(k, _)| k.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
                value: format!("(case `{id}`)"),
                file: self.origin.clone(),
                message: e.message().to_string(),
            })?;
            scene.validate().map_err(|source| StudyError::Invalid {
                file: self.origin.clone(),
                case: id.clone(),
                source,
            })?;
            let hash = case_hash(&scene);
            cases.push(CaseSpec {
                index,
                id,
                hash,
                scene,
                params,
            });
        }
        // Excluded combinations go; the rest are numbered in order, so that an index is a
        // position (the manifest's and the results table's).
        if !self.exclude.is_empty() {
            cases.retain(|c| {
                !self.exclude.iter().any(|pairs| {
                    pairs.iter().all(|(k, want)| {
                        c.params
                            .iter()
                            .any(|(key, v)| key == k && same_value(v, want))
                    })
                })
            });
            if cases.is_empty() {
                return Err(StudyError::Exclude {
                    table: self.exclude.len(),
                    file: self.origin.clone(),
                    message: "the exclusions leave no case".into(),
                });
            }
            for (i, c) in cases.iter_mut().enumerate() {
                c.index = i;
            }
        }
        // Distinct values can sanitise to the same id: disambiguate with the hash.
        let mut count = std::collections::HashMap::new();
        for c in &cases {
            *count.entry(c.id.clone()).or_insert(0) += 1;
        }
        for c in &mut cases {
            if count[&c.id] > 1 {
                c.id = format!("{}-{}", c.id, &c.hash[..8]);
            }
        }
        Ok(cases)
    }
}

/// `a` and `b` are the same axis value: equal numbers (an integer and a float alike), or equal
/// values otherwise.
fn same_value(a: &Value, b: &Value) -> bool {
    let num = |v: &Value| match v {
        Value::Integer(i) => Some(*i as f64),
        Value::Float(f) => Some(*f),
        _ => None,
    };
    match (num(a), num(b)) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// A value as it appears in an id: numbers compactly (`1.0`, `0.25`, `1e10`), strings as they
/// are, tables and arrays as their values joined by `-`.
pub fn id_value(v: &Value) -> String {
    match v {
        Value::Integer(i) => i.to_string(),
        Value::Float(f) => format_number(*f),
        Value::String(s) => s.clone(),
        Value::Boolean(b) => b.to_string(),
        Value::Datetime(d) => d.to_string(),
        Value::Array(a) => a.iter().map(id_value).collect::<Vec<_>>().join("-"),
        Value::Table(t) => t.values().map(id_value).collect::<Vec<_>>().join("-"),
    }
}

/// A float in a compact, round-trip form: `1.0`, `0.25`, `1e10`, `2.5e-5`.
pub fn format_number(f: f64) -> String {
    let a = f.abs();
    if !f.is_finite() {
        format!("{f}")
    } else if f.fract() == 0.0 && a < 1e6 {
        format!("{f:.1}")
    } else if !(1e-4..1e6).contains(&a) {
        format!("{f:e}")
    } else {
        format!("{f}")
    }
}

/// Keeps `[A-Za-z0-9._-]`; anything else becomes `-`.
pub fn sanitise(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '-'
            }
        })
        .collect()
}

fn short_name(key: &str, keys: &[&str]) -> String {
    let segs: Vec<&str> = key.split('.').collect();
    for n in 1..=segs.len() {
        let suffix = segs[segs.len() - n..].join(".");
        let clash = keys
            .iter()
            .filter(|k| **k != key)
            .any(|k| k == &suffix || k.ends_with(&format!(".{suffix}")));
        if !clash {
            return suffix;
        }
    }
    key.to_string()
}

/// A toml error with its line, column and the text of that line, when it has a span.
fn located(text: &str, e: &toml::de::Error) -> String {
    let at = e.span().map_or(String::new(), |span| {
        let start = span.start.min(text.len());
        let before = &text[..start];
        let line_no = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let col = start - line_start + 1;
        let line = text[line_start..].lines().next().unwrap_or("").trim();
        format!("line {line_no}, column {col} (`{line}`): ")
    });
    format!("{at}{}", e.message().trim_end())
}

/// Leaves of an inline scene table as dotted paths. A table with a `kind` key (a tagged enum) is
/// one leaf: it replaces the whole sub-table.
fn flatten_leaves(table: &Table, prefix: &str, out: &mut Vec<(String, Value)>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(t) if !t.contains_key("kind") => flatten_leaves(t, &key, out),
            _ => out.push((key, v.clone())),
        }
    }
}

/// Axes of an `[axes]` table or a `[[zip]]` group: every array is an axis, nested tables give the
/// dotted path.
fn flatten_axes(table: &Table, prefix: &str, file: &str) -> Result<Vec<Axis>, StudyError> {
    let mut out = Vec::new();
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Array(a) if a.is_empty() => {
                return Err(StudyError::EmptyAxis {
                    key,
                    file: file.to_string(),
                });
            }
            Value::Array(a) => out.push(Axis {
                key,
                values: a.clone(),
            }),
            Value::Table(t) => out.extend(flatten_axes(t, &key, file)?),
            other => {
                return Err(StudyError::NotAnArray {
                    key,
                    file: file.to_string(),
                    found: format!("{} `{other}`", other.type_str()),
                });
            }
        }
    }
    Ok(out)
}

/// Sets a dotted path, creating missing sections. Fails where a segment is a value, not a section.
fn set_path(table: &mut Table, key: &str, value: Value) -> Result<(), String> {
    let segs: Vec<&str> = key.split('.').collect();
    let mut t = table;
    for (i, seg) in segs[..segs.len() - 1].iter().enumerate() {
        let entry = t
            .entry(seg.to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        t = match entry {
            Value::Table(inner) => inner,
            other => {
                return Err(format!(
                    "`{}` is a {}, not a section",
                    segs[..=i].join("."),
                    other.type_str()
                ));
            }
        };
    }
    if let Some(last) = segs.last() {
        t.insert(last.to_string(), value);
    }
    Ok(())
}

fn to_scene(table: &Table) -> Result<Scene, toml::de::Error> {
    table.clone().try_into()
}

/// Sets `key` to `value` in `table` and checks that the result is still a scene: a path that is
/// not a scene field is [`StudyError::UnknownKey`], a value of the wrong type
/// [`StudyError::Type`]. `shown` is the key as the user wrote it.
fn set_checked(
    table: &mut Table,
    key: &str,
    value: Value,
    shown: &str,
    file: &str,
) -> Result<(), StudyError> {
    let shown_value = value.to_string();
    set_path(table, key, value).map_err(|what| StudyError::UnknownKey {
        key: shown.to_string(),
        file: file.to_string(),
        hint: format!(": {what}"),
    })?;
    match to_scene(table) {
        Ok(_) => Ok(()),
        Err(e) if e.message().starts_with("unknown field") => {
            // serde's deny_unknown_fields: a path segment that is not a field there.
            let msg = e.message().trim_end();
            let hint = msg
                .find("expected")
                .map_or(String::new(), |i| format!(" ({})", &msg[i..]));
            Err(StudyError::UnknownKey {
                key: shown.to_string(),
                file: file.to_string(),
                hint,
            })
        }
        Err(e) => Err(StudyError::Type {
            key: shown.to_string(),
            value: shown_value,
            file: file.to_string(),
            message: e.message().trim_end().to_string(),
        }),
    }
}

/// `scene` with the dotted `key` set to `value` (`indent run --set`), checked as a study's
/// `--set` is: a key that is not a scene field, or a value of the wrong type, is an error naming
/// the key and `origin`.
pub fn override_scene(
    scene: &Scene,
    key: &str,
    value: Value,
    origin: &str,
) -> Result<Scene, StudyError> {
    let mut t = Table::try_from(scene).map_err(|e| StudyError::Parse {
        file: origin.to_string(),
        message: e.to_string(),
    })?;
    set_checked(&mut t, key, value, key, origin)?;
    to_scene(&t).map_err(|e| StudyError::Parse {
        file: origin.to_string(),
        message: e.message().to_string(),
    })
}

/// Parses the value of `--set key=value` as TOML; a bare word is a string.
pub fn parse_override(arg: &str) -> Result<(String, Value), String> {
    let (key, text) = arg
        .split_once('=')
        .ok_or_else(|| format!("`{arg}`: expected KEY=VALUE, e.g. mesh.density=4"))?;
    let key = key.trim().to_string();
    let text = text.trim();
    let value = toml::from_str::<Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| Value::String(text.to_string()));
    Ok((key, value))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_ids_are_compact() {
        assert_eq!(format_number(1.0), "1.0");
        assert_eq!(format_number(0.6), "0.6");
        assert_eq!(format_number(1e10), "1e10");
        assert_eq!(format_number(2.5e-5), "2.5e-5");
        assert_eq!(sanitise("a b/c=d"), "a-b-c-d");
    }

    #[test]
    fn short_names_are_unique_suffixes() {
        let keys = [
            "indenter.width",
            "layer.half_width",
            "contact.skin",
            "foo.skin",
        ];
        assert_eq!(short_name("indenter.width", &keys), "width");
        assert_eq!(short_name("contact.skin", &keys), "contact.skin");
    }
}
