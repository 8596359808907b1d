"""Numbers in the docs come from runs (docs/TESTING.md, "Figures in the docs").

Each table of study, delay or operator figures in docs/*.md sits between markers

    <!-- figures:NAME begin -->
    <!-- made by scripts/docs-figures from COMMAND, DATE; edit the program, not this table -->
    | the table |
    <!-- figures:NAME end -->

and is the rendering of a deterministic program's JSON (forcelink-study --json). Without --check every block
is rewritten from a fresh run; with --check nothing is written and each block whose figures differ from the
fresh run's is named, with a diff, and the exit status is 1. The "made by" line (its date) is not compared.
Only the conditions some block shows are run: the check takes seconds, not the whole delay study's time.

Bench figures are timing measurements, not deterministic: their blocks are `figures-bench:NAME`, carry the
date and command of the run that made them, and are exempt from the check (it only requires that line).
"""
import argparse
import datetime
import difflib
import json
import math
import os
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import yaml

MADE_BY = "<!-- made by scripts/docs-figures from "
MARKER = re.compile(r"<!-- (figures|figures-bench):([a-z0-9-]+) (begin|end) -->")


@dataclass
class Block:
    name: str
    doc: str  # relative to the repository
    config: str  # the study config the figures come from
    render: object  # function(conditions by name) -> markdown lines
    conditions: list = field(default_factory=list)  # the conditions it shows; empty: all of the config's


def cell(value, digits=3):
    """A measure at `digits` significant figures, trailing zeros kept (12.0, 0.385, 114)."""
    if value == 0:
        return "0"
    decimals = max(0, digits - 1 - math.floor(math.log10(abs(value))))
    return f"{value:.{decimals}f}"


def energy(value):
    """[J] to 0.1 mJ, and below that in powers of ten (what TDPA leaves is 1e-7 J, not "0.0000")."""
    if value == 0:
        return "0"
    return f"{value:+.4f}" if abs(value) >= 5e-5 else f"{value:+.1e}"


def versus(average, paper, key):
    """Our value, and beside it the paper's with the ratio (docs/OPERATOR_MODEL.md: read, never tuned to)."""
    ours = cell(average[key])
    if not paper or paper.get(key) is None:
        return ours
    ratio = paper.get(key + "_ratio")
    return f"{ours} (paper {paper[key]:g}, ×{ratio:.2f})" if ratio is not None else f"{ours} (paper {paper[key]:g})"


