//! [`IsolatedSlave`]: the master's side of an FMU instance that runs in a host process.

use std::collections::{HashMap, HashSet};
use std::io::{BufReader, BufWriter};
use std::os::unix::ffi::OsStrExt;
use std::os::unix::process::CommandExt;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::HostCommand;
use super::exit::describe_exit;
use super::protocol::{FrameError, MAGIC, OutputRefs, Reply, Request, VERSION};
use super::unpacked::UnpackedFmu;
use super::watchdog::Watchdog;
use crate::error::{Crash, Error, FmuLog, Result};
use crate::import::{InstantiateOptions, LogSink};
use crate::slave::{Slave, StepOutcome, VariableInfo};
use crate::value::ValueType;
use model_description::Causality;

/// How long a host that broke the pipe may take to exit before it is killed: it is
/// reaped, so the crash message can give its signal, never waited on without bound.
const REAP_WITHIN: Duration = Duration::from_secs(2);
/// How long a host may take to end after its stdin is closed (it terminates and frees the
/// instance) before it is killed.
const END_WITHIN: Duration = Duration::from_secs(5);

/// The pipes to the host; `None` once it is gone.
struct Pipes {
    to_host: BufWriter<ChildStdin>,
    from_host: BufReader<ChildStdout>,
}

/// Output values fetched with a step, by value reference.
#[derive(Debug, Default)]
struct Cache {
    reals: HashMap<u32, f64>,
    integers: HashMap<u32, i32>,
    booleans: HashMap<u32, bool>,
}

/// Each of `vrs` from `values`, if all are there.
fn cached<T: Copy>(values: &HashMap<u32, T>, vrs: &[u32], out: &mut [T]) -> bool {
    if !vrs.iter().all(|vr| values.contains_key(vr)) {
        return false;
    }
    for (o, vr) in out.iter_mut().zip(vrs) {
        *o = values[vr];
    }
    true
}

/// The outputs read since the last step, in the order first read.
#[derive(Debug, Default)]
struct Wanted {
    refs: OutputRefs,
    seen: HashSet<(ValueType, u32)>,
}

impl Wanted {
    /// Adds those of `vrs` (of type `ty`) that are `outputs` and not yet wanted.
    fn add(&mut self, outputs: &HashSet<(ValueType, u32)>, ty: ValueType, vrs: &[u32]) {
        for vr in vrs {
            let key = (ty, *vr);
            if outputs.contains(&key) && self.seen.insert(key) {
                match ty {
                    ValueType::Real => self.refs.reals.push(*vr),
                    ValueType::Integer => self.refs.integers.push(*vr),
                    ValueType::Boolean => self.refs.booleans.push(*vr),
                    ValueType::String => {}
                }
            }
        }
    }

    /// The wanted outputs, for the next step; starts again empty.
    fn take(&mut self) -> OutputRefs {
        self.seen.clear();
        std::mem::take(&mut self.refs)
    }
}

/// An FMU instance in a host process, driven through the [`super::protocol`]. The master's
/// logger gets the FMU's messages as they are logged (echoed as the in-process importer
/// echoes them); the results are those of the in-process instance bit for bit.
///
/// A round trip per FMI call is the cost of isolation, so each step also brings back the
/// outputs the master read after the previous one (a master reads the same ones every
/// step); a get of those is answered from them until the next call other than a get, or
/// a set of an input they depend on (by the FMU's declared direct feedthrough, which
/// Gauss-Seidel relies on as well: an FMU whose output depends on an input it does not
/// declare would read the value from before the set here). In step mode a set is sent
/// without waiting for its answer, which is read with the next call's: a failed set is
/// that call's error (the in-process error, at the same communication point). The
/// unpacked folder is held until the host has been reaped.
pub struct IsolatedSlave {
    name: String,
    /// The FMU's file name, for messages.
    fmu: String,
    variables: Vec<VariableInfo>,
    child: Child,
    pipes: Option<Pipes>,
    sink: LogSink,
    /// The last communication point reached (after fmi2SetupExperiment), for messages.
    time: Option<f64>,
    /// What the crash was, kept so that every later call fails with the same message.
    crash: Option<Crash>,
    /// The outputs (Real, Integer, Boolean), the values worth fetching with a step.
    outputs: HashSet<(ValueType, u32)>,
    /// The outputs read since the last step: fetched with the next one.
    wanted: Wanted,
    /// The values fetched with the last step, valid until the next call other than a get
    /// or a set of an input they depend on.
    cache: Option<Cache>,
    /// For each input (type, value reference): the outputs that depend on it directly.
    dependents: HashMap<(ValueType, u32), Vec<(ValueType, u32)>>,
    /// A [`Reply::Outputs`] received during the current call.
    fetched: Option<Reply>,
    /// In step mode a set is sent without waiting for its answer ([`IsolatedSlave::set`]).
    step_mode: bool,
    /// Sets sent whose answers are still to be read (before the next call's).
    pending: usize,
    /// Kills the host when a call takes longer than the host command's `call_timeout`.
    watchdog: Option<Watchdog>,
    // Last: removed only after Drop has reaped the host.
    unpacked: Arc<UnpackedFmu>,
}

