//! The contact candidates of one pair precomputed over a grid of relative
//! lateral position Δη × relative roll θ, for the time-step loop.
//!
//! [`PairTable`] holds the candidates of the pair search over a grid of
//! Δη × θ and interpolates bilinearly (a candidate present at only some
//! corners is interpolated from those, and is absent when they carry less
//! than half the weight).

use super::{ContactCandidate, PairContacts, Slot};
use crate::contact::{ContactError, check_range};

/// Numbers per candidate in a table node: present flag + the fields of [`pack`].
pub(super) const STRIDE: usize = 14;

pub(super) fn pack(c: &ContactCandidate) -> [f64; STRIDE] {
    [
        1.0,
        c.gap,
        c.wheel_lateral,
        c.rail_lateral,
        c.rolling_radius,
        c.contact_angle,
        c.rail_curvature,
        c.wheel_curvature,
        c.curvature_a,
        c.curvature_b,
        c.c_h,
        c.a_per_sqrt_approach,
        c.b_per_sqrt_approach,
        if c.hertz_clamped { 1.0 } else { 0.0 },
    ]
}

fn unpack(v: &[f64; STRIDE], slot: Slot) -> ContactCandidate {
    ContactCandidate {
        slot,
        gap: v[1],
        wheel_lateral: v[2],
        rail_lateral: v[3],
        rolling_radius: v[4],
        contact_angle: v[5],
        rail_curvature: v[6],
        wheel_curvature: v[7],
        curvature_a: v[8],
        curvature_b: v[9],
        c_h: v[10],
        a_per_sqrt_approach: v[11],
        b_per_sqrt_approach: v[12],
        hertz_clamped: v[13] >= 0.5,
    }
}
/// The grid of a [`PairTable`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableOptions {
    /// Lowest relative lateral position Δη, m; allowed −50 mm to 0.
    pub lateral_min: f64,
    /// Highest relative lateral position Δη, m; allowed 0 to 50 mm.
    pub lateral_max: f64,
    /// Lateral step, m; allowed 0.01 mm to 1 mm.
    pub lateral_step: f64,
    /// Largest relative roll |θ|, rad; allowed 0 to 0.1.
    pub roll_max: f64,
    /// Number of roll nodes from −roll_max to +roll_max (1 = no roll); allowed 1 to 101.
    pub roll_nodes: usize,
}

impl Default for TableOptions {
    /// Δη from −20 mm to +20 mm every 0.1 mm; θ from −20 mrad to +20 mrad every 5 mrad.
    fn default() -> Self {
        TableOptions {
            lateral_min: -0.020,
            lateral_max: 0.020,
            lateral_step: 1e-4,
            roll_max: 0.020,
            roll_nodes: 9,
        }
    }
}

impl TableOptions {
    /// Checks every allowed range.
    pub fn validate(&self) -> Result<(), ContactError> {
        check_range(
            "lateral min",
            self.lateral_min,
            -0.05,
            0.0,
            "the table's lowest lateral position must be between −50 mm and 0",
        )?;
        check_range(
            "lateral max",
            self.lateral_max,
            0.0,
            0.05,
            "the table's highest lateral position must be between 0 and 50 mm",
        )?;
        check_range(
            "lateral step",
            self.lateral_step,
            1e-5,
            1e-3,
            "the table's lateral step must be between 0.01 mm and 1 mm",
        )?;
        check_range(
            "roll max",
            self.roll_max,
            0.0,
            0.1,
            "the table's roll range must be between 0 and 0.1 rad",
        )?;
        check_range(
            "roll nodes",
            self.roll_nodes as f64,
            1.0,
            101.0,
            "the number of roll nodes must be between 1 and 101",
        )?;
        if self.roll_nodes > 1 && self.roll_max <= 0.0 {
            return Err(ContactError::Parameter {
                name: "roll max",
                value: self.roll_max,
                allowed: "with more than one roll node the roll range must be > 0",
            });
        }
        Ok(())
    }
}

/// Precomputed contact candidates of one pair over Δη × θ (bilinear).
#[derive(Clone, Debug, PartialEq)]
pub struct PairTable {
    lat0: f64,
    dlat: f64,
    nlat: usize,
    roll0: f64,
    droll: f64,
    nroll: usize,
    /// [(roll j · nlat + lat i) · 2 + slot] · STRIDE.
    data: Vec<f64>,
}

