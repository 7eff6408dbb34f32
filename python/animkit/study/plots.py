"""Figures of the studies (matplotlib, Agg backend when there is no display): labelled axes with
units, legends, log scales where the data span decades. Every function writes one PNG."""

import math
import os

import numpy as np

COLORS = {"ExplicitEuler": "#d62728", "SymplecticEuler": "#1f77b4", "RK4": "#2ca02c",
          "ImplicitEuler": "#9467bd", "LocalGlobal": "#ff7f0e",
          "Newton": "#9467bd", "ConjugateGradients": "#8c564b"}
MARKERS = {"ExplicitEuler": "o", "SymplecticEuler": "s", "RK4": "^", "ImplicitEuler": "D",
           "LocalGlobal": "v", "Newton": "D", "ConjugateGradients": "x"}
LABELS = {"ExplicitEuler": "explicit Euler", "SymplecticEuler": "symplectic Euler", "RK4": "RK4",
          "ImplicitEuler": "implicit Euler", "LocalGlobal": "local/global (Liu et al.)",
          "Newton": "Newton (direct solve)", "ConjugateGradients": "Baraff-Witkin CG"}
LINESTYLES = {"ExplicitEuler": "-", "SymplecticEuler": "-", "RK4": "-", "ImplicitEuler": "-", "LocalGlobal": "--",
              "Newton": "-", "ConjugateGradients": "-."}
DPI = 150


def _pyplot():
    import matplotlib

    if not os.environ.get("DISPLAY") and matplotlib.get_backend().lower() not in ("agg", "pdf", "svg"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
                         "legend.fontsize": 8.5, "axes.grid": True, "grid.alpha": 0.3,
                         "savefig.dpi": DPI, "figure.dpi": DPI})
    return plt


