#!/usr/bin/env python3
"""Two D4RL runs side by side, from their table.md files (synil_pipeline's D4RL table, or a copy in
docs/results/): per dataset the window correlation of the SSRR reward and of the raw synergy score
xi with the true reward, the SSRR fit's held-out R^2, and the normalised returns of BC, SynIL and
IQL with the true reward, each run's value next to the other's and the paper's.

  scripts/compare_d4rl_tables.py docs/results/2026-12-22_d4rl_quick_clean_clone/table.md \\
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


# The SSRR fit column, as tables since 2026-12-25 (the test split) and before (held-out) name it.
FIT_COLUMN = ("SSRR fit R² (test)", "SSRR fit R² (held-out)")


def column(path, row, name):
    """The cell of column `name` (or the first present of a tuple of names); exits naming it."""
    for n in (name if isinstance(name, tuple) else (name,)):
        if n in row:
            return row[n]
    sys.exit(f"error: {path}: no column '{name}' (dataset {row.get('dataset')})")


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

    def side_by_side(which, columns, paper_name, paper_of):
        """One table: a column per (table column, run), the paper's value last."""
        head = ["dataset"] + [f"{short} {label}" for _, short in columns for label in labels]
        lines = ["| " + " | ".join(head + [paper_name]) + " |", "|" + "---|" * (len(head) + 1)]
        for d in datasets:
            cells = [d] + [column(path, tables[which][d], name)
                           for name, _ in columns for path, tables in zip(paths, by)]
            lines.append("| " + " | ".join(cells + [paper_of(by[0][which][d])]) + " |")
        return lines

    out = side_by_side(0, [("windows", "windows"), ("SSRR Pearson", "SSRR r"), ("ξ", "ξ r"),
                           (FIT_COLUMN, "fit R²")], "paper",
                       lambda row: column(paths[0], row, paper_corr).split(" ")[0])
    out.append("")
    out += side_by_side(1, [("BC", "BC"), ("SynIL", "SynIL"), ("IQL (true reward)", "IQL-true")],
                        "paper BC / SynIL / IQL-true",
                        lambda row: " / ".join(mean_part(column(paths[0], row, f"paper {m}"))
                                               for m in ("BC", "SynIL", "IQL (true reward)")))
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
