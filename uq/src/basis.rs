//! Orthonormal polynomial bases of a polynomial chaos expansion: probabilists' Hermite
//! polynomials for standard normal variables (normal and lognormal inputs) and Legendre
//! polynomials for uniform variables on [-1, 1], both normalised to unit variance, and the
//! hyperbolic (q-norm) truncation of the multi-index set.

use crate::input::StandardSpace;

/// Values psi_0(u), ..., psi_degree(u) of the orthonormal polynomials of `space` at `u`
/// (E[psi_j psi_k] = delta_jk under the standard measure), written into `out`.
pub fn orthonormal_values(space: StandardSpace, degree: usize, u: f64, out: &mut [f64]) {
    out[0] = 1.0;
    if degree == 0 {
        return;
    }
    match space {
        StandardSpace::Gaussian => {
            // psi_{n+1} = (u psi_n - sqrt(n) psi_{n-1}) / sqrt(n+1)
            out[1] = u;
            for n in 1..degree {
                let nf = n as f64;
                out[n + 1] = (u * out[n] - nf.sqrt() * out[n - 1]) / (nf + 1.0).sqrt();
            }
        }
        StandardSpace::Uniform => {
            // Legendre: (n+1) P_{n+1} = (2n+1) u P_n - n P_{n-1}; psi_n = sqrt(2n+1) P_n
            let mut p_prev = 1.0;
            let mut p = u;
            out[1] = 3f64.sqrt() * u;
            for n in 1..degree {
                let nf = n as f64;
                let p_next = ((2.0 * nf + 1.0) * u * p - nf * p_prev) / (nf + 1.0);
                p_prev = p;
                p = p_next;
                out[n + 1] = (2.0 * nf + 3.0).sqrt() * p;
            }
        }
    }
}

/// Three-term recurrence of the orthonormal polynomials, psi_{n+1} = a_n u psi_n - b_n psi_{n-1}
/// (psi_{-1} = 0): Hermite a_n = 1/sqrt(n+1), b_n = sqrt(n/(n+1)); Legendre
/// a_n = sqrt((2n+1)(2n+3))/(n+1), b_n = n sqrt((2n+3)/(2n-1))/(n+1).
pub fn recurrence(space: StandardSpace, n: usize) -> (f64, f64) {
    let nf = n as f64;
    match space {
        StandardSpace::Gaussian => (1.0 / (nf + 1.0).sqrt(), (nf / (nf + 1.0)).sqrt()),
        StandardSpace::Uniform => {
            let a = ((2.0 * nf + 1.0) * (2.0 * nf + 3.0)).sqrt() / (nf + 1.0);
            let b = if n == 0 {
                0.0
            } else {
                nf * ((2.0 * nf + 3.0) / (2.0 * nf - 1.0)).sqrt() / (nf + 1.0)
            };
            (a, b)
        }
    }
}

/// q-quasi-norm of a multi-index: (sum alpha_i^q)^(1/q).
pub fn q_norm(alpha: &[u32], q: f64) -> f64 {
    alpha
        .iter()
        .filter(|&&a| a > 0)
        .map(|&a| (a as f64).powf(q))
        .sum::<f64>()
        .powf(1.0 / q)
}

