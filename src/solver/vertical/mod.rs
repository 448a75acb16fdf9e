//! Vertical vehicle-track dynamics in the time domain (seed sections 4-7.2):
//! the vertical method over the shared core ([`super::run`]).
//!
//! # Equations
//!
//! Track (flexible, [`crate::track`], or the moving-track baseline,
//! [`super::moving_track`]):
//!
//! ```text
//! M ü + C u̇ + K u = f_g + Σ_c n_c Q_c − Σ_j e_j F_j
//! ```
//!
//! with `n_c` the shape-function vector of wheel `c` at its position between
//! two rail nodes (seed section 4 a-b), `Q_c` its normal force, `e_j` the end
//! displacement vector of voided sleeper end `j` and `F_j` its gap-law force.
//! Vehicle ([`super::vehicle`]):
//! `M_v q̈ + C_v q̇ + K_v q − f_nl = Σ_c d_c (Q_c,0 − Q_c)`.
//! Contact: `Q_c = H(δ_c)`, `δ_c = d_c·q + z_c,ref − (n_c·u + c_c Q_c) − r_c(x_c)`,
//! with `c_c` the rail's local compliance under the wheel inside its element
//! (see [`crate::track::beam`]), `r_c` the rail irregularity, and
//! `z_c,ref` the wheel's static approach. Off the flexible section the rail
//! is rigid (`n_c·u = 0`, seed section 5).
//!
//! # Integration
//!
//! Newmark average acceleration (β = 1/4, γ = 1/2) at a fixed step on both
//! track and vehicle. The constant effective track matrix
//! `S = K + a0 M + a1 C` is factored once. Each step:
//!
//! 1. the linear predictor `u* = S⁻¹ r` (one solve);
//! 2. the few nonlinear channels (the wheels on the flexible rail and the
//!    voided sleeper ends) are condensed exactly onto a small dense system:
//!    `z = z* + G y`, `G_ij = b_iᵀ S⁻¹ b_j`, with the columns `S⁻¹ e_k`
//!    computed once per degree of freedom when a wheel first reaches it and
//!    cached;
//! 3. a Newton iteration on the unknown contact forces, gap forces and the
//!    vehicle coordinates (`(n_c + n_g + n_v)` unknowns);
//! 4. `u = u* + Σ y_i S⁻¹ b_i` from the cached columns (no second solve).
//!
//! The initial state is the static equilibrium of the whole system (the same
//! Newton system with the static scheme on `K`), so at zero speed nothing
//! moves. A NaN, a divergence or a Newton failure stops the run with the
//! time, step and cause.
//!
//! # Energy
//!
//! With [`VerticalOptions::energy`] the method keeps the energy balance:
//! the track's and vehicle's kinetic and strain energy, the closed gaps',
//! the contact springs' and the local compliances' energy, against the work
//! of the constant-speed constraint `−∫ Σ Q V (w' + r') dt` (with `½ Q² ċ`
//! for the local compliance that changes as the wheel moves through its
//! element).

mod energy;
mod wheels;

use super::condense::{Channel, Columns};
use super::contact_law::NormalSpring;
use super::error::{MAX_ITERATIONS, SolverError};
use super::newton::{Vehicle, block_solve, gap_rows, suspension, vehicle_block};
use super::problem::{RunSpec, TrackRef, VerticalOptions};
use super::record::{Channels, EnergySample, Method, WheelSample};
use super::scheme::Coefficients;
use super::state::{TrackState, VehicleState};
use super::stats::Stats;
use super::support::{Condensed, MovingSupport, SupportState};
use super::vehicle::VehicleInput;
use crate::frame::Rail;
use crate::quantity::Quantity;
use crate::sparse::{Ordering, SpdFactor, SymPair, add_scaled};
use crate::track::model::RailPoint;
use nalgebra::{DMatrix, DVector};

/// One wheel's contact in the current step.
#[derive(Clone, Copy, Debug)]
struct WheelState {
    /// Index of its channel in the step's channel list, if on the flexible
    /// rail or on its static continuation beyond an end.
    channel: Option<usize>,
    /// Where it stands on the flexible rail.
    point: Option<RailPoint>,
    /// The rail under it (the flexible rail's or the continuation's
    /// channel; none on rigid or moving track), and, off the flexible rail,
    /// the rate of its compliance along x (m/N per m).
    rail: Option<(Channel, f64)>,
    x: f64,
    /// The rail-top irregularity and its slope; off the section it
    /// includes `level`.
    irregularity: (f64, f64),
    /// The static level of the rail under the wheel off the section, m.
    level: f64,
    /// Off the section on elastic ends: the condensed oscillator of the
    /// continuation under it ([`super::support`]).
    support: Option<Condensed>,
}

