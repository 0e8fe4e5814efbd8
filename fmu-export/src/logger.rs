//! The logging handle the hooks and the layer use, and the category filter that
//! `fmi2Instantiate(loggingOn)` and `fmi2SetDebugLogging` control.

use std::ffi::CString;

use crate::abi::{Fmi2CallbackLogger, Fmi2ComponentEnvironment, Status};

/// Categories every FMU declares (the names fmpy and the Reference FMUs use).
pub const STANDARD_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Log events and step information"),
    ("logStatusWarning", "Log messages with status fmi2Warning"),
    ("logStatusDiscard", "Log messages with status fmi2Discard"),
    ("logStatusError", "Log messages with status fmi2Error"),
    ("logStatusFatal", "Log messages with status fmi2Fatal"),
    ("logAll", "Log everything"),
];

/// Sends messages to the importer's logger callback.
///
/// Filter: messages with status Discard, Error or Fatal always go out (an importer needs the
/// reason for such a return); others only when their category, or `logAll`, is enabled.
#[derive(Debug)]
pub struct Logger {
    callback: Option<Fmi2CallbackLogger>,
    env: Fmi2ComponentEnvironment,
    instance_name: CString,
    /// Every declared category with its on/off switch.
    categories: Vec<(&'static str, bool)>,
}

impl Logger {
    /// A logger for one instance; `logging_on` switches all categories.
    pub(crate) fn new(
        callback: Option<Fmi2CallbackLogger>,
        env: Fmi2ComponentEnvironment,
        instance_name: &str,
        declared: impl IntoIterator<Item = &'static str>,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            env,
            instance_name: to_c_string(instance_name),
            categories: declared.into_iter().map(|c| (c, logging_on)).collect(),
        }
    }

    pub fn info(&self, category: &str, message: &str) {
        self.log(Status::Ok, category, message);
    }

    pub fn warning(&self, category: &str, message: &str) {
        self.log(Status::Warning, category, message);
    }

    pub fn error(&self, category: &str, message: &str) {
        self.log(Status::Error, category, message);
    }

    /// Logs with an explicit status, if the filter lets it through.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        if !self.passes(status, category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let category = to_c_string(category);
        // The message is a printf format string on the C side.
        let message = to_c_string(&message.replace('%', "%%"));
        // SAFETY: the importer guaranteed at fmi2Instantiate that the callback and env stay
        // valid for the instance's life; all strings are NUL-terminated and outlive the call.
        unsafe {
            callback(
                self.env,
                self.instance_name.as_ptr(),
                status.into(),
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    }

    /// Whether a message of that status and category would be sent.
    pub fn passes(&self, status: Status, category: &str) -> bool {
        status >= Status::Discard || self.enabled(category) || self.enabled("logAll")
    }

    fn enabled(&self, category: &str) -> bool {
        self.categories.iter().any(|(c, on)| *on && *c == category)
    }

    /// `fmi2SetDebugLogging`: with no categories, `on` applies to all; otherwise to the
    /// listed ones, which must all be declared (nothing changes if one is not).
    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[String],
    ) -> Result<(), String> {
        if let Some(unknown) = categories
            .iter()
            .find(|c| !self.categories.iter().any(|(d, _)| d == c))
        {
            let declared: Vec<&str> = self.categories.iter().map(|(c, _)| *c).collect();
            return Err(format!(
                "unknown log category \"{unknown}\"; declared are {}",
                declared.join(", ")
            ));
        }
        for (name, flag) in &mut self.categories {
            if categories.is_empty() || categories.iter().any(|c| c == name) {
                *flag = on;
            }
        }
        Ok(())
    }
}

/// A C string; an interior NUL (never meaningful in a message) is shown as `\0`.
fn to_c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}