/// The hyperbolic truncation set {alpha in N^dims : ||alpha||_q <= degree}, counted exactly
/// (a tolerance of 1e-9 absorbs rounding of the q-norm). Sorted by total degree, then
/// lexicographically, so the constant term comes first.
pub fn hyperbolic_index_set(dims: usize, degree: u32, q: f64) -> Vec<Vec<u32>> {
    let mut out = Vec::new();
    let mut cur = vec![0u32; dims];
    let budget = (degree as f64).powf(q) * (1.0 + 1e-9);
    fn rec(
        i: usize,
        used: f64,
        budget: f64,
        degree: u32,
        q: f64,
        cur: &mut Vec<u32>,
        out: &mut Vec<Vec<u32>>,
    ) {
        if i == cur.len() {
            out.push(cur.clone());
            return;
        }
        for a in 0..=degree {
            let add = if a == 0 { 0.0 } else { (a as f64).powf(q) };
            if used + add > budget {
                break;
            }
            cur[i] = a;
            rec(i + 1, used + add, budget, degree, q, cur, out);
        }
        cur[i] = 0;
    }
    rec(0, 0.0, budget, degree, q, &mut cur, &mut out);
    // a total order on distinct multi-indices, so an unstable sort gives the same result
    out.sort_unstable_by(|a, b| {
        let da: u32 = a.iter().sum();
        let db: u32 = b.iter().sum();
        da.cmp(&db).then_with(|| b.cmp(a))
    });
    out
}

/// A tensor-product orthonormal basis given by its multi-indices.
#[derive(Debug, Clone)]
pub struct Basis {
    /// Standard space of each input.
    pub spaces: Vec<StandardSpace>,
    /// Multi-indices (one per basis function, each of length `spaces.len()`).
    pub indices: Vec<Vec<u32>>,
    max_degree: usize,
    /// Sparse form of the multi-indices: term k uses factors[offsets[k]..offsets[k+1]],
    /// each a position in the univariate table (input * (max_degree + 1) + degree).
    offsets: Vec<usize>,
    factors: Vec<usize>,
    /// recurrence coefficients (a_n, b_n), n < max_degree, of each input
    rec: Vec<Vec<(f64, f64)>>,
}

impl Basis {
    /// A basis from its input spaces and multi-indices.
    pub fn new(spaces: Vec<StandardSpace>, indices: Vec<Vec<u32>>) -> Self {
        let max_degree = indices
            .iter()
            .flat_map(|a| a.iter())
            .copied()
            .max()
            .unwrap_or(0) as usize;
        let w = max_degree + 1;
        let mut offsets = vec![0];
        let mut factors = Vec::new();
        for a in &indices {
            for (i, &d) in a.iter().enumerate() {
                if d > 0 {
                    factors.push(i * w + d as usize);
                }
            }
            offsets.push(factors.len());
        }
        let rec = spaces
            .iter()
            .map(|&s| (0..max_degree).map(|n| recurrence(s, n)).collect())
            .collect();
        Basis {
            spaces,
            indices,
            max_degree,
            offsets,
            factors,
            rec,
        }
    }

    /// Number of basis functions.
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// True if the basis has no function.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Univariate values table: `table[i * (max_degree+1) + k]` = psi_k(u_i).
    fn univariate(&self, u: &[f64], table: &mut [f64]) {
        let w = self.max_degree + 1;
        for (i, (&ui, rec)) in u.iter().zip(&self.rec).enumerate() {
            let t = &mut table[i * w..(i + 1) * w];
            t[0] = 1.0;
            let mut prev = 0.0;
            for (n, &(a, b)) in rec.iter().enumerate() {
                let next = a * ui * t[n] - b * prev;
                prev = t[n];
                t[n + 1] = next;
            }
        }
    }

    /// Values of all basis functions at standard-space point `u`, written into `out`.
    pub fn eval_into(&self, u: &[f64], table: &mut Vec<f64>, out: &mut [f64]) {
        table.resize(u.len() * (self.max_degree + 1), 0.0);
        self.univariate(u, table);
        for (k, o) in out.iter_mut().enumerate() {
            let mut v = 1.0;
            for &f in &self.factors[self.offsets[k]..self.offsets[k + 1]] {
                v *= table[f];
            }
            *o = v;
        }
    }

    /// Value of the expansion sum_k coef_k psi_k(u) at `u`.
    pub fn eval_sum(&self, u: &[f64], coef: &[f64], table: &mut Vec<f64>) -> f64 {
        table.resize(u.len() * (self.max_degree + 1), 0.0);
        self.univariate(u, table);
        let mut s = 0.0;
        for (k, c) in coef.iter().enumerate() {
            let mut v = *c;
            for &f in &self.factors[self.offsets[k]..self.offsets[k + 1]] {
                v *= table[f];
            }
            s += v;
        }
        s
    }

