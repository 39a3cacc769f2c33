"""Compiled, cached, batched evaluation of one robot's joint-space terms, and the fast path.

The ``joint_space`` CasADi function (A, J, g, Gamma, H; docs/method.md, *Evaluating it fast*) is
generated as C and compiled together with the batch driver ``csrc/joint_space_driver.c``
into a cached shared library (:mod:`isodesign.native`). The cache key hashes what
the code depends on — the robot's geometry and inertia constants, the casadi version, the C
sources, the compiler flags — and *not* the torque bounds or any value that is an entry of
``p`` (rotor inertias, gear ratios, masses), so design variants share one binary.

The driver loops over the configurations on POSIX threads (called through ``ctypes``, which
releases the GIL) and, for 6-joint arms, turns each configuration's joint-space terms into the
operational terms at once (Gauss-Jordan inverse with partial pivoting, one-sided Jacobi
singular values of ``J``, the velocity forms), so no (N, K) intermediate array is formed.
Without a compiler, the interpreted function is ``map``-ped over chunks on threads with NumPy
buffers handed to CasADi without copies, and the operational terms come from NumPy.
"""

from __future__ import annotations

import ctypes
import functools
import os
import tempfile
import threading
import warnings
import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.layout import (
    OPERATIONAL_DOF,
    joint_space_sizes,
    joint_statics,
    split_joint_space,
    structure_key,
)
from isodesign.dynamics.operational import operational_terms
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.dynamics.terms import SINGULARITY_TOLERANCE, JointSpaceTerms, OperationalTerms
from isodesign.errors import ConfigError, ModelError
from isodesign.native import (
    CFunction,
    build_key,
    c_function,
    cache_directory,
    compiler,
    default_threads,
    ensure_library,
)

if TYPE_CHECKING:
    import casadi as ca

CHUNK = 4096
"""Configurations per mapped call of the fallback: bounds the working memory (about 17 MB for
6 joints)."""
DRIVER_SOURCE = "joint_space_driver.c"


def library_key(robot: RobotDescription, compiler_path: str) -> str:
    """Cache key of the compiled ``joint_space`` of ``robot`` (see the module docstring)."""
    return build_key(compiler_path, structure_key(robot))


def _translation_unit(robot: RobotDescription) -> dict[str, str]:
    """The generated ``joint_space`` followed by the driver, as one translation unit."""
    import casadi as ca

    from isodesign.dynamics.symbolic import build_symbolic_model

    function = build_symbolic_model(robot).joint_space
    with tempfile.TemporaryDirectory(prefix="isodesign-codegen-") as build:
        generator = ca.CodeGenerator("joint_space.c", {"with_header": False})
        generator.add(function)
        generator.generate(build + os.sep)
        generated = (Path(build) / "joint_space.c").read_text()
    text = f'{generated}\n#define ISO_N {robot.dof}\n#include "{DRIVER_SOURCE}"\n'
    return {"joint_space.c": text}


class _WarnOnce:
    """One warning per process that the interpreted dynamics are used."""

    def __init__(self) -> None:
        self._warned = False
        self._lock = threading.Lock()

    def __call__(self, reason: str) -> None:
        with self._lock:
            if self._warned:
                return
            self._warned = True
        warnings.warn(
            f"isodesign: using the interpreted dynamics (slower): {reason}",
            RuntimeWarning,
            stacklevel=3,
        )

    def reset(self) -> None:
        with self._lock:
            self._warned = False


warn_fallback = _WarnOnce()


def compiled_library(robot: RobotDescription) -> Path | None:
    """The shared library of ``robot``'s ``joint_space`` and its driver, compiled on a cache miss.

    None, with one warning per process that the interpreted function is used instead, when no C
    compiler is found or compilation fails.
    """
    path = compiler()
    if path is None:
        warn_fallback("no C compiler found (set CC or install gcc)")
        return None
    target = cache_directory() / f"joint_space_{library_key(robot, path)}.so"
    try:
        return ensure_library(target, lambda: _translation_unit(robot), path)
    except (ModelError, OSError) as error:
        warn_fallback(str(error))
        return None


def load_joint_space(robot: RobotDescription) -> tuple[ca.Function, Path | None]:
    """The compiled ``joint_space`` function and its library (:func:`compiled_library`), or the
    interpreted function and None."""
    library = compiled_library(robot)
    if library is None:
        return interpreted_function(robot), None
    return external_function(library), library


def interpreted_function(robot: RobotDescription) -> ca.Function:
    from isodesign.dynamics.symbolic import build_symbolic_model

    return build_symbolic_model(robot).joint_space


