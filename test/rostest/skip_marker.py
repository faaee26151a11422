"""Skipping a Python rostest so that the skip is counted as one.

rosunit's XML writer has no skipped case: a test that calls skipTest is written as a pass. The
test's captured standard output is kept in the XML's <system-out>, so skip() prints a marker line
there first; scripts/count_test_results.py reads it and counts the case as skipped."""

MARKER = "[synil-skipped]"


def skip(test, reason):
    """Skips `test` (a unittest.TestCase, inside its test method) with `reason`, marked."""
    case = type(test)
    print("%s %s.%s %s: %s" % (MARKER, case.__module__, case.__name__, test._testMethodName,
                               reason), flush=True)
    test.skipTest(reason)
