//! The admissibility conditions [(6)](crate::maths#eq-6).

use crate::Alphas;

/// One inequality of [(6)](crate::maths#eq-6). A solution of [(1)](crate::maths#eq-1) is admissible ($0 < t_2 < 1$,
/// $\lambda_2 > 0$, $\varphi_i > 0$) exactly when all five hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AdmissibilityCondition {
    /// $\alpha_{0,0}/\alpha_{0,3} > 0$ (the sign of $\varphi_1$).
    Alpha00OverAlpha03Positive,
    /// $\alpha_{0,0}/\alpha_{1,1} > 0$ (the sign of $\varphi_3$).
    Alpha00OverAlpha11Positive,
    /// $\alpha_{0,4}/\alpha_{0,3} > 0$.
    Alpha04OverAlpha03Positive,
    /// $\alpha_{1,4}/\alpha_{1,1} < 0$.
    Alpha14OverAlpha11Negative,
    /// $\alpha_{0,2}/\alpha_{0,4} < \alpha_{1,2}/\alpha_{1,4}$.
    Alpha02Alpha04BelowAlpha12Alpha14,
}

impl AdmissibilityCondition {
    /// The five conditions in the order of (6).
    pub const ALL: [AdmissibilityCondition; 5] = [
        AdmissibilityCondition::Alpha00OverAlpha03Positive,
        AdmissibilityCondition::Alpha00OverAlpha11Positive,
        AdmissibilityCondition::Alpha04OverAlpha03Positive,
        AdmissibilityCondition::Alpha14OverAlpha11Negative,
        AdmissibilityCondition::Alpha02Alpha04BelowAlpha12Alpha14,
    ];
}

impl std::fmt::Display for AdmissibilityCondition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            AdmissibilityCondition::Alpha00OverAlpha03Positive => "α₀₀/α₀₃ > 0 (φ₁ > 0)",
            AdmissibilityCondition::Alpha00OverAlpha11Positive => "α₀₀/α₁₁ > 0 (φ₃ > 0)",
            AdmissibilityCondition::Alpha04OverAlpha03Positive => "α₀₄/α₀₃ > 0",
            AdmissibilityCondition::Alpha14OverAlpha11Negative => "α₁₄/α₁₁ < 0",
            AdmissibilityCondition::Alpha02Alpha04BelowAlpha12Alpha14 => "α₀₂/α₀₄ < α₁₂/α₁₄",
        })
    }
}

/// The verdict of [(6)](crate::maths#eq-6) on one segment: each condition's margin
/// (positive = holds). For the sign conditions the margin is the ratio itself (negated for
/// the `< 0` one); for the last one it is $\alpha_{1,2}/\alpha_{1,4} - \alpha_{0,2}/\alpha_{0,4}$.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Admissibility {
    /// Margins in the order of [`AdmissibilityCondition::ALL`].
    margins: [f64; 5],
}

impl Admissibility {
    /// Evaluates (6) on the α's of a segment, in the order of
    /// [`AdmissibilityCondition::ALL`] (the four reciprocals are formed once).
    pub fn evaluate(alphas: &Alphas) -> Self {
        let [a00, _a01, a02, a03, a04] = alphas.alpha0;
        let [a11, a12, _a13, a14, _a15] = alphas.alpha1;
        let (i03, i11, i04, i14) = (1.0 / a03, 1.0 / a11, 1.0 / a04, 1.0 / a14);
        Self {
            margins: [
                a00 * i03,
                a00 * i11,
                a04 * i03,
                -(a14 * i11),
                a12 * i14 - a02 * i04,
            ],
        }
    }

    /// The verdict with the given margins, in the order of [`AdmissibilityCondition::ALL`]
    /// (to restore a verdict that was stored, e.g. in a motion file).
    pub fn from_margins(margins: [f64; 5]) -> Self {
        Self { margins }
    }

    /// The margins, in the order of [`AdmissibilityCondition::ALL`].
    pub fn margins(&self) -> [f64; 5] {
        self.margins
    }

    /// The margin of one condition.
    pub fn margin(&self, condition: AdmissibilityCondition) -> f64 {
        // the variants are declared in the order of `ALL`, the order of the margins
        self.margins[condition as usize]
    }

    /// Whether all five conditions hold.
    pub fn is_admissible(&self) -> bool {
        self.margins.iter().all(|m| *m > 0.0)
    }

    /// The conditions that fail, with their margins.
    pub fn failures(&self) -> impl Iterator<Item = (AdmissibilityCondition, f64)> + '_ {
        AdmissibilityCondition::ALL
            .iter()
            .zip(self.margins)
            .filter(|(_, m)| !(*m > 0.0))
            .map(|(c, m)| (*c, m))
    }
}

#[cfg(test)]
mod tests {
    use super::{Admissibility, AdmissibilityCondition};
    use crate::Alphas;

    #[test]
    fn margins_follow_the_conditions_of_6() {
        let a = Alphas {
            alpha0: [1.0, 0.0, 3.0, 4.0, 5.0],
            alpha1: [2.0, 6.0, 0.0, -8.0, 0.0],
            relative: [1.0; 4],
            accurate: false,
        };
        // α₀₀/α₀₃, α₀₀/α₁₁, α₀₄/α₀₃, −α₁₄/α₁₁, α₁₂/α₁₄ − α₀₂/α₀₄
        let want = [0.25, 0.5, 1.25, 4.0, -0.75 - 0.6];
        let verdict = Admissibility::evaluate(&a);
        for (k, c) in AdmissibilityCondition::ALL.into_iter().enumerate() {
            assert_eq!(c as usize, k);
            assert!((verdict.margins[k] - want[k]).abs() <= 1e-15, "{c}");
            assert_eq!(verdict.margin(c), verdict.margins[k]);
        }
        assert!(!verdict.is_admissible());
        let failures: Vec<_> = verdict.failures().collect();
        assert_eq!(failures.len(), 1);
        assert_eq!(
            failures[0].0,
            AdmissibilityCondition::Alpha02Alpha04BelowAlpha12Alpha14
        );
    }
}
