//! The Newton system of one step of the full method, row by row.
//!
//! Unknowns per contact slot (wheel c, tread/flange k): the normal force
//! N and the tangential creep forces F_y, F_x (contact frame, on the
//! wheel); then the gap forces; then the vehicle coordinates. The creep
//! forces must be implicit: a lateral creep force on the light rail moves
//! it within the step, which changes the lateral creepage (a creep
//! damping f₂₂/V ≈ 2e5 N·s/m on a few kg of rail). Their Jacobian uses
//! Kalker's linear coefficients scaled by FASTSIM's saturation
//! (|F_fastsim| / |F_linear|).
//!
//! An iterate:
//!
//! 1. [`loads`](FullMethod::loads): the channel loads on the rail (vertical,
//!    lateral, roll moment) and the generalised forces on the wheelsets
//!    from the unknowns and the patches' geometry; `z = z* + G y`;
//! 2. [`contact_rows`](FullMethod::contact_rows): per wheel the geometry
//!    query at the wheelset's and rail's poses, then per slot the normal
//!    row `N − C_H δ^1.5` and the creep rows `F − FASTSIM(ξ, η, φ)` (in
//!    [`creep`]);
//! 3. the gap rows ([`crate::solver::newton::gap_rows`]);
//! 4. [`vehicle_rows`](FullMethod::vehicle_rows):
//!    `S_v q − r_v − F_static − Σ F_c + K q_c + C q̇_c − F_frame − f_nl = 0`;
//! 5. converged when every force residual, the vehicle residual and the
//!    change of the creep forces are small; else
//!    [`solve`](FullMethod::solve) for the step on the slots with a contact,
//!    the gaps and the vehicle, and [`relax`] it.

use super::{FullMethod, Patch, WheelAt};
use crate::contact::geometry::{RailPose, WheelsetPose};
use crate::solver::condense::{Channel, Columns};
use crate::solver::error::{MAX_ITERATIONS, SolverError};
use crate::solver::newton::{Vehicle, block_solve, gap_rows, suspension, vehicle_block};
use crate::solver::scheme::Coefficients;
use nalgebra::{DMatrix, DVector};

mod creep;

/// From this Newton iterate on, the steps are relaxed by Aitken's factor.
const SLOW_ITERATION: usize = 6;

/// The other wheel of wheel `c`'s wheelset: the wheels are listed
/// wheelset by wheelset, left then right.
fn partner(c: usize) -> usize {
    c ^ 1
}

/// Geometry of one wheel's kinematics in an iterate.
#[derive(Clone, Copy, Debug, Default)]
struct Kinematics {
    /// Rail head pose and its velocity.
    rail: RailPose,
    rail_rate: [f64; 3],
}

/// How the channels of a step couple: the wheels' and gaps' channels, `G`,
/// and where the unknowns of each kind start.
struct Coupling<'s> {
    chs: &'s [Channel],
    wheels: &'s [WheelAt],
    g: DMatrix<f64>,
    /// Gap channels and their first channel.
    n_gc: usize,
    gap0: usize,
    /// Normal and creep unknowns (3 per slot, 2 slots per wheel).
    nn: usize,
}

