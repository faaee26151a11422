"""scripts/check_results_regenerate.py on a copy of the committed results: the untouched copy
passes every check, and one planted edit (in a committed table, or in the input it is made from)
fails exactly the check of that table, with a diff; a missing input or tool is a named failure,
never a pass."""
import json
import pathlib
import re
import shutil
import subprocess
import sys

import pytest

SOURCE = pathlib.Path(__file__).resolve().parents[2]
SCRIPT = "scripts/check_results_regenerate.py"
# What the checks read: the tools and the committed results and data they regenerate from.
COPIED = ["scripts/check_results_regenerate.py", "scripts/curation_tables.py",
          "scripts/compare_d4rl_tables.py", "scripts/soak/report.py", "scripts/method_gaps.py",
          "docs/results/2026-12-25_d4rl_holm_from_summary",
          "docs/results/2026-12-23_d4rl_quick_100k",
          "docs/results/2026-12-23_d4rl_sac_quick_100k_medium-replay",
          "docs/results/2026-12-25_curation_real_human", "docs/results/2026-12-23_d4rl_sac_quick",
          "docs/results/2026-12-22_d4rl_quick_clean_clone", "docs/results/2026-12-22_soak_30min",
          "docs/results/2026-12-25_pusht_fidelity", "scripts/peer_scorer_tables.py",
          "docs/results/2026-12-25_peer_scorers", "README.md"]
PURE = "curation-tables,d4rl-side-by-side,soak-verdict,d4rl-holm,peer-tables"  # no built tool


@pytest.fixture
def repo(workdir):
    for rel in COPIED:
        src, dst = SOURCE / rel, workdir / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_dir():
            shutil.copytree(src, dst, ignore=shutil.ignore_patterns("*.png"))
        else:
            shutil.copy(src, dst)
    return workdir


def run(repo, *args):
    result = subprocess.run([sys.executable, str(repo / SCRIPT), "--root", str(repo), *args],
                            capture_output=True, text=True)
    counts = re.findall(r"^(\d+) passed, (\d+) failed$", result.stdout, re.M)
    assert counts, result.stdout + result.stderr
    return result, tuple(map(int, counts[-1]))


def failed_checks(stdout):
    return sorted(re.findall(r"^(\S+) FAILED:", stdout, re.M))


def replace_once(path, old, new):
    text = path.read_text()
    assert text.count(old) >= 1, f"{old!r} is not in {path}"
    path.write_text(text.replace(old, new, 1))


def test_the_committed_copy_regenerates(repo):
    result, counts = run(repo, "--only", PURE)
    assert counts == (5, 0), result.stdout
    assert result.returncode == 0


def test_a_planted_edit_in_the_curation_table_fails_it(repo):
    readme = repo / "docs/results/2026-12-25_curation_real_human/README.md"
    replace_once(readme, "+167.130 [+26.346, +314.017]", "+167.130 [+36.346, +314.017]")
    result, counts = run(repo, "--only", PURE)
    assert counts == (4, 1)
    assert result.returncode == 1
    assert failed_checks(result.stdout) == ["curation-tables"]
    assert "-| mean_xi | higher = better | +167.130 [+36.346" in result.stdout
    assert "+| mean_xi | higher = better | +167.130 [+26.346" in result.stdout


def test_a_changed_input_fails_the_table_made_from_it(repo):
    # The table stays as committed; its input says something else now.
    path = repo / "docs/results/2026-12-25_curation_real_human/door-default/validate.json"
    text = path.read_text()
    changed = text.replace('"mean_label": 794.10', '"mean_label": 795.10', 1)
    assert changed != text
    path.write_text(changed)
    result, counts = run(repo, "--only", "curation-tables")
    assert counts == (0, 1)
    assert "Mean label of all episodes: 795.101" in result.stdout


def test_a_planted_edit_in_the_d4rl_side_by_side_fails_it(repo):
    table = repo / "docs/results/2026-12-23_d4rl_sac_quick/table.md"
    replace_once(table, "| hopper-medium-expert | 1508 | 1525 | 0.6098 | 0.2198 |",
                 "| hopper-medium-expert | 1508 | 1525 | 0.6098 | 0.8198 |")
    result, counts = run(repo, "--only", PURE)
    assert counts == (4, 1)
    assert failed_checks(result.stdout) == ["d4rl-side-by-side"]


def test_an_edited_verdict_fails_the_soak_check(repo):
    verdict = repo / "docs/results/2026-12-22_soak_30min/verdict.md"
    replace_once(verdict, "+4.4 % (bound 5 %)", "+3.4 % (bound 5 %)")
    result, counts = run(repo, "--only", "soak-verdict")
    assert counts == (0, 1)
    assert failed_checks(result.stdout) == ["soak-verdict"]


