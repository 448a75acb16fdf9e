//! Independent reference solutions for the track: closed-form and
//! semi-analytical models that the finite-element flexible track and the
//! time-domain solver are checked against.
//!
//! Nothing here uses the finite-element track code: every function takes
//! plain parameter structs in SI units ([`BeamSection`], [`DiscreteSupport`],
//! [`PointLoad`]) and returns numbers, `(x, value)` pairs or
//! `(frequency, complex receptance)` points.
//!
//! | module | model | method |
//! |---|---|---|
//! | [`winkler`] | infinite beam on a continuous elastic (Winkler) foundation, static point loads | Euler–Bernoulli: Hetényi's closed form; Timoshenko: closed-form exponential solution |
//! | [`discrete`] | infinite beam on equally spaced elastic point supports, static | direct stiffness with exact beam elements; independent Fourier–Bloch (Floquet) series |
//! | [`dynamic_stiffness`] | exact dynamic stiffness of a Timoshenko (or Euler–Bernoulli) beam element | transfer matrix `exp(A·L)` in closed form (Cayley–Hamilton) |
//! | [`receptance`] | harmonic point receptance of a beam on periodic discrete supports (pad, half-sleeper mass, ballast) | exact element dynamic stiffness, semi-infinite periodic chains by repeated doubling |
//! | [`pinned_pinned`] | pinned–pinned frequency of one bay | simply supported Timoshenko / Euler beam, closed form |
//! | [`moving_load`] | steady-state constant load moving on an infinite beam on a damped Winkler foundation | residues at the roots of the characteristic polynomial (Fourier transform in the moving frame) |
//! | [`passing`] | sleeper- and element-passing frequencies, local shear and bending compliance of an element | closed forms |
//! | [`reference`](mod@reference) | the seed's Table 3 track data as these structs | data |
//! | [`problems`] | the canonical problems the tests and benchmarks share, with their reference values | data |
//!
//! ## Beam equations (used throughout)
//!
//! A straight beam along `x` with deflection `w` (positive **down**, `+z` of
//! [`crate::frame`]) and section rotation `ψ` (for Euler–Bernoulli `ψ = dw/dx`;
//! note the frame's pitch angle about `y` is `−ψ`). Timoshenko's equations,
//! harmonic `e^{iωt}`, distributed load `q` per length:
//!
//! ```text
//!   Q  = κGA (w' − ψ)            shear force
//!   M  = EI ψ'                   internal bending moment (hogging positive)
//!   Q' = −q − ρA ω² w   →  κGA (w'' − ψ') + ρA ω² w + q = 0
//!   M' = −Q − ρI ω² ψ   →  EI ψ'' + κGA (w' − ψ) + ρI ω² ψ = 0
//! ```
//!
//! with `ρA` the mass per length and `ρI = ρA · I/A` the rotary inertia per
//! length. Euler–Bernoulli is the limit `κGA → ∞`, `ρI → 0`
//! ([`BeamTheory::EulerBernoulli`]).
//!
//! **Reported signs** ([`BeamResponse`]): deflection positive down; rotation
//! `ψ`; bending moment **sagging positive** `M_s = −EI ψ'` (rail foot in
//! tension under a wheel; Hetényi's sign), shear force `V = dM_s/dx = Q`;
//! support, pad and ballast forces positive in compression (as
//! [`crate::frame`] fixes for reported forces).
//!
//! ## References
//!
//! - M. Hetényi, *Beams on Elastic Foundation*, University of Michigan Press,
//!   1946 (infinite beam under a point load, §2).
//! - S. P. Timoshenko, "On the correction for shear of the differential
//!   equation for transverse vibrations of prismatic bars", Phil. Mag. 41
//!   (1921) (beam equations; simply supported frequencies).
//! - W. P. Howson, F. W. Williams, "Natural frequencies of frames with axially
//!   loaded Timoshenko members", J. Sound Vib. 26 (1973) (exact dynamic
//!   stiffness of a Timoshenko member).
//! - D. J. Mead, "Wave propagation in continuous periodic structures",
//!   J. Sound Vib. 190 (1996) (periodic supports, Floquet waves).
//! - L. Frýba, *Vibration of Solids and Structures under Moving Loads*,
//!   Thomas Telford, 1999, ch. 5 (moving load on a beam on a Winkler
//!   foundation, critical speed).
//! - D. J. Thompson, *Railway Noise and Vibration*, Elsevier, 2009, ch. 3
//!   (track receptance, pinned–pinned resonance, rail and pad data).
//! - The seed paper, §3.1.1 (receptance, Fig. 3), §5 and eq. (1)
//!   (characteristic length, 1.25·π·L), Table 3 (track data).

