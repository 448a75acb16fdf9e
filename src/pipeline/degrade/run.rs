//! The closed loop: settle, hang, run, settle.

use super::law::{EndHistory, Law, Prepared};
use super::level::deviation;
use super::passage::Passage;
use super::rest::Beam;
use super::traffic::Stream;
use super::{Degradation, DegradeError, Inner, StepRecord};
use crate::standards::{Context, Layout, Sleeper};
use crate::units::Length;

/// Steps before the loop gives up (the increment bound is too small for
/// the horizon).
pub const MAX_STEPS: usize = 2000;

/// Steps shorter than this many passages of the lightest vehicle are
/// whole passages.
const WHOLE_BELOW: f64 = 1000.0;

/// The step length is found to a bracket of the remaining tonnage over
/// `2^BISECTIONS` (what this many bisections give; [`largest_within`]).
const BISECTIONS: usize = 48;

/// The state of the site: settlement and history per sleeper end of the
/// flexible section.
#[derive(Clone)]
pub(super) struct State {
    /// Ballast surface settlement, m, `[sleeper][rail]`.
    pub s: Vec<[f64; 2]>,
    /// The laws' memory.
    pub h: Vec<[EndHistory; 2]>,
}

/// Runs the loop to the horizon; `progress(step, mgt)` after each step.
pub(super) fn run_loop(
    d: &mut Degradation,
    progress: &mut dyn FnMut(usize, f64),
) -> Result<Vec<StepRecord>, DegradeError> {
    let n = d.runners[0].1.sleepers();
    let mut st = State {
        s: vec![[0.0; 2]; n],
        h: vec![[EndHistory::default(), EndHistory::default()]; n],
    };
    initial_settlement(&d.beam, &d.factors, &d.stretch, d.offset, &mut st.s);
    let horizon = d.years * d.traffic.mgt_per_year();
    let (off, len) = (d.offset, d.stretch.len());
    let mut mgt = 0.0;
    let mut records = Vec::new();
    let mut pending: Option<Pending> = None;
    loop {
        let (gaps, line) = rest_state(&d.beam, &d.factors, &st.s);
        let mut passages = Vec::with_capacity(d.runners.len());
        for (_, r) in d.runners.iter_mut() {
            passages.push(r.passage(&gaps, &line)?);
        }
        let peaks: Vec<&Peaks> = passages.iter().map(|p| &p.peaks).collect();
        let mut inner = Vec::new();
        let (gaps, line) = match pending.take() {
            Some(p) => {
                let c = correct(&d.law, (&d.beam, &d.factors), p, &peaks, (off, len));
                st = c.0;
                inner = c.1;
                rest_state(&d.beam, &d.factors, &st.s)
            }
            None => (gaps, line),
        };
        records.push(record(d, &st, &gaps, &line, &passages, mgt, inner)?);
        progress(records.len() - 1, mgt);
        let remaining = horizon - mgt;
        if remaining <= horizon * 1e-12 {
            break;
        }
        if records.len() > MAX_STEPS {
            return Err(DegradeError::Steps {
                steps: MAX_STEPS,
                mgt,
                bound_mm: d.max_increment * 1e3,
            });
        }
        let streams: Vec<&Stream> = d.runners.iter().map(|r| &r.0).collect();
        let pred = Predictor::new(&d.law, &st, &peaks, &streams, d.traffic.mgt_per_year());
        let step = step_length(&pred, remaining, d.max_increment);
        let per = passages_in(&streams, d.traffic.mgt_per_year(), step);
        if step > one_passage(&streams) * (1.0 + 1e-9) {
            let start = peaks.iter().map(|&p| p.clone()).collect();
            pending = Some(Pending::new(&st, start, &pred, mgt, step));
        }
        apply(&d.law, &mut st, &peaks, &per);
        mgt += step;
        if remaining - step <= horizon * 1e-12 {
            mgt = horizon;
        }
    }
    Ok(records)
}

/// The peak ballast force of each axle per section sleeper and rail (a
/// [`Passage`]'s `peaks`).
type Peaks = Vec<[Vec<f64>; 2]>;

