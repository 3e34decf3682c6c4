"""Adds up the results of every test tier (GoogleTest / pytest JUnit XML, the Blender suite's JSON, stage exit
codes) and prints one closing line 'tests: N passed, M failed'. Exit code 1 if anything failed or is missing.

usage: summarize.py RESULTS_DIR
RESULTS_DIR holds *.xml (JUnit), *.json ({"passed": n, "failed": m}) and *.stage files ("name rc").
"""

import json
import pathlib
import sys
import xml.etree.ElementTree as ET


def junit_counts(path):
    root = ET.parse(path).getroot()
    suites = [root] if root.tag == "testsuite" else root.findall("testsuite")
    tests = failed = skipped = 0
    for s in suites:
        tests += int(s.get("tests", 0))
        failed += int(s.get("failures", 0)) + int(s.get("errors", 0))
        skipped += int(s.get("skipped", 0)) + int(s.get("disabled", 0))
    return tests - failed - skipped, failed, skipped


def main(results):
    total_passed = total_failed = total_skipped = 0
    rows = []
    for path in sorted(results.glob("*.xml")):
        try:
            p, f, s = junit_counts(path)
        except ET.ParseError as exc:
            p, f, s = 0, 1, 0
            rows.append((path.stem, f"unreadable result file: {exc}"))
        rows.append((path.stem, f"{p} passed, {f} failed" + (f", {s} skipped" if s else "")))
        total_passed, total_failed, total_skipped = total_passed + p, total_failed + f, total_skipped + s
    for path in sorted(results.glob("*.json")):
        data = json.loads(path.read_text())
        p, f = int(data.get("passed", 0)), int(data.get("failed", 0))
        rows.append((path.stem, f"{p} passed, {f} failed"))
        total_passed, total_failed = total_passed + p, total_failed + f
    for path in sorted(results.glob("*.stage")):
        name, rc = path.read_text().split()
        ok = rc == "0"
        rows.append((name, "passed" if ok else f"FAILED (exit code {rc})"))
        total_passed, total_failed = total_passed + ok, total_failed + (not ok)
    width = max((len(r[0]) for r in rows), default=0)
    for name, text in rows:
        print(f"  {name:<{width}}  {text}")
    if not rows:
        total_failed += 1
        print("  no test results were produced")
    line = f"{total_passed} passed, {total_failed} failed"
    if total_skipped:
        line += f", {total_skipped} skipped"
    print(f"tests: {line}")
    return 1 if total_failed else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1])))