impl std::fmt::Debug for IsolatedSlave {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("IsolatedSlave")
            .field("name", &self.name)
            .field("fmu", &self.fmu)
            .field("host", &self.child.id())
            .field("time", &self.time)
            .finish_non_exhaustive()
    }
}

impl IsolatedSlave {
    /// Starts `host`, has it load `unpacked` and instantiate it as `name`.
    pub fn start(
        unpacked: Arc<UnpackedFmu>,
        name: &str,
        options: InstantiateOptions,
        host: &HostCommand,
    ) -> Result<IsolatedSlave> {
        let host_error = |message: String| Error::Host {
            instance: name.to_owned(),
            message,
        };
        let mut child = Command::new(&host.program)
            .args(&host.args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            // Its own process group: a Ctrl-C at the terminal reaches the master only,
            // which finishes the row and then ends the hosts by closing their pipes.
            .process_group(0)
            .spawn()
            .map_err(|e| {
                host_error(format!(
                    "cannot start the host process {}: {e}",
                    host.program.display()
                ))
            })?;
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            let _ = child.kill();
            let _ = child.wait();
            return Err(host_error("the host process has no pipes".into()));
        };
        let watchdog = match host.call_timeout {
            None => None,
            Some(limit) => match Watchdog::new(child.id(), limit) {
                Ok(w) => Some(w),
                Err(e) => {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Err(host_error(format!("cannot start its watchdog thread: {e}")));
                }
            },
        };
        let variables = unpacked.variables();
        let outputs = variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.value_type != ValueType::String)
            .map(|v| (v.value_type, v.value_reference))
            .collect();
        let mut dependents: HashMap<(ValueType, u32), Vec<(ValueType, u32)>> = variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| ((v.value_type, v.value_reference), Vec::new()))
            .collect();
        for output in variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
        {
            for input in &output.feedthrough {
                if let Some(i) = variables
                    .iter()
                    .find(|v| v.causality == Causality::Input && &v.name == input)
                {
                    if let Some(list) = dependents.get_mut(&(i.value_type, i.value_reference)) {
                        list.push((output.value_type, output.value_reference));
                    }
                }
            }
        }
        let mut slave = IsolatedSlave {
            name: name.to_owned(),
            fmu: unpacked.file_name(),
            variables: unpacked.variables().to_vec(),
            child,
            pipes: Some(Pipes {
                to_host: BufWriter::new(stdin),
                from_host: BufReader::new(stdout),
            }),
            sink: LogSink::new(options.echo_log),
            time: None,
            crash: None,
            outputs,
            wanted: Wanted::default(),
            cache: None,
            dependents,
            fetched: None,
            step_mode: false,
            pending: 0,
            watchdog,
            unpacked,
        };
        slave.hello()?;
        let open = slave.unpacked.options();
        let request = Request::Open {
            fmu: slave.unpacked.path().as_os_str().as_bytes().to_vec(),
            dir: slave.unpacked.dir().as_os_str().as_bytes().to_vec(),
            lenient: open.lenient,
            max_text_size: open.limits.max_text_size,
        };
        slave.call_done(&request)?;
        slave.call_done(&Request::Instantiate {
            name: name.to_owned(),
            visible: options.visible,
            logging_on: options.logging_on,
        })?;
        Ok(slave)
    }

    /// The process id of the host.
    pub fn host_id(&self) -> u32 {
        self.child.id()
    }

    /// What the FMU logged (the most recent messages), as received from the host.
    pub fn log(&self) -> Vec<crate::import::LogMessage> {
        self.sink.messages()
    }

    /// The host's first frame: the protocol's magic and version.
    fn hello(&mut self) -> Result<()> {
        let mark = self.sink.mark();
        let Some(pipes) = self.pipes.as_mut() else {
            return Err(self.crashed());
        };
        if let Some(w) = &self.watchdog {
            w.begin();
        }
        let greeting = Reply::read(&mut pipes.from_host);
        if let Some(w) = &self.watchdog {
            w.end();
        }
        match greeting {
            Ok(Reply::Hello { magic, version }) if magic == MAGIC && version == VERSION => Ok(()),
            Ok(Reply::Hello { magic, version }) if magic == MAGIC => Err(self.broken(
                "its startup",
                format!("the host speaks protocol version {version}, this master {VERSION}"),
                mark,
            )),
            Ok(other) => Err(self.broken(
                "its startup",
                format!("the host did not open with the protocol's greeting (got {other:?})"),
                mark,
            )),
            Err(e) => Err(self.lost("its startup", e, mark)),
        }
    }

    /// Sends `request` and returns its answer, the FMU's log messages passed to the sink
    /// on the way. A failure of the FMU is its error as in-process; a dead or confused
    /// host is [`Error::Crashed`].
    fn call(&mut self, request: &Request) -> Result<Reply> {
        if self.crash.is_some() {
            return Err(self.crashed());
        }
        self.forget_for(request);
        let mark = self.sink.mark();
        let Some(pipes) = self.pipes.as_mut() else {
            return Err(self.crashed());
        };
        let mut failed_set = None;
        if let Some(w) = &self.watchdog {
            w.begin();
        }
        let answer = request.write(&mut pipes.to_host).and_then(|()| {
            loop {
                match Reply::read(&mut pipes.from_host)? {
                    Reply::Log(message) => self.sink.push(message),
                    outputs @ Reply::Outputs { .. } => self.fetched = Some(outputs),
                    // The answers of the sets sent before, in order: the first failure is
                    // the error of this call.
                    reply if self.pending > 0 => {
                        self.pending -= 1;
                        if let Reply::Failed(error) = reply {
                            failed_set.get_or_insert(error);
                        }
                    }
                    reply => break Ok(reply),
                }
            }
        });
        if let Some(w) = &self.watchdog {
            w.end();
        }
        let time = match request {
            Request::DoStep { t, .. } => Some(*t),
            _ => self.time,
        };
        match answer {
            Ok(_) if failed_set.is_some() => {
                Err(failed_set.map_or_else(|| self.crashed(), |e| e.into_error(&self.name)))
            }
            Ok(Reply::Failed(error)) => Err(error.into_error(&self.name)),
            Ok(reply) => Ok(reply),
            Err(e) => {
                // The time of the crash is the step's start, where the FMU was.
                self.time = time;
                Err(self.lost(request.function(), e, mark))
            }
        }
    }

    /// A set: in step mode sent without waiting for its answer (read with the next
    /// call's), else a call answered by `Done`.
    fn set(&mut self, request: &Request) -> Result<()> {
        if !self.step_mode {
            return self.call_done(request);
        }
        if self.crash.is_some() {
            return Err(self.crashed());
        }
        self.forget_for(request);
        let mark = self.sink.mark();
        let Some(pipes) = self.pipes.as_mut() else {
            return Err(self.crashed());
        };
        match request.write(&mut pipes.to_host) {
            Ok(()) => {
                self.pending += 1;
                Ok(())
            }
            Err(e) => Err(self.lost(request.function(), e, mark)),
        }
    }

    /// Drops the fetched values `request` may change: none for a get, those that depend
    /// on what a set sets, all for anything else.
    fn forget_for(&mut self, request: &Request) {
        match request {
            Request::GetReal(_)
            | Request::GetInteger(_)
            | Request::GetBoolean(_)
            | Request::GetString(_) => {}
            Request::SetReal(vrs, _) => self.invalidate(ValueType::Real, vrs),
            Request::SetInteger(vrs, _) => self.invalidate(ValueType::Integer, vrs),
            Request::SetBoolean(vrs, _) => self.invalidate(ValueType::Boolean, vrs),
            Request::SetString(vrs, _) => self.invalidate(ValueType::String, vrs),
            _ => self.cache = None,
        }
    }

    /// After a set of `vrs` of type `ty`: the fetched outputs that depend on them go, as
    /// the FMU declares direct feedthrough (`<ModelStructure><Outputs>`, all inputs when
    /// it declares none); a set of anything but an input drops every fetched value.
    fn invalidate(&mut self, ty: ValueType, vrs: &[u32]) {
        let Some(cache) = self.cache.as_mut() else {
            return;
        };
        for vr in vrs {
            let Some(dependents) = self.dependents.get(&(ty, *vr)) else {
                self.cache = None;
                return;
            };
            for (out_ty, out_vr) in dependents {
                match out_ty {
                    ValueType::Real => {
                        cache.reals.remove(out_vr);
                    }
                    ValueType::Integer => {
                        cache.integers.remove(out_vr);
                    }
                    ValueType::Boolean => {
                        cache.booleans.remove(out_vr);
                    }
                    ValueType::String => {}
                }
            }
        }
    }

    /// A call answered by `Done`.
    fn call_done(&mut self, request: &Request) -> Result<()> {
        match self.call(request)? {
            Reply::Done => Ok(()),
            other => Err(self.unexpected(request, &other)),
        }
    }

    fn unexpected(&mut self, request: &Request, reply: &Reply) -> Error {
        let mark = self.sink.mark();
        self.broken(
            request.function(),
            format!("the host answered {} with {reply:?}", request.function()),
            mark,
        )
    }

    /// The pipe broke or a frame could not be read: a host that is gone is reaped (within
    /// [`REAP_WITHIN`], else killed), one that sent nonsense is killed.
    fn lost(&mut self, function: &str, error: FrameError, mark: u64) -> Error {
        match error {
            FrameError::Io(_) => {
                self.pipes = None;
                let mut exit = self.reap(REAP_WITHIN);
                if let Some(w) = self.watchdog.as_ref().filter(|w| w.fired()) {
                    exit = format!(
                        "it did not return within the call timeout of {} s, so its host process was {exit}",
                        w.limit().as_secs_f64()
                    );
                }
                self.record(function, exit, mark)
            }
            FrameError::Malformed(why) => self.broken(function, why, mark),
        }
    }

    /// The host broke the protocol: killed, and reported with why.
    fn broken(&mut self, function: &str, why: String, mark: u64) -> Error {
        self.pipes = None;
        let _ = self.child.kill();
        let exit = match self.child.wait() {
            Ok(status) => describe_exit(status),
            Err(e) => format!("could not be reaped: {e}"),
        };
        self.record(
            function,
            format!("its host process broke the protocol ({why}) and was then {exit}"),
            mark,
        )
    }

    fn record(&mut self, function: &str, exit: String, mark: u64) -> Error {
        self.crash = Some(Crash {
            instance: self.name.clone(),
            fmu: self.fmu.clone(),
            time: self.time,
            function: function.to_owned(),
            exit,
            log: FmuLog(self.sink.since(mark)),
        });
        self.crashed()
    }

    /// The error of the recorded crash (the last words of the FMU included).
    fn crashed(&self) -> Error {
        let crash = self.crash.clone().unwrap_or_else(|| Crash {
            instance: self.name.clone(),
            fmu: self.fmu.clone(),
            time: self.time,
            function: "a call".into(),
            exit: "its host process is gone".into(),
            log: FmuLog::default(),
        });
        Error::Crashed(Box::new(crash))
    }

    /// Waits for the host to end, killing it after `within`; how it ended.
    fn reap(&mut self, within: Duration) -> String {
        let deadline = Instant::now() + within;
        loop {
            match self.child.try_wait() {
                Ok(Some(status)) => return describe_exit(status),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(5));
                }
                Ok(None) => {
                    let _ = self.child.kill();
                    return match self.child.wait() {
                        Ok(status) => format!(
                            "closed its pipe but did not exit, so it was {}",
                            describe_exit(status)
                        ),
                        Err(e) => format!("could not be reaped: {e}"),
                    };
                }
                Err(e) => return format!("could not be reaped: {e}"),
            }
        }
    }

    fn check_len(&self, function: &str, expected: usize, got: usize) -> Result<()> {
        if expected == got {
            Ok(())
        } else {
            Err(Error::Usage {
                instance: self.name.clone(),
                why: format!("{function}: {expected} value references but {got} values"),
            })
        }
    }

    /// The values of a get, as many as asked for.
    fn values<T>(
        &mut self,
        request: &Request,
        n: usize,
        pick: impl FnOnce(Reply) -> std::result::Result<Vec<T>, Reply>,
    ) -> Result<Vec<T>> {
        let reply = self.call(request)?;
        match pick(reply) {
            Ok(values) if values.len() == n => Ok(values),
            Ok(values) => {
                let mark = self.sink.mark();
                Err(self.broken(
                    request.function(),
                    format!("{} values for {n} value references", values.len()),
                    mark,
                ))
            }
            Err(other) => Err(self.unexpected(request, &other)),
        }
    }
}

