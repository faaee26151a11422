"""scripts/method_gaps.py: its Welch interval agrees with SciPy's Welch t-test on the same
numbers (the interval's edge at 0 is where the two-sided p-value is 0.05), and it reads both
result layouts."""
import json
import os
import sys

import numpy as np
import pytest
from scipy import stats

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import method_gaps  # noqa: E402


@pytest.mark.parametrize("a,b", [([90.1, 81.0, 86.3], [50.2, 58.0, 51.4]),
                                 ([3.1, 5.9, 2.7], [12.9, 12.6, 12.8]),
                                 ([1.0, 2.0, 3.0, 4.0], [2.5, 2.0])])
def test_welch_matches_scipy(a, b):
    d, h = method_gaps.welch(a, b)
    assert d == pytest.approx(np.mean(a) - np.mean(b), abs=1e-12)
    t = stats.ttest_ind(a, b, equal_var=False)
    # The half-width h is t_crit * se; the statistic is d / se, so |d| / h = |t| / t_crit, and
    # the interval touches 0 exactly when p = 0.05.
    se = d / t.statistic
    assert h / abs(se) == pytest.approx(stats.t.ppf(0.975, _df(a, b)), rel=1e-9)
    # SciPy's p-value from the same statistic and degrees of freedom.
    assert 2 * stats.t.sf(abs(t.statistic), _df(a, b)) == pytest.approx(t.pvalue, rel=1e-9)


def _df(a, b):
    va, vb = np.var(a, ddof=1) / len(a), np.var(b, ddof=1) / len(b)
    return (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))


def test_reads_the_arm_and_the_d4rl_layouts(tmp_path):
    (tmp_path / "arm" / "eval").mkdir(parents=True)
    for k, s in enumerate([0.5, 0.4, 0.3]):
        (tmp_path / "arm" / "eval" / f"bc_seed{k}.json").write_text(json.dumps({"success_mean": s}))
    d = tmp_path / "d4rl" / "eval" / "hopper-medium"
    d.mkdir(parents=True)
    for k, s in enumerate([80.0, 90.0]):
        (d / f"synil_seed{k}.json").write_text(json.dumps({"normalized_mean": s}))
    arm = method_gaps.per_seed_scores(str(tmp_path / "arm"))
    assert arm[""]["bc"] == pytest.approx([50.0, 40.0, 30.0])
    d4rl = method_gaps.per_seed_scores(str(tmp_path / "d4rl"))
    assert d4rl["hopper-medium"]["synil"] == [80.0, 90.0]
    # Push-T: the score (mean max reward) in %, not the success rate beside it.
    (tmp_path / "pusht" / "eval").mkdir(parents=True)
    for k, s in enumerate([0.166, 0.152]):
        (tmp_path / "pusht" / "eval" / f"bc_seed{k}.json").write_text(json.dumps(
            {"task": "pusht", "max_reward_mean": s, "success_mean": 0.0}))
    pusht = method_gaps.per_seed_scores(str(tmp_path / "pusht"))
    assert pusht[""]["bc"] == pytest.approx([16.6, 15.2])


def _d4rl_run(root, rows):
    """A D4RL results directory with eval/<dataset>/<method>_seed<k>.json for `rows`."""
    for (dataset, method), scores in rows.items():
        d = root / "eval" / dataset
        d.mkdir(parents=True, exist_ok=True)
        for k, s in enumerate(scores):
            (d / f"{method}_seed{k}.json").write_text(json.dumps({"normalized_mean": s}))
    return str(root)


def test_merges_runs_and_names_a_row_given_twice(tmp_path):
    main = _d4rl_run(tmp_path / "main", {("hopper-medium-replay", "synil"): [30.0, 40.0],
                                         ("hopper-medium-replay", "bc"): [9.0, 10.0],
                                         ("hopper-medium-expert", "bc"): [50.0, 55.0]})
    controls = _d4rl_run(tmp_path / "controls",
                         {("hopper-medium-replay", "iql_survival"): [20.0, 24.0, 22.0]})
    merged = method_gaps.merged_scores([main, controls])
    assert merged["hopper-medium-replay"] == {"synil": [30.0, 40.0], "bc": [9.0, 10.0],
                                              "iql_survival": [20.0, 24.0, 22.0]}
    assert merged["hopper-medium-expert"] == {"bc": [50.0, 55.0]}
    again = _d4rl_run(tmp_path / "again", {("hopper-medium-replay", "bc"): [1.0, 2.0]})
    with pytest.raises(SystemExit) as e:
        method_gaps.merged_scores([main, again])
    assert "both have bc on hopper-medium-replay" in str(e.value)
    assert str(tmp_path / "again") in str(e.value)
    (tmp_path / "typo").mkdir()
    with pytest.raises(SystemExit) as e:
        method_gaps.merged_scores([main, str(tmp_path / "typo")])
    assert str(tmp_path / "typo") + ": no eval" in str(e.value)


