"""Type stubs of the native module synctrack._native (use the functions of ``synctrack``)."""

from typing import Any, Callable, Dict, List, Optional, Tuple

DEFAULT_DENSE_LIMIT: int

def run(
    source: str, origin: str, is_path: bool
) -> Tuple[str, List[Tuple[str, bytearray]], List[str], Optional[str]]: ...
def graph_check(source: str, origin: str, is_path: bool, dense_limit: int = ...) -> str: ...
def schema() -> str: ...
def sweep(
    source: str,
    origin: str,
    is_path: bool,
    out: str,
    jobs: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
    resume: bool = False,
    progress: Optional[Callable[[int, int, int], None]] = None,
) -> Dict[str, Any]: ...
def _panic_for_test() -> None: ...
