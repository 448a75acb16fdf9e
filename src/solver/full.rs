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
//! the vehicle's reference frame ([`super::curve`]); each part feels the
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
//! As the vertical solver ([`super::vertical`]): Newmark average
//! acceleration, the effective track matrix factored once, the wheel
//! channels (vertical, lateral, roll at each wheel on the flexible rail) and
//! the voided sleeper ends condensed exactly; a Newton iteration on the
//! normal forces, gap forces and vehicle coordinates whose Jacobian holds
//! the normal-contact and track couplings exactly, while the creep forces
//! (re-evaluated at every iterate) enter the residual only (their coupling
//! per step, `f dt / (m V)`, is of order 1e-2, so the iteration still
//! converges in a few steps). While no wheel has reached the flexible rail
//! the track is at rest in its static state and is not integrated.

use super::condense::{Channel, Columns};
use super::curve::TrackGeometry;
use super::moving_track::MovingTrack;
use super::scheme::{Coefficients, Newmark};
use super::vehicle_input::NonlinearForces;
use super::vertical::{Extreme, Irregularity, SolverError, Stats};
use crate::contact::fastsim::{Creepage, FastsimGrid, TangentialPatch, fastsim, linear};
use crate::contact::geometry::{
    ContactCandidate, PairState, RailPose, WheelsetPose, WheelsetTables,
};
use crate::contact::hertz::Elastic;
use crate::frame::Rail;
use crate::sparse::{Ordering, SpdFactor, SymPair, add_scaled};
use crate::track::TrackModel;
use crate::track::model::RailPoint;
use crate::track::response::PointForce;
use crate::vehicle::{DofKind, Part, Vehicle, VehicleSystem};
use faer::sparse::SparseColMat;
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;
use std::time::Instant;

/// From this Newton iterate on, the steps are relaxed by Aitken's factor.
const SLOW_ITERATION: usize = 6;

/// Newton iterates per step before the step fails.
const MAX_ITERATIONS: usize = 60;

/// One wheelset of the full vehicle.
#[derive(Clone, Debug)]
pub struct FullWheelset {
    /// Name.
    pub name: String,
    /// Longitudinal position in the vehicle frame, m.
    pub x: f64,
    /// Nominal rolling radius, m.
    pub radius: f64,
    /// Spin inertia about the axle, kg·m².
    pub spin_inertia: f64,
    /// DOF indices: lateral, vertical, roll, yaw.
    pub y: usize,
    /// Vertical.
    pub z: usize,
    /// Roll.
    pub roll: usize,
    /// Yaw.
    pub yaw: usize,
    /// Static wheel loads `[left, right]`, N.
    pub static_loads: [f64; 2],
}

/// The full vehicle as the solver sees it.
#[derive(Clone, Debug)]
pub struct FullVehicle {
    /// Name.
    pub name: String,
    /// Mass matrix (diagonal).
    pub mass: DMatrix<f64>,
    /// Suspension damping.
    pub damping: DMatrix<f64>,
    /// Stiffness (elastic and geometric).
    pub stiffness: DMatrix<f64>,
    /// Static contact load (balances gravity at q = 0 on level straight track).
    pub static_contact_load: DVector<f64>,
    /// Kind of each DOF.
    pub dof_kind: Vec<DofKind>,
    /// Longitudinal position of each DOF's part, m.
    pub dof_x: Vec<f64>,
    /// DOF names.
    pub dof_names: Vec<String>,
    /// The wheelsets.
    pub wheelsets: Vec<FullWheelset>,
    /// Nonlinear elements.
    pub nonlinear: Option<Arc<dyn NonlinearForces>>,
}

#[derive(Debug)]
struct SystemNonlinear(VehicleSystem);

impl NonlinearForces for SystemNonlinear {
    fn add(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        f: &mut DVector<f64>,
        k_t: &mut DMatrix<f64>,
        c_t: &mut DMatrix<f64>,
    ) {
        self.0.add_nonlinear(q, qd, f, k_t, c_t);
    }
}

impl FullVehicle {
    /// Assembles `vehicle` in full mode.
    pub fn new(vehicle: &Vehicle) -> Result<FullVehicle, crate::vehicle::VehicleError> {
        let sys = vehicle.assemble(crate::vehicle::Mode::Full)?;
        let dof_x = sys
            .dofs
            .iter()
            .map(|d| match d.part {
                Part::Body(b) => vehicle.bodies[b].cog[0],
                Part::Wheelset(w) => sys.wheelsets[w].x,
            })
            .collect();
        let wheelsets = sys
            .wheelsets
            .iter()
            .enumerate()
            .map(|(i, w)| FullWheelset {
                name: w.name.clone(),
                x: w.x,
                radius: w.wheel_radius,
                spin_inertia: w.spin_inertia,
                y: w.y.expect("full mode has wheelset lateral DOFs"),
                z: w.z,
                roll: w.roll,
                yaw: w.yaw.expect("full mode has wheelset yaw DOFs"),
                static_loads: sys.static_wheel_loads[i],
            })
            .collect();
        let has_nl = sys.elements.iter().any(|e| e.kind.is_nonlinear());
        Ok(FullVehicle {
            name: sys.vehicle.clone(),
            mass: sys.mass.clone(),
            damping: sys.damping.clone(),
            stiffness: sys.stiffness.clone(),
            static_contact_load: sys.static_contact_load.clone(),
            dof_kind: sys.dofs.iter().map(|d| d.kind).collect(),
            dof_x,
            dof_names: sys.dofs.iter().map(|d| d.name.clone()).collect(),
            wheelsets,
            nonlinear: if has_nl {
                Some(Arc::new(SystemNonlinear(sys)))
            } else {
                None
            },
        })
    }

    /// Number of DOFs.
    pub fn n_dof(&self) -> usize {
        self.mass.nrows()
    }

    /// The gyroscopic matrix of the wheelsets' spin at speed `v` (added to C).
    pub fn gyroscopic(&self, v: f64) -> DMatrix<f64> {
        let n = self.n_dof();
        let mut g = DMatrix::zeros(n, n);
        for w in &self.wheelsets {
            let h = w.spin_inertia * v / w.radius;
            g[(w.roll, w.yaw)] += h;
            g[(w.yaw, w.roll)] -= h;
        }
        g
    }
}

/// The wheel-rail contact models of a run.
#[derive(Clone, Debug)]
pub struct ContactModels {
    /// Geometry tables per wheelset (shared when the radii agree).
    pub tables: Vec<Arc<WheelsetTables>>,
    /// Friction coefficient.
    pub friction: f64,
    /// FASTSIM grid.
    pub grid: FastsimGrid,
    /// Wheel and rail steel.
    pub elastic: Elastic,
    /// Height of the rail head's reference point above the rail's neutral axis, m.
    pub head_height: f64,
    /// Taping-line half spacing of the wheels, m.
    pub half_spacing: f64,
}

