"""The accuracy figure: what each knob of the pipeline buys and what it costs.  Only plots
and tabulates the records of ``analysis.observables.accuracy``."""

import numpy as np

from analysis.figures.common import pyplot, save_figure, write_table_markdown


def _mean(records, key):
    v = np.array([r[key] for r in records], float)
    v = v[np.isfinite(v)]
    return (float(v.mean()), float(v.std())) if v.size else (np.nan, np.nan)


def _failed(records, *keys):
    return int(sum(r.get(k, 0) for r in records for k in keys))


def accuracy_figure(aqs, contacts, forces, solutions, sizes, png, table, summary_md):
    """``aqs`` / ``contacts``: {setting: [record per run]}; ``forces``: {(setting, mu):
    [records]}; ``solutions``: [records by S]; ``sizes``: {N: record}."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(17, 11), constrained_layout=True)
    (ax_a, ax_r, ax_c), (ax_f, ax_s, ax_n) = axes
    summary, long_rows = [], []

    def note(stage, setting, recs, keys, system=None):
        for r in recs:
            for k in keys:
                long_rows.append([stage, setting, r.get("system", system), k, r.get(k)])

    # (a), (b) AQS
    colors = plt.cm.tab10(np.arange(len(aqs)))
    for color, (setting, recs) in zip(colors, aqs.items()):
        t, te = _mean(recs, "seconds_per_strain")
        z, ze = _mean(recs, "z_all_ss")
        fn, _ = _mean(recs, "fnorm_median")
        bad = _failed(recs, "n_unconverged", "n_frames_failed")
        marker = "X" if bad else "o"
        ax_a.errorbar(t, z, xerr=te, yerr=ze, fmt=marker, color=color, ms=9, capsize=3,
                      label=f"{setting}" + (f"  FAILED: {bad} steps/frames" if bad else ""))
        ax_r.plot(t, fn, marker, color=color, ms=9)
        kinds = sorted({r["jamming_kind"] for r in recs})
        ax_r.annotate("/".join(kinds), (t, fn), fontsize=6, xytext=(4, 4), textcoords="offset points")
        note("aqs", setting, recs, ("seconds_per_strain", "z_ss", "z_all_ss", "fnorm_median",
                                    "n_unconverged", "n_fire_retry", "jamming_strain", "jamming_kind",
                                    "n_frames_failed"))
        summary.append(["AQS", setting, f"{t:.3g} s/strain", f"Z_all {z:.3f} +- {ze:.3f}",
                        f"|F| {fn:.2g}", f"{bad}"])
    for ax in (ax_a, ax_r):
        ax.set_xscale("log")
        ax.set_xlabel("seconds per unit strain (AQS job, benchmark file)")
    ax_a.set_ylabel("steady-state Z = 2C/N")
    ax_a.legend(fontsize=6, loc="upper left", bbox_to_anchor=(0, -0.12), ncol=2, frameon=False)
    ax_a.set_title("(a) AQS: strain step, force tolerance, iteration cap (3D runs, mean +- std)", fontsize=9)
    ax_r.set_yscale("log")
    ax_r.set_ylabel("median |F| where the minimiser stopped (LAMMPS fnorm)")
    ax_r.set_title("(b) residual force; text: BCM jamming outcome (found / from-start / never)", fontsize=9)

    # (c) contact definition
    xs, zs, za, lb = [], [], [], []
    for setting, recs in contacts.items():
        x = 0.0 if setting == "scene" else float(setting.split("=")[1])
        xs.append(x)
        zs.append(_mean(recs, "z_ss")[0])
        za.append(_mean(recs, "z_all_ss")[0])
        lb.append(_mean(recs, "load_bearing_fraction")[0])
        note("contacts", setting, recs, ("z_ss", "z_all_ss", "load_bearing_fraction", "n_frames_failed"))
        summary.append(["contacts", setting, "-", f"Z_all {za[-1]:.3f}", f"load-bearing {lb[-1]:.3f}",
                        f"{_failed(recs, 'n_frames_failed')}"])
    order = np.argsort(xs)
    positive = [x for x in xs if x > 0]
    zero_at = min(positive) / 10 if positive else 1.0       # where overlap_min = 0 is drawn
    xs_plot = np.where(np.asarray(xs) > 0, xs, zero_at)[order]
    ax_c.semilogx(xs_plot, np.asarray(za)[order], "o-", label="Z = 2C/N")
    ax_c.semilogx(xs_plot, np.asarray(zs)[order], "s-", label="Z, rattlers removed")
    ax_c.set_xlabel(f"overlap_min (contact: overlap > overlap_min (R_i + R_j)); 0 drawn at {zero_at:g}")
    ax_c.set_ylabel("steady-state Z")
    ax2 = ax_c.twinx()
    ax2.semilogx(xs_plot, np.asarray(lb)[order], "d--", color="tab:red", label="load-bearing fraction")
    ax2.set_ylabel("fraction of contacts carrying load (BCM mu = inf)", color="tab:red")
    ax_c.legend(fontsize=7, loc="lower left")
    ax_c.set_title("(c) contact definition", fontsize=9)

    # (d) force balance: method / tolerance
    for (setting, mu), recs in forces.items():
        t, _ = _mean(recs, "seconds_per_solution")
        r, _ = _mean(recs, "rel_residual_max")
        u, _ = _mean(recs, "rel_residual_unpolished_max")
        bad = _failed(recs, "n_frames_failed")
        color = "tab:blue" if mu == "inf" else "tab:orange"
        ax_f.loglog(t, max(r, 1e-17), "X" if bad else "o", color=color, ms=9)
        ax_f.loglog(t, max(u, 1e-17), "X" if bad else "^", color=color, ms=7, mfc="none")
        ax_f.annotate(f"{setting} mu={mu}" + (f" FAILED {bad}" if bad else ""), (t, max(u, 1e-17)),
                      fontsize=6, xytext=(4, 2), textcoords="offset points",
                      color="red" if bad else "black")
        note("forces", f"{setting} mu={mu}", recs, ("seconds_per_solution", "rel_residual_max",
                                                    "rel_residual_unpolished_max", "n_frames_failed",
                                                    "n_frames_solved", "n_frames_unjammed"))
        summary.append(["force balance", f"{setting}, mu = {mu}", f"{t:.3g} s/solution",
                        f"residual {r:.1e} (own {u:.1e})", "-", f"{bad}"])
    ax_f.set_xlabel("seconds per solution (solver timer)")
    ax_f.set_ylabel("max relative residual (filled: final; open: the method's own)")
    ax_f.set_title("(d) force balance (blue mu = inf, orange mu = 1; X: frames failed)", fontsize=9)

    # (e) ensemble size
    S = [r["solutions"] for r in solutions]
    ax_s.errorbar(S, [r["alpha_mean"] for r in solutions], yerr=[r["alpha_error"] for r in solutions],
                  fmt="o-", capsize=3, label=r"$\alpha_{mean}$ (deg) +- standard error over frames")
    ax_s.set_xscale("log", base=2)
    ax_s.set_xlabel("solutions per frame S")
    ax_s.set_ylabel(r"$\alpha_{mean}$ (deg)")
    ax3 = ax_s.twinx()
    ax3.errorbar(S, [r["theta"] for r in solutions], yerr=[r["theta_error"] for r in solutions],
                 fmt="s--", color="tab:green", capsize=3)
    ax3.set_ylabel(r"$\theta$ (green) +- its fit error", color="tab:green")
    for r in solutions:
        ax_s.annotate(f"{r['seconds_per_frame']:.2g} s", (r["solutions"], r["alpha_mean"]), fontsize=7,
                      xytext=(3, -10), textcoords="offset points")
        long_rows += [["solutions", r["solutions"], "3d", k, r[k]] for k in
                      ("alpha_mean", "alpha_error", "theta", "theta_error", "seconds_per_frame", "n_frames")]
        if not r["n_frames"]:
            summary.append(["ensemble", f"S = {r['solutions']}", "-", "no solved frame", "-", "0"])
            continue
        summary.append(["ensemble", f"S = {r['solutions']}", f"{r['seconds_per_frame']:.3g} s/frame",
                        f"alpha {r['alpha_mean']:.2f} +- {r['alpha_error']:.2f}",
                        f"theta {r['theta']:.3f} +- {r['theta_error']:.3f}", "0"])
    ax_s.legend(fontsize=7)
    ax_s.set_title("(e) ensemble size (text: solver seconds per frame)", fontsize=9)

    # (f) sizes
    N = sorted(sizes)
    for key, label in (("aqs_seconds", "AQS job"), ("forces_seconds", "BCM job (mu = inf)"),
                       ("job_seconds", "rigidity job"), ("time_game_s", "pebble game per frame"),
                       ("time_percolation_s", "percolation per frame")):
        ax_n.loglog(N, [sizes[n][key] for n in N], "o-", label=label)
    ax_n.set_xlabel("2D system size N")
    ax_n.set_ylabel("seconds")
    ax4 = ax_n.twinx()
    ax4.plot(N, [sizes[n]["z_rigid"] for n in N], "s--", color="k", label="Z_c rigid")
    ax4.plot(N, [sizes[n]["z_stressed"] for n in N], "d--", color="grey", label="Z_c rigid + stress")
    ax4.set_ylabel("percolation threshold Z_c (P = 1/2, all)")
    ax_n.legend(fontsize=6, loc="upper left")
    ax4.legend(fontsize=6, loc="lower right")
    ax_n.set_title("(f) system size: job times and the thresholds' finite-size shift", fontsize=9)
    for n in N:
        long_rows += [["sizes", n, "2d", k, v] for k, v in sizes[n].items()]
        summary.append(["size", f"2D N = {n}", f"AQS {sizes[n]['aqs_seconds']:.3g} s, rigidity "
                        f"{sizes[n]['job_seconds']:.3g} s", f"Z_c rigid {sizes[n]['z_rigid']:.3f}",
                        f"rigid+stress {sizes[n]['z_stressed']:.3f}", "0"])
    fig.suptitle("What accuracy costs: every point measured by this workflow on this machine")
    save_figure(plt, fig, png, table, ["stage", "setting", "system", "quantity", "value"], long_rows)
    write_table_markdown(summary_md, ["stage", "setting", "cost", "accuracy", "also", "failures"], summary,
                         "What accuracy costs (means over the runs of each setting; the CSV has every run).")
