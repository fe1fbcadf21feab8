"""Type stubs of deburr's native module (python/src/); the public API is deburr/__init__.py."""

from typing import Any, Dict, List, Optional, Tuple

import numpy as np

__version__: str

class Scenario:
    @property
    def name(self) -> str: ...
    @property
    def title(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def duration(self) -> float: ...
    def with_overrides(self, overrides: List[Tuple[str, Any]]) -> "Scenario": ...
    def with_text(self, text: str) -> "Scenario": ...
    def run(
        self, method: Optional[str] = None, rtol: Optional[float] = None
    ) -> Tuple[List[Tuple[str, str, "np.ndarray | List[str]"]], str, str]: ...
    def analyze(
        self, time: float, grid: int, implementation: Dict[str, Any]
    ) -> Tuple[str, List[Tuple[str, str]]]: ...

def scenarios() -> List[Tuple[str, str]]: ...
def load(name_or_path: str) -> Scenario: ...
def verify_certificate(text: str) -> str: ...
def sweep(spec: str, out: str, shard: Optional[str] = None) -> Optional[str]: ...
def tune(
    scenario: Scenario,
    implementation: Dict[str, Any],
    gains: Optional[List[str]] = None,
    bounds: List[Tuple[str, float, float]] = ...,
    bound_factor: Optional[float] = None,
    uncertainty: List[Tuple[str, float, float]] = ...,
    margin: Optional[float] = None,
    gain_margin: Optional[float] = None,
    objective: Optional[str] = None,
    weight: Optional[float] = None,
    seeds: Optional[int] = None,
    saturation: Optional[float] = None,
    seed: Optional[int] = None,
    particles: Optional[int] = None,
    iterations: Optional[int] = None,
    path_points: Optional[int] = None,
    certify_points: Optional[int] = None,
    time_budget: Optional[float] = None,
    anti_windup: Optional[float] = None,
) -> Tuple[str, Optional[str]]: ...
def bench(spec: Optional[str], out: str, shard: Optional[str] = None) -> Optional[str]: ...