@pytest.mark.parametrize("a,b", [([90.1, 81.0, 86.3], [50.2, 58.0, 51.4]),
                                 ([3.1, 5.9, 2.7], [12.9, 12.6, 12.8]),
                                 ([1.0, 2.0, 3.0, 4.0], [2.5, 2.0])])
def test_welch_p_value_is_scipys(a, b):
    _, _, p = method_gaps.welch_test(a, b)
    assert p == pytest.approx(stats.ttest_ind(a, b, equal_var=False).pvalue, rel=1e-9)


def test_holm_on_a_hand_worked_family():
    # Sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04; the step-down
    # keeps the running maximum, so the last becomes 0.06.
    adjusted = method_gaps.holm([0.01, 0.04, 0.03, 0.005])
    assert adjusted == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert method_gaps.holm([0.5, 0.9]) == pytest.approx([1.0, 1.0])
    assert method_gaps.holm([]) == []


def test_table_reads_only_what_survives_the_correction(tmp_path, capsys, monkeypatch):
    # One clear gain (p 0.0008) and two gaps whose raw intervals just exclude 0 (p 0.036 and
    # 0.043): with three comparisons Holm keeps the first (x3) and drops the others (x2, x1,
    # then the running maximum 0.072).
    synil = [90.1, 81.0, 86.3]
    run = _d4rl_run(tmp_path, {("d", "synil"): synil, ("d", "bc"): [50.2, 58.0, 51.4],
                               ("d", "iql"): [74.0, 73.0, 72.2], ("d", "awr"): [75.0, 74.0, 73.2]})
    for other in ([74.0, 73.0, 72.2], [75.0, 74.0, 73.2]):
        assert 0.025 < method_gaps.welch_test(synil, other)[2] < 0.05
    monkeypatch.setattr(sys, "argv", ["method_gaps.py", run, "--against", "bc,iql,awr"])
    method_gaps.main()
    out = capsys.readouterr().out
    row = [line for line in out.splitlines() if line.startswith("| d |")][0]
    bc_cell, iql_cell, awr_cell = row.strip(" |").split(" | ")[2:5]
    assert bc_cell.startswith("**+")
    for cell in (iql_cell, awr_cell):
        assert "**" not in cell and cell.endswith("†"), cell
    assert "3 comparisons in this table; 3 raw 95 % intervals exclude 0, 1 survive" in out


def test_several_methods_one_family_and_the_table_file(tmp_path, monkeypatch):
    # The curation rows' form: --methods a,b against bc and b. a's two cells and b's one against
    # bc are one family of three (b against itself is no comparison); the Holm p of each cell is
    # holm() of SciPy's Welch p-values of those three.
    a, b, bc = [60.0, 64.0, 62.0], [40.0, 46.0, 41.0], [30.0, 35.0, 32.0]
    (tmp_path / "eval").mkdir()
    for method, scores in (("bc_kept33_x", a), ("bc_kept33_duration", b), ("bc", bc)):
        for k, s in enumerate(scores):
            (tmp_path / "eval" / f"{method}_seed{k}.json").write_text(
                json.dumps({"success_mean": s / 100.0}))
    out = tmp_path / "gaps.md"
    monkeypatch.setattr(sys, "argv", ["method_gaps.py", str(tmp_path), "--methods",
                                      "bc_kept33_x,bc_kept33_duration", "--against",
                                      "bc,bc_kept33_duration", "--out", str(out)])
    method_gaps.main()
    text = out.read_text()
    raw = [stats.ttest_ind(x, y, equal_var=False).pvalue for x, y in ((a, bc), (a, b), (b, bc))]
    expected = method_gaps.holm(raw)
    rows = {line.split(" | ")[0].strip("| "): line.strip(" |").split(" | ")
            for line in text.splitlines() if line.startswith("| bc_kept33")}
    assert set(rows) == {"bc_kept33_x", "bc_kept33_duration"}
    x_bc, x_dur = rows["bc_kept33_x"][2:4]
    d_bc, d_self = rows["bc_kept33_duration"][2:4]
    assert d_self == "—"
    for cell, p, gap in ((x_bc, expected[0], np.mean(a) - np.mean(bc)),
                         (x_dur, expected[1], np.mean(a) - np.mean(b)),
                         (d_bc, expected[2], np.mean(b) - np.mean(bc))):
        assert cell.strip("*").startswith("%+.1f" % gap), cell
        assert "(%.3f)" % p in cell, cell
    assert "3 comparisons in this table" in text
    assert not (tmp_path / "gaps.md.partial").exists()
