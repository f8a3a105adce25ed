"""From a Kelly-robot run to the numbers that the paper's claims about Figures 2-14 need.

The plane trajectory measures it is built on (plain arrays in, a number out: `arrival_index`,
`turns_about`, ...) are every part's, in `varp.trajectory`; this module holds `metrics(run, setup, settings)`, every metric of `data/kelly_claims.csv` from one run, as a flat
dict {name: number}. The settings (what counts as arrived, a collision radius, ...) are the rows
`kelly` of `data/metric_settings.csv`, each with its reason. `metrics(..., names=[...])` computes only
the named ones (the support study's runs), the same numbers bit for bit.

>>> t = np.linspace(0.0, 1.0, 101)
>>> round(turns_about(np.cos(2 * np.pi * 3 * t), np.sin(2 * np.pi * 3 * t), (0.0, 0.0)), 3)
3.0
"""

from __future__ import annotations

import math

import numpy as np

from ..potentials import potential
from ..trajectory import (
    NAN,
    arrival_index,
    coefficient_of_variation,
    distance_to,
    first_index,
    lateral_deviation,
    path_length,
    reversal_share,
    segment_crossings,
    segment_distance,
    total_turning,
    turning_per_length,
    turns_about,
    unwrapped,
    value_range,
    wanted,
    wrap_drops,
    wrap_rises,
)




def _potential_grids(setup, extent, n=241):
    """The obstacles' repulsion C_r e^{-d/l_r} and the whole V (eq 4) on a grid, and a cell's area."""
    xs = np.linspace(extent[0], extent[1], n)
    ys = np.linspace(extent[2], extent[3], n)
    X, Y = np.meshgrid(xs, ys)
    pts = np.stack([X, Y], axis=-1)
    bulge = potential(setup.obstacles, pts) if setup.obstacles else np.zeros(X.shape)
    cell = (xs[1] - xs[0]) * (ys[1] - ys[0])
    return bulge, bulge + potential([setup.target], pts), cell


def bulge_height_shown(bulge, V) -> float:
    """The bulge as the 3D graph of V shows it: the obstacles' share of V at the surface's highest point
    over the graph's vertical range, max V - min V (a deep target pit makes the same bulge look lower).

    >>> bulge_height_shown(np.array([0.0, 2.0]), np.array([-6.0, 2.0]))
    0.25
    """
    span = float(V.max() - V.min())
    return float(bulge.flat[int(np.argmax(V))] / span) if span > 0 else NAN


def plot_extent(setup, run=None, margin: float = 2.0) -> tuple:
    """A square-ish box holding the start, the sources and the trajectory, with a margin (m)."""
    xs = [setup.start[0], setup.target.position[0], *(o.position[0] for o in setup.obstacles)]
    ys = [setup.start[1], setup.target.position[1], *(o.position[1] for o in setup.obstacles)]
    if run is not None:
        xs += [run["x"].min(), run["x"].max()]
        ys += [run["y"].min(), run["y"].max()]
    return (min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin)


#: The metrics of `metrics`, by name (what `names` may ask for).
METRICS = (
    "min_target_distance", "arrival_time", "heading_range_before_arrival_deg", "fan_mismatch_before_arrival",
    "fan_mismatch_over_alpha", "peak_thrust_before_arrival", "steering_effort_before_arrival",
    "time_of_peak_right_lead", "turns_after_arrival", "max_distance_after_arrival",
    "thrust_peak_ratio_before_after", "orbit_radius", "orbit_radius_cv", "thrust_spread_final",
    "thrust_spread_final_over_alpha", "thrust_reversal_share", "mean_thrust", "peak_thrust", "min_thrust",
    "peak_steering", "thrust_variation_rate", "path_length", "turning_per_metre", "max_path_offset",
    "turning_per_length_common", "turning_per_length_approach", "thrust_spread", "thrust_spread_over_alpha",
    "final_thrust_sum_over_alpha", "wall_distance_on_approach", "wall_side_share_on_approach", "bend_onset_time", "bend_direction", "heading_range_on_approach_deg",
    "initial_turn_direction", "wrap_drops_before_arrival", "wrap_rises_before_arrival", "bulge_height",
    "bulge_height_shown", "bulge_area", "closest_obstacle", "closest_obstacle_over_lr", "ends_on_start_side",
    "barrier_crossings")


