"""The bench's figures in the docs, rendered from one run's JSON (docs/TESTING.md, "Figures in the docs").

    ./scripts/bench-figures out/bench.json           rewrite the blocks this file renders from that run
    ./scripts/bench-figures out/bench.json --only X  only the blocks named (comma-separated)

A bench block is `<!-- figures-bench:NAME begin -->` … `end`. Its first line says which run made it; the rest is
rendered here from the JSON, so no figure is typed by hand. Bench figures are timings (or counts of a timed
run): docs-figures --check does not compare them, it only requires that line.
"""
import argparse
import datetime
import json
import os
import re
import sys

MARKER = re.compile(r"<!-- figures-bench:([a-z0-9-]+) (begin|end) -->")


def get(j, path):
    for key in path.split("."):
        if not isinstance(j, dict) or key not in j:
            return None
        j = j[key]
    return j


def num(value, digits=2):
    return "–" if value is None else f"{value:.{digits}f}"


def counts_table(run):
    """Per round trip, each side, each arm: system calls, context switches, CPU migrations."""
    lat = run["latency"]
    arms = [("cores idle", lat), ("cores awake", lat["cores_awake"])]
    lines = ["| per round trip | arm | floor: client | floor: echo | **forcelink: master** | **forcelink: slave** |",
             "|---|---|---:|---:|---:|---:|"]
    for label, key in [("system calls", "syscalls_per_round_trip"),
                       ("context switches (a thread blocked or pre-empted)", "context_switches_per_round_trip"),
                       ("CPU migrations", "cpu_migrations_per_round_trip")]:
        for arm, block in arms:
            floor, ours = block["floor"]["kernel_counts"], block["lockstep"]["kernel_counts"]
            cells = [get(floor, f"client.{key}"), get(floor, f"echo.{key}"), get(ours, f"master.{key}"),
                     get(ours, f"slave.{key}")]
            lines.append(f"| {label} | {arm} | " + " | ".join(num(c, 3) for c in cells) + " |")
    for arm, block in arms:
        off = get(block, "lockstep.kernel_counts.slave_by_itself_taken_off.syscalls_per_round_trip")
        lines.append(f"| taken off the slave's side: its threads' system calls by themselves, in as long | {arm} "
                     f"| | | | {num(off, 3)} |")
    lines.append("| p50 round trip (µs) | cores idle / awake | "
                 f"{num(get(lat, 'floor.p50_us'), 1)} / {num(get(lat, 'cores_awake.floor.p50_us'), 1)} | | "
                 f"{num(get(lat, 'lockstep.p50_us'), 1)} / {num(get(lat, 'cores_awake.lockstep.p50_us'), 1)} | |")
    return lines


def tls_counts_table(run):
    tls = run.get("tls", {})
    if "tls" not in tls:
        return ["(no TLS figures in this run)"]
    lines = ["| per round trip | clear: master | clear: slave | **TLS: master** | **TLS: slave** |",
             "|---|---:|---:|---:|---:|"]
    for label, key in [("system calls", "syscalls_per_round_trip"),
                       ("context switches", "context_switches_per_round_trip")]:
        cells = [get(tls, f"clear.kernel_counts.master.{key}"), get(tls, f"clear.kernel_counts.slave.{key}"),
                 get(tls, f"tls.kernel_counts.master.{key}"), get(tls, f"tls.kernel_counts.slave.{key}")]
        lines.append(f"| {label} | " + " | ".join(num(c, 3) for c in cells) + " |")
    lines.append(f"| p50 / p99 (µs) | {num(get(tls, 'clear.p50_us'), 1)} / {num(get(tls, 'clear.p99_us'), 1)} | | "
                 f"{num(get(tls, 'tls.p50_us'), 1)} / {num(get(tls, 'tls.p99_us'), 1)} | |")
    lines.append(f"| cipher (AES-NI: {'yes' if tls.get('cpu_has_aes_ni') else 'no'}) | | | {tls.get('cipher', '–')} | |")
    return lines


