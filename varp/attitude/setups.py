"""The attitude experiments as rows of `data/attitude_experiments.csv`, turned into ready-to-run set-ups.

`attitude_setup("cone")` reads row cone, applies any overrides and returns an `MvarpSetup`: the
manifold `SO3()`, the target and forbidden attitudes as `Source`s of rotation matrices, the Sun cone's
potential term, and the initial state R0, v0 = R0 w0^ (w0 the body angular velocity).

>>> setup = attitude_setup("forbidden")
>>> len(setup.obstacles), setup.target.is_obstacle
(1, False)
"""

from __future__ import annotations

from ..manifolds import SO3
from ..manifolds.so3 import hat
from ..mvarp.setups import MvarpSetup
from ..paths import DATA
from ..potentials import Source
from ..tables import read_table, with_overrides
from .model import BoresightCone, rotation

ATTITUDE_TABLE = DATA / "attitude_experiments.csv"
ATTITUDE_SCHEMA = {
    "label": "str",                           # what the run shows, for the reader
    "alpha": "float", "mu": "float",          # self-propulsion alpha and friction mu (eq 43)
    "steps": "int", "h": "float",             # number of steps and step size of eq 52
    "start_rotvec": "floats",                 # R0 as a rotation vector (rad)
    "w0": "floats",                           # initial body angular velocity (rad/s): v0 = R0 w0^
    "target_rotvec": "floats", "Ca_T": "float", "la_T": "float",
    "forbidden_rotvecs": "floats",            # 3 numbers per forbidden attitude
    "Cr_O": "float", "lr_O": "float",
    "sun": "floats", "cone_deg": "float",     # the Sun direction and the keep-out cone's half-angle
    "Cr_sun": "float", "lr_sun": "float",     # the cone's potential (Cr_sun = 0: drawn, not felt)
}
ATTITUDE_DESCRIPTIVE = ("label",)
SO3_SPACE = SO3()


def attitude_rows(path=ATTITUDE_TABLE) -> dict:
    """The rows of data/attitude_experiments.csv, checked (provenance included)."""
    return read_table(path, ATTITUDE_SCHEMA, descriptive=ATTITUDE_DESCRIPTIVE)


def _triples(where: str, name: str, values) -> list:
    if len(values) % 3:
        raise ValueError(f"{where}, column {name!r}: {len(values)} numbers, not a multiple of 3 "
                         "(one rotation vector of 3 numbers each)")
    return [tuple(values[i:i + 3]) for i in range(0, len(values), 3)]


def attitude_setup(experiment: str, overrides: dict | None = None, path=ATTITUDE_TABLE,
                   method: str = "euler") -> MvarpSetup:
    """The set-up of one row, with `overrides` (column -> value) applied and checked first."""
    rows = attitude_rows(path)
    if experiment not in rows:
        raise ValueError(f"experiment {experiment!r} is not a row of {path}; rows: {', '.join(rows)}")
    row, applied = with_overrides(rows[experiment], ATTITUDE_SCHEMA, overrides or {}, experiment)
    where = f"{path} ({experiment})"
    for name in ("start_rotvec", "w0", "target_rotvec", "sun"):
        if len(row[name]) != 3:
            raise ValueError(f"{where}, column {name!r}: needs 3 numbers, got {list(row[name])!r}")
    R0 = rotation(row["start_rotvec"])
    target = Source(tuple(rotation(row["target_rotvec"])), Ca=row["Ca_T"], la=row["la_T"])
    obstacles = tuple(Source(tuple(rotation(w)), Ca=0.0, la=1.0, Cr=row["Cr_O"], lr=row["lr_O"])
                      for w in _triples(where, "forbidden_rotvecs", row["forbidden_rotvecs"]))
    cone = BoresightCone(sun=row["sun"], Cr=row["Cr_sun"], lr=row["lr_sun"], cone_deg=row["cone_deg"])
    v0 = (R0.reshape(3, 3) @ hat(row["w0"])).ravel()
    return MvarpSetup(name=experiment, row=row, manifold=SO3_SPACE, target=target, obstacles=obstacles,
                      x0=tuple(R0), v0=tuple(v0), alpha=row["alpha"], mu=row["mu"], steps=row["steps"], h=row["h"],
                      overrides=applied, method=method, terms=(cone,) if cone.Cr > 0.0 else (),
                      scene={"cone": cone})
