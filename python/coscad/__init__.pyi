# Type stubs of the coscad package (python/coscad/__init__.py); checked
# against the module by python/tests/test_stubs.py.
import os
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy
import numpy.typing

__version__: str
__all__ = ["InputError", "SolverError", "Simulation", "MonteCarlo", "simulate", "theory", "montecarlo",
           "sweep", "jump_speed", "sensitivity", "validate", "profile", "lift_error", "study", "compare", "plot", "keys",
           "data_dir"]

_PathLike = Union[str, os.PathLike[str]]
_Case = Union[str, os.PathLike[str], Mapping[str, Any], None]
_SetValue = Union[bool, int, float, str, numpy.generic, Sequence[Union[int, float, numpy.generic]],
                 numpy.typing.NDArray[Any]]
_Sets = Optional[Mapping[str, _SetValue]]
_Progress = Optional[Callable[[int, int], object]]
_Count = Union[int, numpy.integer[Any]]
_Number = Union[int, float, numpy.integer[Any], numpy.floating[Any]]

class InputError(ValueError):
    key: Optional[str]
    expected: Optional[str]
    got: Optional[str]

class SolverError(RuntimeError):
    time_s: Optional[float]
    cam_angle_deg: Optional[float]
    state: Optional[tuple[float, ...]]

class Simulation:
    json: dict[str, Any]
    trace: dict[str, numpy.typing.NDArray[Any]]
    criteria: dict[str, Any]
    solver: dict[str, Any]
    case: dict[str, Any]
    derived: Optional[dict[str, Any]]
    events: Optional[dict[str, Any]]
    flights: Optional[list[dict[str, Any]]]
    def __init__(self, document: dict[str, Any], trace: dict[str, numpy.typing.NDArray[Any]]) -> None: ...
    def trace_frame(self) -> Any: ...

class MonteCarlo:
    json: dict[str, Any]
    criteria: dict[str, Any]
    samples: dict[str, numpy.typing.NDArray[numpy.float64]]
    def __init__(self, document: dict[str, Any], samples: dict[str, numpy.typing.NDArray[numpy.float64]]) -> None: ...

def simulate(case: _Case = None, sets: _Sets = None) -> Simulation: ...
def theory(case: _Case = None, sets: _Sets = None) -> dict[str, Any]: ...
def montecarlo(case: _Case = None, sets: _Sets = None, samples: _Count = 200, seed: _Count = 1,
               threads: Optional[_Count] = None, progress: _Progress = None) -> MonteCarlo: ...
def sweep(key: str, values: Union[Sequence[_SetValue], numpy.typing.NDArray[Any]], case: _Case = None,
          sets: _Sets = None, samples: _Count = 0, seed: _Count = 1, threads: Optional[_Count] = None,
          progress: _Progress = None) -> dict[str, Any]: ...
def jump_speed(case: _Case = None, sets: _Sets = None, resolution_rpm: _Number = 1.0,
               progress: _Progress = None) -> dict[str, Any]: ...
def sensitivity(case: _Case = None, sets: _Sets = None, keys: Union[str, Sequence[str], None] = None,
                criteria: Union[str, Sequence[str], None] = None, jump_speed: bool = False, step: _Number = 1e-3,
                jump_step: _Number = 1e-2, keep_solver: bool = False, threads: Optional[_Count] = None,
                progress: _Progress = None) -> dict[str, Any]: ...
def validate(suites: Union[str, Sequence[str], None] = None, data: Optional[_PathLike] = None,
             progress: _Progress = None) -> dict[str, Any]: ...
def profile(case: _Case = None, sets: _Sets = None, csv: Optional[_PathLike] = None, svg: Optional[_PathLike] = None,
            step_deg: _Number = 0.1, roller_at_deg: _Number = 0.0) -> dict[str, Any]: ...
def lift_error(case: _Case = None, sets: _Sets = None, csv: Optional[_PathLike] = None,
               realisations: _Count = 1) -> dict[str, Any]: ...
def study(name: str, case: _Case = None, sets: _Sets = None, samples: _Count = 100, seed: _Count = 1) -> dict[str, Any]: ...
def compare(results_dir: _PathLike, report: Optional[_PathLike] = None, benchmark: Optional[_PathLike] = None,
            require_all: bool = False) -> dict[str, Any]: ...
def plot(run: _PathLike, out: _PathLike) -> str: ...
def keys() -> list[dict[str, Any]]: ...
def data_dir() -> str: ...
