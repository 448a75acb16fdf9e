//! Wheel–rail contact: profiles, contact geometry tables, Hertz, Kalker's
//! coefficients, FASTSIM (seed §4).
//!
//! What the solvers take from here: the vertical solver one Hertz contact
//! per wheel, `N = C_H δ^1.5` with `C_H` from the rolling radius and the
//! rail's crown radius ([`hertz`]; ≈ 9.6e10 N/m^1.5 for a 0.5 m wheel on
//! a 300 mm crown), loss of contact allowed. The full 3D solver the
//! geometry of real profiles (S1002 or a file on 60E1, inclined 1 in 40),
//! computed once into tables over each wheel's lateral shift and roll with
//! a tread and a flange candidate (two-point contact), a Hertz normal force
//! per patch, creepages from the wheelset kinematics, and FASTSIM with
//! Kalker's coefficients for the tangential forces. The semi-Hertzian
//! Kik–Piotrowski patch ([`semi_hertz`]) checks Hertz where the contact is
//! not elliptic; the solvers use Hertz.
//!
//! The module is self-contained (it knows nothing of the track or vehicle
//! modules) and is built for the curving solver's time-step loop:
//! everything expensive (profile resampling, the contact search) is done
//! once into tables; what runs every step (a table query, a Hertz constant,
//! a FASTSIM evaluation) costs well under a few microseconds.
//!
//! | item | what |
//! |---|---|
//! | [`profile`] | [`Profile`]: readers for SIMPACK `.prr`/`.prw`, MiniProf `.ban`/`.whl`, CSV; the smooth resampled [`ProfileCurve`] |
//! | [`s1002`] | the S1002 wheel generated from its EN 13715 / UIC 510-2 piecewise definition |
//! | [`rail60e1`] | the 60E1 rail head generated from its EN 13674-1 arcs |
//! | [`geometry`] | per wheel–rail pair contact search and tables over lateral shift and roll; the rigid-wheelset tables; equivalent conicity |
//! | [`hertz`] | Hertz ellipse from the principal relative curvatures (elliptic integrals), approach, p0, `C_H` |
//! | [`kalker`] | Kalker's linear-theory coefficients C11, C22, C23 from his table |
//! | [`fastsim`] | Kalker's simplified theory (FASTSIM), the linear theory, and the Shen–Hedrick–Elkins law as an independent check |
//! | [`semi_hertz`] | the Kik–Piotrowski semi-Hertzian patch for non-elliptic contact, and FASTSIM on its strips |
//!
//! # Frames and signs (relative to [`crate::frame`])
//!
//! The track frame is x forward, y to the right, z **down**; the left rail is
//! at y = −G/2, the right rail at y = +G/2.
//!
//! **Pair frame.** Each wheel–rail pair is described in a frame attached to
//! its rail, mirrored so that both sides read the same way:
//!
//! - η, lateral, positive toward the **field side** (away from the track
//!   centre). For the right rail η = +y, for the left rail η = −y; with
//!   `side` = [`Rail::side`](crate::frame::Rail::side) (−1 left, +1 right):
//!   `η = side · y`.
//! - z, vertical, positive **down** (as the track frame).
//! - A roll about x transforms as `θ_pair = side · φ_track`: a positive pair
//!   roll turns the field side down. (The track-frame roll φ is positive
//!   when the right side goes down.)
//!
//! Profiles are given in this frame: a wheel profile with its flange at
//! η < 0 and the taping line at η = 0 (z = 0 there, z positive toward the
//! rail, so the radius at a point is `r0 + z`); a rail profile with its
//! gauge face at η < 0, the top of its head at the origin. One profile file
//! therefore serves both sides.
//!
//! **Contact angle** γ at a contact point is the angle of the common tangent
//! to the pair's η axis, γ = −atan(dz_rail/dη): positive when the contact
//! normal leans toward the track centre (tread contact γ ≈ 1/40, flange
//! contact γ ≈ 60–70°). The normal force N on the wheel (compression
//! positive) has pair components `(−N sin γ, −N cos γ)` in (η, z): it pushes
//! the wheel up and toward the track centre. In the track frame the lateral
//! force on the wheel is `F_y = −side · N sin γ` and the vertical force
//! `F_z = −N cos γ`.
//!
//! **Penetration.** The tables give, for each contact candidate, the
//! vertical gap `g` between the profiles when the wheel is at its nominal
//! height (the height at which the centred wheel touches its rail). With
//! `v` the vertical displacement of the wheel's reference point relative to
//! the rail's reference point (z down, so positive = wheel moves toward the
//! rail), the normal approach of that candidate is
//! `δ = (v − g) · cos γ` when `v > g`, else the candidate is not in contact.
//! The normal force is then `N = C_H · δ^1.5`, with `C_H` stored in the
//! candidate (Hertz, [`hertz`]).
//!
//! **Creepages and forces** follow Kalker: creepages ξ (longitudinal), η
//! (lateral), φ (spin, 1/m) are the rigid slip velocities of the wheel
//! relative to the rail divided by the rolling speed, in the contact plane
//! (x forward, lateral along the contact-plane tangent); the tangential
//! forces `F_x, F_y` and the spin moment `M_z` returned by [`fastsim`] are
//! those **acting on the wheel**, and oppose the creepage (`F_x = −G c² C11 ξ`
//! in the linear range).

