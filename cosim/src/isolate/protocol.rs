//! The protocol between the master's proxy ([`super::IsolatedSlave`]) and the host process
//! of one FMU instance ([`super::serve`]): requests one at a time, each answered by any
//! number of [`Reply::Log`] frames (what the FMU logged, as it logged it) and then exactly
//! one other reply.
//!
//! Framing: a little-endian `u32` length, then that many bytes: a tag byte and the fields,
//! numbers little-endian, `f64` as their bits (the results are the in-process results bit
//! for bit), texts and paths as a `u32` length and their bytes. The host opens with
//! [`MAGIC`] and its [`VERSION`]; the proxy refuses any other. A frame is at most
//! [`MAX_FRAME`] bytes, so a confused peer cannot make the other allocate without bound.

use std::io::{self, Read, Write};

use fmi2_abi::{Fmi2Status, Status};

use crate::error::{Error, FmuLog};
use crate::import::LogMessage;
use crate::slave::StepOutcome;

/// The first bytes the host writes: so that a program that is not an FMU host (or prints
/// something first) is reported as such instead of misread.
pub const MAGIC: [u8; 8] = *b"PGNNFMUH";
/// Changed whenever a frame changes meaning.
pub const VERSION: u16 = 1;
/// The largest frame either side accepts (64 MiB).
pub const MAX_FRAME: u32 = 64 << 20;

/// What the proxy asks the host to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// Load the FMU the master unpacked into `dir` (`fmu` is the archive, for messages).
    Open {
        fmu: Vec<u8>,
        dir: Vec<u8>,
        lenient: bool,
        max_text_size: u64,
    },
    Instantiate {
        name: String,
        visible: bool,
        logging_on: bool,
    },
    SetupExperiment {
        start: f64,
        stop: Option<f64>,
    },
    EnterInitializationMode,
    ExitInitializationMode,
    /// fmi2DoStep, then (if the step completed) the gets of `then_get`, answered in a
    /// [`Reply::Outputs`] before the step's answer: the outputs the master read after the
    /// previous step, so that it need not ask for each again.
    DoStep {
        t: f64,
        h: f64,
        then_get: OutputRefs,
    },
    Terminate,
    GetReal(Vec<u32>),
    SetReal(Vec<u32>, Vec<f64>),
    GetInteger(Vec<u32>),
    SetInteger(Vec<u32>, Vec<i32>),
    GetBoolean(Vec<u32>),
    SetBoolean(Vec<u32>, Vec<bool>),
    GetString(Vec<u32>),
    SetString(Vec<u32>, Vec<String>),
}

impl Request {
    /// The FMI function the request calls, for the message of a crash.
    pub fn function(&self) -> &'static str {
        match self {
            Request::Open { .. } => "loading its binary",
            Request::Instantiate { .. } => "fmi2Instantiate",
            Request::SetupExperiment { .. } => "fmi2SetupExperiment",
            Request::EnterInitializationMode => "fmi2EnterInitializationMode",
            Request::ExitInitializationMode => "fmi2ExitInitializationMode",
            Request::DoStep { .. } => "fmi2DoStep",
            Request::Terminate => "fmi2Terminate",
            Request::GetReal(_) => "fmi2GetReal",
            Request::SetReal(..) => "fmi2SetReal",
            Request::GetInteger(_) => "fmi2GetInteger",
            Request::SetInteger(..) => "fmi2SetInteger",
            Request::GetBoolean(_) => "fmi2GetBoolean",
            Request::SetBoolean(..) => "fmi2SetBoolean",
            Request::GetString(_) => "fmi2GetString",
            Request::SetString(..) => "fmi2SetString",
        }
    }
}

/// Value references of outputs, by type.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct OutputRefs {
    pub reals: Vec<u32>,
    pub integers: Vec<u32>,
    pub booleans: Vec<u32>,
}

impl OutputRefs {
    pub fn is_empty(&self) -> bool {
        self.reals.is_empty() && self.integers.is_empty() && self.booleans.is_empty()
    }
}