    /// Adds sum_k coef_k psi_k(u_b) to `out[b]` for a block of B points given input-major
    /// (`u[i * B + b]` is input i of point b); `table` is scratch space. Vectorises over the block.
    pub fn eval_sum_block<const B: usize>(
        &self,
        u: &[f64],
        coef: &[f64],
        table: &mut Vec<[f64; B]>,
        out: &mut [f64; B],
    ) {
        let w = self.max_degree + 1;
        let dims = self.spaces.len();
        table.resize(dims * w, [0.0; B]);
        for (i, rec) in self.rec.iter().enumerate() {
            let ui = &u[i * B..(i + 1) * B];
            table[i * w] = [1.0; B];
            let mut prev = [0.0; B];
            for (n, &(a, b)) in rec.iter().enumerate() {
                let cur = table[i * w + n];
                let mut next = [0.0; B];
                for k in 0..B {
                    next[k] = a * ui[k] * cur[k] - b * prev[k];
                }
                prev = cur;
                table[i * w + n + 1] = next;
            }
        }
        for (k, &c) in coef.iter().enumerate() {
            let f = &self.factors[self.offsets[k]..self.offsets[k + 1]];
            let mut acc = [c; B];
            for &fi in f {
                let t = &table[fi];
                for b in 0..B {
                    acc[b] *= t[b];
                }
            }
            for b in 0..B {
                out[b] += acc[b];
            }
        }
    }

    /// Design matrix by columns (`out[k * n + i]` = psi_k(u_i), n = u.len()) at standard-space
    /// points: the univariate values are tabulated once per input and degree over all points,
    /// then each column is a product of at most `dims` such rows (vectorised over the points).
    pub fn design_columns(&self, u: &[Vec<f64>]) -> Vec<f64> {
        let mut out = Vec::new();
        self.design_columns_into(u, &mut out);
        out
    }

    /// `design_columns` into a reused buffer.
    pub fn design_columns_into(&self, u: &[Vec<f64>], out: &mut Vec<f64>) {
        let n = u.len();
        let w = self.max_degree + 1;
        let mut table = vec![0.0; self.spaces.len() * w * n];
        for (i, rec) in self.rec.iter().enumerate() {
            let base = i * w * n;
            table[base..base + n].fill(1.0);
            for (pt, ui) in u.iter().enumerate() {
                let mut prev = 0.0;
                let mut cur = 1.0;
                for (deg, &(a, b)) in rec.iter().enumerate() {
                    let next = a * ui[i] * cur - b * prev;
                    prev = cur;
                    cur = next;
                    table[base + (deg + 1) * n + pt] = next;
                }
            }
        }
        out.clear();
        out.resize(self.len() * n, 1.0);
        for (k, col) in out.chunks_exact_mut(n.max(1)).enumerate() {
            for &f in &self.factors[self.offsets[k]..self.offsets[k + 1]] {
                for (o, &t) in col.iter_mut().zip(&table[f * n..(f + 1) * n]) {
                    *o *= t;
                }
            }
        }
    }

