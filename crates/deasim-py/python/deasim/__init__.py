"""deasim: dynamic design of pre-stretched dielectric elastomer actuators (DEAs).

The deasim engine (Rust) for Python: the lumped dynamic model of an equi-biaxially
pre-stretched dielectric elastomer film of Wu, Cole & Wongratanaphisan (Actuators
2026, 15, 252), with its solvers, performance indicators, spectra, statics and
parameter studies, exactly as the ``deasim`` command line computes them: the same
inputs give the same bits. Nothing is re-implemented in Python; every computation
runs with the GIL released.

Conventions: SI units (a plain number is SI; a string may carry a unit, ``"40mm"``,
``"10kV"``); λ (``lam``) is the thickness stretch; ``length`` and ``thickness`` are
the paper's half-dimensions L0 and H0; ``voltage`` V0 is the one-eighth-model voltage
(the field is V0/H0). ``case_keys()`` lists every key a case accepts.

>>> import deasim
>>> r = deasim.simulate(duration=0.05)            # the paper's baseline, 50 ms
>>> r.status
'ok'
>>> round(deasim.prestress("VHB4910", 1.6))
558323
"""

from __future__ import annotations

import csv
import inspect
import io
import math
import os
import re
import sys
import warnings as _warnings
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, TypeVar, Union

import numpy as np

from . import _core
from ._case import CaseSettings, Material, Value
from ._core import DeasimError, __version__

if sys.version_info >= (3, 11):
    from typing import Unpack
else:  # pragma: no cover - depends on the interpreter
    from typing_extensions import Unpack

__all__ = [
    "CaseSettings",
    "Acceptability",
    "DeasimError",
    "bifurcation",
    "regime_map",
    "RegimeSweep",
    "DeasimWarning",
    "Envelope",
    "envelope",
    "fit",
    "frequency_response",
    "Physical",
    "Simulation",
    "Study",
    "__version__",
    "case_keys",
    "critical_amplitude",
    "material",
    "materials",
    "Optimization",
    "optimize",
    "prestress",
    "prestretch_for_stress",
    "read_study",
    "regime",
    "run_study",
    "simulate",
    "simulate_many",
    "statics",
]

Progress = Callable[[int, int], Any]


class DeasimWarning(UserWarning):
    """A plausibility warning: a value far outside the ranges of the paper (a length
    typed as 40 meaning metres, a voltage beyond breakdown), or a study's cost
    estimate. The run goes ahead; ``deasim`` prints the same lines as ``warning:``."""


def _plain(value: Any) -> Any:
    """Paths as text; numpy scalars as Python numbers; the rest unchanged."""
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, np.generic):
        return value.item()
    return value


def _settings(settings: Mapping[str, Any]) -> Dict[str, Any]:
    """Case keys for the engine: None is a key not set (the baseline's value)."""
    return {k: _plain(v) for k, v in settings.items() if v is not None}


_F = TypeVar("_F", bound=Callable[..., Any])

# Each kind of case key (``case_keys()``'s "kind"): its annotation and its type in words.
_KEY_TYPES = {
    "material": ("Material", "str, path or dict"),
    "name": ("str", "str"),
    "count": ("Union[int, float]", "int"),
    "number": ("Value", "float or str"),
}


def _python_words(text: str) -> str:
    """A key table text in Python's words: ``--film-length`` is ``film_length``."""
    return re.sub(r"--([a-z][a-z0-9-]*)", lambda m: m.group(1).replace("-", "_"), text)


def _case_keywords(*skipped: str, note: str = "") -> Callable[[_F], _F]:
    """Lists every case key (``case_keys()``, but ``skipped``) in the decorated
    function's signature, as a keyword-only parameter defaulting to None (the
    baseline), and in its docstring with its unit, default and meaning: what
    ``help()``, ``inspect.signature`` and IDEs show. Type checkers read the same keys
    from :class:`deasim._case.CaseSettings`."""

    def wrap(fn: _F) -> _F:
        sig = inspect.signature(fn)
        own = [p for p in sig.parameters.values() if p.kind is not inspect.Parameter.VAR_KEYWORD]
        keys = [k for k in _core.case_keys() if k["name"] not in skipped]
        extra = [
            inspect.Parameter(
                k["name"],
                inspect.Parameter.KEYWORD_ONLY,
                default=None,
                annotation=_KEY_TYPES[k["kind"]][0],
            )
            for k in keys
        ]
        fn.__signature__ = sig.replace(parameters=own + extra)  # type: ignore[attr-defined]
        section = ["", "Case keys", "---------"] + ([note, ""] if note else [])
        for k in keys:
            kind = _KEY_TYPES[k["kind"]][1]
            unit = "" if k["unit"] == "—" else f" ({k['unit']})"
            section.append(f"{k['name']} : {kind}{unit}, default {k['default']}")
            section.append(f"    {_python_words(k['meaning'])}")
        fn.__doc__ = inspect.cleandoc(fn.__doc__ or "") + "\n" + "\n".join(section) + "\n"
        return fn

    return wrap


def _read_only(result: Dict[str, Any]) -> Dict[str, Any]:
    """``result`` with every numpy array in it (and in its nested dicts) read-only, as
    every array deasim hands out is."""
    for value in result.values():
        if isinstance(value, np.ndarray):
            value.flags.writeable = False
        elif isinstance(value, dict):
            _read_only(value)
    return result


def _threads(threads: Any, default: int = 0) -> int:
    """A thread count: None for ``default`` (0: all cores), else a whole number from
    0 to 4 × the cores (as ``deasim --threads``)."""
    if threads is None:
        return default
    limit = max(8, 4 * (os.cpu_count() or 1))
    if (
        isinstance(threads, (bool, np.bool_))
        or not isinstance(threads, (int, np.integer))
        or not 0 <= threads <= limit
    ):
        raise DeasimError(
            f"threads: cannot use {threads!r}: expected a whole number from 0 to {limit} (0 or None: all cores)"
        )
    return int(threads)