/// The contact layout of a track: its rail inclination, the standard gauge.
pub fn track_layout(params: &crate::track::TrackParams) -> crate::contact::geometry::TrackLayout {
    crate::contact::geometry::TrackLayout {
        inclination: params.rail.inclination.0,
        ..Default::default()
    }
}

impl ContactModels {
    /// [`ContactModels::new`] on the layout ([`track_layout`]) and rail
    /// head height of the track `params`.
    pub fn on_track(
        vehicle: &FullVehicle,
        wheel: &crate::contact::Profile,
        rail: &crate::contact::Profile,
        params: &crate::track::TrackParams,
        friction: f64,
    ) -> Result<ContactModels, crate::contact::ContactError> {
        ContactModels::new(
            vehicle,
            wheel,
            rail,
            track_layout(params),
            friction,
            params.rail.head_height.0,
        )
    }

    /// Builds the geometry tables for each wheelset of `vehicle` from the
    /// wheel and rail profiles on the track's layout (gauge, inclination)
    /// and the wheelsets' radii (one table per distinct radius).
    pub fn new(
        vehicle: &FullVehicle,
        wheel: &crate::contact::Profile,
        rail: &crate::contact::Profile,
        track: crate::contact::geometry::TrackLayout,
        friction: f64,
        head_height: f64,
    ) -> Result<ContactModels, crate::contact::ContactError> {
        use crate::contact::geometry::{
            GeometryConfig, TableOptions, WheelsetGeometry, WheelsetLayout,
        };
        let mut built: Vec<(f64, Arc<WheelsetTables>)> = Vec::new();
        let mut tables = Vec::new();
        let mut half_spacing = 0.75;
        for ws in &vehicle.wheelsets {
            if let Some((_, t)) = built.iter().find(|(r, _)| (r - ws.radius).abs() < 1e-9) {
                tables.push(t.clone());
                continue;
            }
            let cfg = GeometryConfig {
                track,
                wheelset: WheelsetLayout {
                    nominal_radius: ws.radius,
                    ..WheelsetLayout::default()
                },
                ..GeometryConfig::default()
            };
            half_spacing = cfg.wheelset.taping_half_spacing();
            let geometry = WheelsetGeometry::symmetric(wheel, rail, &cfg)?;
            let t = Arc::new(geometry.tables(&TableOptions::default())?);
            built.push((ws.radius, t.clone()));
            tables.push(t);
        }
        Ok(ContactModels {
            tables,
            friction,
            grid: FastsimGrid::default(),
            elastic: Elastic::default(),
            head_height,
            half_spacing,
        })
    }
}

/// Settings of a full run.
#[derive(Clone, Debug)]
pub struct FullSpec {
    /// Forward speed, m/s.
    pub speed: f64,
    /// Time step, s.
    pub dt: f64,
    /// Scheme.
    pub scheme: Newmark,
    /// Vehicle reference position at t = 0, m.
    pub start_x: f64,
    /// End of the run (reference position), m.
    pub end_x: f64,
    /// Monitored zone.
    pub monitor: (f64, f64),
    /// History sample every this many steps.
    pub output_every: usize,
    /// Plan and cant.
    pub geometry: TrackGeometry,
    /// Vertical rail irregularity (down +).
    pub irregularity: Option<Irregularity>,
    /// Lateral rail irregularity (alignment, +y).
    pub lateral_irregularity: Option<Irregularity>,
    /// Lateral offset given to every wheelset and body at t = 0, m (stability checks).
    pub initial_offset: f64,
}

/// The largest values over the monitored zone.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FullMaxima {
    /// Vertical wheel-rail force Q, N.
    pub wheel_rail_force: Extreme,
    /// Y/Q.
    pub y_over_q: Extreme,
    /// Lateral wheel-rail force |Y|, N.
    pub lateral_force: Extreme,
    /// Vertical pad force, N.
    pub pad_force: Extreme,
    /// Lateral pad force |F|, N.
    pub lateral_pad_force: Extreme,
    /// Vertical ballast force per sleeper end, N.
    pub ballast_force: Extreme,
    /// Lateral ballast force per sleeper end |F|, N.
    pub lateral_ballast_force: Extreme,
    /// Rail foot stress (vertical bending, tension), Pa.
    pub rail_foot_stress: Extreme,
    /// Rail foot-edge stress (lateral bending), Pa.
    pub rail_lateral_stress: Extreme,
}

/// Maxima over time at one monitored sleeper.
#[derive(Clone, Debug, PartialEq)]
pub struct FullSleeperMaxima {
    /// Sleeper index.
    pub index: usize,
    /// Position, m.
    pub x: f64,
    /// Vertical pad force per rail, N.
    pub pad: [f64; 2],
    /// Lateral pad force magnitude per rail, N.
    pub lateral_pad: [f64; 2],
    /// Vertical ballast force per end, N.
    pub ballast: [f64; 2],
    /// Lateral ballast force magnitude per end, N.
    pub lateral_ballast: [f64; 2],
    /// Rail foot tension above the sleeper per rail, Pa.
    pub foot_stress: [f64; 2],
    /// Rail foot-edge stress above the sleeper per rail, Pa.
    pub lateral_stress: [f64; 2],
}

/// Recorded histories of a full run.
#[derive(Clone, Debug, Default)]
pub struct FullHistory {
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Vehicle reference position, m.
    pub position: Vec<f64>,
    /// Vertical force Q per wheel `[wheel][sample]`, N.
    pub q: Vec<Vec<f64>>,
    /// Lateral force Y per wheel (on the rail, toward its field side), N.
    pub y: Vec<Vec<f64>>,
    /// Wheelset lateral displacement `[wheelset][sample]`, m.
    pub wheelset_lateral: Vec<Vec<f64>>,
    /// Monitored sleepers.
    pub sleepers: Vec<usize>,
    /// Vertical pad force `[sleeper][rail][sample]`, N.
    pub pad: Vec<[Vec<f64>; 2]>,
    /// Lateral pad force, N.
    pub lateral_pad: Vec<[Vec<f64>; 2]>,
    /// Vertical ballast force, N.
    pub ballast: Vec<[Vec<f64>; 2]>,
    /// Lateral ballast force, N.
    pub lateral_ballast: Vec<[Vec<f64>; 2]>,
    /// Rail foot stress, Pa.
    pub foot_stress: Vec<[Vec<f64>; 2]>,
    /// Rail foot-edge stress, Pa.
    pub lateral_stress: Vec<[Vec<f64>; 2]>,
}

/// The result of a full run.
#[derive(Clone, Debug)]
pub struct FullResult {
    /// Statistics.
    pub stats: Stats,
    /// Time step, s.
    pub dt: f64,
    /// Maxima over the monitored zone.
    pub maxima: FullMaxima,
    /// Per monitored sleeper.
    pub sleepers: Vec<FullSleeperMaxima>,
    /// Histories.
    pub history: FullHistory,
}