/// An error of the host, as much of its structure as the master reasons with (the status of
/// a failed FMI call, the FMU's log) and its message for everything else.
#[derive(Debug, Clone, PartialEq)]
pub enum RemoteError {
    Fmi {
        instance: String,
        function: String,
        /// The raw fmi2Status.
        status: i32,
        log: Vec<LogMessage>,
    },
    UnknownStatus {
        instance: String,
        function: String,
        value: i32,
        log: Vec<LogMessage>,
    },
    Instantiate {
        instance: String,
        log: Vec<LogMessage>,
    },
    CallSequence {
        instance: String,
        function: String,
        state: String,
    },
    /// Any other error, by its message.
    Other(String),
}

impl RemoteError {
    /// The host side: what to send for `error`.
    pub fn from_error(error: &Error) -> RemoteError {
        match error {
            Error::Fmi {
                instance,
                function,
                status,
                log,
            } => RemoteError::Fmi {
                instance: instance.clone(),
                function: function.clone(),
                status: Fmi2Status::from(*status).0,
                log: log.0.clone(),
            },
            Error::UnknownStatus {
                instance,
                function,
                value,
                log,
            } => RemoteError::UnknownStatus {
                instance: instance.clone(),
                function: function.clone(),
                value: *value,
                log: log.0.clone(),
            },
            Error::Instantiate { instance, log } => RemoteError::Instantiate {
                instance: instance.clone(),
                log: log.0.clone(),
            },
            Error::CallSequence {
                instance,
                function,
                state,
            } => RemoteError::CallSequence {
                instance: instance.clone(),
                function: function.clone(),
                state: state.clone(),
            },
            other => RemoteError::Other(other.to_string()),
        }
    }

    /// The proxy side: the error as the in-process importer would have returned it (an
    /// [`Error::Host`] for the ones known only by message).
    pub fn into_error(self, instance_name: &str) -> Error {
        match self {
            RemoteError::Fmi {
                instance,
                function,
                status,
                log,
            } => match Status::try_from(Fmi2Status(status)) {
                Ok(status) => Error::Fmi {
                    instance,
                    function,
                    status,
                    log: FmuLog(log),
                },
                Err(_) => Error::UnknownStatus {
                    instance,
                    function,
                    value: status,
                    log: FmuLog(log),
                },
            },
            RemoteError::UnknownStatus {
                instance,
                function,
                value,
                log,
            } => Error::UnknownStatus {
                instance,
                function,
                value,
                log: FmuLog(log),
            },
            RemoteError::Instantiate { instance, log } => Error::Instantiate {
                instance,
                log: FmuLog(log),
            },
            RemoteError::CallSequence {
                instance,
                function,
                state,
            } => Error::CallSequence {
                instance,
                function,
                state,
            },
            RemoteError::Other(message) => Error::Host {
                instance: instance_name.to_owned(),
                message,
            },
        }
    }
}

/// What the host answers.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// The first frame: [`MAGIC`] and the host's version.
    Hello {
        magic: [u8; 8],
        version: u16,
    },
    /// A message the FMU logged during the current request (any number, before the answer).
    Log(LogMessage),
    /// The values of a [`Request::DoStep`]'s `then_get`, in its order (before the answer;
    /// absent when the step did not complete or a get failed).
    Outputs {
        reals: Vec<f64>,
        integers: Vec<i32>,
        booleans: Vec<bool>,
    },
    Done,
    Reals(Vec<f64>),
    Integers(Vec<i32>),
    Booleans(Vec<bool>),
    Strings(Vec<String>),
    Step(StepOutcome),
    Failed(RemoteError),
}

/// A malformed or oversized frame, or an I/O error on the pipe (end of file included).
#[derive(Debug, thiserror::Error)]
pub enum FrameError {
    #[error("{0}")]
    Io(#[from] io::Error),
    #[error("malformed frame: {0}")]
    Malformed(String),
}

// Tags of the requests and replies.
mod tag {
    pub const OPEN: u8 = 1;
    pub const INSTANTIATE: u8 = 2;
    pub const SETUP: u8 = 3;
    pub const ENTER: u8 = 4;
    pub const EXIT: u8 = 5;
    pub const DO_STEP: u8 = 6;
    pub const TERMINATE: u8 = 7;
    pub const GET_REAL: u8 = 8;
    pub const SET_REAL: u8 = 9;
    pub const GET_INTEGER: u8 = 10;
    pub const SET_INTEGER: u8 = 11;
    pub const GET_BOOLEAN: u8 = 12;
    pub const SET_BOOLEAN: u8 = 13;
    pub const GET_STRING: u8 = 14;
    pub const SET_STRING: u8 = 15;

