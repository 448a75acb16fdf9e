//! The pads, sleepers and ballast of the flexible section, with the gap
//! elements of its voided sleeper ends (assembled into the matrices of
//! [`super::model::TrackModel`]).

use super::model::{GapElement, RailDof, SleeperDof, TrackOptions, add_diag, add_spring};
use super::params::{RailPad, TrackParams};
use crate::frame::{GRAVITY, Rail};
use crate::sparse::Triplets;

/// What the pads, sleepers and ballast are attached to.
pub(super) struct Supports<'a> {
    pub(super) rail_dofs: &'a [[[Option<usize>; 5]; 2]],
    pub(super) sleeper_dofs: &'a [[Option<usize>; 3]],
    pub(super) sleeper_node: &'a [usize],
    pub(super) seat: f64,
    pub(super) ballast_damping: f64,
}

impl Supports<'_> {
    /// Adds the pads, the sleepers and the ballast (stiffness, damping,
    /// mass `[km, cm, mm]`, the sleepers' weight) and returns the gap
    /// elements of the voided ends.
    pub(super) fn add(
        &self,
        params: &TrackParams,
        options: &TrackOptions,
        [km, cm, mm]: [&mut Triplets; 3],
        gravity: &mut [f64],
    ) -> Vec<GapElement> {
        let (n, a, cb) = (options.sleepers, self.seat, self.ballast_damping);
        let (rail_dofs, sleeper_dofs, sleeper_node) =
            (self.rail_dofs, self.sleeper_dofs, self.sleeper_node);
        let pad = &params.pad;
        let lat = &params.ballast.lateral;
        let sm = params.sleeper.mass.0;
        let si = params.sleeper.roll_inertia.0;
        let mut gaps = Vec::new();
        for i in 0..n {
            let sd = sleeper_dofs[i];
            let (sy, sz, sr) = (
                sd[SleeperDof::Y as usize],
                sd[SleeperDof::Z as usize],
                sd[SleeperDof::Roll as usize],
            );
            add_diag(mm, sy, sm);
            add_diag(mm, sz, sm);
            add_diag(mm, sr, si);
            if let Some(z) = sz {
                gravity[z] += sm * GRAVITY;
            }
            let node = &rail_dofs[sleeper_node[i]];
            let gap_pair = options.gaps.get(i).copied().unwrap_or([0.0, 0.0]);
            for rail_side in Rail::BOTH {
                let r = rail_side.index();
                let arm = rail_side.side() * a;
                let rd = &node[r];
                add_pads(km, cm, pad, rd, [sy, sz, sr], arm);

                // Ballast under this end.
                let kb = options.ballast_stiffness_at(i, r);
                let gap = gap_pair[r];
                let bdofs = [sz, sr];
                let bb = [1.0, arm];
                if gap > 0.0 {
                    if let Some(z) = sz {
                        gaps.push(GapElement {
                            sleeper: i,
                            rail: rail_side,
                            gap,
                            stiffness: kb,
                            damping: cb,
                            damping_onset: params.ballast.vertical.damping_onset.0,
                            z,
                            roll: sr,
                            arm,
                        });
                    }
                } else {
                    add_spring(km, &bdofs, &bb, kb);
                    add_spring(cm, &bdofs, &bb, cb);
                }
                let f = if gap > 0.0 { lat.voided_fraction } else { 1.0 };
                add_diag(km, sy, f * lat.stiffness.0);
                add_diag(cm, sy, f * lat.damping.0);
            }
        }

        gaps
    }
}

/// Adds the pads of one rail seat (rail dofs `rd`, sleeper dofs `[y, z,
/// roll]`, the seat at `arm` from the sleeper's centre): vertical, lateral,
/// roll, and the rail's rotations against the non-pitching, non-yawing
/// sleeper.
fn add_pads(
    km: &mut Triplets,
    cm: &mut Triplets,
    pad: &RailPad,
    rd: &[Option<usize>; 5],
    [sy, sz, sr]: [Option<usize>; 3],
    arm: f64,
) {
    // Vertical pad: rail w against the seat z + arm·φ_s.
    let vdofs = [rd[RailDof::W as usize], sz, sr];
    let b = [1.0, -1.0, -arm];
    add_spring(km, &vdofs, &b, pad.vertical.stiffness.0);
    add_spring(cm, &vdofs, &b, pad.vertical.damping.0);
    // Lateral pad.
    let ldofs = [rd[RailDof::V as usize], sy];
    add_spring(km, &ldofs, &[1.0, -1.0], pad.lateral.stiffness.0);
    add_spring(cm, &ldofs, &[1.0, -1.0], pad.lateral.damping.0);
    // Roll pad.
    let rdofs = [rd[RailDof::Roll as usize], sr];
    add_spring(km, &rdofs, &[1.0, -1.0], pad.roll.stiffness.0);
    add_spring(cm, &rdofs, &[1.0, -1.0], pad.roll.damping.0);
    // Rotations against the non-pitching, non-yawing sleeper.
    add_diag(
        km,
        rd[RailDof::PsiW as usize],
        pad.rotation_vertical_plane.stiffness.0,
    );
    add_diag(
        cm,
        rd[RailDof::PsiW as usize],
        pad.rotation_vertical_plane.damping.0,
    );
    add_diag(
        km,
        rd[RailDof::PsiV as usize],
        pad.rotation_horizontal_plane.stiffness.0,
    );
    add_diag(
        cm,
        rd[RailDof::PsiV as usize],
        pad.rotation_horizontal_plane.damping.0,
    );
}
