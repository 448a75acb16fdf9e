//! The exact condensation of a linear track onto a few nonlinear
//! "channels" (wheel contacts, voided sleeper ends): each channel is a
//! linear functional `b · u` of the track state; with `S` the factored
//! effective matrix, `G_ij = b_iᵀ S⁻¹ b_j` couples them, and the columns
//! `S⁻¹ e_k` are computed once per degree of freedom (one solve each) and
//! cached.

use crate::sparse::SpdFactor;
use crate::track::continuation::EndPoint;
use crate::track::model::{GapElement, RailPoint};
use nalgebra::DMatrix;

/// A nonlinear "channel": a linear functional `b · u` of the track state.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Channel {
    pub(crate) len: usize,
    pub(crate) dofs: [usize; 4],
    pub(crate) coef: [f64; 4],
    /// Coefficients of the slope `∂(b·u)/∂x` (energy bookkeeping).
    pub(crate) slope: [f64; 4],
    /// Local compliance added in series (m/N).
    pub(crate) compliance: f64,
}

impl Channel {
    pub(crate) fn value(&self, u: &[f64]) -> f64 {
        (0..self.len).map(|k| self.coef[k] * u[self.dofs[k]]).sum()
    }
    pub(crate) fn slope_value(&self, u: &[f64]) -> f64 {
        (0..self.len).map(|k| self.slope[k] * u[self.dofs[k]]).sum()
    }
    pub(crate) fn from_rail_point(pt: &RailPoint, slope: [f64; 4]) -> Channel {
        let mut c = Channel {
            compliance: pt.w_local_compliance,
            ..Default::default()
        };
        for k in 0..4 {
            if let Some(d) = pt.w_dofs[k] {
                c.dofs[c.len] = d;
                c.coef[c.len] = pt.w_shape[k];
                c.slope[c.len] = slope[k];
                c.len += 1;
            }
        }
        c
    }
    /// The rail beyond an end of the section, on its static continuation.
    pub(crate) fn from_end_point(ep: &EndPoint) -> Channel {
        let mut c = Channel {
            compliance: ep.compliance,
            ..Default::default()
        };
        for k in 0..4 {
            if let Some(d) = ep.dofs[k] {
                c.dofs[c.len] = d;
                c.coef[c.len] = ep.coef[k];
                c.slope[c.len] = ep.slope[k];
                c.len += 1;
            }
        }
        c
    }
    /// A channel on the present DOFs of `dofs` with coefficients `coef`.
    pub(crate) fn from_dofs<const N: usize>(
        dofs: &[Option<usize>; N],
        coef: &[f64; N],
        compliance: f64,
    ) -> Channel {
        let mut c = Channel {
            compliance,
            ..Default::default()
        };
        for k in 0..N {
            if let Some(d) = dofs[k] {
                c.dofs[c.len] = d;
                c.coef[c.len] = coef[k];
                c.len += 1;
            }
        }
        c
    }

    pub(crate) fn from_gap(g: &GapElement) -> Channel {
        let mut c = Channel {
            len: 1,
            ..Default::default()
        };
        c.dofs[0] = g.z;
        c.coef[0] = 1.0;
        if let Some(r) = g.roll {
            c.dofs[1] = r;
            c.coef[1] = g.arm;
            c.len = 2;
        }
        c
    }
}

/// A column `S⁻¹ e_k`, kept only where it is not negligible: entries
/// below `1e-15` of its largest are dropped (the dynamic columns decay within
/// a few element lengths, because `S` is dominated by `M/(β dt²)`).
pub(crate) struct Column {
    pub(crate) start: usize,
    pub(crate) values: Box<[f64]>,
}

impl Column {
    #[inline]
    pub(crate) fn at(&self, i: usize) -> f64 {
        i.checked_sub(self.start)
            .and_then(|k| self.values.get(k))
            .copied()
            .unwrap_or(0.0)
    }
}

/// `S⁻¹ e_k` for every degree of freedom a channel has touched.
pub(crate) struct Columns {
    pub(crate) factor: SpdFactor,
    cols: Vec<Option<Column>>,
    pub(crate) computed: usize,
    stored: usize,
}

impl Columns {
    pub(crate) fn new(factor: SpdFactor) -> Self {
        let n = factor.dim();
        Columns {
            factor,
            cols: (0..n).map(|_| None).collect(),
            computed: 0,
            stored: 0,
        }
    }
    pub(crate) fn ensure(&mut self, k: usize) {
        if self.cols[k].is_none() {
            let mut c = vec![0.0; self.factor.dim()];
            c[k] = 1.0;
            self.factor.solve_in_place(&mut c);
            let peak = c.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let keep = |v: &f64| v.abs() > 1e-15 * peak;
            let lo = c.iter().position(keep).unwrap_or(k);
            let hi = c.iter().rposition(keep).unwrap_or(k);
            self.stored += hi + 1 - lo;
            self.cols[k] = Some(Column {
                start: lo,
                values: c[lo..=hi].to_vec().into_boxed_slice(),
            });
            self.computed += 1;
        }
    }
    pub(crate) fn col(&self, k: usize) -> &Column {
        self.cols[k].as_ref().expect("ensured")
    }
    /// `G_ij = b_iᵀ S⁻¹ b_j`.
    pub(crate) fn coupling(&mut self, chs: &[Channel], g: &mut DMatrix<f64>) {
        for ch in chs {
            for k in 0..ch.len {
                self.ensure(ch.dofs[k]);
            }
        }
        let m = chs.len();
        for j in 0..m {
            for i in 0..m {
                let (ci, cj) = (&chs[i], &chs[j]);
                let mut s = 0.0;
                for b in 0..cj.len {
                    let col = self.col(cj.dofs[b]);
                    for a in 0..ci.len {
                        s += ci.coef[a] * cj.coef[b] * col.at(ci.dofs[a]);
                    }
                }
                g[(i, j)] = s;
            }
        }
    }
    /// `u += Σ_i y_i S⁻¹ b_i`.
    pub(crate) fn add_responses(&self, chs: &[Channel], y: &[f64], u: &mut [f64]) {
        for (ch, &yi) in chs.iter().zip(y) {
            if yi == 0.0 {
                continue;
            }
            for k in 0..ch.len {
                let s = yi * ch.coef[k];
                let col = self.col(ch.dofs[k]);
                for (ui, ci) in u[col.start..col.start + col.values.len()]
                    .iter_mut()
                    .zip(col.values.iter())
                {
                    *ui += s * ci;
                }
            }
        }
    }
}