/// The vertical method.
pub struct VerticalMethod<'a> {
    track: TrackRef<'a>,
    vehicle: &'a VehicleInput,
    spec: RunSpec,
    options: VerticalOptions,
    coef: Coefficients,
    /// The factored effective matrix and its cached columns (taken out of
    /// the struct while a step uses it).
    dynamic: Option<Columns>,
    state: TrackState,
    veh: VehicleState,
    /// Contact springs per wheel (dynamic vehicles).
    springs: Vec<NormalSpring>,
    /// Wheel height reference (static approach), m.
    z_ref: Vec<f64>,
    /// Current contact forces per wheel, N.
    q_force: Vec<f64>,
    /// Current gap forces, N.
    f_gap: Vec<f64>,
    /// Contact and gap forces one step earlier (for the initial guess).
    q_force_prev: Vec<f64>,
    f_gap_prev: Vec<f64>,
    gap_channels: Vec<Channel>,
    /// Wheel positions in the vehicle frame with their rails, and wheelsets.
    wheel_pos: Vec<(f64, Rail)>,
    wheel_set: Vec<usize>,
    /// Depth of the rigid rail under each wheel off the flexible section, m
    /// ([`crate::track::TrackModel::off_section_levels`]), beyond the
    /// continuation's reach.
    off_level: Vec<f64>,
    /// Static wheel loads, N.
    static_q: Vec<f64>,
    /// The continuation's moving mass under the wheels off the section
    /// (elastic ends), and its state under each wheel.
    support: Option<MovingSupport>,
    under: Vec<SupportState>,
    /// `S_v⁻¹ D` (D: the wheel directions as columns) for the block
    /// elimination of the vehicle in Newton steps without active nonlinear
    /// elements, and `S_v⁻¹`.
    fast: Option<(DMatrix<f64>, DMatrix<f64>)>,
    time: f64,
    step: usize,
    stats: Stats,
    /// Mass and damping on one pattern for the fused right-hand side.
    mc: SymPair,
    s_v: DMatrix<f64>,
    /// The wheels after the last step, and as the recorder reads them.
    located: Vec<WheelState>,
    samples: Vec<WheelSample>,
    /// The energy balance: work put in so far, and the power of the last step.
    work_in: f64,
    last_power: f64,
}