impl FullResult {
    /// The vertical quantities as a [`super::vertical::RunResult`] (the
    /// common shape the outputs and the reduction read).
    pub fn to_vertical(&self, vehicle: &FullVehicle) -> super::vertical::RunResult {
        use super::vertical::{History, Maxima, RunResult, SleeperMaxima};
        let m = &self.maxima;
        let h = &self.history;
        RunResult {
            stats: self.stats,
            dt: self.dt,
            maxima: Maxima {
                wheel_rail_force: m.wheel_rail_force,
                pad_force: m.pad_force,
                ballast_force: m.ballast_force,
                rail_foot_stress: m.rail_foot_stress,
            },
            sleepers: self
                .sleepers
                .iter()
                .map(|s| SleeperMaxima {
                    index: s.index,
                    x: s.x,
                    pad: s.pad,
                    ballast: s.ballast,
                    foot_stress: s.foot_stress,
                })
                .collect(),
            history: History {
                time: h.time.clone(),
                position: h.position.clone(),
                wheel_force: h.q.clone(),
                rail_deflection: Vec::new(),
                sleepers: h.sleepers.clone(),
                pad: h.pad.clone(),
                ballast: h.ballast.clone(),
                foot_stress: h.foot_stress.clone(),
            },
            energy: Vec::new(),
            initial_wheel_forces: vehicle
                .wheelsets
                .iter()
                .flat_map(|w| w.static_loads)
                .collect(),
        }
    }
}

/// The track of a full run.
#[derive(Debug, Clone, Copy)]
pub enum FullTrack<'a> {
    /// The flexible track (assembled with `Subsystem::Full`).
    Flexible(&'a TrackModel),
    /// The moving track (built with [`MovingTrack::new_full`]).
    Moving(&'a MovingTrack),
}

type Sparse = SparseColMat<usize, f64>;

impl FullTrack<'_> {
    fn matrices(&self) -> (&Sparse, &Sparse, &Sparse) {
        match self {
            FullTrack::Flexible(m) => (&m.mass, &m.damping, &m.stiffness),
            FullTrack::Moving(m) => (&m.mass, &m.damping, &m.stiffness),
        }
    }
    fn gravity(&self) -> &[f64] {
        match self {
            FullTrack::Flexible(m) => &m.gravity,
            FullTrack::Moving(m) => &m.gravity,
        }
    }
    fn gaps(&self) -> &[crate::track::model::GapElement] {
        match self {
            FullTrack::Flexible(m) => &m.gaps,
            FullTrack::Moving(_) => &[],
        }
    }
}

/// One contact candidate's state in an iterate.
#[derive(Clone, Copy, Debug, Default)]
struct Patch {
    cand: Option<ContactCandidate>,
    /// Creep forces on the wheel in the contact frame.
    fx: f64,
    fy: f64,
    mz: f64,
    /// What the contact module was asked, for [`FullSimulation::contact_records`].
    pose: WheelsetPose,
    rail_pose: RailPose,
    state: PairState,
    creepage: Creepage,
    grid: Option<FastsimGrid>,
    normal: f64,
}

/// One contact patch as the last step evaluated it: the contact module's
/// inputs and outputs (for checks that the loop uses the module as is).
#[derive(Clone, Copy, Debug)]
pub struct ContactRecord {
    /// Wheelset index.
    pub wheelset: usize,
    /// The rail.
    pub rail: Rail,
    /// 0: tread, 1: flange.
    pub slot: usize,
    /// The wheelset pose given to the table query.
    pub wheelset_pose: WheelsetPose,
    /// The rail pose given to the table query.
    pub rail_pose: RailPose,
    /// The pair state the query returned.
    pub pair_state: PairState,
    /// The candidate the query returned.
    pub candidate: ContactCandidate,
    /// Normal force, N.
    pub normal: f64,
    /// Creepages given to FASTSIM.
    pub creepage: Creepage,
    /// The FASTSIM grid used.
    pub grid: FastsimGrid,
    /// FASTSIM's result.
    pub forces: crate::contact::fastsim::CreepForces,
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
}

/// Geometry of one wheel's kinematics in an iterate.
#[derive(Clone, Copy, Debug, Default)]
struct Kinematics {
    /// Rail head pose and its velocity.
    rail: RailPose,
    rail_rate: [f64; 3],
}

/// The full 3D simulation.
pub struct FullSimulation<'a> {
    track: FullTrack<'a>,
    vehicle: &'a FullVehicle,
    contact: &'a ContactModels,
    spec: FullSpec,
    coef: Coefficients,
    cols: Option<Columns>,
    mc: SymPair,
    u: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    q: DVector<f64>,
    qd: DVector<f64>,
    qdd: DVector<f64>,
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
    r: Vec<f64>,
    tmp1: Vec<f64>,
    tmp2: Vec<f64>,
    /// Per wheel: (wheelset, rail).
    wheels: Vec<(usize, Rail)>,
}