impl PairTable {
    /// Tabulates `contacts(Δη, θ)` over `options`' grid (see
    /// [`PairGeometry::table`](super::PairGeometry::table)).
    pub(super) fn build(
        options: &TableOptions,
        contacts: impl Fn(f64, f64) -> PairContacts,
    ) -> Result<PairTable, ContactError> {
        options.validate()?;
        let nlat = ((options.lateral_max - options.lateral_min) / options.lateral_step).round()
            as usize
            + 1;
        let nroll = options.roll_nodes;
        let droll = if nroll > 1 {
            2.0 * options.roll_max / (nroll - 1) as f64
        } else {
            0.0
        };
        let roll0 = if nroll > 1 { -options.roll_max } else { 0.0 };
        let mut data = vec![0.0f64; nlat * nroll * 2 * STRIDE];
        for j in 0..nroll {
            let roll = roll0 + j as f64 * droll;
            for i in 0..nlat {
                let lat = options.lateral_min + i as f64 * options.lateral_step;
                let cs = contacts(lat, roll);
                for (slot, cand) in [(0usize, cs.tread), (1usize, cs.flange)] {
                    let base = ((j * nlat + i) * 2 + slot) * STRIDE;
                    if let Some(c) = cand {
                        data[base..base + STRIDE].copy_from_slice(&pack(&c));
                    }
                }
            }
        }
        Ok(PairTable {
            lat0: options.lateral_min,
            dlat: options.lateral_step,
            nlat,
            roll0,
            droll,
            nroll,
            data,
        })
    }

    /// The lateral range (Δη min, max), m.
    pub fn lateral_range(&self) -> (f64, f64) {
        (self.lat0, self.lat0 + (self.nlat - 1) as f64 * self.dlat)
    }

    /// The roll range (θ min, max), rad.
    pub fn roll_range(&self) -> (f64, f64) {
        (
            self.roll0,
            self.roll0 + (self.nroll.max(1) - 1) as f64 * self.droll,
        )
    }

    /// The candidates at relative lateral position `lateral` (Δη, m) and
    /// relative roll `roll` (θ, rad), interpolated bilinearly.
    #[inline]
    pub fn query(&self, lateral: f64, roll: f64) -> Result<PairContacts, ContactError> {
        let x = (lateral - self.lat0) / self.dlat;
        let xmax = (self.nlat - 1) as f64;
        if !(x >= -1e-9 && x <= xmax + 1e-9) {
            let (min, max) = self.lateral_range();
            return Err(ContactError::OutOfTable {
                what: "relative lateral position",
                value: lateral,
                min,
                max,
            });
        }
        let x = x.clamp(0.0, xmax);
        let i = (x as usize).min(self.nlat.saturating_sub(2));
        let tx = x - i as f64;
        let (j, ty) = if self.nroll > 1 {
            let y = (roll - self.roll0) / self.droll;
            let ymax = (self.nroll - 1) as f64;
            if !(y >= -1e-9 && y <= ymax + 1e-9) {
                let (min, max) = self.roll_range();
                return Err(ContactError::OutOfTable {
                    what: "relative roll",
                    value: roll,
                    min,
                    max,
                });
            }
            let y = y.clamp(0.0, ymax);
            let j = (y as usize).min(self.nroll - 2);
            (j, y - j as f64)
        } else {
            (0, 0.0)
        };
        let (i1, j1) = ((i + 1).min(self.nlat - 1), (j + 1).min(self.nroll - 1));
        let corners = [
            (i, j, (1.0 - tx) * (1.0 - ty)),
            (i1, j, tx * (1.0 - ty)),
            (i, j1, (1.0 - tx) * ty),
            (i1, j1, tx * ty),
        ];
        let mut out = PairContacts::default();
        for slot in 0..2 {
            let mut acc = [0.0f64; STRIDE];
            let mut wsum = 0.0;
            for &(ci, cj, w) in &corners {
                if w == 0.0 {
                    continue;
                }
                let base = ((cj * self.nlat + ci) * 2 + slot) * STRIDE;
                let v = &self.data[base..base + STRIDE];
                if v[0] > 0.5 {
                    wsum += w;
                    for k in 1..STRIDE {
                        acc[k] += w * v[k];
                    }
                }
            }
            if wsum >= 0.5 {
                let inv = 1.0 / wsum;
                for a in acc.iter_mut().skip(1) {
                    *a *= inv;
                }
                let s = if slot == 0 { Slot::Tread } else { Slot::Flange };
                let cand = unpack(&acc, s);
                if slot == 0 {
                    out.tread = Some(cand);
                } else {
                    out.flange = Some(cand);
                }
            }
        }
        Ok(out)
    }
}
