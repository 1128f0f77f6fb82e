//! Planning a study without running it: each case's estimated mesh and cost, and the manifest
//! (`<out>/manifest.toml`) that lets `indent case run` compute one case without the study file,
//! on any node that sees the output folder.
//!
//! The manifest lists, for each index, the case id, its content hash (the cache key) and the
//! resolved scene. A case run from it lands in the same folder (`<out>/cases/<id>/`) and cache as
//! the local runner's, so a study computed as a Slurm array is collected by the plain rerun.
//!
//! The stable-step estimate ([`time_step`]) is the harness's own: the solver finds its step by
//! power iteration on the assembled system (`System::time_step`, after `Simulation::new` has
//! meshed the scene), and has no estimate from the scene alone. One home would need a solver
//! function such as `Scene::estimated_time_step(&self) -> Real`, without meshing.

use crate::guard;
use crate::study::{CaseSpec, StudyDef, case_hash};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use solver::Scene;
use std::path::{Path, PathBuf};

/// The manifest's file name in the output folder.
pub const MANIFEST: &str = "manifest.toml";

/// Element-steps per second and core assumed for time estimates of the bonded continuum (squares
/// or bonded triangles): the committed reports measure 1.2e6 to 7.6e6 (`element_steps_per_s`),
/// so this is a cautious middle.
pub const ASSUMED_RATE: f64 = 2.5e6;

/// The same for the conforming continuum (one core, both cores busy with cases, nothing else
/// running; measured 2026-12-23 by `just reports` from a cold cache): `size-effect` measures
/// 9.7e6, 9.8e6 and 9.2e6 for B = 1.0, 0.6 and 0.2 m (the calibrated model: plasticity,
/// averaged checks, contact). The reports before measured about half of it because two studies
/// shared the two cores.
pub const ASSUMED_RATE_CONFORMING: f64 = 9.0e6;

/// The rate [`estimate`] assumes for `scene`'s continuum.
pub fn assumed_rate(scene: &Scene) -> f64 {
    match scene.mesh.continuum {
        solver::Continuum::Conforming => ASSUMED_RATE_CONFORMING,
        solver::Continuum::Bonded => ASSUMED_RATE,
    }
}

/// What a case is expected to cost, from its scene alone (nothing is meshed).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Elements of the initial mesh ([`guard::estimate_elements`]).
    pub elements: u64,
    /// Time steps to the end time (an upper bound: a run may stop early on collapse).
    pub steps: f64,
    /// `elements × steps`.
    pub element_steps: f64,
    /// Core seconds at [`ASSUMED_RATE`].
    pub seconds: f64,
}

/// The stable step the solver will choose, estimated from the scene alone
/// ([`solver::Scene::estimated_time_step`], beside the solver's own estimate).
pub fn time_step(scene: &Scene) -> f64 {
    scene.estimated_time_step()
}

/// The estimate of one scene (its element count unbounded: check [`guard::check_scene`] first).
pub fn estimate(scene: &Scene) -> Estimate {
    let elements = guard::estimate_elements(scene);
    let steps = (scene.run.end_time / time_step(scene).max(1e-300)).ceil();
    let element_steps = elements as f64 * steps;
    Estimate {
        elements,
        steps,
        element_steps,
        seconds: element_steps / assumed_rate(scene),
    }
}

/// One case of a manifest.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ManifestCase {
    /// Position in the expansion (the index `indent case run --index` takes).
    pub index: usize,
    /// The case id (its folder under `<out>/cases/`).
    pub id: String,
    /// The content hash when planned (the cache key).
    pub hash: String,
    /// The estimate when planned.
    pub estimate: Estimate,
    /// The resolved scene.
    pub scene: Scene,
}

/// The resolved case list of a study, written by `--plan` and `--slurm`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The study's name (recorded in each case's `summary.json`).
    pub study: String,
    /// Where the study came from.
    pub origin: String,
    /// The solver the hashes were computed with.
    pub solver_version: String,
    /// Frames in every case (`--frames`).
    pub frames: bool,
    /// Their times, s (`--frames 0.1,0.2`; empty: each scene's own).
    #[serde(default)]
    pub frame_times: Vec<f64>,
    /// A final frame in every case (the report draws frames).
    pub final_frame: bool,
    /// The cases, in expansion order.
    pub cases: Vec<ManifestCase>,
}

/// A manifest could not be used; the message names the file and what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum ManifestError {
    /// The file could not be read or parsed.
    #[error("{file}: {message}")]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        message: String,
    },
    /// An index outside the manifest.
    #[error("{file}: no case with index {index}: the manifest has cases 0 to {last}")]
    Index {
        /// The file.
        file: PathBuf,
        /// The index asked for.
        index: usize,
        /// The last index.
        last: usize,
    },
    /// The scene of a case no longer validates or hashes as planned (the solver changed).
    #[error(
        "{file}: case {index} `{id}`: {message}; plan again with the current build (indent study NAME --plan)"
    )]
    Stale {
        /// The file.
        file: PathBuf,
        /// The index.
        index: usize,
        /// The case id.
        id: String,
        /// What differs.
        message: String,
    },
}

impl Manifest {
    /// The manifest of `cases` of `study`, with the frames every case takes: `frames` (at
    /// `frame_times`, else each scene's own) and a final frame if `final_frame` (the run
    /// options' fields of these names, [`crate::runner::RunOptions`], which sits a layer above).
    pub fn new(
        study: &StudyDef,
        cases: &[CaseSpec],
        frames: bool,
        frame_times: &[f64],
        final_frame: bool,
    ) -> Self {
        Self {
            study: study.name.clone(),
            origin: study.origin.clone(),
            solver_version: crate::case_dir::SOLVER_VERSION.to_string(),
            frames,
            frame_times: frame_times.to_vec(),
            final_frame,
            cases: cases
                .iter()
                .map(|c| ManifestCase {
                    index: c.index,
                    id: c.id.clone(),
                    hash: c.hash.clone(),
                    estimate: estimate(&c.scene),
                    scene: c.scene.clone(),
                })
                .collect(),
        }
    }

