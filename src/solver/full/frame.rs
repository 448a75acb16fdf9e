//! The curve frame terms of the full vehicle: each part's coordinates are
//! measured from the track at its own position (a track-following frame
//! per part), so the suspension, which joins parts at different positions
//! along a curve, sees `q + q_c`, with `q_c` the offsets of each part's
//! track frame from the vehicle's reference frame ([`crate::solver::curve`]);
//! and each part feels the frame's accelerations:
//!
//! ```text
//! lateral:  q_c = lateral offset of the part's frame,  q̇_c = V (Δψ − x κ₀),  F = m a_lat(s)
//! vertical: F = m Δa_vert(s)  (the change of the vertical acceleration with cant)
//! yaw:      q_c = Δψ (heading change),  q̇_c = V (κ(s) − κ₀),  F = −m V² κ'(s)
//! roll:     q_c = φ(s) − φ₀ (cant angle),  q̇_c = V (φ'(s) − φ'₀)
//! wheelset roll: M = −I_s Ω V κ(s)  (the spin in the frame's own yaw rate)
//! ```
//!
//! at the part's track position `s = x_v + x` (`x_v` the reference
//! position, `x` the part's offset in the vehicle), `κ₀`, `φ₀` at `x_v`.

use crate::solver::curve::TrackGeometry;
use crate::solver::vehicle::VehicleModel;
use crate::vehicle::DofKind;
use nalgebra::DVector;

/// The curve offsets `q_c`, their rates, and the frame forces of `vehicle`
/// at reference position `xv` and speed `v` on `g`.
pub(super) fn frame_terms(
    g: &TrackGeometry,
    vehicle: &VehicleModel,
    v: f64,
    xv: f64,
) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let n = vehicle.n_dof();
    let (mut qc, mut qcd, mut f) = (DVector::zeros(n), DVector::zeros(n), DVector::zeros(n));
    let k0 = g.curvature_at(xv);
    let p0 = g.cant_angle_at(xv);
    let p0r = if g.transition_length > 0.0 {
        g.cant_angle_at(xv + 1e-3) - g.cant_angle_at(xv - 1e-3)
    } else {
        0.0
    } / 2e-3;
    for k in 0..n {
        let x = vehicle.dof_x[k];
        let s = xv + x;
        let m = vehicle.mass[(k, k)];
        match vehicle.dof_kind[k] {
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
    for ws in &vehicle.wheelsets {
        f[ws.roll] -= ws.spin_inertia * v / ws.radius * v * g.curvature_at(xv + ws.x);
    }
    (qc, qcd, f)
}
