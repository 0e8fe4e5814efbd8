//! The host process of one isolated FMU instance: loads the FMU the master unpacked and
//! answers the master's requests ([`super::protocol`]) until its stdin closes.

use std::ffi::OsStr;
use std::fs::File;
use std::io::{self, BufReader, BufWriter, Read, Write};
use std::os::fd::{AsFd, AsRawFd};
use std::os::unix::ffi::OsStrExt;
use std::path::Path;
use std::sync::{Arc, Mutex};

use untrusted_input::Limits;

use super::protocol::{FrameError, MAGIC, OutputRefs, RemoteError, Reply, Request, VERSION};
use crate::error::{Error, Result};
use crate::import::{Fmu, Fmu2Instance, InstantiateOptions, LogSink, OpenOptions};
use crate::slave::{Slave, StepOutcome};

/// Serves on the process's stdin and stdout. The protocol keeps private copies of both;
/// file descriptor 1 is pointed at stderr and 0 at `/dev/null`, so an FMU that prints or
/// reads the terminal cannot corrupt the frames.
pub fn serve_stdio() -> io::Result<()> {
    let input = File::from(io::stdin().as_fd().try_clone_to_owned()?);
    let output = File::from(io::stdout().as_fd().try_clone_to_owned()?);
    let null = File::open("/dev/null")?;
    // SAFETY: dup2 on descriptors this process owns (0, 1, 2 and `null`); nothing in the
    // process holds a Rust handle that reads or writes 0 or 1 directly after this.
    let redirected = unsafe {
        libc::dup2(libc::STDERR_FILENO, libc::STDOUT_FILENO) >= 0
            && libc::dup2(null.as_raw_fd(), libc::STDIN_FILENO) >= 0
    };
    if !redirected {
        return Err(io::Error::last_os_error());
    }
    serve(BufReader::new(input), output).map_err(|e| match e {
        FrameError::Io(e) => e,
        FrameError::Malformed(why) => io::Error::new(io::ErrorKind::InvalidData, why),
    })
}

/// What the host holds: the loaded FMU, then its instance.
#[derive(Default)]
struct Hosted {
    // Dropped first: terminated and freed before the FMU is.
    instance: Option<Fmu2Instance>,
    fmu: Option<Fmu>,
}

/// Greets, then answers requests from `input` on `output` until `input` ends (the master
/// closed it, or died): then the instance is terminated and freed as it would be in
/// process, and the call returns.
pub fn serve<W: Write + Send + 'static>(
    mut input: impl Read,
    output: W,
) -> std::result::Result<(), FrameError> {
    let output = Arc::new(Mutex::new(BufWriter::new(output)));
    Reply::Hello {
        magic: MAGIC,
        version: VERSION,
    }
    .write(&mut *lock(&output))?;
    let mut hosted = Hosted::default();
    loop {
        let request = match Request::read(&mut input) {
            Ok(request) => request,
            Err(FrameError::Io(e)) if e.kind() == io::ErrorKind::UnexpectedEof => return Ok(()),
            Err(e) => return Err(e),
        };
        let reply = handle(&mut hosted, request, &output)
            .unwrap_or_else(|e| Reply::Failed(RemoteError::from_error(&e)));
        reply.write(&mut *lock(&output))?;
    }
}

fn lock<W>(output: &Mutex<W>) -> std::sync::MutexGuard<'_, W> {
    output.lock().unwrap_or_else(|e| e.into_inner())
}

fn instance(hosted: &mut Hosted) -> Result<&mut Fmu2Instance> {
    hosted.instance.as_mut().ok_or_else(|| Error::Host {
        instance: String::new(),
        message: "no instance: the master must send Open and Instantiate first".into(),
    })
}

/// The values of `refs`, as a [`Reply::Outputs`].
fn get_outputs(instance: &mut Fmu2Instance, refs: &OutputRefs) -> Result<Reply> {
    let mut reals = vec![0.0; refs.reals.len()];
    let mut integers = vec![0; refs.integers.len()];
    let mut booleans = vec![false; refs.booleans.len()];
    if !reals.is_empty() {
        instance.get_real(&refs.reals, &mut reals)?;
    }
    if !integers.is_empty() {
        instance.get_integer(&refs.integers, &mut integers)?;
    }
    if !booleans.is_empty() {
        instance.get_boolean(&refs.booleans, &mut booleans)?;
    }
    Ok(Reply::Outputs {
        reals,
        integers,
        booleans,
    })
}

