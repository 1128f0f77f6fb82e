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
    /// The paper's shape, calibrated by the `calibration` study: exponential below 0.32 m at rate
    /// 10 /m, no cap in effect (s(0) = 24.5). Of the rates 4, 7, 10 and 13 /m it has the smallest
    /// root-mean-square log error against the paper's three peaks (1.92) among those that run all
    /// three widths to collapse without diverging; the model still falls short of the paper by a
    /// factor 5–7 (see `reports/calibration/summary.md` for why).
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
}

/// The size effect of a scene.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SizeEffect {
    /// The curve.
    pub curve: SizeStrength,
    /// The size measure.
    pub measure: SizeMeasure,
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
