//! Track geometry in plan and cant: straight, transition, circular curve
//! (seed section 6.3, Table 4), and what it does to a
//! vehicle in the track-following frame.
//!
//! Along the track distance `s` (sleeper 0 at s = 0): straight up to `s₀`,
//! a transition of length `L_t` from `s₀` to `s₁ = s₀ + L_t` (clothoid:
//! curvature rising linearly from 0 to `κ = ±1/R`; cant rising linearly from
//! 0 to `E`), then the circular curve. With no transition the curve runs
//! over the whole track. The curve turns to the right (`κ > 0`, centre of
//! curvature at +y) or to the left; the **high rail** is the outer rail
//! (left for a right-hand curve) and is raised by the cant `E`, so the track
//! frame rolls by `φ_c = asin(E/G)` (right side down for a right-hand
//! curve; `G` the rail-centre distance).
//!
//! **Cant deficiency** `D = G·v²/(g·R) − E`; with V in km/h, R in m and D, E
//! in mm, the UK form `D = 11.82·V²/R − E` (with G = 1.503 m).
//!
//! **In the track-following frame** each part of the vehicle (coordinates
//! relative to the track at its own position) feels the uncompensated
//! lateral acceleration `a_y = −(v²κ cos φ_c − g sin φ_c)` (toward the low
//! rail when positive, outward when the speed exceeds the equilibrium
//! speed) and a vertical acceleration change `v²κ sin φ_c + g (cos φ_c − 1)`;
//! and the suspension, which joins parts at different positions along the
//! curve, sees the curve's geometric offsets of each part's track frame
//! relative to the vehicle's reference frame: lateral `y_c(x) = ∫₀ˣ ψ_c`,
//! yaw `ψ_c(x) = ∫ κ ds` and roll `φ_c(s + x) − φ_c(s)`.

use crate::frame::{GRAVITY, Rail};

/// Which way a curve turns.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    clap::ValueEnum,
)]
#[serde(rename_all = "lowercase")]
pub enum CurveDirection {
    /// Turning right (centre of curvature at +y): the left rail is the high rail.
    #[default]
    Right,
    /// Turning left: the right rail is the high rail.
    Left,
}

/// The plan and cant geometry of the track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackGeometry {
    /// Signed curvature of the circular curve, 1/m (0: tangent track).
    pub curvature: f64,
    /// Signed cant angle of the circular curve, rad.
    pub cant_angle: f64,
    /// Cant, m (>= 0).
    pub cant: f64,
    /// Rail-centre distance G, m.
    pub rail_centres: f64,
    /// Start of the transition, m (the curve starts at `start + length`).
    pub transition_start: f64,
    /// Transition length, m (0: none; the curve covers everything).
    pub transition_length: f64,
}

impl TrackGeometry {
    /// Tangent track.
    pub fn tangent(rail_centres: f64) -> Self {
        TrackGeometry {
            curvature: 0.0,
            cant_angle: 0.0,
            cant: 0.0,
            rail_centres,
            transition_start: f64::NEG_INFINITY,
            transition_length: 0.0,
        }
    }

    /// A curve of radius `radius` (m, > 0) with cant `cant` (m) turning
    /// `direction`, reached through a transition of `transition` m ending
    /// at `curve_start` (no transition: the curve everywhere).
    pub fn curve(
        radius: f64,
        cant: f64,
        direction: CurveDirection,
        rail_centres: f64,
        transition: f64,
        curve_start: f64,
    ) -> Self {
        let sign = match direction {
            CurveDirection::Right => 1.0,
            CurveDirection::Left => -1.0,
        };
        TrackGeometry {
            curvature: sign / radius,
            cant_angle: sign * (cant / rail_centres).clamp(-1.0, 1.0).asin(),
            cant,
            rail_centres,
            transition_start: if transition > 0.0 {
                curve_start - transition
            } else {
                f64::NEG_INFINITY
            },
            transition_length: transition,
        }
    }

    /// Is this tangent track?
    pub fn is_tangent(&self) -> bool {
        self.curvature == 0.0
    }

    /// Fraction of the full curve at `s`: 0 on the straight, 1 in the curve.
    fn ramp(&self, s: f64) -> f64 {
        if self.transition_length <= 0.0 {
            return 1.0;
        }
        ((s - self.transition_start) / self.transition_length).clamp(0.0, 1.0)
    }

    /// Curvature at `s`, 1/m.
    pub fn curvature_at(&self, s: f64) -> f64 {
        self.curvature * self.ramp(s)
    }

    /// Cant angle at `s`, rad.
    pub fn cant_angle_at(&self, s: f64) -> f64 {
        self.cant_angle * self.ramp(s)
    }

    /// Rate of change of curvature along the track at `s`, 1/m².
    pub fn curvature_rate_at(&self, s: f64) -> f64 {
        if self.transition_length > 0.0
            && s > self.transition_start
            && s < self.transition_start + self.transition_length
        {
            self.curvature / self.transition_length
        } else {
            0.0
        }
    }

    /// `F₁(s) = ∫ κ ds` from the start of the transition (closed form for
    /// the piecewise-linear curvature).
    fn heading(&self, s: f64) -> f64 {
        let k = self.curvature;
        let l = self.transition_length;
        if l <= 0.0 {
            return k * s;
        }
        let d = s - self.transition_start;
        if d <= 0.0 {
            0.0
        } else if d <= l {
            k * d * d / (2.0 * l)
        } else {
            k * l / 2.0 + k * (d - l)
        }
    }

