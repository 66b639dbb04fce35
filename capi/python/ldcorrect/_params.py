"""The estimation parameters (ld_params): Params with the library's defaults, their descriptions
(param_info), the enumerations they take by name, and the checks of a value's type."""
from __future__ import annotations

import ctypes
import difflib
import enum
from dataclasses import dataclass
from typing import Any, Dict, Optional, Tuple, Union

import numpy as np

from . import _capi
from ._errors import _check
from ._loader import _library


class _NamedEnum(enum.IntEnum):
    """An ld.h enumeration whose members are also given by name: "ceres", "k1-center" (any case,
    "-" or "_"), as ld_correct's options spell them."""

    @property
    def label(self) -> str:
        return self.name.lower().replace("_", "-")

    @classmethod
    def coerce(cls, value: Any, what: str) -> Union["_NamedEnum", int]:
        if isinstance(value, cls):
            return value
        if isinstance(value, str):
            key = value.strip().upper().replace("-", "_")
            if key in cls.__members__:
                return cls[key]
            raise ValueError("%s must be one of %s (or its number), got %r"
                             % (what, ", ".join(repr(m.label) for m in cls), value))
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise TypeError("%s must be one of %s or an int, got %s"
                            % (what, ", ".join(repr(m.label) for m in cls), type(value).__name__))
        try:
            return cls(int(value))
        except ValueError:
            return int(value)  # the library names the value out of range


class RefineMethod(_NamedEnum):
    """ld_refine_method: "newton", "ceres" or "both"."""
    NEWTON = 0
    CERES = 1
    BOTH = 2


class ModelKind(_NamedEnum):
    """ld_model_kind: "k1", "k1-center", "k1k2-center" or "k1k2" (k1 and k2 about the image centre)."""
    K1 = 0
    K1_CENTER = 1
    K1K2_CENTER = 2
    K1K2 = 3


REFINE_NEWTON, REFINE_CERES, REFINE_BOTH = RefineMethod.NEWTON, RefineMethod.CERES, RefineMethod.BOTH
MODEL_K1, MODEL_K1_CENTER, MODEL_K1K2_CENTER, MODEL_K1K2 = (ModelKind.K1, ModelKind.K1_CENTER, ModelKind.K1K2_CENTER,
                                                            ModelKind.K1K2)


_PARAM_NAMES = tuple(name for name, _ in _capi.Params._fields_ if name != "struct_size")


class Params:
    """Every estimation parameter, with the paper's defaults (taken from the library).

    Names are those of ld.h's ld_params; :func:`param_info` describes each (stage, type, default,
    range, ld_correct option, help). Angles are in degrees, distances in pixels. The library
    validates them when it estimates.

    >>> Params(p_max=2.0, max_lines=20)
    """

    canny_sigma: float
    canny_low: float
    canny_high: float
    max_distance: float
    max_angle: float
    max_lines: int
    angle_step: float
    distance_step: float
    p_min: float
    p_max: float
    p_step: float
    min_length: int
    min_angle_sep: float
    min_distance_sep: float
    fast_search: bool
    refine_method: RefineMethod
    model: ModelKind
    newton_step: float
    newton_tolerance: float
    max_iterations: int
    cross_check_tolerance: float
    subpixel_edges: bool
    refine_tolerance: float
    extend_strong_lenses: bool
    reduce_large_images: bool

    def __init__(self, **overrides: Any) -> None:
        c = _capi.new(_capi.Params)
        _check(_library().ld_params_init(ctypes.byref(c)))
        for name in _PARAM_NAMES:
            setattr(self, name, getattr(c, name))
        for name, value in overrides.items():
            setattr(self, name, value)

    def __setattr__(self, name: str, value: Any) -> None:
        if name not in _PARAM_NAMES:
            raise AttributeError("ldcorrect.Params has no parameter %r%s (known: %s)"
                                 % (name, _did_you_mean(name), ", ".join(_PARAM_NAMES)))
        object.__setattr__(self, name, _coerce_param(name, value))

    def as_dict(self) -> Dict[str, Any]:
        return {name: getattr(self, name) for name in _PARAM_NAMES}

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Params) and self.as_dict() == other.as_dict()

    def __repr__(self) -> str:
        return "Params(%s)" % ", ".join("%s=%r" % kv for kv in self.as_dict().items())

    def _to_c(self) -> _capi.Params:
        c = _capi.new(_capi.Params)
        for name in _PARAM_NAMES:
            setattr(c, name, _coerce_param(name, getattr(self, name)))
        return c


