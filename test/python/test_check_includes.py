"""The include-direction check (scripts/check_layers.sh --includes-only, scripts/check_includes.py)
on small fake trees that carry this repository's docs/architecture.md, so its ```layers block is
the order under test, and on the repository itself."""
import re
import shutil
import subprocess

import pytest

from conftest import SOURCE

CHECK = SOURCE / "scripts/check_layers.sh"
SUMMARY = re.compile(r"^(\d+) passed, (\d+) failed$")


def run_check(root):
    result = subprocess.run([str(CHECK), "--includes-only", str(root)], capture_output=True,
                            text=True)
    lines = result.stdout.splitlines()
    assert lines, result.stderr
    summary = SUMMARY.match(lines[-1])
    assert summary, f"last line is not 'N passed, N failed':\n{result.stdout}"
    return result.returncode, int(summary.group(1)), int(summary.group(2)), result.stdout


def write(root, relative, *lines):
    path = root / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


def clean_tree(root):
    """core <- io <- learning and a tool, every include pointing down (or within a layer)."""
    (root / "docs").mkdir()
    shutil.copy(SOURCE / "docs/architecture.md", root / "docs/architecture.md")
    write(root, "include/synil/core/errors.h", "#pragma once", "#include <string>")
    write(root, "src/core/errors.cpp", '#include "synil/core/errors.h"')
    write(root, "include/synil/io/csv_io.h", "#pragma once", '#include "synil/core/errors.h"')
    write(root, "src/io/csv_io.cpp", '#include "synil/io/csv_io.h"', "#include <synil/core/errors.h>",
          '#include "synil/StateAction.h"')
    write(root, "include/synil/learning/policy.h", "#pragma once", '#include "synil/io/csv_io.h"')
    write(root, "src/learning/policy.cpp", '#include "synil/learning/policy.h"',
          '#include "torch_util.h"', '// #include "synil/tools/anything.h" (a comment)')
    write(root, "src/tools/synil_train.cpp", '#include "synil/learning/policy.h"')


def test_clean_tree_passes(workdir):
    clean_tree(workdir)
    status, passed, failed, out = run_check(workdir)
    assert (status, failed) == (0, 0), out
    assert passed == 4, out  # core, io, learning, tools
    assert "include check ok: learning (2 files) includes io" in out


@pytest.mark.parametrize("relative, line, include, reason", [
    # a lower layer reaching up, as learning into eval before correlation.h moved to the core
    ("src/learning/ssrr.cpp", 3, '#include "synil/eval/correlation.h"', "a layer above it"),
    ("include/synil/core/dataset.h", 2, "#include <synil/learning/policy.h>", "a layer above it"),
    # beside: data and learning share a rank
    ("src/data/bag.cpp", 2, '#include "synil/learning/policy.h"', "a layer beside it"),
    # a relative path into another layer's directory is no way round
    ("src/io/hdf5.cpp", 2, '#  include "../pipeline/stage_key.h"', "a layer above it"),
    ("src/core/x.cpp", 2, '#include "synil/gadgets/x.h"', "which is no layer"),
])
def test_planted_violation_fails_naming_file_and_line(workdir, relative, line, include, reason):
    clean_tree(workdir)
    body = ["// a file of the fake tree"] * (line - 1) + [include]
    write(workdir, relative, *body)
    status, passed, failed, out = run_check(workdir)
    assert status != 0, out
    assert failed == 1, out
    violation = [l for l in out.splitlines() if l.strip().startswith(f"{relative}:{line}:")]
    assert len(violation) == 1, out
    assert reason in violation[0], out


def test_unlisted_layer_directory_fails(workdir):
    clean_tree(workdir)
    write(workdir, "src/gadgets/gadget.cpp", '#include "synil/core/errors.h"')
    status, _, failed, out = run_check(workdir)
    assert status != 0 and failed == 1, out
    assert "src/gadgets/: layer 'gadgets' is not in the ```layers block" in out


def test_missing_layer_block_fails(workdir):
    clean_tree(workdir)
    (workdir / "docs/architecture.md").write_text("# Architecture\n\nno order here\n")
    status, _, failed, out = run_check(workdir)
    assert status != 0 and failed == 1, out
    assert "no ```layers block" in out


def test_repository_passes():
    status, passed, failed, out = run_check(SOURCE)
    assert (status, failed) == (0, 0), out
    # every directory of src/ is a checked layer
    layers = {p.name for p in (SOURCE / "src").iterdir() if p.is_dir()}
    checked = set(re.findall(r"^include check ok: (\w+) ", out, re.M))
    assert layers <= checked, out
    assert passed == len(checked)
