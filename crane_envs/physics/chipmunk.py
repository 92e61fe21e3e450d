r"""Many bodies and pin joints in one Chipmunk space, their state as numpy arrays.

The crane models step ``n`` independent cranes in one Chipmunk space (pymunk's
physics engine): the cranes share no body but the space's static body and
have no shapes, so nothing couples them, and one ``cpSpaceStep`` advances
them all. :class:`RawSpace` allocates the bodies (and pin joints) side by
side in one buffer, initializes them with Chipmunk's own ``cpBodyInit`` /
``cpPinJointInit`` and exposes their position, velocity and force (and each
joint's length and accumulated impulse) as strided numpy views on that
memory, which the models' compiled kernels read and write in place; the
kernels call ``cpSpaceStep`` itself through :data:`space_step`, a numba
binding of Chipmunk's symbol (pymunk's extension exports it).

Why not pymunk's public API: the kernels run every substep of every crane
in compiled code, and neither pymunk's ``Body`` properties nor its batch API
(``pymunk.batch``, which copies the selected fields of every body into a
buffer per call, from Python) can be called from there; one Python call per
substep would cost more than the physics of a crane. The field offsets are
not guessed: :func:`layout` finds them once (lazily) by writing sentinel
values through Chipmunk's accessor functions into a probe body and joint and
locating them in the memory, and checks the struct sizes against the
allocator's; ``tests/crane_envs/physics/test_planar_physics.py`` checks the kernels against a
simulation through pymunk's public API.

Chipmunk's solver warm-starts each joint with the impulse it applied in the
previous step (scaled by ``dt / previous dt``, 0 on a space's first step). A
fresh joint starts from zero; resetting a crane sets that impulse back to
zero, so a crane reset in a running space continues exactly as one built in
a new space. Pickling keeps the impulses and the previous step length, so a
restored space continues bit for bit.

Importing this module makes the symbols of pymunk's Chipmunk library visible
to numba's linker (``llvmlite.binding.load_library_permanently`` of the
already loaded library); it changes nothing else.
"""

from __future__ import annotations

import ctypes
import functools
import weakref
from typing import Any

import llvmlite.binding
import numpy as np
import pymunk._chipmunk
from numba import types
from numpy.typing import NDArray
from pymunk._chipmunk import ffi as _ffi
from pymunk._chipmunk import lib as _cp

__all__ = ["STRIDE", "Layout", "RawSpace", "layout", "space_step"]

llvmlite.binding.load_library_permanently(pymunk._chipmunk.__file__)
space_step: Any = types.ExternalFunction("cpSpaceStep", types.void(types.uintp, types.float64))
"""``cpSpaceStep(space, dt)`` for compiled code: the space's address (an integer) and s."""

STRIDE = 512
"""Bytes reserved per body and per joint (Chipmunk 7: 272 and 216)."""

_DOUBLES = STRIDE // 8


class Layout:
    """Offsets (in doubles) of the fields the batched models use.

    Attributes
    ----------
    position, velocity, force : int
        ``cpBody`` fields ``p``, ``v``, ``f`` (x; y follows).
    distance, impulse : int
        ``cpPinJoint`` fields ``dist`` and ``jnAcc``.
    """

    __slots__ = ("distance", "force", "impulse", "position", "velocity")

    def __init__(self, position: int, velocity: int, force: int, distance: int, impulse: int):
        self.position = position
        self.velocity = velocity
        self.force = force
        self.distance = distance
        self.impulse = impulse


def _find(buf: Any, value: float) -> int:
    words = np.frombuffer(_ffi.buffer(buf), dtype=np.float64)
    hits = np.flatnonzero(words == value)
    if hits.size != 1:
        raise RuntimeError(
            f"cannot locate a Chipmunk struct field ({hits.size} matches); this pymunk "
            f"build is not supported by the batched crane models"
        )
    return int(hits[0])


def _usable_size(alloc: Any) -> int | None:
    """Bytes the allocator gives a Chipmunk struct (an upper bound of its size), if known."""
    try:
        libc = ctypes.CDLL(None)
        usable, free = libc.malloc_usable_size, libc.free
    except (OSError, AttributeError):  # pragma: no cover - not glibc
        return None
    usable.restype = ctypes.c_size_t
    usable.argtypes = [ctypes.c_void_p]
    free.argtypes = [ctypes.c_void_p]
    address = int(_ffi.cast("uintptr_t", alloc()))
    size = int(usable(address))
    free(address)
    return size


