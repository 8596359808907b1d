"""How long each step of a saved ./scripts/test or .ci/run log took (docs/TESTING.md's tables come from it).

    bash .ci/run 2>&1 | tee ci.log;  /usr/bin/python3 scripts/lib/phases.py ci.log

A step runs from one "[forcelink HH:MM:SS] ..." line to the next; the last one ends at the log's final
"[forcelink HH:MM:SS]" line. Times of day are taken as one run within 24 hours."""
import re
import sys

STAMP = re.compile(r"\[forcelink (\d\d):(\d\d):(\d\d)\]\S*\s*(.*)")


def steps(lines):
    marks = []
    for line in lines:
        match = STAMP.search(line)
        if match:
            h, m, s, what = match.groups()
            t = int(h) * 3600 + int(m) * 60 + int(s)
            if marks and t < marks[-1][0]:
                t += 86400  # past midnight
            marks.append((t, what.strip()))
    return [(what, later - t) for (t, what), (later, _) in zip(marks, marks[1:])], marks


def main(path):
    with open(path, encoding="utf-8", errors="replace") as log:
        rows, marks = steps(log)
    if not rows:
        print(f"{path}: no stamped [forcelink HH:MM:SS] lines")
        return 1
    print("| step | s |\n|---|---:|")
    for what, seconds in rows:
        print(f"| {what} | {seconds} |")
    print(f"| **from the first line to the last** | **{marks[-1][0] - marks[0][0]}** |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
