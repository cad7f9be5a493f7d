"""Type stub of the Rust extension `motorsizer._native` (python/src/lib.rs). Use the
pure-Python API of `motorsizer` rather than this module."""

from typing import Any, Callable

__version__: str
MAX_JOBS: int

class MotorsizerError(Exception):
    """Base class of the errors of motorsizer."""

class InputError(MotorsizerError):
    """Bad input: `errors` lists every problem, as the command line prints them."""

    errors: list[str]

class InternalError(MotorsizerError):
    """A bug in motorsizer (a Rust panic caught at the boundary)."""

class _Study:
    @staticmethod
    def load(path: str) -> _Study: ...
    @staticmethod
    def from_toml(text: str, origin: str, base_dir: str) -> _Study: ...
    @staticmethod
    def toml_of_json(json: str) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def base_dir(self) -> str: ...
    @property
    def path(self) -> str | None: ...
    @property
    def name(self) -> str: ...
    @property
    def catalog_path(self) -> str: ...
    @property
    def drives(self) -> list[tuple[str, str]]: ...
    @property
    def warnings(self) -> list[str]: ...
    def design_count(self, catalog: _Catalog | None = None) -> int: ...

class _Catalog:
    @staticmethod
    def load(path: str) -> _Catalog: ...
    @staticmethod
    def from_csv(text: str, name: str) -> _Catalog: ...
    @property
    def text(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def ids(self) -> list[str]: ...
    @property
    def warnings(self) -> list[str]: ...
    def __len__(self) -> int: ...

def run_into(
    study: _Study,
    dir: str,
    catalog: _Catalog | None = None,
    jobs: int | None = None,
    progress: Callable[[int, int], Any] | None = None,
) -> int: ...
def simulate_into(
    study: _Study,
    dir: str,
    drive: str,
    catalog: _Catalog | None = None,
    motor: str | None = None,
    ratio: float | None = None,
    speed_rpm: float | None = None,
    seed: int | None = None,
    step_s: float | None = None,
    cycle: str | None = None,
) -> None: ...
def _panic_for_test() -> None: ...
