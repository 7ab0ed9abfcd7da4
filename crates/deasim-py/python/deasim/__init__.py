"""deasim: dynamic design of pre-stretched dielectric elastomer actuators (DEAs).

The deasim engine (Rust) for Python: the lumped dynamic model of an equi-biaxially
pre-stretched dielectric elastomer film of Wu, Cole & Wongratanaphisan (Actuators
2026, 15, 252), with its solvers, performance indicators, spectra, statics and
parameter studies, exactly as the ``deasim`` command line computes them: the same
inputs give the same bits. Nothing is re-implemented in Python; every computation
runs with the GIL released.

Conventions
-----------
Units
    SI: a plain number is SI, a string may carry a unit (``"40mm"``, ``"10kV"``).
Whole film or one-eighth model
    The model is one eighth of the film. ``length``, ``thickness`` and ``voltage``
    are the paper's L0, H0 and V0: the half side, the half thickness and the
    voltage across that half thickness (the field is V0/H0). ``film_length``,
    ``film_thickness`` and ``film_voltage`` are the whole film's 2·L0, 2·H0 and
    2·V0; give one of each pair. Outputs named with a unit suffix (``stroke_m``,
    ``current_a``, ``power_w``) are the whole film's.
Stretch
    λ (``lam``) is the thickness stretch h/(2·H0) against the undeformed film:
    λp⁻² at rest after the equi-biaxial pre-stretch λp.
Arguments
    The arguments that say what is computed (a case file, a study, a sweep's
    variable and range) may be given by position; every option is keyword-only.
    Each function's "Other Parameters" list every case key with its unit and
    default (:func:`case_keys` gives the same table).
Errors
    Bad input raises :class:`DeasimError` naming the key and the accepted values;
    plausibility caveats are issued as :class:`DeasimWarning`.

Examples
--------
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
    """A plausibility caveat: a value far outside the paper's ranges or a study's cost.

    Issued for a length typed as 40 meaning metres, a voltage beyond breakdown, a
    study or run estimated to take long, or a fit whose data do not determine a
    parameter. The computation goes ahead; ``deasim`` prints the same lines as
    ``warning:``. Turn them into errors with ``warnings.simplefilter("error",
    deasim.DeasimWarning)``.
    """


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


# numpydoc's sections that come after "Other Parameters", in its order.
_LATER_SECTIONS = ("Raises", "Warns", "Warnings", "See Also", "Notes", "References", "Examples")


def _sentence(text: str) -> str:
    """``text`` starting with a capital when it starts with an ordinary word
    ("sine or square" → "Sine or square"), unchanged when it starts with a symbol
    ("β of …", "k of …", "λp …"), which keeps its case."""
    return text[:1].upper() + text[1:] if re.match(r"[a-z]{2,}\b", text) else text


def _case_keywords(*skipped: str) -> Callable[[_F], _F]:
    """Lists every case key (``case_keys()``, but ``skipped``) in the decorated
    function's signature, as a keyword-only parameter defaulting to None (the
    baseline), and in its docstring's "Other Parameters" with its unit, default and
    meaning: what ``help()``, ``inspect.signature``, IDEs and the API reference show.
    Type checkers read the same keys from :class:`deasim._case.CaseSettings`."""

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
        section = ["Other Parameters", "----------------"]
        for k in keys:
            kind = _KEY_TYPES[k["kind"]][1]
            unit = "" if k["unit"] == "—" else f" ({k['unit']})"
            section.append(f"{k['name']} : {kind}{unit}, default {k['default']}")
            section.append(f"    {_sentence(_python_words(k['meaning']))}")
        lines = inspect.cleandoc(fn.__doc__ or "").splitlines()
        at = next(
            (i for i in range(len(lines) - 1) if lines[i] in _LATER_SECTIONS and set(lines[i + 1]) == {"-"}),
            len(lines),
        )
        head = lines[:at] + ([""] if at == len(lines) else [])
        tail = ([""] + lines[at:]) if at < len(lines) else []
        fn.__doc__ = "\n".join(head + section + tail) + "\n"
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
    """The whole film's physical outputs of a run, in SI units.

    Each value is an attribute named with its unit (indicators.json's ``physical``):
    ``film_thickness_m``, ``side_length_m``, ``stroke_m``, ``area_strain_percent``,
    ``capacitance_f``, ``charge_peak_c``, ``current_peak_a``, ``power_peak_w``,
    ``power_mean_w``, ``blocked_force_n``, ``free_stroke_m``, ... . The manual's
    "Units, physical outputs and loads" defines each.

    Parameters
    ----------
    values : mapping
        Name → value, as indicators.json's ``physical`` object.
    """

    def __init__(self, values: Mapping[str, Any]) -> None:
        self.__dict__.update(values)

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={v!r}" for k, v in self.__dict__.items())
        return f"Physical({inner})"

    def as_dict(self) -> Dict[str, Any]:
        """The values as a new dict, name → value (SI).

        Returns
        -------
        dict of str to float or None
            Name → value, SI.
        """
        return dict(self.__dict__)


class Simulation:
    """One run's results: what ``deasim simulate`` writes.

    Made by :func:`simulate` and :func:`simulate_many`; every array is a read-only
    float64 numpy array on the output grid (up to a failure, if the run failed).

    Parameters
    ----------
    core : deasim._core.Simulation
        The engine's result (not made by users).
    inputs : tuple
        The case keys and case file it ran from, kept so that a pickled copy can
        run again to :meth:`save`.

    Attributes
    ----------
    t, lam, dlam_dt, voltage : numpy.ndarray
        trajectory.csv's first columns: time (s), the thickness stretch λ, dλ/dt
        (1/s) and the drive V0 (V, one-eighth model: the film sees 2·V0).
    lam1, lam2 : numpy.ndarray or None
        The in-plane stretches of a biaxial run (``prestretch_y`` set), else None.
    electrode_voltage, current : numpy.ndarray or None
        Behind a source resistance (``source_resistance`` set): the electrodes'
        voltage (V, one-eighth convention like ``voltage``) and the source current
        (A, whole film); else None. An ideal source's current is
        ``columns()["current_a"]``.
    spectrum : tuple of numpy.ndarray
        ``(frequency_hz, amplitude)``: the single-sided amplitude spectrum of
        λ − mean (spectrum.csv's columns).
    indicators : dict
        indicators.json: As ``steady_amplitude``, Mp ``overshoot_percent``, Ts
        ``settling_time`` (s), ``lambda_max``, ``lambda_min``,
        ``natural_frequency_hz``, ``status``, the resolved ``case``, ... .
    status : str
        ``"ok"``, or how the run failed (``"collapsed"``, ``"diverged"``, ...).
    reason : str or None
        The status in words (None for a run within every limit).
    warnings : list of str
        Caveats of a completed run (an unresolved fixed step, an output grid that
        aliases the motion, a chaotic response).
    regime : str or None
        ``"periodic"``, ``"quasi_periodic"``, ``"chaotic"``, ``"steady"``,
        ``"transient"`` or ``"undetermined"``; None for a failed run or
        ``lyapunov="off"``. Details in ``indicators["regime_analysis"]``.
    lyapunov_exponent : float or None
        The largest Lyapunov exponent λ₁, 1/s (None: not estimated).
    strobes : tuple of numpy.ndarray or None
        ``(t, lam, dlam_dt)`` at every drive period t = jT (the stroboscopic
        section, stroboscopic.csv's columns), or None.
    physical : Physical or None
        The whole film's stroke, strain, capacitance, current, power and force
        (indicators.json's ``physical``); None for a biaxial run or one without
        indicators.

    See Also
    --------
    simulate : Runs one case.
    Simulation.to_pandas : The trajectory as a DataFrame.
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
        """The resolved case (SI units), as indicators.json's ``case``.

        Returns
        -------
        dict
            Every setting the run used, the defaults filled in.
        """
        case: Dict[str, Any] = self.indicators["case"]
        return case

    def save(self, out: Union[str, "os.PathLike[str]"], force: bool = False) -> List[str]:
        """Writes the run's files into a folder, the bytes of ``deasim simulate --out``.

        Parameters
        ----------
        out : str or os.PathLike
            The result folder (created if missing).
        force : bool, default False
            Replace an earlier run's files there; without it they are refused.

        Returns
        -------
        list of str
            The paths written: trajectory.csv, spectrum.csv, stroboscopic.csv (when
            the regime was analysed), indicators.json and manifest.json.

        Raises
        ------
        DeasimError
            The folder holds an earlier run (without ``force``) or cannot be written.

        Notes
        -----
        A copy that was pickled (e.g. returned by a Dask task) runs its case again
        first: runs are deterministic, so the files are the original's.
        """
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
        """The columns of trajectory.csv by the file's names, in its order.

        Returns
        -------
        dict of str to numpy.ndarray
            Float64 arrays: ``t``, ``lambda``, ``dlambda_dt``, ``voltage`` (one-eighth
            model), ``lambda_1``, ``lambda_2`` (biaxial), ``electrode_voltage`` (behind
            a source resistance) and, for an equi-biaxial run, the whole film's
            ``edge_displacement_m``, ``film_thickness_m``, ``area_strain_percent``,
            ``capacitance_f``, ``charge_c``, ``current_a`` and ``power_w`` (no current
            or power for a square wave behind an ideal source: its jumps are
            instantaneous).

        Notes
        -----
        The physical columns are computed on each call and not kept.
        """
        return dict(self._ensure_core().columns(self._trajectory()))

    def to_pandas(self) -> "Any":
        """The table of trajectory.csv as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            The columns of :meth:`columns`, float64.

        Raises
        ------
        ImportError
            pandas is not installed.
        """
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

    Every case key is a keyword (Other Parameters, below): a number in SI units or
    a string with a unit (``length="40mm"``, ``film_voltage="20kV"``,
    ``frequency=10``, ``preload="released"``, ``waveform="square"``,
    ``solver="rk4"``). ``material`` is a preset name (:func:`materials`), a
    material TOML file or a dict of its keys. A key not set takes the paper's
    baseline: VHB4910, λp = 1.6, an 80 mm × 80 mm × 2 mm film, 20 kV across it at
    10 Hz, sine, dead load.

    Parameters
    ----------
    config : str or os.PathLike, optional
        A case TOML file; the keywords override its keys.

    Returns
    -------
    Simulation
        The trajectory, spectrum, indicators, regime and whole-film outputs.

    Raises
    ------
    DeasimError
        A key is unknown, a value out of range or in the wrong unit, or two keys
        contradict each other (``voltage`` with ``film_voltage``).
    KeyboardInterrupt
        Ctrl-C stopped the run.

    Warns
    -----
    DeasimWarning
        A run estimated at more than 30 s is announced before it starts; a value
        far outside the paper's ranges, or a caveat of the result, after it.

    See Also
    --------
    simulate_many : Many cases in parallel.
    case_keys : The key table.

    Examples
    --------
    >>> r = deasim.simulate(film_voltage="20kV", frequency="10Hz")
    >>> r.status, r.regime
    ('ok', 'quasi_periodic')
    >>> f"stroke {r.physical.stroke_m * 1e3:.3f} mm, C {r.physical.capacitance_f * 1e9:.3f} nF"
    'stroke 0.346 mm, C 0.872 nF'
    """
    inputs = (_settings(settings), _config(config, "simulate"))
    # A run estimated at more than 30 s is announced before it starts, as the CLI does.
    note = _core.work_note(*inputs)
    if note is not None:
        _warn([note])
    core = _core.simulate(*inputs)
    _warn(core.case_warnings())
    return Simulation(core, inputs)


def simulate_many(cases: Sequence[Mapping[str, Any]], *, threads: Optional[int] = None) -> List[Simulation]:
    """Simulates many cases in parallel, bit for bit as :func:`simulate` one by one.

    Parameters
    ----------
    cases : sequence of dict
        Each case's keys, as :func:`simulate`'s keywords.
    threads : int, optional
        Worker threads, 0 to 4 × the cores (None or 0: all cores). The results do
        not depend on it.

    Returns
    -------
    list of Simulation
        In the order of ``cases``.

    Raises
    ------
    DeasimError
        A case is not a dict or has a bad key; every case is checked before any
        runs, and the message names the case's position.

    Examples
    --------
    >>> runs = deasim.simulate_many([{"voltage": v, "duration": 0.05} for v in ("2kV", "4kV")])
    >>> [r.status for r in runs]
    ['ok', 'ok']
    """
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
    """The dynamic regime of one case, without its indicator run.

    What ``deasim bifurcation`` computes per point: the stroboscopic section of the
    last drive periods and the largest Lyapunov exponent.

    Case keys as :func:`simulate`'s.

    Parameters
    ----------
    config : str or os.PathLike, optional
        A case TOML file; the keywords override its keys.

    Returns
    -------
    dict
        ``regime`` (str), ``largest_lyapunov_exponent_per_s`` (float or None),
        ``analysis`` (indicators.json's ``regime_analysis``: the exponent's 95 %
        half-width, the attractor's statistics, ...) and the stroboscopic samples
        ``strobe_t`` (s), ``strobe_lam``, ``strobe_dlam_dt`` (1/s), read-only numpy
        arrays.

    Raises
    ------
    DeasimError
        Bad case keys.
    """
    return _read_only(_core.analyse_regime(_settings(settings), _config(config, "regime")))


def prestress(material: Material, prestretch: Value) -> float:
    """The nominal equi-biaxial pre-stress s(λp) of a material, like ``deasim prestress``.

    Parameters
    ----------
    material : str, path or dict
        A preset name, a material TOML file or a dict of its keys.
    prestretch : float or str
        The equi-biaxial pre-stretch λp (≥ 1).

    Returns
    -------
    float
        The pre-stress s(λp), Pa (nominal: force per undeformed area).

    Examples
    --------
    >>> round(deasim.prestress("VHB4910", 1.6))
    558323
    """
    return _core.prestress(_plain(material), _plain(prestretch))


def prestretch_for_stress(material: Material, stress: Value) -> float:
    """The pre-stretch λp at which a material carries a nominal pre-stress.

    The inverse of :func:`prestress`.

    Parameters
    ----------
    material : str, path or dict
        A preset name, a material TOML file or a dict of its keys.
    stress : float or str
        The nominal pre-stress, Pa (or a string such as ``"558.32kPa"``).

    Returns
    -------
    float
        The pre-stretch λp.

    Raises
    ------
    DeasimError
        No pre-stretch carries the stress (a stress < 0, or beyond a limited
        material's reach).

    Examples
    --------
    >>> round(deasim.prestretch_for_stress("VHB4910", "558.32kPa"), 4)
    1.6
    """
    return _core.prestretch_for_stress(_plain(material), _plain(stress))


@_case_keywords()
def statics(*, curve: bool = False, curve_points: int = 2000, **settings: Unpack[CaseSettings]) -> Dict[str, Any]:
    """The static pull-in and natural frequency of a design, like ``deasim statics --json``.

    Case keys as :func:`simulate`'s; the statics use the material, pre-stretch,
    thickness, length and preload.

    Parameters
    ----------
    curve : bool, default False
        Also return the voltage–stretch curve.
    curve_points : int, default 2000
        The curve's points (≥ 2).

    Returns
    -------
    dict
        ``prestress_pa``, ``has_instability``, ``critical_voltage_v`` (V0, the
        static pull-in), ``critical_lambda``, ``dynamic_pull_in_voltage_v`` (a
        step's), ``natural_frequency_hz``, ``rest_lambda``, ``force_stroke``, ...;
        with ``curve=True`` also ``"curve"``: read-only numpy arrays ``lam``,
        ``field_v_per_m``, ``voltage_v`` and ``stable`` (the equilibria from rest
        towards thinner films).

    Examples
    --------
    >>> s = deasim.statics()
    >>> round(s["natural_frequency_hz"], 1) > 0
    True
    """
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
    """Sweeps the drive frequency up and down, like ``deasim frequency-response``.

    At each of ``points`` drive frequencies from ``start`` to ``stop`` the film runs
    ``periods`` drive periods from where the previous one left it, and As of the
    last period is measured. The film responds at 2f (the Maxwell stress goes as
    V²), so the linearised peak is at f = fₙ/2.

    Case keys as :func:`simulate`'s, but ``frequency`` and ``duration``: the
    sweep sets them.

    Parameters
    ----------
    start, stop : float or str, default "100Hz", "200Hz"
        The sweep's range, Hz.
    points : int, default 51
        Drive frequencies, evenly spaced (≥ 1).
    periods : float, default 60
        Drive periods run at each frequency.
    out : str or os.PathLike, optional
        Also write frequency_response.json and frequency_response.csv there.
    force : bool, default False
        Replace an earlier sweep's files in ``out``.

    Returns
    -------
    dict
        The record of frequency_response.json (``natural_frequency_hz``,
        ``expected_peak_drive_frequency_hz``, ``up_peak``, ``down_peak``,
        ``failed_points``, ``case``, ...) with frequency_response.csv's columns as
        read-only numpy arrays (``drive_frequency_hz``, ``up_amplitude``,
        ``down_amplitude``, ``up_center``, ``down_center``, ``up_restarted``,
        ``down_restarted``) and lists (``up_status``, ``down_status``).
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
    """Fits a hyperelastic law to measured stress–stretch curves, like ``deasim fit``.

    Parameters
    ----------
    uniaxial, equibiaxial, pure_shear : str, path, pair or array, optional
        A curve of each mode: a CSV file (header ``stretch,nominal_stress_pa``, or
        ``_kpa``, ``_mpa``), a pair ``(stretch, nominal_stress_pa)`` of sequences,
        or a two-column array. At least one.
    model : str, default "ogden:2"
        ``"neo-hookean"``, ``"mooney-rivlin"``, ``"yeoh"``, ``"gent"`` or
        ``"ogden:N"`` (N = 1…4).
    error : str, default "relative"
        ``"relative"`` or ``"absolute"`` residuals.
    weights : dict of str to float, optional
        Per mode (``{"equibiaxial": 2}``): each mode counts as its weight, whatever
        its number of points (default 1 each).
    density : float, optional
        The density, kg/m³; with ``relative_permittivity`` the result holds a material file.
    relative_permittivity, vacuum_permittivity : float, optional
        The relative permittivity εr (—) and ε0 (F/m, default 8.854e-12).
    name : str, optional
        The material's name (default: the file's stem, or "fitted").
    out : str or os.PathLike, optional
        NAME.toml: writes the material file and NAME.fit.json, NAME.fit.csv,
        NAME.fit_curve.csv beside it.
    force : bool, default False
        Replace earlier files at ``out``.

    Returns
    -------
    dict
        NAME.fit.json's record: ``parameters`` with standard errors and 95 %
        intervals, ``modes`` with R² and RMS, ``shear_modulus_pa``, ``stability``,
        ``warnings``, ``material_file`` (a dict that ``simulate(material=...)``
        takes, with ``density`` and ``relative_permittivity``), and
        ``model_stress`` (per mode, numpy arrays at the data's stretches, Pa).

    Raises
    ------
    DeasimError
        A curve that cannot be read, too few points for the model, an unknown
        model or mode.

    Warns
    -----
    DeasimWarning
        One mode only, no equibiaxial data, parameters the data do not determine.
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
    """The built-in materials, like ``deasim materials --json``.

    Returns
    -------
    list of dict
        Each with ``name``, the law and its parameters, ``density``,
        ``relative_permittivity``, ... (SI).
    """
    return _core.materials()


def material(spec: Material) -> Dict[str, Any]:
    """A material resolved and checked.

    Parameters
    ----------
    spec : str, path or dict
        A preset name, a material TOML file or a dict of its keys.

    Returns
    -------
    dict
        As the dicts of :func:`materials`.

    Raises
    ------
    DeasimError
        An unknown preset, a file that cannot be read, a bad key or value.
    """
    return _core.material(_plain(spec))


def case_keys() -> List[Dict[str, str]]:
    """Every case key, as the manual's key table.

    Returns
    -------
    list of dict of str to str
        ``name``, SI ``unit`` ("—" for none), ``default``, ``meaning`` and
        ``kind`` (``"number"``, ``"count"``, ``"name"`` or ``"material"``).

    Examples
    --------
    >>> [k["name"] for k in deasim.case_keys()][:4]
    ['material', 'prestretch', 'prestretch_y', 'length']
    """
    return _core.case_keys()


class Acceptability:
    """An acceptability analysis (SMAA) of a study's ranking.

    Made by :meth:`Study.acceptability`: how each value ranks under weight vectors
    drawn at random, rather than under one chosen set of weights.

    Parameters
    ----------
    files : dict of str to bytes
        The files acceptability.csv, rank_acceptability.csv and
        acceptability.json, by name.

    Attributes
    ----------
    info : dict
        acceptability.json: the draws, the bounds, the noise, the directions.
    files : dict of str to bytes
        The three files' bytes by name, as ``deasim rank --weight-samples`` writes
        them.
    """

    def __init__(self, files: Dict[str, bytes]) -> None:
        import json

        self.files = files
        self.info: Dict[str, Any] = json.loads(files["acceptability.json"])

    @property
    def table(self) -> "Any":
        """The table of acceptability.csv as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            Each value's probability of ranking first, its mean rank and its central
            weights.
        """
        return _read_csv_frame(self.files["acceptability.csv"], "Acceptability.table")

    @property
    def ranks(self) -> "Any":
        """The table of rank_acceptability.csv as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            Each value's whole rank distribution: the probability of each rank.
        """
        return _read_csv_frame(self.files["rank_acceptability.csv"], "Acceptability.ranks")

    def __repr__(self) -> str:
        return f"<deasim.Acceptability of {self.info.get('samples')} weight draws>"


class Study:
    """A parameter study's results: what ``deasim study`` writes.

    Made by :func:`run_study` and :func:`read_study`. ``len(study)`` is its number
    of cases.

    Parameters
    ----------
    core : deasim._core.StudyResult
        The engine's result (not made by users).

    See Also
    --------
    Study.to_pandas : The cases as a DataFrame.
    Study.rank : The radar-chart ranking of the paper's design method.
    """

    def __init__(self, core: "_core.StudyResult") -> None:
        self._core = core
        self._cases: Optional[List[Dict[str, Any]]] = None

    @property
    def name(self) -> str:
        """The study's name (with the settings laid on its baseline).
"""
        return self._core.name

    @property
    def folder(self) -> Optional[str]:
        """The result folder, when the study was run into one (``out=``), else None.
"""
        f = self._core.folder
        return None if f is None else os.fspath(f)

    @property
    def cases(self) -> List[Dict[str, Any]]:
        """The rows of cases.csv, by case id, as dicts: column → value (SI).

        None marks an empty number cell (no settling within the run, an invalid case's
        results); "" an empty text cell, such as the ``reason`` of a case without
        caveats. :meth:`to_pandas` gives the same table typed.
        """
        if self._cases is None:
            self._cases = self._core.cases()
        return self._cases

    def __len__(self) -> int:
        return len(self._core)

    def cases_csv(self) -> bytes:
        """The bytes of cases.csv.

        Returns
        -------
        bytes
            The file ``deasim study --out`` writes, byte for byte.
        """
        return self._core.cases_csv()

    def to_pandas(self) -> "Any":
        """The cases as a pandas DataFrame, typed by cases.csv's format whatever the data.

        Returns
        -------
        pandas.DataFrame
            Columns in cases.csv's order: ``case_id`` int64; every number float64 (NaN
            for an empty cell: no settling within the run, an invalid case's results);
            the text columns categorical (``""`` for an empty cell), but ``reason``
            (free text, ``str``). The same dtypes for a study whose cases all failed,
            or that has none.

        Raises
        ------
        ImportError
            pandas is not installed.
        """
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
        *,
        directions: Optional[Mapping[str, str]] = None,
        modulator: Optional[float] = None,
        out: Union[None, str, "os.PathLike[str]"] = None,
        force: bool = False,
    ) -> Dict[str, List[Dict[str, Any]]]:
        """The full ranking of ``deasim rank``.

        Parameters
        ----------
        weights : dict of str to float, optional
            Indicator → weight, as for :meth:`rank`.
        directions : dict of str to str, optional
            Indicator → ``"max"`` or ``"min"``, as for :meth:`rank`.
        modulator : float, optional
            The ``[modulate]`` pre-stretch, as for :meth:`rank`.
        out : str or os.PathLike, optional
            Also write the four ranking files there (the CLI's bytes).
        force : bool, default False
            Replace earlier ranking files in ``out``.

        Returns
        -------
        dict of str to list of dict
            ``ranking`` (ranking.csv's rows, best first), ``comprehensive`` and
            ``parameter_influence``.
        """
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
        *,
        directions: Optional[Mapping[str, str]] = None,
        modulator: Optional[float] = None,
    ) -> List[Dict[str, Any]]:
        """The ranking rows of ``deasim rank`` (ranking.csv), best first.

        Parameters
        ----------
        weights : dict of str to float, optional
            Indicator (``As``, ``Mp``, ``Ts``, ``lambda_max``, ``lambda_min``) →
            weight ≥ 0 (default 1 each).
        directions : dict of str to str, optional
            Indicator → ``"max"`` or ``"min"`` (default: As and λmax larger-is-better,
            the others smaller).
        modulator : float, optional
            Rank the ``[modulate]`` repeat at this pre-stretch.

        Returns
        -------
        list of dict
            One row per parameter value: its score, the radar chart's area and the
            normalised indicators.

        Examples
        --------
        >>> st = deasim.run_study({"name": "v", "baseline": {"duration": "0.05s"},
        ...                        "vary": {"mode": "oat", "voltage": ["4kV", "8kV"]}})
        >>> len(st.rank(weights={"As": 2}))
        2
        """
        return self.ranking(weights, directions=directions, modulator=modulator)["ranking"]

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
        """The acceptability analysis (SMAA) of ``deasim rank --weight-samples``.

        Parameters
        ----------
        weight_samples : int, optional
            Weight vectors drawn uniformly from the simplex (default 10000).
        seed : int, default 1
            The draws' seed: the same seed, the same result.
        weight_bounds : dict of str to (float or None, float or None), optional
            Indicator → (lo, hi) bounds on its weight, None for an open end
            (``{"As": (0.1, 0.5)}``).
        indicator_noise : float, optional
            Relative Gaussian noise on every indicator (0.05: 5 %).
        directions : dict of str to str, optional
            Indicator → ``"max"`` or ``"min"``, as for :meth:`rank`.
        modulator : float, optional
            The ``[modulate]`` pre-stretch, as for :meth:`rank`.
        out : str or os.PathLike, optional
            Write acceptability.csv, rank_acceptability.csv and acceptability.json
            there (the CLI's bytes).
        force : bool, default False
            Replace earlier files in ``out``.

        Returns
        -------
        Acceptability
            The probabilities of each rank and the central weights.
        """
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
        """The Sobol' indices or Morris statistics of a sensitivity study.

        Computed from the cases as ``deasim study`` computes sensitivity.csv, for a
        study with ``[vary] mode = "sobol"`` or ``"morris"``.

        Returns
        -------
        list of dict or None
            The rows of sensitivity.csv: ``indicator``, ``parameter``, then ``S1``,
            ``S1_conf``, ``ST``, ``ST_conf``, ``samples_used``, ``samples`` (Sobol') or
            ``mu``, ``mu_star``, ``sigma``, ``mu_star_conf``, ``effects_used``,
            ``trajectories`` (Morris); an undefined index (an output that does not
            vary) is NaN. None for the other kinds of study.
        """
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
    """The critical amplitude of a drive, like ``deasim simulate --critical-amplitude``.

    The smallest V0 up to the case's ``voltage`` whose run pulls in, found by a scan
    and bisection.

    Case keys as :func:`simulate`'s.

    Parameters
    ----------
    config : str or os.PathLike, optional
        A case TOML file; the keywords override its keys.
    scan_points : int, default 16
        Amplitudes scanned before the bisection (1 to 1000).
    amplitude_tolerance : float, default 1e-4
        The bisection's relative tolerance.
    out : str or os.PathLike, optional
        Also write critical_amplitude.json there.
    force : bool, default False
        Replace an earlier run's files in ``out``.

    Returns
    -------
    dict
        The record of critical_amplitude.json: ``critical_amplitude_v`` (V0, one-eighth
        model: 2·V0 across the film; None: none up to the bound), ``survives_v``,
        ``pulls_in_v``, ``pull_in_time_s``, the scan (``scan_amplitudes_v``,
        ``scan_pulled_in``), ``runs``, ``static_pull_in_voltage_v``,
        ``dynamic_pull_in_voltage_v`` (a step's) and the resolved ``case``.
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
    """The regimes of a sweep: what ``deasim bifurcation`` or ``deasim regime-map`` writes.

    Made by :func:`bifurcation` and :func:`regime_map`.

    Parameters
    ----------
    result : dict
        The engine's record and files (not made by users).

    Attributes
    ----------
    record : dict
        bifurcation.json or regime_map.json: the axes, the counts of each regime,
        the chaotic ranges, the resolved case of the first point.
    files : dict of str to bytes
        The CSV files by name: ``bifurcation.csv`` (the stroboscopic samples) and
        ``bifurcation_points.csv`` (each point's regime and exponent), or
        ``regime_map.csv``.
    """

    def __init__(self, result: Dict[str, Any]) -> None:
        self.record: Dict[str, Any] = result.pop("record")
        self.files: Dict[str, bytes] = result

    def to_pandas(self, name: Optional[str] = None) -> "Any":
        """One of the sweep's CSV files as a pandas DataFrame.

        Parameters
        ----------
        name : str, optional
            The file (default: the points, ``bifurcation_points.csv`` or
            ``regime_map.csv``).

        Returns
        -------
        pandas.DataFrame
            The file's columns, as pandas reads them.

        Raises
        ------
        DeasimError
            ``name`` is not one of the sweep's ``files``.
        """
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
    """A bifurcation diagram, like ``deasim bifurcation``.

    The regime (periodic, quasi-periodic, chaotic, ...) and the stroboscopic samples
    λ(jT) of the case over the values of one key.

    Case keys as :func:`simulate`'s, on top of the case file ``config``.

    Parameters
    ----------
    vary : str
        The case key swept (not itself also given as a keyword).
    start, stop : float or str
        The range, in the key's unit (``"1kV"``, ``"12kV"``).
    points : int
        The values swept.
    scale : str, default "linear"
        ``"linear"`` or ``"log"`` spacing.
    periods : int, default 64
        The last drive periods of each run kept for the section.
    config : str or os.PathLike, optional
        A case TOML file under the keywords.
    out : str or os.PathLike, optional
        Write the CLI's three files there.
    force : bool, default False
        Replace an earlier sweep's files in ``out``.

    Returns
    -------
    RegimeSweep
        The record and the CLI's CSV files, each also as a DataFrame.
    """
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
    """A regime map, like ``deasim regime-map``.

    The regime and largest Lyapunov exponent of the case over the grid of two keys,
    ``x`` outermost.

    Case keys as :func:`simulate`'s, on top of the case file ``config``.

    Parameters
    ----------
    x : str
        The case key swept along the first (outer) axis; not also a keyword.
    x_range : (float or str, float or str)
        Its (from, to), in its unit.
    x_points : int
        The values along it.
    y : str
        The case key swept along the second axis; not also a keyword.
    y_range : (float or str, float or str)
        Its (from, to), in its unit.
    y_points : int
        The values along it.
    x_scale, y_scale : str, default "linear"
        ``"linear"`` or ``"log"`` spacing.
    config : str or os.PathLike, optional
        A case TOML file under the keywords.
    out : str or os.PathLike, optional
        Write the CLI's two files there.
    force : bool, default False
        Replace an earlier map's files in ``out``.

    Returns
    -------
    RegimeSweep
        The record and the CLI's CSV files, each also as a DataFrame.
    """
    xr, yr = _pair("x_range", x_range), _pair("y_range", y_range)
    return RegimeSweep(
        _core.regime_map(
            _settings(settings), _config(config, "regime_map"), x, xr, _count("x_points", x_points), x_scale,
            y, yr, _count("y_points", y_points), y_scale, None if out is None else os.fspath(out),
            _flag("force", force),
        )
    )


class Envelope:
    """A failure envelope: what ``deasim envelope`` writes.

    For each pre-stretch λp, the voltage V0 (one-eighth model, V; 2·V0 across the
    film) at which each limit is first reached, NaN where it is not reached below
    the range's end. Made by :func:`envelope`.

    Parameters
    ----------
    result : dict
        The engine's columns and record (not made by users).

    Attributes
    ----------
    prestretch : numpy.ndarray
        λp, read-only float64.
    static_pull_in_v, static_breakdown_v, static_rupture_v, static_allowable_v : numpy.ndarray
        A slow ramp's limits and the lowest of them, V.
    dynamic_pull_in_v, step_breakdown_v, step_rupture_v, step_tension_loss_v, step_allowable_v : numpy.ndarray
        A step's limits from the pre-stretched state and the lowest of them, V.
    record : dict
        envelope.json: the material with its limits, H0, the preload, the ranges.
    COLUMNS : tuple of str
        envelope.csv's column names, in its order.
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
        """The columns of envelope.csv by name, in the file's order.

        Returns
        -------
        dict of str to numpy.ndarray
            Read-only float64 arrays.
        """
        return {name: getattr(self, name) for name in self.COLUMNS}

    def to_pandas(self) -> "Any":
        """The table of envelope.csv as a pandas DataFrame.

        Returns
        -------
        pandas.DataFrame
            Float64 columns; NaN: the limit is not reached in the voltage range.
        """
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
    material : str, path or dict, default "VHB4910"
        The film; its ``breakdown_field``, ``breakdown_field_exponent`` and
        ``rupture_stretch`` are the limits.
    preload : str, default "dead-load"
        ``"dead-load"`` or ``"released"``.
    thickness, film_thickness : float or str, default 1 mm (2 mm)
        H0, or the whole film's 2·H0, m: voltages scale with it. Give one.
    prestretch_range : (float, float), default (1, 4)
        The pre-stretches λp (≥ 1).
    points : int, default 61
        Pre-stretches, evenly spaced over ``prestretch_range`` (2 to 2000).
    voltage_range : (float or str, float or str), default (0, "30kV")
        V0 (one-eighth model), V; a limit beyond its end is not reported.
    breakdown_field : float or str, optional
        E_B0, V/m (true field), instead of the material's.
    breakdown_field_exponent : float, optional
        The exponent k of E_B = E_B0·λ^(−k), instead of the material's.
    rupture_stretch : float, optional
        The in-plane rupture stretch, instead of the material's.
    out : str or os.PathLike, optional
        Write envelope.csv and envelope.json there (the CLI's bytes).
    force : bool, default False
        Replace an earlier envelope's files in ``out``.

    Returns
    -------
    Envelope
        The limits' voltages per pre-stretch, as arrays and a DataFrame.

    Raises
    ------
    DeasimError
        A bad range, count or limit, or ``thickness`` with ``film_thickness``.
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
    """An optimisation's results: what ``deasim optimize`` writes.

    Made by :func:`optimize`.

    Parameters
    ----------
    folder : str
        The result folder to read.
    keep : bool
        Whether the folder stays (False: a temporary folder, removed after).

    Attributes
    ----------
    folder : str or None
        The result folder (None when :func:`optimize` ran without ``out``).
    problem : dict
        optimize.json: objectives, constraints, factors, NSGA-II settings.
    evaluations_csv, pareto_csv : bytes
        evaluations.csv (every design, by case id) and pareto.csv (the front, best
        first by the first objective).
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
        """The table of pareto.csv as a pandas DataFrame: the front, best first by the first objective.

        Returns
        -------
        pandas.DataFrame
            The file's columns, as pandas reads them.
        """
        return _read_csv_frame(self.pareto_csv, "Optimization.pareto")

    @property
    def evaluations(self) -> "Any":
        """The table of evaluations.csv as a pandas DataFrame: every design evaluated, by case id.

        Returns
        -------
        pandas.DataFrame
            The file's columns, as pandas reads them.
        """
        return _read_csv_frame(self.evaluations_csv, "Optimization.evaluations")

    def __repr__(self) -> str:
        fronts = self.pareto_csv.count(b"\n") - 1
        return f"<deasim.Optimization {self.problem.get('name')!r}: {fronts} designs on the front>"


# Whole-number columns of deasim's CSV files (ids, counts, ranks); every other number
# is float64, whatever values a file happens to hold.
_INTEGER_COLUMNS = frozenset({"case_id", "generation", "design", "rank", "rank_given_weights"})
# Free-text columns: str, not categorical.
_FREE_TEXT_COLUMNS = frozenset({"reason", "note"})


def _read_csv_frame(data: bytes, what: str) -> "Any":
    """A CSV file of deasim's as a DataFrame, typed as :meth:`Study.to_pandas` types a
    study, whatever the data: ids and counts int64, every other number float64 (NaN
    for an empty cell), text categorical (``""`` for an empty cell), free text
    (``reason``, ``note``) ``str``."""
    try:
        import pandas as pd
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(f"{what} needs pandas: pip install pandas") from e
    frame = pd.read_csv(io.BytesIO(data))
    for name in frame.columns:
        column = frame[name]
        if name in _FREE_TEXT_COLUMNS:
            frame[name] = pd.Series([v if isinstance(v, str) else "" for v in column], dtype=object)
        elif pd.api.types.is_bool_dtype(column):
            continue
        elif pd.api.types.is_numeric_dtype(column):
            if not (name in _INTEGER_COLUMNS and pd.api.types.is_integer_dtype(column)):
                frame[name] = column.astype(np.float64)
        else:
            frame[name] = pd.Categorical(column.fillna(""))
    return frame


@_case_keywords()
def optimize(
    problem: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    *,
    out: Union[None, str, "os.PathLike[str]"] = None,
    threads: Optional[int] = None,
    resume: bool = False,
    force: bool = False,
    max_cases: Optional[int] = None,
    progress: Optional[Progress] = None,
    **settings: Unpack[CaseSettings],
) -> Optimization:
    """Pareto design by NSGA-II, like ``deasim optimize``.

    Case keys (as :func:`simulate`'s) are set on top of the problem's baseline for
    every design; a key it varies is refused.

    Parameters
    ----------
    problem : str, os.PathLike or dict
        An optimisation TOML file (``[baseline]``; ``[optimize]`` objectives,
        constraints, population, generations, seed; ``[vary]`` ranges and lists)
        or a dict of its keys.
    out : str or os.PathLike, optional
        The result folder, written as ``deasim optimize --out`` writes it. Without
        it the run goes to a temporary folder that is removed.
    threads : int, optional
        Worker threads (None: all cores). The results do not depend on it.
    resume : bool, default False
        Continue an interrupted run in ``out``.
    force : bool, default False
        Replace an earlier run in ``out``.
    max_cases : int, optional
        The most evaluations (population × generations) allowed.
    progress : callable, optional
        ``progress(done, total)``, called as evaluations finish.

    Returns
    -------
    Optimization
        The problem, the front and every evaluation.

    Raises
    ------
    DeasimError
        A bad problem, a varied key also given, a count over ``max_cases``.
    KeyboardInterrupt
        Ctrl-C stopped the run; with ``out`` the journal is kept for
        ``resume=True``.

    Notes
    -----
    The case keys' defaults are :func:`simulate`'s, but the designs run at
    rtol 1e-10 and atol 1e-12 unless the problem sets them.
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


@_case_keywords()
def run_study(
    study: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    *,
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

    Case keys (as :func:`simulate`'s) are set on top of the study's baseline; a
    key the study varies is refused.

    Parameters
    ----------
    study : str, os.PathLike or dict
        ``"paper"`` (the paper's Table A1 study; ``preload="released"`` chooses its
        other mode), a study TOML file, or a dict of its keys: ``"name"``,
        ``"baseline"`` (case keys) and ``"vary"`` (``"mode"``: ``"oat"``,
        ``"factorial"``, ``"list"``, ``"sobol"`` or ``"morris"``, then each varied
        key's values or range), as the manual's studies page describes.
    out : str or os.PathLike, optional
        A result folder, written as ``deasim study --out`` writes it, journaled as
        cases finish. Without it nothing is written.
    threads : int, optional
        Worker threads (None: all cores; with ``client``: threads per Dask task,
        default 1). The results do not depend on it.
    client : dask.distributed.Client, optional
        Run chunks of ``chunk_size`` cases on its workers (each with deasim
        installed); the result is bit for bit the local one.
    resume : bool, default False
        Continue an interrupted run in ``out``.
    force : bool, default False
        Replace an earlier run's files in ``out``.
    save_trajectories : bool, default False
        Also write each case's files into ``out/cases/ID/`` (local runs only).
    max_cases : int, optional
        The most cases allowed (default: the CLI's limit).
    chunk_size : int, optional
        Cases per Dask task (default: about four tasks per worker, at most 64
        cases each).
    progress : callable, optional
        ``progress(done, total)``, called as cases finish.

    Returns
    -------
    Study
        The cases, typed as a DataFrame, and their ranking.

    Raises
    ------
    DeasimError
        A bad study, a varied key also given, more cases than ``max_cases``, a
        folder that holds another run.
    KeyboardInterrupt
        Ctrl-C stopped the run; with ``out`` the finished cases are kept for
        ``resume=True``.

    Warns
    -----
    DeasimWarning
        The study's cost estimate, when it is long.

    Notes
    -----
    The case keys' defaults are :func:`simulate`'s, but a study's cases run at
    rtol 1e-10 and atol 1e-12 unless the study sets them.

    Examples
    --------
    >>> st = deasim.run_study({"name": "v", "baseline": {"duration": "0.05s"},
    ...                        "vary": {"mode": "oat", "voltage": ["4kV", "8kV"]}})
    >>> df = st.to_pandas()
    >>> df["value"].tolist(), df["voltage_v"].tolist()
    (['4kV', '8kV'], [4000.0, 8000.0])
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
    """The results of a study folder written before.

    Parameters
    ----------
    folder : str or os.PathLike
        A folder of ``deasim study --out`` or ``run_study(out=...)``.

    Returns
    -------
    Study
        The cases, typed as a DataFrame, and their ranking.
        Read from its cases.csv.

    Raises
    ------
    DeasimError
        The folder holds no study, or its files cannot be read.
    """
    return Study(_core.read_study(os.fspath(folder)))
