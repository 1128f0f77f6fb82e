//! One indentation case end to end: the scene's mesh, supports, indenter and contact, stepped until
//! a stop rule fires.

use crate::bond::BondState;
use crate::boundary::Support;
use crate::fracture::{fragment_sizes, fragments};
use crate::indenter::Indenter;
use crate::math::{Real, Vec2};
use crate::mesh::quadtree_layer;
use crate::observer::{Frame, HistoryRow, Observer};
use crate::scene::{Cells, Continuum, FarSide, Scene};
use crate::status::{Halt, Status};
use crate::strength::SizeEffect;
use crate::system::System;
use crate::validate::InvalidField;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// The peak of the average contact pressure.
///
/// The pressure is averaged over each output interval before the peak is taken (and before the
/// collapse rule looks at it): the instantaneous force of an explicit contact model rings at the
/// contact frequency and jumps when bonds break, and a peak of single steps measures that noise.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Peak average contact pressure (mean over an output interval), Pa.
    pub pressure: Real,
    /// Time of the peak (end of its interval), s.
    pub time: Real,
    /// Penetration at the peak, m.
    pub penetration: Real,
    /// Largest single-step pressure, Pa.
    pub instant_pressure: Real,
}

/// Work counters and wall time per stage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Counters {
    /// Steps taken.
    pub steps: u64,
    /// Elements at the start.
    pub elements_start: usize,
    /// Elements at the end.
    pub elements_end: usize,
    /// Bonds at the start.
    pub bonds: usize,
    /// Time step, s.
    pub dt: Real,
    /// Wall time of the whole run, s.
    pub wall_seconds: Real,
    /// Wall time in bond forces, s.
    pub bonds_seconds: Real,
    /// Wall time in contact (broad and narrow phase), s.
    pub contact_seconds: Real,
    /// Wall time in broad-phase rebuilds, s.
    pub broad_seconds: Real,
    /// Wall time in element stresses and integration, s.
    pub elements_seconds: Real,
    /// Broad-phase rebuilds.
    pub broad_rebuilds: u64,
    /// Element-steps per second of wall time.
    pub element_steps_per_second: Real,
}

/// The result of one case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// How the run ended.
    pub status: Status,
    /// Why it stopped early, if it did (human-readable).
    pub reason: Option<String>,
    /// History rows at the output interval.
    pub history: Vec<HistoryRow>,
    /// Peak pressure.
    pub peak: Peak,
    /// Counters and timings.
    pub counters: Counters,
}

/// A running indentation case.
#[derive(Clone, Debug)]
pub struct Simulation {
    scene: Scene,
    system: System,
    surface: Real,
}