    pub const HELLO: u8 = 100;
    pub const LOG: u8 = 101;
    pub const DONE: u8 = 102;
    pub const REALS: u8 = 103;
    pub const INTEGERS: u8 = 104;
    pub const BOOLEANS: u8 = 105;
    pub const STRINGS: u8 = 106;
    pub const STEP: u8 = 107;
    pub const FAILED: u8 = 108;
    pub const OUTPUTS: u8 = 109;

    pub const COMPLETED: u8 = 0;
    pub const DISCARDED: u8 = 1;
    pub const TERMINATED: u8 = 2;

    pub const E_FMI: u8 = 0;
    pub const E_UNKNOWN_STATUS: u8 = 1;
    pub const E_INSTANTIATE: u8 = 2;
    pub const E_CALL_SEQUENCE: u8 = 3;
    pub const E_OTHER: u8 = 4;
}

/// Builds one frame's payload.
#[derive(Default)]
struct Enc(Vec<u8>);

impl Enc {
    fn u8(&mut self, x: u8) -> &mut Self {
        self.0.push(x);
        self
    }
    fn u16(&mut self, x: u16) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    fn u32(&mut self, x: u32) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    fn i32(&mut self, x: i32) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    fn u64(&mut self, x: u64) -> &mut Self {
        self.0.extend_from_slice(&x.to_le_bytes());
        self
    }
    fn f64(&mut self, x: f64) -> &mut Self {
        self.u64(x.to_bits())
    }
    fn bool(&mut self, x: bool) -> &mut Self {
        self.u8(u8::from(x))
    }
    /// A length: the frame bound keeps every length far below `u32::MAX`.
    fn len(&mut self, n: usize) -> &mut Self {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX))
    }
    fn bytes(&mut self, b: &[u8]) -> &mut Self {
        self.len(b.len());
        self.0.extend_from_slice(b);
        self
    }
    fn str(&mut self, s: &str) -> &mut Self {
        self.bytes(s.as_bytes())
    }
    fn u32s(&mut self, v: &[u32]) -> &mut Self {
        self.len(v.len());
        v.iter().for_each(|x| {
            self.u32(*x);
        });
        self
    }
    fn f64s(&mut self, v: &[f64]) -> &mut Self {
        self.len(v.len());
        v.iter().for_each(|x| {
            self.f64(*x);
        });
        self
    }
    fn i32s(&mut self, v: &[i32]) -> &mut Self {
        self.len(v.len());
        v.iter().for_each(|x| {
            self.i32(*x);
        });
        self
    }
    fn bools(&mut self, v: &[bool]) -> &mut Self {
        self.len(v.len());
        v.iter().for_each(|x| {
            self.bool(*x);
        });
        self
    }
    fn strs(&mut self, v: &[String]) -> &mut Self {
        self.len(v.len());
        v.iter().for_each(|x| {
            self.str(x);
        });
        self
    }
    fn log(&mut self, m: &LogMessage) -> &mut Self {
        self.str(&m.instance)
            .i32(m.status.0)
            .str(&m.category)
            .str(&m.message)
    }
    fn logs(&mut self, v: &[LogMessage]) -> &mut Self {
        self.len(v.len());
        v.iter().for_each(|m| {
            self.log(m);
        });
        self
    }
}

/// Reads one frame's payload.
struct Dec<'a> {
    buf: &'a [u8],
}

