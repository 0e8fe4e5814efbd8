"""The exceptions of pgnn_fmu: one class per kind of error the user can act on, each
carrying the message the ``pgnn`` command prints for it."""


class PgnnError(Exception):
    """Base class of every error pgnn_fmu raises (other than KeyboardInterrupt)."""


class InputFileError(PgnnError):
    """A data file, model file, SSP, CSV or data frame that cannot be used: missing,
    unreadable, malformed, refused by the archive policy, or data too poor to fit."""


class FmuError(PgnnError):
    """An FMU that cannot be opened, loaded, instantiated or run (a bad archive or
    modelDescription, no linux64 binary, an FMI call that returned an error), or a plant
    FMU that does not fit the loop (no force input or position output)."""


class DivergedError(PgnnError):
    """The closed loop diverged (the tracking error left ten strokes of the reference), or
    training ended with a non-finite loss."""


class FmuCrashedError(PgnnError):
    """An FMU run with ``isolate=True`` crashed (a signal, an exit) or was killed by the
    call timeout; the message names the FMU, the time, the FMI function and the signal."""


class SettingError(PgnnError, ValueError):
    """A setting out of range, unknown or inconsistent (a kind, a trajectory, a variable
    name, a feedback gain, an experiment's times)."""


__all__ = [
    "PgnnError",
    "InputFileError",
    "FmuError",
    "DivergedError",
    "FmuCrashedError",
    "SettingError",
]
