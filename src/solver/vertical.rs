//! Vertical vehicle-track dynamics in the time domain (seed sections 4-7.2).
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
//! Vehicle ([`super::vehicle_input`]):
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

use super::condense::{Channel, Columns};
use super::contact_law::{ContactLaw, NormalSpring};
use super::moving_track::MovingTrack;
use super::scheme::{Coefficients, Newmark};
use super::vehicle_input::{VehicleDynamics, VehicleInput};
use crate::frame::Rail;
use crate::sparse::{Ordering, SparseError, SpdFactor, SymPair, add_scaled, mul_vec_sym};
use crate::track::TrackModel;
use crate::track::model::{GapElement, RailPoint};
use crate::track::response::PointForce;
use faer::sparse::SparseColMat;
use nalgebra::{DMatrix, DVector};
use std::time::Instant;

/// Newton iterates per step before the step fails.
const MAX_ITERATIONS: usize = 60;

/// A failure of a time-domain run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolverError {
    /// The run blew up.
    #[error("numerical blow-up at t = {time:.6} s (step {step}): {cause}")]
    BlowUp {
        /// Time, s.
        time: f64,
        /// Step number.
        step: usize,
        /// What happened.
        cause: String,
    },
    /// The Newton iteration did not converge.
    #[error(
        "Newton iteration on the contact and gap forces failed at t = {time:.6} s (step {step}): {cause}"
    )]
    Newton {
        /// Time, s.
        time: f64,
        /// Step number.
        step: usize,
        /// What happened.
        cause: String,
    },
    /// Bad run settings.
    #[error("{0}")]
    Setup(String),
    /// A factorisation failed.
    #[error(transparent)]
    Sparse(#[from] SparseError),
    /// The track model failed.
    #[error(transparent)]
    Track(#[from] crate::track::TrackError),
}

type Sparse = SparseColMat<usize, f64>;

/// The track a run uses.
#[derive(Debug, Clone, Copy)]
pub enum TrackRef<'a> {
    /// The flexible track section, rigid track before and after it.
    Flexible(&'a TrackModel),
    /// The moving-track baseline.
    Moving(&'a MovingTrack),
}

impl TrackRef<'_> {
    fn n_dof(&self) -> usize {
        match self {
            TrackRef::Flexible(m) => m.n_dof,
            TrackRef::Moving(m) => m.n_dof,
        }
    }
    /// Mass, damping and stiffness.
    fn matrices(&self) -> (&Sparse, &Sparse, &Sparse) {
        match self {
            TrackRef::Flexible(m) => (&m.mass, &m.damping, &m.stiffness),
            TrackRef::Moving(m) => (&m.mass, &m.damping, &m.stiffness),
        }
    }
    fn gravity(&self) -> &[f64] {
        match self {
            TrackRef::Flexible(m) => &m.gravity,
            TrackRef::Moving(m) => &m.gravity,
        }
    }
    fn gaps(&self) -> &[GapElement] {
        match self {
            TrackRef::Flexible(m) => &m.gaps,
            TrackRef::Moving(_) => &[],
        }
    }
}

/// A rail irregularity: vertical rail-top profile per rail (down positive).
#[derive(Clone, Debug, PartialEq)]
pub struct Irregularity {
    /// Positions, m, increasing.
    pub x: Vec<f64>,
    /// Values per rail `[left, right]`, m.
    pub z: [Vec<f64>; 2],
}

impl Irregularity {
    /// Value and slope at `x` on `rail` (linear interpolation; zero outside).
    pub fn at(&self, rail: Rail, x: f64) -> (f64, f64) {
        let xs = &self.x;
        if xs.len() < 2 || x < xs[0] || x > xs[xs.len() - 1] {
            return (0.0, 0.0);
        }
        let i = match xs.binary_search_by(|v| v.total_cmp(&x)) {
            Ok(i) => i.min(xs.len() - 2),
            Err(i) => i - 1,
        };
        let z = &self.z[rail.index()];
        let slope = (z[i + 1] - z[i]) / (xs[i + 1] - xs[i]);
        (z[i] + slope * (x - xs[i]), slope)
    }
}

/// Settings of one run.
#[derive(Clone, Debug)]
pub struct RunSpec {
    /// Forward speed, m/s (>= 0).
    pub speed: f64,
    /// Time step, s.
    pub dt: f64,
    /// The scheme.
    pub scheme: Newmark,
    /// The normal contact law.
    pub contact: ContactLaw,
    /// Hertz constant per wheel, N/m^1.5 (ignored for moving forces).
    pub hertz_constants: Vec<f64>,
    /// Position of the vehicle reference point at t = 0, m.
    pub start_x: f64,
    /// The run ends when the reference point reaches this position, m
    /// (or after `duration` when the speed is zero).
    pub end_x: f64,
    /// Duration for zero-speed runs, s.
    pub duration: f64,
    /// The monitored zone `[from, to]`, m: sleepers in it, and wheels while in it.
    pub monitor: (f64, f64),
    /// Record a history sample every this many steps (>= 1).
    pub output_every: usize,
    /// Rail irregularity.
    pub irregularity: Option<Irregularity>,
    /// Track the energy balance (for damping-free checks).
    pub energy: bool,
}

/// The largest value of a quantity and where and when it occurred.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Extreme {
    /// The value (N or Pa).
    pub value: f64,
    /// Wheel or sleeper index.
    pub index: usize,
    /// The rail.
    pub rail: Option<Rail>,
    /// Time, s.
    pub time: f64,
    /// Position of the wheel or sleeper, m.
    pub x: f64,
}