impl<'a> Dec<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], FrameError> {
        if self.buf.len() < n {
            return Err(FrameError::Malformed(format!(
                "{n} bytes expected, {} left",
                self.buf.len()
            )));
        }
        let (head, rest) = self.buf.split_at(n);
        self.buf = rest;
        Ok(head)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], FrameError> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8, FrameError> {
        Ok(self.take(1)?[0])
    }
    fn u16(&mut self) -> Result<u16, FrameError> {
        Ok(u16::from_le_bytes(self.array()?))
    }
    fn u32(&mut self) -> Result<u32, FrameError> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    fn i32(&mut self) -> Result<i32, FrameError> {
        Ok(i32::from_le_bytes(self.array()?))
    }
    fn u64(&mut self) -> Result<u64, FrameError> {
        Ok(u64::from_le_bytes(self.array()?))
    }
    fn f64(&mut self) -> Result<f64, FrameError> {
        Ok(f64::from_bits(self.u64()?))
    }
    fn bool(&mut self) -> Result<bool, FrameError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(FrameError::Malformed(format!("{b} is not a boolean"))),
        }
    }
    /// A count of items of at least `size` bytes each, checked against what is left (so a
    /// lying count cannot reserve more than the frame holds).
    fn count(&mut self, size: usize) -> Result<usize, FrameError> {
        let n = self.u32()? as usize;
        if n.saturating_mul(size) > self.buf.len() {
            return Err(FrameError::Malformed(format!(
                "{n} items announced, {} bytes left",
                self.buf.len()
            )));
        }
        Ok(n)
    }
    fn bytes(&mut self) -> Result<Vec<u8>, FrameError> {
        let n = self.count(1)?;
        Ok(self.take(n)?.to_vec())
    }
    fn string(&mut self) -> Result<String, FrameError> {
        String::from_utf8(self.bytes()?)
            .map_err(|e| FrameError::Malformed(format!("a text that is not UTF-8: {e}")))
    }
    fn list<T>(
        &mut self,
        size: usize,
        mut item: impl FnMut(&mut Self) -> Result<T, FrameError>,
    ) -> Result<Vec<T>, FrameError> {
        let n = self.count(size)?;
        (0..n).map(|_| item(self)).collect()
    }
    fn u32s(&mut self) -> Result<Vec<u32>, FrameError> {
        self.list(4, Self::u32)
    }
    fn log(&mut self) -> Result<LogMessage, FrameError> {
        Ok(LogMessage {
            instance: self.string()?,
            status: Fmi2Status(self.i32()?),
            category: self.string()?,
            message: self.string()?,
        })
    }
    fn logs(&mut self) -> Result<Vec<LogMessage>, FrameError> {
        self.list(16, Self::log)
    }
    fn end(self) -> Result<(), FrameError> {
        if self.buf.is_empty() {
            Ok(())
        } else {
            Err(FrameError::Malformed(format!(
                "{} bytes after the end",
                self.buf.len()
            )))
        }
    }
}

fn write_frame(w: &mut impl Write, payload: &[u8]) -> Result<(), FrameError> {
    let len = u32::try_from(payload.len())
        .ok()
        .filter(|n| *n <= MAX_FRAME)
        .ok_or_else(|| {
            FrameError::Malformed(format!(
                "a frame of {} bytes, past the {MAX_FRAME}-byte limit",
                payload.len()
            ))
        })?;
    w.write_all(&len.to_le_bytes())?;
    w.write_all(payload)?;
    w.flush()?;
    Ok(())
}

fn read_frame(r: &mut impl Read) -> Result<Vec<u8>, FrameError> {
    let mut len = [0; 4];
    r.read_exact(&mut len)?;
    let len = u32::from_le_bytes(len);
    if len > MAX_FRAME {
        return Err(FrameError::Malformed(format!(
            "a frame of {len} bytes announced, past the {MAX_FRAME}-byte limit"
        )));
    }
    let mut payload = vec![0; len as usize];
    r.read_exact(&mut payload)?;
    Ok(payload)
}

impl Request {
    pub fn write(&self, w: &mut impl Write) -> Result<(), FrameError> {
        let mut e = Enc::default();
        match self {
            Request::Open {
                fmu,
                dir,
                lenient,
                max_text_size,
            } => e
                .u8(tag::OPEN)
                .bytes(fmu)
                .bytes(dir)
                .bool(*lenient)
                .u64(*max_text_size),
            Request::Instantiate {
                name,
                visible,
                logging_on,
            } => e
                .u8(tag::INSTANTIATE)
                .str(name)
                .bool(*visible)
                .bool(*logging_on),
            Request::SetupExperiment { start, stop } => {
                e.u8(tag::SETUP).f64(*start).bool(stop.is_some());
                e.f64(stop.unwrap_or(0.0))
            }
            Request::EnterInitializationMode => e.u8(tag::ENTER),
            Request::ExitInitializationMode => e.u8(tag::EXIT),
            Request::DoStep { t, h, then_get } => e
                .u8(tag::DO_STEP)
                .f64(*t)
                .f64(*h)
                .u32s(&then_get.reals)
                .u32s(&then_get.integers)
                .u32s(&then_get.booleans),
            Request::Terminate => e.u8(tag::TERMINATE),
            Request::GetReal(vrs) => e.u8(tag::GET_REAL).u32s(vrs),
            Request::SetReal(vrs, v) => e.u8(tag::SET_REAL).u32s(vrs).f64s(v),
            Request::GetInteger(vrs) => e.u8(tag::GET_INTEGER).u32s(vrs),
            Request::SetInteger(vrs, v) => e.u8(tag::SET_INTEGER).u32s(vrs).i32s(v),
            Request::GetBoolean(vrs) => e.u8(tag::GET_BOOLEAN).u32s(vrs),
            Request::SetBoolean(vrs, v) => e.u8(tag::SET_BOOLEAN).u32s(vrs).bools(v),
            Request::GetString(vrs) => e.u8(tag::GET_STRING).u32s(vrs),
            Request::SetString(vrs, v) => e.u8(tag::SET_STRING).u32s(vrs).strs(v),
        };
        write_frame(w, &e.0)
    }

