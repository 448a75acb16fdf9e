//! The 60E1 (UIC 60) rail head generated from its EN 13674-1 definition.
//!
//! The running surface of the head is a chain of tangent arcs, symmetric
//! about the rail's centre line (dimensions in mm, upright rail, crown at
//! the origin):
//!
//! - R300 crown, centre on the centre line 300 mm below the top, out to
//!   the lateral offset ±10.228 (a chord of 20.456);
//! - R80, tangent to it, out to ±26.0265 (a chord of 52.053);
//! - R13 at each corner, tangent to R80, until its tangent is the side
//!   face's slope;
//! - the side faces, inclined 1:20 to the vertical, down to the R3 fillet
//!   that joins them to the underside of the head (the line with slope
//!   1:2.75 through the centre line 51 mm below the top).
//!
//! The profile ends where each side face meets its R3 fillet: below that the
//! head turns back under itself and no wheel reaches it. The rail is
//! generated upright, in the pair frame of [`crate::contact`] (gauge face at η < 0,
//! z down); the geometry module inclines it (1 in 40 by default) about the
//! crown point.

use super::{Profile, ProfileKind, ProfilePoint};
use std::f64::consts::PI;

/// Crown radius, m.
pub const CROWN_RADIUS: f64 = 0.300;
/// Lateral half-extent of the crown arc, m.
pub const CROWN_HALF_WIDTH: f64 = 0.020456 / 2.0;
/// Second radius, m.
pub const SHOULDER_RADIUS: f64 = 0.080;
/// Lateral half-extent of the R80 arc, m.
pub const SHOULDER_HALF_WIDTH: f64 = 0.052053 / 2.0;
/// Gauge-corner radius, m.
pub const CORNER_RADIUS: f64 = 0.013;
/// Side-face inclination to the vertical (1:20): lateral per vertical.
pub const SIDE_SLOPE: f64 = 1.0 / 20.0;
/// Fillet between the side face and the underside of the head, m.
pub const UNDERSIDE_FILLET: f64 = 0.003;
/// Depth below the top at which the underside line meets the centre line, m.
pub const UNDERSIDE_DEPTH: f64 = 0.051;
/// Underside inclination (vertical per lateral), 1:2.75.
pub const UNDERSIDE_SLOPE: f64 = 1.0 / 2.75;

type P = [f64; 2];

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1]]
}
fn add(a: P, b: P) -> P {
    [a[0] + b[0], a[1] + b[1]]
}
fn scale(a: P, s: f64) -> P {
    [a[0] * s, a[1] * s]
}
fn unit(a: P) -> P {
    let n = a[0].hypot(a[1]);
    [a[0] / n, a[1] / n]
}

/// The key points of the gauge-side half (η < 0), from the crown outward.
#[derive(Clone, Copy, Debug)]
pub struct HeadGeometry {
    /// Centre of the crown arc.
    pub crown_centre: P,
    /// Crown–R80 tangent point.
    pub t1: P,
    /// Centre of the R80 arc.
    pub shoulder_centre: P,
    /// R80–R13 tangent point.
    pub t2: P,
    /// Centre of the R13 arc.
    pub corner_centre: P,
    /// R13–side face tangent point.
    pub t3: P,
    /// Side face–R3 fillet tangent point (the end of the profile).
    pub t4: P,
}

