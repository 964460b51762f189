# SPDX-License-Identifier: MIT
"""matplotlib figures of the result objects: phase portrait, bifurcation diagram, regime map.

Each function draws into `ax` (a new figure's axes when None) and returns the axes. Axes are
in engineering units (mm, mm/s, kN); the data stay SI.
"""
import numpy as np


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(6, 4.5))[1]


def phase_portrait(result, ax=None, body="frame", tail_fraction=0.2, **style):
    """Phase portrait v(w) of the frame (body="frame": w1, v1) or the load ("load": w2, v2).

    result: a Simulation (the last tail_fraction of its time series), a RegimeReport (its
    steady cycle), or a dict with key "report" (an attractor of find_attractors).
    """
    if isinstance(result, dict) and "report" in result:
        result = result["report"]
    w, v = ("w1_m", "v1_mps") if body == "frame" else ("w2_m", "v2_mps")
    if hasattr(result, "portrait"):
        data = result.portrait
        label = f"{result.regime}" + (f" k={result.multiplicity}" if result.multiplicity else "")
    else:
        data = result.time_series
        if len(data["t_s"]) == 0:
            raise ValueError("the simulation has no time series (simulate(..., timeseries=True))")
        first = int(len(data["t_s"]) * (1.0 - tail_fraction))
        data = {key: values[first:] for key, values in data.items()}
        label = result.case.name
    ax = _axes(ax)
    ax.plot(np.asarray(data[w]) * 1e3, np.asarray(data[v]) * 1e3, lw=style.pop("lw", 0.8), label=label, **style)
    name = "frame w1" if body == "frame" else "load w2"
    ax.set_xlabel(f"{name}, mm (positive down)")
    ax.set_ylabel(f"velocity {'v1' if body == 'frame' else 'v2'}, mm/s")
    ax.set_title("Phase portrait")
    ax.legend(loc="best", fontsize="small")
    return ax


def _value_scale(key):
    if key.endswith("offset") or key.endswith("box"):
        return 1e3, "mm"
    if "stiffness" in key:
        return 1e-3, "kN/m"
    if key.endswith("mass"):
        return 1.0, "kg"
    if key.endswith("frequency"):
        return 1.0, "Hz"
    return 1.0, "SI"


def bifurcation_diagram(result, ax=None, quantity="stroboscope_w1_m", **style):
    """Stroboscopic w1 (mm) against the swept key: the continuation branches up (blue) and
    down (orange) of sweep(..., bifurcation=True), or every attractor of every point of a
    plain 1-D sweep."""
    key = result.axes[0][0]
    scale, unit = _value_scale(key)
    ax = _axes(ax)
    factor = 1e3 if quantity.endswith("_m") else (1e-3 if quantity.endswith("_n") else 1.0)
    series = []
    if result.up or result.down:
        series = [("up", result.up, "tab:blue"), ("down", result.down, "tab:orange")]
    else:
        steps = []
        for point in result.points:
            if point is None:
                continue
            for attractor in point["attractors"]:
                steps.append({"value": point["values"][0], quantity: attractor[quantity]})
        series = [("attractors", steps, "k")]
    for label, steps, colour in series:
        xs, ys = [], []
        for step in steps:
            ys_step = np.atleast_1d(step[quantity]) * factor
            xs.extend([step["value"] * scale] * len(ys_step))
            ys.extend(ys_step)
        ax.scatter(xs, ys, s=style.get("s", 4), color=colour, label=label, alpha=0.7)
    ax.set_xlabel(f"{key}, {unit}")
    ylabel = {"stroboscope_w1_m": "stroboscopic w1, mm", "impact_peaks_n": "impact peak force, kN"}
    ax.set_ylabel(ylabel.get(quantity, quantity))
    ax.set_title("Bifurcation diagram")
    ax.legend(loc="best", fontsize="small")
    return ax


def regime_map(result, ax=None, what="code", **style):
    """The dominant regime at every point of a sweep: multiplicity k (what="code": k, 0 no
    period, -1 no impacts, -2 diverged) or another SweepResult.dominant() quantity (sigma, ...);
    a colour map for two axes, a step line for one."""
    values = result.dominant(what)
    ax = _axes(ax)
    key0, x = result.axes[0]
    s0, u0 = _value_scale(key0)
    if len(result.axes) == 1:
        ax.step(x * s0, values, where="mid", **style)
        ax.set_xlabel(f"{key0}, {u0}")
        ax.set_ylabel("multiplicity k" if what == "code" else what)
    else:
        key1, y = result.axes[1]
        s1, u1 = _value_scale(key1)
        mesh = ax.pcolormesh(x * s0, y * s1, values, shading="nearest", cmap=style.pop("cmap", "viridis"), **style)
        ax.figure.colorbar(mesh, ax=ax, label="multiplicity k" if what == "code" else what)
        ax.set_xlabel(f"{key0}, {u0}")
        ax.set_ylabel(f"{key1}, {u1}")
    ax.set_title("Regime map" if what == "code" else f"Map of {what}")
    return ax