    /// `F₂(s) = ∫ F₁ ds` (closed form).
    fn offset(&self, s: f64) -> f64 {
        let k = self.curvature;
        let l = self.transition_length;
        if l <= 0.0 {
            return k * s * s / 2.0;
        }
        let d = s - self.transition_start;
        if d <= 0.0 {
            0.0
        } else if d <= l {
            k * d * d * d / (6.0 * l)
        } else {
            let e = d - l;
            k * l * l / 6.0 + k * l / 2.0 * e + k * e * e / 2.0
        }
    }

    /// Heading change `∫ κ ds` from `s` to `s + x`, rad.
    pub fn heading_change(&self, s: f64, x: f64) -> f64 {
        self.heading(s + x) - self.heading(s)
    }

    /// Lateral offset of the track centre line at `s + x` from the tangent at
    /// `s`, m (`∫₀ˣ ψ_c`).
    pub fn lateral_offset(&self, s: f64, x: f64) -> f64 {
        self.offset(s + x) - self.offset(s) - x * self.heading(s)
    }

    /// Cant deficiency at speed `v` (m/s) in the circular curve, m:
    /// `G v²/(g R) − E` (0 on tangent track).
    pub fn cant_deficiency(&self, v: f64) -> f64 {
        if self.is_tangent() {
            return 0.0;
        }
        self.rail_centres * v * v * self.curvature.abs() / GRAVITY - self.cant
    }

    /// Uncompensated lateral acceleration along +y at `s` (m/s²) for speed v.
    pub fn lateral_acceleration(&self, s: f64, v: f64) -> f64 {
        let (k, p) = (self.curvature_at(s), self.cant_angle_at(s));
        -(v * v * k * p.cos() - GRAVITY * p.sin())
    }

    /// Change of the vertical acceleration (along +z, down) at `s` from level
    /// straight track, m/s².
    pub fn vertical_acceleration_change(&self, s: f64, v: f64) -> f64 {
        let (k, p) = (self.curvature_at(s), self.cant_angle_at(s));
        v * v * k * p.sin() + GRAVITY * (p.cos() - 1.0)
    }

    /// The high rail (the outer one), if curved.
    pub fn high_rail(&self) -> Option<Rail> {
        if self.curvature > 0.0 {
            Some(Rail::Left)
        } else if self.curvature < 0.0 {
            Some(Rail::Right)
        } else {
            None
        }
    }

    /// "high"/"low" on a curve, "left"/"right" on tangent track.
    pub fn rail_label(&self, rail: Rail) -> &'static str {
        match self.high_rail() {
            Some(h) if h == rail => "high",
            Some(_) => "low",
            None => rail.name(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cant_deficiency_uk_form() {
        // D = 11.82 V²/R − E (V km/h, R m, D and E mm) with G = 1.503 m.
        let g = TrackGeometry::curve(1200.0, 0.150, CurveDirection::Right, 1.503, 0.0, 0.0);
        let v_kmh: f64 = 201.0;
        let d = g.cant_deficiency(v_kmh / 3.6) * 1e3;
        let uk = 11.82 * v_kmh * v_kmh / 1200.0 - 150.0;
        assert!((d - uk).abs() < 0.1, "{d} {uk}");
        assert_eq!(g.high_rail(), Some(Rail::Left));
        assert_eq!(g.rail_label(Rail::Right), "low");
        assert_eq!(TrackGeometry::tangent(1.5).rail_label(Rail::Right), "right");
    }

    #[test]
    fn balance_speed_has_no_lateral_acceleration() {
        let g = TrackGeometry::curve(800.0, 0.150, CurveDirection::Left, 1.5, 0.0, 0.0);
        // v² / (g R) = E / G with sin: tan φ = v²/(gR).
        let phi = (0.150f64 / 1.5).asin();
        let v = (phi.tan() * GRAVITY * 800.0).sqrt();
        assert!(g.lateral_acceleration(10.0, v).abs() < 1e-12);
        // Faster: outward (the left curve's outside is +y).
        assert!(g.lateral_acceleration(10.0, 1.2 * v) > 0.0);
    }

    #[test]
    fn curve_offsets_are_the_circle_to_second_order() {
        let r = 550.0;
        let g = TrackGeometry::curve(r, 0.15, CurveDirection::Right, 1.5, 0.0, 0.0);
        let x = 5.25;
        assert!((g.heading_change(0.0, x) - x / r).abs() < 1e-14);
        assert!((g.lateral_offset(0.0, x) - x * x / (2.0 * r)).abs() < 1e-12);
        // Through a transition the curvature ramps linearly.
        let t = TrackGeometry::curve(r, 0.15, CurveDirection::Right, 1.5, 60.0, 100.0);
        assert_eq!(t.curvature_at(30.0), 0.0);
        assert!((t.curvature_at(70.0) - 0.5 / r).abs() < 1e-15);
        assert!((t.curvature_rate_at(70.0) - 1.0 / (r * 60.0)).abs() < 1e-15);
        // Heading over the whole transition: L/(2R).
        assert!((t.heading_change(40.0, 60.0) - 60.0 / (2.0 * r)).abs() < 1e-9);
        assert!((t.cant_angle_at(100.0) - (0.1f64).asin()).abs() < 1e-15);
    }
}