    pub fn read(r: &mut impl Read) -> Result<Request, FrameError> {
        let frame = read_frame(r)?;
        let mut d = Dec { buf: &frame };
        let request = match d.u8()? {
            tag::OPEN => Request::Open {
                fmu: d.bytes()?,
                dir: d.bytes()?,
                lenient: d.bool()?,
                max_text_size: d.u64()?,
            },
            tag::INSTANTIATE => Request::Instantiate {
                name: d.string()?,
                visible: d.bool()?,
                logging_on: d.bool()?,
            },
            tag::SETUP => {
                let start = d.f64()?;
                let has_stop = d.bool()?;
                let stop = d.f64()?;
                Request::SetupExperiment {
                    start,
                    stop: has_stop.then_some(stop),
                }
            }
            tag::ENTER => Request::EnterInitializationMode,
            tag::EXIT => Request::ExitInitializationMode,
            tag::DO_STEP => Request::DoStep {
                t: d.f64()?,
                h: d.f64()?,
                then_get: OutputRefs {
                    reals: d.u32s()?,
                    integers: d.u32s()?,
                    booleans: d.u32s()?,
                },
            },
            tag::TERMINATE => Request::Terminate,
            tag::GET_REAL => Request::GetReal(d.u32s()?),
            tag::SET_REAL => Request::SetReal(d.u32s()?, d.list(8, Dec::f64)?),
            tag::GET_INTEGER => Request::GetInteger(d.u32s()?),
            tag::SET_INTEGER => Request::SetInteger(d.u32s()?, d.list(4, Dec::i32)?),
            tag::GET_BOOLEAN => Request::GetBoolean(d.u32s()?),
            tag::SET_BOOLEAN => Request::SetBoolean(d.u32s()?, d.list(1, Dec::bool)?),
            tag::GET_STRING => Request::GetString(d.u32s()?),
            tag::SET_STRING => Request::SetString(d.u32s()?, d.list(4, Dec::string)?),
            t => return Err(FrameError::Malformed(format!("unknown request tag {t}"))),
        };
        d.end()?;
        Ok(request)
    }
}

impl Reply {
    pub fn write(&self, w: &mut impl Write) -> Result<(), FrameError> {
        let mut e = Enc::default();
        match self {
            Reply::Hello { magic, version } => {
                e.u8(tag::HELLO);
                e.0.extend_from_slice(magic);
                e.u16(*version)
            }
            Reply::Log(m) => e.u8(tag::LOG).log(m),
            Reply::Outputs {
                reals,
                integers,
                booleans,
            } => e
                .u8(tag::OUTPUTS)
                .f64s(reals)
                .i32s(integers)
                .bools(booleans),
            Reply::Done => e.u8(tag::DONE),
            Reply::Reals(v) => e.u8(tag::REALS).f64s(v),
            Reply::Integers(v) => e.u8(tag::INTEGERS).i32s(v),
            Reply::Booleans(v) => e.u8(tag::BOOLEANS).bools(v),
            Reply::Strings(v) => e.u8(tag::STRINGS).strs(v),
            Reply::Step(outcome) => match outcome {
                StepOutcome::Completed => e.u8(tag::STEP).u8(tag::COMPLETED),
                StepOutcome::Discarded { reason } => e.u8(tag::STEP).u8(tag::DISCARDED).str(reason),
                StepOutcome::Terminated { reason } => {
                    e.u8(tag::STEP).u8(tag::TERMINATED).str(reason)
                }
            },
            Reply::Failed(error) => {
                e.u8(tag::FAILED);
                match error {
                    RemoteError::Fmi {
                        instance,
                        function,
                        status,
                        log,
                    } => e
                        .u8(tag::E_FMI)
                        .str(instance)
                        .str(function)
                        .i32(*status)
                        .logs(log),
                    RemoteError::UnknownStatus {
                        instance,
                        function,
                        value,
                        log,
                    } => e
                        .u8(tag::E_UNKNOWN_STATUS)
                        .str(instance)
                        .str(function)
                        .i32(*value)
                        .logs(log),
                    RemoteError::Instantiate { instance, log } => {
                        e.u8(tag::E_INSTANTIATE).str(instance).logs(log)
                    }
                    RemoteError::CallSequence {
                        instance,
                        function,
                        state,
                    } => e
                        .u8(tag::E_CALL_SEQUENCE)
                        .str(instance)
                        .str(function)
                        .str(state),
                    RemoteError::Other(message) => e.u8(tag::E_OTHER).str(message),
                }
            }
        };
        write_frame(w, &e.0)
    }

