//! Size-dependent strength: the size–strength curve `s(L)` that scales the peak cohesion, tensile
//! strength and unconfined compressive strength, and the size measure `L` it is evaluated at.
//!
//! The paper holds strength constant for edge lengths `L ≥ L0 = 0.32 m` and raises it
//! exponentially below (its Fig. 2, not given as numbers). The curve is data, so studies can vary
//! it; which size measure a result used is recorded with it, because the paper is ambiguous.

use crate::math::Real;
use crate::validate::{InvalidField, check};
use serde::{Deserialize, Serialize};

/// A size–strength curve: the factor `s(L) ≥ 1` on the peak strengths at size `L` (m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SizeStrength {
    /// No size effect: `s = 1`.
    Constant,
    /// `s = min(exp(rate (l0 − L)), cap)` for `L < l0`, 1 above (the paper's form).
    Exponential {
        /// Size below which strength rises, m (paper: 0.32).
        l0: Real,
        /// Exponential rate, 1/m.
        rate: Real,
        /// Largest factor.
        cap: Real,
    },
    /// `s = min((l0/L)^exponent, cap)` for `L < l0`, 1 above (Hoek–Brown's `d^-0.18`,
    /// Weibull/Bažant-type laws).
    Power {
        /// Size below which strength rises, m.
        l0: Real,
        /// Exponent.
        exponent: Real,
        /// Largest factor.
        cap: Real,
    },
    /// Piecewise log-linear through `[L, s]` points (sorted by L), constant beyond the ends.
    Table {
        /// `[size m, factor]` pairs.
        points: Vec<[Real; 2]>,
    },
}

impl Default for SizeStrength {
    /// The paper's shape (exponential below 0.32 m) at rate 10 /m, no cap in effect
    /// (s(0) = 24.5): the curve of the `paper-b*` presets, with the paper's point check on element
    /// sizes. The project's calibrated model sets its own curve and size measure
    /// (`studies/presets/calibrated.toml`, fitted by the `calibration` study).
    fn default() -> Self {
        SizeStrength::Exponential {
            l0: 0.32,
            rate: 10.0,
            cap: 1000.0,
        }
    }
}

impl SizeStrength {
    /// The factor at size `l` (m).
    pub fn factor(&self, l: Real) -> Real {
        match self {
            SizeStrength::Constant => 1.0,
            SizeStrength::Exponential { l0, rate, cap } => {
                if l >= *l0 {
                    1.0
                } else {
                    (rate * (l0 - l)).exp().min(*cap)
                }
            }
            SizeStrength::Power { l0, exponent, cap } => {
                if l >= *l0 {
                    1.0
                } else {
                    (l0 / l.max(1e-12)).powf(*exponent).min(*cap)
                }
            }
            SizeStrength::Table { points } => {
                let Some(first) = points.first() else {
                    return 1.0;
                };
                let Some(last) = points.last() else {
                    return 1.0;
                };
                if l <= first[0] {
                    return first[1];
                }
                if l >= last[0] {
                    return last[1];
                }
                let k = points.partition_point(|p| p[0] <= l);
                let (a, b) = (points[k - 1], points[k]);
                let t = (l.ln() - a[0].ln()) / (b[0].ln() - a[0].ln());
                (a[1].ln() + t * (b[1].ln() - a[1].ln())).exp()
            }
        }
    }

    /// Checks the curve; the error names the field.
    pub fn validate(&self) -> Result<(), InvalidField> {
        match self {
            SizeStrength::Constant => Ok(()),
            SizeStrength::Exponential { l0, rate, cap } => {
                check("l0", *l0, |v| v > 0.0, "a positive size in m")?;
                check("rate", *rate, |v| v >= 0.0, "a rate >= 0 in 1/m")?;
                check("cap", *cap, |v| v >= 1.0, "a factor >= 1")
            }
            SizeStrength::Power { l0, exponent, cap } => {
                check("l0", *l0, |v| v > 0.0, "a positive size in m")?;
                check("exponent", *exponent, |v| v >= 0.0, "an exponent >= 0")?;
                check("cap", *cap, |v| v >= 1.0, "a factor >= 1")
            }
            SizeStrength::Table { points } => {
                if points.is_empty() {
                    return Err(InvalidField {
                        field: "points".into(),
                        value: 0.0,
                        expected: "at least one [size, factor] point",
                    });
                }
                for w in points.windows(2) {
                    check(
                        "points",
                        w[1][0],
                        |v| v > w[0][0],
                        "sizes strictly increasing",
                    )?;
                }
                for p in points {
                    check("points", p[0], |v| v > 0.0, "positive sizes in m")?;
                    check("points", p[1], |v| v > 0.0, "positive factors")?;
                }
                Ok(())
            }
        }
    }
}