    /// Design matrix (row-major, n x len) at standard-space points.
    pub fn design(&self, u: &[Vec<f64>]) -> Vec<f64> {
        let p = self.len();
        let mut m = vec![0.0; u.len() * p];
        let mut table = Vec::new();
        for (row, ui) in m.chunks_mut(p.max(1)).zip(u) {
            self.eval_into(ui, &mut table, row);
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binom(n: u64, k: u64) -> u64 {
        (1..=k).fold(1, |acc, i| acc * (n + 1 - i) / i)
    }

    #[test]
    fn total_degree_set_has_binomial_size() {
        for (m, p) in [(3usize, 10u32), (6, 4), (2, 7)] {
            let s = hyperbolic_index_set(m, p, 1.0);
            assert_eq!(s.len() as u64, binom(m as u64 + p as u64, p as u64));
            assert!(s[0].iter().all(|&a| a == 0));
        }
    }

    #[test]
    fn hyperbolic_set_matches_brute_force() {
        let (m, p, q) = (4usize, 6u32, 0.5);
        let s = hyperbolic_index_set(m, p, q);
        let mut count = 0;
        for a in 0..=p {
            for b in 0..=p {
                for c in 0..=p {
                    for d in 0..=p {
                        if q_norm(&[a, b, c, d], q) <= p as f64 + 1e-9 {
                            count += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(s.len(), count);
        // q = 0.5 keeps all pure terms up to p but e.g. no (3, 3) interaction at p = 6
        assert!(s.contains(&vec![6, 0, 0, 0]));
        assert!(!s.contains(&vec![3, 3, 0, 0]));
    }

    fn gauss_orthonormality(space: StandardSpace) -> f64 {
        // numerical inner products on a fine grid
        let deg = 8;
        let mut worst: f64 = 0.0;
        let (a, b, n, w): (f64, f64, usize, fn(f64) -> f64) = match space {
            StandardSpace::Gaussian => (-12.0, 12.0, 40_000, |u| {
                (-0.5 * u * u).exp() / (2.0 * std::f64::consts::PI).sqrt()
            }),
            StandardSpace::Uniform => (-1.0, 1.0, 40_000, |_| 0.5),
        };
        let h = (b - a) / n as f64;
        let mut g = vec![0.0; (deg + 1) * (deg + 1)];
        let mut v = vec![0.0; deg + 1];
        for i in 0..n {
            let u = a + (i as f64 + 0.5) * h;
            orthonormal_values(space, deg, u, &mut v);
            for j in 0..=deg {
                for k in 0..=deg {
                    g[j * (deg + 1) + k] += v[j] * v[k] * w(u) * h;
                }
            }
        }
        for j in 0..=deg {
            for k in 0..=deg {
                let e = if j == k { 1.0 } else { 0.0 };
                worst = worst.max((g[j * (deg + 1) + k] - e).abs());
            }
        }
        worst
    }

    #[test]
    fn recurrence_table_matches_reference_values() {
        for s in [StandardSpace::Gaussian, StandardSpace::Uniform] {
            let b = Basis::new(vec![s], (0..=9).map(|d| vec![d]).collect());
            let mut v = vec![0.0; 10];
            let mut w = vec![0.0; 10];
            for &u in &[-0.9, -0.1, 0.4, 0.99, 2.5] {
                orthonormal_values(s, 9, u, &mut v);
                b.eval_into(&[u], &mut Vec::new(), &mut w);
                for k in 0..10 {
                    assert!((v[k] - w[k]).abs() < 1e-12 * v[k].abs().max(1.0));
                }
            }
        }
    }

    #[test]
    fn design_by_columns_is_the_transposed_design() {
        let b = Basis::new(
            vec![
                StandardSpace::Gaussian,
                StandardSpace::Uniform,
                StandardSpace::Gaussian,
            ],
            hyperbolic_index_set(3, 5, 0.7),
        );
        let u: Vec<Vec<f64>> = (0..23)
            .map(|i| {
                let t = i as f64;
                vec![(t * 0.7).sin() * 2.0, (t * 0.3).cos(), t * 0.1 - 1.0]
            })
            .collect();
        let (rows, cols) = (b.design(&u), b.design_columns(&u));
        let (n, p) = (u.len(), b.len());
        for i in 0..n {
            for k in 0..p {
                assert_eq!(rows[i * p + k], cols[k * n + i]);
            }
        }
    }

    #[test]
    fn polynomials_are_orthonormal() {
        assert!(gauss_orthonormality(StandardSpace::Gaussian) < 1e-6);
        assert!(gauss_orthonormality(StandardSpace::Uniform) < 1e-6);
    }
}