pub mod discrete;
pub mod dynamic_stiffness;
pub mod moving_load;
pub mod passing;
pub mod pinned_pinned;
pub mod problems;
pub mod receptance;
pub mod reference;
pub mod winkler;

mod linalg;

use num_complex::Complex64;

/// Errors of the reference solutions: a parameter out of its range, or a
/// problem the method cannot solve (named, with the reason).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalyticError {
    /// A parameter outside its allowed range.
    #[error("{name} = {value} is not allowed: {allowed}")]
    InvalidParameter {
        /// The parameter (struct field or argument name).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
    /// The linear system of the method is singular (an exact resonance of an
    /// undamped system, or a degenerate parameter set).
    #[error("singular system in {context}: {reason}")]
    Singular {
        /// Where it happened.
        context: &'static str,
        /// Why (and what to change).
        reason: String,
    },
}

pub(crate) fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), AnalyticError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(AnalyticError::InvalidParameter {
            name,
            value,
            allowed,
        })
    }
}

/// Checks a foundation modulus `k` (N/m per m): finite, > 0.
pub(crate) fn check_foundation_modulus(k: f64) -> Result<(), AnalyticError> {
    check(
        "foundation_modulus",
        k,
        k > 0.0,
        "foundation modulus in N/m per m, finite and > 0",
    )
}

/// Which beam theory to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BeamTheory {
    /// Euler–Bernoulli: no shear deformation, no rotary inertia.
    EulerBernoulli,
    /// Timoshenko: shear deformation (`κGA`) and rotary inertia (`ρI`).
    #[default]
    Timoshenko,
}

/// A rail (beam) cross-section and material, SI units.
///
/// For bending in the other plane (lateral bending of a rail) give that
/// plane's second moment and shear coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamSection {
    /// Young's modulus `E`, Pa; finite, > 0.
    pub young: f64,
    /// Shear modulus `G`, Pa; finite, > 0 (isotropic: `E/(2(1+ν))`).
    pub shear_modulus: f64,
    /// Timoshenko shear coefficient `κ` (shear area / area); finite, in (0, 1].
    pub shear_coefficient: f64,
    /// Cross-section area `A`, m²; finite, > 0.
    pub area: f64,
    /// Second moment of area `I` about the bending axis, m⁴; finite, > 0.
    pub second_moment: f64,
    /// Mass per unit length `ρA`, kg/m; finite, ≥ 0.
    pub mass_per_length: f64,
}

impl BeamSection {
    /// A section of an isotropic material with Poisson's ratio `poisson`
    /// (`G = E / (2 (1 + ν))`).
    pub fn isotropic(
        young: f64,
        poisson: f64,
        shear_coefficient: f64,
        area: f64,
        second_moment: f64,
        mass_per_length: f64,
    ) -> Self {
        BeamSection {
            young,
            shear_modulus: young / (2.0 * (1.0 + poisson)),
            shear_coefficient,
            area,
            second_moment,
            mass_per_length,
        }
    }

    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), AnalyticError> {
        check(
            "young",
            self.young,
            self.young > 0.0,
            "Young's modulus in Pa, finite and > 0",
        )?;
        check(
            "shear_modulus",
            self.shear_modulus,
            self.shear_modulus > 0.0,
            "shear modulus in Pa, finite and > 0",
        )?;
        check(
            "shear_coefficient",
            self.shear_coefficient,
            self.shear_coefficient > 0.0 && self.shear_coefficient <= 1.0,
            "Timoshenko shear coefficient, in (0, 1]",
        )?;
        check(
            "area",
            self.area,
            self.area > 0.0,
            "cross-section area in m², finite and > 0",
        )?;
        check(
            "second_moment",
            self.second_moment,
            self.second_moment > 0.0,
            "second moment of area in m⁴, finite and > 0",
        )?;
        check(
            "mass_per_length",
            self.mass_per_length,
            self.mass_per_length >= 0.0,
            "mass per length in kg/m, finite and ≥ 0",
        )
    }

    /// Bending stiffness `EI`, N·m².
    pub fn bending_stiffness(&self) -> f64 {
        self.young * self.second_moment
    }

    /// Shear stiffness `κGA`, N.
    pub fn shear_stiffness(&self) -> f64 {
        self.shear_coefficient * self.shear_modulus * self.area
    }

    /// Rotary inertia per length `ρI = ρA · I / A`, kg·m.
    pub fn rotary_inertia(&self) -> f64 {
        self.mass_per_length * self.second_moment / self.area
    }

    /// The beam constants one theory uses.
    pub(crate) fn props(&self, theory: BeamTheory) -> BeamProps {
        match theory {
            BeamTheory::EulerBernoulli => BeamProps {
                ei: self.bending_stiffness(),
                shear_flexibility: 0.0,
                rho_a: self.mass_per_length,
                rho_i: 0.0,
            },
            BeamTheory::Timoshenko => BeamProps {
                ei: self.bending_stiffness(),
                shear_flexibility: 1.0 / self.shear_stiffness(),
                rho_a: self.mass_per_length,
                rho_i: self.rotary_inertia(),
            },
        }
    }
}