def _count(name: str, value: Any, minimum: int = 0, maximum: Optional[int] = None) -> int:
    """A whole-number argument, checked here so that its message names it."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise DeasimError(
            f"{name}: cannot use {value!r}: expected a whole number (an int) >= {minimum}"
        )
    if value < minimum or (maximum is not None and value > maximum):
        bound = f" and <= {maximum}" if maximum is not None else ""
        raise DeasimError(f"{name}: cannot use {value!r}: expected a whole number >= {minimum}{bound}")
    return int(value)


def _real(name: str, value: Any, optional: bool = True) -> Optional[float]:
    """A plain-number argument (not a bool, not a string), checked here so that its
    message names it."""
    if value is None and optional:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise DeasimError(f"{name}: cannot use {value!r}: expected a number (an int or float)")
    x = float(value)
    if not np.isfinite(x):
        raise DeasimError(f"{name}: cannot use {value!r}: the value must be finite")
    return x


def _required_real(name: str, value: Any) -> float:
    """A plain-number argument that must be given (:func:`_real`)."""
    x = _real(name, value, optional=False)
    assert x is not None
    return x


def _flag(name: str, value: Any) -> bool:
    """A True/False argument: a number or string in its place is refused, not read
    as its truth value (``curve=-1``, ``resume="no"``)."""
    if not isinstance(value, (bool, np.bool_)):
        raise DeasimError(f"{name}: cannot use {value!r}: expected True or False")
    return bool(value)


def _callable(name: str, value: Any) -> Any:
    if value is not None and not callable(value):
        raise DeasimError(f"{name}: cannot use {value!r}: expected a function (done, total) or None")
    return value


def _config(config: Any, function: str) -> Optional[str]:
    """A case file's path (or None); a dict given in its place is refused with the
    call that was meant."""
    if config is None:
        return None
    if isinstance(config, Mapping):
        raise TypeError(
            f"{function}(config): config is the path of a case TOML file; give case keys as "
            f"keywords, e.g. {function}(**{dict(config)!r})"
        )
    try:
        return str(os.fspath(config))
    except TypeError:
        raise TypeError(
            f"{function}(config): expected the path of a case TOML file (str or os.PathLike), "
            f"not {type(config).__name__}; give case keys as keywords"
        ) from None


def _warn(messages: Iterable[str], stacklevel: int = 3) -> None:
    for m in messages:
        _warnings.warn(m, DeasimWarning, stacklevel=stacklevel)


class Physical:
    """The whole film's physical outputs of a run, SI, each an attribute named with
    its unit (indicators.json's ``physical``; ``deasim::physical`` documents each)."""

    def __init__(self, values: Mapping[str, Any]) -> None:
        self.__dict__.update(values)

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items())
        return f"Physical({inner})"

    def as_dict(self) -> Dict[str, Any]:
        """The values as a dict (a copy)."""
        return dict(self.__dict__)