impl<'a> VerticalMethod<'a> {
    /// Sets up the run and solves the initial static equilibrium.
    pub fn new(
        track: TrackRef<'a>,
        vehicle: &'a VehicleInput,
        spec: RunSpec,
        options: VerticalOptions,
    ) -> Result<Self, SolverError> {
        spec.check()?;
        let n_wheels = vehicle.wheel_positions().len();
        if let (VehicleInput::Dynamic(_), true) =
            (vehicle, options.hertz_constants.len() != n_wheels)
        {
            return Err(SolverError::Setup(format!(
                "{} Hertz constants for {n_wheels} wheels",
                options.hertz_constants.len()
            )));
        }
        if let TrackRef::Moving(m) = track {
            let ws = vehicle
                .wheelsets()
                .iter()
                .copied()
                .max()
                .map_or(0, |w| w + 1);
            if m.wheelsets < ws {
                return Err(SolverError::Setup(format!(
                    "the moving track has {} wheelset blocks for {ws} wheelsets",
                    m.wheelsets
                )));
            }
        }
        let n = track.n_dof();
        let (mm, cm, km) = track.matrices();
        let coef = spec.scheme.coefficients(spec.dt);
        let s = add_scaled(
            &add_scaled(km, mm, coef.a0, "effective")?,
            cm,
            coef.a1,
            "effective",
        )?;
        let dynamic = Some(Columns::new(SpdFactor::with_ordering(
            &s,
            "effective track",
            Ordering::Twisted,
        )?));

        let (nv, springs, z_ref, q0): (usize, Vec<NormalSpring>, Vec<f64>, Vec<f64>) = match vehicle
        {
            VehicleInput::Dynamic(v) => {
                let springs: Vec<NormalSpring> = v
                    .wheels
                    .iter()
                    .zip(&options.hertz_constants)
                    .map(|(w, &c_h)| NormalSpring {
                        law: options.contact,
                        c_h,
                        q0: w.static_load,
                    })
                    .collect();
                let z_ref = springs.iter().map(|s| s.static_approach()).collect();
                let q0 = v.wheels.iter().map(|w| w.static_load).collect();
                (v.n_dof(), springs, z_ref, q0)
            }
            VehicleInput::MovingForces { forces, .. } => {
                (0, vec![], vec![], forces.iter().map(|f| f.force).collect())
            }
        };
        let gap_channels: Vec<Channel> = track.gaps().iter().map(Channel::from_gap).collect();
        let s_v = vehicle_effective(vehicle, &coef);
        let fast = match vehicle {
            VehicleInput::Dynamic(v) if v.n_dof() > 0 => s_v.clone().try_inverse().map(|inv| {
                let d = DMatrix::from_columns(
                    &v.wheels
                        .iter()
                        .map(|w| w.direction.clone())
                        .collect::<Vec<_>>(),
                );
                (&inv * d, inv)
            }),
            _ => None,
        };
        let wheel_pos = vehicle.wheel_positions();
        let off_level = match track {
            TrackRef::Flexible(m) => {
                let loaded: Vec<(f64, Rail, f64)> = wheel_pos
                    .iter()
                    .zip(&q0)
                    .map(|(&(x, rail), &q)| (x, rail, q))
                    .collect();
                m.off_section_levels(&loaded)
            }
            TrackRef::Moving(_) => vec![0.0; wheel_pos.len()],
        };
        let static_q = q0.clone();
        let support = match track {
            TrackRef::Flexible(m) => m.continuation().map(|w| MovingSupport::of(&w)),
            TrackRef::Moving(_) => None,
        };
        let samples = wheel_pos
            .iter()
            .map(|&(x, rail)| WheelSample {
                x: spec.start_x + x,
                rail,
                point: None,
                q: 0.0,
                y: 0.0,
                pressure: 0.0,
            })
            .collect();
        let mut sim = VerticalMethod {
            track,
            vehicle,
            spec,
            options,
            coef,
            dynamic,
            state: TrackState::at_rest(vec![0.0; n]),
            veh: VehicleState::at_rest(DVector::zeros(nv)),
            springs,
            z_ref,
            q_force_prev: q0.clone(),
            q_force: q0,
            f_gap: vec![0.0; track.gaps().len()],
            f_gap_prev: vec![0.0; track.gaps().len()],
            gap_channels,
            wheel_pos,
            wheel_set: vehicle.wheelsets(),
            off_level,
            static_q,
            support,
            under: vec![SupportState::default(); n_wheels],
            fast,
            time: 0.0,
            step: 0,
            stats: Stats {
                track_dofs: n,
                vehicle_dofs: nv,
                ..Default::default()
            },
            mc: SymPair::new(mm, cm),
            s_v,
            located: Vec::new(),
            samples,
            work_in: 0.0,
            last_power: 0.0,
        };
        sim.initial_equilibrium()?;
        Ok(sim)
    }

    /// Solves the static equilibrium of the coupled system at t = 0.
    fn initial_equilibrium(&mut self) -> Result<(), SolverError> {
        let (_, _, km) = self.track.matrices();
        let mut stat = Columns::new(SpdFactor::new(km, "track stiffness")?);
        let mut chs = Vec::new();
        let xv = self.spec.position(0.0);
        let coef = Coefficients::statics();
        let wheels = self.locate(xv, &mut chs, &coef);
        chs.extend(self.gap_channels.iter().copied());
        let mut u_star = self.track.gravity().to_vec();
        stat.factor.solve_in_place(&mut u_star);
        let s_v = vehicle_effective(self.vehicle, &coef);
        let r_v = DVector::zeros(self.veh.q.len());
        let (y, q, iters) =
            self.newton(&mut stat, &chs, &wheels, &u_star, &coef, &s_v, &r_v, true)?;
        let mut u = u_star;
        stat.add_responses(&chs, &y, &mut u);
        self.state.u = u;
        self.veh.q = q;
        self.stats.newton_iterations += iters;
        self.advance_supports(&wheels, &coef);
        self.located = wheels;
        Ok(())
    }
}

