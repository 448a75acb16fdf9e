//! The full 3D vehicle on the flexible track, on straight and curved track
//! (seed sections 4, 5, 7.3; issue 7).
//!
//! # Vehicle
//!
//! The multibody vehicle in [`crate::vehicle::Mode::Full`]: bodies in
//! lateral, vertical, roll, pitch, yaw; wheelsets in lateral, vertical, roll,
//! yaw, spinning at `Ω = V/r₀`. Each part's coordinates are measured from
//! the track at its own position (a track-following frame per part). The
//! suspension joins parts at different positions along a curve, so it sees
//! `q + q_c`, with `q_c` the curve's offsets of each part's track frame from
//! the vehicle's reference frame ([`crate::solver::curve`]); each part feels the
//! uncompensated lateral acceleration, the change of the vertical
//! acceleration with cant, the frame's angular acceleration in transitions,
//! and the wheelsets the gyroscopic moments of their spin
//! (`M_roll = −I_s Ω (ψ̇ + Vκ)`, `M_yaw = +I_s Ω φ̇`).
//!
//! ```text
//! M q̈ + (C + C_gyro) q̇ + K q − f_nl = F_static + Σ_c F_c − K q_c − C q̇_c + F_frame
//! ```
//!
//! # Contact (seed section 4)
//!
//! Every wheel through the contact module ([`crate::contact`]): the profile
//! geometry tables give, for the wheel's lateral position and roll relative
//! to its (moving, flexible) rail, up to two contact candidates (tread and
//! flange); each carries its normal force `N = C_H δ^1.5`, `δ` its normal
//! approach. The rail's pose at the wheel comes from the Hermite shape
//! functions of the lateral and vertical bending and the linear roll: the
//! head point moves laterally by `v + h φ` (`h` the head height above the
//! neutral axis), vertically by `w`. Creepages from the wheelset's
//! kinematics in a right-handed contact frame (x forward, z the normal into
//! the rail, y = z × x), with the rail's motion subtracted:
//!
//! ```text
//! slip = [V (1 − r/r₀) − ψ̇ l − Vκ (y + l),  ẏ − r φ̇ − V ψ r/r₀ − v̇_rail,  ż + l φ̇ − ẇ_rail]
//! ξ = slip_x / V,  η = slip · y_c / V,  φ = (ω_wheel − ω_rail) · z_c / V
//! ```
//!
//! (`l` the contact point's lateral offset from the axle centre), and the
//! tangential forces by FASTSIM with Kalker's coefficients. Forces on the
//! rail go back to its nodes through the same shape functions: vertical to
//! `w`, lateral to `v`, and the roll moment `h F_y + e F_z` (`e` the contact
//! point's offset from the rail axis) to `φ`.
//!
//! # Integration
//!
//! As the vertical method ([`crate::solver::vertical`]), over the same core
//! ([`crate::solver::run`]): Newmark average acceleration, the effective
//! track matrix factored once, the wheel channels (vertical, lateral, roll
//! at each wheel on the flexible rail) and the voided sleeper ends
//! condensed exactly; a Newton iteration on the normal forces,
//! the creep forces, the gap forces and the vehicle coordinates whose
//! Jacobian holds the normal-contact and track couplings exactly and the
//! creep forces through Kalker's linear coefficients scaled by FASTSIM's
//! saturation (the contact geometry is lagged by one iterate). While no
//! wheel has reached the flexible rail the track is at rest in its static
//! state and is not integrated.
//!
//! - `contacts`: the contact models ([`ContactModels`]), a patch's
//!   state in an iterate, [`ContactRecord`];
//! - `frame`: the curve frame terms (what the curve's offsets do to each part);
//! - `newton`: the Newton system of a step, row by row.

mod contacts;
mod frame;
mod newton;

pub use contacts::{ContactModels, ContactRecord, track_layout};