def render_operator_study(by_name):
    """docs/OPERATOR_MODEL.md: the study's measures per condition, beside Table 3 of seed 000."""
    names = list(by_name)
    rows = [
        ("mean d (mm)", "mean_d_mm"), ("mean x (mm)", "mean_x_mm"), ("std d (mm)", "std_d_mm"),
        ("std x (mm)", "std_x_mm"), ("time (s)", "time_s"), ("errors", "errors"),
    ]
    out = ["| measure | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for label, key in rows:
        out.append(f"| {label} | " + " | ".join(versus(by_name[n]["average"], by_name[n]["paper"], key)
                                               for n in names) + " |")
    out.append("| finished | " + " | ".join(f"{by_name[n]['finished']}/{len(by_name[n]['trials'])}"
                                           for n in names) + " |")
    out.append("| rows in the skin after first contact | " +
               " | ".join(f"{100 * by_name[n]['average']['in_skin_share']:.1f} %" for n in names) + " |")
    out.append("| x in the skin / above it (mm) | " + " | ".join(
        f"{cell(by_name[n]['average']['mean_x_in_skin_mm'])} / {cell(by_name[n]['average']['mean_x_above_mm'])}"
        for n in names) + " |")
    return out


def render_delay(by_name):
    """docs/DELAY.md: the scalpel's link under delay, as forcelink-study's own delay table computes it."""
    out = ["| condition | finished | E mean (J) | E max (J) | swing (N) | d (mm) | x (mm) | time (s) |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, c in by_name.items():
        e = [t["energy_created_j"] for t in c["trials"]]
        swing = max(t["force_swing_n"] for t in c["trials"])
        a = c["average"]
        out.append(f"| {name} | {c['finished']}/{len(c['trials'])} | {energy(sum(e) / len(e))} | "
                   f"{energy(max(e))} | {swing:.2f} | {a['mean_d_mm']:.2f} | {a['mean_x_mm']:.2f} | "
                   f"{a['time_s']:.1f} |")
    return out


def render_arms(by_name):
    """docs/DELAY.md: seed 001's arms under delay, one trial per condition."""
    out = ["| condition | E (J) | swing (N·m) | track rms (rad) | track max (rad) | peak F_e (N·m) | contact |",
           "|---|---:|---:|---:|---:|---:|---:|"]
    for name, c in by_name.items():
        (t,) = c["trials"]
        k = t["coupling"]
        norm = lambda v: sum(x * x for x in v) ** 0.5  # noqa: E731
        contact = "never" if k["first_contact_s"] is None else f"{k['first_contact_s']:.2f} s"
        out.append(f"| {name} | {energy(t['energy_created_j'])} | {t['force_swing_n']:.3f} | "
                   f"{norm(k['tracking_rms']):.3f} | {norm(k['tracking_max']):.3f} | "
                   f"{k['peak_env_effort']:.3f} | {contact} |")
    return out


def render_one_operator(by_name):
    """docs/DELAY.md: the default operator's trial at 200 ms, the energy the link made and its mean rate."""
    out = ["| condition | ended by | E (J) | time (s) | E / time (mJ/s) |", "|---|---|---:|---:|---:|"]
    for name, c in by_name.items():
        (t,) = c["trials"]
        out.append(f"| {name} | {t['ended_by']} | {energy(t['energy_created_j'])} | {t['time_s']:.1f} | "
                   f"{1e3 * t['energy_created_j'] / t['time_s']:+.3f} |")
    return out


def render_deadband(by_name):
    """docs/DATA_REDUCTION.md: per condition the frames each way, their reduction from one a tick, seed 000's
    measures with their change from the same link at k = 0 (the condition with deadband_k 0 and the same
    mapping, delay and passivity), and the most energy any trial's link created, at its end and at any tick."""
    def twin(c):
        for o in by_name.values():
            if o["deadband_k"] == 0 and all(o[k] == c[k] for k in ("mapping", "round_trip_ms", "passivity",
                                                                    "free_damping_nspm", "jitter_ms")):
                return o
        return None

    def change(c, base, key):
        if base is None or base is c or base["average"][key] == 0:
            return f"{c['average'][key]:.2f}"
        return f"{c['average'][key]:.2f} ({100 * (c['average'][key] / base['average'][key] - 1):+.1f} %)"

    out = ["| condition | F_s /s | F_e /s | red → | red ← | d (mm) | x (mm) | time (s) | errors | E end (J) | "
           "E peak (J) |", "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, c in by_name.items():
        link, base = c["link"], twin(c)
        errors = f"{c['average']['errors']:.1f}"
        if base is not None and base is not c:
            errors += f" ({c['average']['errors'] - base['average']['errors']:+.1f})"
        out.append(f"| {name} | {link['demands_per_s']:.1f} | {link['feedback_per_s']:.1f} | "
                   f"{100 * link['demand_reduction']:.1f} % | {100 * link['feedback_reduction']:.1f} % | "
                   f"{change(c, base, 'mean_d_mm')} | {change(c, base, 'mean_x_mm')} | "
                   f"{change(c, base, 'time_s')} | {errors} | {energy(link['energy_created_max_j'])} | "
                   f"{energy(link['peak_created_max_j'])} |")
    return out


DELAY_SHOWN = ["VF 0 ms", "VF 20 ms", "VF 100 ms", "VF 200 ms", "VF 500 ms", "VF 20 ms TDPA", "VF 100 ms TDPA",
               "VF 200 ms TDPA", "VF 500 ms TDPA", "PF 0 ms", "PF 100 ms", "PF 500 ms", "PF 100 ms TDPA",
               "PF 500 ms TDPA"]

BLOCKS = [
    Block("operator-study", "docs/OPERATOR_MODEL.md", "configs/study/paper-tables.yaml", render_operator_study),
    Block("delay-scalpel", "docs/DELAY.md", "configs/study/delay.yaml", render_delay, DELAY_SHOWN),
    Block("delay-arms", "docs/DELAY.md", "configs/study/delay-arms.yaml", render_arms),
    Block("delay-one-operator", "docs/DELAY.md", "configs/study/delay-default-operator.yaml", render_one_operator),
    Block("deadband-sweep", "docs/DATA_REDUCTION.md", "configs/study/deadband.yaml", render_deadband),
    Block("deadband-floors", "docs/DATA_REDUCTION.md", "configs/study/deadband-floors.yaml", render_deadband),
]


def subset_config(root, config, names, directory):
    """A copy of `config` with only the conditions `names`, its paths made absolute; its file name."""
    path = os.path.join(root, config)
    with open(path, encoding="utf-8") as f:
        doc = yaml.safe_load(f)
    base = os.path.dirname(path)
    for key in ("slave_config", "master_config"):
        if key in doc:
            doc[key] = os.path.normpath(os.path.join(base, doc[key]))
    doc["operators"] = [os.path.normpath(os.path.join(base, o)) for o in doc.get("operators") or []]
    known = {c["name"] for c in doc["conditions"]}
    missing = [n for n in names if n not in known]
    if missing:
        sys.exit(f"docs-figures: {config} has no condition {missing}")
    doc["conditions"] = [c for c in doc["conditions"] if c["name"] in names]
    out = os.path.join(directory, f"{len(os.listdir(directory))}.yaml")
    with open(out, "w", encoding="utf-8") as f:
        yaml.safe_dump(doc, f, allow_unicode=True, sort_keys=False)
    return out


def study(binary, config_file):
    run = subprocess.run([binary, "--config", config_file, "--json"], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"docs-figures: forcelink-study --config {config_file} failed:\n{run.stderr}")
    return json.loads(run.stdout)["conditions"]


def run_studies(root, build):
    """Every block's conditions, each config's in one or more processes side by side: {block name: {...}}."""
    binary = os.path.join(build, "analysis", "forcelink-study")
    if not os.access(binary, os.X_OK):
        sys.exit(f"docs-figures: no {binary}: build first (./scripts/test --build-only)")
    jobs = []  # (block, config file of one chunk)
    workers = max(1, os.cpu_count() or 1)
    with tempfile.TemporaryDirectory() as directory:
        for b in BLOCKS:
            if not b.conditions:
                jobs.append((b, subset_config(root, b.config, all_conditions(root, b.config), directory)))
                continue
            chunks = [b.conditions[i::workers] for i in range(workers)]  # the long ones spread over the cores
            jobs += [(b, subset_config(root, b.config, chunk, directory)) for chunk in chunks if chunk]
        with ThreadPoolExecutor(workers) as pool:
            results = list(pool.map(lambda job: study(binary, job[1]), jobs))
    figures = {b.name: {} for b in BLOCKS}
    for (b, _), conditions in zip(jobs, results):
        for c in conditions:
            figures[b.name][c["name"]] = c
    for b in BLOCKS:  # in the block's own order
        order = b.conditions or all_conditions(root, b.config)
        figures[b.name] = {n: figures[b.name][n] for n in order}
    return figures


def all_conditions(root, config):
    with open(os.path.join(root, config), encoding="utf-8") as f:
        return [c["name"] for c in yaml.safe_load(f)["conditions"]]


def made_by(block, today):
    shown = f" ({len(block.conditions)} of its conditions)" if block.conditions else ""
    return (f"{MADE_BY}`forcelink-study --config {block.config} --json`{shown}, {today}; "
            "edit the program or the config, not this table -->")


def blocks_in(text, doc):
    """{(kind, name): (first line index inside, end line index)} of the doc's marked blocks."""
    found, open_at = {}, {}
    lines = text.split("\n")
    for i, line in enumerate(lines):
        m = MARKER.fullmatch(line.strip())
        if not m:
            continue
        key = (m.group(1), m.group(2))
        if m.group(3) == "begin":
            open_at[key] = i + 1
        elif key in open_at:
            found[key] = (open_at.pop(key), i)
        else:
            sys.exit(f"docs-figures: {doc}:{i + 1}: an end marker without its begin ({key[1]})")
    if open_at:
        sys.exit(f"docs-figures: {doc}: blocks without an end marker: {[k[1] for k in open_at]}")
    return lines, found


def figures_only(lines):
    return [line for line in lines if not line.startswith(MADE_BY)]


def main():
    parser = argparse.ArgumentParser(description="rewrite (or --check) the docs' figure blocks from runs")
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 naming the blocks that differ")
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    parser.add_argument("--build", default=None, help="the build tree (default ROOT/build)")
    parser.add_argument("--only", help="comma-separated block names: run and compare only these")
    parser.add_argument("--save", help="also write the runs' figures to this JSON file")
    parser.add_argument("--load", help="take the figures from a --save file instead of running the programs")
    args = parser.parse_args()
    root, build = args.root, args.build or os.path.join(args.root, "build")
    known = {b.name for b in BLOCKS}
    if args.only:
        chosen = args.only.split(",")
        if set(chosen) - known:
            sys.exit(f"docs-figures: no block {sorted(set(chosen) - known)} (known: {sorted(known)})")
        BLOCKS[:] = [b for b in BLOCKS if b.name in chosen]
    if args.load:
        with open(args.load, encoding="utf-8") as f:
            figures = json.load(f)
    else:
        figures = run_studies(root, build)
    figures = {b.name: figures[b.name] for b in BLOCKS}
    if args.save:
        with open(args.save, "w", encoding="utf-8") as f:
            json.dump(figures, f)
    today = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    stale = []
    for doc in sorted({b.doc for b in BLOCKS} | set(docs_with_markers(root))):
        path = os.path.join(root, doc)
        with open(path, encoding="utf-8") as f:
            lines, found = blocks_in(f.read(), doc)
        for (kind, name), (first, end) in found.items():
            if kind == "figures-bench":
                if not any(line.startswith(MADE_BY) or line.startswith("<!-- measured ") for line in lines[first:end]):
                    stale.append(f"{doc}: bench block '{name}' carries no date and command of its run")
            elif name not in known:
                stale.append(f"{doc}: block '{name}' is made by no program (scripts/lib/docs_figures.py BLOCKS)")
        replacements = []
        for b in (b for b in BLOCKS if b.doc == doc):
            if ("figures", b.name) not in found:
                stale.append(f"{doc}: has no block '{b.name}' (markers <!-- figures:{b.name} begin/end -->)")
                continue
            first, end = found[("figures", b.name)]
            fresh = b.render(figures[b.name])
            if figures_only(lines[first:end]) != fresh:
                diff = difflib.unified_diff(figures_only(lines[first:end]), fresh, "committed", "the programs now",
                                            lineterm="")
                stale.append(f"{doc}: block '{b.name}' differs from what the programs print now:\n" + "\n".join(diff))
                replacements.append((first, end, [made_by(b, today)] + fresh))
        if not args.check and replacements:
            for first, end, new in sorted(replacements, reverse=True):
                lines[first:end] = new
            with open(path, "w", encoding="utf-8") as f:
                f.write("\n".join(lines))
            print(f"docs-figures: rewrote {len(replacements)} block(s) of {doc}")
    problems = [s for s in stale if " differs from " not in s]  # a missing or unknown block: fix the doc
    for s in problems if not args.check else []:
        print(f"docs-figures: {s}", file=sys.stderr)
    if problems and not args.check:
        return 1
    if args.check:
        for s in stale:
            print(f"docs-figures --check: {s}", file=sys.stderr)
        if stale:
            print("docs-figures --check: run ./scripts/docs-figures to regenerate, and read the prose beside them",
                  file=sys.stderr)
            return 1
        print(f"docs-figures --check: {len(BLOCKS)} blocks match their programs")
    return 0


def docs_with_markers(root):
    docs = os.path.join(root, "docs")
    for name in sorted(os.listdir(docs)):
        if name.endswith(".md"):
            with open(os.path.join(docs, name), encoding="utf-8") as f:
                if MARKER.search(f.read()):
                    yield os.path.join("docs", name)


if __name__ == "__main__":
    sys.exit(main())