fn frame_error(e: FrameError) -> Error {
    Error::Host {
        instance: String::new(),
        message: e.to_string(),
    }
}

fn handle<W: Write + Send + 'static>(
    hosted: &mut Hosted,
    request: Request,
    output: &Arc<Mutex<BufWriter<W>>>,
) -> Result<Reply> {
    Ok(match request {
        Request::Open {
            fmu,
            dir,
            lenient,
            max_text_size,
        } => {
            let options = OpenOptions {
                lenient,
                limits: Limits {
                    max_text_size,
                    ..Limits::default()
                },
            };
            let fmu_path = Path::new(OsStr::from_bytes(&fmu));
            let dir = Path::new(OsStr::from_bytes(&dir));
            hosted.fmu = Some(Fmu::open_unpacked(fmu_path, dir, &options)?);
            Reply::Done
        }
        Request::Instantiate {
            name,
            visible,
            logging_on,
        } => {
            let Some(fmu) = &hosted.fmu else {
                return Err(Error::Host {
                    instance: name,
                    message: "no FMU: the master must send Open first".into(),
                });
            };
            // Every message goes to the master as it is logged.
            let out = Arc::clone(output);
            let sink = LogSink::with_tee(
                false,
                Box::new(move |m| {
                    let _ = Reply::Log(m.clone()).write(&mut *lock(&out));
                }),
            );
            let options = InstantiateOptions {
                logging_on,
                visible,
                echo_log: false,
            };
            hosted.instance = Some(fmu.instantiate_logging_to(&name, options, Arc::new(sink))?);
            Reply::Done
        }
        Request::SetupExperiment { start, stop } => {
            instance(hosted)?.setup_experiment(start, stop)?;
            Reply::Done
        }
        Request::EnterInitializationMode => {
            instance(hosted)?.enter_initialization_mode()?;
            Reply::Done
        }
        Request::ExitInitializationMode => {
            instance(hosted)?.exit_initialization_mode()?;
            Reply::Done
        }
        Request::DoStep { t, h, then_get } => {
            let instance = instance(hosted)?;
            let outcome = Slave::do_step(instance, t, h)?;
            if outcome == StepOutcome::Completed && !then_get.is_empty() {
                // A failing get is left for the master's own call to meet again.
                if let Ok(outputs) = get_outputs(instance, &then_get) {
                    outputs.write(&mut *lock(output)).map_err(frame_error)?;
                }
            }
            Reply::Step(outcome)
        }
        Request::Terminate => {
            instance(hosted)?.terminate()?;
            Reply::Done
        }
        Request::GetReal(vrs) => {
            let mut v = vec![0.0; vrs.len()];
            instance(hosted)?.get_real(&vrs, &mut v)?;
            Reply::Reals(v)
        }
        Request::SetReal(vrs, v) => {
            instance(hosted)?.set_real(&vrs, &v)?;
            Reply::Done
        }
        Request::GetInteger(vrs) => {
            let mut v = vec![0; vrs.len()];
            instance(hosted)?.get_integer(&vrs, &mut v)?;
            Reply::Integers(v)
        }
        Request::SetInteger(vrs, v) => {
            instance(hosted)?.set_integer(&vrs, &v)?;
            Reply::Done
        }
        Request::GetBoolean(vrs) => {
            let mut v = vec![false; vrs.len()];
            instance(hosted)?.get_boolean(&vrs, &mut v)?;
            Reply::Booleans(v)
        }
        Request::SetBoolean(vrs, v) => {
            instance(hosted)?.set_boolean(&vrs, &v)?;
            Reply::Done
        }
        Request::GetString(vrs) => Reply::Strings(instance(hosted)?.get_string(&vrs)?),
        Request::SetString(vrs, v) => {
            let v: Vec<&str> = v.iter().map(String::as_str).collect();
            instance(hosted)?.set_string(&vrs, &v)?;
            Reply::Done
        }
    })
}
