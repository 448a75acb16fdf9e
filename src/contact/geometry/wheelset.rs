//! A wheelset on a pair of rails: its two wheel–rail pairs, the
//! kinematics from a wheelset pose to each pair's state, the rigid rows and
//! the tables the time-step loop holds per wheelset.
//!
//! For the wheelset tables ([`WheelsetGeometry::rigid_row`]) the rails are
//! rigid and at nominal position; for a lateral shift y of the wheelset (the
//! track frame's y, positive to the right) its roll φ and vertical
//! displacement z follow from both wheels touching their rails. The rolling
//! radius difference is `Δr = r_right − r_left` (positive for y > 0).

use super::pair::PairGeometry;
use super::table::{PairTable, TableOptions};
use super::{GeometryConfig, PairContacts};
use crate::contact::profile::Profile;
use crate::contact::{ContactError, check_range};
use crate::frame::Rail;

/// Displacement of a wheelset's axle centre from its nominal position, in
/// the track frame ([`crate::frame`]): lateral y (right +), vertical z (down
/// +), roll φ (right side down +). Small rotations.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelsetPose {
    /// Lateral displacement y, m.
    pub lateral: f64,
    /// Vertical displacement z, m.
    pub vertical: f64,
    /// Roll φ, rad.
    pub roll: f64,
}

/// Displacement of a rail's reference point (the top of its head on the
/// centre line) from nominal, in the track frame, and the rail's roll.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RailPose {
    /// Lateral displacement, m (right +).
    pub lateral: f64,
    /// Vertical displacement, m (down +).
    pub vertical: f64,
    /// Roll, rad (right side down +).
    pub roll: f64,
}

/// The pair state of one wheel on its rail (inputs to [`PairTable::query`]
/// and [`ContactCandidate::approach`](super::ContactCandidate::approach)).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairState {
    /// Relative lateral position Δη, m (pair frame).
    pub lateral: f64,
    /// Relative roll θ, rad (pair frame).
    pub roll: f64,
    /// Vertical displacement v of the wheel reference point relative to the
    /// rail reference point, from nominal, m (down +).
    pub vertical: f64,
}

/// A rigid wheelset on rigid rails at one lateral shift.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelsetRow {
    /// Lateral shift y of the wheelset, m (track frame, right +).
    pub shift: f64,
    /// Roll φ of the wheelset, rad (track frame, right side down +).
    pub roll: f64,
    /// Vertical displacement of the axle centre, m (down +; negative = rises).
    pub vertical: f64,
    /// Left wheel's candidates at this position (gaps relative to the
    /// wheel's actual height: the closest is 0).
    pub left: PairContacts,
    /// Right wheel's candidates, likewise.
    pub right: PairContacts,
}

impl WheelsetRow {
    /// The candidates of `rail`'s wheel.
    pub fn side(&self, rail: Rail) -> &PairContacts {
        match rail {
            Rail::Left => &self.left,
            Rail::Right => &self.right,
        }
    }

    /// Rolling radius difference `r_right − r_left` of the contacts the
    /// wheels rest on, m.
    pub fn rolling_radius_difference(&self) -> Option<f64> {
        Some(self.right.closest()?.rolling_radius - self.left.closest()?.rolling_radius)
    }
}

/// A wheelset on a pair of rails: the two wheel–rail pairs.
#[derive(Clone, Debug)]
pub struct WheelsetGeometry {
    left: PairGeometry,
    right: PairGeometry,
}

impl WheelsetGeometry {
    /// A wheelset with `wheel` on both sides and `rail` (upright) for both
    /// rails: the two pairs are the same in their pair frames.
    pub fn symmetric(
        wheel: &Profile,
        rail: &Profile,
        config: &GeometryConfig,
    ) -> Result<WheelsetGeometry, ContactError> {
        let pair = PairGeometry::new(wheel, rail, config)?;
        Ok(WheelsetGeometry {
            left: pair.clone(),
            right: pair,
        })
    }

