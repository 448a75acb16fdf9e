//! The time loop, written once for both methods (diffsol's `solve` over a
//! method's `step`): step, guard, record.
//!
//! The guard stops a run that blows up: the contact forces are checked
//! every step, the whole track and vehicle state (finite, within 1 m or
//! 1 rad) every 64 steps.

use super::error::SolverError;
use super::record::{Method, Recorder, RunResult};
use std::time::Instant;

/// Runs `method` to the end of its run and returns what it recorded.
pub fn run<M: Method>(mut method: M) -> Result<RunResult, SolverError> {
    let t0 = Instant::now();
    let spec = method.spec();
    let (n_steps, dt) = (spec.steps(), spec.dt);
    let mut recorder = Recorder::new(
        method.track(),
        spec,
        method.channels(),
        method.wheels().len(),
        method.wheelsets(),
    );
    let initial_wheel_forces = method.initial_wheel_forces();
    let mut energy: Vec<_> = method.initial_energy().into_iter().collect();
    for _ in 0..n_steps {
        method.step()?;
        let (step, t) = method.progress();
        if !method.forces_are_finite() || (step % 64 == 0 && !method.state_is_sane()) {
            return Err(SolverError::BlowUp {
                time: t,
                step,
                cause: "the track or vehicle state is no longer finite or exceeds 1 m".into(),
            });
        }
        let position = method.spec().position(t);
        recorder.record(&method, step, t, position);
        energy.extend(method.energy());
    }
    let mut stats = method.stats();
    stats.steps = method.progress().0;
    stats.wall_time_s = t0.elapsed().as_secs_f64();
    Ok(recorder.finish(stats, dt, energy, initial_wheel_forces))
}