use super::condense::{Channel, Columns};
use super::curve::TrackGeometry;
use super::error::SolverError;
use super::problem::{FullOptions, RunSpec, TrackRef};
use super::record::{Channels, Method, WheelSample};
use super::scheme::Coefficients;
use super::state::{TrackState, VehicleState};
use super::stats::Stats;
use super::support::{Condensed, MovingSupport, SupportState};
use super::vehicle::VehicleModel;
use crate::contact::geometry::{RailPose, WheelsetPose};
use crate::frame::Rail;
use crate::quantity::Quantity;
use crate::sparse::{Ordering, SpdFactor, SymPair, add_scaled};
use crate::track::continuation::EndPoint;
use crate::track::model::RailPoint;
use crate::vehicle::DofKind;
use contacts::Patch;
use nalgebra::{DMatrix, DVector};

/// The coordinates of one wheelset of the full vehicle.
#[derive(Clone, Copy, Debug)]
struct WheelsetDofs {
    y: usize,
    z: usize,
    roll: usize,
    yaw: usize,
}

/// Where a wheel is this step.
#[derive(Clone, Copy, Debug)]
struct WheelAt {
    /// Track position, m.
    s: f64,
    /// First of its three channels (vertical, lateral, roll), if on the flexible rail.
    channel: Option<usize>,
    point: Option<RailPoint>,
    irr_z: (f64, f64),
    irr_y: (f64, f64),
    /// Off the section on elastic ends: the condensed oscillator of the
    /// continuation under it ([`super::support`]), on its vertical channel.
    support: Option<Condensed>,
    /// Off the section on elastic ends: the lateral compliance of its rail
    /// under the lateral force of the other wheel of its wheelset, m/N
    /// (on the section the condensed track carries that coupling).
    lateral_cross: f64,
    /// Off the section on elastic ends (full model): the condensed lateral
    /// and roll oscillators of the continuation under it, on its lateral
    /// and roll channels.
    lateral_support: Option<[Condensed; 2]>,
}

/// The full 3D method.
pub struct FullMethod<'a> {
    track: TrackRef<'a>,
    vehicle: &'a VehicleModel,
    contact: &'a ContactModels,
    spec: RunSpec,
    options: FullOptions,
    coef: Coefficients,
    cols: Option<Columns>,
    mc: SymPair,
    state: TrackState,
    veh: VehicleState,
    /// Each wheelset's coordinates.
    dofs: Vec<WheelsetDofs>,
    /// Normal force per wheel and slot (tread, flange), N.
    n_force: Vec<[f64; 2]>,
    n_prev: Vec<[f64; 2]>,
    patches: Vec<[Patch; 2]>,
    f_gap: Vec<f64>,
    gap_channels: Vec<Channel>,
    /// Wheel vertical reference (nominal approach at the static load), m.
    v_ref: Vec<f64>,
    s_v: DMatrix<f64>,
    c_eff: DMatrix<f64>,
    fast: Option<DMatrix<f64>>,
    /// The vehicle block of the last Newton step with nonlinear suspension
    /// tangents (S_v + K_t) and its inverse: the yaw dampers below their
    /// blow-off and open bump stops leave it unchanged from step to step.
    block_inverse: Option<(DMatrix<f64>, DMatrix<f64>)>,
    track_active: bool,
    time: f64,
    step: usize,
    stats: Stats,
    /// Per wheel: (wheelset, rail).
    wheels: Vec<(usize, Rail)>,
    /// Per wheel: its vertical and lateral load (N) and roll moment (N·m)
    /// on its rail channels in the last step (0 on the rigid track).
    rail_loads: Vec<[f64; 3]>,
    /// Per wheel: its static load, N.
    static_q: Vec<f64>,
    /// The continuation's moving mass under the wheels off the section
    /// (elastic ends), and its state under each wheel.
    support: Option<MovingSupport>,
    under: Vec<SupportState>,
    /// Likewise laterally and in roll (the full model's lateral and roll
    /// continuations), and their states under each wheel.
    lateral_support: Option<[MovingSupport; 2]>,
    under_lateral: Vec<[SupportState; 2]>,
    /// Per wheel: beyond the continuation's reach, the depth of the rail
    /// under it but for its own force, m
    /// ([`crate::track::TrackModel::off_section_levels`]; 0 when pinned).
    off_level: Vec<f64>,
    /// Per wheel: the depth of the rail under it far beyond the section at
    /// the static loads, m (0 when pinned): the vertical datum of the
    /// vehicle's coordinates, so that `q = 0` is the vehicle at rest on the
    /// track it starts on.
    datum: Vec<f64>,
    /// The wheels after the last step, as the recorder reads them.
    samples: Vec<WheelSample>,
}