/// Constructs the tangent points from the definition.
pub fn head_geometry() -> HeadGeometry {
    let c0 = [0.0, CROWN_RADIUS];
    let e1 = -CROWN_HALF_WIDTH;
    let t1 = [
        e1,
        CROWN_RADIUS - (CROWN_RADIUS * CROWN_RADIUS - e1 * e1).sqrt(),
    ];
    let u1 = unit(sub(t1, c0));
    let c80 = add(c0, scale(u1, CROWN_RADIUS - SHOULDER_RADIUS));
    let e2 = -SHOULDER_HALF_WIDTH;
    let t2 = [
        e2,
        c80[1] - (SHOULDER_RADIUS * SHOULDER_RADIUS - (e2 - c80[0]).powi(2)).sqrt(),
    ];
    let u2 = unit(sub(t2, c80));
    let c13 = add(c80, scale(u2, SHOULDER_RADIUS - CORNER_RADIUS));
    // The side face runs down and outward with direction (−1/20, 1); its
    // outward normal from the corner centre is (−1, −1/20), normalised.
    let n3 = unit([-1.0, -SIDE_SLOPE]);
    let t3 = add(c13, scale(n3, CORNER_RADIUS));
    // Fillet R3 between the side face and the underside line, on the
    // material side of both: offset each by 3 mm inward and intersect.
    let d_side = unit([-SIDE_SLOPE, 1.0]);
    let n_side_in = [-d_side[1], d_side[0]]; // rotate toward +η: (1, 1/20)
    let n_side_in = if n_side_in[0] > 0.0 {
        n_side_in
    } else {
        scale(n_side_in, -1.0)
    };
    let q = [0.0, UNDERSIDE_DEPTH];
    let d_under = unit([1.0, UNDERSIDE_SLOPE]); // toward the centre line, downward
    let n_under_in = {
        let n = [d_under[1], -d_under[0]];
        if n[1] < 0.0 { n } else { scale(n, -1.0) } // pointing up, into the head
    };
    let a0 = add(t3, scale(n_side_in, UNDERSIDE_FILLET));
    let b0 = add(q, scale(n_under_in, UNDERSIDE_FILLET));
    // a0 + s d_side = b0 + t d_under.
    let det = d_side[0] * (-d_under[1]) - d_side[1] * (-d_under[0]);
    let rhs = sub(b0, a0);
    let s = (rhs[0] * (-d_under[1]) - rhs[1] * (-d_under[0])) / det;
    let fillet_centre = add(a0, scale(d_side, s));
    let t4 = sub(fillet_centre, scale(n_side_in, UNDERSIDE_FILLET));
    HeadGeometry {
        crown_centre: c0,
        t1,
        shoulder_centre: c80,
        t2,
        corner_centre: c13,
        t3,
        t4,
    }
}

/// Points of a convex arc (centre below the surface) from angle `from` to
/// `to` (rad, increasing; the radius vector's angle in the (η, z) plane).
fn arc_points(centre: P, r: f64, from: f64, to: f64, step: f64, out: &mut Vec<ProfilePoint>) {
    let n = (((to - from) * r) / step).ceil().max(1.0) as usize;
    for i in 0..n {
        let phi = from + (to - from) * i as f64 / n as f64;
        out.push(ProfilePoint {
            lateral: centre[0] + r * phi.cos(),
            vertical: centre[1] + r * phi.sin(),
            tangent_angle: phi + PI / 2.0,
            curvature: 1.0 / r,
        });
    }
}

fn angle_of(centre: P, p: P) -> f64 {
    (p[1] - centre[1]).atan2(p[0] - centre[0])
}