/// The constants of the beam equations for one theory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BeamProps {
    /// `EI`, N·m².
    pub ei: f64,
    /// `1/κGA`, 1/N (0 for Euler–Bernoulli).
    pub shear_flexibility: f64,
    /// `ρA`, kg/m.
    pub rho_a: f64,
    /// `ρI`, kg·m (0 for Euler–Bernoulli).
    pub rho_i: f64,
}

/// One elastic rail support of periodically supported track, per rail seat:
/// the rail pad, in series with the sleeper mass carried by this rail seat
/// on its ballast element.
///
/// ```text
///   rail ──[ pad k_p, c_p ]── m_s ──[ ballast k_b, c_b ]── ground
///
///   K_s(ω) = k_p* (k_b* − ω² m_s) / (k_p* + k_b* − ω² m_s),   k* = k + iωc
///   static: K_s(0) = k_p k_b / (k_p + k_b),  foundation modulus k = K_s(0)/d
/// ```
///
/// assumption: per rail seat the sleeper mass is half the sleeper's (both
/// rails loaded alike, so the sleeper bounces without rolling). An optional
/// rotational pad spring (`pad_rotational_k`, `pad_rotational_c`) resists the
/// rail's section rotation about the bending axis; the sleeper itself has no
/// rotation about that axis (seed §3.1.2), so the spring acts to ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiscreteSupport {
    /// Pad stiffness `k_p`, N/m; finite, > 0.
    pub pad_k: f64,
    /// Pad viscous damping `c_p`, N·s/m; finite, ≥ 0.
    pub pad_c: f64,
    /// Sleeper mass per rail seat `m_s`, kg; finite, ≥ 0.
    pub sleeper_mass: f64,
    /// Ballast stiffness per rail seat (sleeper end) `k_b`, N/m; finite, > 0.
    pub ballast_k: f64,
    /// Ballast viscous damping per rail seat `c_b`, N·s/m; finite, ≥ 0.
    pub ballast_c: f64,
    /// Support (sleeper) spacing `d`, m; finite, > 0.
    pub spacing: f64,
    /// Pad rotational stiffness about the bending axis, N·m/rad; finite, ≥ 0
    /// (0: no rotational restraint, the rail is free to rotate on the pad).
    pub pad_rotational_k: f64,
    /// Pad rotational damping about the bending axis, N·m·s/rad; finite, ≥ 0.
    pub pad_rotational_c: f64,
}

impl DiscreteSupport {
    /// Checks every field against its documented range.
    pub fn validate(&self) -> Result<(), AnalyticError> {
        check(
            "pad_k",
            self.pad_k,
            self.pad_k > 0.0,
            "pad stiffness in N/m, finite and > 0",
        )?;
        check(
            "pad_c",
            self.pad_c,
            self.pad_c >= 0.0,
            "pad damping in N·s/m, finite and ≥ 0",
        )?;
        check(
            "sleeper_mass",
            self.sleeper_mass,
            self.sleeper_mass >= 0.0,
            "sleeper mass per rail seat in kg, finite and ≥ 0",
        )?;
        check(
            "ballast_k",
            self.ballast_k,
            self.ballast_k > 0.0,
            "ballast stiffness per rail seat in N/m, finite and > 0",
        )?;
        check(
            "ballast_c",
            self.ballast_c,
            self.ballast_c >= 0.0,
            "ballast damping per rail seat in N·s/m, finite and ≥ 0",
        )?;
        check(
            "spacing",
            self.spacing,
            self.spacing > 0.0,
            "support spacing in m, finite and > 0",
        )?;
        check(
            "pad_rotational_k",
            self.pad_rotational_k,
            self.pad_rotational_k >= 0.0,
            "pad rotational stiffness in N·m/rad, finite and ≥ 0",
        )?;
        check(
            "pad_rotational_c",
            self.pad_rotational_c,
            self.pad_rotational_c >= 0.0,
            "pad rotational damping in N·m·s/rad, finite and ≥ 0",
        )
    }