/// The unknowns and the work arrays of one step's Newton iteration.
struct System<'s> {
    chs: &'s [Channel],
    wheels: &'s [WheelState],
    g: DMatrix<f64>,
    z_star: Vec<f64>,
    /// Gap kinematics at the start of the step.
    gap_prev: Vec<(f64, f64, f64)>,
    /// Contact unknowns (wheels of a dynamic vehicle), first gap unknown,
    /// first vehicle unknown.
    nq: usize,
    p: usize,
    gap0: usize,
    x: DVector<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    jac: DMatrix<f64>,
    res: DVector<f64>,
}

impl System<'_> {
    /// The channel loads `y` from the unknowns: `+Q` for contacts (the
    /// given `q_force` for moving forces), `−F` for gaps; then `z = z* + G y`.
    fn displacements(&mut self, q_force: &[f64]) {
        let m = self.chs.len();
        self.loads(q_force);
        for i in 0..m {
            self.z[i] = self.z_star[i] + (0..m).map(|k| self.g[(i, k)] * self.y[k]).sum::<f64>();
        }
    }

    fn loads(&mut self, q_force: &[f64]) {
        let n_gc = self.p - self.nq;
        for c in 0..self.wheels.len() {
            if let Some(ch) = self.wheels[c].channel {
                self.y[ch] = if self.nq > 0 { self.x[c] } else { q_force[c] };
            }
        }
        for j in 0..n_gc {
            self.y[self.gap0 + j] = -self.x[self.nq + j];
        }
    }
}

