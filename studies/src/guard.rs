//! Guards against runaway input, checked before anything is meshed or run: a case whose mesh
//! would have too many elements or that would take too many element-steps to its end time, and
//! a study with too many cases.
//!
//! The element estimate ([`estimate_elements`]) counts the quadtree's leaves from the mesh
//! parameters without building the mesh, by the solver's own refinement rule
//! (`solver::mesh::QuadtreeSpec::count_leaves_unbalanced`, the rule `quadtree_layer` builds
//! with): a cell inside the fine zone is counted as its area in fine cells at once, and the count
//! stops as soon as it passes a bound. It leaves out the 2:1 balancing, so it never
//! overestimates: on the paper's 60 m layer balancing adds at most a few per cent, on a small
//! layer with clipped slivers at its far sides up to half again (`estimate_matches_the_mesh`
//! measures both). That is accurate enough for a guard whose limit is a factor 15 above the
//! finest built-in study, and for cost estimates.

use crate::study::{CaseSpec, StudyDef, format_number};
use solver::Scene;

/// Default of `--max-elements`: estimated elements of one case's initial mesh.
///
/// 300 000 elements (density 180 at B = 1 m on the paper's layer) is 27 times the finest mesh of
/// the built-in studies (density 32, 11 262 elements). Measured here: 299 000 elements (density
/// 179) take 15 s to set up and 500 MB, so the limit fits any laptop or node. The stable step
/// shrinks with the element size, so such a case already runs for days (about 1e12
/// element-steps to 0.3 s); a larger one is a typing error far more often than an intent.
pub const DEFAULT_MAX_ELEMENTS: u64 = 300_000;

/// Default of `--max-element-steps`: estimated element-steps of one case to its end time
/// (the elements times the steps to the end time at [`solver::Scene::estimated_time_step`]: an
/// upper bound, since a run may stop early).
///
/// 1e12 element-steps is about 31 hours of one core at the conforming continuum's 9e6
/// element-steps/s, over 200 times the costliest case of the built-in studies (`mesh-peak` at
/// density 20, 4.6e9 estimated); a case past it is an end time or a mesh typed wrong far more
/// often than an intent (`--end-time 1e300` would otherwise run for ever).
pub const DEFAULT_MAX_ELEMENT_STEPS: f64 = 1e12;

/// Default of `--max-cases`: cases in one study.
///
/// 5 000 cases covers a four-parameter calibration of eight values each (4 096) or a mesh study
/// over densities, widths and curves many times over; expanding and validating them takes about
/// a second. At minutes per case it is already a cluster job of days; a million cases (six axes
/// of ten values) is a mistake.
pub const DEFAULT_MAX_CASES: u64 = 5_000;

/// The limits of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest estimated element count of one case (see [`estimate_elements`]).
    pub max_elements: u64,
    /// Largest number of cases of one study.
    pub max_cases: u64,
    /// Largest estimated element-steps of one case to its end time.
    pub max_element_steps: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_elements: DEFAULT_MAX_ELEMENTS,
            max_cases: DEFAULT_MAX_CASES,
            max_element_steps: DEFAULT_MAX_ELEMENT_STEPS,
        }
    }
}

/// Input refused by a guard. The message is one line naming the key, the estimate and the flag
/// that raises the limit.
#[derive(Debug, thiserror::Error)]
pub enum GuardError {
    /// A case's mesh would be too large.
    #[error(
        "{origin}: `mesh.density` = {density} ({scene}) gives {estimate} elements (estimated from the mesh parameters), over the limit of {limit}; raise it with --max-elements"
    )]
    Elements {
        /// The file, study case or scene it came from.
        origin: String,
        /// The mesh density (compact form: `1e7`).
        density: String,
        /// The other sizes the count depends on (`indenter.width = 1.0 m, layer 60.0 m × 60.0 m`).
        scene: String,
        /// The estimate (`more than N` when the count stopped at its bound, ten times the
        /// limit).
        estimate: String,
        /// The limit.
        limit: u64,
    },
    /// A case that would run for too long.
    #[error("{origin}: {estimate}, over the limit of {limit}; raise it with --max-element-steps")]
    Steps {
        /// The file, study case or scene it came from.
        origin: String,
        /// `` `run.end_time` = T s at an estimated step of dt s on N elements gives E
        /// element-steps ``.
        estimate: String,
        /// The limit (compact form).
        limit: String,
    },
    /// A study with too many cases.
    #[error(
        "study {origin}: the axes {axes} give {cases} cases, more than the limit of {limit}; raise it with --max-cases"
    )]
    Cases {
        /// The study file.
        origin: String,
        /// `key (n) × key (n) ...`.
        axes: String,
        /// The number of cases.
        cases: u128,
        /// The limit.
        limit: u64,
    },
}

