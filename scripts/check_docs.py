#!/usr/bin/python3
"""Check the Markdown links of README.md and docs/**/*.md.

Usage: scripts/check_docs.py [ROOT]      (ROOT: the repository; default: the one this script is in)

Checks, one per link and one per file under docs/results/:
  - every relative link and image resolves to a file or directory of the repository, and a
    `#anchor` names a heading of the target (GitHub's slugs) or an <a id/name> in it;
  - no link leaves the repository (an absolute path, or ../ past the root, e.g. ../shared), and
    no page cites ../shared or /work/shared in its text either (one check per page);
  - every file under docs/results/ is reachable by links from README.md, through any Markdown
    pages on the way (a link to a directory reaches its README.md, as GitHub shows it).
Web links (http:, https:, mailto:) are not followed. Prints one line per problem, naming
file:line, then "N passed, N failed"; exits 1 on any failure.
"""
import pathlib
import re
import sys
import urllib.parse

INLINE_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*(<[^>]*>|[^()\s]*(?:\([^()\s]*\)[^()\s]*)*)"
                         r"(?:\s+(?:\"[^\"]*\"|'[^']*'))?\s*\)")
REFERENCE_DEFINITION = re.compile(r"^ {0,3}\[[^\]]+\]:\s*(<[^>]*>|\S+)")
HTML_LINK = re.compile(r"<(?:a|img)\b[^>]*?\b(?:href|src)\s*=\s*[\"']([^\"']*)[\"']", re.IGNORECASE)
HTML_ANCHOR = re.compile(r"<a\b[^>]*?\b(?:id|name)\s*=\s*[\"']([^\"']*)[\"']", re.IGNORECASE)
ATX_HEADING = re.compile(r"^ {0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
WEB = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")
SHARED = re.compile(r"(?:\.\./)+shared\b|/work/shared\b")


def markdown_lines(text):
    """(line number, line) outside fenced code blocks."""
    fence = None
    for number, line in enumerate(text.splitlines(), 1):
        match = FENCE.match(line)
        if fence:
            if match and match.group(1)[0] == fence[0] and len(match.group(1)) >= len(fence):
                fence = None
            continue
        if match:
            fence = match.group(1)
            continue
        yield number, line


def slug(heading):
    """GitHub's anchor for a heading's text: markup dropped, lower case, punctuation removed,
    spaces to hyphens."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)
    text = re.sub(r"<[^>]+>", "", text)
    text = text.replace("`", "").replace("*", "")
    text = text.strip().lower()
    kept = "".join(ch for ch in text if ch.isalnum() or ch in "-_ ")
    return kept.replace(" ", "-")


def anchors(path):
    """Every anchor a Markdown file defines, duplicates numbered as GitHub numbers them."""
    found, seen = set(), {}
    lines = list(markdown_lines(path.read_text(encoding="utf-8", errors="replace")))
    for index, (_, line) in enumerate(lines):
        match = ATX_HEADING.match(line)
        text = match.group(2) if match else None
        if text is None and index + 1 < len(lines) and line.strip() \
                and re.match(r"^ {0,3}(=+|-+)\s*$", lines[index + 1][1]) \
                and lines[index + 1][0] == lines[index][0] + 1 and not line.lstrip().startswith("|"):
            text = line.strip()
        if text is not None:
            base = slug(text)
            count = seen.get(base, 0)
            seen[base] = count + 1
            found.add(base if count == 0 else f"{base}-{count}")
        for html in HTML_ANCHOR.finditer(line):
            found.add(html.group(1))
    return found


def links(path):
    """(line number, target) of every link and image of a Markdown file, code left out."""
    # A reference definition cannot interrupt a paragraph: it starts after a blank line (or
    # another definition), else "[a, b]: text" inside prose would count as one.
    previous_number, paragraph_open = 0, False
    for number, line in markdown_lines(path.read_text(encoding="utf-8", errors="replace")):
        if number != previous_number + 1:
            paragraph_open = False
        previous_number = number
        prose = CODE_SPAN.sub(lambda m: " " * len(m.group(0)), line)
        for pattern in (INLINE_LINK, HTML_LINK):
            for match in pattern.finditer(prose):
                yield number, match.group(1)
        match = REFERENCE_DEFINITION.match(prose)
        if match and not paragraph_open:
            yield number, match.group(1)
        else:
            paragraph_open = bool(line.strip())


class Checker:
    def __init__(self, root):
        self.root = root.resolve()
        self.passed = 0
        self.problems = []
        self.anchor_cache = {}

    def fail(self, where, message):
        self.problems.append(f"{where}: {message}")

    def relative(self, path):
        return path.relative_to(self.root).as_posix()

    def resolve(self, source, number, target):
        """The repository path a link points at and its anchor; None after reporting a problem,
        "web" for a web link."""
        target = target.strip()
        if target.startswith("<") and target.endswith(">"):
            target = target[1:-1]
        where = f"{self.relative(source)}:{number}"
        if WEB.match(target):
            if target.lower().startswith("file:"):
                self.fail(where, f"link to a local file outside the repository: {target}")
                return None
            return "web"
        file_part, _, anchor = target.partition("#")
        file_part = urllib.parse.unquote(file_part)
        if "shared/" in file_part.replace("\\", "/") + "/" and ".." in file_part:
            self.fail(where, f"link to ../shared (outside the repository): {target}")
            return None
        if file_part.startswith("/"):
            self.fail(where, f"absolute path, outside the repository: {target}")
            return None
        resolved = (source.parent / file_part).resolve() if file_part else source
        if resolved != self.root and self.root not in resolved.parents:
            self.fail(where, f"link leaves the repository: {target}")
            return None
        if not resolved.exists():
            self.fail(where, f"broken link, no such file: {target}")
            return None
        if anchor:
            page = resolved / "README.md" if resolved.is_dir() else resolved
            if page.suffix.lower() != ".md" or not page.is_file():
                self.fail(where, f"anchor on a file that is not a Markdown page: {target}")
                return None
            if page not in self.anchor_cache:
                self.anchor_cache[page] = anchors(page)
            if urllib.parse.unquote(anchor).lower() not in {a.lower() for a in self.anchor_cache[page]}:
                self.fail(where, f"missing anchor #{anchor} in {self.relative(page)}")
                return None
        return resolved

    def run(self):
        pages = [self.root / "README.md"] if (self.root / "README.md").is_file() else []
        pages += sorted(p for p in (self.root / "docs").rglob("*.md") if p.is_file())
        targets = {}
        for page in pages:
            self.check_no_shared(page)
            for number, target in links(page):
                resolved = self.resolve(page, number, target)
                if resolved is None:
                    continue
                self.passed += 1
                if resolved != "web":
                    targets.setdefault(page, []).append(resolved)
        self.check_reachable(targets)
        return self.problems

    def check_no_shared(self, page):
        """The text outside links (links are checked on their own) never names ../shared."""
        cited = False
        for number, line in enumerate(page.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
            if SHARED.search(INLINE_LINK.sub("", line)):
                self.fail(f"{self.relative(page)}:{number}", "cites ../shared (outside the repository)")
                cited = True
        if not cited:
            self.passed += 1

    def check_reachable(self, targets):
        """Walk the links from README.md; every docs/results file must be met."""
        reached, todo = set(), [self.root / "README.md"]
        while todo:
            page = todo.pop()
            if page in reached:
                continue
            reached.add(page)
            if page.is_dir():
                if (page / "README.md").is_file():
                    todo.append(page / "README.md")
                continue
            if page.suffix.lower() == ".md" and page.is_file():
                if page not in targets and page.exists():
                    targets[page] = [r for _, t in links(page)
                                     for r in [self.quiet_resolve(page, t)] if r is not None]
                todo.extend(targets.get(page, []))
        results = self.root / "docs" / "results"
        if not results.is_dir():
            return
        for path in sorted(p for p in results.rglob("*") if p.is_file()):
            if path in reached:
                self.passed += 1
            else:
                self.fail(self.relative(path), "not reachable by links from README.md (orphaned)")

    def quiet_resolve(self, source, target):
        """A link's target for the walk through pages outside README.md and docs/ (their links
        are not checked, only followed)."""
        target = target.strip().strip("<>")
        if WEB.match(target):
            return None
        file_part = urllib.parse.unquote(target.partition("#")[0])
        if file_part.startswith("/"):
            return None
        resolved = (source.parent / file_part).resolve() if file_part else source
        if (resolved == self.root or self.root in resolved.parents) and resolved.exists():
            return resolved
        return None


def main():
    if len(sys.argv) > 2 or (len(sys.argv) == 2 and sys.argv[1] in ("-h", "--help")):
        print(__doc__.strip())
        return 0 if len(sys.argv) == 2 else 2
    root = pathlib.Path(sys.argv[1]) if len(sys.argv) == 2 else pathlib.Path(__file__).resolve().parent.parent
    if not root.is_dir():
        print(f"check_docs.py: not a directory: {root}", file=sys.stderr)
        return 2
    checker = Checker(root)
    problems = checker.run()
    for problem in problems:
        print(problem)
    print(f"{checker.passed} passed, {len(problems)} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