impl Coupling<'_> {
    /// How a quantity read at wheel c's channels (combination `coefs`
    /// of its vertical, lateral and roll rail displacements, local
    /// compliances included) depends on the unknowns through the
    /// channel loads: adds `scale · ∂/∂x` to row `row`. `dy[pi]` holds
    /// `∂(channel loads w, v, roll)/∂(N, F_y)` of slot `pi`. Beyond the
    /// section the other wheel's lateral force moves the rail under this
    /// one quasi-statically: that share enters with `cross_coef` (the
    /// lateral coefficient but for a rate, which it has none of).
    #[allow(clippy::too_many_arguments)]
    fn through_rail(
        &self,
        dy: &[[[f64; 3]; 2]],
        jac: &mut DMatrix<f64>,
        row: usize,
        c: usize,
        coefs: [f64; 3],
        cross_coef: f64,
        scale: f64,
    ) {
        let (g, chs, wheels) = (&self.g, self.chs, self.wheels);
        let Some(ch) = wheels[c].channel else { return };
        for c2 in 0..wheels.len() {
            let Some(ch2) = wheels[c2].channel else {
                continue;
            };
            for k2 in 0..2 {
                let pi2 = 2 * c2 + k2;
                if dy[pi2][0] == [0.0; 3] {
                    continue; // no contact candidate in this slot
                }
                for (col_off, d) in [(0usize, &dy[pi2][0]), (1, &dy[pi2][1])] {
                    let mut s = 0.0;
                    if c2 == partner(c) {
                        s += cross_coef * wheels[c].lateral_cross * d[1];
                    }
                    for a in 0..3 {
                        if coefs[a] == 0.0 {
                            continue;
                        }
                        let mut zsum = 0.0;
                        for bb in 0..3 {
                            zsum += g[(ch + a, ch2 + bb)] * d[bb];
                        }
                        if c2 == c {
                            zsum += chs[ch + a].compliance * d[a];
                        }
                        s += coefs[a] * zsum;
                    }
                    jac[(row, 3 * pi2 + col_off)] += scale * s;
                }
            }
        }
        for j in 0..self.n_gc {
            let s: f64 = (0..3).map(|a| coefs[a] * g[(ch + a, self.gap0 + j)]).sum();
            jac[(row, self.nn + j)] -= scale * s;
        }
    }
}

/// The unknowns, their residual and Jacobian, and the work arrays of one
/// step's iteration.
struct Work {
    x: DVector<f64>,
    jac: DMatrix<f64>,
    res: DVector<f64>,
    /// Channel loads and displacements.
    y: Vec<f64>,
    z: Vec<f64>,
    /// Per wheel (Q, Y).
    qy: Vec<(f64, f64)>,
    /// ∂(channel loads w, v, roll)/∂(N, Fy) per patch.
    dy: Vec<[[f64; 3]; 2]>,
    /// The generalised contact forces on the vehicle.
    gen_f: DVector<f64>,
    kt: DMatrix<f64>,
    ct: DMatrix<f64>,
    fnl: DVector<f64>,
}

/// What a step's iteration holds fixed: the predictor and the start of the
/// step, the frame terms, the vehicle's right-hand side.
struct Fixed {
    z_star: Vec<f64>,
    /// Each channel's displacement, velocity and acceleration at the start of the step.
    z_prev: Vec<(f64, f64, f64)>,
    qc: DVector<f64>,
    qcd: DVector<f64>,
    f_frame: DVector<f64>,
    r_v: DVector<f64>,
    k_qc: DVector<f64>,
}

/// The Aitken relaxation (Irons and Tuck) of the Newton steps from
/// [`SLOW_ITERATION`] on.
struct Relaxation {
    omega: f64,
    dx_prev: Option<DVector<f64>>,
}

