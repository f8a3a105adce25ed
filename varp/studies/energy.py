"""The energy of M-VARP: a Lyapunov-like analysis (section 5's future work; issue 13; notebook 09).

Along eq 43 (dx/dt = v, nabla_v v = -mu v + alpha v/|v| - grad V) the energy E = 1/2 |v|^2 + V(x) obeys

    dE/dt = <v, nabla_v v> + <grad V, v> = alpha |v| - mu |v|^2,

on any Riemannian manifold (the Levi-Civita connection is metric: d/dt 1/2 |v|^2 = <v, nabla_v v>).
So speeds relax towards alpha/mu wherever the potential does not feed them, E can grow by at most
alpha^2/(4 mu) per unit time, and with alpha = 0 it is a Lyapunov function: by LaSalle the state
converges to the critical points of V. `symbolic_balance` derives it with sympy for a general
metric on a surface; `kelly_balance` shows what is left of it for the Kelly robot (eq 5 under the law
of eqs 20-23).

The schemes break the balance by their truncation error: `balance_residual` measures
E(T) - E(0) - int_0^T (alpha |v| - mu |v|^2) dt on a run, and `residual_orders` its order in h. For
eq 52 one step gives exactly (the transport is an isometry)

    E_{k+1} - E_k - h (alpha |v_k| - mu |v_k|^2) = h^2/2 |a_k|^2 + [V(x_{k+1}) - V(x_k) - h <grad V, v_k>],

with a_k = u_k - mu v_k; `euler_energy_split` returns both parts. The first is never negative: forward
Euler pumps energy into the motion at a rate of about h/2 |a|^2, which friction must carry off, so
loops round a target are faster and wider than the flow's, and shrink with h.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import sympy as sp
from scipy.optimize import minimize

from .. import claims as C
from ..checks import positive, positive_int
from ..attitude import attitude_setup
from ..manifolds import Euclidean
from ..mvarp.metrics import positions, velocities
from ..mvarp.model import ControlField, potential
from ..mvarp.model import simulate as mvarp_simulate
from ..mvarp.setups import sphere_setup
from ..paths import DATA
from ..potentials import Source, gradient
from ..tables import read_table


# ---------------------------------------------------------------------------------------- symbolic
def symbolic_balance() -> dict:
    """dE/dt along eq 43 on a surface with a general metric g(x) and potential V(x), derived by sympy.

    The state is (x1, x2, p1, p2), p = dx/dt; eq 43 in coordinates reads
    dp^k/dt = -Gamma^k_ij p^i p^j - mu p^k + alpha p^k/|p| - g^{kl} d_l V, with the Christoffel symbols
    of g. Returns the energy, dE/dt by the chain rule, the claimed rate and their difference
    (simplified: 0 when the balance holds).
    """
    x = sp.symbols("x1 x2", real=True)
    p = sp.symbols("p1 p2", real=True)
    alpha, mu = sp.symbols("alpha mu", positive=True)
    g = sp.Matrix(2, 2, lambda i, j: sp.Function(f"g{min(i, j) + 1}{max(i, j) + 1}")(*x))
    V = sp.Function("V")(*x)
    ginv = g.inv()
    gamma = [[[sum(ginv[k, m] * (sp.diff(g[m, i], x[j]) + sp.diff(g[m, j], x[i]) - sp.diff(g[i, j], x[m]))
                   for m in range(2)) / 2 for j in range(2)] for i in range(2)] for k in range(2)]
    pv = sp.Matrix(p)
    speed = sp.sqrt((pv.T * g * pv)[0])
    a = [-sum(gamma[k][i][j] * p[i] * p[j] for i in range(2) for j in range(2)) - mu * p[k]
         + alpha * p[k] / speed - sum(ginv[k, m] * sp.diff(V, x[m]) for m in range(2)) for k in range(2)]
    E = (pv.T * g * pv)[0] / 2 + V
    dE = sum(sp.diff(E, x[i]) * p[i] + sp.diff(E, p[i]) * a[i] for i in range(2))
    rate = alpha * speed - mu * speed ** 2
    return dict(E=E, dEdt=dE, rate=rate, difference=sp.simplify(sp.expand(dE - rate)))


def kelly_balance() -> dict:
    """dE/dt for the Kelly robot (eq 5) under the VARP law (eqs 20-23), E = m|z'|^2/2 + J Omega^2/2 + V.

    Returns dE/dt, the point mass's rate alpha (z'.xi) - mu |z'|^2 - psi Omega^2 (with the heading xi in
    place of z'/|z'|) and what is left over, simplified: (grad V . zeta)(z' . zeta - r_f Omega), zeta the
    heading's left normal. That term has no sign, so E is no Lyapunov function for the robot.
    """
    x, y, u, v, th, Om = sp.symbols("x y u v theta Omega", real=True)
    alpha, m, mu, J, psi, rf = sp.symbols("alpha m mu J psi r_f", positive=True)
    V = sp.Function("V")(x, y)
    Vx, Vy = sp.diff(V, x), sp.diff(V, y)
    F1, F2 = -Vx / 2, -Vy / 2                                                         # eqs 20-21
    FR = alpha / 2 + (sp.cos(th) - sp.sin(th)) * F1 + (sp.sin(th) + sp.cos(th)) * F2  # eq 22
    FL = alpha / 2 + (sp.cos(th) + sp.sin(th)) * F1 + (sp.sin(th) - sp.cos(th)) * F2  # eq 23
    rates = {x: u, y: v, u: (-mu * u + (FR + FL) * sp.cos(th)) / m, v: (-mu * v + (FR + FL) * sp.sin(th)) / m,
             th: Om, Om: (-psi * Om + (FR - FL) * rf) / J}                              # eq 5
    E = m * (u ** 2 + v ** 2) / 2 + J * Om ** 2 / 2 + V
    dE = sum(sp.diff(E, s) * r for s, r in rates.items())
    rate = alpha * (u * sp.cos(th) + v * sp.sin(th)) - mu * (u ** 2 + v ** 2) - psi * Om ** 2
    gz = -Vx * sp.sin(th) + Vy * sp.cos(th)                   # grad V . zeta
    side = -u * sp.sin(th) + v * sp.cos(th)                   # z' . zeta, the sideslip
    left = sp.simplify(sp.expand(dE - rate))
    return dict(E=E, dEdt=dE, rate=rate, left_over=left,
                check=sp.simplify(sp.expand(left - gz * (side - rf * Om))))


# ----------------------------------------------------------------------------------------- numeric
def energy(manifold, sources, run: pd.DataFrame, terms=()) -> np.ndarray:
    """E_k = 1/2 |v_k|^2 + V(x_k) at every row of a run of `varp.mvarp.simulate`.

    >>> M, sources = Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)]
    >>> run = mvarp_simulate(M, sources, (0.0, 0.0), (0.1, 0.0), 0.2, 2.0, 10, 0.01)
    >>> np.round(energy(M, sources, run)[[0, -1]], 6).tolist()     # 0.005 - exp(-1), then lower
    [-0.362879, -0.363208]
    """
    X = positions(run)
    return 0.5 * manifold.norm(X, velocities(run)) ** 2 + potential(manifold, sources, X, terms)


def power(manifold, run: pd.DataFrame, alpha: float, mu: float) -> np.ndarray:
    """alpha |v_k| - mu |v_k|^2 at every row: dE/dt of the flow (the module docstring).

    >>> M, sources = Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)]
    >>> run = mvarp_simulate(M, sources, (0.0, 0.0), (0.1, 0.0), 0.2, 2.0, 10, 0.01)
    >>> np.round(power(M, run, 0.2, 2.0)[[0, -1]], 6).tolist()     # 0 at the start's speed alpha/mu = 0.1
    [0.0, -0.009052]
    """
    s = manifold.norm(positions(run), velocities(run))
    return alpha * s - mu * s ** 2


def balance_residual(manifold, sources, run: pd.DataFrame, alpha: float, mu: float, terms=()) -> float:
    """E(T) - E(0) - int_0^T (alpha |v| - mu |v|^2) dt, the integral by the trapezoidal rule (O(h^2)).

    >>> M, sources = Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)]
    >>> run = mvarp_simulate(M, sources, (0.0, 0.0), (0.1, 0.0), 0.2, 2.0, 10, 0.01)
    >>> round(balance_residual(M, sources, run, 0.2, 2.0), 7)     # eq 52's truncation, O(h)
    0.0001001
    """
    E = energy(manifold, sources, run, terms)
    P = power(manifold, run, alpha, mu)
    t = run["t"].to_numpy()
    return float(E[-1] - E[0] - np.sum(0.5 * (P[1:] + P[:-1]) * np.diff(t)))


def residual_orders(simulate, manifold, sources, alpha: float, mu: float, t_final: float, h_max: float,
                    halvings: int, methods=("euler", "heun"), terms=()) -> pd.DataFrame:
    """The balance's residual for h = h_max / 2^i, i = 0..halvings, and its fitted order per method.

    `simulate(steps, h, method)` runs the experiment. Returns one row per (method, h) with the
    residual, and the order fitted by least squares on log |residual| against log h (column order,
    the same on every row of a method).

    >>> M, sources = Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)]
    >>> def simulate(steps, h, method):
    ...     return mvarp_simulate(M, sources, (0.0, 0.0), (0.1, 0.0), 0.2, 2.0, steps, h, method)
    >>> table = residual_orders(simulate, M, sources, 0.2, 2.0, t_final=0.1, h_max=0.02, halvings=2)
    >>> table["steps"].tolist(), table.groupby("method")["order"].first().round(2).to_dict()
    ([5, 10, 20, 5, 10, 20], {'euler': 1.02, 'heun': 2.03})
    """
    positive("t_final", t_final)
    positive("h_max", h_max)
    halvings = positive_int("halvings", halvings)
    rows = []
    for method in methods:
        for i in range(halvings + 1):
            h = h_max / 2 ** i
            steps = int(round(t_final / h))
            run = simulate(steps, h, method)
            rows.append(dict(method=method, h=h, steps=steps,
                             residual=balance_residual(manifold, sources, run, alpha, mu, terms)))
    out = pd.DataFrame(rows)
    out["order"] = math.nan
    for method, grp in out.groupby("method", sort=False):
        slope = np.polyfit(np.log(grp["h"]), np.log(np.abs(grp["residual"])), 1)[0]
        out.loc[grp.index, "order"] = slope
    return out


def euler_energy_split(manifold, sources, run: pd.DataFrame, alpha: float, mu: float, terms=()) -> pd.DataFrame:
    """Per step of an eq 52 run: the residual E_{k+1} - E_k - h (alpha|v_k| - mu|v_k|^2), and its two
    parts h^2/2 |a_k|^2 (kinetic, >= 0) and V(x_{k+1}) - V(x_k) - h <grad V(x_k), v_k> (potential).

    >>> M, sources = Euclidean(2), [Source((1.0, 0.0), Ca=1.0, la=1.0)]
    >>> run = mvarp_simulate(M, sources, (0.0, 0.0), (0.1, 0.0), 0.2, 2.0, 10, 0.01)
    >>> split = euler_energy_split(M, sources, run, 0.2, 2.0)
    >>> split.shape, bool(np.allclose(split["residual"], split["kinetic"] + split["potential"], rtol=1e-6, atol=1e-12))
    ((10, 3), True)
    """
    field = ControlField(manifold, sources, alpha, terms)
    X, Vel = positions(run), velocities(run)
    h = float(run["t"].iloc[1] - run["t"].iloc[0])
    Vx = potential(manifold, sources, X, terms)
    kinetic, pot = [], []
    for k in range(len(run) - 1):
        a = field(X[k], Vel[k]) - mu * Vel[k]
        kinetic.append(0.5 * h * h * float(manifold.norm(X[k], a)) ** 2)
        # -grad V = the field's potential force
        pot.append(float(Vx[k + 1] - Vx[k] + h * manifold.inner(X[k], field.potential_force(X[k]), Vel[k])))
    E = energy(manifold, sources, run, terms)
    residual = E[1:] - E[:-1] - h * power(manifold, run, alpha, mu)[:-1]
    return pd.DataFrame({"residual": residual, "kinetic": kinetic, "potential": pot})


# ------------------------------------------------------------------------------- the experiments
ENERGY_SCHEMA = {"manifold": "str", "borrows": "str", "t_final": "float", "h_max": "float", "halvings": "int"}
MANIFOLDS = ("sphere", "plane", "so3")


def energy_rows(path=None) -> dict:
    """The rows of data/energy_experiments.csv, checked.

    >>> {name: row["manifold"] for name, row in energy_rows().items()}
    {'energy_sphere': 'sphere', 'energy_plane': 'plane', 'energy_so3': 'so3'}
    """
    rows = read_table(DATA / "energy_experiments.csv" if path is None else path, ENERGY_SCHEMA)
    for name, row in rows.items():
        if row["manifold"] not in MANIFOLDS:
            raise ValueError(f"energy experiment {name}: manifold {row['manifold']!r} is not one of {MANIFOLDS}")
    return rows


def energy_experiment(name: str) -> dict:
    """What `residual_orders` needs for one row: the manifold, sources, terms, alpha, mu and a
    `simulate(steps, h, method)` of the borrowed experiment (the plane: Fig 15a's start and target
    at (0 0) and (pi/4 0), its velocity aimed as on S^2).

    >>> e = energy_experiment("energy_plane")
    >>> e["manifold"], e["alpha"], e["mu"], [round(v, 6) for v in e["sources"][0].position]
    (Euclidean(2), 1.0, 4.0, [0.785398, 0.0])
    >>> e["simulate"](10, 0.01, "euler").shape
    (11, 6)
    """
    rows = energy_rows()
    if name not in rows:
        raise ValueError(f"energy experiment {name!r} is not a row of data/energy_experiments.csv; rows: {', '.join(rows)}")
    row = rows[name]
    if row["manifold"] == "so3":
        s = attitude_setup(row["borrows"])
        M, sources, terms, x0, v0 = s.manifold, s.sources, s.terms, s.x0, s.v0
    else:
        s = sphere_setup(row["borrows"])
        M, sources, terms, x0, v0 = s.manifold, s.sources, (), s.x0, s.v0
        if row["manifold"] == "plane":
            r = s.row
            M = Euclidean(2)
            sources = [Source((math.radians(r["target_lon"] - r["x0_lon"]), math.radians(r["target_lat"] - r["x0_lat"])),
                              Ca=r["Ca_T"], la=r["la_T"], Cr=r["Cr_T"], lr=r["lr_T"])]
            aim = math.radians(r["aim0"])
            x0, v0 = (0.0, 0.0), (r["speed0"] * math.cos(aim), r["speed0"] * math.sin(aim))

    def simulate(steps, h, method):
        return mvarp_simulate(M, sources, x0, v0, s.alpha, s.mu, steps, h, method, terms=terms)

    return dict(row=row, manifold=M, sources=sources, terms=terms, alpha=s.alpha, mu=s.mu, simulate=simulate)


def orders(name: str) -> pd.DataFrame:
    """`residual_orders` for one row of data/energy_experiments.csv.

    >>> orders("energy_torus")
    Traceback (most recent call last):
    ...
    ValueError: energy experiment 'energy_torus' is not a row of data/energy_experiments.csv; rows: energy_sphere, energy_plane, energy_so3
    """
    e = energy_experiment(name)
    r = e["row"]
    return residual_orders(e["simulate"], e["manifold"], e["sources"], e["alpha"], e["mu"], r["t_final"],
                           r["h_max"], r["halvings"], terms=e["terms"])


# ------------------------------------------------------------------------------- the trap of Fig 8
def trap_gradient(run: pd.DataFrame, sources, tail: float = 1 / 6) -> dict:
    """Does a trapped Kelly run sit at a critical point of V (claim kind at_critical_point)?

    x_bar is the mean position over the run's last `tail` (where a trapped robot stays); the ratio is
    |grad V(x_bar)| over the median |grad V| along the path before that. Also returns where |grad V|
    is smallest near x_bar (a local minimum of |grad V|^2 from x_bar, `scipy.optimize.minimize`): a
    critical point if it is 0 there (then the Hessian's eigenvalues tell a minimum, both positive, from
    a saddle), else a flat spot that holds no critical point; and how far the robot strays from it.

    >>> sources = [Source((-1.0, 0.0), Cr=1.0, lr=1.0), Source((1.0, 0.0), Cr=1.0, lr=1.0)]
    >>> x = np.r_[np.linspace(0.6, 0.0, 10), 0.0, 0.0]        # a path that stops between two repellers
    >>> d = trap_gradient(pd.DataFrame({"x": x, "y": 0.0 * x}), sources)
    >>> d["x_bar"], d["trap_gradient_ratio"], d["hessian_eigenvalues"]      # a saddle of V
    ((0.0, 0.0), 0.0, (-0.736, 0.736))
    """
    if not 0.0 < tail < 1.0:
        raise ValueError(f"tail must be a share of the run in (0, 1), got {tail!r}")
    xy = run[["x", "y"]].to_numpy()
    cut = int(round(len(xy) * (1.0 - tail)))
    x_bar = xy[cut:].mean(axis=0)
    g_path = np.linalg.norm(gradient(sources, xy[:cut]), axis=1)
    g_bar = float(np.linalg.norm(gradient(sources, x_bar)))

    def hessian(p, eps=1e-6):
        cols = [(gradient(sources, p + eps * e) - gradient(sources, p - eps * e)) / (2 * eps) for e in np.eye(2)]
        H = np.stack(cols, axis=1)
        return 0.5 * (H + H.T)

    sol = minimize(lambda p: float(np.sum(gradient(sources, p) ** 2)), x_bar,
                   jac=lambda p: 2.0 * hessian(p) @ gradient(sources, p), method="BFGS", options={"gtol": 1e-14})
    flat = sol.x
    eig = np.linalg.eigvalsh(hessian(flat))
    spread = np.linalg.norm(xy[cut:] - flat, axis=1)
    return dict(x_bar=tuple(float(v) for v in np.round(x_bar, 3)), grad_at_x_bar=g_bar,
                median_grad_along_path=float(np.median(g_path)), trap_gradient_ratio=g_bar / float(np.median(g_path)),
                flattest_point=tuple(float(v) for v in np.round(flat, 3)),
                grad_at_flattest=float(np.linalg.norm(gradient(sources, flat))),
                flattest_from_x_bar=float(np.linalg.norm(flat - x_bar)),
                hessian_eigenvalues=tuple(float(v) + 0.0 for v in np.round(eig, 3)), max_distance_from_flattest=float(spread.max()))


def loop_energy(panel: str, hs=(0.01, 0.005, 0.0025), settle: float = 0.5) -> pd.DataFrame:
    """Forward Euler's energy pump on the loops round an S^2 target (notebook 05's shrinking loops).

    Runs `panel` of data/sphere_experiments.csv by eq 52 at each h for the same time (steps x h), and
    over the last `settle` share of the run (the loops) gives: the mean of the step residual per unit
    time, its kinetic part h/2 |a|^2 (the pump, never negative), the mean speed against alpha/mu and
    the median distance to the target.

    >>> loop_energy("fig15a", hs=(0.0,))         # each h is checked before its run
    Traceback (most recent call last):
    ...
    ValueError: h must be > 0, got 0.0
    """
    base = sphere_setup(panel)
    T = base.steps * base.h
    rows = []
    for h in hs:
        h = positive("h", h)
        s = sphere_setup(panel, {"h": h, "steps": int(round(T / h))})
        run = s.simulate()
        split = euler_energy_split(s.manifold, s.sources, run, s.alpha, s.mu)
        start = int(len(split) * (1.0 - settle))
        X, Vel = positions(run), velocities(run)
        tail = slice(start, len(run))
        d = s.manifold.dist(X[tail], np.asarray(s.target.position))
        rows.append({"h": h, "residual per unit time": float(split["residual"].iloc[start:].mean() / h),
                     "pump h|a|^2/2 per unit time": float(split["kinetic"].iloc[start:].mean() / h),
                     "mean speed / (alpha/mu)": float(s.manifold.norm(X[tail], Vel[tail]).mean() / (s.alpha / s.mu)),
                     "median distance to target (rad)": float(np.median(d))})
    return pd.DataFrame(rows)


def cone_guarantee(setup) -> dict:
    """The energy bound applied to an attitude set-up's Sun cone (`varp.mvarp.setups.MvarpSetup`).

    E(t) <= E(0) + t alpha^2/(4 mu) (module docstring), while anywhere the boresight is inside the cone
    V >= -sum_j C_a^j + C_r exp(-theta_min/l_r) (each attraction is at least -C_a, each repulsion at
    least 0). When that floor is above the most energy the run can hold, the exact flow cannot enter
    the cone before t = steps x h.

    >>> d = cone_guarantee(attitude_setup("cone"))
    >>> round(d["most_energy"], 6), round(d["V_floor_in_cone"], 6), d["cannot_enter"]
    (0.132231, 0.745875, True)
    """
    x0, v0 = np.asarray(setup.x0), np.asarray(setup.v0)
    T = setup.steps * setup.h
    E0 = 0.5 * float(setup.manifold.norm(x0, v0)) ** 2 + float(potential(setup.manifold, setup.sources, x0,
                                                                          setup.terms))
    bound = E0 + T * setup.alpha ** 2 / (4.0 * setup.mu)
    cone = setup.scene["cone"]
    floor = -sum(s.Ca for s in setup.sources) + cone.Cr * math.exp(-math.radians(cone.cone_deg) / cone.lr)
    return dict(T=T, E0=E0, most_energy=bound, V_floor_in_cone=floor, cannot_enter=floor > bound)


ENERGY_CLAIMS = DATA / "energy_claims.csv"


def energy_claims(orders: dict, trap: dict) -> pd.DataFrame:
    """data/energy_claims.csv judged: orders {experiment: residual_orders table}, trap (trap_gradient of fig08)
    (the claims of notebook 09's energy analysis, on the orders and the trap this module measures)."""
    claims = C.read_claims(ENERGY_CLAIMS, "energy")
    values = {"fig08": {"trap_gradient_ratio": trap["trap_gradient_ratio"]}}
    for e, table in orders.items():
        by = table.groupby("method")["order"].first()
        values[e] = {f"energy_residual_order_{m}": float(by.get(m, math.nan)) for m in ("euler", "heun")}
    return C.evaluate(claims, values)