impl Simulation {
    /// Builds the case: validates the scene, meshes the half layer, fixes the base, puts the
    /// symmetry roller on x = 0 (and a roller on x = W if the far side is one), and places the indenter on the top surface.
    pub fn new(scene: &Scene) -> Result<Self, InvalidField> {
        scene.validate()?;
        let spec = scene.quadtree();
        let (_, h) = spec.effective_domain();
        let cells = quadtree_layer(&spec);
        // Elements per mixing cell: a fanned polygon makes one triangle per vertex.
        let sizes: Vec<usize> = match scene.mesh.cells {
            Cells::Mixed => cells.polygons.iter().map(Vec::len).collect(),
            Cells::Squares | Cells::Crossed => Vec::new(),
        };
        let mesh = match scene.mesh.cells {
            Cells::Squares => cells,
            Cells::Crossed | Cells::Mixed => cells.fanned_jittered(scene.mesh.jitter),
        };
        let mut system = match scene.mesh.continuum {
            Continuum::Bonded => System::new(&mesh, scene.material, scene.bond, scene.numerics),
            Continuum::Conforming => {
                System::conforming(&mesh, scene.material, scene.bond, scene.numerics).map_err(
                    |e| InvalidField {
                        field: "mesh.continuum".into(),
                        value: e.vertices as Real,
                        expected: "a triangle mesh (mesh.cells = \"crossed\" or \"mixed\")",
                    },
                )?
            }
        };
        if !sizes.is_empty() {
            system.elements_mut().set_cells(&sizes);
        }
        let tol = 1e-9 * h;
        system.support(|e| e.p0.y.abs() < tol && e.p1.y.abs() < tol, Support::Fixed);
        system.support(
            |e| e.p0.x.abs() < tol && e.p1.x.abs() < tol,
            Support::Roller {
                normal: Vec2::new(1.0, 0.0),
            },
        );
        if scene.layer.far_side == FarSide::Roller {
            let (w, _) = spec.effective_domain();
            let tol = 1e-9 * w;
            system.support(
                |e| (e.p0.x - w).abs() < tol && (e.p1.x - w).abs() < tol,
                Support::Roller {
                    normal: Vec2::new(1.0, 0.0),
                },
            );
        }
        let b = 0.5 * scene.indenter.width;
        let indenter = Indenter {
            half_width: b,
            height: scene.indenter.width.max(spec.fine_size() * 4.0),
            bottom: h,
            velocity: scene.indenter.velocity,
            stiffness: scene.indenter.stiffness,
        };
        system.enable_contact(scene.contact, Some(indenter));
        if scene.model.plasticity {
            system.set_plasticity(Some(scene.plastic));
        }
        if scene.model.failure {
            let size_effect = SizeEffect {
                contact_width: scene.indenter.width,
                ..scene.strength.clone()
            };
            system.enable_failure(scene.failure, scene.peak_strengths(), size_effect);
        }
        Ok(Self {
            scene: scene.clone(),
            system,
            surface: h,
        })
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The mechanical system (elements, bonds, contact).
    pub fn system(&self) -> &System {
        &self.system
    }

    /// The mechanical system, mutably (to step it directly, as the benchmarks do).
    pub fn system_mut(&mut self) -> &mut System {
        &mut self.system
    }

    /// Indenter penetration, m.
    pub fn penetration(&self) -> Real {
        self.system
            .indenter()
            .map_or(0.0, |i| self.surface - i.bottom)
    }

    /// The current state as a frame.
    pub fn frame(&self) -> Frame {
        let el = &self.system.elements;
        let n = el.len();
        Frame {
            time: self.system.time(),
            penetration: self.penetration(),
            polygons: (0..n).map(|i| el.current_polygon(i)).collect(),
            fragment: fragments(n, &self.system.bonds).0,
            softened: (0..n).map(|i| el.softened(i)).collect(),
            stress: (0..n)
                .map(|i| {
                    let s = el.global_stress(i);
                    [s.m11, s.m22, s.m12]
                })
                .collect(),
            displacement: (0..n).map(|i| el.c[i] - el.ref_centroid[i]).collect(),
            indenter: self
                .system
                .indenter()
                .map_or_else(Vec::new, |i| i.outline()),
        }
    }

    fn row(&self) -> HistoryRow {
        let sys = &self.system;
        let e = sys.energies();
        let (force, contact_length) = sys.contacts().map_or((0.0, 0.0), |c| {
            (c.indenter().force.y, c.indenter().contact_length)
        });
        let broken = sys
            .bonds
            .state
            .iter()
            .filter(|s| **s != BondState::Intact)
            .count() as u64;
        let splits = sys
            .failure()
            .map_or(0, |f| f.counts.shear_splits + f.counts.tension_splits);
        let (ids, count) = fragments(sys.elements.len(), &sys.bonds);
        let sizes = fragment_sizes(&ids, count, &sys.elements.area);
        HistoryRow {
            time: sys.time(),
            penetration: self.penetration(),
            force,
            pressure: force / (0.5 * self.scene.indenter.width),
            pressure_mean: force / (0.5 * self.scene.indenter.width),
            contact_length,
            bonds_broken: broken,
            splits,
            fragments: count as u64,
            fragment_area_mean: sizes.mean,
            fragment_area_max: sizes.max,
            fragmented_area: sizes.total,
            kinetic: e.kinetic,
            elastic: e.elastic_elements + e.elastic_bonds,
            contact: e.contact,
            external_work: e.external_work,
            damping: e.damping,
            plastic: e.plastic,
            friction: e.friction,
            balance_error: sys.energy_error().0,
        }
    }

    /// Runs to a stop rule, reporting to `observer`. Never panics on a bad numerical state: a
    /// diverged or degenerate run ends with its status.
    ///
    /// Called on a worker of a rayon pool of more than one thread (`rayon::ThreadPool::install`),
    /// the run uses every thread of that pool, which then wait for its work busily (see
    /// `parallel::Team`: give it a pool with a core per thread); called anywhere else, it runs
    /// on the calling thread alone. The results are the same, bit for bit, either way.
    pub fn run(&mut self, observer: &mut impl Observer) -> Outcome {
        let _team = crate::parallel::Team::gather();
        let start = Instant::now();
        let run = self.scene.run.clone();
        let elements_start = self.system.elements.len();
        let dt = self.system.time_step();
        let mut history = Vec::new();
        let mut peak = Peak::default();
        let mut next_output = 0.0;
        let mut frames: Vec<Real> = run.frames.clone();
        frames.sort_by(Real::total_cmp);
        let mut next_frame = 0;
        let mut last_progress = 0.0;
        let (mut status, mut reason) = (Status::Finished, None);
        let mut window = (0.0, 0usize);
        loop {
            let t = self.system.time();
            if next_frame < frames.len() && t >= frames[next_frame] {
                observer.on_frame(&self.frame());
                next_frame += 1;
            }
            if t >= run.end_time || run.end_penetration.is_some_and(|p| self.penetration() >= p) {
                break;
            }
            if let Err(halt) = self.system.step() {
                status = halt.status();
                reason = Some(halt.to_string());
                if let Halt::Degenerate { .. } | Halt::MinimumSize { .. } = halt {
                    // The state is still finite: record where it stopped.
                    history.push(self.row());
                }
                break;
            }
            let row_due = self.system.time() >= next_output;
            let force = self.system.contacts().map_or(0.0, |c| c.indenter().force.y);
            let pressure = force / (0.5 * self.scene.indenter.width);
            peak.instant_pressure = peak.instant_pressure.max(pressure);
            window.0 += pressure;
            window.1 += 1;
            if row_due {
                let mut row = self.row();
                row.pressure_mean = window.0 / window.1.max(1) as Real;
                window = (0.0, 0);
                if row.pressure_mean > peak.pressure {
                    peak.pressure = row.pressure_mean;
                    peak.time = row.time;
                    peak.penetration = row.penetration;
                }
                observer.on_output(&row);
                history.push(row);
                next_output += run.output_interval;
                let progress = (self.system.time() / run.end_time).min(1.0);
                if progress - last_progress >= 0.001 {
                    observer.on_progress(progress);
                    last_progress = progress;
                }
                if run.collapse_fraction > 0.0
                    && peak.pressure > 0.0
                    && row.pressure_mean < run.collapse_fraction * peak.pressure
                {
                    status = Status::Collapsed;
                    reason = Some(format!(
                        "mean pressure {:.3} MPa fell below {} of the peak {:.3} MPa",
                        row.pressure_mean / 1e6,
                        run.collapse_fraction,
                        peak.pressure / 1e6
                    ));
                    break;
                }
            }
        }
        if status == Status::Finished && history.last().is_none_or(|r| r.time < self.system.time())
        {
            history.push(self.row());
        }
        observer.on_progress(1.0);
        let wall = start.elapsed().as_secs_f64();
        let timing = self.system.timings();
        let steps = self.system.steps();
        let (rebuilds, rebuild_time) = self
            .system
            .contacts()
            .map_or((0, Duration::ZERO), |c| c.broad_rebuilds());
        Outcome {
            status,
            reason,
            history,
            peak,
            counters: Counters {
                steps,
                elements_start,
                elements_end: self.system.elements.len(),
                bonds: self.system.bonds.len(),
                dt,
                wall_seconds: wall,
                bonds_seconds: secs(timing.bonds),
                contact_seconds: secs(timing.contact),
                broad_seconds: secs(rebuild_time),
                elements_seconds: secs(timing.elements),
                broad_rebuilds: rebuilds,
                element_steps_per_second: if wall > 0.0 {
                    steps as Real * elements_start as Real / wall
                } else {
                    0.0
                },
            },
        }
    }
}

fn secs(d: Duration) -> Real {
    d.as_secs_f64()
}
