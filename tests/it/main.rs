//! The one integration-test binary: themed modules, one link.

mod analytic;
mod cli;
mod contact;
mod contracts;
mod curving;
mod degrade;
mod hostile;
mod hostile_inputs;
mod hunting;
mod pipeline;
mod reference;
mod route;
mod slurm;
mod solver;
mod standards;
mod track;
mod transitions;
mod vehicle;