impl FullMethod<'_> {
    /// The Newton iteration of a step (see the module docs). Returns the
    /// channel loads, the vehicle coordinates and per wheel (Q, Y).
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    pub(super) fn newton(
        &mut self,
        cols: &mut Columns,
        chs: &[Channel],
        wheels: &[WheelAt],
        u_star: &[f64],
        xv: f64,
        coef: Coefficients,
        s_v: &DMatrix<f64>,
        fast: Option<&DMatrix<f64>>,
    ) -> Result<(Vec<f64>, DVector<f64>, Vec<(f64, f64)>), SolverError> {
        let m = chs.len();
        let mut g = DMatrix::zeros(m, m);
        if self.track_active {
            cols.coupling(chs, &mut g);
        }
        let n_gc = self.gap_channels.len();
        let cp = Coupling {
            chs,
            wheels,
            g,
            n_gc,
            gap0: m - n_gc,
            nn: 3 * 2 * wheels.len(),
        };
        let fixed = self.fixed(chs, wheels, u_star, xv, &coef);
        let (nn, nv) = (cp.nn, self.vehicle.n_dof());
        let p = nn + n_gc;
        let mut patches = self.patches.clone();
        let mut w = self.work(&patches, &coef, m, p, nv);
        let q_scale = self
            .vehicle
            .wheelsets
            .iter()
            .flat_map(|w| w.static_loads)
            .fold(1e3f64, f64::max);
        // 1e-4 of the wheel load (about 10 N): the contact geometry and the
        // spin moment are lagged by one iterate, so the last digits converge
        // only linearly; 10 N is far below what any result is read to.
        let tol = 1e-4 * q_scale;
        let mut dphi = vec![0.0; n_gc];
        let mut relax = Relaxation {
            omega: 1.0,
            dx_prev: None,
        };
        for it in 1..=MAX_ITERATIONS {
            let qv = w.x.rows(p, nv).into_owned();
            let qdv =
                DVector::from_iterator(nv, (0..nv).map(|i| self.veh.velocity(&coef, i, qv[i])));
            self.loads(&cp, &fixed, &patches, &mut w);
            w.jac.as_mut_slice().fill(0.0);
            w.res.as_mut_slice().fill(0.0);
            let creep_change =
                self.contact_rows(&cp, &fixed, &mut patches, &mut w, &qv, &qdv, it, &coef)?;
            // Gap rows.
            gap_rows(
                self.track.gaps(),
                &w.z,
                &fixed.z_prev[cp.gap0..],
                &cp.g,
                cp.gap0,
                &coef,
                &w.x,
                nn,
                &mut w.res,
                &mut w.jac,
                &mut dphi,
            );
            for (j, d) in dphi.iter().enumerate() {
                let row = nn + j;
                for c2 in 0..wheels.len() {
                    let Some(ch2) = wheels[c2].channel else {
                        continue;
                    };
                    for k2 in 0..2 {
                        let pi2 = 2 * c2 + k2;
                        for (col_off, dyp) in [(0usize, &w.dy[pi2][0]), (1, &w.dy[pi2][1])] {
                            let s: f64 =
                                (0..3).map(|b| cp.g[(cp.gap0 + j, ch2 + b)] * dyp[b]).sum();
                            w.jac[(row, 3 * pi2 + col_off)] -= d * s;
                        }
                    }
                }
            }
            let (res_v, nonlinear_active) =
                self.vehicle_rows(&fixed, &patches, &mut w, &qv, &qdv, p, s_v, &coef);
            let res_f = (0..p).fold(0.0f64, |a, i| a.max(w.res[i].abs()));
            let tol_v = tol.max(1e-13 * (s_v.amax() * qv.amax() + fixed.r_v.amax()));
            if res_f <= tol && res_v <= tol_v && creep_change <= tol {
                for c in 0..wheels.len() {
                    self.n_prev[c] = self.n_force[c];
                    self.n_force[c] = [w.x[6 * c].max(0.0), w.x[6 * c + 3].max(0.0)];
                }
                for j in 0..n_gc {
                    self.f_gap[j] = w.x[nn + j];
                }
                self.patches = patches;
                self.stats.newton_iterations += it;
                self.stats.newton_max = self.stats.newton_max.max(it);
                return Ok((w.y, qv, w.qy));
            }
            let dx = self.solve(&patches, &w, nn, p, s_v, nonlinear_active, fast)?;
            relax.apply(it, dx, &mut w.x);
            for k in 0..2 * wheels.len() {
                w.x[3 * k] = w.x[3 * k].max(0.0);
            }
            if w.x.iter().any(|v| !v.is_finite()) {
                return Err(SolverError::BlowUp {
                    time: self.time,
                    step: self.step,
                    cause: "non-finite contact force".into(),
                });
            }
            if it == MAX_ITERATIONS {
                return Err(SolverError::Newton {
                    time: self.time,
                    step: self.step,
                    cause: format!(
                        "no convergence in {MAX_ITERATIONS} iterations (force residual {res_f:.3e} N, creep change {creep_change:.3e} N)"
                    ),
                });
            }
        }
        unreachable!("the loop returns")
    }

    /// What the step's iteration holds fixed. A wheel channel's
    /// displacement at the start of the step includes its compliance's
    /// share under the wheel's load of the last step (the rail's local
    /// bending between nodes; beyond an end the continuation's oscillator,
    /// with its velocity and acceleration), as the iterate's does
    /// ([`Self::kinematics`]): the rail's velocity under the wheel is then
    /// the rate of the same quantity, not the compliant displacement
    /// divided by the step.
    fn fixed(
        &self,
        chs: &[Channel],
        wheels: &[WheelAt],
        u_star: &[f64],
        xv: f64,
        coef: &Coefficients,
    ) -> Fixed {
        let s = &self.state;
        let mut z_star: Vec<f64> = chs.iter().map(|ch| ch.value(u_star)).collect();
        let mut z_prev: Vec<(f64, f64, f64)> = chs
            .iter()
            .map(|ch| (ch.value(&s.u), ch.value(&s.v), ch.value(&s.a)))
            .collect();
        let loads = wheels.iter().zip(&self.rail_loads).zip(&self.under);
        for (c, ((wa, load), under)) in loads.enumerate() {
            let Some(ch) = wa.channel else { continue };
            match wa.support {
                // Off the section: the continuation's oscillator, its
                // predicted displacement in `z*` and its state at the start.
                Some(cond) => {
                    z_star[ch] += cond.predicted;
                    let (u, v, a) = under.kinematics();
                    z_prev[ch].0 += u;
                    z_prev[ch].1 += v;
                    z_prev[ch].2 += a;
                }
                None => z_prev[ch].0 += chs[ch].compliance * load[0],
            }
            match wa.lateral_support {
                // Off the section: the lateral and roll oscillators (the
                // other wheel's share is quasi-static, in no rate).
                Some(cond) => {
                    for (i, (cond, under)) in cond.iter().zip(&self.under_lateral[c]).enumerate() {
                        z_star[ch + 1 + i] += cond.predicted;
                        let (u, v, a) = under.kinematics();
                        z_prev[ch + 1 + i].0 += u;
                        z_prev[ch + 1 + i].1 += v;
                        z_prev[ch + 1 + i].2 += a;
                    }
                }
                None => {
                    z_prev[ch + 1].0 += chs[ch + 1].compliance * load[1];
                    z_prev[ch + 2].0 += chs[ch + 2].compliance * load[2];
                }
            }
        }
        let (qc, qcd, f_frame) =
            super::frame::frame_terms(&self.options.geometry, self.vehicle, self.spec.speed, xv);
        let r_v = self.veh.rhs(coef, &self.vehicle.mass, &self.c_eff);
        let k_qc = &self.vehicle.stiffness * &qc + &self.vehicle.damping * &qcd;
        Fixed {
            z_star,
            z_prev,
            qc,
            qcd,
            f_frame,
            r_v,
            k_qc,
        }
    }

    /// The work arrays, and the initial guess: forces extrapolated; vehicle
    /// by its predictor.
    fn work(
        &self,
        patches: &[[Patch; 2]],
        coef: &Coefficients,
        m: usize,
        p: usize,
        nv: usize,
    ) -> Work {
        let nw = self.wheels.len();
        let nn = 6 * nw;
        let dim = p + nv;
        let mut x = DVector::zeros(dim);
        for c in 0..nw {
            for k in 0..2 {
                let b = 3 * (2 * c + k);
                x[b] = (2.0 * self.n_force[c][k] - self.n_prev[c][k]).max(0.0);
                x[b + 1] = patches[c][k].fy;
                x[b + 2] = patches[c][k].fx;
            }
        }
        for j in 0..p - nn {
            x[nn + j] = self.f_gap[j];
        }
        for i in 0..nv {
            x[p + i] = self.veh.predict(coef, i);
        }
        Work {
            x,
            jac: DMatrix::zeros(dim, dim),
            res: DVector::zeros(dim),
            y: vec![0.0; m],
            z: vec![0.0; m],
            qy: vec![(0.0, 0.0); nw],
            dy: vec![[[0.0f64; 3]; 2]; 2 * nw],
            gen_f: DVector::zeros(nv),
            kt: DMatrix::zeros(nv, nv),
            ct: DMatrix::zeros(nv, nv),
            fnl: DVector::zeros(nv),
        }
    }

    /// Loads from the unknowns and the current patch geometry: the channel
    /// loads `y`, the generalised forces on the wheelsets, `dy`, each
    /// wheel's (Q, Y); then the channel displacements `z = z* + G y`.
    fn loads(&self, cp: &Coupling<'_>, fixed: &Fixed, patches: &[[Patch; 2]], w: &mut Work) {
        let l_half = self.contact.half_spacing;
        let h = self.contact.head_height;
        let Work {
            x,
            y,
            z,
            qy,
            dy,
            gen_f,
            ..
        } = w;
        y.iter_mut().for_each(|v| *v = 0.0);
        gen_f.as_mut_slice().fill(0.0);
        for c in 0..cp.wheels.len() {
            let (ws_i, rail) = self.wheels[c];
            let side = rail.side();
            let d = &self.dofs[ws_i];
            let (mut fz_r, mut fy_r, mut mx_r) = (0.0, 0.0, 0.0);
            for k in 0..2 {
                let pi = 2 * c + k;
                let Some(cand) = patches[c][k].cand else {
                    dy[pi] = [[0.0; 3]; 2];
                    continue;
                };
                let b = 3 * pi;
                let (nk, fy, fx) = (x[b], x[b + 1], x[b + 2]);
                let (sg, cg) = cand.contact_angle.sin_cos();
                let fwy = fy * cg - nk * side * sg;
                let fwz = -side * fy * sg - nk * cg;
                let e_rail = side * cand.rail_lateral;
                let l_off = side * (l_half + cand.wheel_lateral);
                fz_r -= fwz;
                fy_r -= fwy;
                mx_r += -h * fwy - e_rail * fwz;
                // ∂(F_z,rail, F_y,rail, M_x,rail)/∂N and /∂F_y.
                dy[pi][0] = [cg, side * sg, h * side * sg + e_rail * cg];
                dy[pi][1] = [side * sg, -cg, -h * cg + e_rail * side * sg];
                gen_f[d.y] += fwy;
                gen_f[d.z] += fwz;
                gen_f[d.roll] += l_off * fwz - cand.rolling_radius * fwy;
                gen_f[d.yaw] += -l_off * fx + patches[c][k].mz * cg;
            }
            qy[c] = (fz_r, side * fy_r);
            if let Some(ch) = cp.wheels[c].channel {
                y[ch] = fz_r;
                y[ch + 1] = fy_r;
                y[ch + 2] = mx_r;
            }
        }
        for j in 0..cp.n_gc {
            y[cp.gap0 + j] = -x[cp.nn + j];
        }
        let m = cp.chs.len();
        for i in 0..m {
            z[i] = fixed.z_star[i]
                + if self.track_active {
                    (0..m).map(|k| cp.g[(i, k)] * y[k]).sum::<f64>()
                } else {
                    0.0
                };
        }
    }

    /// The rail head's pose and velocity under wheel `c` in the iterate.
    fn kinematics(
        &self,
        cp: &Coupling<'_>,
        fixed: &Fixed,
        w: &Work,
        c: usize,
        coef: &Coefficients,
    ) -> Kinematics {
        let (vs, h) = (self.spec.speed, self.contact.head_height);
        let wa = &cp.wheels[c];
        let (z, y, chs) = (&w.z, &w.y, cp.chs);
        let z_prev = &fixed.z_prev;
        let vel = |i: usize, val: f64| coef.velocity(val, z_prev[i].0, z_prev[i].1, z_prev[i].2);
        match wa.channel {
            Some(ch) => {
                let zw = z[ch] + chs[ch].compliance * y[ch];
                let across = cp.wheels[partner(c)].channel.map_or(0.0, |p| y[p + 1]);
                let (dl, dr) = (
                    chs[ch + 1].compliance * y[ch + 1] + wa.lateral_cross * across,
                    chs[ch + 2].compliance * y[ch + 2],
                );
                let (zl, zr) = (z[ch + 1] + dl, z[ch + 2] + dr);
                // The rate: the other wheel's quasi-static share has none.
                let (rl, rr) = (zl - wa.lateral_cross * across, zr);
                Kinematics {
                    rail: RailPose {
                        lateral: zl + h * zr + wa.irr_y.0,
                        vertical: zw + wa.irr_z.0,
                        roll: zr,
                    },
                    rail_rate: [
                        vel(ch + 1, rl) + h * vel(ch + 2, rr) + vs * wa.irr_y.1,
                        vel(ch, zw) + vs * wa.irr_z.1,
                        vel(ch + 2, rr),
                    ],
                }
            }
            None => Kinematics {
                rail: RailPose {
                    lateral: wa.irr_y.0,
                    vertical: wa.irr_z.0,
                    roll: 0.0,
                },
                rail_rate: [vs * wa.irr_y.1, vs * wa.irr_z.1, 0.0],
            },
        }
    }

    /// The normal and creep rows of every wheel's two slots; returns the
    /// largest change of a creep force from the last iterate.
    #[allow(clippy::too_many_arguments)]
    fn contact_rows(
        &self,
        cp: &Coupling<'_>,
        fixed: &Fixed,
        patches: &mut [[Patch; 2]],
        w: &mut Work,
        qv: &DVector<f64>,
        qdv: &DVector<f64>,
        it: usize,
        coef: &Coefficients,
    ) -> Result<f64, SolverError> {
        let mut creep_change = 0.0f64;
        for c in 0..cp.wheels.len() {
            let (ws_i, rail) = self.wheels[c];
            let ws = &self.vehicle.wheelsets[ws_i];
            let d = &self.dofs[ws_i];
            let wa = &cp.wheels[c];
            let kin = self.kinematics(cp, fixed, w, c, coef);
            let pose = WheelsetPose {
                lateral: qv[d.y],
                vertical: qv[d.z] + self.v_ref[c],
                roll: qv[d.roll],
            };
            let (st, cands) = self.contact.tables[ws_i]
                .query(rail, &pose, &kin.rail)
                .map_err(|e| SolverError::BlowUp {
                    time: self.time,
                    step: self.step,
                    cause: format!(
                        "wheelset {} {} wheel: {e} (flange climbing or derailment)",
                        ws.name,
                        rail.name()
                    ),
                })?;
            let kappa = self.options.geometry.curvature_at(wa.s);
            for (k, cand) in [cands.tread, cands.flange].into_iter().enumerate() {
                let pi = 2 * c + k;
                // A candidate that appears or disappears between the
                // tabulated states (the birth of a second gap minimum) is
                // a jump; from the third iterate on, each slot keeps the
                // presence it had, with its last geometry if the table
                // drops it, so the iteration does not cycle at the jump.
                let cand = match (cand, patches[c][k].cand, it >= 3) {
                    (None, Some(old), true) => Some(old),
                    (Some(_), None, true) => None,
                    (cand, _, _) => cand,
                };
                let (rn, ry, rx) = (3 * pi, 3 * pi + 1, 3 * pi + 2);
                for r in [rn, ry, rx] {
                    w.jac[(r, r)] += 1.0;
                }
                let Some(cand) = cand else {
                    w.res[rn] = w.x[rn];
                    w.res[ry] = w.x[ry];
                    w.res[rx] = w.x[rx];
                    creep_change = creep_change
                        .max(patches[c][k].fy.abs())
                        .max(patches[c][k].fx.abs());
                    patches[c][k] = Patch::default();
                    continue;
                };
                let slot = Slot {
                    c,
                    k,
                    cand,
                    st,
                    pose,
                    kin,
                    kappa,
                };
                let patch = self.slot_rows(cp, w, &slot, qv, qdv, coef);
                let old = &patches[c][k];
                creep_change = creep_change
                    .max((patch.fx - old.fx).abs())
                    .max((patch.fy - old.fy).abs());
                patches[c][k] = patch;
            }
        }
        Ok(creep_change)
    }

    /// The normal row and the two creep rows of one slot with a contact
    /// candidate; returns the slot's new patch.
    fn slot_rows(
        &self,
        cp: &Coupling<'_>,
        w: &mut Work,
        slot: &Slot,
        qv: &DVector<f64>,
        qdv: &DVector<f64>,
        coef: &Coefficients,
    ) -> Patch {
        self.normal_row(cp, w, slot);
        let (patch, dc) = self.creep_rows(w, slot, qv, qdv);
        self.creep_gradients(cp, w, slot, &dc, coef);
        patch
    }

    /// The normal row `N − C_H δ^1.5` of a slot, `δ` its normal approach.
    fn normal_row(&self, cp: &Coupling<'_>, w: &mut Work, slot: &Slot) {
        let l_half = self.contact.half_spacing;
        let h = self.contact.head_height;
        let Slot { c, k, cand, st, .. } = *slot;
        let (ws_i, rail) = self.wheels[c];
        let side = rail.side();
        let ws = &self.vehicle.wheelsets[ws_i];
        let d = &self.dofs[ws_i];
        let rn = 3 * (2 * c + k);
        let p = cp.nn + cp.n_gc;
        let (sg, cg) = cand.contact_angle.sin_cos();
        let tg = sg / cg;
        let ew = cand.wheel_lateral;
        let delta = (st.vertical - cand.gap) * cg;
        let (nt, dn) = if delta > 0.0 {
            let sq = delta.sqrt();
            (cand.c_h * delta * sq, 1.5 * cand.c_h * sq)
        } else {
            (0.0, 0.0)
        };
        w.res[rn] = w.x[rn] - nt;
        // dδ = cos γ (d vert + tan γ d lat + η_w dθ); vert = z + sLφ − R_vert,
        // lat = s(y − r₀φ − R_lat), θ = s(φ − R_roll).
        w.jac[(rn, p + d.z)] -= dn * cg;
        w.jac[(rn, p + d.y)] -= dn * cg * tg * side;
        w.jac[(rn, p + d.roll)] -= dn * cg * (side * l_half - tg * side * ws.radius + ew * side);
        cp.through_rail(
            &w.dy,
            &mut w.jac,
            rn,
            c,
            [-cg, -cg * tg * side, -cg * (tg * side * h + ew * side)],
            -cg * tg * side,
            -dn,
        );
    }

    /// The vehicle rows `S_v q − r_v − F_static − Σ F_c + K q_c + C q̇_c −
    /// F_frame − f_nl = 0` and their columns of the contact forces. Returns
    /// the vehicle residual's largest entry and whether a nonlinear
    /// element is engaged.
    #[allow(clippy::too_many_arguments)]
    fn vehicle_rows(
        &self,
        fixed: &Fixed,
        patches: &[[Patch; 2]],
        w: &mut Work,
        qv: &DVector<f64>,
        qdv: &DVector<f64>,
        p: usize,
        s_v: &DMatrix<f64>,
        coef: &Coefficients,
    ) -> (f64, bool) {
        let mut rv = s_v * qv - &fixed.r_v - &self.vehicle.static_contact_load - &w.gen_f
            + &fixed.k_qc
            - &fixed.f_frame;
        w.kt.as_mut_slice().fill(0.0);
        let mut nonlinear_active = false;
        if let Some(nl) = &self.vehicle.nonlinear {
            let qa = qv + &fixed.qc;
            let qda = qdv + &fixed.qcd;
            nonlinear_active = suspension(
                nl.as_ref(),
                &qa,
                &qda,
                coef.a1,
                &mut rv,
                &mut w.fnl,
                &mut w.kt,
                &mut w.ct,
            );
        }
        vehicle_block(p, &rv, s_v, &w.kt, &mut w.res, &mut w.jac);
        // ∂(−gen)/∂(N, Fy, Fx).
        let l_half = self.contact.half_spacing;
        for c in 0..self.wheels.len() {
            let (ws_i, rail) = self.wheels[c];
            let side = rail.side();
            let d = &self.dofs[ws_i];
            for k in 0..2 {
                let Some(cand) = patches[c][k].cand else {
                    continue;
                };
                let (sg, cg) = cand.contact_angle.sin_cos();
                let l_off = side * (l_half + cand.wheel_lateral);
                let r_k = cand.rolling_radius;
                let b = 3 * (2 * c + k);
                let jac = &mut w.jac;
                // N: fwy = −s sg N, fwz = −cg N.
                jac[(p + d.y, b)] += side * sg;
                jac[(p + d.z, b)] += cg;
                jac[(p + d.roll, b)] -= l_off * (-cg) - r_k * (-side * sg);
                // Fy: fwy = cg Fy, fwz = −s sg Fy.
                jac[(p + d.y, b + 1)] -= cg;
                jac[(p + d.z, b + 1)] -= -side * sg;
                jac[(p + d.roll, b + 1)] -= l_off * (-side * sg) - r_k * cg;
                // Fx: yaw moment −l Fx.
                jac[(p + d.yaw, b + 2)] -= -l_off;
            }
        }
        (rv.amax(), nonlinear_active)
    }

    /// The Newton step. Unknowns of slots without a contact candidate are
    /// trivial rows (`x ← 0`): it is solved only for the active ones, the
    /// gaps and the vehicle, with the vehicle block eliminated by its
    /// inverse where there is one: `S_v`'s, or that of `S_v + K_t` with the
    /// suspension tangents, kept while the block does not change.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &mut self,
        patches: &[[Patch; 2]],
        w: &Work,
        nn: usize,
        p: usize,
        s_v: &DMatrix<f64>,
        nonlinear_active: bool,
        fast: Option<&DMatrix<f64>>,
    ) -> Result<DVector<f64>, SolverError> {
        let (jac, res) = (&w.jac, &w.res);
        let nv = s_v.nrows();
        let dim = p + nv;
        let singular = || SolverError::Newton {
            time: self.time,
            step: self.step,
            cause: "singular Jacobian (a wheel or body that nothing holds)".into(),
        };
        let active: Vec<usize> = (0..p)
            .filter(|&i| i >= nn || patches[(i / 3) / 2][(i / 3) % 2].cand.is_some())
            .collect();
        let pa = active.len();
        let mut dx = DVector::zeros(dim);
        for i in 0..nn {
            if !active.contains(&i) {
                dx[i] = res[i];
            }
        }
        let a = DMatrix::from_fn(pa, pa, |r, c| jac[(active[r], active[c])]);
        let b = DMatrix::from_fn(pa, nv, |r, c| jac[(active[r], p + c)]);
        let cm = DMatrix::from_fn(nv, pa, |r, c| jac[(p + r, active[c])]);
        let r1 = DVector::from_fn(pa, |r, _| res[active[r]]);
        let r2 = res.rows(p, nv).into_owned();
        let block_inv = if nonlinear_active {
            let block = s_v + &w.kt;
            if !matches!(&self.block_inverse, Some((b, _)) if *b == block) {
                self.block_inverse = block.clone().try_inverse().map(|inv| (block, inv));
            }
            self.block_inverse.as_ref().map(|(_, inv)| inv)
        } else {
            fast
        };
        let s = jac.view((p, p), (nv, nv));
        let e = block_inv.map(|inv| inv * &cm);
        let vehicle = match (block_inv, &e) {
            (Some(inverse), Some(e)) => Vehicle::Eliminate {
                e: e.as_view(),
                inverse,
            },
            _ => Vehicle::Whole,
        };
        let (dx1, dx2) = block_solve(
            a.as_view(),
            b.as_view(),
            cm.as_view(),
            s,
            r1.as_view(),
            r2.as_view(),
            vehicle,
        )
        .ok_or_else(singular)?;
        for (r, &i) in active.iter().enumerate() {
            dx[i] = dx1[r];
        }
        dx.rows_mut(p, nv).copy_from(&dx2);
        Ok(dx)
    }
}