    /// A wheelset from two pairs (different profiles on the two sides).
    pub fn from_pairs(left: PairGeometry, right: PairGeometry) -> WheelsetGeometry {
        WheelsetGeometry { left, right }
    }

    /// The pair of `rail`.
    pub fn pair(&self, rail: Rail) -> &PairGeometry {
        match rail {
            Rail::Left => &self.left,
            Rail::Right => &self.right,
        }
    }

    /// The pair state of `rail`'s wheel for a wheelset pose and that rail's
    /// pose (track frame; small rotations; the wheel reference point moves
    /// with the axle: `Δy = y − r0 sin φ + side·L(cos φ − 1)`,
    /// `Δz = z + side·L sin φ + r0 (cos φ − 1)`).
    pub fn pair_state(
        &self,
        rail: Rail,
        wheelset: &WheelsetPose,
        rail_pose: &RailPose,
    ) -> PairState {
        let cfg = self.pair(rail).config();
        let side = rail.side();
        let l = cfg.wheelset.taping_half_spacing();
        let r0 = cfg.wheelset.nominal_radius;
        let (s, c) = wheelset.roll.sin_cos();
        let dy = wheelset.lateral - r0 * s + side * l * (c - 1.0);
        let dz = wheelset.vertical + side * l * s + r0 * (c - 1.0);
        PairState {
            lateral: side * (dy - rail_pose.lateral),
            roll: side * (wheelset.roll - rail_pose.roll),
            vertical: dz - rail_pose.vertical,
        }
    }

    /// The rigid wheelset on rigid rails at lateral shift `shift` (m): the
    /// roll and vertical displacement at which both wheels touch.
    pub fn rigid_row(&self, shift: f64) -> Result<WheelsetRow, ContactError> {
        let l = self.right.config().wheelset.taping_half_spacing();
        let r0 = self.right.config().wheelset.nominal_radius;
        let mut pose = WheelsetPose {
            lateral: shift,
            vertical: 0.0,
            roll: 0.0,
        };
        for _ in 0..200 {
            let mut gaps = [0.0; 2];
            for rail in Rail::BOTH {
                let st = self.pair_state(rail, &pose, &RailPose::default());
                let c = self.pair(rail).contacts(st.lateral, st.roll);
                gaps[rail.index()] =
                    c.closest()
                        .map(|k| k.gap)
                        .ok_or_else(|| ContactError::NoContact {
                            wheel: self.pair(rail).names().0.to_string(),
                            rail: self.pair(rail).names().1.to_string(),
                            why: format!(
                                "no contact on the {rail} rail at a wheelset shift of {:.3} mm",
                                shift * 1e3
                            ),
                        })?;
            }
            let sin_roll = ((gaps[1] - gaps[0]) / (2.0 * l)).clamp(-0.5, 0.5);
            let roll = sin_roll.asin();
            let vertical = 0.5 * (gaps[0] + gaps[1]) - r0 * (roll.cos() - 1.0);
            let change = (roll - pose.roll).abs() * l + (vertical - pose.vertical).abs();
            // Relaxed update: the lateral coupling through r0·φ can be strong at the flange.
            pose.roll += 0.7 * (roll - pose.roll);
            pose.vertical += 0.7 * (vertical - pose.vertical);
            if change < 1e-12 {
                break;
            }
        }
        // Report the gaps relative to the wheels' final heights.
        let mut sides = [PairContacts::default(); 2];
        for rail in Rail::BOTH {
            let st = self.pair_state(rail, &pose, &RailPose::default());
            let mut c = self.pair(rail).contacts(st.lateral, st.roll);
            for k in [&mut c.tread, &mut c.flange].into_iter().flatten() {
                k.gap -= st.vertical;
            }
            sides[rail.index()] = c;
        }
        Ok(WheelsetRow {
            shift,
            roll: pose.roll,
            vertical: pose.vertical,
            left: sides[0],
            right: sides[1],
        })
    }

