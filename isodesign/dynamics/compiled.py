"""Compiled, cached, batched evaluation of the joint-space terms, and the one-call fast path.

The ``joint_space`` CasADi function (A, J, g, Gamma, H; METHOD.md "Evaluating it fast") is
generated as C, compiled with ``gcc -O2 -shared`` into a cache directory
(``$ISODESIGN_CACHE_DIR``, else ``~/.cache/isodesign``) and loaded with ``casadi.external``.
The file name is a hash of what the code depends on — the robot's geometry and inertia
constants, the casadi version, the compiler flags — and *not* of the torque bounds or of any
value that is an entry of ``p`` (rotor inertias, gear ratios, masses), so design variants
share one binary. Files are written to a temporary name and renamed, so concurrent workers
never load a half-written library. Evaluation maps the function over a chunk of
configurations on threads and exchanges NumPy buffers with CasADi without copies.
"""

from __future__ import annotations

import hashlib
import os
import platform
import shutil
import subprocess
import tempfile
import threading
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from isodesign.description.robot import FloatArray, RobotDescription
from isodesign.dynamics.operational import operational_terms
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.dynamics.symbolic import build_symbolic_model, split_joint_space, structure_key
from isodesign.dynamics.terms import SINGULARITY_TOLERANCE, JointSpaceTerms, OperationalTerms
from isodesign.errors import ConfigError, ModelError

CACHE_ENV = "ISODESIGN_CACHE_DIR"
COMPILER_FLAGS = ("-O2", "-shared", "-fPIC")
CHUNK = 4096
"""Configurations per mapped call: bounds the working memory (about 17 MB for 6 joints)."""
THREADS = 2

_warned_fallback = False


def cache_directory() -> Path:
    """Where compiled libraries live: ``$ISODESIGN_CACHE_DIR`` or ``~/.cache/isodesign``."""
    configured = os.environ.get(CACHE_ENV)
    return Path(configured) if configured else Path.home() / ".cache" / "isodesign"


def _compiler() -> str | None:
    return shutil.which(os.environ.get("CC", "gcc"))


def library_key(robot: RobotDescription, compiler: str) -> str:
    """Cache key of the compiled ``joint_space`` of ``robot`` (see the module docstring)."""
    text = "|".join(
        (structure_key(robot), Path(compiler).name, " ".join(COMPILER_FLAGS), platform.machine())
    )
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _compile(robot: RobotDescription, compiler: str, target: Path) -> None:
    target.parent.mkdir(parents=True, exist_ok=True)
    function = build_symbolic_model(robot).joint_space
    with tempfile.TemporaryDirectory(dir=target.parent, prefix=".build-") as build:
        generator = ca.CodeGenerator("joint_space.c", {"with_header": False})
        generator.add(function)
        generator.generate(build + os.sep)
        partial = Path(build) / target.name
        completed = subprocess.run(
            [compiler, *COMPILER_FLAGS, "-o", str(partial), str(Path(build) / "joint_space.c")],
            capture_output=True,
            text=True,
            check=False,
        )
        if completed.returncode != 0:
            raise ModelError(f"compiling the dynamics failed: {completed.stderr.strip()[-500:]}")
        os.replace(partial, target)


def _warn_fallback(reason: str) -> None:
    global _warned_fallback
    if not _warned_fallback:
        warnings.warn(
            f"isodesign: using the interpreted dynamics (slower): {reason}",
            RuntimeWarning,
            stacklevel=3,
        )
        _warned_fallback = True


def load_joint_space(robot: RobotDescription) -> tuple[ca.Function, Path | None]:
    """The compiled ``joint_space`` function (compiling it on a cache miss) and its library.

    Falls back, with one warning per process, to the interpreted function when no C compiler
    is found or compilation fails; the library path is then None.
    """
    compiler = _compiler()
    if compiler is None:
        _warn_fallback("no C compiler found (set CC or install gcc)")
        return build_symbolic_model(robot).joint_space, None
    library = cache_directory() / f"joint_space_{library_key(robot, compiler)}.so"
    if not library.exists():
        try:
            _compile(robot, compiler, library)
        except (ModelError, OSError) as error:
            _warn_fallback(str(error))
            return build_symbolic_model(robot).joint_space, None
    if library not in _LIBRARIES:
        _LIBRARIES[library] = ca.external("joint_space", str(library))
    return _LIBRARIES[library], library


