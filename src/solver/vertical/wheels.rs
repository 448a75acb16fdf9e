//! Where the vertical method's wheels stand: on the flexible rail, on the
//! continuation beyond an end (with its moving mass, [`crate::solver::support`])
//! or on the rigid or moving track, and the continuation's oscillators
//! advanced after a step.

use super::{Condensed, SupportState, TrackRef, VerticalMethod, WheelState};
use crate::solver::condense::Channel;
use crate::solver::scheme::Coefficients;
use crate::track::TrackModel;
use crate::track::continuation::EndPoint;

impl VerticalMethod<'_> {
    /// Locates every wheel at reference position `xv`; pushes the flexible
    /// contacts' channels to `chs` (before the gap channels). Off the
    /// section the channel's compliance and level are those of the
    /// continuation's oscillator under the wheel in a step of scheme `k`.
    pub(super) fn locate(
        &self,
        xv: f64,
        chs: &mut Vec<Channel>,
        k: &Coefficients,
    ) -> Vec<WheelState> {
        let mut out = Vec::with_capacity(self.wheel_pos.len());
        for (c, &(xo, rail)) in self.wheel_pos.iter().enumerate() {
            let x = xv + xo;
            let mut irr = self
                .spec
                .irregularity
                .as_ref()
                .map_or((0.0, 0.0), |i| i.at(rail, x));
            let mut level = 0.0;
            let mut support = None;
            let mut under = |static_compliance: f64, level: &mut f64| {
                let cond = self.support.map_or(
                    Condensed {
                        compliance: static_compliance,
                        predicted: 0.0,
                    },
                    |s| s.condense(static_compliance, &self.under[c], k),
                );
                *level += cond.predicted;
                support = Some(cond);
                cond.compliance
            };
            let (channel, point, on) = match self.track {
                TrackRef::Flexible(m) => {
                    let (x0, x1) = m.rail_range();
                    if x > x0 && x < x1 {
                        let pt = m.rail_point(rail, x).expect("inside the rail");
                        let ch = Channel::from_rail_point(&pt, m.vertical_beam.shape_w_dx(pt.xi));
                        chs.push(ch);
                        // The compliance's rate on the rail is the
                        // energy balance's to compute (energy.rs).
                        (Some(chs.len() - 1), Some(pt), Some((ch, 0.0)))
                    } else if let Some(ep) = m.end_point(rail, x) {
                        // On the continuation: the end's motion carried
                        // out, the clamped beam's compliance, and its
                        // deflection under its weight and the other
                        // wheels off the section there (at their static
                        // loads).
                        level = self.end_level(m, c, xv, &ep);
                        let mut ch = Channel::from_end_point(&ep);
                        ch.compliance = under(ep.compliance, &mut level);
                        chs.push(ch);
                        (Some(chs.len() - 1), None, Some((ch, ep.compliance_slope)))
                    } else if let Some(g0) = m.far_compliance() {
                        // Beyond the continuation's reach: the infinite
                        // track's static compliance under the wheel, the
                        // other wheels at their static loads.
                        level = self.off_level[c];
                        let ch = Channel {
                            compliance: under(g0, &mut level),
                            ..Default::default()
                        };
                        chs.push(ch);
                        (Some(chs.len() - 1), None, Some((ch, 0.0)))
                    } else {
                        // Pinned ends: rigid track at the undeflected level.
                        (None, None, None)
                    }
                }
                TrackRef::Moving(m) => {
                    let ws = self.wheel_set[c];
                    let mut ch = Channel {
                        len: 1,
                        ..Default::default()
                    };
                    ch.dofs[0] = m.rail_dof(ws, rail);
                    ch.coef[0] = 1.0;
                    chs.push(ch);
                    (Some(chs.len() - 1), None, None)
                }
            };
            irr.0 += level;
            out.push(WheelState {
                channel,
                point,
                rail: on,
                x,
                irregularity: irr,
                level,
                support,
            });
        }
        out
    }

    /// The static level of the continuation at wheel `c` (at `ep`):
    /// [`TrackModel::end_level`] with the other wheels on its rail.
    pub(super) fn end_level(&self, m: &TrackModel, c: usize, xv: f64, ep: &EndPoint) -> f64 {
        let rail = self.wheel_pos[c].1;
        let others = (self.wheel_pos.iter().zip(&self.static_q).enumerate())
            .filter(|&(j, ((_, r), _))| j != c && *r == rail)
            .map(|(_, (&(xo, _), &q))| (xv + xo, q));
        m.end_level(ep, others)
    }

    /// The continuation's oscillators at the end of a step of scheme `k`
    /// under the new wheel forces (at rest under a wheel on the section).
    pub(super) fn advance_supports(&mut self, wheels: &[WheelState], k: &Coefficients) {
        for (c, ws) in wheels.iter().enumerate() {
            self.under[c] = ws.support.map_or(SupportState::default(), |cond| {
                self.under[c].advanced(&cond, self.q_force[c], k)
            });
        }
    }
}