    /// Rigid rows at every shift from `from` to `to` (m) in steps of `step` (m).
    pub fn rigid_table(
        &self,
        from: f64,
        to: f64,
        step: f64,
    ) -> Result<Vec<WheelsetRow>, ContactError> {
        check_range(
            "shift step",
            step,
            1e-6,
            0.01,
            "the shift step must be between 0.001 mm and 10 mm",
        )?;
        check_range(
            "shift from",
            from,
            -0.05,
            0.05,
            "shifts must be between −50 mm and 50 mm",
        )?;
        check_range(
            "shift to",
            to,
            from,
            0.05,
            "the last shift must be at least the first and at most 50 mm",
        )?;
        let n = ((to - from) / step + 1e-9).floor() as usize + 1;
        (0..n)
            .map(|i| self.rigid_row(from + i as f64 * step))
            .collect()
    }
}

impl WheelsetGeometry {
    /// Both wheels' candidates for a wheelset pose and the two rails' poses,
    /// by direct search (see [`PairGeometry::contacts`]).
    pub fn contacts(&self, wheelset: &WheelsetPose, rails: &[RailPose; 2]) -> [PairContacts; 2] {
        Rail::BOTH.map(|rail| {
            let st = self.pair_state(rail, wheelset, &rails[rail.index()]);
            self.pair(rail).contacts(st.lateral, st.roll)
        })
    }

    /// The two pair tables (one is built and copied when both sides use the
    /// same profiles, as [`WheelsetGeometry::symmetric`] does).
    pub fn tables(&self, options: &TableOptions) -> Result<WheelsetTables, ContactError> {
        let right = self.right.table(options)?;
        let same = self.left.wheel_curve() == self.right.wheel_curve()
            && self.left.rail_curve() == self.right.rail_curve()
            && self.left.config() == self.right.config();
        let left = if same {
            right.clone()
        } else {
            self.left.table(options)?
        };
        Ok(WheelsetTables {
            geometry: self.clone(),
            left,
            right,
        })
    }
}

/// A wheelset's two pair tables with the kinematics that feed them: what the
/// time-step loop holds per wheelset.
#[derive(Clone, Debug)]
pub struct WheelsetTables {
    geometry: WheelsetGeometry,
    left: PairTable,
    right: PairTable,
}

impl WheelsetTables {
    /// The table of `rail`.
    pub fn table(&self, rail: Rail) -> &PairTable {
        match rail {
            Rail::Left => &self.left,
            Rail::Right => &self.right,
        }
    }