/// One slot with a contact candidate in an iterate.
#[derive(Clone, Copy)]
struct Slot {
    c: usize,
    k: usize,
    cand: crate::contact::geometry::ContactCandidate,
    st: crate::contact::geometry::PairState,
    pose: WheelsetPose,
    kin: Kinematics,
    kappa: f64,
}

impl Relaxation {
    /// Applies the Newton step `dx` to `x`. The contact geometry is lagged
    /// by one iterate; where it turns fast with the lateral position (deep
    /// in the flange root) the lag makes the iteration overshoot and
    /// alternate. From the slow iterate on, the steps are relaxed by
    /// Aitken's factor (Irons and Tuck), which damps the alternation; the
    /// solution is the same fixed point.
    fn apply(&mut self, it: usize, dx: DVector<f64>, x: &mut DVector<f64>) {
        if it >= SLOW_ITERATION {
            if let Some(prev) = &self.dx_prev {
                let diff: DVector<f64> = &dx - prev;
                let dd = diff.norm_squared();
                if dd > 0.0 {
                    self.omega = (-self.omega * prev.dot(&diff) / dd).clamp(0.1, 1.0);
                }
            }
            x.axpy(-self.omega, &dx, 1.0);
            self.dx_prev = Some(dx);
        } else {
            *x -= &dx;
        }
    }
}
