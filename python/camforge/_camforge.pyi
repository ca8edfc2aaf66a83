"""Type stubs of camforge's compiled module (see the package's docstring)."""

import os
from typing import Any, Literal

__version__: str

class SpecError(ValueError):
    """A wrong spec: where (path, line, column, key) and why (rule)."""

    path: str
    line: int | None
    column: int | None
    key: str | None
    rule: str

class InfeasibleError(Exception):
    """No design meets the spec's limits."""

class Spec:
    """A validated camforge spec."""

    @property
    def path(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def name(self) -> str: ...
    def analyze(self) -> dict[str, Any]: ...
    def torque(
        self,
        *,
        rpm: float | None = None,
        samples: int = 3600,
        trace: str | os.PathLike[str] | None = None,
    ) -> dict[str, Any]: ...
    def simulate(
        self,
        *,
        model: Literal["paper", "kv-coulomb"] = "paper",
        rpm: float | None = None,
        steps_per_rev: int = 3600,
        target_sign: Literal[
            "slider-velocity", "previous-wall-velocity", "relative-velocity"
        ] = "slider-velocity",
        trace: str | os.PathLike[str] | None = None,
    ) -> dict[str, Any]: ...
    def optimize(
        self, *, emit_spec: str | os.PathLike[str] | None = None
    ) -> dict[str, Any]: ...
    def pareto(self, limit: Literal["ripple", "torque"], *, points: int = 8) -> str: ...
    def design(
        self, out: str | os.PathLike[str], *, force: bool = False
    ) -> dict[str, Any]: ...
    def export(
        self, out: str | os.PathLike[str], *, force: bool = False
    ) -> dict[str, Any]: ...

def load(path: str | os.PathLike[str]) -> Spec: ...
def loads(text: str, path: str | os.PathLike[str] = "<string>") -> Spec: ...
