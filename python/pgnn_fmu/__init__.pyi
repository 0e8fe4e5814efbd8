import os
from typing import Any, Callable, Dict, Iterable, Mapping, Optional, Sequence, Union

import numpy as np
import pandas as pd

from ._errors import (
    DivergedError as DivergedError,
    FmuCrashedError as FmuCrashedError,
    FmuError as FmuError,
    InputFileError as InputFileError,
    PgnnError as PgnnError,
    SettingError as SettingError,
)

__version__: str
__all__: list[str]

PathLike = Union[str, os.PathLike[str]]
Progress = Union[None, bool, Callable[[str, int, int], Any]]
Data = Union[pd.DataFrame, Mapping[str, Sequence[float]], PathLike]

def default_fmu_dir() -> str: ...
def identify(
    plant: Optional[PathLike] = None,
    *,
    input: Optional[str] = None,
    output: Optional[str] = None,
    mass: Optional[float] = None,
    fb_gain: Optional[float] = None,
    fb_bandwidth: Optional[float] = None,
    ts: float = 1e-4,
    seed: int = 0,
    cycles: Optional[int] = None,
    dither_std: Optional[float] = None,
    dither_hold: Optional[float] = None,
    trajectory: str = "nominal",
    distance: Optional[float] = None,
    max_velocity: Optional[float] = None,
    max_acceleration: Optional[float] = None,
    max_jerk: Optional[float] = None,
    controller: Optional[PathLike] = None,
    ripple_amplitude: Optional[float] = None,
    progress: Progress = None,
) -> pd.DataFrame: ...

class Model:
    kind: str
    description: str
    ts: Optional[float]
    network: Optional[Dict[str, Any]]
    parameters: Optional[np.ndarray]
    physics_layer: Optional[Dict[str, float]]
    certificate: Dict[str, Any]
    training: Optional[Dict[str, Any]]
    restarts: Optional[Dict[str, Any]]
    def __init__(self, text: str, restarts: Optional[Dict[str, Any]] = None) -> None: ...
    def to_json(self) -> str: ...
    def save(self, path: PathLike) -> None: ...
    @classmethod
    def load(cls, path: PathLike) -> Model: ...
    def predict(self, reference: Sequence[float] | np.ndarray) -> np.ndarray: ...
    def export(
        self,
        path: PathLike,
        *,
        mass: Optional[float] = None,
        fb_gain: Optional[float] = None,
        fb_bandwidth: Optional[float] = None,
        controller: Optional[PathLike] = None,
    ) -> str: ...

def train(
    data: Data,
    *,
    kind: str = "pgnn2",
    neurons: int = 2,
    activation: str = "tanh",
    restarts: int = 5,
    seed: int = 0,
    certify: bool = False,
    threads: Optional[int] = None,
    prefilter: Union[str, float] = "auto",
    progress: Progress = None,
) -> Model: ...
def evaluate(
    plant: PathLike,
    controller: PathLike,
    *,
    input: Optional[str] = None,
    output: Optional[str] = None,
    trajectories: Iterable[str] = ("nominal", "fast", "slow"),
    distance: Optional[float] = None,
    max_velocity: Optional[float] = None,
    max_acceleration: Optional[float] = None,
    max_jerk: Optional[float] = None,
    progress: Progress = None,
) -> Dict[str, Dict[str, Any]]: ...
def simulate(
    system: PathLike,
    *,
    stop_time: Optional[float] = None,
    step: Optional[float] = None,
    start_time: Optional[float] = None,
    set: Optional[Mapping[str, Any]] = None,
    record: Optional[Sequence[str]] = None,
    input: Optional[PathLike] = None,
    algorithm: str = "gauss-seidel",
    decimation: int = 1,
    isolate: bool = False,
    call_timeout: Optional[float] = None,
    progress: Progress = None,
) -> np.ndarray: ...
def reproduce(
    out: PathLike,
    *,
    quick: bool = True,
    restarts: Optional[int] = None,
    seed: int = 0,
    train_seed: int = 1,
    extended: bool = False,
    certify: bool = False,
    in_process: bool = False,
    fmu_dir: Optional[PathLike] = None,
    progress: Progress = None,
) -> Dict[str, Any]: ...
def study(
    plant: PathLike,
    out: PathLike,
    *,
    input: Optional[str] = None,
    output: Optional[str] = None,
    mass: Optional[float] = None,
    fb_gain: Optional[float] = None,
    fb_bandwidth: Optional[float] = None,
    quick: bool = True,
    restarts: Optional[int] = None,
    seed: int = 0,
    train_seed: int = 1,
    extended: bool = False,
    certify: bool = False,
    controller: Optional[PathLike] = None,
    progress: Progress = None,
) -> Dict[str, Any]: ...