/// Per wheel (`wheels` as (wheelset, rail), `static_q` their static
/// loads): the depth of the rail beyond the continuation's reach but for
/// the wheel's own force, and the whole static depth there (that plus the
/// far compliance times the wheel's static load); zeros on pinned ends and
/// the moving track.
fn far_datum(
    track: TrackRef<'_>,
    vehicle: &VehicleModel,
    wheels: &[(usize, Rail)],
    static_q: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let TrackRef::Flexible(m) = track else {
        return (vec![0.0; wheels.len()], vec![0.0; wheels.len()]);
    };
    let loaded: Vec<(f64, Rail, f64)> = (wheels.iter().zip(static_q))
        .map(|(&(w, rail), &q)| (vehicle.wheelsets[w].x, rail, q))
        .collect();
    let off = m.off_section_levels(&loaded);
    let g0 = m.far_compliance().unwrap_or(0.0);
    let datum = off.iter().zip(static_q).map(|(l, q)| l + g0 * q).collect();
    (off, datum)
}

/// Per wheel (wheelset by wheelset, left then right): the vertical
/// reference of the centred wheel pressed by its static load (nominal
/// approach), its static normal force per slot (tread, flange) and
/// (wheelset, rail).
#[allow(clippy::type_complexity)]
fn wheel_references(
    vehicle: &VehicleModel,
    contact: &ContactModels,
) -> Result<(Vec<f64>, Vec<[f64; 2]>, Vec<(usize, Rail)>), SolverError> {
    let mut v_ref = Vec::new();
    let mut n_force = Vec::new();
    let mut wheels = Vec::new();
    for (w, ws) in vehicle.wheelsets.iter().enumerate() {
        for rail in Rail::BOTH {
            let (st, c) = contact.tables[w]
                .query(rail, &WheelsetPose::default(), &RailPose::default())
                .map_err(|e| {
                    SolverError::Setup(format!("contact table at the centred wheelset: {e}"))
                })?;
            let cand = c.tread.ok_or_else(|| {
                SolverError::Setup("no tread contact for the centred wheelset".into())
            })?;
            let q0 = ws.static_loads[rail.index()];
            let n0 = q0 / cand.contact_angle.cos();
            let delta0 = (n0 / cand.c_h).powf(2.0 / 3.0);
            v_ref.push(delta0 / cand.contact_angle.cos() + cand.gap - st.vertical);
            n_force.push([n0, 0.0]);
            wheels.push((w, rail));
        }
    }
    Ok((v_ref, n_force, wheels))
}

/// Whether a wheel loads the track's DOFs (on the section or on the
/// continuation within its reach of an end).
fn on_track_dofs(wheels: &[WheelAt], chs: &[Channel]) -> bool {
    (wheels.iter()).any(|w| w.channel.is_some_and(|ch| chs[ch].len > 0))
}