impl<'a> FullSimulation<'a> {
    /// Sets up the run: the vehicle starts at rest-attitude (`q = 0`, its
    /// static equilibrium on level straight track) on the rigid track before
    /// the flexible section, the track in its static state under gravity.
    pub fn new(
        track: FullTrack<'a>,
        vehicle: &'a FullVehicle,
        contact: &'a ContactModels,
        spec: FullSpec,
    ) -> Result<Self, SolverError> {
        let valid = spec.dt > 0.0 && spec.dt <= 1e-3 && spec.speed > 0.0 && spec.output_every > 0;
        if !valid {
            return Err(SolverError::Setup(format!(
                "a full run needs a speed > 0, 0 < dt <= 1 ms and output_every >= 1; got {} m/s, {} s, {}",
                spec.speed, spec.dt, spec.output_every
            )));
        }
        if contact.tables.len() != vehicle.wheelsets.len() {
            return Err(SolverError::Setup(
                "one contact table per wheelset is needed".into(),
            ));
        }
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
                FullTrack::Flexible(m) => m.solve_static_with(&mut kf, &[], true)?,
                FullTrack::Moving(_) => unreachable!("the moving track has no gaps"),
            };
            u = sol.u;
        }
        let n = u.len();
        let nv = vehicle.n_dof();
        let c_eff = &vehicle.damping + vehicle.gyroscopic(spec.speed);
        let s_v = &vehicle.stiffness + &vehicle.mass * coef.a0 + &c_eff * coef.a1;
        let fast = s_v.clone().try_inverse();
        // Wheel vertical references: the centred wheel pressed by its static load.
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
                // Normal force per wheel: [tread, flange].
                n_force.push([n0, 0.0]);
                wheels.push((w, rail));
            }
        }
        let mut q = DVector::zeros(nv);
        if spec.initial_offset != 0.0 {
            for (k, kind) in vehicle.dof_kind.iter().enumerate() {
                if *kind == DofKind::Lateral {
                    q[k] = spec.initial_offset;
                }
            }
        }
        let n_wheels = wheels.len();
        let mut sim = FullSimulation {
            track,
            vehicle,
            contact,
            coef,
            cols: Some(cols),
            mc: SymPair::new(mm, cm),
            v: vec![0.0; n],
            a: vec![0.0; n],
            u,
            q,
            qd: DVector::zeros(nv),
            qdd: DVector::zeros(nv),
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
            r: vec![0.0; n],
            tmp1: vec![0.0; n],
            tmp2: vec![0.0; n],
            wheels,
            spec,
        };
        sim.settle()?;
        Ok(sim)
    }

    /// Brings the vehicle to its quasi-static curving equilibrium on the
    /// rigid track it starts on (creep forces at the running speed, flange
    /// contacts, the suspension over the curve's offsets, the uncompensated
    /// acceleration), by pseudo-transient continuation: the equations of
    /// motion at the start position, with a 2 ms step and extra
    /// mass-proportional damping (critical for a 1 Hz mode), while the curve
    /// and cant rise from straight track over the first second and are then
    /// held until the vehicle is at rest (at most 4 s). A static Newton from
    /// the centred position fails in flange contact; the dynamics do not.
    /// On straight track `q = 0` already is the equilibrium.
    fn settle(&mut self) -> Result<(), SolverError> {
        let target = self.spec.geometry;
        if target.is_tangent() && target.cant == 0.0 {
            return Ok(());
        }
        let xv = self.position(0.0);
        let mut chs = Vec::new();
        let mut wheels = self.locate(xv, &mut chs);
        match self.track {
            FullTrack::Flexible(_) if wheels.iter().any(|w| w.channel.is_some()) => {
                return Err(SolverError::Setup(
                    "a curving run must start with the whole vehicle on the rigid track before the flexible section".into(),
                ));
            }
            FullTrack::Moving(_) => {
                // The moving track's compliance is left out of the settling (the
                // dynamics take it up within the lead-in): the wheels settle on
                // rigid rails.
                chs.clear();
                for w in &mut wheels {
                    w.channel = None;
                }
            }
            FullTrack::Flexible(_) => {}
        }
        chs.extend(self.gap_channels.iter().copied());
        let dt = 2e-3;
        let coef = self.spec.scheme.coefficients(dt);
        let alpha = 4.0 * std::f64::consts::PI;
        let c_relax = &self.c_eff + &self.vehicle.mass * alpha;
        let s_v = &self.vehicle.stiffness + &self.vehicle.mass * coef.a0 + &c_relax * coef.a1;
        let fast = s_v.clone().try_inverse();
        let c_dyn = std::mem::replace(&mut self.c_eff, c_relax);
        let u_star = self.u.clone();
        let ramp = 500;
        let mut result = Ok(());
        for k in 1..=2000 {
            let lam = (k as f64 / ramp as f64).min(1.0);
            self.spec.geometry = TrackGeometry {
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
                Ok((_, q, _)) => q,
                Err(e) => {
                    result = Err(SolverError::Setup(format!(
                        "settling into the quasi-static curving state ({:.0} % of the curve, whose cant deficiency is {:.0} mm at this speed): {e}",
                        100.0 * lam,
                        1e3 * target.cant_deficiency(self.spec.speed)
                    )));
                    break;
                }
            };
            for i in 0..q1.len() {
                let (q0, v0, a0) = (self.q[i], self.qd[i], self.qdd[i]);
                self.qdd[i] = coef.acceleration(q1[i], q0, v0, a0);
                self.qd[i] = coef.velocity(q1[i], q0, v0, a0);
            }
            self.q = q1;
            // At rest: every rate below 1 µm/s (or µrad/s), after the ramp.
            if k > ramp && self.qd.amax() < 1e-6 {
                break;
            }
        }
        self.c_eff = c_dyn;
        self.spec.geometry = target;
        self.qd.fill(0.0);
        self.qdd.fill(0.0);
        self.n_prev = self.n_force.clone();
        self.stats.newton_iterations = 0;
        self.stats.newton_max = 0;
        result
    }

    fn position(&self, t: f64) -> f64 {
        self.spec.start_x + self.spec.speed * t
    }

    /// The contact patches with a FASTSIM evaluation in the last Newton
    /// iterate of the last step (after [`Self::new`]: of the settled start).
    pub fn contact_records(&self) -> Vec<ContactRecord> {
        let mut out = Vec::new();
        for (c, slots) in self.patches.iter().enumerate() {
            for (k, p) in slots.iter().enumerate() {
                if let (Some(cand), Some(grid)) = (p.cand, p.grid) {
                    out.push(ContactRecord {
                        wheelset: self.wheels[c].0,
                        rail: self.wheels[c].1,
                        slot: k,
                        wheelset_pose: p.pose,
                        rail_pose: p.rail_pose,
                        pair_state: p.state,
                        candidate: cand,
                        normal: p.normal,
                        creepage: p.creepage,
                        grid,
                        forces: crate::contact::fastsim::CreepForces {
                            fx: p.fx,
                            fy: p.fy,
                            mz: p.mz,
                        },
                    });
                }
            }
        }
        out
    }

    /// Locates the wheels at reference position `xv`; their channels first in `chs`.
    fn locate(&self, xv: f64, chs: &mut Vec<Channel>) -> Vec<WheelAt> {
        let mut out = Vec::with_capacity(self.wheels.len());
        for &(w, rail) in &self.wheels {
            let s = xv + self.vehicle.wheelsets[w].x;
            let irr_z = self
                .spec
                .irregularity
                .as_ref()
                .map_or((0.0, 0.0), |i| i.at(rail, s));
            let irr_y = self
                .spec
                .lateral_irregularity
                .as_ref()
                .map_or((0.0, 0.0), |i| i.at(rail, s));
            let (channel, point) = match self.track {
                FullTrack::Flexible(m) => {
                    let (x0, x1) = m.rail_range();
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
                    } else {
                        (None, None)
                    }
                }
                FullTrack::Moving(m) => {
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
            });
        }
        out
    }

    /// Curve offsets `q_c`, their rates, and the frame forces at reference position `xv`.
    fn frame_terms(&self, xv: f64) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
        let g = &self.spec.geometry;
        let v = self.spec.speed;
        let n = self.vehicle.n_dof();
        let (mut qc, mut qcd, mut f) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
        let k0 = g.curvature_at(xv);
        let p0 = g.cant_angle_at(xv);
        let p0r = if g.transition_length > 0.0 {
            g.cant_angle_at(xv + 1e-3) - g.cant_angle_at(xv - 1e-3)
        } else {
            0.0
        } / 2e-3;
        for k in 0..n {
            let x = self.vehicle.dof_x[k];
            let s = xv + x;
            let m = self.vehicle.mass[(k, k)];
            match self.vehicle.dof_kind[k] {
                DofKind::Lateral => {
                    qc[k] = g.lateral_offset(xv, x);
                    qcd[k] = v * (g.heading_change(xv, x) - x * k0);
                    f[k] = m * g.lateral_acceleration(s, v);
                }
                DofKind::Vertical => f[k] = m * g.vertical_acceleration_change(s, v),
                DofKind::Yaw => {
                    qc[k] = g.heading_change(xv, x);
                    qcd[k] = v * (g.curvature_at(s) - k0);
                    f[k] = -m * v * v * g.curvature_rate_at(s);
                }
                DofKind::Roll => {
                    qc[k] = g.cant_angle_at(s) - p0;
                    let pr = if g.transition_length > 0.0 {
                        g.cant_angle_at(s + 1e-3) - g.cant_angle_at(s - 1e-3)
                    } else {
                        0.0
                    } / 2e-3;
                    qcd[k] = v * (pr - p0r);
                }
                DofKind::Pitch => {}
            }
        }
        // The wheelsets' spin in the frame's own yaw rate: M_roll = −I_s Ω V κ.
        for ws in &self.vehicle.wheelsets {
            f[ws.roll] -= ws.spin_inertia * v / ws.radius * v * g.curvature_at(xv + ws.x);
        }
        (qc, qcd, f)
    }

    /// Runs to the end.
    pub fn run(mut self) -> Result<FullResult, SolverError> {
        let t0 = Instant::now();
        let spec = self.spec.clone();
        let n_steps = ((spec.end_x - spec.start_x) / (spec.speed * spec.dt))
            .ceil()
            .max(0.0) as usize;
        let nw = self.wheels.len();
        let monitored: Vec<usize> = match self.track {
            FullTrack::Flexible(m) => (0..m.n_sleepers())
                .filter(|&i| {
                    let x = m.sleeper_x(i);
                    x >= spec.monitor.0 && x <= spec.monitor.1
                })
                .collect(),
            FullTrack::Moving(_) => Vec::new(),
        };
        let mut history = FullHistory {
            q: vec![Vec::new(); nw],
            y: vec![Vec::new(); nw],
            wheelset_lateral: vec![Vec::new(); self.vehicle.wheelsets.len()],
            sleepers: monitored.clone(),
            ..Default::default()
        };
        for list in [
            &mut history.pad,
            &mut history.lateral_pad,
            &mut history.ballast,
            &mut history.lateral_ballast,
            &mut history.foot_stress,
            &mut history.lateral_stress,
        ] {
            *list = vec![[Vec::new(), Vec::new()]; monitored.len()];
        }
        let mut maxima = FullMaxima::default();
        let mut smax: Vec<FullSleeperMaxima> = match self.track {
            FullTrack::Flexible(m) => monitored
                .iter()
                .map(|&i| FullSleeperMaxima {
                    index: i,
                    x: m.sleeper_x(i),
                    pad: [f64::NEG_INFINITY; 2],
                    lateral_pad: [0.0; 2],
                    ballast: [f64::NEG_INFINITY; 2],
                    lateral_ballast: [0.0; 2],
                    foot_stress: [f64::NEG_INFINITY; 2],
                    lateral_stress: [0.0; 2],
                })
                .collect(),
            FullTrack::Moving(_) => Vec::new(),
        };
        let mut loads: Vec<PointForce> = Vec::with_capacity(nw);
        for _ in 0..n_steps {
            let (wheels, qy) = self.advance()?;
            let t = self.time;
            if self.step % 64 == 0 && !self.state_is_sane() {
                return Err(SolverError::BlowUp {
                    time: t,
                    step: self.step,
                    cause: "the track or vehicle state is no longer finite or exceeds 1 m".into(),
                });
            }
            loads.clear();
            for (c, wa) in wheels.iter().enumerate() {
                let rail = self.wheels[c].1;
                let (qv, yv) = qy[c];
                if wa.s >= spec.monitor.0 && wa.s <= spec.monitor.1 {
                    maxima.wheel_rail_force.offer(qv, c, rail, t, wa.s);
                    maxima.lateral_force.offer(yv.abs(), c, rail, t, wa.s);
                    if qv > 1e3 {
                        maxima.y_over_q.offer(yv / qv, c, rail, t, wa.s);
                    }
                }
                if let Some(pt) = wa.point {
                    let side = rail.side();
                    // Forces on the rail in the track frame (for the moment recovery).
                    loads.push(PointForce {
                        rail,
                        point: pt,
                        vertical: qv,
                        lateral: side * yv,
                    });
                }
            }
            if let FullTrack::Flexible(m) = self.track {
                for (k, &i) in monitored.iter().enumerate() {
                    let f = m.sleeper_forces(i, &self.u, Some(&self.v));
                    let node = m.sleeper_node[i];
                    let x = m.sleeper_x(i);
                    for rail in Rail::BOTH {
                        let r = rail.index();
                        let st = m.foot_stress(node, rail, &self.u, Some(&self.a), &loads);
                        let sl = m.foot_edge_stress(node, rail, &self.u, Some(&self.a), &loads);
                        maxima.pad_force.offer(f.pad_vertical[r], i, rail, t, x);
                        maxima
                            .lateral_pad_force
                            .offer(f.pad_lateral[r].abs(), i, rail, t, x);
                        maxima
                            .ballast_force
                            .offer(f.ballast_vertical[r], i, rail, t, x);
                        maxima.lateral_ballast_force.offer(
                            f.ballast_lateral[r].abs(),
                            i,
                            rail,
                            t,
                            x,
                        );
                        maxima.rail_foot_stress.offer(st, i, rail, t, x);
                        maxima.rail_lateral_stress.offer(sl, i, rail, t, x);
                        let s = &mut smax[k];
                        s.pad[r] = s.pad[r].max(f.pad_vertical[r]);
                        s.lateral_pad[r] = s.lateral_pad[r].max(f.pad_lateral[r].abs());
                        s.ballast[r] = s.ballast[r].max(f.ballast_vertical[r]);
                        s.lateral_ballast[r] = s.lateral_ballast[r].max(f.ballast_lateral[r].abs());
                        s.foot_stress[r] = s.foot_stress[r].max(st);
                        s.lateral_stress[r] = s.lateral_stress[r].max(sl);
                        if self.step % spec.output_every == 0 {
                            history.pad[k][r].push(f.pad_vertical[r]);
                            history.lateral_pad[k][r].push(f.pad_lateral[r]);
                            history.ballast[k][r].push(f.ballast_vertical[r]);
                            history.lateral_ballast[k][r].push(f.ballast_lateral[r]);
                            history.foot_stress[k][r].push(st);
                            history.lateral_stress[k][r].push(sl);
                        }
                    }
                }
            }
            if self.step % spec.output_every == 0 {
                history.time.push(t);
                history.position.push(self.position(t));
                for c in 0..nw {
                    history.q[c].push(qy[c].0);
                    history.y[c].push(qy[c].1);
                }
                for (w, ws) in self.vehicle.wheelsets.iter().enumerate() {
                    history.wheelset_lateral[w].push(self.q[ws.y]);
                }
            }
        }
        self.stats.steps = self.step;
        self.stats.columns = self.cols.as_ref().map_or(0, |c| c.computed);
        self.stats.wall_time_s = t0.elapsed().as_secs_f64();
        Ok(FullResult {
            stats: self.stats,
            dt: spec.dt,
            maxima,
            sleepers: smax,
            history,
        })
    }

    fn state_is_sane(&self) -> bool {
        self.u.iter().all(|v| v.is_finite() && v.abs() < 1.0)
            && self.q.iter().all(|v| v.is_finite() && v.abs() < 1.0)
    }

    /// Advances one step; returns where the wheels are and each wheel's
    /// (Q, Y): the vertical force on the rail and the lateral force on the
    /// rail toward its field side.
    #[allow(clippy::type_complexity)]
    fn advance(&mut self) -> Result<(Vec<WheelAt>, Vec<(f64, f64)>), SolverError> {
        let c = self.coef;
        let t1 = (self.step + 1) as f64 * c.dt;
        let xv = self.position(t1);
        let n = self.u.len();
        let mut chs = Vec::with_capacity(32);
        let wheels = self.locate(xv, &mut chs);
        let any_on = wheels.iter().any(|w| w.channel.is_some());
        if any_on && !self.track_active {
            self.track_active = true;
        }
        let mut cols = self
            .cols
            .take()
            .expect("columns are put back after each step");
        let mut u_star = std::mem::take(&mut self.r);
        if self.track_active {
            for i in 0..n {
                let (u, v, a) = (self.u[i], self.v[i], self.a[i]);
                self.tmp1[i] = c.a0 * u + c.a2 * v + c.a3 * a;
                self.tmp2[i] = c.a1 * u + c.a4 * v + c.a5 * a;
            }
            self.mc.mul(&self.tmp1, &self.tmp2, &mut u_star);
            let g = self.track.gravity();
            for i in 0..n {
                u_star[i] += g[i];
            }
            cols.factor.solve_in_place(&mut u_star);
        } else {
            u_star.copy_from_slice(&self.u);
        }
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
                self.r = u_star;
                return Err(e);
            }
        };
        if self.track_active {
            cols.add_responses(&chs, &y, &mut u_star);
            for i in 0..n {
                let du = u_star[i] - self.u[i];
                let (v0, a0) = (self.v[i], self.a[i]);
                self.a[i] = c.a0 * du - c.a2 * v0 - c.a3 * a0;
                self.v[i] = c.a1 * du - c.a4 * v0 - c.a5 * a0;
            }
            self.r = std::mem::replace(&mut self.u, u_star);
        } else {
            self.r = u_star;
        }
        self.cols = Some(cols);
        for i in 0..q1.len() {
            let (q0, v0, a0) = (self.q[i], self.qd[i], self.qdd[i]);
            self.qdd[i] = c.acceleration(q1[i], q0, v0, a0);
            self.qd[i] = c.velocity(q1[i], q0, v0, a0);
        }
        self.q = q1;
        Ok((wheels, qy))
    }

    /// The Newton iteration of a step (see the module docs). Returns the
    /// channel loads, the vehicle coordinates and per wheel (Q, Y).
    ///
    /// Unknowns per contact slot (wheel c, tread/flange k): the normal force
    /// N and the tangential creep forces F_y, F_x (contact frame, on the
    /// wheel); then the gap forces; then the vehicle coordinates. The creep
    /// forces must be implicit: a lateral creep force on the light rail moves
    /// it within the step, which changes the lateral creepage (a creep
    /// damping f₂₂/V ≈ 2e5 N·s/m on a few kg of rail). Their Jacobian uses
    /// Kalker's linear coefficients scaled by FASTSIM's saturation
    /// (|F_fastsim| / |F_linear|).
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    fn newton(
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
        let vs = self.spec.speed;
        let m = chs.len();
        let mut g = DMatrix::zeros(m, m);
        if self.track_active {
            cols.coupling(chs, &mut g);
        }
        let z_star: Vec<f64> = chs.iter().map(|ch| ch.value(u_star)).collect();
        let z_prev: Vec<(f64, f64, f64)> = chs
            .iter()
            .map(|ch| (ch.value(&self.u), ch.value(&self.v), ch.value(&self.a)))
            .collect();
        let n_gc = self.gap_channels.len();
        let gap0 = m - n_gc;
        let gaps = self.track.gaps();
        let nw = wheels.len();
        let np = 2 * nw; // patches
        let nn = 3 * np; // N, Fy, Fx per patch
        let nv = self.vehicle.n_dof();
        let p = nn + n_gc;
        let dim = p + nv;
        let (qc, qcd, f_frame) = self.frame_terms(xv);
        let pv = &self.q * coef.a0 + &self.qd * coef.a2 + &self.qdd * coef.a3;
        let dv = &self.q * coef.a1 + &self.qd * coef.a4 + &self.qdd * coef.a5;
        let r_v = &self.vehicle.mass * pv + &self.c_eff * dv;
        let k_qc = &self.vehicle.stiffness * &qc + &self.vehicle.damping * &qcd;
        let mut patches = self.patches.clone();
        // Initial guess: forces extrapolated; vehicle by its predictor.
        let mut x = DVector::zeros(dim);
        for c in 0..nw {
            for k in 0..2 {
                let b = 3 * (2 * c + k);
                x[b] = (2.0 * self.n_force[c][k] - self.n_prev[c][k]).max(0.0);
                x[b + 1] = patches[c][k].fy;
                x[b + 2] = patches[c][k].fx;
            }
        }
        for j in 0..n_gc {
            x[nn + j] = self.f_gap[j];
        }
        for i in 0..nv {
            x[p + i] = self.q[i] + self.qd[i] * coef.dt + self.qdd[i] * (0.5 * coef.dt * coef.dt);
        }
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
        let l_half = self.contact.half_spacing;
        let h = self.contact.head_height;
        let mut jac = DMatrix::zeros(dim, dim);
        let mut res = DVector::zeros(dim);
        let mut y = vec![0.0; m];
        let mut z = vec![0.0; m];
        let mut qy = vec![(0.0, 0.0); nw];
        let mut kt = DMatrix::zeros(nv, nv);
        let mut ct = DMatrix::zeros(nv, nv);
        let mut fnl = DVector::zeros(nv);
        let mut gen_f = DVector::zeros(nv);
        // ∂(channel loads w, v, roll)/∂(N, Fy) per patch, and the generalised
        // directions on the wheelset of N, Fy, Fx.
        let mut dy = vec![[[0.0f64; 3]; 2]; np];
        let mut omega = 1.0f64;
        let mut dx_prev: Option<DVector<f64>> = None;
        for it in 1..=MAX_ITERATIONS {
            let qv = x.rows(p, nv).into_owned();
            let qdv = DVector::from_iterator(
                nv,
                (0..nv).map(|i| coef.velocity(qv[i], self.q[i], self.qd[i], self.qdd[i])),
            );
            // Loads from the unknowns and the current patch geometry.
            y.iter_mut().for_each(|v| *v = 0.0);
            gen_f.as_mut_slice().fill(0.0);
            for c in 0..nw {
                let (w, rail) = self.wheels[c];
                let side = rail.side();
                let ws = &self.vehicle.wheelsets[w];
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
                    gen_f[ws.y] += fwy;
                    gen_f[ws.z] += fwz;
                    gen_f[ws.roll] += l_off * fwz - cand.rolling_radius * fwy;
                    gen_f[ws.yaw] += -l_off * fx + patches[c][k].mz * cg;
                }
                qy[c] = (fz_r, side * fy_r);
                if let Some(ch) = wheels[c].channel {
                    y[ch] = fz_r;
                    y[ch + 1] = fy_r;
                    y[ch + 2] = mx_r;
                }
            }
            for j in 0..n_gc {
                y[gap0 + j] = -x[nn + j];
            }
            for i in 0..m {
                z[i] = z_star[i]
                    + if self.track_active {
                        (0..m).map(|k| g[(i, k)] * y[k]).sum::<f64>()
                    } else {
                        0.0
                    };
            }
            jac.as_mut_slice().fill(0.0);
            res.as_mut_slice().fill(0.0);
            // How a quantity read at wheel c's channels (combination `coefs`
            // of its vertical, lateral and roll rail displacements, local
            // compliances included) depends on the unknowns through the
            // channel loads: adds `scale · ∂/∂x` to row `row`.
            let through_rail =
                |jac: &mut DMatrix<f64>, row: usize, c: usize, coefs: [f64; 3], scale: f64| {
                    let Some(ch) = wheels[c].channel else { return };
                    for c2 in 0..nw {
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
                                for a in 0..3 {
                                    if coefs[a] == 0.0 {
                                        continue;
                                    }
                                    let mut zsum = 0.0;
                                    for bb in 0..3 {
                                        zsum += g[(ch + a, ch2 + bb)] * d[bb];
                                    }
                                    if c2 == c && a < 2 {
                                        zsum += chs[ch + a].compliance * d[a];
                                    }
                                    s += coefs[a] * zsum;
                                }
                                jac[(row, 3 * pi2 + col_off)] += scale * s;
                            }
                        }
                    }
                    for j in 0..n_gc {
                        let s: f64 = (0..3).map(|a| coefs[a] * g[(ch + a, gap0 + j)]).sum();
                        jac[(row, nn + j)] -= scale * s;
                    }
                };
            let mut creep_change = 0.0f64;
            for c in 0..nw {
                let (w, rail) = self.wheels[c];
                let side = rail.side();
                let ws = &self.vehicle.wheelsets[w];
                let wa = &wheels[c];
                let vel =
                    |i: usize, val: f64| coef.velocity(val, z_prev[i].0, z_prev[i].1, z_prev[i].2);
                let kin = match wa.channel {
                    Some(ch) => {
                        let zw = z[ch] + chs[ch].compliance * y[ch];
                        let zl = z[ch + 1] + chs[ch + 1].compliance * y[ch + 1];
                        let zr = z[ch + 2];
                        Kinematics {
                            rail: RailPose {
                                lateral: zl + h * zr + wa.irr_y.0,
                                vertical: zw + wa.irr_z.0,
                                roll: zr,
                            },
                            rail_rate: [
                                vel(ch + 1, zl) + h * vel(ch + 2, zr) + vs * wa.irr_y.1,
                                vel(ch, zw) + vs * wa.irr_z.1,
                                vel(ch + 2, zr),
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
                };
                let pose = WheelsetPose {
                    lateral: qv[ws.y],
                    vertical: qv[ws.z] + self.v_ref[c],
                    roll: qv[ws.roll],
                };
                let (st, cands) = self.contact.tables[w]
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
                let kappa = self.spec.geometry.curvature_at(wa.s);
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
                        jac[(r, r)] += 1.0;
                    }
                    let Some(cand) = cand else {
                        res[rn] = x[rn];
                        res[ry] = x[ry];
                        res[rx] = x[rx];
                        creep_change = creep_change
                            .max(patches[c][k].fy.abs())
                            .max(patches[c][k].fx.abs());
                        patches[c][k] = Patch::default();
                        continue;
                    };
                    let (sg, cg) = cand.contact_angle.sin_cos();
                    let tg = sg / cg;
                    let ew = cand.wheel_lateral;
                    // --- Normal contact.
                    let delta = (st.vertical - cand.gap) * cg;
                    let (nt, dn) = if delta > 0.0 {
                        let sq = delta.sqrt();
                        (cand.c_h * delta * sq, 1.5 * cand.c_h * sq)
                    } else {
                        (0.0, 0.0)
                    };
                    res[rn] = x[rn] - nt;
                    // dδ = cos γ (d vert + tan γ d lat + η_w dθ); vert = z + sLφ − R_vert,
                    // lat = s(y − r₀φ − R_lat), θ = s(φ − R_roll).
                    jac[(rn, p + ws.z)] -= dn * cg;
                    jac[(rn, p + ws.y)] -= dn * cg * tg * side;
                    jac[(rn, p + ws.roll)] -=
                        dn * cg * (side * l_half - tg * side * ws.radius + ew * side);
                    through_rail(
                        &mut jac,
                        rn,
                        c,
                        [-cg, -cg * tg * side, -cg * (tg * side * h + ew * side)],
                        -dn,
                    );
                    // --- Creep.
                    let nk = x[rn].max(0.0);
                    let r_k = cand.rolling_radius;
                    let l_off = side * (l_half + ew);
                    let (yv, psi) = (qv[ws.y], qv[ws.yaw]);
                    let (ydot, zdot, rdot, psidot) =
                        (qdv[ws.y], qdv[ws.z], qdv[ws.roll], qdv[ws.yaw]);
                    let slip_x =
                        vs * (1.0 - r_k / ws.radius) - psidot * l_off - vs * kappa * (yv + l_off);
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
                        jac[(ry, rn)] -= f.fy * dfn;
                        jac[(rx, rn)] -= f.fx * dfn;
                    }
                    res[ry] = x[ry] - patch.fy;
                    res[rx] = x[rx] - patch.fx;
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
                    for (row, d) in [(rx, dc[0]), (ry, dc[1])] {
                        let dot = |g: &[f64; 3]| d[0] * g[0] + d[1] * g[1] + d[2] * g[2];
                        jac[(row, p + ws.y)] -= dot(&g_y);
                        jac[(row, p + ws.z)] -= dot(&g_z);
                        jac[(row, p + ws.roll)] -= dot(&g_roll);
                        jac[(row, p + ws.yaw)] -= dot(&g_yaw);
                        let coefs: [f64; 3] =
                            std::array::from_fn(|a| (0..3).map(|k| d[k] * g_rail[k][a]).sum());
                        through_rail(&mut jac, row, c, coefs, -1.0);
                    }
                    let old = &patches[c][k];
                    creep_change = creep_change
                        .max((patch.fx - old.fx).abs())
                        .max((patch.fy - old.fy).abs());
                    patches[c][k] = patch;
                }
            }
            // Gap rows.
            for j in 0..n_gc {
                let e = &gaps[j];
                let zg = z[gap0 + j];
                let (z0, v0, a0) = z_prev[gap0 + j];
                let zd = coef.velocity(zg, z0, v0, a0);
                let (phi, dphi) = e.law(zg, zd, coef.a1);
                let row = nn + j;
                res[row] = x[row] - phi;
                jac[(row, row)] += 1.0;
                for c2 in 0..nw {
                    let Some(ch2) = wheels[c2].channel else {
                        continue;
                    };
                    for k2 in 0..2 {
                        let pi2 = 2 * c2 + k2;
                        for (col_off, d) in [(0usize, &dy[pi2][0]), (1, &dy[pi2][1])] {
                            let s: f64 = (0..3).map(|b| g[(gap0 + j, ch2 + b)] * d[b]).sum();
                            jac[(row, 3 * pi2 + col_off)] -= dphi * s;
                        }
                    }
                }
                for j2 in 0..n_gc {
                    jac[(row, nn + j2)] += dphi * g[(gap0 + j, gap0 + j2)];
                }
            }
            // Vehicle rows: S_v q − r_v − F_static − Σ F_c + K q_c + C q̇_c − F_frame − f_nl = 0.
            let mut rv =
                s_v * &qv - &r_v - &self.vehicle.static_contact_load - &gen_f + &k_qc - &f_frame;
            kt.as_mut_slice().fill(0.0);
            let mut nonlinear_active = false;
            if let Some(nl) = &self.vehicle.nonlinear {
                fnl.as_mut_slice().fill(0.0);
                ct.as_mut_slice().fill(0.0);
                let qa = &qv + &qc;
                let qda = &qdv + &qcd;
                nl.add(&qa, &qda, &mut fnl, &mut kt, &mut ct);
                rv -= &fnl;
                kt += &ct * coef.a1;
                nonlinear_active = kt.iter().any(|v| *v != 0.0);
            }
            for i in 0..nv {
                res[p + i] = rv[i];
                for k in 0..nv {
                    jac[(p + i, p + k)] = s_v[(i, k)] + kt[(i, k)];
                }
            }
            // ∂(−gen)/∂(N, Fy, Fx).
            for c in 0..nw {
                let (w, rail) = self.wheels[c];
                let side = rail.side();
                let ws = &self.vehicle.wheelsets[w];
                for k in 0..2 {
                    let Some(cand) = patches[c][k].cand else {
                        continue;
                    };
                    let (sg, cg) = cand.contact_angle.sin_cos();
                    let l_off = side * (l_half + cand.wheel_lateral);
                    let r_k = cand.rolling_radius;
                    let b = 3 * (2 * c + k);
                    // N: fwy = −s sg N, fwz = −cg N.
                    jac[(p + ws.y, b)] += side * sg;
                    jac[(p + ws.z, b)] += cg;
                    jac[(p + ws.roll, b)] -= l_off * (-cg) - r_k * (-side * sg);
                    // Fy: fwy = cg Fy, fwz = −s sg Fy.
                    jac[(p + ws.y, b + 1)] -= cg;
                    jac[(p + ws.z, b + 1)] -= -side * sg;
                    jac[(p + ws.roll, b + 1)] -= l_off * (-side * sg) - r_k * cg;
                    // Fx: yaw moment −l Fx.
                    jac[(p + ws.yaw, b + 2)] -= -l_off;
                }
            }
            let res_f = (0..p).fold(0.0f64, |a, i| a.max(res[i].abs()));
            let res_v = rv.amax();
            let tol_v = tol.max(1e-13 * (s_v.amax() * qv.amax() + r_v.amax()));
            if res_f <= tol && res_v <= tol_v && creep_change <= tol {
                for c in 0..nw {
                    self.n_prev[c] = self.n_force[c];
                    self.n_force[c] = [x[6 * c].max(0.0), x[6 * c + 3].max(0.0)];
                }
                for j in 0..n_gc {
                    self.f_gap[j] = x[nn + j];
                }
                self.patches = patches;
                self.stats.newton_iterations += it;
                self.stats.newton_max = self.stats.newton_max.max(it);
                return Ok((y, qv, qy));
            }
            let singular = || SolverError::Newton {
                time: self.time,
                step: self.step,
                cause: "singular Jacobian (a wheel or body that nothing holds)".into(),
            };
            // Unknowns of slots without a contact candidate are trivial rows
            // (x ← 0): solve only for the active ones, the gaps and the vehicle.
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
            // The vehicle block's inverse: S_v's, or that of S_v + K_t with
            // the suspension tangents, kept while the block does not change.
            let block_inv = if nonlinear_active {
                let block = s_v + &kt;
                if !matches!(&self.block_inverse, Some((b, _)) if *b == block) {
                    self.block_inverse = block.clone().try_inverse().map(|inv| (block, inv));
                }
                self.block_inverse.as_ref().map(|(_, inv)| inv)
            } else {
                fast
            };
            let (dx1, dx2) = match block_inv {
                Some(sv_inv) => {
                    // Block elimination of the vehicle (its block is S_v).
                    let e = sv_inv * &cm;
                    let y2 = sv_inv * &r2;
                    let schur = &a - &b * &e;
                    let dx1 = schur.lu().solve(&(&r1 - &b * &y2)).ok_or_else(singular)?;
                    let dx2 = y2 - &e * &dx1;
                    (dx1, dx2)
                }
                None => {
                    let mut full = DMatrix::zeros(pa + nv, pa + nv);
                    full.view_mut((0, 0), (pa, pa)).copy_from(&a);
                    full.view_mut((0, pa), (pa, nv)).copy_from(&b);
                    full.view_mut((pa, 0), (nv, pa)).copy_from(&cm);
                    full.view_mut((pa, pa), (nv, nv))
                        .copy_from(&jac.view((p, p), (nv, nv)));
                    let mut rr = DVector::zeros(pa + nv);
                    rr.rows_mut(0, pa).copy_from(&r1);
                    rr.rows_mut(pa, nv).copy_from(&r2);
                    let d = full.lu().solve(&rr).ok_or_else(singular)?;
                    (d.rows(0, pa).into_owned(), d.rows(pa, nv).into_owned())
                }
            };
            for (r, &i) in active.iter().enumerate() {
                dx[i] = dx1[r];
            }
            dx.rows_mut(p, nv).copy_from(&dx2);
            // The contact geometry is lagged by one iterate; where it turns
            // fast with the lateral position (deep in the flange root) the
            // lag makes the iteration overshoot and alternate. From the slow
            // iterate on, the steps are relaxed by Aitken's factor (Irons and
            // Tuck), which damps the alternation; the solution is the same
            // fixed point.
            if it >= SLOW_ITERATION {
                if let Some(prev) = &dx_prev {
                    let diff: DVector<f64> = &dx - prev;
                    let dd = diff.norm_squared();
                    if dd > 0.0 {
                        omega = (-omega * prev.dot(&diff) / dd).clamp(0.1, 1.0);
                    }
                }
                x.axpy(-omega, &dx, 1.0);
                dx_prev = Some(dx.clone());
            } else {
                x -= &dx;
            }
            for k in 0..np {
                x[3 * k] = x[3 * k].max(0.0);
            }
            if x.iter().any(|v| !v.is_finite()) {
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
}