/// The corrector's blocks per step.
pub const BLOCKS: usize = 4;

/// A step the predictor took, waiting for the passage at its end.
struct Pending {
    /// The state at its start.
    base: State,
    /// The forces at its start, per vehicle.
    start: Vec<Peaks>,
    /// Passages of each vehicle over the step.
    per: Vec<f64>,
    /// Tonnage at its start, MGT.
    mgt: f64,
    /// Its tonnage, MGT.
    step: f64,
    /// The block edges, fractions of the step ([`block_edges`]).
    edges: Vec<f64>,
    /// Per block and vehicle, where the block's forces lie between the
    /// forces at the step's start (0) and at its end (1) ([`block_theta`]).
    weights: Vec<Vec<f64>>,
}

impl Pending {
    /// The step of `step` MGT from `st` with the forces `start`; each
    /// block's forces at [`block_theta`] between those at the step's start
    /// (0) and at its end (1).
    fn new(st: &State, start: Vec<Peaks>, pred: &Predictor, mgt: f64, step: f64) -> Pending {
        let one = one_passage(pred.streams);
        let per = passages_in(pred.streams, pred.mgt_per_year, step);
        let edges = block_edges(step, one);
        let weights = edges
            .windows(2)
            .map(|w| per.iter().map(|&n| block_theta(w[0], w[1], n)).collect())
            .collect();
        Pending {
            base: st.clone(),
            start,
            per,
            mgt,
            step,
            edges,
            weights,
        }
    }
}

/// The block edges of a step of `step` MGT as fractions of it: [`BLOCKS`]
/// equal blocks, of whole passages of the lightest vehicle (`one` MGT)
/// while the step is short (see [`step_length`]).
fn block_edges(step: f64, one: f64) -> Vec<f64> {
    let units = step / one;
    let mut edges: Vec<f64> = (0..=BLOCKS)
        .map(|m| {
            let f = m as f64 / BLOCKS as f64;
            if m == BLOCKS {
                1.0
            } else if units < WHOLE_BELOW {
                (f * units).round() / units
            } else {
                f
            }
        })
        .collect();
    edges.dedup();
    edges
}

/// Adds the settlement and the cycles of `per` passages of each vehicle
/// with the forces `peaks` held.
fn apply(law: &Law, st: &mut State, peaks: &[&Peaks], per: &[f64]) {
    let inc = increments(law, st, peaks, per);
    for (i, inc) in inc.iter().enumerate() {
        for r in 0..2 {
            st.s[i][r] += inc[r];
            for (v, p) in peaks.iter().enumerate() {
                st.h[i][r].add(&p[i][r], per[v]);
            }
        }
    }
}

/// The corrector: the step again from its start `p`, with each axle's
/// force linear in tonnage from the passage at the start to `end`, the
/// passage at the predicted end, in [`BLOCKS`] blocks at the forces of
/// [`block_theta`] (the history of each block is that of the blocks
/// before it). Returns the state at the end and the rest gaps over the
/// stretch (`range`: first sleeper, length) at the inner block ends,
/// with their tonnage.
fn correct(
    law: &Law,
    (beam, factors): (&Beam, &[[f64; 2]]),
    p: Pending,
    end: &[&Peaks],
    (off, len): (usize, usize),
) -> (State, Inner) {
    let mut st = p.base;
    let edges = &p.edges;
    let mut inner = Vec::with_capacity(BLOCKS - 1);
    for (m, w) in edges.windows(2).enumerate() {
        let per: Vec<f64> = p.per.iter().map(|n| n * (w[1] - w[0])).collect();
        let mid: Vec<Peaks> = p
            .start
            .iter()
            .zip(end)
            .zip(&p.weights[m])
            .map(|((a, b), &theta)| {
                a.iter()
                    .zip(b.iter())
                    .map(|(a, b)| {
                        [0, 1].map(|r| {
                            a[r].iter()
                                .zip(&b[r])
                                .map(|(x, y)| x + theta * (y - x))
                                .collect()
                        })
                    })
                    .collect()
            })
            .collect();
        let refs: Vec<&Peaks> = mid.iter().collect();
        apply(law, &mut st, &refs, &per);
        if m + 2 < edges.len() {
            let (gaps, _) = rest_state(beam, factors, &st.s);
            let at = p.mgt + p.step * w[1];
            inner.push((at, gaps[off..off + len].to_vec()));
        }
    }
    (st, inner)
}