impl<'a> FullMethod<'a> {
    /// Sets up the run: the vehicle starts at rest-attitude (`q = 0`, its
    /// static equilibrium on level straight track) on the track before the
    /// flexible section (rigid with pinned ends; on the far continuation's
    /// static depth and compliance with elastic ones), the track in its
    /// static state under gravity;
    /// on a curve the vehicle then settles into its curving state
    /// (`FullMethod::settle`).
    pub fn new(
        track: TrackRef<'a>,
        vehicle: &'a VehicleModel,
        contact: &'a ContactModels,
        spec: RunSpec,
        options: FullOptions,
    ) -> Result<Self, SolverError> {
        spec.check()?;
        if spec.speed <= 0.0 {
            return Err(SolverError::Setup(format!(
                "a full run needs a speed > 0; got {} m/s",
                spec.speed
            )));
        }
        if contact.tables.len() != vehicle.wheelsets.len() {
            return Err(SolverError::Setup(
                "one contact table per wheelset is needed".into(),
            ));
        }
        let dofs = vehicle
            .wheelsets
            .iter()
            .map(|w| match (w.y, w.yaw) {
                (Some(y), Some(yaw)) => Ok(WheelsetDofs {
                    y,
                    z: w.z,
                    roll: w.roll,
                    yaw,
                }),
                _ => Err(SolverError::Setup(format!(
                    "wheelset {} has no lateral and yaw coordinates: the full method needs a vehicle assembled in full mode",
                    w.name
                ))),
            })
            .collect::<Result<Vec<_>, _>>()?;
        let (mm, cm, km) = track.matrices();
        let coef = spec.scheme.coefficients(spec.dt);
        let s = add_scaled(
            &add_scaled(km, mm, coef.a0, "effective")?,
            cm,
            coef.a1,
            "effective",
        )?;
        let cols = Columns::new(SpdFactor::with_ordering(
            &s,
            "effective track",
            Ordering::Twisted,
        )?);
        // The track's static state under gravity.
        let mut u = track.gravity().to_vec();
        let mut kf = SpdFactor::new(km, "track stiffness")?;
        kf.solve_in_place(&mut u);
        let gaps = track.gaps();
        if !gaps.is_empty() {
            let sol = match track {
                TrackRef::Flexible(m) => m.solve_static_with(&mut kf, &[], true)?,
                TrackRef::Moving(_) => unreachable!("the moving track has no gaps"),
            };
            u = sol.u;
        }
        let n = u.len();
        let nv = vehicle.n_dof();
        let c_eff = &vehicle.damping + vehicle.gyroscopic(spec.speed);
        let s_v = &vehicle.stiffness + &vehicle.mass * coef.a0 + &c_eff * coef.a1;
        let fast = s_v.clone().try_inverse();
        let (v_ref, n_force, wheels) = wheel_references(vehicle, contact)?;
        let mut q = DVector::zeros(nv);
        if options.initial_offset != 0.0 {
            for (k, kind) in vehicle.dof_kind.iter().enumerate() {
                if *kind == DofKind::Lateral {
                    q[k] = options.initial_offset;
                }
            }
        }
        let n_wheels = wheels.len();
        let static_q: Vec<f64> = (wheels.iter())
            .map(|&(w, rail)| vehicle.wheelsets[w].static_loads[rail.index()])
            .collect();
        let (off_level, datum) = far_datum(track, vehicle, &wheels, &static_q);
        let samples = wheels
            .iter()
            .map(|&(w, rail)| WheelSample {
                x: spec.start_x + vehicle.wheelsets[w].x,
                rail,
                point: None,
                q: 0.0,
                y: 0.0,
                pressure: 0.0,
            })
            .collect();
        let mut sim = FullMethod {
            track,
            vehicle,
            contact,
            coef,
            cols: Some(cols),
            mc: SymPair::new(mm, cm),
            state: TrackState::at_rest(u),
            veh: VehicleState::at_rest(q),
            dofs,
            n_prev: n_force.clone(),
            n_force,
            patches: vec![[Patch::default(); 2]; n_wheels],
            f_gap: vec![0.0; gaps.len()],
            gap_channels: gaps.iter().map(Channel::from_gap).collect(),
            v_ref,
            s_v,
            c_eff,
            fast,
            block_inverse: None,
            track_active: false,
            time: 0.0,
            step: 0,
            stats: Stats {
                track_dofs: n,
                vehicle_dofs: nv,
                ..Default::default()
            },
            rail_loads: vec![[0.0; 3]; n_wheels],
            static_q,
            support: match track {
                TrackRef::Flexible(m) => m.continuation().map(|w| MovingSupport::of(&w)),
                TrackRef::Moving(_) => None,
            },
            under: vec![SupportState::default(); n_wheels],
            lateral_support: match track {
                TrackRef::Flexible(m) => m
                    .lateral_continuation()
                    .zip(m.roll_continuation())
                    .map(|(p, t)| [MovingSupport::lateral(&p), MovingSupport::roll(&t)]),
                TrackRef::Moving(_) => None,
            },
            under_lateral: vec![[SupportState::default(); 2]; n_wheels],
            off_level,
            datum,
            wheels,
            samples,
            spec,
            options,
        };
        sim.settle()?;
        Ok(sim)
    }

