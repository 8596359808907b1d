"""Figures for forcelink recordings, two-port sweeps and studies (matplotlib, Debian's python3-matplotlib).

The numbers come from forcelink-analyze, so the plots and the tables share one implementation of the measures.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {k: [float(r[k]) for r in rows if r[k] != ""] for k in rows[0]} if rows else {}


def save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
    print(path)


def plot_run(run_csv, analysis_json, series_csv, out_dir):
    run = read_csv(run_csv)
    meta = json.load(open(analysis_json))
    series = read_csv(series_csv)
    t = run["t_s"]
    contact_t = meta["first_contact_s"] if meta["touched_skin"] else None

    # Fig. 8: forces on the user along each axis (the device renders -F_m).
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 6))
    for ax, axis, name in zip(axes, "xyz", ("u1 (normal)", "u2", "u3")):
        ax.plot(t, [-f for f in run[f"fm_{axis}_n"]], lw=0.8)
        if contact_t is not None:
            ax.axvline(contact_t, ls="--", color="k", lw=0.8, label="first contact")
        ax.set_ylabel(f"force {name} (N)")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("time (s)")
    fig.suptitle("Forces applied to the operator by the haptic device")
    save(fig, out_dir, "fig8_forces.png")

    # Fig. 9: the path followed on the skin against the assigned path.
    fig, ax = plt.subplots(figsize=(7, 5))
    path = meta["task"]["path_m"] + meta["task"]["path_m"][:1]
    ax.plot([p[0] * 1e3 for p in path], [p[1] * 1e3 for p in path], color="tab:blue", lw=2, label="assigned path")
    start = next((i for i, c in enumerate(run["contact"]) if c), None)
    if start is not None:
        ax.plot([y * 1e3 for y in run["ps_y_m"][start:]], [z * 1e3 for z in run["ps_z_m"][start:]],
                color="tab:red", lw=0.7, label="scalpel after first contact")
    ax.set_xlabel("u2 (mm)")
    ax.set_ylabel("u3 (mm)")
    ax.set_aspect("equal")
    ax.legend()
    ax.grid(alpha=0.3)
    ax.set_title("Path followed on the skin")
    save(fig, out_dir, "fig9_path.png")

    # Fig. 11: d over time, the error threshold and the counted peaks.
    fig, ax = plt.subplots(figsize=(8, 4))
    if series:
        ax.plot(series["t_s"], [d * 1e3 for d in series["d_m"]], lw=0.8, label="d (to the path's segments)")
        peaks = meta["error_peaks_s"]
        lookup = dict(zip(series["t_s"], series["d_m"]))
        ax.plot(peaks, [lookup.get(p, 0) * 1e3 for p in peaks], "o", color="red", label=f"errors: {len(peaks)}")
    ax.axhline(meta["task"]["error_threshold_m"] * 1e3, ls="--", color="red", lw=1, label="error threshold")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("d (mm)")
    ax.legend()
    ax.grid(alpha=0.3)
    ax.set_title("Distance to the assigned path")
    save(fig, out_dir, "fig11_distance.png")


def plot_link(out_dir, *run_csvs):
    """The link's energy and the contact force against time, one line per recording (docs/DELAY.md)."""
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(9, 7))
    for path in run_csvs:
        run = read_csv(path)
        if "energy_in_j" not in run:
            sys.exit(f"scripts/plot-link: {path} has no energy columns (recorded before protocol 1.4)")
        label = os.path.splitext(os.path.basename(path))[0]
        t = run["t_s"]
        axes[0].plot(t, [o - i for o, i in zip(run["energy_out_j"], run["energy_in_j"])], lw=0.9, label=label)
        axes[1].plot(t, [(x * x + y * y + z * z) ** 0.5 for x, y, z in zip(run["fe_x_n"], run["fe_y_n"], run["fe_z_n"])],
                     lw=0.7, label=label)
        axes[2].plot(t, run["passivity_alpha"], lw=0.7, label=label)
    axes[0].axhline(0, color="k", lw=0.6)
    axes[0].set_ylabel("energy created (J)")
    axes[1].set_ylabel("|F_e| (N or N*m)")
    axes[2].set_ylabel("master's TDPA damping")
    axes[2].set_xlabel("time (s)")
    axes[0].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle("The link's energy (out - in, as the master knew it) and the contact force")
    save(fig, out_dir, "link_energy.png")