/// What `L` is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SizeMeasure {
    /// `sqrt(A)` of the element itself (default).
    #[default]
    Element,
    /// `sqrt` of the area of the fragment (connected cluster of intact bonds) containing it.
    Fragment,
    /// `sqrt` of the area of the element's averaging neighbourhood (needs
    /// `failure.averaging_length > 0`; see [`crate::fracture::averaging`]): a fixed volume in a
    /// resolved continuum, the element where elements are larger than the averaging length, the
    /// whole piece for a smaller fragment.
    Neighbourhood,
    /// A fixed fraction of the indenter's width, the same for every element: the size of the
    /// loaded volume rather than of a piece of the mesh (the paper's reading of its own result:
    /// "as a result of the smaller volume which undergoes fragmentation, relatively fewer defects
    /// which influence strength are believed to exist in the loaded area"; the nominal contact
    /// size of ice engineering's pressure–area curves): `L = max(contact_fraction ×
    /// indenter.width, failure.averaging_length)`. The floor: the averaged check does not resolve
    /// a loaded volume smaller than its length, and size-effect laws level off at sizes of the
    /// order of the material's length (Bažant's `σ_N = B f_t (1 + D/D0)^-½` tends to a constant
    /// as `D → 0`).
    Contact,
    /// The contact measure for the layer, and a loose piece's own size where that is smaller:
    /// `L = min(max(contact_fraction × indenter.width, failure.averaging_length), √A_f)`, with
    /// `A_f` the area of the element's fragment. The largest fragment (the layer) is far larger
    /// than the loaded size, so it keeps the contact measure; a piece that comes loose takes the
    /// strength of its own size, as the paper's §1 has it ("the strength characteristics of the
    /// fragments can be influenced by their size"), which makes the small pieces of a cascade
    /// stronger than the layer they came from.
    ContactOrFragment,
}

/// The size effect of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SizeEffect {
    /// The curve.
    pub curve: SizeStrength,
    /// The size measure.
    pub measure: SizeMeasure,
    /// `L / B` for the contact measure (unused by the others).
    pub contact_fraction: Real,
    /// The indenter width `B` (m) the contact measure scales: set from the scene's indenter when
    /// the simulation is built, not read from input.
    #[serde(skip)]
    pub contact_width: Real,
}

impl Default for SizeEffect {
    fn default() -> Self {
        Self {
            curve: SizeStrength::default(),
            measure: SizeMeasure::default(),
            contact_fraction: 1.0,
            contact_width: 0.0,
        }
    }
}

impl SizeEffect {
    /// The size the contact measure gives every element, m.
    pub fn contact_size(&self) -> Real {
        self.contact_fraction * self.contact_width
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each curve is 1 at and above its l0 (continuity at l0 for the analytic forms), rises below
    /// it, and is capped; the table interpolates log-linearly through its points exactly.
    #[test]
    fn curves_have_their_shapes() {
        let e = SizeStrength::Exponential {
            l0: 0.32,
            rate: 4.0,
            cap: 3.0,
        };
        assert_eq!(e.factor(0.32), 1.0);
        assert_eq!(e.factor(1.0), 1.0);
        assert!((e.factor(0.22) - (0.4f64).exp()).abs() < 1e-12);
        assert_eq!(e.factor(1e-3), 3.0);
        let p = SizeStrength::Power {
            l0: 1.0,
            exponent: 0.18,
            cap: 10.0,
        };
        assert!((p.factor(0.1) - 10f64.powf(0.18)).abs() < 1e-12);
        let t = SizeStrength::Table {
            points: vec![[0.01, 4.0], [0.1, 2.0], [1.0, 1.0]],
        };
        assert!((t.factor(0.1) - 2.0).abs() < 1e-12);
        assert!((t.factor(0.01f64.sqrt() * 0.1f64.sqrt()) - 8f64.sqrt()).abs() < 1e-12);
        assert_eq!(t.factor(5.0), 1.0);
        assert_eq!(t.factor(0.001), 4.0);
        assert_eq!(SizeStrength::Constant.factor(0.01), 1.0);
    }
}
