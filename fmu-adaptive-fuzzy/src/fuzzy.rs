//! Fuzzy basis functions ξ (paper 001's `ξ1`, `ξ2`): a product grid of
//! Gaussian memberships, normalized (the basis of a singleton-consequent
//! fuzzy system, `y = Wᵀ ξ`).
//!
//! Grid: three states, three terms each (negative, zero, positive) with
//! centres `−w, 0, +w` and σ = w/2, so neighbouring terms cross at
//! μ = e^(−1/2) ≈ 0.61 — 3³ = [`RULES`] rules. Each state is first limited
//! to `±2w` (beyond it the outer term dominates anyway), so the sum of the
//! rule strengths never underflows to 0 and ξ is always finite, with
//! `Σ ξᵢ = 1`. Rule index `i = 9 j₁ + 3 j₂ + j₃` (term `j` of state 1, 2, 3).

use airframe::Vec3;

pub const TERMS: usize = 3;
pub const RULES: usize = TERMS * TERMS * TERMS;

/// One adaptive weight matrix `Ŵ` (`RULES` × 3 axes).
pub type Weights = [[f64; 3]; RULES];

/// Memberships of one state in the three terms.
fn memberships(x: f64, width: f64) -> [f64; TERMS] {
    let x = x.clamp(-2.0 * width, 2.0 * width);
    let sigma = 0.5 * width;
    let centres = [-width, 0.0, width];
    centres.map(|c| (-0.5 * ((x - c) / sigma).powi(2)).exp())
}

/// The normalized basis vector ξ(x) of the product grid over `x`.
pub fn basis(x: Vec3, width: f64) -> [f64; RULES] {
    let m = [memberships(x[0], width), memberships(x[1], width), memberships(x[2], width)];
    let mut xi = [0.0; RULES];
    let mut sum = 0.0;
    for a in 0..TERMS {
        for b in 0..TERMS {
            for c in 0..TERMS {
                let v = m[0][a] * m[1][b] * m[2][c];
                xi[9 * a + 3 * b + c] = v;
                sum += v;
            }
        }
    }
    for v in &mut xi {
        *v /= sum;
    }
    xi
}

/// `Ŵᵀ ξ`.
pub fn output(w: &Weights, xi: &[f64; RULES]) -> Vec3 {
    let mut y = [0.0; 3];
    for i in 0..RULES {
        for k in 0..3 {
            y[k] += w[i][k] * xi[i];
        }
    }
    y
}

/// Frobenius norm of `Ŵ`.
pub fn norm(w: &Weights) -> f64 {
    w.iter().flatten().map(|x| x * x).sum::<f64>().sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_basis_is_normalized_and_finite_everywhere() {
        for x in [[0.0; 3], [0.3, -0.2, 0.1], [1e300, -1e300, 5.0], [f64::MAX, 0.0, f64::MIN]] {
            let xi = basis(x, 0.5);
            let sum: f64 = xi.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "{x:?}: {sum}");
            assert!(xi.iter().all(|v| v.is_finite() && *v >= 0.0));
        }
        // At the origin the all-zero rule (index 13) is the strongest.
        let xi = basis([0.0; 3], 0.5);
        let best = (0..RULES).max_by(|&a, &b| xi[a].total_cmp(&xi[b])).unwrap();
        assert_eq!(best, 13);
    }

    #[test]
    fn equal_rows_give_that_row_whatever_the_input() {
        let w = [[0.1, -0.2, 0.3]; RULES];
        let y = output(&w, &basis([0.4, -0.7, 0.2], 0.5));
        for k in 0..3 {
            assert!((y[k] - w[0][k]).abs() < 1e-12);
        }
    }
}
