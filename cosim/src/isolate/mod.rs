//! Crash containment: each FMU instance in a child process of the master (`pgnn simulate
//! --isolate`), as libcosim and other FMI masters do with out-of-process proxies.
//!
//! The master unpacks and checks the FMU itself ([`UnpackedFmu`]: the archive policy, the
//! modelDescription, the binary's machine) and owns the unpacked folder, so the folder is
//! removed whatever the child does. It then starts the host process (a command the caller
//! gives: `pgnn` runs its own binary with the hidden subcommand `fmu-host`), which loads
//! the binary from that folder with the importer of [`crate::import`] and answers the
//! requests of the [`protocol`] through its stdin and stdout ([`serve_stdio`]).
//! [`IsolatedSlave`] is the master's side: a [`crate::Slave`] like an in-process instance,
//! whose results are the same bit for bit. When the child dies, a read gives end of file
//! or a write a broken pipe; the proxy then reaps the child and fails with
//! [`crate::Error::Crashed`], naming the instance, the FMU file, the time, the FMI function
//! and the signal or exit status. A call that does not return within the host command's
//! `call_timeout` has its host killed by a watchdog thread and fails the same way.

mod exit;
mod exposed;
mod host;
pub mod protocol;
mod proxy;
mod unpacked;
mod watchdog;

use std::ffi::OsString;
use std::path::PathBuf;
use std::time::Duration;

pub use exit::describe_exit;
pub use host::{serve, serve_stdio};
pub use proxy::{IsolatedSlave, Traffic};
pub use unpacked::UnpackedFmu;

/// The command that starts a host process: a program and its arguments. The host speaks
/// the [`protocol`] on its stdin and stdout.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HostCommand {
    pub program: PathBuf,
    pub args: Vec<OsString>,
    /// The longest one call to the FMU may take before its host is killed and the call
    /// fails as a crash (`None`: no bound; a call that never returns then blocks the run).
    pub call_timeout: Option<Duration>,
}

impl HostCommand {
    /// The running program itself with `args` (what `pgnn` does: `pgnn fmu-host`).
    pub fn current_exe(args: &[&str]) -> std::io::Result<HostCommand> {
        Ok(HostCommand {
            program: std::env::current_exe()?,
            args: args.iter().map(OsString::from).collect(),
            call_timeout: None,
        })
    }

    /// The same with the bound `limit` on one call ([`HostCommand::call_timeout`]).
    pub fn with_call_timeout(self, limit: Option<Duration>) -> HostCommand {
        HostCommand {
            call_timeout: limit,
            ..self
        }
    }
}