    /// Brings the vehicle to its quasi-static curving equilibrium on the
    /// track it starts on (creep forces at the running speed, flange
    /// contacts, the suspension over the curve's offsets, the uncompensated
    /// acceleration), by pseudo-transient continuation: the equations of
    /// motion at the start position, with a 2 ms step and extra
    /// mass-proportional damping (critical for a 1 Hz mode), while the curve
    /// and cant rise from straight track over the first second and are then
    /// held until the vehicle is at rest (at most 4 s). A static Newton from
    /// the centred position fails in flange contact; the dynamics do not.
    /// On straight track `q = 0` already is the equilibrium. A wheel on
    /// the continuation within its reach of the section's end settles on
    /// the section's static state (the track is not integrated here): the
    /// lead-in lets the rest die away.
    fn settle(&mut self) -> Result<(), SolverError> {
        let target = self.options.geometry;
        if target.is_tangent() && target.cant == 0.0 {
            return Ok(());
        }
        let xv = self.spec.position(0.0);
        let mut chs = Vec::new();
        // The continuation's oscillators at rest under the settling wheels.
        let statics = Coefficients::statics();
        let mut wheels = self.locate(xv, &mut chs, &statics);
        match self.track {
            TrackRef::Flexible(_) if wheels.iter().any(|w| w.point.is_some()) => {
                return Err(SolverError::Setup(
                    "a curving run must start with the whole vehicle before the flexible section"
                        .into(),
                ));
            }
            TrackRef::Moving(_) => {
                // The moving track's compliance is left out of the settling (the
                // dynamics take it up within the lead-in): the wheels settle on
                // rigid rails.
                chs.clear();
                for w in &mut wheels {
                    w.channel = None;
                }
            }
            TrackRef::Flexible(_) => {
                // Likewise the continuation's lateral and roll compliances
                // (a static compliance under the creep and flange forces
                // stalls the settling's iteration on the lagged contact
                // geometry; the lead-in takes them up on their oscillators).
                for w in &mut wheels {
                    if let Some(ch) = w.channel {
                        chs[ch + 1].compliance = 0.0;
                        chs[ch + 2].compliance = 0.0;
                    }
                    w.lateral_cross = 0.0;
                    w.lateral_support = None;
                }
            }
        }
        chs.extend(self.gap_channels.iter().copied());
        let dt = 2e-3;
        let coef = self.spec.scheme.coefficients(dt);
        let alpha = 4.0 * std::f64::consts::PI;
        let c_relax = &self.c_eff + &self.vehicle.mass * alpha;
        let s_v = &self.vehicle.stiffness + &self.vehicle.mass * coef.a0 + &c_relax * coef.a1;
        let fast = s_v.clone().try_inverse();
        let c_dyn = std::mem::replace(&mut self.c_eff, c_relax);
        let u_star = self.state.u.clone();
        let ramp = 500;
        let mut result = Ok(());
        for k in 1..=2000 {
            let lam = (k as f64 / ramp as f64).min(1.0);
            self.options.geometry = TrackGeometry {
                curvature: target.curvature * lam,
                cant_angle: target.cant_angle * lam,
                cant: target.cant * lam,
                ..target
            };
            let mut cols = self.cols.take().expect("columns present");
            let out = self.newton(
                &mut cols,
                &chs,
                &wheels,
                &u_star,
                xv,
                coef,
                &s_v,
                fast.as_ref(),
            );
            self.cols = Some(cols);
            let q1 = match out {
                Ok((y, q, _)) => {
                    self.keep_rail_loads(&wheels, &y);
                    self.advance_supports(&wheels, &statics);
                    q
                }
                Err(e) => {
                    result = Err(SolverError::Setup(format!(
                        "settling into the quasi-static curving state ({:.0} % of the curve, whose cant deficiency is {:.0} mm at this speed): {e}",
                        100.0 * lam,
                        1e3 * target.cant_deficiency(self.spec.speed)
                    )));
                    break;
                }
            };
            self.veh.update(&coef, q1);
            // At rest: every rate below 1 µm/s (or µrad/s), after the ramp.
            if k > ramp && self.veh.qd.amax() < 1e-6 {
                break;
            }
        }
        self.c_eff = c_dyn;
        self.options.geometry = target;
        self.veh.qd.fill(0.0);
        self.veh.qdd.fill(0.0);
        self.n_prev = self.n_force.clone();
        self.stats.newton_iterations = 0;
        self.stats.newton_max = 0;
        result
    }

