#!/usr/bin/env python3
"""Counts test cases in catkin's JUnit XML results: prints "passed failed skipped".

catkin_test_results adds up the <testsuites> and <testsuite> totals of gtest's XML, counting
every case twice; the <testcase> elements are the truth. A file that does not parse counts as one
failed case (a test binary that crashed mid-write). rostest writes a wrapper file
(rostest-*.xml) with one case saying its test node ran, beside the node's own results
(rosunit-*.xml): the wrapper counts only when it failed, so each gtest case is counted once.

Skips: gtest and pytest mark a skipped case in the XML. rosunit's writer cannot (a Python
rostest that calls skipTest is written as a pass), so such a test prints a marker line first
(test/rostest/skip_marker.py), which lands in the file's <system-out>; a case it names is
counted as skipped. Every skipped case is listed on standard error with its reason.
"""
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

SKIP_MARKER = re.compile(r"^\[synil-skipped\] (\S+) (\S+): (.*)$", re.MULTILINE)


def marked_skips(root):
    """(classname, name) -> reason, for the marker lines in a file's captured output."""
    text = "\n".join(element.text or "" for element in root.iter("system-out"))
    return {(m.group(1), m.group(2)): m.group(3) for m in SKIP_MARKER.finditer(text)}


def count(results_dir):
    passed = failed = skipped = 0
    for path in sorted(pathlib.Path(results_dir).rglob("*.xml")):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as error:
            print(f"unreadable result {path}: {error}", file=sys.stderr)
            failed += 1
            continue
        wrapper = path.name.startswith("rostest-")
        marked = marked_skips(root)
        for case in root.iter("testcase"):
            name = f"{case.get('classname')}.{case.get('name')}"
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                print(f"FAILED {path.name}: {name}", file=sys.stderr)
            elif wrapper:
                continue
            elif (case.get("classname"), case.get("name")) in marked:
                skipped += 1
                reason = marked[(case.get("classname"), case.get("name"))]
                print(f"SKIPPED {path.name}: {name}: {reason}", file=sys.stderr)
            elif case.find("skipped") is not None or case.get("status") == "notrun" \
                    or case.get("result") == "skipped":
                skipped += 1
                element = case.find("skipped")
                reason = element.get("message", "") if element is not None else ""
                print(f"SKIPPED {path.name}: {name}: {reason}", file=sys.stderr)
            else:
                passed += 1
    return passed, failed, skipped


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: count_test_results.py RESULTS_DIR")
    print(*count(sys.argv[1]))


if __name__ == "__main__":
    main()