def plot_twoport(twoport_json, out_dir):
    data = json.load(open(twoport_json))["twoport"]
    f = [p["frequency_hz"] for p in data]
    fig, (mag, phase) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for key, style in (("h11", "-"), ("h12", "-"), ("h21", "--"), ("h22", "-")):
        mag.loglog(f, [p[key]["mag"] for p in data], style, label=key)
        phase.semilogx(f, [p[key]["phase_deg"] for p in data], style, label=key)
    mag.axhline(1.0, color="k", lw=0.6, ls=":")
    mag.set_ylabel("|h_ij| (SI)")
    phase.set_ylabel("phase (deg)")
    phase.set_xlabel("frequency (Hz)")
    mag.legend(ncol=4)
    for ax in (mag, phase):
        ax.grid(alpha=0.3, which="both")
    mag.set_title("Hybrid parameters of the 1-DOF teleoperator (ideal: |h12| = |h21| = 1, h11 = h22 = 0)")
    save(fig, out_dir, "twoport_bode.png")


def plot_study(results_json, out_dir):
    every = json.load(open(results_json))["conditions"]
    if any(c.get("deadband_k", 0) > 0 for c in every):
        plot_deadband(every, out_dir)
    full_rate = [c for c in every if c.get("deadband_k", 0) == 0]
    if any(c.get("round_trip_ms", 0) > 0 for c in full_rate):
        plot_delay(full_rate, out_dir)
    conditions = [c for c in every if c["mapping"] != "coupling"]  # seed 000's measures are the scalpel's
    if not conditions:
        return
    measures = [("mean_d_mm", "mean d (mm)"), ("mean_x_mm", "mean x (mm)"), ("std_d_mm", "std d (mm)"),
                ("std_x_mm", "std x (mm)"), ("time_s", "time (s)"), ("errors", "error")]
    fig, axes = plt.subplots(1, len(measures), figsize=(3 * len(measures), 4))
    names = [c["name"] for c in conditions]
    for ax, (key, label) in zip(axes, measures):
        ax.bar(range(len(conditions)), [c["average"][key] for c in conditions],
               color=[f"C{i}" for i in range(len(conditions))])
        ax.set_title(label)
        ax.set_xticks(range(len(conditions)))
        ax.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle("Overall averages per condition (Table 3 analogue); finished: " +
                 ", ".join(f"{c['name']} {c['finished']}/{len(c['trials'])}" for c in conditions))
    save(fig, out_dir, "study_comparison.png")