@functools.lru_cache(maxsize=1)
def layout() -> Layout:
    """Find the field offsets by probing Chipmunk (cached; raises if they cannot be found)."""
    for alloc in (_cp.cpBodyAlloc, _cp.cpPinJointAlloc):
        size = _usable_size(alloc)
        if size is not None and size > STRIDE:  # pragma: no cover - a different Chipmunk
            raise RuntimeError(f"Chipmunk struct of {size} bytes exceeds {STRIDE}")
    space = _cp.cpSpaceNew()
    body_mem = _ffi.new("char[]", STRIDE)
    joint_mem = _ffi.new("char[]", STRIDE)
    try:
        body = _ffi.cast("cpBody *", body_mem)
        _cp.cpBodyInit(body, 1.0, 1.0)
        sentinels = (1.25e-3, 3.75e-3, 8.75e-3)
        _cp.cpBodySetPosition(body, (sentinels[0], -1.0))
        _cp.cpBodySetVelocity(body, (sentinels[1], 5.5e-3))
        _cp.cpBodySetForce(body, (sentinels[2], 9.0625e-3))
        vel, force = (_find(body_mem, v) for v in sentinels[1:])
        # the position is also in the body's transform; p comes just before v
        pos = vel - 2
        if np.frombuffer(_ffi.buffer(body_mem), dtype=np.float64)[pos] != sentinels[0]:
            raise RuntimeError("cannot locate the body's position")  # pragma: no cover
        joint = _ffi.cast("cpConstraint *", joint_mem)
        static = _cp.cpSpaceGetStaticBody(space)
        _cp.cpPinJointInit(_ffi.cast("cpPinJoint *", joint_mem), static, body, (0, 0), (0, 0))
        _cp.cpPinJointSetDist(joint, 0.987654321)
        dist = _find(joint_mem, 0.987654321)
        # step the pendulum once: its accumulated impulse is the joint's only
        # value of that magnitude
        _cp.cpSpaceAddBody(space, body)
        _cp.cpSpaceAddConstraint(space, joint)
        _cp.cpSpaceSetGravity(space, (0.3, -9.81))
        _cp.cpBodySetForce(body, (0.0, 0.0))
        _cp.cpSpaceStep(space, 0.01)
        impulse = _cp.cpConstraintGetImpulse(joint)
        words = np.frombuffer(_ffi.buffer(joint_mem), dtype=np.float64)
        hits = np.flatnonzero(np.abs(words) == impulse)
        if impulse == 0.0 or hits.size != 1:  # pragma: no cover - a different Chipmunk
            raise RuntimeError("cannot locate the pin joint's accumulated impulse")
        jn = int(hits[0])
        words[jn] = 0.0
        if _cp.cpConstraintGetImpulse(joint) != 0.0:  # pragma: no cover - a different Chipmunk
            raise RuntimeError("the pin joint's accumulated impulse is not where it was found")
        _cp.cpSpaceRemoveConstraint(space, joint)
        _cp.cpSpaceRemoveBody(space, body)
    finally:
        _cp.cpSpaceFree(space)
    return Layout(pos, vel, force, dist, jn)


def _free_space(space: Any, keep: Any) -> None:
    """Free a space before the memory of its bodies and joints (``keep`` holds it alive)."""
    _cp.cpSpaceFree(space)
    del keep