class Simulation:
    """One run's results (what ``deasim simulate`` writes).

    Attributes:
        t, lam, dlam_dt, voltage: read-only float64 arrays, trajectory.csv's columns
            (s, λ, 1/s, V) on the output grid, up to a failure if the run failed.
        lam1, lam2: the in-plane stretches of a biaxial run (``prestretch_y`` set),
            else None.
        electrode_voltage, current: the voltage on the film's electrodes (V, one-eighth convention like
            ``voltage``) and the source current (A, whole film) of a run through a
            source resistance (``source_resistance`` set), else None (an ideal
            source's current is ``columns()["current_a"]``); the circuit's time
            constant, work and losses are ``indicators["circuit"]``.
        spectrum: (frequency_hz, amplitude), the single-sided amplitude spectrum of
            λ − mean (spectrum.csv's columns).
        indicators: the dict of indicators.json (As ``steady_amplitude``, Mp
            ``overshoot_percent``, Ts ``settling_time``, ``lambda_max``,
            ``lambda_min``, ``natural_frequency_hz``, ``status``, the resolved
            ``case``, ...).
        status: ``"ok"``, or how the run failed (``"collapsed"``, ``"diverged"``, ...).
        reason: the status in words (None for a run within every limit).
        warnings: caveats of a completed run (an unresolved fixed step, an output
            grid that aliases the motion, a chaotic response).
        regime: ``"periodic"``, ``"quasi_periodic"``, ``"chaotic"``, ``"steady"``,
            ``"transient"``, ``"undetermined"``, or None (a failed run, or
            ``lyapunov="off"``); details in ``indicators["regime_analysis"]``.
        lyapunov_exponent: the largest Lyapunov exponent λ₁, 1/s (None: not
            estimated).
        strobes: (t, lam, dlam_dt) at every drive period t = jT (the stroboscopic
            section, stroboscopic.csv's columns), or None.
        physical: what the run means for the whole film, SI, as attributes
            (``stroke_m``, ``area_strain_percent``, ``capacitance_f``,
            ``current_peak_a``, ``power_peak_w``, ``blocked_force_n``,
            ``free_stroke_m``, ...: indicators.json's ``physical``), or None for a
            biaxial run or one without indicators.
    """

    __slots__ = (
        "_core",
        "physical",
        "_inputs",
        "t",
        "lam",
        "dlam_dt",
        "voltage",
        "lam1",
        "lam2",
        "electrode_voltage",
        "current",
        "spectrum",
        "indicators",
        "status",
        "reason",
        "warnings",
        "regime",
        "lyapunov_exponent",
        "strobes",
    )

    def __init__(self, core: "_core.Simulation", inputs: Tuple[Dict[str, Any], Optional[str]]) -> None:
        self._core: Optional["_core.Simulation"] = core
        # The settings and case file it was run from: a pickled copy runs them again
        # to save() (the same bits: runs are deterministic).
        self._inputs = inputs
        arrays = core.arrays()
        for a in arrays.values():
            a.flags.writeable = False
        self.t: np.ndarray = arrays["t"]
        self.lam: np.ndarray = arrays["lam"]
        self.dlam_dt: np.ndarray = arrays["dlam_dt"]
        self.voltage: np.ndarray = arrays["voltage"]
        self.lam1: Optional[np.ndarray] = arrays.get("lam1")
        self.lam2: Optional[np.ndarray] = arrays.get("lam2")
        self.electrode_voltage: Optional[np.ndarray] = arrays.get("electrode_voltage")
        self.current: Optional[np.ndarray] = arrays.get("current")
        self.spectrum: Tuple[np.ndarray, np.ndarray] = (arrays["frequency_hz"], arrays["amplitude"])
        self.indicators: Dict[str, Any] = core.indicators()
        self.status: str = core.status
        self.reason: Optional[str] = core.reason
        self.warnings: List[str] = core.warnings
        self.regime: Optional[str] = self.indicators.get("regime")
        self.lyapunov_exponent: Optional[float] = self.indicators.get("largest_lyapunov_exponent_per_s")
        physical = self.indicators.get("physical")
        self.physical: Optional[Physical] = None if physical is None else Physical(physical)
        self.strobes: Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]] = (
            (arrays["strobe_t"], arrays["strobe_lam"], arrays["strobe_dlam_dt"]) if "strobe_t" in arrays else None
        )

    @property
    def case(self) -> Dict[str, Any]:
        """The resolved case (SI units), as in indicators.json."""
        case: Dict[str, Any] = self.indicators["case"]
        return case

    def save(self, out: Union[str, "os.PathLike[str]"], force: bool = False) -> List[str]:
        """Writes trajectory.csv, spectrum.csv, stroboscopic.csv (when the regime was
        analysed), indicators.json and manifest.json into the folder ``out``, the same
        bytes as ``deasim simulate --out OUT``; ``force`` replaces an earlier run's
        files there. Returns the paths written. (A copy that was pickled, e.g.
        returned by a Dask task, runs its case again first.)"""
        return self._ensure_core().save(os.fspath(out), self._trajectory(), force)

    def _trajectory(self) -> Dict[str, Optional[np.ndarray]]:
        return {
            "t": self.t,
            "lam": self.lam,
            "dlam_dt": self.dlam_dt,
            "voltage": self.voltage,
            "lam1": self.lam1,
            "lam2": self.lam2,
            "electrode_voltage": self.electrode_voltage,
            "current": self.current,
        }

    def _ensure_core(self) -> "_core.Simulation":
        if self._core is None:
            core = _core.simulate(*self._inputs)
            if core.indicators() != self.indicators:
                raise DeasimError(
                    "this unpickled result cannot be saved: its case runs differently here "
                    "(another deasim version, or a material file that differs)"
                )
            self._core = core
        return self._core

    def columns(self) -> Dict[str, np.ndarray]:
        """trajectory.csv's columns by the file's names, in its order (float64 arrays):
        ``t``, ``lambda``, ``dlambda_dt``, ``voltage`` (one-eighth model), ``lambda_1``,
        ``lambda_2`` (biaxial), ``electrode_voltage`` (behind a source resistance)
        and, for an equi-biaxial run, the whole film's ``edge_displacement_m``,
        ``film_thickness_m``, ``area_strain_percent``, ``capacitance_f``,
        ``charge_c``, ``current_a`` and ``power_w`` (no current or power for a square
        wave behind an ideal source). The physical columns are computed on each call
        and not kept."""
        return dict(self._ensure_core().columns(self._trajectory()))

    def to_pandas(self) -> "Any":
        """trajectory.csv as a pandas DataFrame (:meth:`columns`); needs pandas."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("Simulation.to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self.columns())

    def __getstate__(self) -> Dict[str, Any]:
        return {k: getattr(self, k) for k in self.__slots__ if k != "_core"}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self._core = None
        for k, v in state.items():
            setattr(self, k, v)
        for a in (
            self.t,
            self.lam,
            self.dlam_dt,
            self.voltage,
            self.lam1,
            self.lam2,
            self.electrode_voltage,
            self.current,
            *self.spectrum,
            *(self.strobes or ()),
        ):
            if a is not None:
                a.flags.writeable = False

    def __repr__(self) -> str:
        ind = self.indicators
        amp = ind.get("steady_amplitude")
        text = f"As={amp:.6g}" if amp is not None else "As=None"
        lmax = ind.get("lambda_max")
        text += f" lambda_max={lmax:.6g}" if lmax is not None else " lambda_max=None"
        if self.regime is not None:
            text += f" regime={self.regime}"
        return f"<deasim.Simulation {self.status} {text} ({len(self.t)} samples)>"


@_case_keywords()
def simulate(config: Union[None, str, "os.PathLike[str]"] = None, **settings: Unpack[CaseSettings]) -> Simulation:
    """Simulates one actuator, like ``deasim simulate``.

    Every keyword is a case key (``case_keys()``): a number in SI units or a string
    with a unit (``length="40mm"``, ``voltage="10kV"``, ``frequency=10``,
    ``preload="released"``, ``waveform="square"``, ``solver="rk4"``...). ``material``
    is a preset name (``materials()``), a path to a material TOML file, or a dict of
    that file's keys. ``config`` is a case TOML file the keywords override. Keys not
    set take the paper's baseline (VHB4910, λp = 1.6, L0 = 40 mm, H0 = 1 mm, 10 kV,
    10 Hz sine, dead load). Bad input raises :class:`DeasimError`. A run estimated at
    more than 30 s is announced first with a :class:`DeasimWarning`; Ctrl-C stops it.
    """
    inputs = (_settings(settings), _config(config, "simulate"))
    # A run estimated at more than 30 s is announced before it starts, as the CLI does.
    note = _core.work_note(*inputs)
    if note is not None:
        _warn([note])
    core = _core.simulate(*inputs)
    _warn(core.case_warnings())
    return Simulation(core, inputs)


def simulate_many(cases: Sequence[Mapping[str, Any]], threads: Optional[int] = None) -> List[Simulation]:
    """Simulates many cases (each a dict of case keys, as ``simulate``'s keywords) in
    parallel on ``threads`` threads (None: all cores). The results are in the order
    of ``cases`` and bit for bit those of ``simulate`` one by one. Every case is
    checked before any runs; an error names the case's position."""
    if isinstance(cases, (str, bytes, Mapping)) or not isinstance(cases, Iterable):
        raise DeasimError(
            f"cases: cannot use {cases!r}: expected a list of cases, each a dict of case keys"
        )
    inputs = []
    for i, c in enumerate(cases):
        if not isinstance(c, Mapping):
            raise DeasimError(f"case {i}: cannot use {c!r}: each case must be a dict of case keys")
        inputs.append(_settings(c))
    cores = _core.simulate_many(inputs, _threads(threads))
    for core in cores:
        _warn(core.case_warnings())
    return [Simulation(core, (i, None)) for core, i in zip(cores, inputs)]


@_case_keywords()
def regime(config: Union[None, str, "os.PathLike[str]"] = None, **settings: Unpack[CaseSettings]) -> Dict[str, Any]:
    """The dynamic regime of one case without its indicator run (what
    ``deasim bifurcation`` computes per point): a dict with ``regime``,
    ``largest_lyapunov_exponent_per_s``, ``analysis`` (indicators.json's
    ``regime_analysis``: the exponent's 95 % half-width, the attractor's statistics,
    ...) and the stroboscopic samples ``strobe_t``, ``strobe_lam``,
    ``strobe_dlam_dt`` (numpy arrays). Keywords are case keys, as ``simulate``'s."""
    return _read_only(_core.analyse_regime(_settings(settings), _config(config, "regime")))


def prestress(material: Material, prestretch: Value) -> float:
    """The nominal pre-stress s(λp) of ``material`` held at the equi-biaxial
    pre-stretch ``prestretch``, Pa (``deasim prestress``)."""
    return _core.prestress(_plain(material), _plain(prestretch))


def prestretch_for_stress(material: Material, stress: Value) -> float:
    """The pre-stretch λp at which ``material`` carries the nominal pre-stress
    ``stress`` (Pa, or a string such as ``"558.32kPa"``)."""
    return _core.prestretch_for_stress(_plain(material), _plain(stress))


@_case_keywords()
def statics(*, curve: bool = False, curve_points: int = 2000, **settings: Unpack[CaseSettings]) -> Dict[str, Any]:
    """The static voltage–stretch curve's pull-in and the natural frequency of a design
    (``deasim statics --json``): keywords as ``simulate``'s (``material``,
    ``prestretch``, ``thickness``, ``length``, ``preload``). With ``curve=True`` the
    dict also holds ``"curve"``: numpy arrays ``lam``, ``field_v_per_m``,
    ``voltage_v`` and ``stable`` (the equilibria from rest towards thinner films)."""
    curve = _flag("curve", curve)
    record, arrays = _core.statics(_settings(settings), _count("curve_points", curve_points, 2))
    if curve:
        record["curve"] = arrays
    return _read_only(record)


@_case_keywords("frequency", "duration")
def frequency_response(
    start: Value = "100Hz",
    stop: Value = "200Hz",
    *,
    points: int = 51,
    periods: float = 60.0,
    out: Union[None, str, "os.PathLike[str]"] = None,
    force: bool = False,
    **settings: Unpack[CaseSettings],
) -> Dict[str, Any]:
    """Sweeps the drive frequency up and down (``deasim frequency-response``): at each
    of ``points`` drive frequencies from ``start`` to ``stop`` the film runs
    ``periods`` drive periods from where the previous one left it, and As of the last
    period is measured. The film responds at 2f (the Maxwell stress goes as V²), so the
    linearised peak is at f = fₙ/2. Keywords are case keys (not ``frequency`` or
    ``duration``: the sweep sets them).

    Returns frequency_response.json's record (``natural_frequency_hz``,
    ``expected_peak_drive_frequency_hz``, ``up_peak``, ``down_peak``,
    ``failed_points``, ``case``, ...) with frequency_response.csv's columns as numpy
    arrays (``drive_frequency_hz``, ``up_amplitude``, ``down_amplitude``,
    ``up_center``, ``down_center``, ``up_restarted``, ``down_restarted``) and lists
    (``up_status``, ``down_status``); with ``out`` it also writes both files there.
    """
    return _read_only(
        _core.frequency_response(
            _settings(settings), _plain(start), _plain(stop), _count("points", points, 1),
            _required_real("periods", periods),
            None if out is None else os.fspath(out), force,
        )
    )


Curve = Union[str, "os.PathLike[str]", Tuple[Sequence[float], Sequence[float]], Any]


def fit(
    uniaxial: Optional[Curve] = None,
    *,
    equibiaxial: Optional[Curve] = None,
    pure_shear: Optional[Curve] = None,
    model: str = "ogden:2",
    error: str = "relative",
    weights: Optional[Mapping[str, float]] = None,
    density: Optional[float] = None,
    relative_permittivity: Optional[float] = None,
    vacuum_permittivity: Optional[float] = None,
    name: Optional[str] = None,
    out: Union[None, str, "os.PathLike[str]"] = None,
    force: bool = False,
) -> Dict[str, Any]:
    """Fits a hyperelastic law to measured curves, like ``deasim fit``.

    Each curve is a CSV file (header ``stretch,nominal_stress_pa``, or ``_kpa``,
    ``_mpa``), a pair ``(stretch, nominal_stress_pa)`` of sequences or arrays, or a
    two-column array. ``model``: ``neo-hookean``, ``mooney-rivlin``, ``yeoh``,
    ``gent`` or ``ogden:N`` (N = 1…4). ``error``: ``relative`` or ``absolute``.
    ``weights``: per mode (``{"equibiaxial": 2}``; each mode counts as its weight,
    whatever its number of points). With ``density`` and ``relative_permittivity``
    the result holds the material: ``material_file`` is a dict that
    ``simulate(material=...)`` takes; ``out`` (NAME.toml) writes the material file and
    NAME.fit.json, NAME.fit.csv, NAME.fit_curve.csv beside it.

    Returns the record of NAME.fit.json (``parameters`` with standard errors and 95 %
    intervals, ``modes`` with R² and RMS, ``shear_modulus_pa``, ``stability``,
    ``warnings``, ...) with ``model_stress`` (per mode, numpy arrays at the data's
    stretches). Its warnings (one mode only, no equibiaxial data, parameters the data
    do not determine, ...) are also issued as :class:`DeasimWarning`.
    """
    files, arrays = [], []
    for mode, curve in (("uniaxial", uniaxial), ("equibiaxial", equibiaxial), ("pure-shear", pure_shear)):
        if curve is None:
            continue
        if isinstance(curve, (str, os.PathLike)):
            files.append((mode, os.fspath(curve)))
            continue
        try:
            a = np.asarray(curve, dtype=float)
        except (TypeError, ValueError) as e:
            raise DeasimError(
                f"{mode}: cannot use this curve: expected (stretch, nominal_stress_pa) as two "
                f"sequences of numbers of one length, or a two-column array ({e})"
            ) from None
        if a.ndim == 2 and a.shape[0] == 2:
            stretch, stress = a[0], a[1]
        elif a.ndim == 2 and a.shape[1] == 2:
            stretch, stress = a[:, 0], a[:, 1]
        else:
            raise DeasimError(
                f"{mode}: cannot use an array of shape {a.shape}: expected (stretch, nominal_stress_pa) "
                "as two sequences or a two-column array"
            )
        arrays.append((mode, stretch.tolist(), stress.tolist()))
    w = []
    for k, v in (weights or {}).items():
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise DeasimError(f"weights: cannot use {k}={v!r}: a weight is a finite number >= 0")
        w.append((str(k), float(v)))
    if not isinstance(model, str):
        raise DeasimError(f"model: cannot use {model!r}: expected a name such as \"ogden:2\" or \"neo-hookean\"")
    if not isinstance(error, str):
        raise DeasimError(f"error: cannot use {error!r}: expected \"relative\" or \"absolute\"")
    density = _real("density", density)
    relative_permittivity = _real("relative_permittivity", relative_permittivity)
    vacuum_permittivity = _real("vacuum_permittivity", vacuum_permittivity)
    record = _core.fit(
        files, arrays, model, error, w, density, relative_permittivity, vacuum_permittivity, name,
        None if out is None else os.fspath(out), force,
    )
    record["model_stress"] = {k: np.asarray(v) for k, v in record["model_stress"].items()}
    _warn(record["warnings"])
    return record


def materials() -> List[Dict[str, Any]]:
    """The built-in materials (``deasim materials --json``)."""
    return _core.materials()


def material(spec: Material) -> Dict[str, Any]:
    """A material (preset name, material TOML file, or dict of its keys) resolved and
    checked, as the dicts of ``materials()``."""
    return _core.material(_plain(spec))


def case_keys() -> List[Dict[str, str]]:
    """Every case key: ``name``, SI ``unit``, ``default`` and ``meaning``."""
    return _core.case_keys()


class Acceptability:
    """An acceptability analysis (SMAA) of a study's ranking.

    Attributes:
        info: acceptability.json as a dict (the draws, the bounds, the noise, the
            directions).
        files: the three files' bytes by name.
    """

    def __init__(self, files: Dict[str, bytes]) -> None:
        import json

        self.files = files
        self.info: Dict[str, Any] = json.loads(files["acceptability.json"])

    @property
    def table(self) -> "Any":
        """acceptability.csv as a pandas DataFrame: each value's probability of
        ranking first, its mean rank and central weights; needs pandas."""
        return _read_csv_frame(self.files["acceptability.csv"], "Acceptability.table")

    @property
    def ranks(self) -> "Any":
        """rank_acceptability.csv as a pandas DataFrame: each value's whole rank
        distribution; needs pandas."""
        return _read_csv_frame(self.files["rank_acceptability.csv"], "Acceptability.ranks")

    def __repr__(self) -> str:
        return f"<deasim.Acceptability of {self.info.get('samples')} weight draws>"


class Study:
    """A study's results: ``cases`` (the rows of cases.csv as dicts) and the
    radar-chart ranking of the paper's design method."""

    def __init__(self, core: "_core.StudyResult") -> None:
        self._core = core
        self._cases: Optional[List[Dict[str, Any]]] = None

    @property
    def name(self) -> str:
        """The study's name (with the settings laid on its baseline)."""
        return self._core.name

    @property
    def folder(self) -> Optional[str]:
        """The result folder, when the study was run into one (``out=``)."""
        f = self._core.folder
        return None if f is None else os.fspath(f)

    @property
    def cases(self) -> List[Dict[str, Any]]:
        """The rows of cases.csv, by case id: column → value (SI; None for an empty
        number cell: no settling within the run, an invalid case's results; "" for an
        empty text cell, such as the ``reason`` of a case without caveats)."""
        if self._cases is None:
            self._cases = self._core.cases()
        return self._cases

    def __len__(self) -> int:
        return len(self._core)

    def cases_csv(self) -> bytes:
        """The bytes of cases.csv."""
        return self._core.cases_csv()

    def to_pandas(self) -> "Any":
        """The cases as a pandas DataFrame, columns in cases.csv's order, typed by the
        file's format whatever the data (also for a study whose cases all failed, or
        none): ``case_id`` int64; every number float64 (NaN for an empty cell: no
        settling within the run, an invalid case's results); the text columns
        categorical (``""`` for an empty cell), but ``reason`` (free text, ``str``).
        Needs pandas."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Study.to_pandas() needs pandas: pip install pandas") from e
        names, text = _core.case_columns()
        text_columns = set(text)
        rows = self.cases
        data: Dict[str, Any] = {}
        for name in names:
            values = [r[name] for r in rows]
            if name == "case_id":
                data[name] = np.array(values, dtype=np.int64)
            elif name == "reason":
                data[name] = pd.Series(["" if v is None else v for v in values], dtype=object)
            elif name in text_columns:
                data[name] = pd.Categorical(["" if v is None else v for v in values])
            else:
                data[name] = np.array([math.nan if v is None else v for v in values], dtype=np.float64)
        return pd.DataFrame(data, columns=names)

    def ranking(
        self,
        weights: Optional[Mapping[str, Value]] = None,
        directions: Optional[Mapping[str, str]] = None,
        modulator: Optional[float] = None,
        out: Union[None, str, "os.PathLike[str]"] = None,
        force: bool = False,
    ) -> Dict[str, List[Dict[str, Any]]]:
        """The full ranking of ``deasim rank``: ``ranking`` (ranking.csv's rows),
        ``comprehensive`` and ``parameter_influence``; with ``out`` it also writes the
        four ranking files there. See :meth:`rank` for the arguments."""
        return self._core.rank(
            None if weights is None else dict(weights),
            None if directions is None else dict(directions),
            _real("modulator", modulator),
            None if out is None else os.fspath(out),
            force,
        )

    def rank(
        self,
        weights: Optional[Mapping[str, Value]] = None,
        directions: Optional[Mapping[str, str]] = None,
        modulator: Optional[float] = None,
    ) -> List[Dict[str, Any]]:
        """The ranking rows of ``deasim rank`` (ranking.csv), best first.

        ``weights`` maps indicators (``As``, ``Mp``, ``Ts``, ``lambda_max``,
        ``lambda_min``) to weights ≥ 0 (default 1 each); ``directions`` maps them to
        ``"max"`` or ``"min"`` (default: As and λmax larger-is-better, the others
        smaller); ``modulator`` ranks the ``[modulate]`` repeat at that pre-stretch.
        """
        return self.ranking(weights, directions, modulator)["ranking"]

    def acceptability(
        self,
        weight_samples: Optional[int] = None,
        *,
        seed: int = 1,
        weight_bounds: Optional[Mapping[str, Tuple[Optional[float], Optional[float]]]] = None,
        indicator_noise: Optional[float] = None,
        directions: Optional[Mapping[str, str]] = None,
        modulator: Optional[float] = None,
        out: Union[None, str, "os.PathLike[str]"] = None,
        force: bool = False,
    ) -> "Acceptability":
        """The acceptability analysis (SMAA) of ``deasim rank --weight-samples``: the
        ranking under ``weight_samples`` weight vectors (default 10000) drawn
        uniformly from the simplex, from ``seed``, within ``weight_bounds``
        (indicator → (lo, hi), None for an open end: ``{"As": (0.1, 0.5)}``), with
        relative Gaussian ``indicator_noise`` on every indicator (0.05: 5 %);
        ``directions`` and ``modulator`` as for :meth:`rank`. With ``out`` it writes
        acceptability.csv, rank_acceptability.csv and acceptability.json there, the
        CLI's bytes."""
        def end(x: Optional[float]) -> str:
            return "" if x is None else repr(float(x))

        bounds = ",".join(f"{k}={end(lo)}..{end(hi)}" for k, (lo, hi) in (weight_bounds or {}).items())
        files = self._core.acceptability(
            None if weight_samples is None else _count("weight_samples", weight_samples),
            _count("seed", seed),
            bounds,
            _real("indicator_noise", indicator_noise),
            None if directions is None else dict(directions),
            _real("modulator", modulator),
            None if out is None else os.fspath(out),
            _flag("force", force),
        )
        return Acceptability(files)

    def sensitivity(self) -> Optional[List[Dict[str, Any]]]:
        """The Sobol' indices or Morris statistics of a sensitivity study
        (``[vary] mode = "sobol"`` or ``"morris"``): the rows of its sensitivity.csv,
        computed from the cases as ``deasim study`` computes them — ``indicator``,
        ``parameter``, then ``S1``, ``S1_conf``, ``ST``, ``ST_conf``, ``samples_used``,
        ``samples`` (Sobol') or ``mu``, ``mu_star``, ``sigma``, ``mu_star_conf``,
        ``effects_used``, ``trajectories`` (Morris); an undefined index (an output that
        does not vary) is NaN. None for the other kinds of study."""
        data = self._core.sensitivity_csv()
        if data is None:
            return None
        rows = []
        for row in csv.DictReader(io.StringIO(data.decode())):
            out: Dict[str, Any] = {}
            for k, v in row.items():
                if k in ("indicator", "parameter"):
                    out[k] = v
                elif k in ("samples_used", "samples", "effects_used", "trajectories"):
                    out[k] = int(v)
                else:
                    out[k] = float(v) if v else math.nan
            rows.append(out)
        return rows

    def __getstate__(self) -> Dict[str, Any]:
        return {
            "name": self.name,
            "records": self._core.records_json(),
            "folder": self._core.folder,
            "sampling": self._core.sampling_json(),
        }

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self._core = _core.StudyResult.restore(
            state["name"], state["records"], state["folder"], state.get("sampling")
        )
        self._cases = None

    def __repr__(self) -> str:
        where = f" in {self.folder}" if self.folder else ""
        return f"<deasim.Study {self.name!r}: {len(self)} cases{where}>"


@_case_keywords()
def critical_amplitude(
    config: Union[None, str, "os.PathLike[str]"] = None,
    *,
    scan_points: int = 16,
    amplitude_tolerance: float = 1e-4,
    out: Union[None, str, "os.PathLike[str]"] = None,
    force: bool = False,
    **settings: Unpack[CaseSettings],
) -> Dict[str, Any]:
    """The critical amplitude of a drive, like ``deasim simulate --critical-amplitude``:
    the smallest V0 (one-eighth model; 2·V0 across the film) up to the case's
    ``voltage`` whose run pulls in, found by a scan of ``scan_points`` amplitudes
    (1 to 1000) and bisection to the relative ``amplitude_tolerance``.

    Returns critical_amplitude.json's record as a dict: ``critical_amplitude_v``
    (None: none up to the bound), ``survives_v``, ``pulls_in_v``, ``pull_in_time_s``,
    the scan (``scan_amplitudes_v``, ``scan_pulled_in``), ``runs``,
    ``static_pull_in_voltage_v``, ``dynamic_pull_in_voltage_v`` (a step's) and the
    resolved ``case``; with ``out`` it also writes the file there (``force`` replaces an
    earlier run's files). Case keywords as :func:`simulate`'s.
    """
    inputs = (_settings(settings), _config(config, "critical_amplitude"))
    return _core.critical_amplitude(
        *inputs,
        _count("scan_points", scan_points),
        _required_real("amplitude_tolerance", amplitude_tolerance),
        None if out is None else os.fspath(out),
        _flag("force", force),
    )


class RegimeSweep:
    """The regimes of a sweep (what ``deasim bifurcation`` or ``deasim regime-map``
    writes).

    Attributes:
        record: bifurcation.json or regime_map.json as a dict (the axes, the counts
            of each regime, the chaotic ranges, the resolved case of the first point).
        files: the CSV files' bytes by name (``bifurcation.csv`` with the
            stroboscopic samples and ``bifurcation_points.csv`` with each point's
            regime and exponent; or ``regime_map.csv``).
    """

    def __init__(self, result: Dict[str, Any]) -> None:
        self.record: Dict[str, Any] = result.pop("record")
        self.files: Dict[str, bytes] = result

    def to_pandas(self, name: Optional[str] = None) -> "Any":
        """A CSV file (default: the points, ``bifurcation_points.csv`` or
        ``regime_map.csv``) as a pandas DataFrame; needs pandas."""
        if name is None:
            name = "bifurcation_points.csv" if "bifurcation_points.csv" in self.files else "regime_map.csv"
        if name not in self.files:
            raise DeasimError(f"name: cannot use {name!r}: expected one of {sorted(self.files)}")
        return _read_csv_frame(self.files[name], "RegimeSweep.to_pandas()")

    def __repr__(self) -> str:
        counts = ", ".join(f"{c['points']} {c['regime']}" for c in self.record.get("regimes", []))
        return f"<deasim.RegimeSweep {self.record.get('command')}: {counts}>"


@_case_keywords()
def bifurcation(
    vary: str,
    start: Value,
    stop: Value,
    points: int,
    *,
    scale: str = "linear",
    periods: int = 64,
    config: Union[None, str, "os.PathLike[str]"] = None,
    out: Union[None, str, "os.PathLike[str]"] = None,
    force: bool = False,
    **settings: Unpack[CaseSettings],
) -> RegimeSweep:
    """A bifurcation diagram, like ``deasim bifurcation``: the regime (periodic,
    quasi-periodic, chaotic, ...) and the stroboscopic samples λ(jT) of the case over
    ``points`` values of the key ``vary`` from ``start`` to ``stop`` (``scale``
    ``"linear"`` or ``"log"``), the last ``periods`` drive periods of each run kept.
    Case keywords (not ``vary`` itself) as :func:`simulate`'s, on top of the case
    file ``config``; ``out`` writes the CLI's three files there."""
    return RegimeSweep(
        _core.bifurcation(
            _settings(settings), _config(config, "bifurcation"), vary, _plain(start), _plain(stop),
            _count("points", points), scale, _count("periods", periods),
            None if out is None else os.fspath(out), _flag("force", force),
        )
    )


@_case_keywords()
def regime_map(
    x: str,
    x_range: Tuple[Value, Value],
    x_points: int,
    y: str,
    y_range: Tuple[Value, Value],
    y_points: int,
    *,
    x_scale: str = "linear",
    y_scale: str = "linear",
    config: Union[None, str, "os.PathLike[str]"] = None,
    out: Union[None, str, "os.PathLike[str]"] = None,
    force: bool = False,
    **settings: Unpack[CaseSettings],
) -> RegimeSweep:
    """A regime map, like ``deasim regime-map``: the regime and largest Lyapunov
    exponent of the case over the grid of ``x`` (``x_points`` values over
    ``x_range``) and ``y`` (likewise), x outermost. Case keywords (not ``x`` or
    ``y``) as :func:`simulate`'s, on top of ``config``; ``out`` writes the CLI's two
    files there."""
    xr, yr = _pair("x_range", x_range), _pair("y_range", y_range)
    return RegimeSweep(
        _core.regime_map(
            _settings(settings), _config(config, "regime_map"), x, xr, _count("x_points", x_points), x_scale,
            y, yr, _count("y_points", y_points), y_scale, None if out is None else os.fspath(out),
            _flag("force", force),
        )
    )


class Envelope:
    """A failure envelope (what ``deasim envelope`` writes): for each pre-stretch λp,
    the voltage V0 (one-eighth model, V; 2·V0 across the film) at which each limit is
    first reached, NaN where it is not reached below the range's end.

    Attributes:
        prestretch: λp, read-only float64 array.
        static_pull_in_v, static_breakdown_v, static_rupture_v, static_allowable_v:
            a slow ramp's limits and the lowest of them, V.
        dynamic_pull_in_v, step_breakdown_v, step_rupture_v, step_tension_loss_v,
            step_allowable_v: a step's limits from the pre-stretched state and the
            lowest of them, V.
        record: envelope.json as a dict (the material with its limits, H0, the
            preload, the ranges).
    """

    prestretch: np.ndarray
    static_pull_in_v: np.ndarray
    static_breakdown_v: np.ndarray
    static_rupture_v: np.ndarray
    static_allowable_v: np.ndarray
    dynamic_pull_in_v: np.ndarray
    step_breakdown_v: np.ndarray
    step_rupture_v: np.ndarray
    step_tension_loss_v: np.ndarray
    step_allowable_v: np.ndarray

    COLUMNS = (
        "prestretch",
        "static_pull_in_v",
        "static_breakdown_v",
        "static_rupture_v",
        "static_allowable_v",
        "dynamic_pull_in_v",
        "step_breakdown_v",
        "step_rupture_v",
        "step_tension_loss_v",
        "step_allowable_v",
    )

    def __init__(self, result: Dict[str, Any]) -> None:
        for name in self.COLUMNS:
            a = result.pop(name)
            a.flags.writeable = False
            setattr(self, name, a)
        self.record: Dict[str, Any] = result

    def columns(self) -> Dict[str, np.ndarray]:
        """envelope.csv's columns by name, in the file's order."""
        return {name: getattr(self, name) for name in self.COLUMNS}

    def to_pandas(self) -> "Any":
        """envelope.csv as a pandas DataFrame (float64 columns, NaN: not reached); needs
        pandas."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Envelope.to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame(self.columns())

    def __repr__(self) -> str:
        return f"<deasim.Envelope {len(self.prestretch)} pre-stretches of {self.record['material']['name']}>"


def envelope(
    material: Optional[Material] = None,
    *,
    preload: Optional[str] = None,
    thickness: Optional[Value] = None,
    film_thickness: Optional[Value] = None,
    prestretch_range: Tuple[Value, Value] = (1, 4),
    points: int = 61,
    voltage_range: Tuple[Value, Value] = (0, "30kV"),
    breakdown_field: Optional[Value] = None,
    breakdown_field_exponent: Optional[Value] = None,
    rupture_stretch: Optional[Value] = None,
    out: Union[None, str, "os.PathLike[str]"] = None,
    force: bool = False,
) -> Envelope:
    """The failure envelope of a film in the (λp, V0) plane, like ``deasim envelope``.

    Parameters
    ----------
    material : str, path or dict, default VHB4910
        The film (its breakdown_field, breakdown_field_exponent and rupture_stretch
        are the limits).
    preload : str, default dead-load
        ``"dead-load"`` or ``"released"``.
    thickness, film_thickness : float or str (m), default 1mm (2mm)
        H0, or the whole film's 2·H0 (voltages scale with it).
    prestretch_range : (from, to), default (1, 4)
        The pre-stretches λp (≥ 1), ``points`` of them evenly (2 to 2000).
    voltage_range : (from, to), V, default (0, "30kV")
        V0 (one-eighth model); a limit beyond ``to`` is not reported.
    breakdown_field, breakdown_field_exponent, rupture_stretch : optional
        E_B0 (V/m, true field), k of E_B = E_B0·λ^(−k), the in-plane rupture stretch,
        instead of the material's.
    out : path, optional
        Writes envelope.csv and envelope.json there (the CLI's bytes); ``force``
        replaces an earlier envelope's files.

    Returns
    -------
    Envelope
    """
    settings = _settings(dict(material=material, preload=preload, thickness=thickness, film_thickness=film_thickness))
    lp = _pair("prestretch_range", prestretch_range)
    volts = _pair("voltage_range", voltage_range)
    result = _core.envelope(
        settings,
        lp[0],
        lp[1],
        _count("points", points),
        volts[0],
        volts[1],
        _plain(breakdown_field),
        _plain(breakdown_field_exponent),
        _plain(rupture_stretch),
        None if out is None else os.fspath(out),
        _flag("force", force),
    )
    return Envelope(result)


def _pair(name: str, value: Any) -> Tuple[Any, Any]:
    """A (from, to) pair of numbers or strings with units."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence) or len(value) != 2:
        raise DeasimError(f"{name}: cannot use {value!r}: expected (from, to), e.g. (1, 4) or (0, \"30kV\")")
    return (_plain(value[0]), _plain(value[1]))


class Optimization:
    """An optimisation's results (what ``deasim optimize`` writes).

    Attributes:
        folder: the result folder (None when ``optimize`` ran without ``out``).
        problem: optimize.json as a dict (objectives, constraints, factors, NSGA-II
            settings).
        evaluations_csv, pareto_csv: the bytes of evaluations.csv (every design, by
            case id) and pareto.csv (the front, by the first objective, best first).
    """

    def __init__(self, folder: str, keep: bool) -> None:
        import json

        self.folder: Optional[str] = folder if keep else None
        with open(os.path.join(folder, "optimize.json"), encoding="utf-8") as f:
            self.problem: Dict[str, Any] = json.load(f)
        with open(os.path.join(folder, "evaluations.csv"), "rb") as f:
            self.evaluations_csv: bytes = f.read()
        with open(os.path.join(folder, "pareto.csv"), "rb") as f:
            self.pareto_csv: bytes = f.read()

    @property
    def pareto(self) -> "Any":
        """pareto.csv as a pandas DataFrame (the front, best first by the first
        objective); needs pandas."""
        return _read_csv_frame(self.pareto_csv, "Optimization.pareto")

    @property
    def evaluations(self) -> "Any":
        """evaluations.csv as a pandas DataFrame (every design); needs pandas."""
        return _read_csv_frame(self.evaluations_csv, "Optimization.evaluations")

    def __repr__(self) -> str:
        fronts = self.pareto_csv.count(b"\n") - 1
        return f"<deasim.Optimization {self.problem.get('name')!r}: {fronts} designs on the front>"


def _read_csv_frame(data: bytes, what: str) -> "Any":
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(f"{what} needs pandas: pip install pandas") from e
    return pd.read_csv(io.BytesIO(data))


@_case_keywords(note="The defaults are simulate's; the designs run at rtol 1e-10 and atol 1e-12 unless the problem sets them.")
def optimize(
    problem: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    out: Union[None, str, "os.PathLike[str]"] = None,
    *,
    threads: Optional[int] = None,
    resume: bool = False,
    force: bool = False,
    max_cases: Optional[int] = None,
    progress: Optional[Progress] = None,
    **settings: Unpack[CaseSettings],
) -> Optimization:
    """Pareto design by NSGA-II, like ``deasim optimize``.

    ``problem`` is a path to an optimisation TOML file (``[baseline]``, ``[optimize]``
    objectives, constraints, population, generations, seed; ``[vary]`` ranges and
    lists) or a dict of its keys. Case keywords are set on top of its baseline for
    every design (a key it varies is refused). ``out``: the result folder, written
    exactly as ``deasim optimize --out`` writes it (``resume=True`` continues an
    interrupted run, ``force=True`` replaces an earlier one); without it the run
    goes to a temporary folder that is removed. ``threads``: worker threads (None:
    all cores; results do not depend on it). ``max_cases``: the most evaluations
    (population × generations) to run. ``progress(done, total)`` is called as
    evaluations finish. Ctrl-C stops it, the journal kept.
    """
    import tempfile

    source: Any = os.fspath(problem) if isinstance(problem, (str, os.PathLike)) else problem
    if not isinstance(source, (str, Mapping)):
        raise DeasimError(
            f"problem: cannot use {problem!r}: expected a path to an optimisation TOML file or a dict of its keys"
        )
    if isinstance(source, Mapping):
        source = dict(source)
    limit = _core.DEFAULT_MAX_CASES if max_cases is None else _count("max_cases", max_cases, 1)

    def run(folder: str) -> None:
        _core.optimize(
            source, _settings(settings), folder, _threads(threads), _flag("resume", resume),
            _flag("force", force), limit, progress,
        )

    if out is not None:
        run(os.fspath(out))
        return Optimization(os.fspath(out), keep=True)
    with tempfile.TemporaryDirectory(prefix="deasim-optimize-") as tmp:
        folder = os.path.join(tmp, "optimize")
        run(folder)
        return Optimization(folder, keep=False)


@_case_keywords(note="The defaults are simulate's; a study's cases run at rtol 1e-10 and atol 1e-12 unless the study sets them.")
def run_study(
    study: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    out: Union[None, str, "os.PathLike[str]"] = None,
    threads: Optional[int] = None,
    client: Any = None,
    resume: bool = False,
    force: bool = False,
    save_trajectories: bool = False,
    max_cases: Optional[int] = None,
    chunk_size: Optional[int] = None,
    progress: Optional[Progress] = None,
    **settings: Unpack[CaseSettings],
) -> Study:
    """Runs a parameter study, like ``deasim study``.

    ``study`` is ``"paper"`` (the paper's Table A1 study; ``preload="released"``
    chooses its other mode), a path to a study TOML file, or a dict of that file's
    keys. Keywords beyond the named ones are case keys set on top of the study's
    baseline (a key the study varies is refused).

    ``out``: a result folder, written exactly as ``deasim study --out`` writes it
    (journaled as cases finish: ``resume=True`` continues an interrupted run;
    ``force=True`` replaces an earlier run's files). Without ``out`` nothing is
    written. ``threads``: worker threads (None: all cores; with ``client``: threads
    per Dask task, default 1). ``client``: a ``dask.distributed.Client``: chunks of
    ``chunk_size`` cases run on its workers (each with deasim installed) and the
    result is bit for bit the local one. ``progress(done, total)`` is called as cases
    finish. Ctrl-C stops the run (``KeyboardInterrupt``; with ``out`` the finished
    cases are kept for ``resume=True``).
    """
    resume = _flag("resume", resume)
    force = _flag("force", force)
    save_trajectories = _flag("save_trajectories", save_trajectories)
    if resume and out is None:
        raise DeasimError("resume=True needs out=: the folder of the run to continue")
    if save_trajectories and out is None:
        raise DeasimError("save_trajectories=True needs out=: the folder to write cases/ID/ into")
    if save_trajectories and client is not None:
        raise DeasimError("save_trajectories=True runs locally only: leave out client=")
    _threads(threads)
    _callable("progress", progress)
    if max_cases is not None:
        _count("max_cases", max_cases, 1)
    if client is not None and not hasattr(client, "submit"):
        raise DeasimError(
            f"client: cannot use {client!r}: expected a dask.distributed.Client "
            "(e.g. Client(\"tcp://scheduler:8786\")), not its address"
        )
    source = _plain(study)
    planned = _core.PlannedStudy.new(
        dict(source) if isinstance(source, Mapping) else source,
        _settings(settings),
        _core.DEFAULT_MAX_CASES if max_cases is None else max_cases,
    )
    _warn(planned.warnings())
    folder = None if out is None else os.fspath(out)
    if client is not None:
        from ._dask import run_on_client

        core = run_on_client(
            planned,
            client,
            out=folder,
            resume=resume,
            force=force,
            threads=_threads(threads, default=1),
            chunk_size=chunk_size,
            progress=progress,
        )
    elif folder is None:
        core = planned.run(_threads(threads), progress)
    else:
        planned.check_memory(_threads(threads))
        opened = planned.open_folder(folder, resume, force)
        core = opened.run(_threads(threads), save_trajectories, progress)
    return Study(core)


def read_study(folder: Union[str, "os.PathLike[str]"]) -> Study:
    """The results of a study folder written before (``deasim study`` or
    ``run_study(out=...)``), from its cases.csv."""
    return Study(_core.read_study(os.fspath(folder)))