    /// The contact patches with a FASTSIM evaluation in the last Newton
    /// iterate of the last step (after [`Self::new`]: of the settled start).
    pub fn contact_records(&self) -> Vec<ContactRecord> {
        let mut out = Vec::new();
        for (c, slots) in self.patches.iter().enumerate() {
            for (k, p) in slots.iter().enumerate() {
                let (w, rail) = self.wheels[c];
                out.extend(ContactRecord::of(p, w, rail, k));
            }
        }
        out
    }

    /// The continuation's oscillators at the end of a step of scheme `k`
    /// under the wheels' vertical loads just kept (at rest under a wheel
    /// on the section).
    fn advance_supports(&mut self, wheels: &[WheelAt], k: &Coefficients) {
        for (c, wa) in wheels.iter().enumerate() {
            self.under[c] = wa.support.map_or(SupportState::default(), |cond| {
                self.under[c].advanced(&cond, self.rail_loads[c][0], k)
            });
            let [l, r] = &self.under_lateral[c];
            let loads = self.rail_loads[c];
            self.under_lateral[c] = wa
                .lateral_support
                .map_or([SupportState::default(); 2], |[cl, cr]| {
                    [l.advanced(&cl, loads[1], k), r.advanced(&cr, loads[2], k)]
                });
        }
    }

    /// Keeps each wheel's vertical and lateral channel loads `y` of the
    /// step just taken (for the next step's start, `newton::fixed`).
    fn keep_rail_loads(&mut self, wheels: &[WheelAt], y: &[f64]) {
        for (load, wa) in self.rail_loads.iter_mut().zip(wheels) {
            *load = wa
                .channel
                .map_or([0.0; 3], |ch| [y[ch], y[ch + 1], y[ch + 2]]);
        }
    }

