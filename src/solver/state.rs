//! The state both methods integrate: the track's `u, u̇, ü` and the
//! vehicle's `q, q̇, q̈`, with the Newmark predictor right-hand side and the
//! update written once ([`super::scheme`] gives the coefficients):
//!
//! ```text
//! r  = M (a0 u + a2 u̇ + a3 ü) + C (a1 u + a4 u̇ + a5 ü) + f_g     (track)
//! r_v = M_v (a0 q + a2 q̇ + a3 q̈) + C_v (a1 q + a4 q̇ + a5 q̈)      (vehicle)
//! ü₁ = a0 (u₁ − u) − a2 u̇ − a3 ü,   u̇₁ = a1 (u₁ − u) − a4 u̇ − a5 ü
//! ```
//!
//! with `C_v` the vehicle damping the method uses (in the full method with
//! the gyroscopic terms of the wheelsets' spin).

use super::scheme::Coefficients;
use crate::sparse::SymPair;
use nalgebra::{DMatrix, DVector};

/// The track's displacements, velocities and accelerations, with the
/// buffers of the right-hand side.
#[derive(Clone, Debug)]
pub struct TrackState {
    /// Displacements, m or rad.
    pub u: Vec<f64>,
    /// Velocities.
    pub v: Vec<f64>,
    /// Accelerations.
    pub a: Vec<f64>,
    /// The right-hand side buffer (lent out by [`TrackState::rhs`]).
    r: Vec<f64>,
    tmp1: Vec<f64>,
    tmp2: Vec<f64>,
}

impl TrackState {
    /// The track at rest at `u`.
    pub fn at_rest(u: Vec<f64>) -> TrackState {
        let n = u.len();
        TrackState {
            u,
            v: vec![0.0; n],
            a: vec![0.0; n],
            r: vec![0.0; n],
            tmp1: vec![0.0; n],
            tmp2: vec![0.0; n],
        }
    }

    /// The Newmark right-hand side `r = M (a0 u + a2 u̇ + a3 ü) + C (a1 u +
    /// a4 u̇ + a5 ü) + f_g`, in the state's own buffer, lent out: give it
    /// back through [`TrackState::update`] or [`TrackState::give_back`].
    pub fn rhs(&mut self, c: &Coefficients, mc: &SymPair, gravity: &[f64]) -> Vec<f64> {
        let n = self.u.len();
        for i in 0..n {
            let (u, v, a) = (self.u[i], self.v[i], self.a[i]);
            self.tmp1[i] = c.a0 * u + c.a2 * v + c.a3 * a;
            self.tmp2[i] = c.a1 * u + c.a4 * v + c.a5 * a;
        }
        let mut r = std::mem::take(&mut self.r);
        mc.mul(&self.tmp1, &self.tmp2, &mut r);
        for i in 0..n {
            r[i] += gravity[i];
        }
        r
    }

    /// The buffer of [`TrackState::rhs`] lent out holding the current
    /// displacements (for a step that leaves the track as it is).
    pub fn unchanged(&mut self) -> Vec<f64> {
        let mut r = std::mem::take(&mut self.r);
        r.copy_from_slice(&self.u);
        r
    }

    /// The buffer lent out by [`TrackState::rhs`], unused for the update.
    pub fn give_back(&mut self, buffer: Vec<f64>) {
        self.r = buffer;
    }

    /// The Newmark update to the new displacements `u1`.
    pub fn update(&mut self, c: &Coefficients, u1: Vec<f64>) {
        for i in 0..self.u.len() {
            let du = u1[i] - self.u[i];
            let (v0, a0) = (self.v[i], self.a[i]);
            self.a[i] = c.a0 * du - c.a2 * v0 - c.a3 * a0;
            self.v[i] = c.a1 * du - c.a4 * v0 - c.a5 * a0;
        }
        self.r = std::mem::replace(&mut self.u, u1);
    }

    /// Finite and within 1 m (or rad) everywhere.
    pub fn is_sane(&self) -> bool {
        self.u.iter().all(|v| v.is_finite() && v.abs() < 1.0)
    }
}

/// The vehicle's coordinates, velocities and accelerations.
#[derive(Clone, Debug)]
pub struct VehicleState {
    /// Coordinates.
    pub q: DVector<f64>,
    /// Velocities.
    pub qd: DVector<f64>,
    /// Accelerations.
    pub qdd: DVector<f64>,
}

impl VehicleState {
    /// At rest at `q`.
    pub fn at_rest(q: DVector<f64>) -> VehicleState {
        let n = q.len();
        VehicleState {
            q,
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
        }
    }

    /// The Newmark right-hand side `M (a0 q + a2 q̇ + a3 q̈) + C (a1 q + a4 q̇ + a5 q̈)`.
    pub fn rhs(
        &self,
        c: &Coefficients,
        mass: &DMatrix<f64>,
        damping: &DMatrix<f64>,
    ) -> DVector<f64> {
        let p = &self.q * c.a0 + &self.qd * c.a2 + &self.qdd * c.a3;
        let d = &self.q * c.a1 + &self.qd * c.a4 + &self.qdd * c.a5;
        mass * p + damping * d
    }

    /// Coordinate `i` predicted at constant acceleration, `q + q̇ dt + q̈ dt²/2`
    /// (the start of a step's Newton iteration).
    #[inline]
    pub fn predict(&self, c: &Coefficients, i: usize) -> f64 {
        self.q[i] + self.qd[i] * c.dt + self.qdd[i] * (0.5 * c.dt * c.dt)
    }

    /// The velocity of coordinate `i` at the end of a step to `q1`.
    #[inline]
    pub fn velocity(&self, c: &Coefficients, i: usize, q1: f64) -> f64 {
        c.velocity(q1, self.q[i], self.qd[i], self.qdd[i])
    }

    /// The Newmark update to the new coordinates `q1`.
    pub fn update(&mut self, c: &Coefficients, q1: DVector<f64>) {
        for i in 0..q1.len() {
            let (q0, v0, a0) = (self.q[i], self.qd[i], self.qdd[i]);
            self.qdd[i] = c.acceleration(q1[i], q0, v0, a0);
            self.qd[i] = c.velocity(q1[i], q0, v0, a0);
        }
        self.q = q1;
    }

    /// Finite and within 1 m (or rad) everywhere.
    pub fn is_sane(&self) -> bool {
        self.q.iter().all(|v| v.is_finite() && v.abs() < 1.0)
    }
}
