//! Command handlers: one file per command family, glue only.

pub mod contact;
pub mod files;
pub mod hunting;
pub mod simulate;
pub mod standards;
pub mod study;
pub mod track;

use std::process::ExitCode;

/// The outcome of a command that ran to the end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(dead_code)]
pub enum Verdict {
    /// Ok / compliant: exit code 0.
    Pass,
    /// A "no" verdict (non-compliant layout, failed case, limit exceeded): exit code 1.
    Fail,
}

impl Verdict {
    /// The process exit code.
    pub fn exit_code(self) -> ExitCode {
        match self {
            Verdict::Pass => ExitCode::SUCCESS,
            Verdict::Fail => ExitCode::from(1),
        }
    }

    /// Pass when `ok`.
    #[allow(dead_code)]
    pub fn from_ok(ok: bool) -> Self {
        if ok { Verdict::Pass } else { Verdict::Fail }
    }
}