    /// Locates the wheels at reference position `xv`; their channels first
    /// in `chs`. Off the section the vertical channel's compliance is the
    /// continuation's oscillator's under the wheel in a step of scheme `k`
    /// (its predicted displacement goes into the step's `z*`,
    /// `newton::fixed`).
    fn locate(&self, xv: f64, chs: &mut Vec<Channel>, k: &Coefficients) -> Vec<WheelAt> {
        let mut out = Vec::with_capacity(self.wheels.len());
        for (c, &(w, rail)) in self.wheels.iter().enumerate() {
            let s = xv + self.vehicle.wheelsets[w].x;
            // The vertical level is measured from the vehicle's datum.
            let mut irr_z = self
                .spec
                .irregularity
                .as_ref()
                .map_or((0.0, 0.0), |i| i.at(rail, s));
            irr_z.0 -= self.datum[c];
            let irr_y = self
                .options
                .lateral_irregularity
                .as_ref()
                .map_or((0.0, 0.0), |i| i.at(rail, s));
            let mut support = None;
            // Off the section, the lateral compliance from the other wheel
            // of the wheelset ([`crate::track::continuation::LateralPair`]).
            let mut cross = 0.0;
            let mut lateral_support = None;
            let mut under = |mut vertical: Channel| {
                let cond = self.support.map_or(
                    Condensed {
                        compliance: vertical.compliance,
                        predicted: 0.0,
                    },
                    |s| s.condense(vertical.compliance, &self.under[c], k),
                );
                vertical.compliance = cond.compliance;
                support = Some(cond);
                vertical
            };
            let (channel, point) = match self.track {
                TrackRef::Flexible(m) => {
                    let (x0, x1) = m.rail_range();
                    // Laterally and in roll, as vertically: within the
                    // continuation's reach the end's motion carried out
                    // and the clamped rail's compliance, beyond it the
                    // infinite track's compliance about its undeflected
                    // line (the other wheels' lateral forces and moments
                    // are not carried: their influence decays within a
                    // bogie's wheelbase).
                    let beyond = |ep: Option<EndPoint>, far: Option<[f64; 2]>| match ep {
                        Some(ep) => (Channel::from_end_point(&ep), ep.cross_compliance),
                        None => {
                            let [own, cross] = far.unwrap_or([0.0; 2]);
                            let far = Channel {
                                compliance: own,
                                ..Default::default()
                            };
                            (far, cross)
                        }
                    };
                    // Only off the section (the section's channels carry
                    // their own compliances): the wheel's own lateral and
                    // roll compliances ride on the continuation's
                    // oscillators (as the vertical one).
                    let mut off = |chs: &mut Vec<Channel>, vertical: Channel| {
                        let (mut lateral, lateral_cross) =
                            beyond(m.lateral_end_point(rail, s), m.far_lateral_compliance());
                        let far_roll = m.far_roll_compliance().map(|c| [c, 0.0]);
                        let (mut roll, _) = beyond(m.roll_end_point(rail, s), far_roll);
                        cross = lateral_cross;
                        lateral_support = self.lateral_support.map(|[ls, rs]| {
                            let u = &self.under_lateral[c];
                            let cond = [
                                ls.condense(lateral.compliance, &u[0], k),
                                rs.condense(roll.compliance, &u[1], k),
                            ];
                            lateral.compliance = cond[0].compliance;
                            roll.compliance = cond[1].compliance;
                            cond
                        });
                        let first = chs.len();
                        chs.extend([vertical, lateral, roll]);
                        (Some(first), None)
                    };
                    if s > x0 && s < x1 {
                        let pt = m.rail_point(rail, s).expect("inside");
                        let first = chs.len();
                        chs.push(Channel::from_dofs(
                            &pt.w_dofs,
                            &pt.w_shape,
                            pt.w_local_compliance,
                        ));
                        chs.push(Channel::from_dofs(
                            &pt.v_dofs,
                            &pt.v_shape,
                            pt.v_local_compliance,
                        ));
                        chs.push(Channel::from_dofs(&pt.roll_dofs, &pt.roll_shape, 0.0));
                        (Some(first), Some(pt))
                    } else if let Some(ep) = m.end_point(rail, s) {
                        // On the continuation (as the vertical method):
                        // the end's motion carried out, the clamped
                        // beam's compliance, its deflection under its
                        // weight and the other wheels beyond the end.
                        let others = (self.wheels.iter().zip(&self.static_q).enumerate())
                            .filter(|&(j, ((_, r), _))| j != c && *r == rail)
                            .map(|(_, (&(w2, _), &q))| (xv + self.vehicle.wheelsets[w2].x, q));
                        irr_z.0 += m.end_level(&ep, others);
                        off(chs, under(Channel::from_end_point(&ep)))
                    } else if let Some(g0) = m.far_compliance() {
                        // Beyond the reach: the infinite track's static
                        // depth and compliance.
                        irr_z.0 += self.off_level[c];
                        let far = Channel {
                            compliance: g0,
                            ..Default::default()
                        };
                        off(chs, under(far))
                    } else {
                        // Pinned ends: rigid track at the undeflected level.
                        (None, None)
                    }
                }
                TrackRef::Moving(m) => {
                    let first = chs.len();
                    chs.push(Channel::from_dofs(
                        &[Some(m.rail_dof(w, rail))],
                        &[1.0],
                        0.0,
                    ));
                    chs.push(Channel::from_dofs(
                        &[m.rail_lateral_dof(w, rail)],
                        &[1.0],
                        0.0,
                    ));
                    chs.push(Channel::default());
                    (Some(first), None)
                }
            };
            out.push(WheelAt {
                s,
                channel,
                point,
                irr_z,
                irr_y,
                support,
                lateral_cross: cross,
                lateral_support,
            });
        }
        out
    }
}

