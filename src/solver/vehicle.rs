//! The vehicle as the solver sees it: one model built from an assembled
//! [`VehicleSystem`] (in either [`Mode`]), which the vertical method reads
//! through its wheels and the full method through its wheelsets' degrees
//! of freedom; or a set of constant moving forces.
//!
//! The vehicle obeys (see [`crate::vehicle`] for where the matrices come from)
//!
//! ```text
//! M q'' + C q' + K q − f_nl(q, q') = F_contact
//! ```
//!
//! with `q` measured from static equilibrium on rigid level track and
//! `f_nl` the nonlinear suspension elements (bump stops, yaw dampers with
//! blow-off). Vertical view: `F_contact = Σ_w d_w (Q_w,static − Q_w)`, `Q_w`
//! the normal force of wheel `w` (compression positive, pushing the wheel
//! up) and `d_w` the generalised direction of its contact point (it moves
//! down by `d_w · q`); at zero speed on rigid track nothing moves. Full
//! view: the contact forces of each wheel's patches on its wheelset's
//! lateral, vertical, roll and yaw coordinates (see [`super::full`]).
//!
//! A vehicle can also be a set of constant moving forces (no dynamics),
//! the common benchmark of open vehicle-track codes.

use crate::frame::Rail;
use crate::vehicle::{DofKind, Mode, Part, Vehicle, VehicleError, VehicleSystem};
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// Nonlinear suspension forces (bump stops and the like).
pub trait NonlinearForces: Send + Sync + std::fmt::Debug {
    /// Adds the generalised forces acting ON the vehicle at `(q, qd)` to `f`,
    /// and their tangents as a stiffness `k_t += −∂f/∂q` and a damping
    /// `c_t += −∂f/∂qd` (the convention of [`crate::vehicle`]).
    fn add(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        f: &mut DVector<f64>,
        k_t: &mut DMatrix<f64>,
        c_t: &mut DMatrix<f64>,
    );
}

/// The nonlinear elements of an assembled [`VehicleSystem`].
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

/// One wheel of a vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct Wheel {
    /// Wheelset index (0 = leading).
    pub wheelset: usize,
    /// The rail it runs on.
    pub rail: Rail,
    /// Longitudinal position in the vehicle frame, m (+ forward).
    pub x: f64,
    /// Nominal rolling radius, m.
    pub radius: f64,
    /// Static wheel load on rigid level track, N.
    pub static_load: f64,
    /// Generalised direction `d_w` of the contact point (length = vehicle DOFs).
    pub direction: DVector<f64>,
}

/// One wheelset of a vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelsetModel {
    /// Name.
    pub name: String,
    /// Longitudinal position in the vehicle frame, m.
    pub x: f64,
    /// Nominal rolling radius, m.
    pub radius: f64,
    /// Spin inertia about the axle, kg·m².
    pub spin_inertia: f64,
    /// DOF index: vertical.
    pub z: usize,
    /// DOF index: roll.
    pub roll: usize,
    /// DOF index: lateral (full mode).
    pub y: Option<usize>,
    /// DOF index: yaw (full mode).
    pub yaw: Option<usize>,
    /// Static wheel loads `[left, right]`, N.
    pub static_loads: [f64; 2],
}

/// A multibody vehicle linearised about static equilibrium.
#[derive(Clone, Debug)]
pub struct VehicleModel {
    /// Name for reports.
    pub name: String,
    /// The mode it was assembled in.
    pub mode: Mode,
    /// Mass matrix.
    pub mass: DMatrix<f64>,
    /// Damping matrix.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix (elastic and geometric).
    pub stiffness: DMatrix<f64>,
    /// Static contact load (balances gravity at q = 0 on level straight track).
    pub static_contact_load: DVector<f64>,
    /// Kind of each DOF.
    pub dof_kind: Vec<DofKind>,
    /// Longitudinal position of each DOF's part, m.
    pub dof_x: Vec<f64>,
    /// Names of the generalised coordinates (for messages).
    pub dof_names: Vec<String>,
    /// The wheelsets.
    pub wheelsets: Vec<WheelsetModel>,
    /// The wheels, in order (wheelset by wheelset, left then right).
    pub wheels: Vec<Wheel>,
    /// Nonlinear elements, if any.
    pub nonlinear: Option<Arc<dyn NonlinearForces>>,
}

