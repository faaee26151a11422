#!/usr/bin/env python3
"""Counts test cases in catkin's JUnit XML results: prints "passed failed skipped".

catkin_test_results adds up the <testsuites> and <testsuite> totals of gtest's XML, counting
every case twice; the <testcase> elements are the truth. A file that does not parse counts as one
failed case (a test binary that crashed mid-write). rostest writes a wrapper file
(rostest-*.xml) with one case saying its test node ran, beside the node's own results
(rosunit-*.xml): the wrapper counts only when it failed, so each gtest case is counted once.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def main():
    passed = failed = skipped = 0
    for path in sorted(pathlib.Path(sys.argv[1]).rglob("*.xml")):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError as error:
            print(f"unreadable result {path}: {error}", file=sys.stderr)
            failed += 1
            continue
        wrapper = path.name.startswith("rostest-")
        for case in root.iter("testcase"):
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                print(f"FAILED {path.name}: {case.get('classname')}.{case.get('name')}",
                      file=sys.stderr)
            elif wrapper:
                continue
            elif case.find("skipped") is not None or case.get("status") == "notrun" \
                    or case.get("result") == "skipped":
                skipped += 1
            else:
                passed += 1
    print(passed, failed, skipped)


if __name__ == "__main__":
    main()
