# Type stubs of the Python module `asvnav` (bindings/asvnav_py.cpp; docs/library.md, "Python"),
# installed beside it. tests/python/test_stubs.py checks them against the module's own
# signatures: every name, every parameter and every default.
import os
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, "os.PathLike[str]"]
FloatArray = npt.ArrayLike
IntArray = npt.ArrayLike

class Error(RuntimeError): ...
class ConfigError(Error, ValueError): ...
class UsageError(Error, ValueError): ...
class FileError(Error, OSError): ...
class DomainError(Error, ValueError): ...

# ---- the simulator ----

def simulate(
    scenario: Union[PathLike, Dict[str, Any]],
    vessel: Optional[PathLike] = None,
    seed: Optional[int] = None,
    output_rate_hz: float = 200.0,
    raw: bool = False,
    stim300: Optional[PathLike] = None,
    gnss: Optional[PathLike] = None,
    recording: Optional[PathLike] = None,
) -> Dict[str, Any]: ...

# ---- the decoders ----

def decode_stim300(
    data: bytes,
    datagram: int = 147,
    gyro: str = "rate",
    acc_range: int = 10,
    chunk_t_ns: Optional[IntArray] = None,
    chunk_offset: Optional[IntArray] = None,
) -> Dict[str, Any]: ...
def decode_nmea(
    data: bytes,
    max_line: int = 120,
    chunk_t_ns: Optional[IntArray] = None,
    chunk_offset: Optional[IntArray] = None,
) -> Dict[str, Any]: ...
def parse_nmea(line: str, max_line: int = 120) -> Dict[str, Any]: ...

# ---- the estimators ----

class _Estimator:
    def __init__(
        self,
        config: Optional[PathLike] = None,
        stim300: Optional[PathLike] = None,
        gnss: Optional[PathLike] = None,
        vessel: Optional[PathLike] = None,
    ) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def initialised(self) -> bool: ...
    @property
    def mode(self) -> str: ...
    @property
    def time_ns(self) -> int: ...
    def process_imu(self, t_ns: int, gyro: FloatArray, accel: FloatArray) -> str: ...
    def process_inclinometer(self, t_ns: int, roll_rad: float, pitch_rad: float) -> str: ...
    def process_gnss(
        self,
        t_ns: int,
        quality: str = "rtk_fixed",
        p_n: Optional[FloatArray] = None,
        heading_rad: Optional[float] = None,
        v_n: Optional[FloatArray] = None,
        sigma_north_m: float = ...,
        sigma_east_m: float = ...,
        sigma_down_m: float = ...,
        sigma_heading_rad: float = ...,
        sigma_velocity_m_s: float = ...,
    ) -> str: ...
    def process_thruster(self, t_ns: int, f_N: float, alpha_rad: float) -> str: ...
    def estimate(self) -> Dict[str, Any]: ...
    def counters(self) -> Dict[str, Any]: ...
    def P(self) -> npt.NDArray[np.float64]: ...

class Ins(_Estimator):
    def state(self) -> Dict[str, Any]: ...

class Ekf(_Estimator):
    def state(self) -> npt.NDArray[np.float64]: ...

def recording_measurements(
    recording: PathLike,
    stim300: Optional[PathLike] = None,
    gnss: Optional[PathLike] = None,
    vessel: Optional[PathLike] = None,
) -> Dict[str, Any]: ...
def filter_recording(
    recording: PathLike,
    estimator: str = "ins",
    config: Optional[PathLike] = None,
    vessel: Optional[PathLike] = None,
    stim300: Optional[PathLike] = None,
    gnss: Optional[PathLike] = None,
) -> Dict[str, Any]: ...

# ---- Allan deviation and whiteness ----

def allan_deviation(
    y: FloatArray,
    tau0_s: float = 1.0,
    spacing: str = "octave",
    factors: Optional[List[int]] = None,
    confidence: float = 0.6826894921370859,
    alpha: Optional[int] = None,
    phase: bool = False,
) -> Dict[str, Any]: ...
def autocorrelation(x: FloatArray, max_lag: int) -> npt.NDArray[np.float64]: ...
def whiteness(
    x: FloatArray, lags: Sequence[int] = (10, 20), acf_lags: int = 20
) -> Dict[str, Any]: ...
def block_average(x: FloatArray, factor: int) -> npt.NDArray[np.float64]: ...
def decimate(x: FloatArray, factor: int) -> npt.NDArray[np.float64]: ...

# ---- the Monte Carlo study ----

def montecarlo(
    scenario: PathLike,
    runs: int = 200,
    seed: Optional[int] = None,
    threads: int = 0,
    config: Optional[PathLike] = None,
    filter: Optional[PathLike] = None,
    vessel: Optional[PathLike] = None,
    stim300: Optional[PathLike] = None,
    gnss: Optional[PathLike] = None,
    estimators: List[str] = [],
) -> Dict[str, Any]: ...