/// Where in the step (a fraction of it) the corrector takes the forces of
/// a block `[w0, w1]` for a vehicle with `n` passages over the step: at
/// the mean start of the block's passages. Each passage runs over the
/// state its predecessors left (its forces are those at its start), so
/// the `m` passages of a block from passage `a` carry, with the forces
/// linear along the step, the force at passage `a + (m − 1)/2`: half a
/// passage before the block's midpoint, `θ = (w0 + w1)/2 − 1/(2n)`
/// (kept within `[w0, (w0 + w1)/2]`). A block of one passage takes the
/// forces at its start, as the step of one passage does, so that the
/// loop tends to the passage-by-passage loop as the bound shrinks. At
/// the midpoint the blocks' forces ran half a passage ahead of the
/// passages they stand for, which matters over the short steps of young
/// ballast: on the test site of `tests/it/degrade.rs` the tonnage to a
/// 0.15 mm gap then tended to the passage-by-passage loop's at first
/// order (3.4 and 4.7 % late at the 0.1 mm bound, 1.6 and 2.3 % at
/// 0.05 mm, 0.27 and 0.37 % at 0.0125 mm); at the passages' mean start
/// it is 2.3 and 3.7, 0.67 and 1.2, 0.03 and 0.08 % late.
fn block_theta(w0: f64, w1: f64, n: f64) -> f64 {
    let mid = 0.5 * (w0 + w1);
    if n > 0.0 {
        (mid - 0.5 / n).clamp(w0, mid)
    } else {
        mid
    }
}

/// The tonnage of one passage of the lightest vehicle of the mix, MGT.
fn one_passage(streams: &[&Stream]) -> f64 {
    streams
        .iter()
        .map(|s| s.tonnes / 1e6)
        .fold(f64::INFINITY, f64::min)
}

/// The settlement that reproduces the measured gaps at rest: the measured
/// gap under both ends of each voided sleeper, corrected (three fixed-point
/// passes) for the sag of the rail it hangs from.
fn initial_settlement(
    beam: &Beam,
    factors: &[[f64; 2]],
    stretch: &Layout,
    offset: usize,
    s: &mut [[f64; 2]],
) {
    let measured: Vec<f64> = stretch.sleepers().iter().map(|x| x.gap.0).collect();
    for (j, g) in measured.iter().enumerate() {
        s[offset + j] = [*g; 2];
    }
    for _ in 0..3 {
        let (gaps, _) = rest_state(beam, factors, s);
        for (j, g) in measured.iter().enumerate() {
            if *g > 0.0 {
                for r in 0..2 {
                    s[offset + j][r] += g - gaps[offset + j][r];
                }
            }
        }
    }
}

/// The rest gaps and the rail profile (rest line less the far-field
/// settlement, so that it is zero where the track settled as the median
/// end) per sleeper and rail; `factors`: the ballast stiffness factors per
/// sleeper end (none: 1).
pub(super) fn rest_state(
    beam: &Beam,
    factors: &[[f64; 2]],
    s: &[[f64; 2]],
) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let n = s.len();
    let mut gaps = vec![[0.0; 2]; n];
    let mut line = vec![[0.0; 2]; n];
    let mut all: Vec<f64> = s.iter().flatten().copied().collect();
    let reference = median(&mut all);
    for r in 0..2 {
        let sr: Vec<f64> = s.iter().map(|e| e[r]).collect();
        let fr: Vec<f64> = factors.iter().map(|e| e[r]).collect();
        let rest = beam.rest_varied(&sr, &fr);
        for i in 0..n {
            gaps[i][r] = rest.gaps[i];
            line[i][r] = rest.line[i] - reference;
        }
    }
    (gaps, line)
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// Passages of each stream in `mgt` MGT of the mix.
fn passages_in(streams: &[&Stream], mgt_per_year: f64, mgt: f64) -> Vec<f64> {
    let years = mgt / mgt_per_year;
    streams
        .iter()
        .map(|s| s.passages_per_year * years)
        .collect()
}