impl VehicleModel {
    /// Assembles `vehicle` in `mode`: its matrices, per wheel the
    /// contact-point direction `z ± h·φ` of its wheelset and its static
    /// load, per wheelset its coordinates.
    pub fn new(vehicle: &Vehicle, mode: Mode) -> Result<VehicleModel, VehicleError> {
        let sys = vehicle.assemble(mode)?;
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
            .map(|(i, w)| WheelsetModel {
                name: w.name.clone(),
                x: w.x,
                radius: w.wheel_radius,
                spin_inertia: w.spin_inertia,
                z: w.z,
                roll: w.roll,
                y: w.y,
                yaw: w.yaw,
                static_loads: sys.static_wheel_loads[i],
            })
            .collect();
        let mut wheels = Vec::new();
        for (w, ws) in sys.wheelsets.iter().enumerate() {
            for rail in Rail::BOTH {
                wheels.push(Wheel {
                    wheelset: w,
                    rail,
                    x: ws.x,
                    radius: ws.wheel_radius,
                    static_load: sys.static_wheel_loads[w][rail.index()],
                    direction: sys.wheel_vertical_direction(w, rail),
                });
            }
        }
        let has_nonlinear = sys.elements.iter().any(|e| e.kind.is_nonlinear());
        Ok(VehicleModel {
            name: sys.vehicle.clone(),
            mode,
            mass: sys.mass.clone(),
            damping: sys.damping.clone(),
            stiffness: sys.stiffness.clone(),
            static_contact_load: sys.static_contact_load.clone(),
            dof_kind: sys.dofs.iter().map(|d| d.kind).collect(),
            dof_x,
            dof_names: sys.dofs.iter().map(|d| d.name.clone()).collect(),
            wheelsets,
            wheels,
            nonlinear: if has_nonlinear {
                Some(Arc::new(SystemNonlinear(sys)))
            } else {
                None
            },
        })
    }

    /// Number of generalised coordinates.
    pub fn n_dof(&self) -> usize {
        self.mass.nrows()
    }

    /// The gyroscopic matrix of the wheelsets' spin at speed `v` (added to
    /// C; zero for wheelsets without a yaw coordinate).
    pub fn gyroscopic(&self, v: f64) -> DMatrix<f64> {
        let n = self.n_dof();
        let mut g = DMatrix::zeros(n, n);
        for w in &self.wheelsets {
            let Some(yaw) = w.yaw else { continue };
            let h = w.spin_inertia * v / w.radius;
            g[(w.roll, yaw)] += h;
            g[(yaw, w.roll)] -= h;
        }
        g
    }
}

/// A constant force moving with the vehicle.
#[derive(Clone, Debug, PartialEq)]
pub struct MovingForce {
    /// Longitudinal position in the vehicle frame, m.
    pub x: f64,
    /// The rail.
    pub rail: Rail,
    /// The force, N (down positive).
    pub force: f64,
}

/// What runs over the track in the vertical method.
// One per run, built once: no box needed.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub enum VehicleInput {
    /// A multibody vehicle through wheel-rail contact.
    Dynamic(VehicleModel),
    /// Constant forces, no vehicle dynamics.
    MovingForces {
        /// Name for reports.
        name: String,
        /// The forces.
        forces: Vec<MovingForce>,
    },
}

impl VehicleInput {
    /// Name for reports.
    pub fn name(&self) -> &str {
        match self {
            VehicleInput::Dynamic(v) => &v.name,
            VehicleInput::MovingForces { name, .. } => name,
        }
    }

    /// Longitudinal positions of the wheels/forces in the vehicle frame, with their rails.
    pub fn wheel_positions(&self) -> Vec<(f64, Rail)> {
        match self {
            VehicleInput::Dynamic(v) => v.wheels.iter().map(|w| (w.x, w.rail)).collect(),
            VehicleInput::MovingForces { forces, .. } => {
                forces.iter().map(|f| (f.x, f.rail)).collect()
            }
        }
    }

    /// Wheelset index of each wheel (moving forces: one "wheelset" per position).
    pub fn wheelsets(&self) -> Vec<usize> {
        match self {
            VehicleInput::Dynamic(v) => v.wheels.iter().map(|w| w.wheelset).collect(),
            VehicleInput::MovingForces { forces, .. } => {
                let mut xs: Vec<f64> = forces.iter().map(|f| f.x).collect();
                xs.sort_by(|a, b| b.total_cmp(a));
                xs.dedup();
                forces
                    .iter()
                    .map(|f| xs.iter().position(|x| *x == f.x).unwrap_or(0))
                    .collect()
            }
        }
    }

    /// The multibody vehicle, if this is one.
    pub fn dynamics(&self) -> Option<&VehicleModel> {
        match self {
            VehicleInput::Dynamic(v) => Some(v),
            VehicleInput::MovingForces { .. } => None,
        }
    }
}