impl Method for FullMethod<'_> {
    /// Advances one step; the wheels' samples hold each wheel's (Q, Y): the
    /// vertical force on the rail and the lateral force on the rail toward
    /// its field side.
    fn step(&mut self) -> Result<(), SolverError> {
        let c = self.coef;
        let t1 = (self.step + 1) as f64 * c.dt;
        let xv = self.spec.position(t1);
        let mut chs = Vec::with_capacity(32);
        let wheels = self.locate(xv, &mut chs, &c);
        let any_on = on_track_dofs(&wheels, &chs);
        if any_on && !self.track_active {
            self.track_active = true;
        }
        let mut cols = self
            .cols
            .take()
            .expect("columns are put back after each step");
        let mut u_star = if self.track_active {
            let mut r = self.state.rhs(&c, &self.mc, self.track.gravity());
            cols.factor.solve_in_place(&mut r);
            r
        } else {
            self.state.unchanged()
        };
        chs.extend(self.gap_channels.iter().copied());
        self.time = t1;
        self.step += 1;
        let s_v = std::mem::take(&mut self.s_v);
        let fast = self.fast.take();
        let out = self.newton(
            &mut cols,
            &chs,
            &wheels,
            &u_star,
            xv,
            c,
            &s_v,
            fast.as_ref(),
        );
        self.s_v = s_v;
        self.fast = fast;
        let (y, q1, qy) = match out {
            Ok(v) => v,
            Err(e) => {
                self.cols = Some(cols);
                self.state.give_back(u_star);
                return Err(e);
            }
        };
        self.keep_rail_loads(&wheels, &y);
        self.advance_supports(&wheels, &c);
        if self.track_active {
            cols.add_responses(&chs, &y, &mut u_star);
            self.state.update(&c, u_star);
        } else {
            self.state.give_back(u_star);
        }
        self.cols = Some(cols);
        self.veh.update(&c, q1);
        for (k, (s, wa)) in self.samples.iter_mut().zip(&wheels).enumerate() {
            let pressure = self.patches[k]
                .iter()
                .filter_map(|p| Some(p.cand?.max_pressure(p.normal)))
                .fold(0.0, f64::max);
            *s = WheelSample {
                x: wa.s,
                rail: self.wheels[k].1,
                point: wa.point,
                q: qy[k].0,
                y: qy[k].1,
                pressure,
            };
        }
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
        self.dofs.len()
    }

    fn channels(&self) -> Channels {
        Channels {
            quantities: &Quantity::ALL,
            rail_deflection: false,
            wheelset_lateral: true,
        }
    }

    fn wheelset_lateral(&self, w: usize) -> f64 {
        self.veh.q[self.dofs[w].y]
    }

    fn forces_are_finite(&self) -> bool {
        self.n_force.iter().flatten().all(|n| n.is_finite())
    }

    fn state_is_sane(&self) -> bool {
        self.state.is_sane() && self.veh.is_sane()
    }

    fn initial_wheel_forces(&self) -> Vec<f64> {
        self.vehicle
            .wheelsets
            .iter()
            .flat_map(|w| w.static_loads)
            .collect()
    }

    fn stats(&self) -> Stats {
        Stats {
            columns: self.cols.as_ref().map_or(0, |c| c.computed),
            ..self.stats
        }
    }
}