@functools.cache
def external_function(library: Path) -> ca.Function:
    """The ``joint_space`` of a compiled library, loaded once per process."""
    import casadi as ca

    return ca.external("joint_space", str(library))


def _batch_function(library: Path) -> CFunction | None:
    pointer = ctypes.c_void_p
    arguments = [pointer, pointer, ctypes.c_long, ctypes.c_double, ctypes.c_int]
    return c_function(
        ctypes.CDLL(str(library)),
        "isodesign_batch",
        ctypes.c_int,
        [*arguments, *[pointer] * 9, ctypes.c_int],
    )


def _address(array: np.ndarray | None) -> int | None:
    return None if array is None else array.ctypes.data


@dataclass(eq=False)
class CompiledModel:
    """Batched evaluation of one robot's dynamics.

    With a compiled library, a C driver compiled with the generated code loops over the
    configurations on ``threads`` POSIX threads (the GIL is released) and can also compute the
    operational terms per configuration (Gauss-Jordan inverse, one-sided Jacobi singular values,
    the velocity forms), so no (N, K) intermediate is formed. Without one (the interpreted
    fallback), the CasADi function is ``map``-ped over chunks on threads and the operational
    terms come from NumPy (:func:`operational_terms`).

    Attributes:
        robot: The robot whose nominal ``p`` is used when none is given.
        given_function: ``joint_space`` (compiled, or interpreted as the fallback); None to
            load it from ``library`` when first needed (the driver does not need it).
        library: The shared library loaded, or None for the interpreted fallback.
        chunk: Configurations per mapped call of the fallback.
        threads: Threads per call (None: :func:`~isodesign.native.default_threads` at the call).
    """

    robot: RobotDescription
    given_function: ca.Function | None
    library: Path | None
    chunk: int = CHUNK
    threads: int | None = None
    _maps: dict[int, tuple[ca.FunctionBuffer, Any, FloatArray]] = field(
        default_factory=dict, repr=False
    )
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    _batch: CFunction | None = field(default=None, repr=False)

    _nominal: FloatArray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.library is not None and self._batch is None:
            self._batch = _batch_function(self.library)
        self._nominal = nominal_parameters(self.robot)

    @property
    def compiled(self) -> bool:
        return self.library is not None

    @property
    def call_threads(self) -> int:
        """Threads of the next call: ``threads``, else the caller's default."""
        return self.threads if self.threads is not None else default_threads()

    @property
    def function(self) -> ca.Function:
        """The CasADi ``joint_space`` (from the library when compiled)."""
        if self.given_function is not None:
            return self.given_function
        if self.library is None:
            raise ModelError(f"no joint_space function for {self.robot.name!r}")
        return external_function(self.library)

    @property
    def size(self) -> int:
        """Length K of one flat ``joint_space`` output."""
        return sum(joint_space_sizes(self.robot.dof))

    def _parameters(self, p: FloatArray | None) -> FloatArray:
        return self._nominal if p is None else DesignParameters(self.robot.dof).check(p)

    def _mapped(self, size: int) -> tuple[ca.FunctionBuffer, Any, FloatArray]:
        if size not in self._maps:
            if len(self._maps) > 8:
                self._maps.pop(next(iter(self._maps)))
            buffer, run = self.function.map(size, "thread", self.call_threads).buffer()
            p = np.zeros((size, DesignParameters(self.robot.dof).size))
            buffer.set_arg(1, p.data)  # type: ignore[call-arg]  # SWIG takes the size from the buffer
            self._maps[size] = (buffer, run, p)
        return self._maps[size]

    def _run_batch(
        self,
        q: FloatArray,
        p: FloatArray,
        *buffers: np.ndarray | None,
        tolerance: float = 0.0,
        test_only: bool = False,
    ) -> None:
        """The driver on ``q``; ``buffers``: flat, reflected, gravity, forms, conditioning,
        singular, form scale, eigenvalue bounds, statics (None: not wanted); ``test_only``: the
        conditioning only where the singularity test needs it."""
        if len(buffers) != 9:
            raise ValueError(f"the driver takes 9 buffers, got {len(buffers)}")
        assert self._batch is not None, "callers run the driver only when there is one"
        status = self._batch(
            _address(q),
            _address(p),
            q.shape[0],
            tolerance,
            int(test_only),
            *map(_address, buffers),
            self.call_threads,
        )
        if status != 0:
            raise ModelError(
                f"the compiled dynamics of {self.robot.name!r} failed (status {status})"
            )

    def evaluate_flat(
        self, q: FloatArray, p: FloatArray | None = None, *, use_driver: bool = True
    ) -> FloatArray:
        """The (N, K) flat ``joint_space`` outputs at the rows of ``q`` (see ``split_joint_space``).

        Args:
            q: (N, n) configurations [rad].
            p: Design parameters; the robot's nominal ones if None.
            use_driver: Use the compiled C driver when there is one (else the CasADi map).
        """
        q = _check_configurations(q, self.robot.dof)
        p = self._parameters(p)
        out = np.empty((q.shape[0], self.size))
        if use_driver and self._batch is not None:
            self._run_batch(q, p, out, *[None] * 8)
            return out
        # CasADi's column-major (n, N) input and (K, N) output are NumPy's C-order (N, n)
        # and (N, K): the buffers are handed over without copies.
        with self._lock:
            for start in range(0, q.shape[0], self.chunk):
                stop = min(start + self.chunk, q.shape[0])
                buffer, run, p_buffer = self._mapped(stop - start)
                if not np.array_equal(p_buffer[0], p):
                    p_buffer[:] = p
                buffer.set_arg(0, q[start:stop].data)  # type: ignore[call-arg]  # as in _mapped
                buffer.set_res(0, out[start:stop].data)  # type: ignore[call-arg]
                run()
        return out

    def evaluate(self, q: FloatArray, p: FloatArray | None = None) -> JointSpaceTerms:
        """Joint-space terms at the N configurations ``q`` (N, n) [rad] for parameters ``p``."""
        q = _check_configurations(q, self.robot.dof)
        return split_joint_space(q, self.evaluate_flat(q, p))

    def operational(
        self,
        q: FloatArray,
        p: FloatArray | None = None,
        *,
        tolerance: float = SINGULARITY_TOLERANCE,
    ) -> OperationalTerms:
        """Operational terms at ``q`` (N, n) [rad]; the same numbers as
        ``operational_terms(self.evaluate(q, p), tolerance)``, computed in C when compiled."""
        return self._operational(q, p, tolerance, None, with_bounds=False)[0]

    def operational_with_form_bounds(
        self,
        q: FloatArray,
        p: FloatArray | None = None,
        *,
        tolerance: float = SINGULARITY_TOLERANCE,
        form_scale: FloatArray | None = None,
        exact_conditioning: bool = True,
    ) -> tuple[OperationalTerms, FloatArray | None]:
        """:meth:`operational` and, when the driver computes them, the (N, n, 4) bounds of
        :func:`~isodesign.dynamics.spectra.eigenvalue_bounds` on the velocity forms scaled to
        ``M_ab * (s_a * s_b)`` (``form_scale``: the (6,) ``s``, None for none), NaN at singular
        configurations, computed while each configuration's forms are in cache. None without
        the driver.

        ``exact_conditioning=False``: with the driver, ``jacobian_conditioning`` only where the
        singularity test needs it and NaN elsewhere (the singular flags are the same): a
        cheap bound from ``J^-1`` settles most configurations without the singular values of
        ``J``, about a quarter of the driver's work."""
        op, bounds, _ = self._operational(
            q, p, tolerance, form_scale, with_bounds=True, test_only=not exact_conditioning
        )
        return op, bounds

    def operational_with_statics(
        self,
        q: FloatArray,
        p: FloatArray | None = None,
        *,
        tolerance: float = SINGULARITY_TOLERANCE,
        form_scale: FloatArray | None = None,
        exact_conditioning: bool = True,
    ) -> tuple[OperationalTerms, FloatArray | None, FloatArray]:
        """:meth:`operational_with_form_bounds` and the (N, n, 3) statics of every configuration
        (:func:`~isodesign.dynamics.layout.joint_statics`: ``g_i`` [N*m], ``|J_v[:, i]|``,
        ``|J_w[:, i]|``), finite at singular configurations too, from the same evaluation."""
        return self._operational(
            q,
            p,
            tolerance,
            form_scale,
            with_bounds=True,
            test_only=not exact_conditioning,
            with_statics=True,
        )  # type: ignore[return-value]

    def _operational(
        self,
        q: FloatArray,
        p: FloatArray | None,
        tolerance: float,
        form_scale: FloatArray | None,
        *,
        with_bounds: bool,
        test_only: bool = False,
        with_statics: bool = False,
    ) -> tuple[OperationalTerms, FloatArray | None, FloatArray | None]:
        q = _check_configurations(q, self.robot.dof)
        n = self.robot.dof
        if self._batch is None or n != OPERATIONAL_DOF:
            terms = [
                self.evaluate(q[start : start + self.chunk], p)
                for start in range(0, q.shape[0], self.chunk)
            ] or [self.evaluate(q, p)]
            parts = [operational_terms(js, tolerance) for js in terms]
            statics = np.concatenate([joint_statics(js) for js in terms]) if with_statics else None
            return _concatenate(q, parts), None, statics
        count = q.shape[0]
        reflected = np.empty((count, n, OPERATIONAL_DOF))
        gravity = np.empty((count, n))
        forms = np.empty((count, n, OPERATIONAL_DOF, OPERATIONAL_DOF))
        conditioning = np.empty(count)
        singular = np.empty(count, dtype=np.bool_)
        bounds = np.empty((count, n, 4)) if with_bounds else None
        statics = np.empty((count, n, 3)) if with_statics else None
        scale = None if form_scale is None else np.ascontiguousarray(form_scale, dtype=float)
        if scale is not None and scale.shape != (OPERATIONAL_DOF,):
            raise ValueError(f"form_scale needs {OPERATIONAL_DOF} values, got {scale.shape}")
        self._run_batch(
            q,
            self._parameters(p),
            None,
            reflected,
            gravity,
            forms,
            conditioning,
            singular,
            scale,
            bounds,
            statics,
            tolerance=tolerance,
            test_only=test_only,
        )
        op = OperationalTerms(q, reflected, gravity, forms, conditioning, singular)
        return op, bounds, statics