impl VerticalMethod<'_> {
    /// The Newton iteration of one step. Returns the channel loads `y`
    /// (`+Q` for contacts, `−F` for gaps, in channel order), the vehicle
    /// coordinates and the iteration count; updates `q_force`, `f_gap`.
    ///
    /// Unknowns `x = [Q (dynamic vehicles) | F | q]`; residuals
    /// `R_Q = Q − H(δ)`, `R_F = F − Φ(z, ż)`, `R_q = S_v q − r_v + D (Q − Q₀) − f_nl`.
    /// Converged when every force residual is below 1e-9 of the largest
    /// wheel load (and the vehicle residual likewise); the residual is tested
    /// before each linear solve, so a converged state costs no extra solve.
    #[allow(clippy::too_many_arguments)]
    fn newton(
        &mut self,
        cols: &mut Columns,
        chs: &[Channel],
        wheels: &[WheelState],
        u_star: &[f64],
        coef: &Coefficients,
        s_v: &DMatrix<f64>,
        r_v: &DVector<f64>,
        initial: bool,
    ) -> Result<(Vec<f64>, DVector<f64>, usize), SolverError> {
        let mut sys = self.system(cols, chs, wheels, u_star, coef, initial);
        let (nq, p) = (sys.nq, sys.p);
        let nv = self.veh.q.len();
        let dim = p + nv;
        let q_scale = self.q_force.iter().fold(1e3f64, |a, q| a.max(q.abs()));
        let tol = 1e-9 * q_scale;
        let mut kt = DMatrix::zeros(nv, nv);
        let mut ct = DMatrix::zeros(nv, nv);
        let mut fnl = DVector::zeros(nv);
        let mut qd = DVector::zeros(nv);
        let mut dphi = vec![0.0; self.gap_channels.len()];
        for it in 1..=MAX_ITERATIONS {
            sys.displacements(&self.q_force);
            sys.jac.as_mut_slice().fill(0.0);
            self.contact_rows(&mut sys, it, initial);
            let gaps = self.track.gaps();
            gap_rows(
                gaps,
                &sys.z,
                &sys.gap_prev,
                &sys.g,
                sys.gap0,
                coef,
                &sys.x,
                nq,
                &mut sys.res,
                &mut sys.jac,
                &mut dphi,
            );
            for (j, d) in dphi.iter().enumerate() {
                for c in 0..nq {
                    if let Some(ch) = wheels[c].channel {
                        sys.jac[(nq + j, c)] -= d * sys.g[(sys.gap0 + j, ch)];
                    }
                }
            }
            // Vehicle.
            let mut nonlinear_active = false;
            let mut res_v = 0.0f64;
            if let Some(v) = self.vehicle.dynamics() {
                let q = sys.x.rows(p, nv);
                let mut rv = s_v * q - r_v;
                for c in 0..wheels.len() {
                    rv.axpy(
                        sys.x[c] - v.wheels[c].static_load,
                        &v.wheels[c].direction,
                        1.0,
                    );
                }
                kt.as_mut_slice().fill(0.0);
                if let Some(nl) = &v.nonlinear {
                    for i in 0..nv {
                        qd[i] = self.veh.velocity(coef, i, q[i]);
                    }
                    let qo = q.into_owned();
                    nonlinear_active = suspension(
                        nl.as_ref(),
                        &qo,
                        &qd,
                        coef.a1,
                        &mut rv,
                        &mut fnl,
                        &mut kt,
                        &mut ct,
                    );
                }
                vehicle_block(p, &rv, s_v, &kt, &mut sys.res, &mut sys.jac);
                for i in 0..nv {
                    res_v = res_v.max(rv[i].abs());
                    for c in 0..wheels.len() {
                        sys.jac[(p + i, c)] = v.wheels[c].direction[i];
                    }
                }
            }
            let res_f = (0..p).fold(0.0f64, |a, i| a.max(sys.res[i].abs()));
            // The vehicle residual balances terms of order a0·m·q: its
            // round-off floor is about 1e-15 of those, not of the wheel load.
            let tol_v = tol.max(1e-13 * (s_v.amax() * sys.x.rows(p, nv).amax() + r_v.amax()));
            if res_f <= tol && res_v <= tol_v {
                sys.loads(&self.q_force);
                let x = &sys.x;
                for j in 0..p - nq {
                    self.f_gap_prev[j] = self.f_gap[j];
                    self.f_gap[j] = x[nq + j];
                }
                for c in 0..nq {
                    self.q_force_prev[c] = self.q_force[c];
                    self.q_force[c] = x[c];
                }
                return Ok((sys.y, x.rows(p, nv).into_owned(), it));
            }
            let singular = || SolverError::Newton {
                time: self.time,
                step: self.step,
                cause: "singular Jacobian (a wheel or body that nothing holds)".into(),
            };
            let jac = &sys.jac;
            let vehicle = match (&self.fast, initial || nonlinear_active) {
                // Block elimination of the vehicle: its block is S_v and
                // its coupling to the forces the constant directions D.
                (Some((e, sv_inv)), false) => Vehicle::Eliminate {
                    e: e.as_view(),
                    inverse: sv_inv,
                },
                _ => Vehicle::Whole,
            };
            let (dx1, dx2) = block_solve(
                jac.view((0, 0), (p, p)),
                jac.view((0, p), (p, nv)),
                jac.view((p, 0), (nv, p)),
                jac.view((p, p), (nv, nv)),
                sys.res.rows(0, p),
                sys.res.rows(p, nv),
                vehicle,
            )
            .ok_or_else(singular)?;
            let mut dx = DVector::zeros(dim);
            dx.rows_mut(0, p).copy_from(&dx1);
            dx.rows_mut(p, nv).copy_from(&dx2);
            sys.x -= &dx;
            if sys.x.iter().any(|v| !v.is_finite()) {
                return Err(SolverError::BlowUp {
                    time: self.time,
                    step: self.step,
                    cause: "non-finite contact or gap force".into(),
                });
            }
        }
        Err(SolverError::Newton {
            time: self.time,
            step: self.step,
            cause: format!("no convergence in {MAX_ITERATIONS} iterations"),
        })
    }

    /// The Newton system of a step: the coupling `G` of the channels, the
    /// predicted displacements, and the initial guess: forces extrapolated
    /// linearly in time, the vehicle by its constant-acceleration
    /// prediction (the static solve starts from the current state).
    fn system<'s>(
        &self,
        cols: &mut Columns,
        chs: &'s [Channel],
        wheels: &'s [WheelState],
        u_star: &[f64],
        coef: &Coefficients,
        initial: bool,
    ) -> System<'s> {
        let m = chs.len();
        let mut g = DMatrix::zeros(m, m);
        cols.coupling(chs, &mut g);
        let z_star: Vec<f64> = chs.iter().map(|c| c.value(u_star)).collect();
        let n_gc = self.gap_channels.len();
        let s = &self.state;
        let gap_prev: Vec<(f64, f64, f64)> = self
            .gap_channels
            .iter()
            .map(|c| (c.value(&s.u), c.value(&s.v), c.value(&s.a)))
            .collect();
        let nw = wheels.len();
        let nq = if self.vehicle.dynamics().is_some() {
            nw
        } else {
            0
        };
        let nv = self.veh.q.len();
        let p = nq + n_gc;
        let dim = p + nv;
        let mut x = DVector::zeros(dim);
        for c in 0..nq {
            x[c] = if initial {
                self.q_force[c]
            } else {
                2.0 * self.q_force[c] - self.q_force_prev[c]
            };
        }
        for j in 0..n_gc {
            x[nq + j] = if initial {
                self.f_gap[j]
            } else {
                (2.0 * self.f_gap[j] - self.f_gap_prev[j]).max(0.0)
            };
        }
        if !initial {
            for i in 0..nv {
                x[p + i] = self.veh.predict(coef, i);
            }
        } else {
            for i in 0..nv {
                x[p + i] = self.veh.q[i];
            }
        }
        System {
            chs,
            wheels,
            g,
            z_star,
            gap_prev,
            nq,
            p,
            gap0: m - n_gc,
            x,
            y: vec![0.0; m],
            z: vec![0.0; m],
            jac: DMatrix::zeros(dim, dim),
            res: DVector::zeros(dim),
        }
    }

    /// The contact rows `R_Q = Q − H(δ)` of a dynamic vehicle's wheels.
    fn contact_rows(&self, sys: &mut System<'_>, it: usize, initial: bool) {
        let Some(v) = self.vehicle.dynamics() else {
            return;
        };
        let (nq, p, gap0) = (sys.nq, sys.p, sys.gap0);
        let n_gc = p - nq;
        let nv = self.veh.q.len();
        let (chs, wheels) = (sys.chs, sys.wheels);
        let nw = wheels.len();
        let (x, z, g) = (&sys.x, &sys.z, &sys.g);
        let (jac, res) = (&mut sys.jac, &mut sys.res);
        for c in 0..nw {
            let w = &v.wheels[c];
            let ws = &wheels[c];
            let zr = ws
                .channel
                .map_or(0.0, |ch| z[ch] + chs[ch].compliance * x[c]);
            let zw = (0..nv).map(|i| w.direction[i] * x[p + i]).sum::<f64>() + self.z_ref[c];
            let delta = zw - zr - ws.irregularity.0;
            // The static solve starts from the vehicle resting on
            // rigid track; its first iterations use the Hertz
            // tangent at the static load without loss of contact, so
            // that a wheel placed on the deflected flexible rail
            // settles instead of "flying" (a singular first step).
            let (h, dh) = if initial && it <= 3 {
                let sp = &self.springs[c];
                let k = sp.linear_stiffness();
                (sp.q0 + k * (delta - sp.static_approach()), k)
            } else {
                self.springs[c].force(delta)
            };
            res[c] = x[c] - h;
            jac[(c, c)] += 1.0;
            if let Some(ch) = ws.channel {
                jac[(c, c)] += dh * chs[ch].compliance;
                for c2 in 0..nw {
                    if let Some(ch2) = wheels[c2].channel {
                        jac[(c, c2)] += dh * g[(ch, ch2)];
                    }
                }
                for j in 0..n_gc {
                    jac[(c, nq + j)] -= dh * g[(ch, gap0 + j)];
                }
            }
            for i in 0..nv {
                jac[(c, p + i)] -= dh * w.direction[i];
            }
        }
    }

    /// Rail displacement under wheel `c` (with its local compliance), m.
    fn rail_under(&self, ws: &WheelState, c: usize) -> f64 {
        let u = &self.state.u;
        match (ws.rail, self.track) {
            (Some((ch, _)), _) => ch.value(u) + ch.compliance * self.q_force[c] + ws.level,
            (None, TrackRef::Moving(m)) => u[m.rail_dof(self.wheel_set[c], self.wheel_pos[c].1)],
            (None, TrackRef::Flexible(_)) => ws.level,
        }
    }
}