impl Extreme {
    pub(crate) fn offer(&mut self, value: f64, index: usize, rail: Rail, time: f64, x: f64) {
        if self.rail.is_none() || value > self.value {
            *self = Extreme {
                value,
                index,
                rail: Some(rail),
                time,
                x,
            };
        }
    }
}

/// Maxima over the monitored zone.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Maxima {
    /// Wheel-rail normal force, N (index: wheel).
    pub wheel_rail_force: Extreme,
    /// Pad force, N, compression (index: sleeper).
    pub pad_force: Extreme,
    /// Ballast force per sleeper end, N, compression.
    pub ballast_force: Extreme,
    /// Rail foot stress from vertical bending, Pa, tension (index: sleeper).
    pub rail_foot_stress: Extreme,
}

/// Maxima over time at one monitored sleeper.
#[derive(Clone, Debug, PartialEq)]
pub struct SleeperMaxima {
    /// Sleeper index.
    pub index: usize,
    /// Position, m.
    pub x: f64,
    /// Largest pad force per rail, N.
    pub pad: [f64; 2],
    /// Largest ballast force per end, N.
    pub ballast: [f64; 2],
    /// Largest rail foot tension above the sleeper per rail, Pa.
    pub foot_stress: [f64; 2],
}

/// Recorded time histories.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Vehicle reference position at each sample, m.
    pub position: Vec<f64>,
    /// Contact force per wheel, N: `[wheel][sample]`.
    pub wheel_force: Vec<Vec<f64>>,
    /// Rail deflection under each wheel (down, with the local compliance), m:
    /// `[wheel][sample]`; zero on rigid track.
    pub rail_deflection: Vec<Vec<f64>>,
    /// Monitored sleepers (indices).
    pub sleepers: Vec<usize>,
    /// Pad force `[monitored sleeper][rail][sample]`, N.
    pub pad: Vec<[Vec<f64>; 2]>,
    /// Ballast force `[monitored sleeper][end][sample]`, N.
    pub ballast: Vec<[Vec<f64>; 2]>,
    /// Rail foot stress above the sleeper `[monitored sleeper][rail][sample]`, Pa.
    pub foot_stress: Vec<[Vec<f64>; 2]>,
}

/// One sample of the energy balance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnergySample {
    /// Time, s.
    pub time: f64,
    /// Track + vehicle + contact + gap energy, J (from the initial state).
    pub energy: f64,
    /// Work put in by the constant-speed constraint, J: `−∫ Σ Q V (w' + r') dt`.
    pub work_in: f64,
    /// Energy dissipated by dampers so far, J (zero without damping).
    pub dissipated: f64,
}

/// Solver statistics.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Stats {
    /// Steps taken.
    pub steps: usize,
    /// Track DOFs.
    pub track_dofs: usize,
    /// Vehicle DOFs.
    pub vehicle_dofs: usize,
    /// Newton iterations in total.
    pub newton_iterations: usize,
    /// Most Newton iterations in one step.
    pub newton_max: usize,
    /// Columns of `S⁻¹` computed (one solve each).
    pub columns: usize,
    /// Wall time of the run, s.
    pub wall_time_s: f64,
}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Statistics.
    pub stats: Stats,
    /// Time step, s.
    pub dt: f64,
    /// Maxima over the monitored zone.
    pub maxima: Maxima,
    /// Per monitored sleeper.
    pub sleepers: Vec<SleeperMaxima>,
    /// Time histories.
    pub history: History,
    /// Energy balance samples (when asked for).
    pub energy: Vec<EnergySample>,
    /// Static wheel loads at the start (after the static solve), N.
    pub initial_wheel_forces: Vec<f64>,
}