/// The settlement increments, m, over `passages` of each vehicle: the law
/// at each monitored end from the forces of its passage; every end outside
/// the monitored zone settles as the median monitored end (the track
/// beyond the site settles as its typical sleeper).
fn increments(law: &Law, st: &State, p: &[&Peaks], passages: &[f64]) -> Vec<[f64; 2]> {
    let monitored: Vec<bool> = (0..st.s.len())
        .map(|i| p[0][i][0].len() + p[0][i][1].len() > 0)
        .collect();
    increments_with(&monitored, passages, |i, r, v, np| {
        law.increment(&st.h[i][r], &p[v][i][r], np)
    })
}

/// The increments of [`increments`] with the law prepared once for the
/// history and forces of a step, for many block lengths: `prep[i][r][v]`
/// for end `(i, r)` and vehicle `v` (`None` at unmonitored sleepers).
fn increments_prepared(
    law: &Law,
    prep: &[Option<[Vec<Prepared>; 2]>],
    monitored: &[bool],
    passages: &[f64],
) -> Vec<[f64; 2]> {
    increments_with(monitored, passages, |i, r, v, np| {
        let pr = prep[i].as_ref().expect("a monitored end is prepared");
        if np <= 0.0 {
            0.0
        } else {
            law.increment_prepared(&pr[r][v], np)
        }
    })
}

/// The increments from `mm(i, r, v, passages)`, the settlement in mm at
/// end `(i, r)` under `passages` passages of vehicle `v`.
fn increments_with(
    monitored: &[bool],
    passages: &[f64],
    mm: impl Fn(usize, usize, usize, f64) -> f64,
) -> Vec<[f64; 2]> {
    let n = monitored.len();
    let monitored = |i: usize| monitored[i];
    let mut inc = vec![[0.0; 2]; n];
    let mut values = Vec::new();
    for i in (0..n).filter(|&i| monitored(i)) {
        for r in 0..2 {
            let mm: f64 = passages
                .iter()
                .enumerate()
                .map(|(v, &np)| mm(i, r, v, np))
                .sum();
            inc[i][r] = mm * 1e-3;
            values.push(inc[i][r]);
        }
    }
    let far = median(&mut values);
    for i in (0..n).filter(|&i| !monitored(i)) {
        inc[i] = [far; 2];
    }
    inc
}

/// The largest differential increment: the largest departure of an end's
/// increment from the median increment.
fn differential(inc: &[[f64; 2]]) -> f64 {
    let mut all: Vec<f64> = inc.iter().flatten().copied().collect();
    let m = median(&mut all);
    all.iter().map(|v| (v - m).abs()).fold(0.0, f64::max)
}

/// The predictor over one step: each end's law prepared once for the
/// step's histories and forces (`prep[i][r][v]` for end `(i, r)` and
/// vehicle `v`, `None` at unmonitored sleepers), the increments for any
/// tonnage with the forces at the step's start held.
struct Predictor<'a> {
    law: &'a Law,
    prep: Vec<Option<[Vec<Prepared>; 2]>>,
    monitored: Vec<bool>,
    streams: &'a [&'a Stream],
    mgt_per_year: f64,
}

impl<'a> Predictor<'a> {
    fn new(
        law: &'a Law,
        st: &State,
        p: &[&Peaks],
        streams: &'a [&'a Stream],
        mgt_per_year: f64,
    ) -> Predictor<'a> {
        let monitored: Vec<bool> = (0..st.s.len())
            .map(|i| p[0][i][0].len() + p[0][i][1].len() > 0)
            .collect();
        let prep = (0..st.s.len())
            .map(|i| {
                monitored[i].then(|| {
                    [0, 1].map(|r| {
                        p.iter()
                            .map(|q| law.prepare(&st.h[i][r], &q[i][r]))
                            .collect()
                    })
                })
            })
            .collect();
        Predictor {
            law,
            prep,
            monitored,
            streams,
            mgt_per_year,
        }
    }

    /// The increments, m, over `mgt` MGT of the mix.
    fn increments(&self, mgt: f64) -> Vec<[f64; 2]> {
        increments_prepared(
            self.law,
            &self.prep,
            &self.monitored,
            &passages_in(self.streams, self.mgt_per_year, mgt),
        )
    }
}