/// Estimated elements of the scene's initial mesh, counted up to `bound`: `Ok(n)` with `n` the
/// estimate, or `Err(bound)` as soon as the count passes `bound` (the estimate is larger).
pub fn estimate_elements_bounded(scene: &Scene, bound: u64) -> Result<u64, u64> {
    // Triangulated cells make at least `per_cell` elements each (pentagons one more).
    let per_cell = scene.mesh.cells.per_cell();
    let cells = count_cells(scene, (bound / per_cell).saturating_add(1)).map_err(|_| bound)?;
    let elements = cells.saturating_mul(per_cell);
    if elements > bound {
        Err(bound)
    } else {
        Ok(elements)
    }
}

/// Quadtree cells of the scene's mesh, counted up to `bound` by the solver's own rule.
fn count_cells(scene: &Scene, bound: u64) -> Result<u64, u64> {
    scene.quadtree().count_leaves_unbalanced(bound)
}

/// [`estimate_elements_bounded`] without a bound (it may take long for a huge mesh: prefer the
/// bounded form for input checks).
pub fn estimate_elements(scene: &Scene) -> u64 {
    estimate_elements_bounded(scene, u64::MAX).unwrap_or(u64::MAX)
}

/// Refuses a scene whose estimated mesh exceeds `limits.max_elements`, or whose estimated
/// element-steps exceed `limits.max_element_steps`; `origin` names it; returns the estimated
/// elements. The count goes on to ten times the limit (tens of milliseconds at most) so that the
/// message can say how far over it is.
pub fn check_scene(scene: &Scene, origin: &str, limits: &Limits) -> Result<u64, GuardError> {
    let estimate = match estimate_elements_bounded(scene, limits.max_elements.saturating_mul(10)) {
        Ok(n) if n <= limits.max_elements => return check_steps(scene, origin, limits, n),
        Ok(n) => n.to_string(),
        Err(bound) => format!("more than {bound}"),
    };
    Err(GuardError::Elements {
        origin: origin.to_string(),
        density: format_number(scene.mesh.density),
        scene: format!(
            "indenter.width = {} m, layer {} m × {} m",
            format_number(scene.indenter.width),
            format_number(scene.layer.half_width),
            format_number(scene.layer.thickness)
        ),
        estimate,
        limit: limits.max_elements,
    })
}

/// Refuses a scene of `elements` elements whose estimated element-steps to its end time exceed
/// `limits.max_element_steps`; returns `elements` otherwise.
fn check_steps(
    scene: &Scene,
    origin: &str,
    limits: &Limits,
    elements: u64,
) -> Result<u64, GuardError> {
    let dt = scene.estimated_time_step();
    let steps = (scene.run.end_time / dt.max(1e-300)).ceil();
    let estimate = elements as f64 * steps;
    if estimate.is_finite() && estimate <= limits.max_element_steps {
        return Ok(elements);
    }
    Err(GuardError::Steps {
        origin: origin.to_string(),
        estimate: format!(
            "`run.end_time` = {} s at an estimated step of {dt:.2e} s on {elements} elements gives {estimate:.1e} element-steps",
            format_number(scene.run.end_time)
        ),
        limit: format!("{:.0e}", limits.max_element_steps),
    })
}

