//! What the two Newton systems share (the vertical method's in
//! [`super::vertical`], the full method's in [`super::full`]): the rows of
//! the voided sleeper ends, the suspension's part of the vehicle rows, and
//! the block solve that eliminates the vehicle.
//!
//! Both systems have the unknowns `x = [forces | gap forces F | vehicle
//! coordinates q]` and the channel displacements `z = z* + G y` of the
//! condensed track ([`super::condense`]), `y` the channel loads (`−F` for
//! a gap). A gap row is
//!
//! ```text
//! R_F = F − Φ(z, ż),   ż = a1 (z − z₀) − a4 ż₀ − a5 z̈₀
//! ∂R_F/∂F_k = δ + Φ' G_jk,   ∂R_F/∂(a contact force) = −Φ' ∂z/∂(the force)
//! ```
//!
//! (`Φ` the gap law of [`GapElement::law`], `Φ'` its total derivative in
//! `z` with `ż` following it). The vehicle rows are `S_v q − r_v − F_contact
//! − f_nl = 0` (`S_v = K + a0 M + a1 C`); their nonlinear suspension part
//! adds the tangent `K_t + a1 C_t` to the block `S_v`.

use super::scheme::Coefficients;
use super::vehicle::NonlinearForces;
use crate::track::model::GapElement;
use nalgebra::{DMatrix, DMatrixView, DVector, DVectorView};

/// The gap rows `first + j` of the voided sleeper ends `gaps`: their
/// residual, their unit diagonal and their dependence on the gap forces
/// (columns `first + k`) through `g`, whose gap channels start at `gap0`.
/// `z` holds the channel displacements of the iterate, `prev` each gap
/// channel's displacement, velocity and acceleration at the start of the
/// step. Leaves `Φ'` of each gap in `dphi`, for the caller's columns of its
/// contact unknowns.
#[allow(clippy::too_many_arguments)]
pub(crate) fn gap_rows(
    gaps: &[GapElement],
    z: &[f64],
    prev: &[(f64, f64, f64)],
    g: &DMatrix<f64>,
    gap0: usize,
    coef: &Coefficients,
    x: &DVector<f64>,
    first: usize,
    res: &mut DVector<f64>,
    jac: &mut DMatrix<f64>,
    dphi: &mut [f64],
) {
    let n_gc = gaps.len();
    for j in 0..n_gc {
        let e = &gaps[j];
        let zg = z[gap0 + j];
        let (z0, v0, a0) = prev[j];
        let zd = coef.velocity(zg, z0, v0, a0);
        let (phi, d) = e.law(zg, zd, coef.a1);
        let row = first + j;
        res[row] = x[row] - phi;
        jac[(row, row)] += 1.0;
        for j2 in 0..n_gc {
            jac[(row, first + j2)] += d * g[(gap0 + j, gap0 + j2)];
        }
        dphi[j] = d;
    }
}

/// The nonlinear suspension at `(q, qd)`: its forces `f_nl` are taken off
/// the vehicle residual `rv`, its tangent `K_t + a1 C_t` is left in `kt`
/// (which the caller cleared). Returns whether any tangent is nonzero (an
/// element engaged: the vehicle block is then `S_v + K_t`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn suspension(
    nl: &dyn NonlinearForces,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    a1: f64,
    rv: &mut DVector<f64>,
    fnl: &mut DVector<f64>,
    kt: &mut DMatrix<f64>,
    ct: &mut DMatrix<f64>,
) -> bool {
    fnl.as_mut_slice().fill(0.0);
    ct.as_mut_slice().fill(0.0);
    nl.add(q, qd, fnl, kt, ct);
    *rv -= &*fnl;
    // k_t, c_t are stiffness-like: −∂f/∂q, −∂f/∂q'.
    *kt += &*ct * a1;
    kt.iter().any(|v| *v != 0.0)
}

/// The vehicle rows from `p` on: the residual `rv` and the block
/// `S_v + K_t`.
pub(crate) fn vehicle_block(
    p: usize,
    rv: &DVector<f64>,
    s_v: &DMatrix<f64>,
    kt: &DMatrix<f64>,
    res: &mut DVector<f64>,
    jac: &mut DMatrix<f64>,
) {
    let nv = rv.len();
    for i in 0..nv {
        res[p + i] = rv[i];
        for k in 0..nv {
            jac[(p + i, p + k)] = s_v[(i, k)] + kt[(i, k)];
        }
    }
}

/// How [`block_solve`] treats the vehicle block.
pub(crate) enum Vehicle<'a> {
    /// Eliminated with its inverse `S⁻¹`, with `E = S⁻¹ C` given for the
    /// first `E.ncols()` force columns (the others couple to no vehicle row).
    Eliminate {
        /// `S⁻¹ C` on the coupled force columns.
        e: DMatrixView<'a, f64>,
        /// `S⁻¹`.
        inverse: &'a DMatrix<f64>,
    },
    /// Solved with the forces in one LU (no inverse, or a changing block).
    Whole,
}

/// Solves `[A B; C S] [dx1; dx2] = [r1; r2]` for the force unknowns `dx1`
/// and the vehicle's `dx2`; `None` when the system is singular.
///
/// Eliminating the vehicle: `dx1 = (A − B E)⁻¹ (r1 − B S⁻¹ r2)`,
/// `dx2 = S⁻¹ r2 − E dx1`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn block_solve(
    a: DMatrixView<'_, f64>,
    b: DMatrixView<'_, f64>,
    c: DMatrixView<'_, f64>,
    s: DMatrixView<'_, f64>,
    r1: DVectorView<'_, f64>,
    r2: DVectorView<'_, f64>,
    vehicle: Vehicle<'_>,
) -> Option<(DVector<f64>, DVector<f64>)> {
    let (p, nv) = (a.nrows(), s.nrows());
    match vehicle {
        Vehicle::Eliminate { e, inverse } => {
            let y2 = inverse * r2;
            let be = b * e;
            let mut schur = a.into_owned();
            let mut left = schur.view_mut((0, 0), (p, e.ncols()));
            left -= &be;
            let dx1 = schur.lu().solve(&(r1 - b * &y2))?;
            let dx2 = y2 - e * dx1.rows(0, e.ncols());
            Some((dx1, dx2))
        }
        Vehicle::Whole => {
            let mut full = DMatrix::zeros(p + nv, p + nv);
            full.view_mut((0, 0), (p, p)).copy_from(&a);
            full.view_mut((0, p), (p, nv)).copy_from(&b);
            full.view_mut((p, 0), (nv, p)).copy_from(&c);
            full.view_mut((p, p), (nv, nv)).copy_from(&s);
            let mut rr = DVector::zeros(p + nv);
            rr.rows_mut(0, p).copy_from(&r1);
            rr.rows_mut(p, nv).copy_from(&r2);
            let d = full.lu().solve(&rr)?;
            Some((d.rows(0, p).into_owned(), d.rows(p, nv).into_owned()))
        }
    }
}
