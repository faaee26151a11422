"""The CI verdict (scripts/ci_tally.sh, scripts/count_test_results.py) on planted cases: a suite
that ran nothing, a step that fails without counting it, a skipped Python rostest, a missing or
disagreeing formatter. Each must give the verdict a reviewer would."""
import subprocess
import sys

from conftest import SOURCE

TALLY = SOURCE / "scripts" / "ci_tally.sh"
COUNT = SOURCE / "scripts" / "count_test_results.py"


def verdict(steps, env=None):
    """Runs `steps` (bash lines using tally/check) then ci_verdict; returns (status, output)."""
    script = f"source {TALLY}\n{steps}\nci_verdict\n"
    result = subprocess.run(["bash", "-c", script], capture_output=True, text=True, env=env)
    return result.returncode, result.stdout


def last_line(output):
    return output.strip().splitlines()[-1]


def test_steps_that_pass_are_added_up():
    status, out = verdict('tally a bash -c "echo 3 passed, 0 failed"\n'
                          'tally b bash -c "echo 2 passed, 0 failed"\n'
                          'check c true')
    assert status == 0, out
    assert last_line(out) == "6 passed, 0 failed"


def test_a_suite_with_no_tests_fails():
    # What scripts/run_tests.sh prints when the results directory holds no case.
    status, out = verdict('tally "make test" bash -c "echo 0 passed, 0 failed; exit 1"\n'
                          'tally layers bash -c "echo 40 passed, 0 failed"')
    assert status != 0
    assert last_line(out) == "40 passed, 1 failed"
    assert "make test exited with status 1 but counted no failure" in out


def test_a_step_that_ran_nothing_fails_even_with_status_zero():
    status, out = verdict('tally empty bash -c "echo 0 passed, 0 failed"\n'
                          'check other true')
    assert status != 0
    assert "empty ran no test" in out
    assert last_line(out) == "1 passed, 1 failed"


def test_a_step_without_a_count_line_fails():
    status, out = verdict('tally silent true\ncheck other true')
    assert status != 0
    assert "silent printed no 'N passed, N failed' line" in out


def test_a_failing_exit_adds_a_failure_only_when_none_was_counted():
    status, out = verdict('tally t bash -c "echo 5 passed, 2 failed; exit 1"')
    assert status != 0
    assert last_line(out) == "5 passed, 2 failed"


def test_nothing_at_all_is_a_failed_run():
    status, out = verdict("")
    assert status != 0
    assert last_line(out) == "0 passed, 0 failed"


def test_skips_are_counted_as_skips_not_passes():
    status, out = verdict('tally "make test" bash -c "echo 3 passed, 0 failed, 2 skipped"')
    assert status == 0, out
    assert "2 skipped (not counted as passed" in out
    assert last_line(out) == "3 passed, 0 failed"


def _rosunit_results(directory):
    """Runs a two-case Python test through rosunit's own XML writer (as rostest does), one case
    skipped with test/rostest/skip_marker.py; returns the results directory."""
    program = f"""
import sys, unittest
import rosunit
sys.path.insert(0, {str(SOURCE / 'test' / 'rostest')!r})
from skip_marker import skip

class Planted(unittest.TestCase):
    def test_skipped(self):
        skip(self, "no private mount namespace here")

    def test_passed(self):
        self.assertEqual(1 + 1, 2)

runner = rosunit.create_xml_runner("synil", "planted", {str(directory / 'rosunit-planted.xml')!r})
runner.run(unittest.TestLoader().loadTestsFromTestCase(Planted))
"""
    subprocess.run(["/usr/bin/python3", "-c", program], check=True, capture_output=True)
    return directory


def test_a_skipped_python_rostest_is_counted_as_skipped(workdir):
    results = _rosunit_results(workdir)
    # rosunit itself writes the skipped case as a plain pass: the marker is what tells.
    assert "<failure" not in (results / "rosunit-planted.xml").read_text()
    counted = subprocess.run([sys.executable, str(COUNT), str(results)], capture_output=True,
                             text=True, check=True)
    assert counted.stdout.split() == ["1", "0", "1"]
    assert "SKIPPED rosunit-planted.xml: __main__.Planted.test_skipped: no private mount" \
        in counted.stderr


def test_gtest_skips_and_failures_are_counted(workdir):
    (workdir / "gtest-x.xml").write_text(
        '<testsuites><testsuite name="S">'
        '<testcase classname="S" name="ok" status="run" result="completed"/>'
        '<testcase classname="S" name="skip" status="run" result="skipped">'
        '<skipped message="no GPU"/></testcase>'
        '<testcase classname="S" name="bad" status="run"><failure message="x"/></testcase>'
        '</testsuite></testsuites>')
    (workdir / "rostest-x.xml").write_text(
        '<testsuite><testcase classname="r" name="ran"/></testsuite>')
    (workdir / "broken.xml").write_text("<testsuite><testcase")
    counted = subprocess.run([sys.executable, str(COUNT), str(workdir)], capture_output=True,
                             text=True, check=True)
    # ok passed; skip skipped; bad and the unreadable file failed; the wrapper's pass not counted.
    assert counted.stdout.split() == ["1", "2", "1"]


def test_an_empty_results_directory_counts_nothing(workdir):
    counted = subprocess.run([sys.executable, str(COUNT), str(workdir)], capture_output=True,
                             text=True, check=True)
    assert counted.stdout.split() == ["0", "0", "0"]


def test_a_missing_formatter_fails_the_format_check(workdir):
    source = workdir / "a.cpp"
    source.write_text("int main() { return 0; }\n")
    status, out = verdict(f'CLANG_FORMAT={workdir}/no-such-clang-format '
                          f'check "clang-format check" check_format {source}\n'
                          'check other true')
    assert status != 0
    assert "no-such-clang-format is not installed" in out
    assert last_line(out) == "1 passed, 1 failed"


def test_the_format_check_tells_formatted_from_unformatted(workdir):
    (workdir / ".clang-format").write_bytes((SOURCE / ".clang-format").read_bytes())
    good = workdir / "good.cpp"
    good.write_text("int main() { return 0; }\n")
    bad = workdir / "bad.cpp"
    bad.write_text("int   main( ){return 0 ;}\n")
    status, out = verdict(f'check "clang-format check" check_format {good}')
    assert status == 0, out
    status, out = verdict(f'check "clang-format check" check_format {good} {bad}')
    assert status != 0
    assert "clang-format check FAILED" in out