    /// The pair state and candidates of `rail`'s wheel for a wheelset pose
    /// and that rail's pose (track frame).
    #[inline]
    pub fn query(
        &self,
        rail: Rail,
        wheelset: &WheelsetPose,
        rail_pose: &RailPose,
    ) -> Result<(PairState, PairContacts), ContactError> {
        let st = self.geometry.pair_state(rail, wheelset, rail_pose);
        Ok((st, self.table(rail).query(st.lateral, st.roll)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::geometry::Slot;
    use crate::contact::{rail60e1, s1002};

    /// S1002 on 60E1: the rigid wheelset is mirror-symmetric (Δr and roll
    /// odd in the shift, the vertical even), and flange contact starts near
    /// the nominal flangeway clearance (G − B − 2·32.5 mm)/2 = 5 mm.
    #[test]
    fn s1002_wheelset_symmetry_and_flange_contact() {
        let ws = WheelsetGeometry::symmetric(
            &s1002::profile(),
            &rail60e1::profile(),
            &GeometryConfig::default(),
        )
        .unwrap();
        for y in [0.0013, 0.0037, 0.0062, 0.0091] {
            let p = ws.rigid_row(y).unwrap();
            let m = ws.rigid_row(-y).unwrap();
            let (dp, dm) = (
                p.rolling_radius_difference().unwrap(),
                m.rolling_radius_difference().unwrap(),
            );
            assert!((dp + dm).abs() < 1e-9, "Δr {dp} {dm}");
            assert!((p.roll + m.roll).abs() < 1e-9 && (p.vertical - m.vertical).abs() < 1e-9);
            assert!(dp > 0.0 && p.roll < 0.0);
        }
        let rows = ws.rigid_table(0.0, 0.008, 1e-4).unwrap();
        let onset = rows
            .iter()
            .find(|r| r.right.closest().unwrap().slot == Slot::Flange)
            .map(|r| r.shift)
            .unwrap();
        assert!(
            (onset - 0.005).abs() < 0.5e-3,
            "flange contact from {} mm",
            onset * 1e3
        );
    }

    /// The wheelset tables give each wheel its own pair's candidates, and the
    /// rigid rows' gaps close: at the rigid row's pose both wheels touch.
    #[test]
    fn wheelset_tables_query() {
        let ws = WheelsetGeometry::symmetric(
            &s1002::profile(),
            &rail60e1::profile(),
            &GeometryConfig::default(),
        )
        .unwrap();
        let tables = ws.tables(&TableOptions::default()).unwrap();
        let row = ws.rigid_row(0.0032).unwrap();
        let pose = WheelsetPose {
            lateral: row.shift,
            vertical: row.vertical,
            roll: row.roll,
        };
        for rail in Rail::BOTH {
            let (st, c) = tables.query(rail, &pose, &RailPose::default()).unwrap();
            let closest = c.closest().unwrap();
            // Touching to within the table's interpolation error.
            assert!(
                (closest.gap - st.vertical).abs() < 2e-6,
                "{rail}: gap {} vs v {}",
                closest.gap,
                st.vertical
            );
            let direct = ws.contacts(&pose, &[RailPose::default(); 2])[rail.index()]
                .closest()
                .unwrap()
                .gap;
            assert!((direct - st.vertical).abs() < 1e-9);
        }
    }

    /// The pair state of each wheel follows the axle's motion with the
    /// mirrored pair frame.
    #[test]
    fn pair_state_kinematics() {
        let ws = WheelsetGeometry::symmetric(
            &s1002::profile(),
            &rail60e1::profile(),
            &GeometryConfig::default(),
        )
        .unwrap();
        let l = 0.75;
        let r0 = 0.46;
        let pose = WheelsetPose {
            lateral: 0.003,
            vertical: 0.001,
            roll: 0.0,
        };
        let rr = ws.pair_state(Rail::Right, &pose, &RailPose::default());
        let ll = ws.pair_state(Rail::Left, &pose, &RailPose::default());
        assert!((rr.lateral - 0.003).abs() < 1e-15 && (ll.lateral + 0.003).abs() < 1e-15);
        assert!((rr.vertical - 0.001).abs() < 1e-15 && (ll.vertical - 0.001).abs() < 1e-15);
        // Gauge widening: the right rail moving right by 2 mm is the right wheel moving 2 mm inward.
        let wide = ws.pair_state(
            Rail::Right,
            &WheelsetPose::default(),
            &RailPose {
                lateral: 0.002,
                ..RailPose::default()
            },
        );
        assert!((wide.lateral + 0.002).abs() < 1e-15);
        let phi = 0.004;
        let roll = WheelsetPose {
            roll: phi,
            ..WheelsetPose::default()
        };
        let rr = ws.pair_state(Rail::Right, &roll, &RailPose::default());
        let ll = ws.pair_state(Rail::Left, &roll, &RailPose::default());
        assert!((rr.roll - phi).abs() < 1e-15 && (ll.roll + phi).abs() < 1e-15);
        assert!((rr.vertical - (l * phi.sin() + r0 * (phi.cos() - 1.0))).abs() < 1e-15);
        assert!((ll.vertical - (-l * phi.sin() + r0 * (phi.cos() - 1.0))).abs() < 1e-15);
        assert!((rr.lateral - (-r0 * phi.sin() + l * (phi.cos() - 1.0))).abs() < 1e-15);
        assert!((ll.lateral - (r0 * phi.sin() + l * (phi.cos() - 1.0))).abs() < 1e-15);
    }
}