class RawSpace:
    """A Chipmunk space holding ``n_bodies`` dynamic bodies and ``n_joints`` pin joints.

    Parameters
    ----------
    masses : array_like, shape (n_bodies,)
        Body masses, kg.
    moments : array_like, shape (n_bodies,)
        Body moments of inertia, kg m^2.
    joints : sequence of (int, int)
        Pin joints as ``(a, b)`` body indices, ``a = -1`` for the static body;
        anchors at the bodies' centres, ``error_bias`` 0.
    gravity : tuple of float
        The space's gravity (m/s^2).
    iterations : int
        Solver iterations per step.
    positions : ndarray, shape (n_bodies, 2)
        Initial positions (m); joints are created between them.

    Attributes
    ----------
    position, velocity, force : ndarray, shape (n_bodies, 2)
        Views on the bodies' ``p``, ``v`` and ``f`` (writable).
    distance, impulse : ndarray, shape (n_joints,)
        Views on the joints' length and accumulated impulse.
    """

    def __init__(
        self,
        masses: Any,
        moments: Any,
        joints: list[tuple[int, int]],
        gravity: tuple[float, float],
        iterations: int,
        positions: NDArray[np.float64],
    ) -> None:
        self._args = (
            np.array(masses, dtype=float),
            np.array(moments, dtype=float),
            [tuple(j) for j in joints],
            tuple(gravity),
            int(iterations),
        )
        self._build(np.asarray(positions, dtype=float), None)

    def _build(self, positions: NDArray[np.float64], state: dict[str, Any] | None) -> None:
        masses, moments, joints, gravity, iterations = self._args
        lay = layout()
        nb, nj = len(masses), len(joints)
        self._body_mem = _ffi.new("char[]", max(nb, 1) * STRIDE)
        self._joint_mem = _ffi.new("char[]", max(nj, 1) * STRIDE)
        space = _cp.cpSpaceNew()
        self._space = space
        self.address = int(_ffi.cast("uintptr_t", space))
        """The ``cpSpace``'s address, for :data:`space_step`."""
        self._finalizer = weakref.finalize(
            self, _free_space, space, (self._body_mem, self._joint_mem)
        )
        _cp.cpSpaceSetGravity(space, gravity)
        _cp.cpSpaceSetIterations(space, iterations)
        if state is not None and state["stepped"]:
            # an empty step records the step length, so the first step after a
            # restore warm-starts the joints as the original space would
            _cp.cpSpaceStep(space, state["dt"])
        self._bodies = [_ffi.cast("cpBody *", self._body_mem + i * STRIDE) for i in range(nb)]
        for i, body in enumerate(self._bodies):
            _cp.cpBodyInit(body, masses[i], moments[i])
            _cp.cpBodySetPosition(body, (float(positions[i, 0]), float(positions[i, 1])))
            _cp.cpSpaceAddBody(space, body)
        static = _cp.cpSpaceGetStaticBody(space)
        self._joints = []
        for j, (a, b) in enumerate(joints):
            ptr = _ffi.cast("cpPinJoint *", self._joint_mem + j * STRIDE)
            _cp.cpPinJointInit(
                ptr, static if a < 0 else self._bodies[a], self._bodies[b], (0, 0), (0, 0)
            )
            c = _ffi.cast("cpConstraint *", ptr)
            _cp.cpConstraintSetErrorBias(c, 0.0)
            _cp.cpSpaceAddConstraint(space, c)
            self._joints.append(c)
        bodies = np.frombuffer(_ffi.buffer(self._body_mem), dtype=np.float64).reshape(-1, _DOUBLES)
        jview = np.frombuffer(_ffi.buffer(self._joint_mem), dtype=np.float64).reshape(-1, _DOUBLES)
        self.position = bodies[:nb, lay.position : lay.position + 2]
        self.velocity = bodies[:nb, lay.velocity : lay.velocity + 2]
        self.force = bodies[:nb, lay.force : lay.force + 2]
        self.distance = jview[:nj, lay.distance]
        self.impulse = jview[:nj, lay.impulse]
        self._stepped = False
        self._dt = 0.0
        if state is not None:
            self.velocity[:] = state["velocity"]
            self.distance[:] = state["distance"]
            self.impulse[:] = state["impulse"]
            self._stepped, self._dt = state["stepped"], state["dt"]

    def step(self, dt: float) -> None:
        """Advance every body one step of ``dt`` seconds (forces are then zero again)."""
        _cp.cpSpaceStep(self._space, dt)
        self._stepped = True
        self._dt = dt

    def mark_stepped(self, dt: float) -> None:
        """Record that the space was stepped by ``dt`` outside :meth:`step` (for pickling)."""
        self._stepped = True
        self._dt = dt

    def set_positions(self, p: NDArray[np.float64], index: Any = slice(None)) -> None:
        """Set the positions of bodies ``index`` (m), shape (len(index), 2).

        Always through ``cpBodySetPosition``, which also updates the body's
        transform (what ``cpBodyGetPosition`` reads until the next step).
        """
        ids = np.arange(len(self._bodies))[index]
        for i, (x, y) in zip(ids.tolist(), np.asarray(p).reshape(-1, 2).tolist(), strict=True):
            _cp.cpBodySetPosition(self._bodies[i], (x, y))

    def set_mass(self, index: int, mass: float, moment: float) -> None:
        """Give body ``index`` the mass ``mass`` (kg) and moment ``moment`` (kg m^2).

        Through ``cpBodySetMass`` / ``cpBodySetMoment`` (which also set the
        inverses the solver uses), as ``cpBodyInit`` would have; kept for pickling.
        """
        body = self._bodies[index]
        _cp.cpBodySetMass(body, float(mass))
        _cp.cpBodySetMoment(body, float(moment))
        self._args[0][index] = float(mass)
        self._args[1][index] = float(moment)

    # ---------------------------------------------------------------- pickling
    def __getstate__(self) -> dict[str, Any]:
        """Pickle the bodies' and joints' state (the memory is rebuilt on restore)."""
        return {
            "args": self._args,
            "position": self.position.copy(),
            "velocity": self.velocity.copy(),
            "distance": self.distance.copy(),
            "impulse": self.impulse.copy(),
            "stepped": self._stepped,
            "dt": self._dt,
        }

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Rebuild the space and restore every body and joint."""
        self._args = state["args"]
        self._build(state["position"], state)