    /// Writes it as `<out>/manifest.toml` (atomically); returns the path.
    pub fn write(&self, out: &Path) -> Result<PathBuf> {
        std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
        let path = out.join(MANIFEST);
        let text = toml::to_string(self).context("serialising the manifest")?;
        crate::case_dir::write_atomic(&path, text.as_bytes())?;
        Ok(path)
    }

    /// Reads a manifest file.
    pub fn read(path: &Path) -> Result<Self, ManifestError> {
        let text = std::fs::read_to_string(path).map_err(|e| ManifestError::Read {
            file: path.to_path_buf(),
            message: format!("cannot read: {e}"),
        })?;
        toml::from_str(&text).map_err(|e| ManifestError::Read {
            file: path.to_path_buf(),
            message: e.message().trim_end().to_string(),
        })
    }

    /// The case at `index` as a validated [`CaseSpec`] whose hash is the planned one; `file`
    /// names the manifest in errors.
    pub fn case(&self, index: usize, file: &Path) -> Result<CaseSpec, ManifestError> {
        let c = self
            .cases
            .get(index)
            .filter(|c| c.index == index)
            .or_else(|| self.cases.iter().find(|c| c.index == index))
            .ok_or_else(|| ManifestError::Index {
                file: file.to_path_buf(),
                index,
                last: self.cases.len().saturating_sub(1),
            })?;
        let stale = |message: String| ManifestError::Stale {
            file: file.to_path_buf(),
            index,
            id: c.id.clone(),
            message,
        };
        c.scene.validate().map_err(|e| stale(e.to_string()))?;
        let hash = case_hash(&c.scene);
        if hash != c.hash {
            return Err(stale(format!(
                "hash {} in the manifest, {hash} with this build (solver {})",
                c.hash,
                crate::case_dir::SOLVER_VERSION
            )));
        }
        Ok(CaseSpec {
            index,
            id: c.id.clone(),
            hash,
            scene: c.scene.clone(),
            params: Vec::new(),
        })
    }

    /// The total estimate over all cases.
    pub fn total(&self) -> Estimate {
        self.cases.iter().fold(
            Estimate {
                elements: 0,
                steps: 0.0,
                element_steps: 0.0,
                seconds: 0.0,
            },
            |a, c| Estimate {
                elements: a.elements + c.estimate.elements,
                steps: a.steps + c.estimate.steps,
                element_steps: a.element_steps + c.estimate.element_steps,
                seconds: a.seconds + c.estimate.seconds,
            },
        )
    }
}

/// A duration in s as `1h05m`, `4m10s` or `12s`.
pub fn human_seconds(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The step the solver itself chooses for `scene` (power iteration on the assembled system).
    fn solver_step(scene: &Scene) -> f64 {
        match solver::Simulation::new(scene) {
            Ok(mut sim) => sim.system_mut().time_step(),
            Err(e) => panic!("{e}"),
        }
    }

    /// The time-step estimate is within 10% of the step the solver chooses for the paper's
    /// preset (B = 1 m, squares at density 10, safety 0.8, penalty 50).
    #[test]
    fn time_step_matches_the_solver() {
        let scene = Scene::preset("paper-b1.0").unwrap_or_default();
        let (dt, solver_dt) = (time_step(&scene), solver_step(&scene));
        assert!(
            (dt / solver_dt - 1.0).abs() < 0.1,
            "{dt} against {solver_dt}"
        );
    }

    /// The estimate on jittered mixed cells is within 10% of the step the solver chooses for
    /// them (B = 1 m, mixed cells, jitter 0.2, densities 5, 10 and 20, as in `mesh-peak`).
    #[test]
    fn time_step_matches_the_solver_on_jittered_mixed_cells() {
        for density in [5.0, 10.0, 20.0] {
            let mut scene = Scene::preset("paper-b1.0").unwrap_or_default();
            scene.mesh.cells = solver::Cells::Mixed;
            scene.mesh.jitter = 0.2;
            scene.mesh.density = density;
            let (dt, solver_dt) = (time_step(&scene), solver_step(&scene));
            assert!(
                (dt / solver_dt - 1.0).abs() < 0.1,
                "density {density}: {dt} against {solver_dt}"
            );
        }
    }

    /// The estimate on the conforming continuum (the calibrated cells: mixed, jitter 0.2) is
    /// within 15% of the step the solver chooses, for B = 1.0 and 0.2 m at densities 5 and 10.
    #[test]
    fn time_step_matches_the_solver_on_the_conforming_continuum() {
        for (width, density) in [(1.0, 5.0), (1.0, 10.0), (0.2, 5.0)] {
            let mut scene = Scene::paper(width);
            scene.mesh.cells = solver::Cells::Mixed;
            scene.mesh.jitter = 0.2;
            scene.mesh.continuum = solver::Continuum::Conforming;
            scene.mesh.density = density;
            let (dt, solver_dt) = (time_step(&scene), solver_step(&scene));
            assert!(
                (dt / solver_dt - 1.0).abs() < 0.15,
                "B = {width} m, density {density}: {dt} against {solver_dt}"
            );
        }
    }

    #[test]
    fn durations_read_well() {
        assert_eq!(human_seconds(12.4), "12s");
        assert_eq!(human_seconds(250.0), "4m10s");
        assert_eq!(human_seconds(3900.0), "1h05m");
    }
}