/// The step, MGT: the whole `remaining` when its differential increment
/// stays within `bound` (m), else the tonnage that brings it to `bound`
/// ([`largest_within`]; the increment grows with the tonnage).
fn step_length(pred: &Predictor, remaining: f64, bound: f64) -> f64 {
    let d = |mgt: f64| differential(&pred.increments(mgt));
    let whole = d(remaining);
    if whole <= bound {
        return remaining;
    }
    let lo = largest_within(&d, bound, remaining, whole);
    // A step of at least one passage of the mix, and of whole passages
    // while it is short: the laws count cycles, and a fraction of a
    // passage on young ballast (where the n-th cycle settles as n^-0.82
    // under the Varandas law) would shift every later cycle's count by a
    // different fraction for each bound.
    let one = one_passage(pred.streams);
    let step = if lo < WHOLE_BELOW * one {
        (lo / one).floor().max(1.0) * one
    } else {
        lo
    };
    step.min(remaining)
}

/// The largest `x` in `[0, hi]` with `d(x) <= bound` to within a bracket
/// of `hi / 2^BISECTIONS` (what [`BISECTIONS`] bisections give), for `d`
/// growing from `d(0) = 0` with `d(hi) = d_hi > bound`: the Illinois variant of
/// regula falsi (the end that stays twice has its value halved), a
/// bisection whenever the bracket did not halve over two evaluations.
/// Each evaluation costs the laws at every end; this reaches the
/// bisection's bracket in fewer evaluations where the increment is smooth
/// in the tonnage (and at most in about twice as many where it is not),
/// and its step differs from the bisection's by less than the bracket
/// (3.6e-15 of the remaining tonnage). On the example site over 10 years
/// the outcome moved by rounding amplified by the loop: the same 115
/// steps and dates, settlements within 5.3e-5 mm.
fn largest_within(d: &dyn Fn(f64) -> f64, bound: f64, hi: f64, d_hi: f64) -> f64 {
    let width = hi / 2f64.powi(BISECTIONS as i32);
    let (mut lo, mut hi) = (0.0, hi);
    // g = d − bound: g(lo) <= 0 < g(hi).
    let (mut glo, mut ghi) = (-bound, d_hi - bound);
    let mut kept = 0i32; // > 0: lo kept that many times, < 0: hi kept.
    let mut last = hi - lo;
    let mut since = 0;
    for _ in 0..4 * BISECTIONS {
        if hi - lo <= width {
            break;
        }
        let mut x = lo + (hi - lo) * (glo / (glo - ghi));
        if since >= 2 {
            if hi - lo > 0.5 * last {
                x = 0.5 * (lo + hi);
            }
            last = hi - lo;
            since = 0;
        }
        if !(x > lo && x < hi) {
            x = 0.5 * (lo + hi);
        }
        since += 1;
        let g = d(x) - bound;
        if g <= 0.0 {
            lo = x;
            glo = g;
            kept = if kept < 0 { kept - 1 } else { -1 };
            if kept <= -2 {
                ghi *= 0.5;
            }
        } else {
            hi = x;
            ghi = g;
            kept = if kept > 0 { kept + 1 } else { 1 };
            if kept >= 2 {
                glo *= 0.5;
            }
        }
    }
    lo
}