def test_the_holm_tables_follow_the_d4rl_tables_they_are_read_from(repo):
    holm = repo / "docs/results/2026-12-25_d4rl_holm_from_summary/holm.md"
    replace_once(holm, "**+25.6 [+15.1, +36.1]** (0.040)", "**+25.6 [+15.1, +36.1]** (0.004)")
    result, counts = run(repo, "--only", PURE)
    assert counts == (4, 1)
    assert failed_checks(result.stdout) == ["d4rl-holm"]
    # Put back, then change an input: the SAC 100 000-step SynIL cell.
    replace_once(holm, "(0.004)", "(0.040)")
    assert run(repo, "--only", "d4rl-holm")[1] == (1, 0)
    table = repo / "docs/results/2026-12-23_d4rl_sac_quick_100k_medium-replay/table.md"
    replace_once(table, "| 55.5 ± 18.1 |", "| 65.5 ± 18.1 |")
    result, counts = run(repo, "--only", "d4rl-holm")
    assert counts == (0, 1)
    assert "+57.1 [" in result.stdout


def test_the_readme_peer_table_follows_the_validate_runs(repo):
    # An edited cell of the README's table fails peer-tables and nothing else.
    readme = repo / "README.md"
    text = readme.read_text()
    peer_part = text[text.index("**Peer scorers**"):]
    row = next(line for line in peer_part.splitlines() if line.startswith("| mean ξ | "))
    cell = re.search(r"[+−]0\.\d\d", row).group()
    edited = cell[:-1] + str((int(cell[-1]) + 1) % 10)
    replace_once(readme, row, row.replace(cell, edited, 1))
    result, counts = run(repo, "--only", PURE)
    assert counts == (4, 1), result.stdout
    assert failed_checks(result.stdout) == ["peer-tables"]
    # Put back, then change an input: one dataset's mean ξ Spearman in its validate.json.
    readme.write_text(text)
    assert run(repo, "--only", "peer-tables")[1] == (1, 0)
    path = repo / "docs/results/2026-12-25_peer_scorers/arm-tier/validate.json"
    data = json.loads(path.read_text())
    xi = next(r for r in data["rankings"] if r["name"] == "mean_xi")
    xi["spearman"] = -xi["spearman"]
    path.write_text(json.dumps(data))
    result, counts = run(repo, "--only", "peer-tables")
    assert counts == (0, 1)


def test_a_missing_input_is_a_named_failure(repo):
    shutil.rmtree(repo / "docs/results/2026-12-25_curation_real_human/arm-tier")
    result, counts = run(repo, "--only", "curation-tables")
    assert counts == (0, 1)
    assert "arm-tier/validate.json" in result.stdout


def test_a_missing_tool_is_a_failure_not_a_pass(repo):
    result, counts = run(repo, "--only", "pusht-fidelity", "--bin", str(repo / "no_such_dir"))
    assert counts == (0, 1)
    assert "synil_pusht_fidelity is not built" in result.stdout
    assert result.returncode == 1


def test_pusht_fidelity_is_diffed_without_the_chipmunk_banner(repo):
    # A stand-in for the tool: the committed text behind Chipmunk's debug banner, as the real
    # one prints it; then the same with one number changed.
    committed = repo / "docs/results/2026-12-25_pusht_fidelity/fidelity.txt"
    bin_dir = repo / "fake_bin"
    bin_dir.mkdir()
    tool = bin_dir / "synil_pusht_fidelity"
    tool.write_text("#!/bin/sh\necho 'Initializing cpSpace - Chipmunk v7.0.3 (Debug Enabled)'\n"
                    f"cat '{repo}/printed.txt'\n")
    tool.chmod(0o755)
    shutil.copy(committed, repo / "printed.txt")
    result, counts = run(repo, "--only", "pusht-fidelity", "--bin", str(bin_dir))
    assert counts == (1, 0), result.stdout
    lines = (repo / "printed.txt").read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if re.search(r"\d", line))
    lines[k] = re.sub(r"\d", lambda m: str((int(m.group()) + 1) % 10), lines[k], count=1)
    (repo / "printed.txt").write_text("\n".join(lines) + "\n")
    result, counts = run(repo, "--only", "pusht-fidelity", "--bin", str(bin_dir))
    assert counts == (0, 1)


def test_nothing_selected_is_not_a_pass(repo):
    result = subprocess.run([sys.executable, str(repo / SCRIPT), "--root", str(repo), "--only",
                             "no-such-check"], capture_output=True, text=True)
    assert result.returncode == 2
    assert "unknown check no-such-check" in result.stderr