def metrics(run, setup, settings: dict, names=None) -> dict:
    """Every metric the Kelly claims use, computed from one run (a `kelly.simulate` DataFrame).

    With `names`, only those (and what they are computed from) are computed and returned: the same
    numbers, bit for bit, as the full dict's (the support study asks for the ones its claims read).
    """
    names, want = wanted(names, METRICS)
    t = run["t"].to_numpy()
    x = run["x"].to_numpy()
    y = run["y"].to_numpy()
    FR = run["FR"].to_numpy()
    FL = run["FL"].to_numpy()
    theta_w = run["theta"].to_numpy()
    if want("heading_range_before_arrival_deg", "turning_per_metre", "turning_per_length_common",
            "turning_per_length_approach", "heading_range_on_approach_deg", "initial_turn_direction"):
        theta = unwrapped(theta_w)
    steer = FR - FL
    q = setup.target.position
    dT = distance_to(x, y, q)
    h = setup.h

    out = {}
    out["min_target_distance"] = float(dT.min())
    ia = arrival_index(dT, settings["arrival_radius"])
    arrived = ia is not None
    out["arrival_time"] = float(t[ia]) if arrived else NAN
    before = slice(0, ia if arrived and ia > 0 else len(t))
    if want("heading_range_before_arrival_deg"):
        out["heading_range_before_arrival_deg"] = math.degrees(value_range(theta[before]))
    if want("fan_mismatch_before_arrival", "fan_mismatch_over_alpha"):
        out["fan_mismatch_before_arrival"] = float(np.max(np.abs(steer[before])))
        out["fan_mismatch_over_alpha"] = out["fan_mismatch_before_arrival"] / setup.alpha
    if want("peak_thrust_before_arrival", "thrust_peak_ratio_before_after"):
        out["peak_thrust_before_arrival"] = float(np.max(np.maximum(np.abs(FR[before]),
                                                                    np.abs(FL[before]))))
    # Steering effort on the way: the integral of |F_R - F_L| dt up to arrival (N s).
    if want("steering_effort_before_arrival"):
        out["steering_effort_before_arrival"] = float(np.sum(np.abs(steer[before])) * h)
    # The right fan's lead over the left (F_R - F_L > 0 turns the robot left) peaks when?
    if want("time_of_peak_right_lead"):
        out["time_of_peak_right_lead"] = float(t[before][np.argmax(steer[before])])

    # After arrival: the orbit. Skip a settling time so the first overshoot does not count.
    if arrived:
        settle = ia + int(round(settings["settle_time"] / h))
        after = slice(min(settle, len(t) - 1), len(t))
        if want("turns_after_arrival"):
            out["turns_after_arrival"] = abs(turns_about(x[after], y[after], q))
        out["max_distance_after_arrival"] = float(dT[after].max())
        window = max(2, int(round(settings["orbit_window"] / h)))
        tail = dT[max(after.start, len(t) - window):]
        if want("thrust_peak_ratio_before_after"):
            peak_after = float(np.max(np.maximum(np.abs(FR[ia:]), np.abs(FL[ia:]))))
            out["thrust_peak_ratio_before_after"] = out["peak_thrust_before_arrival"] / peak_after
        out["orbit_radius"] = float(tail.mean())
        out["orbit_radius_cv"] = coefficient_of_variation(tail)
    else:
        for k in ("turns_after_arrival", "max_distance_after_arrival", "orbit_radius",
                  "orbit_radius_cv", "thrust_peak_ratio_before_after"):
            out[k] = NAN

    final = slice(len(t) - max(2, int(round(settings["final_window"] / h))), len(t))
    out["thrust_spread_final"] = max(value_range(FR[final]), value_range(FL[final]))
    out["thrust_spread_final_over_alpha"] = out["thrust_spread_final"] / setup.alpha
    # The fans' settled push: the mean of F_R + F_L over the last window, in units of alpha (eqs 22-23:
    # F_R + F_L = alpha + (-grad V).xi, so 0 where the potential's part cancels alpha).
    if want("final_thrust_sum_over_alpha"):
        out["final_thrust_sum_over_alpha"] = float(np.mean(FR[final] + FL[final])) / setup.alpha
    # The thrusts' spread: each fan's standard deviation over the run, the mean of the two (N).
    if want("thrust_spread", "thrust_spread_over_alpha"):
        out["thrust_spread"] = 0.5 * (float(np.std(FR)) + float(np.std(FL)))
        out["thrust_spread_over_alpha"] = out["thrust_spread"] / setup.alpha
    if want("thrust_reversal_share"):
        out["thrust_reversal_share"] = 0.5 * (reversal_share(FR) + reversal_share(FL))
    if want("mean_thrust"):
        out["mean_thrust"] = float(np.mean(0.5 * (FR + FL)))
    if want("peak_thrust"):
        out["peak_thrust"] = float(np.max(np.maximum(np.abs(FR), np.abs(FL))))
    out["min_thrust"] = float(min(FR.min(), FL.min()))
    if want("peak_steering"):
        out["peak_steering"] = float(np.max(np.abs(steer)))
    if want("thrust_variation_rate"):
        out["thrust_variation_rate"] = float((np.sum(np.abs(np.diff(FR))) + np.sum(np.abs(np.diff(FL))))
                                             / (2.0 * (t[-1] - t[0])))
    if want("path_length", "turning_per_metre"):
        length = path_length(x, y)
        out["path_length"] = length
        if want("turning_per_metre"):
            out["turning_per_metre"] = total_turning(theta) / length if length > 0 else NAN
    if want("max_path_offset"):
        out["max_path_offset"] = float(np.max(np.abs(lateral_deviation(x, y, setup.start, q))))
    # Turning per metre over the window every run of the table has (the first common_window s).
    if want("turning_per_length_common"):
        common = slice(0, min(len(t), int(round(settings["common_window"] / h)) + 1))
        out["turning_per_length_common"] = turning_per_length(theta[common], x[common], y[common])
    # ... and on the approach alone: from the start to the first arrival (the whole run without one).
    if want("turning_per_length_approach"):
        out["turning_per_length_approach"] = turning_per_length(theta[before], x[before], y[before])

    # The bend: the first time the fans disagree by more than a set fraction of alpha.
    if want("bend_onset_time", "bend_direction", "heading_range_on_approach_deg"):
        ib = first_index(np.abs(steer) > settings["bend_fraction"] * setup.alpha)
        out["bend_onset_time"] = float(t[ib]) if ib is not None else NAN
        out["bend_direction"] = float(np.sign(steer[ib])) if ib is not None else NAN
    # The approach: up to the first of the bend's onset and the arrival. An event at the first row
    # ends nothing (as for `before` above): fans that disagree from the start turn the robot at once,
    # and that turn belongs to its approach, which then runs on to the arrival.
    if want("heading_range_on_approach_deg"):
        ends = [i for i in (ib, ia) if i is not None and i > 0]
        out["heading_range_on_approach_deg"] = math.degrees(value_range(theta[:min(ends) if ends else len(t)]))

    # The first turn of the heading: its sign (+1 counter-clockwise) and the wraps of theta.
    if want("initial_turn_direction"):
        it = first_index(np.abs(theta - theta[0]) > math.radians(settings["turn_detect_deg"]))
        out["initial_turn_direction"] = float(np.sign(theta[it] - theta[0])) if it is not None else 0.0
    out["wrap_drops_before_arrival"] = float(wrap_drops(theta_w[before]))
    out["wrap_rises_before_arrival"] = float(wrap_rises(theta_w[before]))

    if want("bulge_height", "bulge_height_shown", "bulge_area"):
        bulge, V, cell = _potential_grids(setup, plot_extent(setup, margin=4.0))
        out["bulge_height"] = float(bulge.max())
        out["bulge_height_shown"] = bulge_height_shown(bulge, V) if setup.obstacles else NAN
        out["bulge_area"] = float(np.count_nonzero(bulge > settings["bulge_level"]) * cell)
    if setup.obstacles:
        if want("closest_obstacle", "closest_obstacle_over_lr"):
            clear = [float(distance_to(x, y, o.position).min()) for o in setup.obstacles]
            out["closest_obstacle"] = min(clear)
            out["closest_obstacle_over_lr"] = min(c / o.lr for c, o in zip(clear, setup.obstacles))
        first, last = setup.obstacles[0].position, setup.obstacles[-1].position
        if first != last:  # a row of obstacles: which side of its line does the run end on?
            side = lateral_deviation(np.array([setup.start[0], x[-1]]),
                                       np.array([setup.start[1], y[-1]]), first, last)
            out["ends_on_start_side"] = float(np.sign(side[0]) == np.sign(side[1]))
            if want("barrier_crossings"):
                out["barrier_crossings"] = float(segment_crossings(x, y, first, last))
            # Along a wall: how near its segment the approach keeps, and how much of it on the start's side.
            if want("wall_distance_on_approach"):
                out["wall_distance_on_approach"] = float(np.mean(segment_distance(x[before], y[before], first, last)))
            if want("wall_side_share_on_approach"):
                lat = lateral_deviation(x[before], y[before], first, last)
                start_side = np.sign(lateral_deviation([setup.start[0]], [setup.start[1]], first, last)[0])
                out["wall_side_share_on_approach"] = float(np.mean(np.sign(lat) == start_side))
        else:
            for k in ("ends_on_start_side", "barrier_crossings", "wall_distance_on_approach",
                      "wall_side_share_on_approach"):
                out[k] = NAN
    else:
        for k in ("closest_obstacle", "closest_obstacle_over_lr", "ends_on_start_side", "barrier_crossings",
                  "wall_distance_on_approach", "wall_side_share_on_approach"):
            out[k] = NAN
    return out if names is None else {k: out[k] for k in METRICS if k in names}
