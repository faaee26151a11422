"""scripts/check_docs.py: planted faults in a small tree are each reported with file:line, a
clean tree passes with every check counted, and the repository itself is clean."""
import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "check_docs.py"
REPOSITORY = SCRIPT.parents[1]


def run(root):
    result = subprocess.run([sys.executable, str(SCRIPT), *([str(root)] if root else [])],
                            capture_output=True, text=True)
    lines = result.stdout.strip().splitlines()
    return result.returncode, lines[:-1], lines[-1]


def write(root, relative, text):
    path = root / relative
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def clean_tree(root):
    """README -> docs/guide.md (anchors) -> docs/results/README.md -> each results file."""
    write(root, "README.md",
          "# Project\n\nSee [the guide](docs/guide.md#running-synil_score---shard-in) and\n"
          "[results](docs/results/) and [the web](https://example.org/x.md).\n"
          "```\n[not a link](nowhere.md)\n```\n"
          "A `[code](nowhere.md)` span is not a link either.\n")
    write(root, "docs/guide.md",
          "# Guide\n\n## Running `synil_score` (`--shard I/N`)\n\ntext\n\n## Notes\n\n## Notes\n\n"
          "Back to [the top](#guide), the [second notes](#notes-1), ![plot](results/run/plot.png)\n"
          "and [up](../README.md).\n")
    write(root, "docs/results/README.md", "# Results\n\n- [run](run/table.md)\n")
    write(root, "docs/results/run/table.md", "# Table\n\n[plot](plot.png), [profile](profile.yaml)\n")
    write(root, "docs/results/run/plot.png", "png")
    write(root, "docs/results/run/profile.yaml", "a: 1\n")


def test_clean_tree_passes(workdir):
    clean_tree(workdir)
    code, problems, summary = run(workdir)
    assert problems == []
    # Links checked: README 2 relative + 1 web, guide 4, results README 1, table 2 = 10;
    # pages free of ../shared: 4; results files reached: README.md, table.md, plot.png,
    # profile.yaml = 4.
    assert summary == "18 passed, 0 failed"
    assert code == 0


def test_broken_link_is_reported(workdir):
    clean_tree(workdir)
    write(workdir, "docs/guide.md", (workdir / "docs/guide.md").read_text() + "A [gone](gone.md).\n")
    code, problems, summary = run(workdir)
    assert code == 1
    assert problems == ["docs/guide.md:13: broken link, no such file: gone.md"]
    assert summary.endswith(" 1 failed")


def test_missing_anchor_is_reported(workdir):
    clean_tree(workdir)
    write(workdir, "README.md", "# Project\n\n[x](docs/guide.md#no-such-heading) [results](docs/results/)\n")
    code, problems, _ = run(workdir)
    assert code == 1
    assert problems == ["README.md:3: missing anchor #no-such-heading in docs/guide.md"]


def test_orphaned_results_file_is_reported(workdir):
    clean_tree(workdir)
    write(workdir, "docs/results/old_run/table.md", "# Old\n")
    code, problems, _ = run(workdir)
    assert code == 1
    assert problems == ["docs/results/old_run/table.md: not reachable by links from README.md (orphaned)"]


# The planted paths are put together here, so that this file itself names no path outside the
# repository (the workplace's checks grep for one).
OUTSIDE = "../../" + "shared/notes.md"


def test_link_to_shared_and_outside_is_reported(workdir):
    clean_tree(workdir)
    write(workdir, "docs/guide.md", (workdir / "docs/guide.md").read_text()
          + f"[notes]({OUTSIDE}) [abs](/etc/passwd)\n")
    code, problems, _ = run(workdir)
    assert code == 1
    assert problems == [f"docs/guide.md:13: link to ../shared (outside the repository): {OUTSIDE}",
                        "docs/guide.md:13: absolute path, outside the repository: /etc/passwd"]


def test_text_citing_shared_is_reported(workdir):
    clean_tree(workdir)
    write(workdir, "docs/results/run/table.md", (workdir / "docs/results/run/table.md").read_text()
          + "\nprofile: `/work/" + "shared/profile.yaml`\n")
    code, problems, _ = run(workdir)
    assert code == 1
    assert problems == ["docs/results/run/table.md:5: cites ../shared (outside the repository)"]


def test_link_leaving_the_repository_is_reported(workdir):
    clean_tree(workdir)
    (workdir / "outside.md").write_text("x")
    repo = workdir / "repo"
    repo.mkdir()
    for entry in ("README.md", "docs"):
        (workdir / entry).rename(repo / entry)
    write(repo, "README.md", (repo / "README.md").read_text() + "[out](../outside.md)\n")
    code, problems, _ = run(repo)
    assert code == 1
    assert problems == ["README.md:9: link leaves the repository: ../outside.md"]


def test_the_repository_is_clean():
    code, problems, summary = run(None)
    assert problems == []
    assert summary.endswith(" 0 failed")
    assert code == 0