/// The upright 60E1 head, sampled every `step` m of arc length.
pub fn profile_sampled(step: f64) -> Profile {
    let g = head_geometry();
    let mut half = Vec::new();
    // Side face from the fillet up to the corner arc.
    let len = (g.t3[0] - g.t4[0]).hypot(g.t3[1] - g.t4[1]);
    let n = (len / step).ceil().max(1.0) as usize;
    let psi = (g.t3[1] - g.t4[1]).atan2(g.t3[0] - g.t4[0]);
    for i in 0..n {
        let t = i as f64 / n as f64;
        half.push(ProfilePoint {
            lateral: g.t4[0] + t * (g.t3[0] - g.t4[0]),
            vertical: g.t4[1] + t * (g.t3[1] - g.t4[1]),
            tangent_angle: psi,
            curvature: 0.0,
        });
    }
    arc_points(
        g.corner_centre,
        CORNER_RADIUS,
        angle_of(g.corner_centre, g.t3),
        angle_of(g.corner_centre, g.t2),
        step,
        &mut half,
    );
    arc_points(
        g.shoulder_centre,
        SHOULDER_RADIUS,
        angle_of(g.shoulder_centre, g.t2),
        angle_of(g.shoulder_centre, g.t1),
        step,
        &mut half,
    );
    arc_points(
        g.crown_centre,
        CROWN_RADIUS,
        angle_of(g.crown_centre, g.t1),
        -PI / 2.0,
        step,
        &mut half,
    );
    // The crown point, then the field side as the mirror image.
    let crown = ProfilePoint {
        lateral: 0.0,
        vertical: 0.0,
        tangent_angle: 0.0,
        curvature: 1.0 / CROWN_RADIUS,
    };
    let mut pts = half.clone();
    pts.push(crown);
    for p in half.iter().rev() {
        pts.push(ProfilePoint {
            lateral: -p.lateral,
            vertical: p.vertical,
            tangent_angle: -p.tangent_angle,
            curvature: p.curvature,
        });
    }
    Profile::from_oriented("60e1", ProfileKind::Rail, pts)
}

/// The upright 60E1 head, sampled every 0.01 mm.
pub fn profile() -> Profile {
    profile_sampled(1e-5)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dist(a: P, b: P) -> f64 {
        (a[0] - b[0]).hypot(a[1] - b[1])
    }

    /// The construction is tangent everywhere: each arc's end lies on the
    /// next one, the centres are collinear with the tangent points, the side
    /// face has the 1:20 slope.
    #[test]
    fn arcs_are_tangent() {
        let g = head_geometry();
        assert!((dist(g.t1, g.crown_centre) - CROWN_RADIUS).abs() < 1e-12);
        assert!((dist(g.t1, g.shoulder_centre) - SHOULDER_RADIUS).abs() < 1e-12);
        assert!((dist(g.t2, g.shoulder_centre) - SHOULDER_RADIUS).abs() < 1e-12);
        assert!((dist(g.t2, g.corner_centre) - CORNER_RADIUS).abs() < 1e-12);
        assert!((dist(g.t3, g.corner_centre) - CORNER_RADIUS).abs() < 1e-12);
        let side = sub(g.t4, g.t3);
        assert!((side[0] / side[1] + SIDE_SLOPE).abs() < 1e-9);
        assert!((g.t1[0] + 0.010228).abs() < 1e-12 && (g.t2[0] + 0.0260265).abs() < 1e-12);
    }

    /// EN 13674-1 landmark: the head is 72 mm wide where the corner arcs
    /// meet the side faces (about 14.3 mm below the top); the side faces
    /// end some 35 mm below the top.
    #[test]
    fn head_width_is_72_mm() {
        let g = head_geometry();
        let width = -2.0 * g.t3[0];
        assert!((width - 0.072).abs() < 0.01e-3, "width {} mm", width * 1e3);
        assert!(
            g.t3[1] > 0.014 && g.t3[1] < 0.015,
            "corner end at {} mm",
            g.t3[1] * 1e3
        );
        assert!(
            g.t4[1] > 0.030 && g.t4[1] < 0.040,
            "fillet at {} mm",
            g.t4[1] * 1e3
        );
    }

    /// Sampled points lie on the profile with continuous tangents.
    #[test]
    fn sampled_profile_is_smooth() {
        let p = profile_sampled(1e-4);
        for w in p.points.windows(2) {
            assert!(w[1].lateral > w[0].lateral);
            assert!((w[1].tangent_angle - w[0].tangent_angle).abs() < 0.02);
        }
        let top = p
            .points
            .iter()
            .map(|q| q.vertical)
            .fold(f64::INFINITY, f64::min);
        assert!(top.abs() < 1e-15);
    }
}