impl Method for VerticalMethod<'_> {
    /// Advances one step.
    fn step(&mut self) -> Result<(), SolverError> {
        let c = self.coef;
        let t1 = (self.step + 1) as f64 * c.dt;
        let mut u_star = self.state.rhs(&c, &self.mc, self.track.gravity());
        let mut cols = self
            .dynamic
            .take()
            .expect("columns are put back after each step");
        cols.factor.solve_in_place(&mut u_star);

        let mut chs = Vec::with_capacity(16);
        let wheels = self.locate(self.spec.position(t1), &mut chs, &c);
        chs.extend(self.gap_channels.iter().copied());
        let r_v = match self.vehicle {
            VehicleInput::Dynamic(v) => self.veh.rhs(&c, &v.mass, &v.damping),
            VehicleInput::MovingForces { .. } => DVector::zeros(0),
        };
        let s_v = std::mem::take(&mut self.s_v);
        self.time = t1;
        self.step += 1;
        let out = self.newton(&mut cols, &chs, &wheels, &u_star, &c, &s_v, &r_v, false);
        self.s_v = s_v;
        let (y, q1, iters) = match out {
            Ok(v) => v,
            Err(e) => {
                self.dynamic = Some(cols);
                return Err(e);
            }
        };
        cols.add_responses(&chs, &y, &mut u_star);
        self.dynamic = Some(cols);
        self.stats.newton_iterations += iters;
        self.stats.newton_max = self.stats.newton_max.max(iters);
        self.state.update(&c, u_star);
        self.veh.update(&c, q1);
        self.advance_supports(&wheels, &c);
        for (c, (s, ws)) in self.samples.iter_mut().zip(&wheels).enumerate() {
            *s = WheelSample {
                x: ws.x,
                rail: self.wheel_pos[c].1,
                point: ws.point,
                q: self.q_force[c],
                y: 0.0,
                pressure: 0.0,
            };
        }
        self.located = wheels;
        Ok(())
    }

    fn spec(&self) -> &RunSpec {
        &self.spec
    }

    fn track(&self) -> TrackRef<'_> {
        self.track
    }

    fn track_state(&self) -> &TrackState {
        &self.state
    }

    fn progress(&self) -> (usize, f64) {
        (self.step, self.time)
    }

    fn wheels(&self) -> &[WheelSample] {
        &self.samples
    }

    fn wheelsets(&self) -> usize {
        self.wheel_set.iter().copied().max().map_or(0, |w| w + 1)
    }

    fn channels(&self) -> Channels {
        Channels {
            quantities: &Quantity::SIMULATED,
            rail_deflection: true,
            wheelset_lateral: false,
        }
    }

    fn rail_deflection(&self, c: usize) -> f64 {
        self.rail_under(&self.located[c], c)
    }

    fn forces_are_finite(&self) -> bool {
        self.q_force.iter().all(|q| q.is_finite())
    }

    fn state_is_sane(&self) -> bool {
        self.state.is_sane() && self.veh.is_sane()
    }

    fn initial_energy(&self) -> Option<EnergySample> {
        self.options.energy.then(|| {
            let mut chs = Vec::new();
            let wheels0 = self.locate(self.spec.position(0.0), &mut chs, &Coefficients::statics());
            EnergySample {
                time: 0.0,
                energy: self.total_energy(&wheels0),
                work_in: 0.0,
                dissipated: 0.0,
            }
        })
    }

    fn energy(&mut self) -> Option<EnergySample> {
        if !self.options.energy {
            return None;
        }
        let power = self.power();
        self.work_in -= 0.5 * (power + self.last_power) * self.spec.dt;
        self.last_power = power;
        Some(EnergySample {
            time: self.time,
            energy: self.total_energy(&self.located),
            work_in: self.work_in,
            dissipated: 0.0,
        })
    }

    fn initial_wheel_forces(&self) -> Vec<f64> {
        self.q_force.clone()
    }

    fn stats(&self) -> Stats {
        Stats {
            columns: self.dynamic.as_ref().map_or(0, |c| c.computed),
            ..self.stats
        }
    }
}

/// The effective vehicle matrix `K_v + a0 M_v + a1 C_v`.
fn vehicle_effective(v: &VehicleInput, c: &Coefficients) -> DMatrix<f64> {
    match v {
        VehicleInput::Dynamic(v) => &v.stiffness + &v.mass * c.a0 + &v.damping * c.a1,
        VehicleInput::MovingForces { .. } => DMatrix::zeros(0, 0),
    }
}
