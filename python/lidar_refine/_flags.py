"""Keyword parameters as the command line's flags: `normal_k=16` is `--normal-k 16`, validated
by the same C++ code with the same messages."""

from __future__ import annotations

import numbers
from functools import lru_cache
from typing import Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from . import _core
from ._errors import ParameterError

# Options of `refine` that are arguments of refine() or only make sense for files.
_NOT_PARAMETERS = {"--steps", "--classes", "--backend", "--device", "--report", "--ply-ascii",
                   "--las-1.4", "--quiet"}


def _name_of(flag: str) -> str:
    return flag[2:].replace("-", "_").replace(".", "_")


@lru_cache(maxsize=None)
def _parameters() -> Dict[str, Tuple[str, str, bool]]:
    return {
        _name_of(flag): (flag, text, not values)
        for flag, values, text in _core.refine_flags()
        if flag not in _NOT_PARAMETERS
    }


def parameter_help() -> Dict[str, Tuple[str, str]]:
    """Every algorithm parameter: its keyword, (its flag, its help text). Switches (force)
    take True or False, the others a number."""
    return {name: (flag, text) for name, (flag, text, _) in _parameters().items()}


def _value_text(name: str, value: object) -> str:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name}: expected a number, got {value!r}")
    if isinstance(value, numbers.Integral):
        return str(int(value))
    return repr(float(value))


def parameter_flags(params: Mapping[str, object]) -> List[str]:
    """The flags of `params` (keyword -> number), in a stable order."""
    known = _parameters()
    flags: List[str] = []
    for name in sorted(params):
        if name not in known:
            raise ParameterError(
                f"unknown parameter '{name}' (parameters: {', '.join(sorted(known))})"
            )
        flag, _, switch = known[name]
        value = params[name]
        if switch:
            if not isinstance(value, bool):
                raise ParameterError(f"{name}: expected True or False, got {value!r}")
            flags += [flag] if value else []
        else:
            flags += [flag, _value_text(name, value)]
    return flags


StepsLike = Union[str, Sequence[str]]


def steps_text(steps: StepsLike) -> str:
    return steps if isinstance(steps, str) else ",".join(steps)


def classes_text(classes: Optional[Union[str, Iterable[int]]]) -> Optional[str]:
    """--classes: None is the default rule (6 when present, else all), "all" every point."""
    if classes is None:
        return None
    if isinstance(classes, str):
        return classes
    codes = list(classes)
    for code in codes:
        if isinstance(code, bool) or not isinstance(code, numbers.Integral):
            raise ParameterError(f"classes: expected integer class codes, got {code!r}")
    return ",".join(str(int(code)) for code in codes)


def run_flags(steps: Optional[StepsLike] = None, classes=None, backend: str = "auto",
              device: Optional[str] = None, params: Optional[Mapping[str, object]] = None) -> List[str]:
    flags = ["--backend", backend]
    if steps is not None:
        flags += ["--steps", steps_text(steps)]
    text = classes_text(classes)
    if text is not None:
        flags += ["--classes", text]
    if device:
        flags += ["--device", device]
    return flags + parameter_flags(params or {})
