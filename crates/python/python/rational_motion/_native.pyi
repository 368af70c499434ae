"""Type stubs of the native module ``rational_motion._native`` (built from crates/python/src).

The package ``rational_motion`` wraps it; use that. Arrays here are float64 NumPy arrays
of the shapes the package has checked.
"""

from typing import Any, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

__version__: str

class RationalMotionError(ValueError):
    position: Optional[int]
    segment: Optional[int]
    index: Optional[int]

class InputError(RationalMotionError): ...
class FitError(RationalMotionError): ...
class EvaluationError(RationalMotionError): ...
class MotionFileError(RationalMotionError): ...
class ExportError(RationalMotionError): ...

def fit(
    positions: npt.NDArray[np.float64],
    quaternions_wxyz: npt.NDArray[np.float64],
    times: Optional[npt.NDArray[np.float64]] = None,
    angular_velocities: Optional[npt.NDArray[np.float64]] = None,
    linear_velocities: Optional[npt.NDArray[np.float64]] = None,
    tangents: Optional[npt.NDArray[np.float64]] = None,
    method: str = "natural",
    layout: str = "auto",
    coupled: bool = False,
    delta: float = 0.5,
    frame: str = "local",
    body_size: Optional[float] = None,
    betas: Optional[Sequence[float]] = None,
    strict: bool = False,
) -> Motion: ...

def read_log(
    path: str,
    input_format: str = "auto",
    times: Optional[Sequence[float]] = None,
    dt: Optional[float] = None,
    euler: Optional[str] = None,
    degrees: bool = False,
    drop_repeated_times: bool = False,
) -> dict: ...

class Motion:
    def at_times(
        self, t: Any, *, scalar_first: bool = False
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def __call__(
        self, t: Any, *, scalar_first: bool = False
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def at_u(
        self, u: Any, *, scalar_first: bool = False
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def velocities(self, t: Any) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def velocities_at_u(
        self, u: Any
    ) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def point(self, t: Any, body_point: Sequence[float]) -> npt.NDArray[np.float64]: ...
    def point_at_u(self, u: Any, body_point: Sequence[float]) -> npt.NDArray[np.float64]: ...
    @property
    def time_range(self) -> Optional[Tuple[float, float]]: ...
    @property
    def u_range(self) -> Tuple[float, float]: ...
    @property
    def segments(self) -> int: ...
    @property
    def positions(self) -> int: ...
    @property
    def key_parameters(self) -> npt.NDArray[np.float64]: ...
    @property
    def layout(self) -> str: ...
    @property
    def auxiliary_middle(self) -> bool: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def diagnostics(self) -> List[dict]: ...
    def check(
        self, box_lo: Sequence[float] = ..., box_hi: Sequence[float] = ...
    ) -> dict: ...
    def to_json(self) -> str: ...
    @staticmethod
    def from_json(text: str) -> Motion: ...
    def save(self, path: str) -> None: ...
    @staticmethod
    def load(path: str) -> Motion: ...
    def export(
        self,
        path: str,
        points: npt.NDArray[np.float64],
        format: str = "step",
        units: str = "mm",
    ) -> None: ...
