"""The ten slowest tests of each tree's last run (./scripts/test --slowest), from the ctest.log it keeps.

Every test has a budget of 20 s on a quiet 2-core machine (docs/TESTING.md); one over it is marked."""
import re
import sys

BUDGET_S = 20.0
# ctest's result line: "  12/397 Test  #12: Codec.RoundTrips ....................   Passed    0.02 sec"
# (a parameterised test's name is followed by "# GetParam() = ...")
RESULT = re.compile(r"^\s*\d+/\d+ Test\s+#\d+: (\S+).*?\s(Passed|\*\*\*\w+|Failed)\s+([0-9.]+) sec")


def slowest(log_path, count=10):
    rows = []
    with open(log_path, encoding="utf-8", errors="replace") as log:
        for line in log:
            match = RESULT.match(line)
            if match:
                rows.append((float(match.group(3)), match.group(1), match.group(2).strip()))
    return len(rows), sorted(rows, reverse=True)[:count]


def main(paths):
    found = False
    for path in paths:
        try:
            total, rows = slowest(path)
        except FileNotFoundError:
            continue
        found = True
        print(f"{path}: the slowest {len(rows)} of {total} tests")
        for seconds, name, result in rows:
            mark = "  over the 20 s budget" if seconds > BUDGET_S else ""
            print(f"  {seconds:7.2f} s  {name}  ({result}){mark}")
    if not found:
        print("no run on record: ./scripts/test first (each tree keeps its last run in ctest.log)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