/// One wheel's contact in the current step.
#[derive(Clone, Copy, Debug)]
struct WheelState {
    /// Index of its channel in the step's channel list, if on the flexible rail.
    channel: Option<usize>,
    point: Option<RailPoint>,
    x: f64,
    irregularity: (f64, f64),
}

/// The vehicle part of the state.
struct VehicleState {
    q: DVector<f64>,
    qd: DVector<f64>,
    qdd: DVector<f64>,
}

/// The whole simulation.
pub struct Simulation<'a> {
    track: TrackRef<'a>,
    vehicle: &'a VehicleInput,
    spec: RunSpec,
    coef: Coefficients,
    /// The factored effective matrix and its cached columns (taken out of
    /// the struct while a step uses it).
    dynamic: Option<Columns>,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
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
    /// `S_v⁻¹ D` (D: the wheel directions as columns) for the block
    /// elimination of the vehicle in Newton steps without active nonlinear
    /// elements, and `S_v⁻¹`.
    fast: Option<(DMatrix<f64>, DMatrix<f64>)>,
    time: f64,
    step: usize,
    stats: Stats,
    /// Mass and damping on one pattern for the fused right-hand side.
    mc: SymPair,
    // Work buffers.
    r: Vec<f64>,
    tmp1: Vec<f64>,
    tmp2: Vec<f64>,
    s_v: DMatrix<f64>,
}