def plot_delay(conditions, out_dir):
    """The measures against the round trip, one line per mapping and passivity (docs/DELAY.md): the scalpel's
    conditions in study_delay.png, the arms' (the coupling) in study_delay_arms.png."""
    def mean(key):
        return lambda c: sum(t[key] for t in c["trials"]) / len(c["trials"])

    scalpel = [c for c in conditions if c["mapping"] != "coupling"]
    arms = [c for c in conditions if c["mapping"] == "coupling"]
    if scalpel:
        delay_figure(scalpel, [("energy created (J, mean)", mean("energy_created_j")),
                               ("finished", lambda c: c["finished"]),
                               ("largest |F_e| swing in 0.25 s (N)", lambda c: max(t["force_swing_n"] for t in c["trials"])),
                               ("mean x (mm)", lambda c: c["average"]["mean_x_mm"]),
                               ("mean d (mm)", lambda c: c["average"]["mean_d_mm"]),
                               ("time (s)", lambda c: c["average"]["time_s"])],
                     "The link under delay: plain (solid) and TDPA (dashed)", out_dir, "study_delay.png")
    if arms:
        coupling = lambda key: (lambda c: max(t["coupling"][key] for t in c["trials"]))
        delay_figure(arms, [("energy created (J)", mean("energy_created_j")),
                            ("largest |F_e| swing in 0.25 s (N*m)", lambda c: max(t["force_swing_n"] for t in c["trials"])),
                            ("peak wall torque (N*m)", coupling("peak_env_effort")),
                            ("tracking rms |q_m - q_s| (rad)", lambda c: max(t["coupling"]["tracking_rms"][0] for t in c["trials"])),
                            ("tracking max (rad)", lambda c: max(t["coupling"]["tracking_max"][0] for t in c["trials"])),
                            ("first contact (s; -1 never)", lambda c: max(t["coupling"]["first_contact_s"] if t["coupling"]["first_contact_s"] is not None else -1 for t in c["trials"]))],
                     "Seed 001's arms under delay: plain (solid) and TDPA (dashed)", out_dir, "study_delay_arms.png")


def plot_deadband(conditions, out_dir):
    """The perceptual deadband (docs/DATA_REDUCTION.md): the frames' reduction each way against k, beside seed
    000's measures and the link's energy, one line per link (round trip, passivity): study_deadband.png."""
    groups = {}
    for c in conditions:
        groups.setdefault((c.get("round_trip_ms", 0), c.get("passivity", "none")), []).append(c)
    panels = [("frames F_s, master -> slave: reduction (%)", lambda c: 100 * c["link"]["demand_reduction"]),
              ("frames F_e, slave -> master: reduction (%)", lambda c: 100 * c["link"]["feedback_reduction"]),
              ("mean d (mm)", lambda c: c["average"]["mean_d_mm"]),
              ("mean x (mm)", lambda c: c["average"]["mean_x_mm"]),
              ("time (s)", lambda c: c["average"]["time_s"]),
              ("error", lambda c: c["average"]["errors"]),
              ("energy created, end (J, largest)", lambda c: c["link"]["energy_created_max_j"]),
              ("energy created, peak (J, largest)", lambda c: c["link"]["peak_created_max_j"])]
    fig, axes = plt.subplots(2, 4, figsize=(17, 7))
    for ax, (label, value) in zip(axes.flat, panels):
        for (rtt, passivity), cs in sorted(groups.items()):
            cs = sorted(cs, key=lambda c: c["deadband_k"])
            ax.plot([100 * c["deadband_k"] for c in cs], [value(c) for c in cs], marker="o",
                    linestyle="-" if passivity == "none" else "--", label=f"{rtt:g} ms, {passivity}")
        ax.set_xlabel("deadband k (%)")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle("The perceptual deadband both ways: reduction against k, beside the measures")
    save(fig, out_dir, "study_deadband.png")


def delay_figure(conditions, panels, title, out_dir, name):
    groups = {}
    for c in conditions:
        groups.setdefault((c["mapping"], c.get("passivity", "none")), []).append(c)
    fig, axes = plt.subplots(2, 3, figsize=(13, 7))
    for ax, (label, value) in zip(axes.flat, panels):
        for (mapping, passivity), cs in sorted(groups.items()):
            cs = sorted(cs, key=lambda c: c["round_trip_ms"])
            ax.plot([c["round_trip_ms"] for c in cs], [value(c) for c in cs], marker="o",
                    linestyle="-" if passivity == "none" else "--", label=f"{mapping}, {passivity}")
        ax.set_xscale("symlog", linthresh=10)
        ax.set_xlabel("round trip (ms)")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle(title)
    save(fig, out_dir, name)


if __name__ == "__main__":
    kind, *args = sys.argv[1:]
    {"run": plot_run, "twoport": plot_twoport, "study": plot_study, "link": plot_link}[kind](*args)