/// What a step keeps of the state at its start.
fn record(
    d: &Degradation,
    st: &State,
    gaps: &[[f64; 2]],
    line: &[[f64; 2]],
    passages: &[Passage],
    mgt: f64,
    inner: Inner,
) -> Result<StepRecord, DegradeError> {
    let off = d.offset;
    let len = d.stretch.len();
    let model = &d.runners[0].1.setup.model;
    let x: Vec<f64> = (0..len).map(|j| model.sleeper_x(off + j)).collect();
    let mut force = vec![[0.0; 2]; len];
    let mut z = [vec![0.0; len], vec![0.0; len]];
    for j in 0..len {
        for r in 0..2 {
            let f = passages
                .iter()
                .flat_map(|p| p.peaks[off + j][r].iter().copied())
                .fold(0.0, f64::max);
            force[j][r] = f;
            z[r][j] = if f > 0.0 {
                let factor = d.factors.get(off + j).map_or(1.0, |e| e[r]);
                st.s[off + j][r] + f / (d.beam.ballast * factor)
            } else {
                line[off + j][r]
            };
        }
    }
    let level = deviation(&x, &z[0]).max(deviation(&x, &z[1]));
    let layout = Layout::new(
        d.stretch
            .sleepers()
            .iter()
            .enumerate()
            .map(|(j, s)| Sleeper {
                position: s.position,
                gap: Length(gaps[off + j][0].max(gaps[off + j][1])),
                marked_ineffective: s.marked_ineffective,
            })
            .collect(),
        &d.site,
    )?;
    let verdict = d
        .standard
        .check(&layout, &Context::line_speed(d.line_speed, d.radius))?;
    let limits = d
        .limits
        .limits
        .iter()
        .filter_map(|l| {
            let v = passages
                .iter()
                .filter_map(|p| p.result.maxima.get(l.quantity).map(|e| e.value))
                .fold(None, |a: Option<f64>, v| Some(a.map_or(v, |a| a.max(v))))?;
            Some((
                l.id.clone(),
                v / l.quantity.si_per_unit(),
                l.max,
                l.quantity.unit(),
            ))
        })
        .collect();
    Ok(StepRecord {
        mgt,
        years: mgt / d.traffic.mgt_per_year(),
        settlement: (0..len).map(|j| st.s[off + j]).collect(),
        gaps: (0..len).map(|j| gaps[off + j]).collect(),
        force,
        level,
        compliant: verdict.compliant,
        violations: verdict
            .violations
            .iter()
            .map(|v| v.message.clone())
            .collect::<Vec<_>>()
            .join("; "),
        limits,
        all_settlement: st.s.clone(),
        inner,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bisection(d: &dyn Fn(f64) -> f64, bound: f64, hi: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, hi);
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if d(mid) <= bound {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    #[test]
    fn the_step_search_finds_what_the_bisection_finds_within_its_bracket() {
        // Smooth, power-law, kinked and stepped increments, as the laws'
        // (a power sum in whole passages has small jumps).
        let fs: Vec<Box<dyn Fn(f64) -> f64>> = vec![
            Box::new(|x| 3.0 * x),
            Box::new(|x| x.powf(0.18)),
            Box::new(|x| (x * x).max(0.5 * x)),
            Box::new(|x| (x * 37.0).floor() / 37.0 + 1e-3 * x),
            Box::new(|x| 1e-4 * (x * 1e3).powf(1.3)),
        ];
        for (k, f) in fs.iter().enumerate() {
            for (hi, bound) in [(1.0, 0.3), (200.0, 0.05), (7.5, 0.9999)] {
                if f(hi) <= bound {
                    continue;
                }
                let width = hi / 2f64.powi(BISECTIONS as i32);
                let calls = std::cell::Cell::new(0);
                let d = |x: f64| {
                    calls.set(calls.get() + 1);
                    f(x)
                };
                let a = largest_within(&d, bound, hi, f(hi));
                let b = bisection(f.as_ref(), bound, hi);
                assert!(f(a) <= bound, "function {k}: d({a}) > {bound}");
                assert!(
                    (a - b).abs() <= width,
                    "function {k}, hi {hi}: {a} vs the bisection's {b}"
                );
                assert!(calls.get() <= 2 * BISECTIONS, "{} calls", calls.get());
            }
        }
    }
}