impl<'a> Simulation<'a> {
    /// Sets up the run and solves the initial static equilibrium.
    pub fn new(
        track: TrackRef<'a>,
        vehicle: &'a VehicleInput,
        spec: RunSpec,
    ) -> Result<Self, SolverError> {
        if !(spec.dt.is_finite() && spec.dt > 0.0 && spec.dt <= 1e-3) {
            return Err(SolverError::Setup(format!(
                "the time step must be in (0, 1 ms]; got {} s",
                spec.dt
            )));
        }
        if !(spec.speed.is_finite() && spec.speed >= 0.0) {
            return Err(SolverError::Setup(format!(
                "the speed must be >= 0; got {} m/s",
                spec.speed
            )));
        }
        if spec.output_every == 0 {
            return Err(SolverError::Setup("output_every must be >= 1".into()));
        }
        let n_wheels = vehicle.wheel_positions().len();
        if let (VehicleInput::Dynamic(_), true) = (vehicle, spec.hertz_constants.len() != n_wheels)
        {
            return Err(SolverError::Setup(format!(
                "{} Hertz constants for {n_wheels} wheels",
                spec.hertz_constants.len()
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
                    .zip(&spec.hertz_constants)
                    .map(|(w, &c_h)| NormalSpring {
                        law: spec.contact,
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
        let (s_v, _) = vehicle_effective(vehicle, &coef);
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
        let mut sim = Simulation {
            track,
            vehicle,
            spec,
            coef,
            dynamic,
            u: vec![0.0; n],
            v: vec![0.0; n],
            a: vec![0.0; n],
            veh: VehicleState {
                q: DVector::zeros(nv),
                qd: DVector::zeros(nv),
                qdd: DVector::zeros(nv),
            },
            springs,
            z_ref,
            q_force_prev: q0.clone(),
            q_force: q0,
            f_gap: vec![0.0; track.gaps().len()],
            f_gap_prev: vec![0.0; track.gaps().len()],
            gap_channels,
            wheel_pos: vehicle.wheel_positions(),
            wheel_set: vehicle.wheelsets(),
            fast,
            time: 0.0,
            step: 0,
            stats: Stats {
                track_dofs: n,
                vehicle_dofs: nv,
                ..Default::default()
            },
            mc: SymPair::new(mm, cm),
            r: vec![0.0; n],
            tmp1: vec![0.0; n],
            tmp2: vec![0.0; n],
            s_v,
        };
        sim.initial_equilibrium()?;
        Ok(sim)
    }

    /// Vehicle reference position at time `t`.
    fn position(&self, t: f64) -> f64 {
        self.spec.start_x + self.spec.speed * t
    }

    /// Locates every wheel at reference position `xv`; pushes the flexible
    /// contacts' channels to `chs` (before the gap channels).
    fn locate(&self, xv: f64, chs: &mut Vec<Channel>) -> Vec<WheelState> {
        let mut out = Vec::with_capacity(self.wheel_pos.len());
        for (c, &(xo, rail)) in self.wheel_pos.iter().enumerate() {
            let x = xv + xo;
            let irr = self
                .spec
                .irregularity
                .as_ref()
                .map_or((0.0, 0.0), |i| i.at(rail, x));
            let (channel, point) = match self.track {
                TrackRef::Flexible(m) => {
                    let (x0, x1) = m.rail_range();
                    if x > x0 && x < x1 {
                        let pt = m.rail_point(rail, x).expect("inside the rail");
                        let slope = m.vertical_beam.shape_w_dx(pt.xi);
                        chs.push(Channel::from_rail_point(&pt, slope));
                        (Some(chs.len() - 1), Some(pt))
                    } else {
                        (None, None)
                    }
                }
                TrackRef::Moving(m) => {
                    let ws = self.wheel_set[c];
                    let mut ch = Channel {
                        len: 1,
                        ..Default::default()
                    };
                    ch.dofs[0] = m.rail_dof(ws, rail);
                    ch.coef[0] = 1.0;
                    chs.push(ch);
                    (Some(chs.len() - 1), None)
                }
            };
            out.push(WheelState {
                channel,
                point,
                x,
                irregularity: irr,
            });
        }
        out
    }

    /// Solves the static equilibrium of the coupled system at t = 0.
    fn initial_equilibrium(&mut self) -> Result<(), SolverError> {
        let (_, _, km) = self.track.matrices();
        let mut stat = Columns::new(SpdFactor::new(km, "track stiffness")?);
        let mut chs = Vec::new();
        let xv = self.position(0.0);
        let wheels = self.locate(xv, &mut chs);
        chs.extend(self.gap_channels.iter().copied());
        let mut u_star = self.track.gravity().to_vec();
        stat.factor.solve_in_place(&mut u_star);
        let coef = Coefficients::statics();
        let (s_v, _) = vehicle_effective(self.vehicle, &coef);
        let r_v = DVector::zeros(self.veh.q.len());
        let (y, q, iters) =
            self.newton(&mut stat, &chs, &wheels, &u_star, &coef, &s_v, &r_v, true)?;
        let mut u = u_star;
        stat.add_responses(&chs, &y, &mut u);
        self.u = u;
        self.veh.q = q;
        self.stats.newton_iterations += iters;
        Ok(())
    }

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
        let m = chs.len();
        let mut g = DMatrix::zeros(m, m);
        cols.coupling(chs, &mut g);
        let z_star: Vec<f64> = chs.iter().map(|c| c.value(u_star)).collect();
        let n_gc = self.gap_channels.len();
        let gap0 = m - n_gc; // first gap channel
        let gaps = self.track.gaps();
        // Gap kinematics at the start of the step.
        let gap_prev: Vec<(f64, f64, f64)> = self
            .gap_channels
            .iter()
            .map(|c| (c.value(&self.u), c.value(&self.v), c.value(&self.a)))
            .collect();
        let nw = wheels.len();
        let veh = match self.vehicle {
            VehicleInput::Dynamic(v) => Some(v),
            _ => None,
        };
        let nq = if veh.is_some() { nw } else { 0 };
        let nv = self.veh.q.len();
        let p = nq + n_gc;
        let dim = p + nv;
        // Initial guess: forces extrapolated linearly in time, the vehicle
        // by its constant-acceleration prediction.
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
                x[p + i] = self.veh.q[i]
                    + self.veh.qd[i] * coef.dt
                    + self.veh.qdd[i] * (0.5 * coef.dt * coef.dt);
            }
        } else {
            for i in 0..nv {
                x[p + i] = self.veh.q[i];
            }
        }
        let q_scale = self.q_force.iter().fold(1e3f64, |a, q| a.max(q.abs()));
        let tol = 1e-9 * q_scale;
        let mut jac = DMatrix::zeros(dim, dim);
        let mut res = DVector::zeros(dim);
        let mut y = vec![0.0; m];
        let mut z = vec![0.0; m];
        let mut kt = DMatrix::zeros(nv, nv);
        let mut ct = DMatrix::zeros(nv, nv);
        let mut fnl = DVector::zeros(nv);
        let mut qd = DVector::zeros(nv);
        let load = |x: &DVector<f64>, y: &mut [f64], q_force: &[f64]| {
            for c in 0..nw {
                if let Some(ch) = wheels[c].channel {
                    y[ch] = if nq > 0 { x[c] } else { q_force[c] };
                }
            }
            for j in 0..n_gc {
                y[gap0 + j] = -x[nq + j];
            }
        };
        for it in 1..=MAX_ITERATIONS {
            load(&x, &mut y, &self.q_force);
            for i in 0..m {
                z[i] = z_star[i] + (0..m).map(|k| g[(i, k)] * y[k]).sum::<f64>();
            }
            jac.as_mut_slice().fill(0.0);
            // Contacts.
            if let Some(v) = veh {
                for c in 0..nw {
                    let w = &v.wheels[c];
                    let ws = &wheels[c];
                    let zr = ws
                        .channel
                        .map_or(0.0, |ch| z[ch] + chs[ch].compliance * x[c]);
                    let zw =
                        (0..nv).map(|i| w.direction[i] * x[p + i]).sum::<f64>() + self.z_ref[c];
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
            // Gaps.
            for j in 0..n_gc {
                let e = &gaps[j];
                let zg = z[gap0 + j];
                let (z0, v0, a0) = gap_prev[j];
                let zd = coef.velocity(zg, z0, v0, a0);
                let (phi, dphi) = e.law(zg, zd, coef.a1);
                let row = nq + j;
                res[row] = x[row] - phi;
                jac[(row, row)] += 1.0;
                for c in 0..nq {
                    if let Some(ch) = wheels[c].channel {
                        jac[(row, c)] -= dphi * g[(gap0 + j, ch)];
                    }
                }
                for j2 in 0..n_gc {
                    jac[(row, nq + j2)] += dphi * g[(gap0 + j, gap0 + j2)];
                }
            }
            // Vehicle.
            let mut nonlinear_active = false;
            let mut res_v = 0.0f64;
            if let Some(v) = veh {
                let q = x.rows(p, nv);
                let mut rv = s_v * q - r_v;
                for c in 0..nw {
                    rv.axpy(x[c] - v.wheels[c].static_load, &v.wheels[c].direction, 1.0);
                }
                kt.as_mut_slice().fill(0.0);
                if let Some(nl) = &v.nonlinear {
                    for i in 0..nv {
                        qd[i] = coef.velocity(q[i], self.veh.q[i], self.veh.qd[i], self.veh.qdd[i]);
                    }
                    fnl.as_mut_slice().fill(0.0);
                    ct.as_mut_slice().fill(0.0);
                    let qo = q.into_owned();
                    nl.add(&qo, &qd, &mut fnl, &mut kt, &mut ct);
                    rv -= &fnl;
                    // k_t, c_t are stiffness-like: −∂f/∂q, −∂f/∂q'.
                    kt += &ct * coef.a1;
                    nonlinear_active = kt.iter().any(|v| *v != 0.0);
                }
                for i in 0..nv {
                    res[p + i] = rv[i];
                    res_v = res_v.max(rv[i].abs());
                    for k in 0..nv {
                        jac[(p + i, p + k)] = s_v[(i, k)] + kt[(i, k)];
                    }
                    for c in 0..nw {
                        jac[(p + i, c)] = v.wheels[c].direction[i];
                    }
                }
            }
            let res_f = (0..p).fold(0.0f64, |a, i| a.max(res[i].abs()));
            // The vehicle residual balances terms of order a0·m·q: its
            // round-off floor is about 1e-15 of those, not of the wheel load.
            let tol_v = tol.max(1e-13 * (s_v.amax() * x.rows(p, nv).amax() + r_v.amax()));
            if res_f <= tol && res_v <= tol_v {
                load(&x, &mut y, &self.q_force);
                for j in 0..n_gc {
                    self.f_gap_prev[j] = self.f_gap[j];
                    self.f_gap[j] = x[nq + j];
                }
                for c in 0..nq {
                    self.q_force_prev[c] = self.q_force[c];
                    self.q_force[c] = x[c];
                }
                return Ok((y, x.rows(p, nv).into_owned(), it));
            }
            let singular = || SolverError::Newton {
                time: self.time,
                step: self.step,
                cause: "singular Jacobian (a wheel or body that nothing holds)".into(),
            };
            let dx = match (&self.fast, initial || nonlinear_active) {
                (Some((e, sv_inv)), false) => {
                    // Block elimination of the vehicle: its block is S_v and
                    // its coupling to the forces the constant directions D.
                    let a = jac.view((0, 0), (p, p));
                    let b = jac.view((0, p), (p, nv));
                    let y2 = sv_inv * res.rows(p, nv);
                    let be = b.columns(0, nv) * e; // p × nq
                    let mut schur = a.into_owned();
                    let mut left = schur.view_mut((0, 0), (p, nq));
                    left -= &be;
                    let dx1 = schur
                        .lu()
                        .solve(&(res.rows(0, p) - b * &y2))
                        .ok_or_else(singular)?;
                    let dx2 = y2 - e * dx1.rows(0, nq);
                    let mut d = DVector::zeros(dim);
                    d.rows_mut(0, p).copy_from(&dx1);
                    d.rows_mut(p, nv).copy_from(&dx2);
                    d
                }
                _ => jac.clone().lu().solve(&res).ok_or_else(singular)?,
            };
            x -= &dx;
            if x.iter().any(|v| !v.is_finite()) {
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

    /// Advances one step.
    fn advance(&mut self) -> Result<Vec<WheelState>, SolverError> {
        let c = self.coef;
        let t1 = (self.step + 1) as f64 * c.dt;
        let n = self.u.len();
        for i in 0..n {
            let (u, v, a) = (self.u[i], self.v[i], self.a[i]);
            self.tmp1[i] = c.a0 * u + c.a2 * v + c.a3 * a;
            self.tmp2[i] = c.a1 * u + c.a4 * v + c.a5 * a;
        }
        self.mc.mul(&self.tmp1, &self.tmp2, &mut self.r);
        let grav = self.track.gravity();
        for i in 0..n {
            self.r[i] += grav[i];
        }
        let mut u_star = std::mem::take(&mut self.r);
        let mut cols = self
            .dynamic
            .take()
            .expect("columns are put back after each step");
        cols.factor.solve_in_place(&mut u_star);

        let mut chs = Vec::with_capacity(16);
        let wheels = self.locate(self.position(t1), &mut chs);
        chs.extend(self.gap_channels.iter().copied());
        let (_, r_v) = vehicle_effective_rhs(self.vehicle, &c, &self.veh);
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
        // Newmark updates.
        for i in 0..n {
            let du = u_star[i] - self.u[i];
            let (v0, a0) = (self.v[i], self.a[i]);
            self.a[i] = c.a0 * du - c.a2 * v0 - c.a3 * a0;
            self.v[i] = c.a1 * du - c.a4 * v0 - c.a5 * a0;
        }
        self.r = std::mem::replace(&mut self.u, u_star);
        let nv = self.veh.q.len();
        for i in 0..nv {
            let (q0, v0, a0) = (self.veh.q[i], self.veh.qd[i], self.veh.qdd[i]);
            self.veh.qdd[i] = c.acceleration(q1[i], q0, v0, a0);
            self.veh.qd[i] = c.velocity(q1[i], q0, v0, a0);
        }
        self.veh.q = q1;
        Ok(wheels)
    }

    /// Runs to the end and returns the result.
    pub fn run(mut self) -> Result<RunResult, SolverError> {
        let t0 = Instant::now();
        let spec = self.spec.clone();
        let n_steps = if spec.speed > 0.0 {
            ((spec.end_x - spec.start_x) / (spec.speed * spec.dt))
                .ceil()
                .max(0.0) as usize
        } else {
            (spec.duration / spec.dt).ceil() as usize
        };
        let wheel_pos = self.vehicle.wheel_positions();
        let nw = wheel_pos.len();
        let initial_wheel_forces = self.q_force.clone();
        // Monitored sleepers.
        let monitored: Vec<usize> = match self.track {
            TrackRef::Flexible(m) => (0..m.n_sleepers())
                .filter(|&i| {
                    let x = m.sleeper_x(i);
                    x >= spec.monitor.0 && x <= spec.monitor.1
                })
                .collect(),
            TrackRef::Moving(_) => Vec::new(),
        };
        let mut history = History {
            wheel_force: vec![Vec::new(); nw],
            rail_deflection: vec![Vec::new(); nw],
            sleepers: monitored.clone(),
            pad: vec![[Vec::new(), Vec::new()]; monitored.len()],
            ballast: vec![[Vec::new(), Vec::new()]; monitored.len()],
            foot_stress: vec![[Vec::new(), Vec::new()]; monitored.len()],
            ..Default::default()
        };
        let mut maxima = Maxima::default();
        let mut smax: Vec<SleeperMaxima> = match self.track {
            TrackRef::Flexible(m) => monitored
                .iter()
                .map(|&i| SleeperMaxima {
                    index: i,
                    x: m.sleeper_x(i),
                    pad: [f64::NEG_INFINITY; 2],
                    ballast: [f64::NEG_INFINITY; 2],
                    foot_stress: [f64::NEG_INFINITY; 2],
                })
                .collect(),
            TrackRef::Moving(_) => Vec::new(),
        };
        let mut energy = Vec::new();
        let mut work_in = 0.0;
        let mut last_power = 0.0;
        if spec.energy {
            let mut chs = Vec::new();
            let wheels0 = self.locate(self.position(0.0), &mut chs);
            energy.push(EnergySample {
                time: 0.0,
                energy: self.total_energy(&wheels0),
                work_in: 0.0,
                dissipated: 0.0,
            });
        }
        let mut loads: Vec<PointForce> = Vec::with_capacity(nw);
        for _ in 0..n_steps {
            let wheels = self.advance()?;
            let t = self.time;
            // Blow-up guard on the contact forces and, every 64 steps, the state.
            if self.q_force.iter().any(|q| !q.is_finite())
                || (self.step % 64 == 0 && !self.state_is_sane())
            {
                return Err(SolverError::BlowUp {
                    time: t,
                    step: self.step,
                    cause: "the track or vehicle state is no longer finite or exceeds 1 m".into(),
                });
            }
            // Wheels.
            loads.clear();
            let mut power = 0.0;
            for (c, ws) in wheels.iter().enumerate() {
                let q = self.q_force[c];
                if ws.x >= spec.monitor.0 && ws.x <= spec.monitor.1 {
                    maxima.wheel_rail_force.offer(q, c, wheel_pos[c].1, t, ws.x);
                }
                if let Some(pt) = ws.point {
                    loads.push(PointForce {
                        rail: wheel_pos[c].1,
                        point: pt,
                        vertical: q,
                        lateral: 0.0,
                    });
                }
                if spec.energy {
                    let slope = ws.point.map_or(0.0, |pt| {
                        let TrackRef::Flexible(m) = self.track else {
                            return 0.0;
                        };
                        let s = m.vertical_beam.shape_w_dx(pt.xi);
                        let ch = Channel::from_rail_point(&pt, s);
                        ch.slope_value(&self.u)
                    });
                    // The local compliance under the wheel changes as the
                    // wheel moves through the element: a series spring whose
                    // compliance changes at fixed stretch releases ½Q²ċ.
                    let c_rate = ws.point.map_or(0.0, |pt| {
                        let TrackRef::Flexible(m) = self.track else {
                            return 0.0;
                        };
                        let h = 1e-6;
                        let b = &m.vertical_beam;
                        let (lo, hi) = ((pt.xi - h).max(0.0), (pt.xi + h).min(1.0));
                        (b.local_compliance(hi) - b.local_compliance(lo)) / (hi - lo) * spec.speed
                            / b.length
                    });
                    power += q * spec.speed * (slope + ws.irregularity.1) + 0.5 * q * q * c_rate;
                }
            }
            // Sleepers.
            if let TrackRef::Flexible(m) = self.track {
                for (k, &i) in monitored.iter().enumerate() {
                    let f = m.sleeper_forces(i, &self.u, Some(&self.v));
                    let node = m.sleeper_node[i];
                    let x = m.sleeper_x(i);
                    for rail in Rail::BOTH {
                        let r = rail.index();
                        let stress = m.foot_stress(node, rail, &self.u, Some(&self.a), &loads);
                        maxima.pad_force.offer(f.pad_vertical[r], i, rail, t, x);
                        maxima
                            .ballast_force
                            .offer(f.ballast_vertical[r], i, rail, t, x);
                        maxima.rail_foot_stress.offer(stress, i, rail, t, x);
                        let s = &mut smax[k];
                        s.pad[r] = s.pad[r].max(f.pad_vertical[r]);
                        s.ballast[r] = s.ballast[r].max(f.ballast_vertical[r]);
                        s.foot_stress[r] = s.foot_stress[r].max(stress);
                        if self.step % spec.output_every == 0 {
                            history.pad[k][r].push(f.pad_vertical[r]);
                            history.ballast[k][r].push(f.ballast_vertical[r]);
                            history.foot_stress[k][r].push(stress);
                        }
                    }
                }
            }
            if self.step % spec.output_every == 0 {
                history.time.push(t);
                history.position.push(self.position(t));
                for (c, ws) in wheels.iter().enumerate() {
                    history.wheel_force[c].push(self.q_force[c]);
                    history.rail_deflection[c].push(self.rail_under(ws, c));
                }
            }
            if spec.energy {
                work_in -= 0.5 * (power + last_power) * spec.dt;
                last_power = power;
                energy.push(EnergySample {
                    time: t,
                    energy: self.total_energy(&wheels),
                    work_in,
                    dissipated: 0.0,
                });
            }
        }
        self.stats.steps = self.step;
        self.stats.columns = self.dynamic.as_ref().map_or(0, |c| c.computed);
        self.stats.wall_time_s = t0.elapsed().as_secs_f64();
        Ok(RunResult {
            stats: self.stats,
            dt: spec.dt,
            maxima,
            sleepers: smax,
            history,
            energy,
            initial_wheel_forces,
        })
    }

    /// Rail displacement under wheel `c` (with its local compliance), m.
    fn rail_under(&self, ws: &WheelState, c: usize) -> f64 {
        match (ws.point, self.track) {
            (Some(pt), TrackRef::Flexible(_)) => {
                pt.w(&self.u) + pt.w_local_compliance * self.q_force[c]
            }
            (None, TrackRef::Moving(m)) => {
                self.u[m.rail_dof(self.wheel_set[c], self.wheel_pos[c].1)]
            }
            _ => 0.0,
        }
    }

    fn state_is_sane(&self) -> bool {
        self.u.iter().all(|v| v.is_finite() && v.abs() < 1.0)
            && self.veh.q.iter().all(|v| v.is_finite() && v.abs() < 1.0)
    }

    /// Total mechanical energy (track, vehicle, contact springs, closed gaps)
    /// relative to the unstrained, unloaded state, J.
    fn total_energy(&self, wheels: &[WheelState]) -> f64 {
        let (mm, _, km) = self.track.matrices();
        let n = self.u.len();
        let mut tmp = vec![0.0; n];
        mul_vec_sym(mm, &self.v, &mut tmp);
        let kin: f64 = 0.5 * tmp.iter().zip(&self.v).map(|(a, b)| a * b).sum::<f64>();
        mul_vec_sym(km, &self.u, &mut tmp);
        let pot: f64 = 0.5 * tmp.iter().zip(&self.u).map(|(a, b)| a * b).sum::<f64>();
        let grav: f64 = self
            .track
            .gravity()
            .iter()
            .zip(&self.u)
            .map(|(a, b)| a * b)
            .sum();
        let mut e = kin + pot - grav;
        for (c, g) in self.gap_channels.iter().zip(self.track.gaps()) {
            let z = c.value(&self.u);
            if z > g.gap {
                e += 0.5 * g.stiffness * (z - g.gap).powi(2);
            }
        }
        if let VehicleInput::Dynamic(v) = self.vehicle {
            let q = &self.veh.q;
            let qd = &self.veh.qd;
            e += 0.5 * (qd.transpose() * &v.mass * qd)[0]
                + 0.5 * (q.transpose() * &v.stiffness * q)[0];
            for (c, w) in v.wheels.iter().enumerate() {
                e -= w.static_load * w.direction.dot(q);
                // Contact spring energy at the current penetration.
                let zr = wheels
                    .get(c)
                    .and_then(|ws| ws.point.map(|_| (ws, ())))
                    .map_or(0.0, |(ws, _)| {
                        let TrackRef::Flexible(m) = self.track else {
                            return 0.0;
                        };
                        let pt = ws.point.expect("checked");
                        let ch = Channel::from_rail_point(&pt, m.vertical_beam.shape_w_dx(pt.xi));
                        ch.value(&self.u) + ch.compliance * self.q_force[c]
                    });
                let irr = wheels.get(c).map_or(0.0, |ws| ws.irregularity.0);
                let delta = w.direction.dot(q) + self.z_ref[c] - zr - irr;
                e += self.springs[c].energy(delta);
                // The local compliance stores ½ c Q².
                if let Some(ws) = wheels.get(c)
                    && let Some(pt) = ws.point
                {
                    e += 0.5 * pt.w_local_compliance * self.q_force[c].powi(2);
                }
            }
        }
        e
    }
}

/// The effective vehicle matrix `K_v + a0 M_v + a1 C_v`.
fn vehicle_effective(v: &VehicleInput, c: &Coefficients) -> (DMatrix<f64>, ()) {
    match v {
        VehicleInput::Dynamic(v) => (&v.stiffness + &v.mass * c.a0 + &v.damping * c.a1, ()),
        VehicleInput::MovingForces { .. } => (DMatrix::zeros(0, 0), ()),
    }
}

/// The vehicle's Newmark right-hand side `M (a0 q + a2 q̇ + a3 q̈) + C (a1 q + a4 q̇ + a5 q̈)`.
fn vehicle_effective_rhs(
    v: &VehicleInput,
    c: &Coefficients,
    s: &VehicleState,
) -> ((), DVector<f64>) {
    match v {
        VehicleInput::Dynamic(v) => {
            let p = &s.q * c.a0 + &s.qd * c.a2 + &s.qdd * c.a3;
            let d = &s.q * c.a1 + &s.qd * c.a4 + &s.qdd * c.a5;
            ((), &v.mass * p + &v.damping * d)
        }
        VehicleInput::MovingForces { .. } => ((), DVector::zeros(0)),
    }
}

/// Convenience: the vehicle dynamics of an input, if any.
pub fn dynamics(v: &VehicleInput) -> Option<&VehicleDynamics> {
    match v {
        VehicleInput::Dynamic(d) => Some(d),
        _ => None,
    }
}