def _save(fig, path):
    fig.savefig(path, dpi=DPI, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path


def _plain_log_ticks(ax, which="both", scale=1.0):
    """Readable tick labels on log axes: 1, 2, 5 times powers of ten (1 and 3 over more than two
    decades) written as plain numbers times `scale` (e.g. 1e3 to label seconds in ms)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    def fmt(v, _pos):
        return "%g" % float("%.6g" % (v * scale))

    axes = {"x": [ax.xaxis], "y": [ax.yaxis], "both": [ax.xaxis, ax.yaxis]}[which]
    for axis in axes:
        lo, hi = (ax.get_xlim() if axis is ax.xaxis else ax.get_ylim())
        if lo > 0 and hi > 0 and hi / lo < 1e5:
            subs = (1.0, 2.0, 5.0) if hi / lo < 150 else (1.0, 3.0)
            axis.set_major_locator(LogLocator(base=10.0, subs=subs))
            axis.set_major_formatter(FuncFormatter(fmt))
            axis.set_minor_formatter(NullFormatter())


def _time_unit(values):
    """(scale, unit) for labelling time steps: ms below 0.1 s."""
    return (1e3, "ms") if max(values) < 0.1 else (1.0, "s")


def _value_ticks(axis, values):
    """Major ticks exactly at the swept values (e.g. the stiffnesses of a map), plain labels."""
    from matplotlib.ticker import FixedFormatter, FixedLocator, NullFormatter, NullLocator

    axis.set_major_locator(FixedLocator(list(values)))
    axis.set_major_formatter(FixedFormatter(["%g" % float("%.3g" % v) for v in values]))
    axis.set_minor_locator(NullLocator())
    axis.set_minor_formatter(NullFormatter())


def _edges(values):
    """Cell edges around log-spaced centres."""
    v = np.log(np.asarray(values, dtype=float))
    if len(v) == 1:
        return np.exp([v[0] - 0.1, v[0] + 0.1])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.exp(np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]]))


# ---- compare ------------------------------------------------------------------------------------

ENERGY_TERMS = [("Kinetic", "kinetic"), ("StructuralPotential", "structural springs"),
                ("ShearPotential", "shear springs"), ("BendPotential", "bend springs"),
                ("GravityPotential", "gravity"), ("Dissipated", "dissipated"), ("WindWork", "wind work (-)"),
                ("ContactWork", "contact work (-)"), ("PinWork", "pin work (-)"),
                ("Total", "total (ledger)")]


def energy_terms(path, table, integrators, statuses, title):
    """One panel per integrator: every energy term of the ledger over time (J)."""
    plt = _pyplot()
    n = len(integrators)
    cols = min(n, 3)
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.3 * rows), squeeze=False, sharex=True)
    t = table["Time"]
    for k, name in enumerate(integrators):
        ax = axes[k // cols][k % cols]
        for col, label in ENERGY_TERMS:
            y = table.get("%s_%s" % (col, name))
            if y is None or not np.any(np.abs(np.nan_to_num(y)) > 0):
                continue
            style = {"lw": 2.0, "color": "k"} if col == "Total" else {"lw": 1.3}
            ax.plot(t, y, label=label, **style)
        ax.set_title(LABELS.get(name, name) + ("" if statuses[name] == "ok" else " (diverged)"))
        ax.set_xlabel("time $t$ (s)")
        ax.set_ylabel("energy (J)")
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    handles, labels = [], []
    for ax in axes.flat:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 8), bbox_to_anchor=(0.5, -0.02),
               frameon=False)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.05, 1, 0.96))
    return _save(fig, path)


def _per_integrator(path, table, integrators, statuses, column, ylabel, title, log=False, step=False,
                    skip_zero=False, suffix=None, fit_stable=False, unit=""):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.8, 4.2))
    t = table["Time"]
    skipped = []
    for name in integrators:
        y = np.asarray(table.get("%s_%s" % (column, name)), dtype=float)
        if skip_zero and not np.any(np.nan_to_num(y) != 0):
            skipped.append(LABELS.get(name, name))
            continue
        if log:
            y = np.where(y > 0, y, np.nan)
        label = LABELS.get(name, name) + ((suffix or {}).get(name, ""))
        if statuses[name] != "ok":
            label += " (diverged)"
        kw = dict(color=COLORS.get(name), ls=LINESTYLES.get(name, "-"), label=label, lw=1.6)
        if step:
            ax.step(t, y, where="post", **kw)
        else:
            ax.plot(t, y, **kw)
    if log:
        ax.set_yscale("log")
    if fit_stable:
        off = _fit_to_stable(ax, table, integrators, statuses, column, unit)
        if off:
            title += "\n(off scale: %s)" % "; ".join(off)
    ax.set_xlabel("time $t$ (s)")
    ax.set_ylabel(ylabel)
    if skipped:
        title += "\n(no solver iterations: %s)" % ", ".join(skipped)
    ax.set_title(title, fontsize=9.5)
    ax.legend(loc="best")
    fig.tight_layout()
    return _save(fig, path)


def _fit_to_stable(ax, table, integrators, statuses, column, unit=""):
    """Fits the linear y axis to the runs that did not diverge, so that a blow-up does not flatten
    them. Returns a note for each diverged run that leaves the axis, with its farthest value."""
    stable = [np.asarray(table.get("%s_%s" % (column, n)), dtype=float) for n in integrators
              if statuses[n] == "ok"]
    stable = [y[np.isfinite(y)] for y in stable if np.any(np.isfinite(y))]
    if not stable or len(stable) == len(integrators):
        return []
    lo = min(float(y.min()) for y in stable)
    hi = max(float(y.max()) for y in stable)
    pad = max(0.1 * (hi - lo), 1e-6 * max(abs(lo), abs(hi)), 1e-12)
    ax.set_ylim(lo - pad, hi + pad)
    notes = []
    for n in integrators:
        if statuses[n] == "ok":
            continue
        y = np.asarray(table.get("%s_%s" % (column, n)), dtype=float)
        y = y[np.isfinite(y)]
        if y.size and (y.max() > hi + pad or y.min() < lo - pad):
            far = y.max() if y.max() > hi + pad else y.min()
            notes.append("%s, diverged, reaches %.3g%s" % (LABELS.get(n, n), far, unit))
    return notes


def total_energy(path, table, integrators, statuses, title):
    return _per_integrator(path, table, integrators, statuses, "Total", "total energy $E$ (J)", title,
                           fit_stable=True, unit=" J")


def relative_drift(path, table, integrators, statuses, title):
    return _per_integrator(path, table, integrators, statuses, "RelativeDrift",
                           r"relative drift $|E(t) - E(0)|\,/\,\max(|E(0)|, E_{scale})$", title, log=True)


def max_strain(path, table, integrators, statuses, title):
    return _per_integrator(path, table, integrators, statuses, "MaxStrain",
                           r"largest spring strain $|l - l_0|\,/\,l_0$", title, log=True)


def iterations(path, table, integrators, statuses, title, substeps):
    return _per_integrator(path, table, integrators, statuses, "Iterations",
                           "solver iterations per frame (%d steps)" % substeps, title, step=True, skip_zero=True,
                           suffix={"ImplicitEuler": " (CG or Newton iterations)",
                                   "LocalGlobal": " (global solves)"})


# ---- stability ----------------------------------------------------------------------------------

def stability_map(path, result, variant, description, params):
    """Heat maps (time step x stiffness) of stable and diverged cases, one panel per integrator,
    with the predicted limit h = z* / omega_max(ks) and the refined measured limits."""
    plt = _pyplot()
    from matplotlib.colors import LogNorm
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    hs = result["time_steps"]
    ks = result["stiffness"]
    names = result["integrators"]
    scale, unit = _time_unit(hs)
    steps = int(params["steps"])
    cases = {(r["integrator"], r["stiffness"], r["time_step"]): r for r in result["cases"]
             if r["variant"] == variant and r["phase"] == "sweep"}
    limits = {(r["integrator"], r["stiffness"]): r for r in result["limits"] if r["variant"] == variant}
    cols = 3 if len(names) + 1 > 4 else 2
    rows = int(math.ceil((len(names) + 1) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols, 3.7 * rows), squeeze=False)
    xe, ye = _edges(hs), _edges(ks)
    norm = LogNorm(vmin=1, vmax=max(steps, 2))
    cmap = plt.get_cmap("Reds_r")
    stable_color = "#b8e0b0"
    mesh = None
    for k, name in enumerate(names):
        ax = axes[k // cols][k % cols]
        fail = np.full((len(ks), len(hs)), np.nan)
        ok = np.zeros((len(ks), len(hs)))
        for i, kv in enumerate(ks):
            for j, h in enumerate(hs):
                r = cases[(name, kv, h)]
                if r["diverged"]:
                    fail[i, j] = max(r["divergence_step"], 1)
                else:
                    ok[i, j] = 1.0
        ax.pcolormesh(xe, ye, np.where(ok > 0, 1.0, np.nan), cmap=_single(stable_color), vmin=0, vmax=1,
                      shading="flat")
        mesh = ax.pcolormesh(xe, ye, fail, cmap=cmap, norm=norm, shading="flat")
        # predicted limit (and its range over the states of the run) and measured limits
        kk = np.asarray(ks)
        pred = np.array([limits[(name, kv)]["predicted_step"] for kv in ks])
        plo = np.array([limits[(name, kv)]["predicted_step_min"] for kv in ks])
        phi = np.array([limits[(name, kv)]["predicted_step_max"] for kv in ks])
        meas = np.array([limits[(name, kv)]["measured_step"] for kv in ks])
        meas_hi = np.array([limits[(name, kv)]["measured_bracket_high"] for kv in ks])
        finite = np.isfinite(pred) & (pred > 0)
        if np.any(finite):
            ax.plot(pred[finite], kk[finite], "k-", lw=1.8)
            if np.any(np.abs(phi[finite] / plo[finite] - 1) > 1e-6):
                ax.fill_betweenx(kk[finite], plo[finite], phi[finite], color="k", alpha=0.18, lw=0)
        shown = (meas > 0) & np.isfinite(meas_hi)
        ax.plot(meas[shown], kk[shown], "D", ms=5, mfc="white", mec="k", mew=1.0)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(xe[0], xe[-1])
        ax.set_ylim(ye[0], ye[-1])
        ax.set_xlabel("time step $h$ (%s)" % unit)
        ax.set_ylabel("structural stiffness $k_s$ (N/m)")
        title = LABELS.get(name, name)
        if name == "ExplicitEuler" and not np.any(finite):
            title += ": linearly unstable for every $h$"
        elif name in ("ImplicitEuler", "LocalGlobal") and not np.any(finite):
            title += ": unconditionally stable"
        ax.set_title(title, fontsize=10)
        ax.grid(False)
        _plain_log_ticks(ax, "x", scale)
        _value_ticks(ax.yaxis, ks)
    legend_ax = axes[len(names) // cols][len(names) % cols]
    legend_ax.axis("off")
    for k in range(len(names) + 1, rows * cols):
        axes[k // cols][k % cols].axis("off")
    handles = [Patch(color=stable_color, label="no divergence within %d steps" % steps),
               Patch(color=cmap(0.35), label="diverged (shade: step of divergence)"),
               Line2D([], [], color="k", lw=1.8, label=r"predicted limit, $\omega_{max}$ at rest"),
               Line2D([], [], ls="", marker="D", mfc="white", mec="k", label="measured limit (bisection)")]
    if any(abs(r["predicted_step_max"] / r["predicted_step_min"] - 1) > 1e-6 for r in limits.values()
           if 0 < r["predicted_step_min"] < math.inf):
        handles.insert(3, Patch(color="k", alpha=0.18, label=r"predicted range over the run's states"))
    legend_ax.legend(handles=handles, loc="upper left", frameon=False, fontsize=8.5)
    legend_ax.text(0.0, 0.30, "bounds: symplectic Euler $\\omega h < 2$,\n"
                   "RK4 $\\omega h < 2\\sqrt{2} \\approx 2.83$ (undamped),\n"
                   "$\\omega_{max} = \\sqrt{\\lambda_{max}(M^{-1}K)}$ (Lanczos, eigsh)",
                   transform=legend_ax.transAxes, fontsize=8.5, va="bottom")
    if mesh is not None:
        cax = legend_ax.inset_axes([0.0, 0.12, 0.9, 0.06])
        cb = fig.colorbar(mesh, cax=cax, orientation="horizontal")
        cb.set_label("step at which the run diverged")
    fig.suptitle("Stability map, %d steps per case: %s" % (steps, description), fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return _save(fig, path)


def _single(color):
    from matplotlib.colors import ListedColormap

    return ListedColormap([color])


def stability_limits(path, result, variant, description):
    """Largest stable step versus stiffness: predicted (lines) and measured (markers), and their
    ratio."""
    plt = _pyplot()
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True,
                                  gridspec_kw={"height_ratios": [2.2, 1]})
    rows = [r for r in result["limits"] if r["variant"] == variant]
    scale, unit = _time_unit(result["time_steps"])
    for name in result["integrators"]:
        rs = sorted((r for r in rows if r["integrator"] == name), key=lambda r: r["stiffness"])
        ks = np.array([r["stiffness"] for r in rs])
        pred = np.array([r["predicted_step"] for r in rs])
        meas = np.array([r["measured_step"] for r in rs])
        hi = np.array([r["measured_bracket_high"] for r in rs])
        c = COLORS.get(name)
        finite = np.isfinite(pred) & (pred > 0)
        if np.any(finite):
            ax.plot(ks[finite], pred[finite], "-", color=c, lw=1.5)
        shown = np.isfinite(hi) & (meas > 0)
        if np.any(shown):
            what = " (measured)" if np.any(finite) else " (measured; no linear bound)"
            ax.errorbar(ks[shown], meas[shown], yerr=[np.zeros(shown.sum()), hi[shown] - meas[shown]],
                        fmt=MARKERS.get(name, "o"), color=c, ms=6, mfc="none", mew=1.5, capsize=2,
                        label=LABELS.get(name, name) + what)
        if np.any(finite):
            ax.plot([], [], "-", color=c, lw=1.5, label=LABELS.get(name, name) + " (predicted)")
        both = finite & shown
        if np.any(both):
            axr.errorbar(ks[both], meas[both] / pred[both],
                         yerr=[np.zeros(both.sum()), (hi[both] - meas[both]) / pred[both]],
                         fmt=MARKERS.get(name, "o") + "-", color=c, ms=5, mfc="none", lw=1, capsize=2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylabel("largest stable step $h$ (%s)" % unit)
    ax.set_title("Largest stable step, measured (markers, bar up to the first unstable step)\n"
                 "and predicted from $\\omega_{max}$ at rest (lines): %s" % description, fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize=8)
    axr.axhspan(0.95, 1.05, color="0.88", label="within 5%")
    axr.axhline(1.0, color="k", lw=0.8)
    axr.set_xscale("log")
    axr.set_xlabel("structural stiffness $k_s$ (N/m)")
    axr.set_ylabel("measured / predicted")
    axr.legend(loc="best")
    fig.tight_layout()
    _plain_log_ticks(ax, "y", scale)
    _value_ticks(axr.xaxis, sorted(set(r["stiffness"] for r in rows)))
    return _save(fig, path)


# ---- convergence --------------------------------------------------------------------------------

def convergence(path, rows, orders, title, error_label):
    """Error at the final time versus step size, log-log, one line per integrator with its fitted
    order in the legend and the fitted line dashed."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(9.0, 4.6))
    for name, fit in orders.items():
        rs = sorted((r for r in rows if r["integrator"] == name), key=lambda r: r["time_step"])
        h = np.array([r["time_step"] for r in rs])
        e = np.array([r["error"] for r in rs])
        good = np.isfinite(e) & (e > 0)
        c = COLORS.get(name)
        ax.plot(h[good], e[good], marker=MARKERS.get(name, "o"), ls=LINESTYLES.get(name, "-"), color=c, ms=5, lw=1.3,
                label="%s: order %.2f (theory %d)" % (LABELS.get(name, name), fit["order"], fit["expected"]))
        if fit.get("h_fit"):
            hf = np.array(fit["h_fit"])
            ax.plot(hf, np.exp(fit["intercept"]) * hf ** fit["order"], "--", color=c, lw=0.9, alpha=0.8)
    if any(fit.get("h_fit") for fit in orders.values()):
        ax.plot([], [], "--", color="0.35", lw=0.9, label="least-squares fit (thin dashed, over the data)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    scale, unit = _time_unit([r["time_step"] for r in rows])
    ax.set_xlabel("time step $h$ (%s)" % unit)
    ax.set_ylabel(error_label)
    ax.set_title(title, fontsize=10)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
              title="fitted order: least-squares slope\nof log error vs log h", title_fontsize=8)
    fig.tight_layout()
    _plain_log_ticks(ax, "x", scale)
    return _save(fig, path)


def solver_convergence(path, data, title):
    """Liu et al. 2013, Fig. 2 style: relative error of the iterates of one implicit step versus
    iteration and versus run time (the fitted cost model t_k = a + b k of each solver), log scale."""
    plt = _pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10.5, 4.3))
    for name, d in data.items():
        err = np.asarray(d["relative_error"], dtype=float)
        err = np.where(err > 0, err, np.nan)
        k = np.arange(len(err))
        t = 1e3 * np.asarray(d["model_seconds"], dtype=float)
        c = COLORS.get(name)
        lab = LABELS.get(name, name)
        ls = LINESTYLES.get(name, "-")
        a1.plot(k, err, ls=ls, color=c, lw=1.6, label=lab)
        a2.plot(t[1:], err[1:], ls=ls, color=c, lw=1.6,
                label="%s: %.3g ms + %.3g ms / iteration" % (lab, 1e3 * d["cost_fixed"], 1e3 * d["cost_per_iteration"]))
    a1.set_yscale("log")
    a1.set_xlim(left=0)
    a1.set_xlabel("iterations $k$")
    a1.set_ylabel(r"relative error $|x_k - x^*|\,/\,|x_0 - x^*|$")
    a1.set_title("error versus iteration")
    a2.set_yscale("log")
    a2.set_xscale("log")
    a2.set_xlabel("run time of the step (ms)")
    a2.set_ylabel(r"relative error $|x_k - x^*|\,/\,|x_0 - x^*|$")
    a2.set_title("error versus time (cost model $t_k = a + b\\,k$ fitted to measured times)", fontsize=9.5)
    for a in (a1, a2):
        lo, hi = a.get_ylim()
        a.set_ylim(max(lo, 1e-13), hi)
    a1.legend(loc="best")
    a2.legend(loc="best", fontsize=7.5)
    fig.suptitle(title, fontsize=9.5)
    fig.tight_layout(rect=(0, 0, 1, 0.93))
    return _save(fig, path)


def objective_decrease(path, objectives, title):
    """The decrease of the local/global objective per iteration, (g_{k-1} - g_k) / (g_0 - g_1),
    log scale: positive at every iteration (monotone descent), its slope the linear rate."""
    plt = _pyplot()
    g = np.asarray(objectives, dtype=float)
    dec = g[:-1] - g[1:]
    rel = dec / dec[0] if len(dec) and dec[0] > 0 else dec
    k = np.arange(1, len(g))
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot(k, np.where(rel > 0, rel, np.nan), "-", color=COLORS["LocalGlobal"], lw=1.6,
            label=LABELS["LocalGlobal"])
    if np.any(rel <= 0):
        ax.plot(k[rel <= 0], np.full(int(np.sum(rel <= 0)), np.nanmin(np.where(rel > 0, rel, np.nan))), "kx",
                label="no decrease")
    ax.set_yscale("log")
    ax.set_xlabel("iteration $k$")
    ax.set_ylabel(r"objective decrease $(g_{k-1} - g_k)\,/\,(g_0 - g_1)$")
    ax.set_title(title, fontsize=10)
    ax.legend(loc="best")
    fig.tight_layout()
    return _save(fig, path)