    pub fn read(r: &mut impl Read) -> Result<Reply, FrameError> {
        let frame = read_frame(r)?;
        let mut d = Dec { buf: &frame };
        let reply = match d.u8()? {
            tag::HELLO => Reply::Hello {
                magic: d.array()?,
                version: d.u16()?,
            },
            tag::LOG => Reply::Log(d.log()?),
            tag::OUTPUTS => Reply::Outputs {
                reals: d.list(8, Dec::f64)?,
                integers: d.list(4, Dec::i32)?,
                booleans: d.list(1, Dec::bool)?,
            },
            tag::DONE => Reply::Done,
            tag::REALS => Reply::Reals(d.list(8, Dec::f64)?),
            tag::INTEGERS => Reply::Integers(d.list(4, Dec::i32)?),
            tag::BOOLEANS => Reply::Booleans(d.list(1, Dec::bool)?),
            tag::STRINGS => Reply::Strings(d.list(4, Dec::string)?),
            tag::STEP => Reply::Step(match d.u8()? {
                tag::COMPLETED => StepOutcome::Completed,
                tag::DISCARDED => StepOutcome::Discarded {
                    reason: d.string()?,
                },
                tag::TERMINATED => StepOutcome::Terminated {
                    reason: d.string()?,
                },
                t => return Err(FrameError::Malformed(format!("unknown step outcome {t}"))),
            }),
            tag::FAILED => Reply::Failed(match d.u8()? {
                tag::E_FMI => RemoteError::Fmi {
                    instance: d.string()?,
                    function: d.string()?,
                    status: d.i32()?,
                    log: d.logs()?,
                },
                tag::E_UNKNOWN_STATUS => RemoteError::UnknownStatus {
                    instance: d.string()?,
                    function: d.string()?,
                    value: d.i32()?,
                    log: d.logs()?,
                },
                tag::E_INSTANTIATE => RemoteError::Instantiate {
                    instance: d.string()?,
                    log: d.logs()?,
                },
                tag::E_CALL_SEQUENCE => RemoteError::CallSequence {
                    instance: d.string()?,
                    function: d.string()?,
                    state: d.string()?,
                },
                tag::E_OTHER => RemoteError::Other(d.string()?),
                t => return Err(FrameError::Malformed(format!("unknown error kind {t}"))),
            }),
            t => return Err(FrameError::Malformed(format!("unknown reply tag {t}"))),
        };
        d.end()?;
        Ok(reply)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log() -> LogMessage {
        LogMessage {
            instance: "plant".into(),
            status: Fmi2Status(7),
            category: "logAll".into(),
            message: "ünïcode, and 100%".into(),
        }
    }

    #[test]
    fn every_request_and_reply_reads_back_as_written() {
        let requests = vec![
            Request::Open {
                fmu: b"a/b.fmu".to_vec(),
                dir: vec![0xff, b'x'],
                lenient: true,
                max_text_size: 1 << 40,
            },
            Request::Instantiate {
                name: "plant".into(),
                visible: false,
                logging_on: true,
            },
            Request::SetupExperiment {
                start: -0.0,
                stop: Some(f64::MAX),
            },
            Request::SetupExperiment {
                start: 1.5,
                stop: None,
            },
            Request::EnterInitializationMode,
            Request::ExitInitializationMode,
            Request::DoStep {
                t: 0.1,
                h: 1e-300,
                then_get: OutputRefs::default(),
            },
            Request::DoStep {
                t: 0.2,
                h: 1e-3,
                then_get: OutputRefs {
                    reals: vec![1, 6],
                    integers: vec![0],
                    booleans: vec![9],
                },
            },
            Request::Terminate,
            Request::GetReal(vec![0, u32::MAX]),
            Request::SetReal(vec![1, 2], vec![f64::NAN, f64::NEG_INFINITY]),
            Request::GetInteger(vec![]),
            Request::SetInteger(vec![3], vec![i32::MIN]),
            Request::GetBoolean(vec![4]),
            Request::SetBoolean(vec![4, 5], vec![true, false]),
            Request::GetString(vec![6]),
            Request::SetString(vec![6], vec!["".into(), "x\ny".into()]),
        ];
        for r in &requests {
            let mut buf = Vec::new();
            r.write(&mut buf).unwrap();
            let back = Request::read(&mut buf.as_slice()).unwrap();
            // NaN != NaN: compare the encodings.
            let mut again = Vec::new();
            back.write(&mut again).unwrap();
            assert_eq!(buf, again, "{r:?}");
            assert_eq!(back.function(), r.function());
        }
        let replies = vec![
            Reply::Hello {
                magic: MAGIC,
                version: VERSION,
            },
            Reply::Log(log()),
            Reply::Outputs {
                reals: vec![1.5, f64::MIN_POSITIVE],
                integers: vec![3],
                booleans: vec![false, true],
            },
            Reply::Done,
            Reply::Reals(vec![0.1, -0.0]),
            Reply::Integers(vec![-1, 7]),
            Reply::Booleans(vec![true]),
            Reply::Strings(vec!["a".into(), String::new()]),
            Reply::Step(StepOutcome::Completed),
            Reply::Step(StepOutcome::Discarded { reason: "r".into() }),
            Reply::Step(StepOutcome::Terminated { reason: "t".into() }),
            Reply::Failed(RemoteError::Fmi {
                instance: "i".into(),
                function: "fmi2DoStep".into(),
                status: 3,
                log: vec![log(), log()],
            }),
            Reply::Failed(RemoteError::UnknownStatus {
                instance: "i".into(),
                function: "f".into(),
                value: 99,
                log: vec![],
            }),
            Reply::Failed(RemoteError::Instantiate {
                instance: "i".into(),
                log: vec![log()],
            }),
            Reply::Failed(RemoteError::CallSequence {
                instance: "i".into(),
                function: "f".into(),
                state: "Error".into(),
            }),
            Reply::Failed(RemoteError::Other("no".into())),
        ];
        for r in &replies {
            let mut buf = Vec::new();
            r.write(&mut buf).unwrap();
            assert_eq!(&Reply::read(&mut buf.as_slice()).unwrap(), r);
        }
    }

    #[test]
    fn bad_frames_are_errors_not_allocations() {
        // A length past the limit is refused before anything is allocated.
        let huge = (MAX_FRAME + 1).to_le_bytes();
        let err = Reply::read(&mut huge.as_slice()).unwrap_err();
        assert!(err.to_string().contains("past the"), "{err}");
        // A count that the frame cannot hold.
        let mut e = Enc::default();
        e.u8(tag::REALS).u32(1 << 30);
        let mut buf = Vec::new();
        write_frame(&mut buf, &e.0).unwrap();
        let err = Reply::read(&mut buf.as_slice()).unwrap_err();
        assert!(err.to_string().contains("items announced"), "{err}");
        // End of file mid-frame.
        let mut buf = Vec::new();
        Reply::Done.write(&mut buf).unwrap();
        buf.pop();
        let err = Reply::read(&mut buf.as_slice()).unwrap_err();
        assert!(matches!(err, FrameError::Io(ref e) if e.kind() == io::ErrorKind::UnexpectedEof));
        // Trailing bytes and unknown tags.
        let mut buf = Vec::new();
        write_frame(&mut buf, &[tag::DONE, 0]).unwrap();
        assert!(Reply::read(&mut buf.as_slice()).is_err());
        let mut buf = Vec::new();
        write_frame(&mut buf, &[250]).unwrap();
        assert!(Request::read(&mut buf.as_slice()).is_err());
    }
}
