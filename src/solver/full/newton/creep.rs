//! The creep rows of the full method's Newton system: per slot with a
//! contact candidate, `F − FASTSIM(ξ, η, φ) = 0` for the lateral and
//! longitudinal creep forces in the contact frame, and their Jacobian:
//! Kalker's linear coefficients scaled by FASTSIM's saturation
//! (|F_fastsim| / |F_linear|), through the creepages' dependence on the
//! wheelset's coordinates and, through the channels, on the rail.

use super::super::Patch;
use super::{Coupling, Slot, Work};
use crate::contact::fastsim::{Creepage, FastsimGrid, TangentialPatch, fastsim, linear};
use crate::solver::scheme::Coefficients;
use nalgebra::DVector;

impl super::FullMethod<'_> {
    /// The creep rows `F − FASTSIM(ξ, η, φ)` of a slot (F_y, F_x in the
    /// contact frame) with their dependence on the normal force; returns the
    /// slot's new patch and `∂(F_x, F_y)/∂(ξ, η, φ)`: Kalker's linear
    /// stiffness scaled by the saturation.
    pub(super) fn creep_rows(
        &self,
        w: &mut Work,
        slot: &Slot,
        qv: &DVector<f64>,
        qdv: &DVector<f64>,
    ) -> (Patch, [[f64; 3]; 2]) {
        let vs = self.spec.speed;
        let l_half = self.contact.half_spacing;
        let Slot {
            c,
            k,
            cand,
            st,
            pose,
            kin,
            kappa,
        } = *slot;
        let (ws_i, rail) = self.wheels[c];
        let side = rail.side();
        let ws = &self.vehicle.wheelsets[ws_i];
        let d = &self.dofs[ws_i];
        let pi = 2 * c + k;
        let (rn, ry, rx) = (3 * pi, 3 * pi + 1, 3 * pi + 2);
        let (sg, cg) = cand.contact_angle.sin_cos();
        let ew = cand.wheel_lateral;
        let nk = w.x[rn].max(0.0);
        let r_k = cand.rolling_radius;
        let l_off = side * (l_half + ew);
        let (yv, psi) = (qv[d.y], qv[d.yaw]);
        let (ydot, zdot, rdot, psidot) = (qdv[d.y], qdv[d.z], qdv[d.roll], qdv[d.yaw]);
        let slip_x = vs * (1.0 - r_k / ws.radius) - psidot * l_off - vs * kappa * (yv + l_off);
        let slip_y = ydot - r_k * rdot - vs * psi * r_k / ws.radius - kin.rail_rate[0];
        let slip_z = zdot + l_off * rdot - kin.rail_rate[1];
        // Contact frame: y_c = (0, cos γ, −s sin γ), z_c = (0, s sin γ, cos γ);
        // relative angular velocity (wheel − rail) = (φ̇ − φ̇_r, −Ω, ψ̇ + Vκ).
        let creep = Creepage {
            longitudinal: slip_x / vs,
            lateral: (slip_y * cg - slip_z * side * sg) / vs,
            spin: (-(vs / ws.radius) * side * sg + (psidot + vs * kappa) * cg) / vs,
        };
        let mut patch = Patch {
            cand: Some(cand),
            pose,
            rail_pose: kin.rail,
            state: st,
            creepage: creep,
            normal: nk,
            ..Default::default()
        };
        // ∂(F_x, F_y)/∂(ξ, η, φ), rows F_x, F_y: Kalker's linear
        // stiffness scaled by the saturation.
        let mut dc = [[0.0f64; 3]; 2];
        if nk > 0.0 && self.contact.friction > 0.0 {
            let approach = (nk / cand.c_h).powf(2.0 / 3.0);
            let (a_s, b_s) = cand.semi_axes(approach);
            let tp = TangentialPatch {
                a: a_s.max(1e-5),
                b: b_s.max(1e-5),
                normal_load: nk,
                friction: self.contact.friction,
                shear_modulus: self.contact.elastic.shear_modulus(),
                poisson: self.contact.elastic.poisson,
            };
            // Tread patches spin little (φ ≈ γ/r₀ < 0.3/m), where
            // FASTSIM's error is set by the creepages and 32
            // elements per strip keep it below 0.5 %; flange
            // patches (φ up to several 1/m) get the full grid.
            let grid = if k == 0 {
                FastsimGrid {
                    elements: (self.contact.grid.elements / 2).max(8),
                    ..self.contact.grid
                }
            } else {
                self.contact.grid
            };
            let f = fastsim(&tp, &creep, &grid);
            patch.grid = Some(grid);
            let lin = linear(&tp, &creep);
            let fl = lin.fx.hypot(lin.fy);
            let sat = if fl > 1e-9 {
                (f.fx.hypot(f.fy) / fl).min(1.0)
            } else {
                1.0
            };
            let kc = tp.kalker();
            let gc2 = tp.shear_modulus * tp.c() * tp.c();
            dc[0][0] = -gc2 * kc.c11 * sat;
            dc[1][1] = -gc2 * kc.c22 * sat;
            dc[1][2] = -gc2 * tp.c() * kc.c23 * sat;
            patch.fx = f.fx;
            patch.fy = f.fy;
            patch.mz = f.mz;
            // The forces scale with the load (between N^(2/3) unsaturated and N saturated).
            let dfn = 0.8 / nk;
            w.jac[(ry, rn)] -= f.fy * dfn;
            w.jac[(rx, rn)] -= f.fx * dfn;
        }
        w.res[ry] = w.x[ry] - patch.fy;
        w.res[rx] = w.x[rx] - patch.fx;
        (patch, dc)
    }

    /// The creep rows' dependence on the wheelset's coordinates and, through
    /// the channels, on the rail, from the gradients of the creepages and
    /// `dc = ∂(F_x, F_y)/∂(ξ, η, φ)`.
    pub(super) fn creep_gradients(
        &self,
        cp: &Coupling<'_>,
        w: &mut Work,
        slot: &Slot,
        dc: &[[f64; 3]; 2],
        coef: &Coefficients,
    ) {
        let vs = self.spec.speed;
        let l_half = self.contact.half_spacing;
        let h = self.contact.head_height;
        let Slot {
            c, k, cand, kappa, ..
        } = *slot;
        let (ws_i, rail) = self.wheels[c];
        let side = rail.side();
        let ws = &self.vehicle.wheelsets[ws_i];
        let d = &self.dofs[ws_i];
        let pi = 2 * c + k;
        let (ry, rx) = (3 * pi + 1, 3 * pi + 2);
        let p = cp.nn + cp.n_gc;
        let (sg, cg) = cand.contact_angle.sin_cos();
        let tg = sg / cg;
        let r_k = cand.rolling_radius;
        let l_off = side * (l_half + cand.wheel_lateral);
        // Gradients of the creepages in the unknowns (wheelset
        // DOFs y, z, roll, yaw, and the rail through its channels).
        // ∂η: from ẏ, φ̇ (−r), ψ (−V r/r₀), ż (via −s sin γ), φ̇ (l, via −s sin γ),
        // and the rail's lateral and vertical velocities.
        // ∂ξ: from ψ̇ (−l/V), y (−κ) and the rolling radius, which
        // grows by tan γ per unit of pair lateral shift (lat = s (y − r₀φ − R_lat)).
        // ∂φ: from ψ̇ (cos γ / V).
        let a1 = coef.a1;
        let e_y = cg / vs;
        let e_z = -side * sg / vs;
        let g_y = [-kappa - side * tg / ws.radius, e_y * a1, 0.0];
        let g_z = [0.0, e_z * a1, 0.0];
        let g_roll = [side * tg, (e_y * (-r_k) + e_z * l_off) * a1, 0.0];
        let g_yaw = [
            (-l_off / vs) * a1,
            e_y * (-vs * r_k / ws.radius),
            cg / vs * a1,
        ];
        // Rail (vertical, lateral, roll channels), as `−coefs`.
        let g_rail = [
            [0.0, side * tg / ws.radius, h * side * tg / ws.radius],
            [-e_z * a1, -e_y * a1, -e_y * a1 * h],
            [0.0; 3],
        ];
        for (row, dcr) in [(rx, dc[0]), (ry, dc[1])] {
            let dot = |g: &[f64; 3]| dcr[0] * g[0] + dcr[1] * g[1] + dcr[2] * g[2];
            w.jac[(row, p + d.y)] -= dot(&g_y);
            w.jac[(row, p + d.z)] -= dot(&g_z);
            w.jac[(row, p + d.roll)] -= dot(&g_roll);
            w.jac[(row, p + d.yaw)] -= dot(&g_yaw);
            let coefs: [f64; 3] =
                std::array::from_fn(|a| (0..3).map(|k| dcr[k] * g_rail[k][a]).sum());
            // The other wheel's quasi-static share beyond the section has
            // no rate (g_rail's second row, the rail's lateral velocity).
            let cross = dcr[0] * g_rail[0][1] + dcr[2] * g_rail[2][1];
            cp.through_rail(&w.dy, &mut w.jac, row, c, coefs, cross, -1.0);
        }
    }
}