    /// Static stiffness of one support, pad and ballast in series,
    /// `k_p k_b / (k_p + k_b)`, N/m.
    pub fn static_stiffness(&self) -> f64 {
        self.pad_k * self.ballast_k / (self.pad_k + self.ballast_k)
    }

    /// Equivalent continuous foundation modulus `k = K_s(0) / d`, N/m per m.
    pub fn foundation_modulus(&self) -> f64 {
        self.static_stiffness() / self.spacing
    }

    /// Vertical (translational) dynamic stiffness `K_s(ω)` seen by the rail,
    /// N/m, for angular frequency `omega` (rad/s), time factor `e^{iωt}`.
    pub fn dynamic_stiffness(&self, omega: f64) -> Complex64 {
        let kp = Complex64::new(self.pad_k, omega * self.pad_c);
        let kb = Complex64::new(self.ballast_k, omega * self.ballast_c);
        let sleeper = kb - omega * omega * self.sleeper_mass;
        kp * sleeper / (kp + sleeper)
    }

    /// Rotational dynamic stiffness of the pad about the bending axis,
    /// N·m/rad, `k_r + iωc_r`.
    pub fn rotational_dynamic_stiffness(&self, omega: f64) -> Complex64 {
        Complex64::new(self.pad_rotational_k, omega * self.pad_rotational_c)
    }

    /// Sleeper displacement per rail displacement at the rail seat,
    /// `k_p* / (k_p* + k_b* − ω² m_s)`: about 1 (phase ≈ 0°) when rail and
    /// sleeper move in phase on the ballast, phase towards 180° when the
    /// rail vibrates on the pad against the sleeper.
    pub fn sleeper_to_rail_ratio(&self, omega: f64) -> Complex64 {
        let kp = Complex64::new(self.pad_k, omega * self.pad_c);
        let kb = Complex64::new(self.ballast_k, omega * self.ballast_c);
        kp / (kp + kb - omega * omega * self.sleeper_mass)
    }
}

/// A static point force on the rail: `force` (N, positive down, `+z`) at
/// `position` (m) along the rail.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLoad {
    /// Position along the rail, m.
    pub position: f64,
    /// Force, N, positive downward.
    pub force: f64,
}

impl PointLoad {
    /// A force `force` (N, down) at `position` (m).
    pub fn new(position: f64, force: f64) -> Self {
        PointLoad { position, force }
    }
}

/// The static state of the beam at one section.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BeamResponse {
    /// Deflection `w`, m, positive downward.
    pub deflection: f64,
    /// Section rotation `ψ`, rad (`dw/dx` for Euler–Bernoulli).
    pub rotation: f64,
    /// Bending moment, N·m, sagging positive (`−EI ψ'`).
    pub moment: f64,
    /// Shear force `V = dM/dx = κGA (w' − ψ)`, N.
    pub shear_force: f64,
}

impl std::ops::Add for BeamResponse {
    type Output = BeamResponse;
    fn add(self, o: BeamResponse) -> BeamResponse {
        BeamResponse {
            deflection: self.deflection + o.deflection,
            rotation: self.rotation + o.rotation,
            moment: self.moment + o.moment,
            shear_force: self.shear_force + o.shear_force,
        }
    }
}

impl BeamResponse {
    /// The response scaled by `f` (linearity).
    pub fn scaled(self, f: f64) -> BeamResponse {
        BeamResponse {
            deflection: self.deflection * f,
            rotation: self.rotation * f,
            moment: self.moment * f,
            shear_force: self.shear_force * f,
        }
    }

    /// The response of the mirror-image problem (`x → −x`): deflection and
    /// moment are even, rotation and shear force odd.
    pub fn mirrored(self) -> BeamResponse {
        BeamResponse {
            deflection: self.deflection,
            rotation: -self.rotation,
            moment: self.moment,
            shear_force: -self.shear_force,
        }
    }
}

/// Characteristic length of the seed's eq. (1), `L = (4 EI / k)^{1/4}`, m,
/// for bending stiffness `ei` (N·m²) and foundation modulus `k` (N/m per m).
pub fn characteristic_length(ei: f64, k: f64) -> f64 {
    (4.0 * ei / k).powf(0.25)
}

/// The length beyond which the rail bending moment of a point load has
/// died out (seed §5): `1.25 · π · L`, m; the length to discard at each end
/// of a finite flexible section.
pub fn end_length(ei: f64, k: f64) -> f64 {
    1.25 * std::f64::consts::PI * characteristic_length(ei, k)
}