def _concatenate(q: FloatArray, parts: list[OperationalTerms]) -> OperationalTerms:
    if len(parts) == 1:
        return parts[0]
    return OperationalTerms(
        q=q,
        reflected=np.concatenate([t.reflected for t in parts]),
        gravity=np.concatenate([t.gravity for t in parts]),
        velocity_forms=np.concatenate([t.velocity_forms for t in parts]),
        jacobian_conditioning=np.concatenate([t.jacobian_conditioning for t in parts]),
        singular=np.concatenate([t.singular for t in parts]),
    )


def _check_configurations(q: FloatArray, dof: int) -> FloatArray:
    array = np.ascontiguousarray(q, dtype=float)
    if array.ndim == 1 and array.shape[0] == dof:
        array = array[None, :]
    if array.ndim != 2 or array.shape[1] != dof:
        raise ConfigError(f"configurations have {np.shape(q)=} but (N, {dof}) is needed", key="q")
    if not np.all(np.isfinite(array)):
        raise ConfigError("configurations contain NaN or infinite values", key="q")
    return array


class _Registry:
    """The process-wide :class:`CompiledModel` of each robot, by content and by identity."""

    def __init__(self) -> None:
        self._by_fingerprint: dict[str, CompiledModel] = {}
        self._by_identity: weakref.WeakKeyDictionary[RobotDescription, CompiledModel] = (
            weakref.WeakKeyDictionary()
        )

    def get(self, robot: RobotDescription) -> CompiledModel:
        model = self._by_identity.get(robot)
        if model is None:
            key = robot.fingerprint()
            if key not in self._by_fingerprint:
                library = compiled_library(robot)
                function = None if library is not None else interpreted_function(robot)
                self._by_fingerprint[key] = CompiledModel(robot, function, library)
            model = self._by_identity[robot] = self._by_fingerprint[key]
        return model


_registry = _Registry()


def compiled_model(robot: RobotDescription) -> CompiledModel:
    """The process-wide :class:`CompiledModel` of ``robot`` (compiled or loaded once).

    Cached by ``robot.fingerprint()``, and by identity first so that repeated calls with the
    same description object skip hashing it.
    """
    return _registry.get(robot)


def evaluate_operational(
    robot: RobotDescription,
    q: FloatArray,
    p: FloatArray | None = None,
    *,
    tolerance: float = SINGULARITY_TOLERANCE,
) -> OperationalTerms:
    """The operational terms of ``robot`` at configurations ``q`` (N, n) [rad], fast path.

    Args:
        robot: The robot (its nominal design parameters are used unless ``p`` is given).
        q: (N, n) configurations [rad]; a single (n,) configuration is accepted.
        p: Design parameters (:class:`~isodesign.dynamics.parameters.DesignParameters`).
        tolerance: Singularity tolerance on ``sigma_min(J)/sigma_max(J)``.
    """
    return compiled_model(robot).operational(q, p, tolerance=tolerance)
