"""Type stubs of the native extension module ``vesselsim._native``."""

from typing import Any, Optional, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "Fleet",
    "ParameterError",
    "ScenarioError",
    "VesselsimError",
    "__version__",
    "_fleet_from_bytes",
    "bench",
    "blendermann_coefficients",
    "catalogue_json",
    "check_disturbance",
    "cli_main",
    "demo_scenario",
    "describe",
    "dnv_period_ratios",
    "fetch_limited_jonswap_spectrum",
    "fetch_limited_sea_state",
    "froude_krylov_box",
    "gust_spectrum",
    "isherwood_coefficients",
    "jonswap_moment",
    "jonswap_spectrum",
    "modified_pm_spectrum",
    "pierson_moskowitz_spectrum",
    "read_mcap",
    "clopper_pearson",
    "run_scenario_file",
    "run_scenario_text",
    "scenario_json_to_toml",
    "scenario_rows",
    "ses_head_sea",
    "identify_nomoto",
    "run_trial",
    "torsethaugen_spectrum",
    "vessels",
    "wave_filter",
    "wave_filter_lambda",
    "wave_number",
]
__version__: str

class VesselsimError(Exception): ...
class ScenarioError(VesselsimError, ValueError): ...
class ParameterError(VesselsimError, ValueError): ...

