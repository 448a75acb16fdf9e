//! The track at rest on a settled ballast surface: which sleeper ends hang,
//! by how much, and where the unloaded rail lies.
//!
//! Each rail with its half of every sleeper is an Euler–Bernoulli beam
//! (bending stiffness `EI` of the rail, one cubic element per bay of length
//! `a`, free ends) carrying its own weight: `(m_rail a + m_sleeper/2) g` at
//! each sleeper (the rail extends half a bay past the end sleepers). The
//! ballast under sleeper end `i` has its surface settled by `s_i` (down
//! positive) and is a one-sided spring of stiffness `k`: its force is
//! `k (w_i − s_i)` where `w_i > s_i` and 0 where the end lifts off. The
//! contact set is found by active-set iteration (an end in tension leaves,
//! an end that penetrates joins) until it does not change.
//!
//! The rest gap of end `i` is `max(0, s_i − w_i)` (the sleeper hangs from
//! the rail); the rest line of the rail is `w_i − P/k`, the rail's position
//! less the self-weight compression of a sound support. A uniform
//! settlement `s_i = s` gives `w_i = s + P/k` everywhere (the free beam
//! translates without bending): no gap, a flat rest line. The rail pad is
//! left out (stiff in series with the ballast: 0.01 mm under the self
//! weight). Under support variability ([`super::vary`]) end `i`'s spring
//! is `f_i k` and its rest line `w_i − P/(f_i k)`.

use nalgebra::{DMatrix, DVector};

/// What the rest state needs of the track (one rail).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam {
    /// Rail bending stiffness, N m².
    pub ei: f64,
    /// Sleeper spacing, m.
    pub spacing: f64,
    /// Self weight per sleeper end, N.
    pub weight: f64,
    /// Ballast stiffness per sleeper end, N/m.
    pub ballast: f64,
}

/// The rest state of one rail.
#[derive(Clone, Debug, PartialEq)]
pub struct Rest {
    /// Gap under each sleeper end, m (>= 0).
    pub gaps: Vec<f64>,
    /// The unloaded rail over each sleeper less the sound self-weight
    /// compression, m, down positive.
    pub line: Vec<f64>,
}

/// Active-set iterations before giving up.
const MAX_ITERATIONS: usize = 200;

impl Beam {
    /// The rest state over ballast settled by `s` (m, down positive, one
    /// per sleeper end of this rail).
    pub fn rest(&self, s: &[f64]) -> Rest {
        self.rest_varied(s, &[])
    }

    /// The rest state with the ballast stiffness of end `i` multiplied by
    /// `factors[i]` (1 where `factors` is shorter): the rest line is then
    /// the rail's position less each end's own self-weight compression
    /// `P/(f_i k)`.
    pub fn rest_varied(&self, s: &[f64], factors: &[f64]) -> Rest {
        let n = s.len();
        let k: Vec<f64> = (0..n)
            .map(|i| self.ballast * factors.get(i).copied().unwrap_or(1.0))
            .collect();
        let mut active = vec![true; n];
        let mut w = vec![0.0; n];
        for _ in 0..MAX_ITERATIONS {
            w = self.solve(s, &k, &active);
            let mut changed = false;
            for i in 0..n {
                let on = w[i] > s[i];
                if on != active[i] {
                    active[i] = on;
                    changed = true;
                }
            }
            // A free beam needs two supports: the two least settled ends
            // carry it if the iteration would leave fewer.
            if active.iter().filter(|&&a| a).count() < 2 {
                let mut ix: Vec<usize> = (0..n).collect();
                ix.sort_by(|&a, &b| s[a].total_cmp(&s[b]));
                for &i in ix.iter().take(2) {
                    active[i] = true;
                }
            }
            if !changed {
                break;
            }
        }
        Rest {
            gaps: (0..n).map(|i| (s[i] - w[i]).max(0.0)).collect(),
            line: (0..n).map(|i| w[i] - self.weight / k[i]).collect(),
        }
    }

    /// The beam's deflection with the ballast springs (stiffness `kb` per
    /// end) of `active` ends.
    fn solve(&self, s: &[f64], kb: &[f64], active: &[bool]) -> Vec<f64> {
        let n = s.len();
        let dofs = 2 * n;
        let mut k = DMatrix::<f64>::zeros(dofs, dofs);
        let mut f = DVector::<f64>::zeros(dofs);
        let a = self.spacing;
        let e = self.ei / (a * a * a);
        let ke = [
            [12.0, 6.0 * a, -12.0, 6.0 * a],
            [6.0 * a, 4.0 * a * a, -6.0 * a, 2.0 * a * a],
            [-12.0, -6.0 * a, 12.0, -6.0 * a],
            [6.0 * a, 2.0 * a * a, -6.0 * a, 4.0 * a * a],
        ];
        for el in 0..n.saturating_sub(1) {
            let d = [2 * el, 2 * el + 1, 2 * el + 2, 2 * el + 3];
            for r in 0..4 {
                for c in 0..4 {
                    k[(d[r], d[c])] += e * ke[r][c];
                }
            }
        }
        for i in 0..n {
            f[2 * i] += self.weight;
            if active[i] {
                k[(2 * i, 2 * i)] += kb[i];
                f[2 * i] += kb[i] * s[i];
            }
        }
        let u = k
            .lu()
            .solve(&f)
            .expect("a beam on two or more springs is not singular");
        (0..n).map(|i| u[2 * i]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn beam() -> Beam {
        // 60E1 (E I = 210 GPa × 30.38e-6 m⁴), 0.65 m bays, 60 kN/mm.
        Beam {
            ei: 210e9 * 30.38e-6,
            spacing: 0.65,
            weight: (60.2 * 0.65 + 150.0) * 9.81,
            ballast: 60e6,
        }
    }

    #[test]
    fn a_uniform_settlement_hangs_nothing_and_leaves_the_rail_flat() {
        let r = beam().rest(&[0.012; 30]);
        assert!(r.gaps.iter().all(|&g| g == 0.0), "{:?}", r.gaps);
        for l in &r.line {
            assert!((l - 0.012).abs() < 1e-12, "{l}");
        }
    }

    #[test]
    fn one_sleeper_settled_more_hangs_by_its_settlement_less_the_rail_sag() {
        // The rail spans two bays over the hanging sleeper, carrying its
        // weight P: a beam on stiff supports, the sag is about P (2a)³ / 48 EI
        // (plus the support compressions), well below a millimetre.
        let b = beam();
        let mut s = vec![0.0; 21];
        s[10] = 0.005;
        let r = b.rest(&s);
        let sag = b.weight * (2.0 * b.spacing).powi(3) / (48.0 * b.ei);
        let comp = 2.0 * b.weight / b.ballast;
        assert!(
            r.gaps[10] > 0.005 - 3.0 * sag - comp && r.gaps[10] < 0.005,
            "{}",
            r.gaps[10]
        );
        assert!(r.gaps.iter().enumerate().all(|(i, &g)| i == 10 || g == 0.0));
        // The rest line dips over the hanging sleeper, by less than its gap.
        assert!(r.line[10] > r.line[5] && r.line[10] < 0.001);
    }
}
