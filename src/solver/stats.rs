//! The counters of a run (what the tests pin to catch a change in step
//! control: steps, Newton iterations, computed columns).

/// Solver statistics.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Stats {
    /// Steps taken.
    pub steps: usize,
    /// Track DOFs.
    pub track_dofs: usize,
    /// Vehicle DOFs.
    pub vehicle_dofs: usize,
    /// Newton iterations in total.
    pub newton_iterations: usize,
    /// Most Newton iterations in one step.
    pub newton_max: usize,
    /// Columns of `S⁻¹` computed (one solve each).
    pub columns: usize,
    /// Wall time of the run, s.
    pub wall_time_s: f64,
}