/// Refuses a study whose grid has more than `limits.max_cases` cases, before it is expanded.
pub fn check_study(study: &StudyDef, limits: &Limits) -> Result<(), GuardError> {
    let cases: u128 = study
        .dims
        .iter()
        .map(|d| d[0].values.len() as u128)
        .product();
    if cases > u128::from(limits.max_cases) {
        let axes = study
            .dims
            .iter()
            .map(|d| {
                let keys: Vec<&str> = d.iter().map(|a| a.key.as_str()).collect();
                format!("{} ({})", keys.join(" + "), d[0].values.len())
            })
            .collect::<Vec<_>>()
            .join(" × ");
        return Err(GuardError::Cases {
            origin: study.origin.clone(),
            axes,
            cases,
            limit: limits.max_cases,
        });
    }
    Ok(())
}

/// Checks every case of a study against the element limit; returns each case's estimate.
pub fn check_cases(
    study: &StudyDef,
    cases: &[CaseSpec],
    limits: &Limits,
) -> Result<Vec<u64>, GuardError> {
    cases
        .iter()
        .map(|c| {
            check_scene(
                &c.scene,
                &format!("study {}: case `{}`", study.origin, c.id),
                limits,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The estimate leaves out the 2:1 balancing only, so it never exceeds the element count of
    /// the mesh the solver builds. On squares (one element a cell) on the paper's 60 m layer it is
    /// within 2% of it at several densities and widths (measured: exact at density 3, 7.5 and 32,
    /// 1.4% low at density 10), with and without extra levels at the indenter's edge (1 to 3); on
    /// a small layer whose clipped slivers at the far sides force balancing it is within a factor
    /// 1.5 (measured: 531 against 762). On the default mixed cells (4 triangles a square, 5 a
    /// pentagon) it is at most the fanned mesh's count and within 10% of it.
    #[test]
    fn estimate_matches_the_mesh() {
        let mut scenes = Vec::new();
        for (width, density) in [
            (1.0, 3.0),
            (1.0, 10.0),
            (0.2, 10.0),
            (0.6, 7.5),
            (1.0, 32.0),
        ] {
            let mut s = Scene::default().bonded_squares();
            s.indenter.width = width;
            s.mesh.density = density;
            scenes.push(s);
        }
        // Extra levels at the indenter's edge.
        for (density, levels) in [(4.0, 1), (8.0, 2), (10.0, 3)] {
            let mut s = Scene::default().bonded_squares();
            s.mesh.density = density;
            s.mesh.corner_levels = levels;
            scenes.push(s);
        }
        let paper = scenes.len();
        let mut small = Scene::default().bonded_squares();
        small.layer.thickness = 15.0;
        small.layer.half_width = 13.3;
        small.mesh.density = 3.7;
        scenes.push(small);
        for (k, s) in scenes.into_iter().enumerate() {
            let cells = solver::mesh::quadtree_layer(&s.quadtree());
            let real = cells.len() as f64;
            let est = estimate_elements(&s) as f64;
            let tolerance = if k < paper { 0.98 } else { 1.0 / 1.5 };
            assert!(
                est <= real && est >= tolerance * real,
                "width {} density {}: estimate {est}, mesh {real}",
                s.indenter.width,
                s.mesh.density
            );
            if k < paper {
                let mut mixed = s.clone();
                mixed.mesh = Scene::default().mesh;
                mixed.mesh.density = s.mesh.density;
                mixed.mesh.corner_levels = s.mesh.corner_levels;
                let fanned = cells.fanned().len() as f64;
                let est = estimate_elements(&mixed) as f64;
                assert!(
                    est <= fanned && est >= 0.9 * fanned,
                    "mixed, width {} density {}: estimate {est}, mesh {fanned}",
                    s.indenter.width,
                    s.mesh.density
                );
            }
        }
    }

    /// A runaway density stops at the bound at once instead of counting 1e15 cells.
    #[test]
    fn huge_density_stops_at_the_bound() {
        let mut s = Scene::default();
        s.mesh.density = 1e7;
        assert_eq!(estimate_elements_bounded(&s, 1000), Err(1000));
        s.mesh.density = 1e300;
        assert_eq!(estimate_elements_bounded(&s, 1000), Err(1000));
    }
}
