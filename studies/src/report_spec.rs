//! What a study file asks of its report: the `[report]` table ([`ReportSpec`]) and its figure
//! entries ([`Figure`]). This is study-file syntax, read and checked with the study
//! ([`crate::study`]); how each figure is drawn is the business of [`crate::figures`], one module
//! per kind.

use serde::{Deserialize, Serialize};

/// What the report shows.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSpec {
    /// Figures, in order (default: pressure–time only).
    #[serde(default)]
    pub figures: Vec<Figure>,
}

/// A figure of the report (one module each).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Figure {
    /// Pressure–time curves of every case (the paper's Fig. 9).
    PressureTime,
    /// Peak pressure against contact area, log–log, with the paper's points and field curves.
    PressureArea,
    /// Mesh convergence: the peak pressure against the fine element size h with the observed order.
    Convergence,
    /// Error against wall time and element-steps, with the Pareto front.
    SpeedAccuracy,
    /// Status of every case over two axes.
    Stability {
        /// Axis along x.
        x: String,
        /// Axis along y.
        y: String,
    },
    /// The peak pressure against one axis, one line per value of another.
    Trend {
        /// Axis along x.
        x: String,
        /// Axis giving one line per value (optional).
        series: Option<String>,
    },
    /// Element maps of each case's last frame: fragments and von Mises stress; with `case`,
    /// every frame of that one case in time order (`frames_<case>.svg`).
    Frames {
        /// The id of the case whose frames are shown in sequence (optional).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        case: Option<String>,
    },
    /// Calibration against the paper's three peaks over one parameter axis: each width's peak
    /// against the parameter, a log-linear fit per width, the parameter that minimises the
    /// squared log errors of all three together, and the sensitivity `d ln p / dx`.
    Calibration {
        /// The calibrated parameter (an axis of the study).
        x: String,
    },
    /// Limit loads: pressure over Prandtl's `c N_c` against penetration, and the plateau
    /// against the fine element size per series, with the observed order.
    LimitLoad,
}

impl Figure {
    /// The kind as written in study files.
    pub fn kind(&self) -> &'static str {
        match self {
            Figure::PressureTime => "pressure-time",
            Figure::PressureArea => "pressure-area",
            Figure::Convergence => "convergence",
            Figure::SpeedAccuracy => "speed-accuracy",
            Figure::Stability { .. } => "stability",
            Figure::Trend { .. } => "trend",
            Figure::Frames { .. } => "frames",
            Figure::Calibration { .. } => "calibration",
            Figure::LimitLoad => "limit-load",
        }
    }

    /// The axes the entry names, each of which must be an axis of the study: both axes of a
    /// `stability` map, the x and series axes of a `trend`, and the calibrated parameter of a
    /// `calibration`, which compares the paper's widths, so the study must vary the indenter
    /// width too.
    pub fn axes(&self) -> Vec<&str> {
        match self {
            Figure::Stability { x, y } => vec![x.as_str(), y.as_str()],
            Figure::Trend { x, series } => {
                let mut axes = vec![x.as_str()];
                axes.extend(series.as_deref());
                axes
            }
            Figure::Calibration { x } => vec![x.as_str(), "indenter.width"],
            Figure::PressureTime
            | Figure::PressureArea
            | Figure::Convergence
            | Figure::SpeedAccuracy
            | Figure::Frames { .. }
            | Figure::LimitLoad => Vec::new(),
        }
    }

    /// Checks the entry against its study, whose axes `is_axis` recognises: every axis it names
    /// ([`Figure::axes`]) exists, and a `frames` entry's `case` is not empty. The message says
    /// what is wrong.
    pub fn check(&self, is_axis: impl Fn(&str) -> bool) -> Result<(), String> {
        if let Figure::Frames { case: Some(id) } = self
            && id.is_empty()
        {
            return Err("`case` names no case (an empty id)".into());
        }
        match self.axes().into_iter().find(|key| !is_axis(key)) {
            Some(key) => Err(format!("`{key}` is not an axis of the study")),
            None => Ok(()),
        }
    }
}