def issue_36_table(run):
    """The figures of issue 36 against their targets."""
    def row(figure, value, target, ok, digits=2):
        mark = "" if value is None else (" ✓" if ok(value) else " ✗")
        return f"| {figure} | {num(value, digits)}{mark} | {target} |"

    lat, tls, fp = run.get("latency", {}), run.get("tls", {}), run.get("footprint", {})
    replay = get(run, "replay.in_process_steps_per_s")
    rss = [get(fp, "slave_peak_rss_mb"), get(fp, "master_peak_rss_mb")]
    return [
        "| figure (JSON key) | this run | target |",
        "|---|---:|---:|",
        row("lockstep / floor p50, cores idle (`latency.lockstep_vs_floor_p50_ratio`)",
            get(lat, "lockstep_vs_floor_p50_ratio"), "≤ 1.1", lambda v: v <= 1.1),
        row("lockstep / floor p99 (`latency.lockstep_vs_floor_p99_ratio`)", get(lat, "lockstep_vs_floor_p99_ratio"),
            "≤ 1.2", lambda v: v <= 1.2),
        row("lockstep / floor p99, §1's block (`round_trip.p99_ratio`)", get(run, "round_trip.p99_ratio"), "≤ 1.2",
            lambda v: v <= 1.2),
        row("**lockstep / floor p50, cores awake** (`latency.cores_awake.lockstep_vs_floor_p50_ratio`)",
            get(lat, "cores_awake.lockstep_vs_floor_p50_ratio"), "≤ 1.3", lambda v: v <= 1.3),
        row("slave's system calls per round trip, cores awake "
            "(`latency.cores_awake.lockstep.kernel_counts.slave.syscalls_per_round_trip`)",
            get(lat, "cores_awake.lockstep.kernel_counts.slave.syscalls_per_round_trip"), "2 (the floor's echo)",
            lambda v: v <= 2.1, 3),
        row("slave's context switches per round trip, cores awake (`….context_switches_per_round_trip`)",
            get(lat, "cores_awake.lockstep.kernel_counts.slave.context_switches_per_round_trip"),
            "1 (the floor's echo)", lambda v: v <= 1.1, 3),
        row("lockstep / OpenIGTLink p50 (`latency.lockstep_vs_openigtlink_p50_ratio`)",
            get(lat, "lockstep_vs_openigtlink_p50_ratio"), "≤ 0.9", lambda v: v <= 0.9),
        row("lockstep / OpenIGTLink p99 (`latency.lockstep_vs_openigtlink_p99_ratio`)",
            get(lat, "lockstep_vs_openigtlink_p99_ratio"), "≤ 1.0", lambda v: v <= 1.0),
        row("real time locked / lockstep p50 (`latency.realtime_locked_vs_lockstep_p50_ratio`)",
            get(lat, "realtime_locked_vs_lockstep_p50_ratio"), "≤ 1.0", lambda v: v <= 1.0),
        row("**real time locked / lockstep p99** (`latency.realtime_locked_vs_lockstep_p99_ratio`)",
            get(lat, "realtime_locked_vs_lockstep_p99_ratio"), "≤ 1.2", lambda v: v <= 1.2),
        row("locked round trips that waited a tick (`latency.realtime_locked.round_trips_over_half_a_period`)",
            get(lat, "realtime_locked.round_trips_over_half_a_period"), "< 1 % of `count`",
            lambda v: v < 0.01 * (get(lat, "realtime_locked.count") or 0), 0),
        row("**TLS / clear p50** (`tls.p50_ratio`)", get(tls, "p50_ratio"), "≤ 1.15", lambda v: v <= 1.15),
        row("TLS / clear p99 (`tls.p99_ratio`)", get(tls, "p99_ratio"), "≤ 1.15", lambda v: v <= 1.15),
        row("in-process replay, M steps/s (`replay.in_process_steps_per_s`)",
            None if replay is None else replay / 1e6, "≥ 3", lambda v: v >= 3.0),
        row("peak RSS slave, MB (`footprint.slave_peak_rss_mb`)", rss[0], "≤ 10", lambda v: v <= 10, 1),
        row("peak RSS master, MB (`footprint.master_peak_rss_mb`)", rss[1], "≤ 10", lambda v: v <= 10, 1),
    ]


BLOCKS = {  # name: (document, renderer)
    "latency-counts": ("docs/LATENCY.md", counts_table),
    "latency-tls-counts": ("docs/LATENCY.md", tls_counts_table),
    "performance-issue-36": ("docs/PERFORMANCE.md", issue_36_table),
    # A record of the code before a change: rendered only when named (--only), from that code's run.
    "latency-counts-before": ("docs/LATENCY.md", counts_table),
}
KEPT = {"latency-counts-before"}


def main():
    parser = argparse.ArgumentParser(description="rewrite the docs' bench blocks from one forcelink-bench --json run")
    parser.add_argument("json", help="the run's JSON (forcelink-bench --json, or --only latency / tls)")
    parser.add_argument("--only", help="comma-separated block names (default: every block the run has figures for)")
    parser.add_argument("--command", default="./scripts/bench --seconds 5 --json",
                        help="the command that made the run, for the block's first line")
    parser.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    args = parser.parse_args()
    with open(args.json, encoding="utf-8") as f:
        run = json.load(f)
    names = args.only.split(",") if args.only else [n for n in BLOCKS if n not in KEPT]
    unknown = set(names) - set(BLOCKS)
    if unknown:
        sys.exit(f"bench-figures: no block {sorted(unknown)} (known: {sorted(BLOCKS)})")
    today = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    for name in names:
        doc, render = BLOCKS[name]
        path = os.path.join(args.root, doc)
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        where = {m.group(2): i for i, line in enumerate(lines) if (m := MARKER.fullmatch(line.strip()))
                 and m.group(1) == name}
        if set(where) != {"begin", "end"}:
            sys.exit(f"bench-figures: {doc} has no block '{name}' (<!-- figures-bench:{name} begin/end -->)")
        try:
            body = render(run)
        except KeyError as e:
            print(f"bench-figures: {name}: this run has no {e}; left as it was", file=sys.stderr)
            continue
        made = (f"<!-- measured by `{args.command}`, {today}, rendered by scripts/bench-figures; "
                "a timing, so exempt from docs-figures --check -->")
        lines[where["begin"] + 1:where["end"]] = [made] + body
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(lines))
        print(f"bench-figures: rewrote '{name}' in {doc}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