_LIBRARIES: dict[Path, ca.Function] = {}


@dataclass(eq=False)
class CompiledModel:
    """Batched evaluation of the joint-space terms of one robot structure.

    Attributes:
        robot: The robot whose nominal ``p`` is used when none is given.
        function: ``joint_space`` (compiled, or interpreted as the fallback).
        library: The shared library loaded, or None for the interpreted fallback.
        chunk: Configurations per mapped call.
        threads: Threads per mapped call.
    """

    robot: RobotDescription
    function: ca.Function
    library: Path | None
    chunk: int = CHUNK
    threads: int = THREADS
    _maps: dict[int, tuple[object, object, FloatArray]] = field(default_factory=dict, repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    @property
    def compiled(self) -> bool:
        return self.library is not None

    def _mapped(self, size: int) -> tuple[object, object, FloatArray]:
        if size not in self._maps:
            if len(self._maps) > 8:
                self._maps.pop(next(iter(self._maps)))
            buffer, run = self.function.map(size, "thread", self.threads).buffer()
            p = np.zeros((size, DesignParameters(self.robot.dof).size))
            buffer.set_arg(1, memoryview(p))
            self._maps[size] = (buffer, run, p)
        return self._maps[size]

    def evaluate_flat(self, q: FloatArray, p: FloatArray | None = None) -> FloatArray:
        """The (N, K) flat ``joint_space`` outputs at the rows of ``q`` (see ``split_joint_space``)."""
        q = _check_configurations(q, self.robot.dof)
        layout = DesignParameters(self.robot.dof)
        p = nominal_parameters(self.robot) if p is None else layout.check(p)
        count = q.shape[0]
        out = np.empty((count, self.function.sparsity_out(0).nnz()))
        # CasADi's column-major (n, N) input and (K, N) output are NumPy's C-order (N, n)
        # and (N, K): the buffers are handed over without copies.
        with self._lock:
            for start in range(0, count, self.chunk):
                stop = min(start + self.chunk, count)
                buffer, run, p_buffer = self._mapped(stop - start)
                if not np.array_equal(p_buffer[0], p):
                    p_buffer[:] = p
                buffer.set_arg(0, memoryview(q[start:stop]))
                buffer.set_res(0, memoryview(out[start:stop]))
                run()
        return out

    def evaluate(self, q: FloatArray, p: FloatArray | None = None) -> JointSpaceTerms:
        """Joint-space terms at the N configurations ``q`` (N, n) [rad] for parameters ``p``."""
        q = _check_configurations(q, self.robot.dof)
        return split_joint_space(q, self.evaluate_flat(q, p))


def _check_configurations(q: FloatArray, dof: int) -> FloatArray:
    array = np.ascontiguousarray(q, dtype=float)
    if array.ndim == 1 and array.shape[0] == dof:
        array = array[None, :]
    if array.ndim != 2 or array.shape[1] != dof:
        raise ConfigError(f"configurations have {np.shape(q)=} but (N, {dof}) is needed", key="q")
    if not np.all(np.isfinite(array)):
        raise ConfigError("configurations contain NaN or infinite values", key="q")
    return array


_COMPILED: dict[str, CompiledModel] = {}


def compiled_model(robot: RobotDescription) -> CompiledModel:
    """The process-wide :class:`CompiledModel` of ``robot`` (compiled or loaded once)."""
    key = robot.fingerprint()
    if key not in _COMPILED:
        function, library = load_joint_space(robot)
        _COMPILED[key] = CompiledModel(robot, function, library)
    return _COMPILED[key]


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
    model = compiled_model(robot)
    q = _check_configurations(q, robot.dof)
    parts = []
    for start in range(0, q.shape[0], 8 * model.chunk):
        chunk = q[start : start + 8 * model.chunk]
        parts.append(operational_terms(model.evaluate(chunk, p), tolerance))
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