@final
class Fleet:
    def __new__(
        cls,
        vessel: str,
        n: int,
        dt: float = 0.1,
        integrator: str = "rk4",
        seed: int = 0,
        params: Optional[dict[str, Any]] = None,
        threads: Optional[int] = None,
    ) -> Fleet: ...
    @property
    def vessel(self) -> str: ...
    @property
    def n(self) -> int: ...
    def __len__(self) -> int: ...
    @property
    def nx(self) -> int: ...
    @property
    def nu_dim(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def integrator(self) -> str: ...
    @property
    def t(self) -> float: ...
    @property
    def state_names(self) -> list[str]: ...
    @property
    def input_names(self) -> list[str]: ...
    def describe(self) -> dict[str, Any]: ...
    @property
    def state(self) -> npt.NDArray[np.float64]: ...
    def set_state(self, x: npt.NDArray[np.float64]) -> None: ...
    @property
    def inputs(self) -> npt.NDArray[np.float64]: ...
    @property
    def params(self) -> dict[str, npt.NDArray[np.float64]]: ...
    @property
    def eta(self) -> npt.NDArray[np.float64]: ...
    @property
    def nu(self) -> npt.NDArray[np.float64]: ...
    @property
    def diverged(self) -> npt.NDArray[np.bool_]: ...
    @property
    def divergence(self) -> list[Optional[tuple[float, str]]]: ...
    def step(self, u: Optional[npt.NDArray[np.float64]] = None, steps: int = 1) -> None: ...
    def set_controller(self, kind: str, index: Optional[int] = None, **params: Any) -> None: ...
    def remove_controller(self, index: Optional[int] = None) -> None: ...
    def add_disturbance(self, kind: str, index: Optional[int] = None, **params: Any) -> None: ...
    def clear_disturbances(self, index: Optional[int] = None) -> None: ...
    def to_bytes(self) -> bytes: ...
    def __reduce__(self) -> tuple[Any, tuple[bytes]]: ...
    def __copy__(self) -> "Fleet": ...
    def __deepcopy__(self, _memo: Any) -> "Fleet": ...

def _fleet_from_bytes(data: bytes) -> Fleet: ...

def vessels() -> list[str]: ...
def describe(name: str, params: Optional[dict[str, Any]] = None) -> dict[str, Any]: ...
def catalogue_json() -> str: ...
def read_mcap(path: str, topics: Optional[list[str]] = None) -> dict[str, dict[str, npt.NDArray[np.float64]]]: ...
def run_scenario_file(
    path: str,
    out: Optional[str] = None,
    overwrite: bool = False,
    threads: Optional[int] = None,
    seed: Optional[int] = None,
    results: Optional[str] = None,
    only: Optional[list[int]] = None,
    shard: Optional[tuple[int, int]] = None,
    record: bool = True,
) -> dict[str, Any]: ...
def run_scenario_text(
    text: str,
    origin: str = "<dict>",
    out: Optional[str] = None,
    overwrite: bool = False,
    threads: Optional[int] = None,
    seed: Optional[int] = None,
    results: Optional[str] = None,
    only: Optional[list[int]] = None,
    shard: Optional[tuple[int, int]] = None,
    record: bool = True,
) -> dict[str, Any]: ...
def scenario_json_to_toml(json: str) -> str: ...
def scenario_rows(text: str, origin: str = "<dict>") -> int: ...
def clopper_pearson(k: int, n: int, level: float) -> tuple[float, float]: ...
def demo_scenario() -> str: ...
def cli_main(argv: list[str]) -> int: ...
def bench(
    vessel: str = "mariner",
    vessels: int = 10000,
    steps: int = 1000,
    threads: Optional[int] = None,
    integrator: str = "rk4",
    dt: float = 0.1,
) -> str: ...
def pierson_moskowitz_spectrum(omega: npt.NDArray[np.float64], wind_speed: float) -> npt.NDArray[np.float64]: ...
def modified_pm_spectrum(
    omega: npt.NDArray[np.float64],
    hs: float,
    tp: Optional[float] = None,
    t1: Optional[float] = None,
    tz: Optional[float] = None,
    ittc_rounded: bool = False,
) -> npt.NDArray[np.float64]: ...
def jonswap_spectrum(
    omega: npt.NDArray[np.float64], hs: float, tp: float, gamma: Optional[float] = None, normalisation: str = "exact"
) -> npt.NDArray[np.float64]: ...
def jonswap_moment(hs: float, tp: float, gamma: float, n: int) -> float: ...
def torsethaugen_spectrum(
    omega: npt.NDArray[np.float64], hs: float, tp: float, variant: str = "1996", exact: bool = False
) -> npt.NDArray[np.float64]: ...
def wave_number(omega: npt.NDArray[np.float64], depth: Optional[float] = None) -> npt.NDArray[np.float64]: ...
def check_disturbance(kind: str, params: Optional[dict[str, Any]] = None) -> None: ...
def fetch_limited_jonswap_spectrum(
    omega: npt.NDArray[np.float64], u10: float, fetch: float
) -> npt.NDArray[np.float64]: ...
def fetch_limited_sea_state(u10: float, fetch: float) -> tuple[float, float]: ...
def dnv_period_ratios(gamma: float) -> tuple[float, float]: ...
def isherwood_coefficients(
    gamma_rw: npt.NDArray[np.float64],
    loa: float,
    beam: float,
    a_lateral: float,
    a_transverse: float,
    a_superstructure: float,
    perimeter: float,
    centroid: float,
    masts: float,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def blendermann_coefficients(
    gamma_rw: npt.NDArray[np.float64],
    ship_type: str,
    a_frontal: float,
    a_lateral: float,
    loa: float,
    s_l: float,
    s_h: float,
) -> tuple[
    npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]
]: ...
def gust_spectrum(
    f: npt.NDArray[np.float64], u10: float, kind: str, kappa: float = 0.0026, z: float = 10.0
) -> npt.NDArray[np.float64]: ...
def froude_krylov_box(
    k: npt.NDArray[np.float64],
    chi: float,
    length: float,
    beam: float,
    draft: float,
    depth: Optional[float] = None,
    rho: float = 1025.0,
    g: float = 9.81,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def wave_filter(
    omega0: float, s_max: float, lam: float, h: float, scaling: str = "fossen", m0: Optional[float] = None
) -> dict[str, Any]: ...
def wave_filter_lambda(hs: float, tp: float, gamma: float) -> float: ...
def ses_head_sea(hs: float, tp: float, gamma: float, seed: int) -> dict[str, npt.NDArray[np.float64]]: ...
def run_trial(
    kind: str,
    vessel: str = "mariner",
    rudder_deg: Optional[float] = None,
    switch_deg: Optional[float] = None,
    duration: Optional[float] = None,
    dt: float = 0.1,
    integrator: str = "rk4",
    params: Optional[dict[str, Any]] = None,
    initial: Optional[dict[str, float]] = None,
    inputs: Optional[dict[str, float]] = None,
    length: Optional[float] = None,
    shaft: Optional[float] = None,
    u_stop: Optional[float] = None,
    release_time: Optional[float] = None,
    release_rudder_deg: Optional[float] = None,
    angles_deg: Optional[list[float]] = None,
    hold: Optional[float] = None,
) -> tuple[str, Optional[dict[str, npt.NDArray[np.float64]]]]: ...
def identify_nomoto(
    t: npt.NDArray[np.float64],
    r: npt.NDArray[np.float64],
    delta: npt.NDArray[np.float64],
    method: str = "discrete",
    start: tuple[float, float] = ...,
) -> tuple[float, float, float, Optional[list[float]]]: ...