_PARAM_KINDS = dict(_capi.Params._fields_)
_PARAM_ENUMS = {"refine_method": RefineMethod, "model": ModelKind}
_PARAM_BOOLS = ("fast_search", "subpixel_edges", "extend_strong_lenses", "reduce_large_images")


@dataclass(frozen=True)
class ParamInfo:
    """One field of ld_params as the library's table of parameters describes it (ld_param_info)."""

    name: str              #: the field of ld_params and of :class:`Params`, e.g. "canny_sigma"
    cli_flag: str          #: ld_correct's option without "--"; for a bool, the switch that turns it off
    cxx_name: str          #: the field of cv::ld::EstimationParams (and its cv::FileStorage key)
    offset: int            #: offsetof(ld_params, name)
    type: str              #: "double", "int", "bool" or "enum"
    stage: str             #: "edges", "hough" or "refinement"
    default: float
    min: float             #: valid range (+-inf: unbounded); rules between parameters come on top
    max: float
    min_exclusive: bool
    max_exclusive: bool
    choices: Tuple[str, ...]  #: an enum's value names, for 0, 1, ...
    help: str


_PARAM_TYPES = ("double", "int", "bool", "enum")
_PARAM_STAGES = ("edges", "hough", "refinement")
_param_info: Optional[Tuple[ParamInfo, ...]] = None


def param_info() -> Tuple[ParamInfo, ...]:
    """Every estimation parameter the loaded library knows (ld_param_count / ld_param_describe),
    in the order of its table."""
    global _param_info
    if _param_info is None:
        lib = _library()
        out = []
        for i in range(lib.ld_param_count()):
            c = _capi.new(_capi.ParamInfo)
            _check(lib.ld_param_describe(i, ctypes.byref(c)))
            out.append(ParamInfo(
                name=c.name.decode(), cli_flag=c.cli_flag.decode(), cxx_name=c.cxx_name.decode(), offset=c.offset,
                type=_PARAM_TYPES[c.type] if 0 <= c.type < len(_PARAM_TYPES) else str(c.type),
                stage=_PARAM_STAGES[c.stage] if 0 <= c.stage < len(_PARAM_STAGES) else str(c.stage),
                default=c.default_value, min=c.min_value, max=c.max_value,
                min_exclusive=bool(c.min_exclusive), max_exclusive=bool(c.max_exclusive),
                choices=tuple(c.choices.decode().split("|")) if c.choices else (), help=c.help.decode()))
        _param_info = tuple(out)
    return _param_info


def _did_you_mean(name: str) -> str:
    close = difflib.get_close_matches(name, _PARAM_NAMES, n=1)
    return " (did you mean %r?)" % close[0] if close else ""


def _coerce_param(name: str, value: Any) -> Any:
    """A parameter's value as ld_params holds it, or a TypeError / ValueError naming it."""
    if name in _PARAM_ENUMS:
        return _PARAM_ENUMS[name].coerce(value, "parameter %s" % name)
    if name in _PARAM_BOOLS:
        if isinstance(value, (bool, np.bool_)) or (isinstance(value, (int, np.integer)) and value in (0, 1)):
            return bool(value)
        raise TypeError("parameter %s must be True or False, got %r" % (name, value))
    if isinstance(value, (str, bytes)) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or isinstance(value, (bool, np.bool_)):
        raise TypeError("parameter %s must be a number, got %s %r" % (name, type(value).__name__, value))
    if _PARAM_KINDS[name] is ctypes.c_int:
        if isinstance(value, (float, np.floating)) and not float(value).is_integer():
            raise TypeError("parameter %s must be an integer, got %r" % (name, value))
        if not -2 ** 31 <= value < 2 ** 31:
            raise ValueError("parameter %s is out of the range of a C int: %r" % (name, value))
        return int(value)
    return float(value)


def _merged_params(params: Optional[Params], overrides: Dict[str, Any], function: str) -> _capi.Params:
    if params is not None and not isinstance(params, Params):
        raise TypeError("params must be an ldcorrect.Params or None, got %s" % type(params).__name__)
    if overrides:
        merged = Params(**(params.as_dict() if params is not None else {}))
        for k, v in overrides.items():
            if k not in _PARAM_NAMES:
                raise TypeError("%s() got an unknown parameter %r%s (known: %s)"
                                % (function, k, _did_you_mean(k), ", ".join(_PARAM_NAMES)))
            setattr(merged, k, v)
        params = merged
    return (params if params is not None else Params())._to_c()