pub mod fastsim;
pub mod geometry;
pub mod hertz;
pub mod kalker;
pub mod profile;
pub mod semi_hertz;

pub use fastsim::{CreepForces, Creepage, FastsimGrid, TangentialPatch};
pub use geometry::{
    ContactCandidate, GeometryConfig, PairContacts, PairGeometry, PairState, PairTable, RailPose,
    Slot, TableOptions, TrackLayout, WheelsetGeometry, WheelsetLayout, WheelsetPose, WheelsetRow,
    WheelsetTables,
};
pub use hertz::{Elastic, HertzPatch, HertzShape};
pub use profile::{Profile, ProfileCurve, ProfileError, ProfileKind, rail60e1, s1002};

/// Everything that can go wrong in the contact module that is not a bad
/// profile file (those are [`ProfileError`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ContactError {
    /// A parameter outside its allowed range; the message says what is allowed.
    #[error("{name} = {}: {allowed}", crate::ranges::shown(*.value, ""))]
    Parameter {
        /// The parameter's name.
        name: &'static str,
        /// The value given (SI).
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The wheel and rail profiles never meet (no overlap, or no contact point
    /// in the searched range).
    #[error("no contact between wheel `{wheel}` and rail `{rail}`: {why}")]
    NoContact {
        /// The wheel profile's name.
        wheel: String,
        /// The rail profile's name.
        rail: String,
        /// Why.
        why: String,
    },
    /// A query outside the precomputed table.
    #[error(
        "{what} = {} is outside the contact table ({min} to {max}); build the table over a wider range",
        crate::ranges::shown(*.value, "")
    )]
    OutOfTable {
        /// Which coordinate.
        what: &'static str,
        /// The value asked for (SI).
        value: f64,
        /// The table's lower bound.
        min: f64,
        /// The table's upper bound.
        max: f64,
    },
    /// A profile problem found while building the geometry.
    #[error(transparent)]
    Profile(#[from] ProfileError),
}

/// Checks `lo <= value <= hi` (finite), else a [`ContactError::Parameter`].
pub(crate) fn check_range(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    allowed: &'static str,
) -> Result<(), ContactError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(ContactError::Parameter {
            name,
            value,
            allowed,
        })
    }
}

/// Poisson's ratio must lie in [0, 0.5].
pub(crate) fn check_poisson(value: f64) -> Result<(), ContactError> {
    check_range(
        "poisson",
        value,
        0.0,
        0.5,
        "Poisson's ratio must be between 0 and 0.5",
    )
}