impl Drop for IsolatedSlave {
    /// Closes the host's stdin: it terminates and frees the instance and exits; it is
    /// killed if it takes longer than `END_WITHIN`. Then the unpacked folder goes.
    fn drop(&mut self) {
        self.pipes = None;
        let _ = self.reap(END_WITHIN);
    }
}

impl Slave for IsolatedSlave {
    fn name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[VariableInfo] {
        &self.variables
    }
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        self.call_done(&Request::SetupExperiment { start, stop })?;
        self.time = Some(start);
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<()> {
        self.call_done(&Request::EnterInitializationMode)
    }
    fn exit_initialization_mode(&mut self) -> Result<()> {
        self.call_done(&Request::ExitInitializationMode)?;
        self.step_mode = true;
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome> {
        let request = Request::DoStep {
            t,
            h,
            then_get: self.wanted.take(),
        };
        self.fetched = None;
        match self.call(&request)? {
            Reply::Step(outcome) => {
                if outcome == StepOutcome::Completed {
                    self.time = Some(t + h);
                    if let (
                        Request::DoStep { then_get, .. },
                        Some(Reply::Outputs {
                            reals,
                            integers,
                            booleans,
                        }),
                    ) = (&request, self.fetched.take())
                    {
                        if reals.len() == then_get.reals.len()
                            && integers.len() == then_get.integers.len()
                            && booleans.len() == then_get.booleans.len()
                        {
                            self.cache = Some(Cache {
                                reals: then_get.reals.iter().copied().zip(reals).collect(),
                                integers: then_get.integers.iter().copied().zip(integers).collect(),
                                booleans: then_get.booleans.iter().copied().zip(booleans).collect(),
                            });
                        }
                    }
                }
                Ok(outcome)
            }
            other => Err(self.unexpected(&request, &other)),
        }
    }
    fn terminate(&mut self) -> Result<()> {
        self.step_mode = false;
        self.call_done(&Request::Terminate)
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        self.check_len("fmi2GetReal", vrs.len(), out.len())?;
        self.wanted.add(&self.outputs, ValueType::Real, vrs);
        if self
            .cache
            .as_ref()
            .is_some_and(|c| cached(&c.reals, vrs, out))
        {
            return Ok(());
        }
        let request = Request::GetReal(vrs.to_vec());
        let values = self.values(&request, vrs.len(), |r| match r {
            Reply::Reals(v) => Ok(v),
            other => Err(other),
        })?;
        out.copy_from_slice(&values);
        Ok(())
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        self.check_len("fmi2SetReal", vrs.len(), values.len())?;
        self.set(&Request::SetReal(vrs.to_vec(), values.to_vec()))
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<()> {
        self.check_len("fmi2GetInteger", vrs.len(), out.len())?;
        self.wanted.add(&self.outputs, ValueType::Integer, vrs);
        if self
            .cache
            .as_ref()
            .is_some_and(|c| cached(&c.integers, vrs, out))
        {
            return Ok(());
        }
        let request = Request::GetInteger(vrs.to_vec());
        let values = self.values(&request, vrs.len(), |r| match r {
            Reply::Integers(v) => Ok(v),
            other => Err(other),
        })?;
        out.copy_from_slice(&values);
        Ok(())
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        self.check_len("fmi2SetInteger", vrs.len(), values.len())?;
        self.set(&Request::SetInteger(vrs.to_vec(), values.to_vec()))
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<()> {
        self.check_len("fmi2GetBoolean", vrs.len(), out.len())?;
        self.wanted.add(&self.outputs, ValueType::Boolean, vrs);
        if self
            .cache
            .as_ref()
            .is_some_and(|c| cached(&c.booleans, vrs, out))
        {
            return Ok(());
        }
        let request = Request::GetBoolean(vrs.to_vec());
        let values = self.values(&request, vrs.len(), |r| match r {
            Reply::Booleans(v) => Ok(v),
            other => Err(other),
        })?;
        out.copy_from_slice(&values);
        Ok(())
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()> {
        self.check_len("fmi2SetBoolean", vrs.len(), values.len())?;
        self.set(&Request::SetBoolean(vrs.to_vec(), values.to_vec()))
    }
    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        let request = Request::GetString(vrs.to_vec());
        self.values(&request, vrs.len(), |r| match r {
            Reply::Strings(v) => Ok(v),
            other => Err(other),
        })
    }
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<()> {
        self.check_len("fmi2SetString", vrs.len(), values.len())?;
        let values = values.iter().map(|s| (*s).to_owned()).collect();
        self.set(&Request::SetString(vrs.to_vec(), values))
    }
}
