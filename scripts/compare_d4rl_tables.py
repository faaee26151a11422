#!/usr/bin/env python3
"""Two D4RL runs side by side, from their table.md files (synil_pipeline's D4RL table, or a copy in
docs/results/): per dataset the window correlation of the SSRR reward and of the raw synergy score
xi with the true reward, the SSRR fit's held-out R^2, and the normalised returns of BC, SynIL and
IQL with the true reward, each run's value next to the other's and the paper's.

  scripts/compare_d4rl_tables.py docs/results/2026-12-22_d4rl_quick_clean_clone.md \\
      results/d4rl_sac_quick/table.md --labels ARS,SAC

Prints two Markdown tables on stdout. A dataset missing from a run, or a column missing from a
table, is an error naming the file; n/a cells stay n/a."""
import argparse
import sys

CORRELATION_HEADER = "| dataset | windows | SSRR Pearson |"
RETURN_HEADER = "| dataset | BC | SynIL | IQL (true reward) |"


def markdown_table(path, lines, header):
    """The rows of the first table whose header line starts with `header`, as dicts."""
    for i, line in enumerate(lines):
        if line.startswith(header):
            names = [c.strip() for c in line.strip().strip("|").split("|")]
            rows = []
            for row in lines[i + 2:]:  # past the |---| line
                if not row.startswith("|"):
                    break
                cells = [c.strip() for c in row.strip().strip("|").split("|")]
                if len(cells) != len(names):
                    sys.exit(f"error: {path}: a row of '{header}' has {len(cells)} cells, "
                             f"not {len(names)}: {row.strip()}")
                rows.append(dict(zip(names, cells)))
            return rows
    sys.exit(f"error: {path}: no table starting '{header}'")


def read_run(path):
    with open(path) as f:
        lines = f.read().splitlines()
    return (markdown_table(path, lines, CORRELATION_HEADER),
            markdown_table(path, lines, RETURN_HEADER))


def column(path, row, name):
    if name not in row:
        sys.exit(f"error: {path}: no column '{name}' (dataset {row.get('dataset')})")
    return row[name]


def mean_part(cell):
    """'85.8 ± 5.1' -> '85.8' (the tables beside each other keep only the means)."""
    return cell.split("±")[0].strip()


def compare(paths, labels):
    runs = [read_run(p) for p in paths]
    datasets = [r["dataset"] for r in runs[0][0]]
    for path, (corr, ret) in zip(paths, runs):
        for table in (corr, ret):
            have = [r["dataset"] for r in table]
            missing = [d for d in datasets if d not in have]
            if missing:
                sys.exit(f"error: {path}: no row for {', '.join(missing)}")
    by = [({r["dataset"]: r for r in corr}, {r["dataset"]: r for r in ret}) for corr, ret in runs]
    paper_corr = "paper (D4RL v2 dataset)"

    out = []
    corr_columns = [("windows", "windows"), ("SSRR Pearson", "SSRR r"), ("ξ", "ξ r"),
                    ("SSRR fit R² (held-out)", "fit R²")]
    head = ["dataset"] + [f"{short} {label}" for _, short in corr_columns for label in labels]
    out.append("| " + " | ".join(head + ["paper"]) + " |")
    out.append("|" + "---|" * (len(head) + 1))
    for d in datasets:
        cells = [d]
        for name, _ in corr_columns:
            for path, (corr, _) in zip(paths, by):
                cells.append(column(path, corr[d], name))
        paper = column(paths[0], by[0][0][d], paper_corr).split(" ")[0]
        out.append("| " + " | ".join(cells + [paper]) + " |")
    out.append("")
    ret_columns = [("BC", "BC"), ("SynIL", "SynIL"), ("IQL (true reward)", "IQL-true")]
    head = ["dataset"] + [f"{short} {label}" for _, short in ret_columns for label in labels]
    out.append("| " + " | ".join(head + ["paper BC / SynIL / IQL-true"]) + " |")
    out.append("|" + "---|" * (len(head) + 1))
    for d in datasets:
        cells = [d]
        for name, _ in ret_columns:
            for path, (_, ret) in zip(paths, by):
                cells.append(column(path, ret[d], name))
        r0 = by[0][1][d]
        paper = " / ".join(mean_part(column(paths[0], r0, f"paper {m}"))
                           for m in ("BC", "SynIL", "IQL (true reward)"))
        out.append("| " + " | ".join(cells + [paper]) + " |")
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("tables", nargs=2, help="two D4RL table.md files")
    parser.add_argument("--labels", default="A,B", help="a short name per run (default A,B)")
    args = parser.parse_args()
    labels = args.labels.split(",")
    if len(labels) != 2:
        sys.exit("error: --labels: give two names, e.g. ARS,SAC")
    print(compare(args.tables, labels))


if __name__ == "__main__":
    main()
