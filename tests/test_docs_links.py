"""Every link of the docs resolves: the links between the pages of docs/ (the mdBook) and from
README.md and examples/README.md into docs/, to files and to `#anchors` (the heading ids GitHub and mdBook give), and
every page of docs/ is in the book's SUMMARY.md. Pure Python, no network: links to other sites
are not followed."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from conftest import ROOT

DOCS = ROOT / "docs"
LINK = re.compile(r"!?\[(?P<text>(?:[^\[\]]|\[[^\[\]]*\])*)\]\((?P<target><[^>]*>|[^)\s]+)(?:\s+\"[^\"]*\")?\)")
REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*(?P<target>\S+)", re.M)
EXTERNAL = re.compile(r"^[a-z][a-z0-9+.-]*:", re.I)  # http:, https:, mailto:, ...
FENCE = re.compile(r"^\s{0,3}(```|~~~)")


def pages():
    """README.md, examples/README.md and every Markdown page of docs/ (not the built book)."""
    return [ROOT / "README.md", ROOT / "examples" / "README.md"] + sorted(DOCS.rglob("*.md"))


def prose(text):
    """The text outside fenced code blocks and inline code spans (which hold no links), with
    the line structure kept."""
    out, fenced = [], False
    for line in text.split("\n"):
        if FENCE.match(line):
            fenced = not fenced
            out.append("")
        elif fenced:
            out.append("")
        else:
            out.append(line)
    return re.sub(r"(`+)(.+?)\1", lambda m: " " * len(m.group(0)), "\n".join(out))


def slug(heading):
    """The id of a heading as GitHub and mdBook make it: its text without Markdown markup,
    lowercased, spaces to hyphens, every character but letters, digits, `-` and `_` left out."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link: its text
    text = re.sub(r"<[^>]+>", "", text).replace("`", "").replace("*", "")
    return "".join(
        c if (c.isalnum() or c in "-_") else "-" if c.isspace() else ""
        for c in text.strip().lower())


def headings(path):
    """The heading ids of a page outside code blocks, in order, numbered as GitHub does."""
    seen, out, fenced = {}, set(), False
    for line in path.read_text().split("\n"):
        if FENCE.match(line):
            fenced = not fenced
            continue
        m = None if fenced else re.match(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$", line)
        if m:
            base = slug(m.group(2))
            n = seen.get(base, 0)
            seen[base] = n + 1
            out.add(base if n == 0 else f"{base}-{n}")
    return out


def links(path):
    """(line number, target) of every link and image of a page."""
    text = prose(path.read_text())
    for m in LINK.finditer(text):
        yield text.count("\n", 0, m.start()) + 1, m.group("target").strip("<>")
    for m in REFERENCE.finditer(text):
        yield text.count("\n", 0, m.start()) + 1, m.group("target")


def broken(files, root=ROOT):
    """Every link of `files` that does not resolve, as `file:line: target (why)`."""
    out = []
    cache = {}
    for page in files:
        for line, target in links(page):
            if EXTERNAL.match(target):
                continue
            where = f"{page.relative_to(root)}:{line}: {target}"
            path, _, anchor = target.partition("#")
            dest = (page.parent / path).resolve() if path else page.resolve()
            if not dest.exists():
                out.append(f"{where} (no such file)")
                continue
            if anchor and dest.suffix == ".md":
                if dest not in cache:
                    cache[dest] = headings(dest)
                if anchor not in cache[dest]:
                    out.append(f"{where} (no heading with this id in {dest.name})")
    return out


def test_every_link_of_the_docs_resolves():
    problems = broken(pages())
    assert not problems, "broken links:\n" + "\n".join(problems)


def test_every_docs_page_is_in_the_book():
    summary = DOCS / "SUMMARY.md"
    listed = {(DOCS / t.partition("#")[0]).resolve() for _, t in links(summary)}
    missing = [p.relative_to(ROOT) for p in sorted(DOCS.rglob("*.md"))
               if p != summary and p.resolve() not in listed]
    assert not missing, f"pages of docs/ missing from docs/SUMMARY.md: {missing}"


def test_the_readme_links_into_the_docs():
    targets = {t.partition("#")[0] for _, t in links(ROOT / "README.md")}
    assert "docs/architecture.md" in targets and "docs/own_motor.md" in targets


def test_the_check_catches_broken_links(tmp_path):
    """A missing file, a missing anchor and a missing anchor on the same page are reported;
    links in code, to other sites, and to existing files and headings are not."""
    (tmp_path / "b.md").write_text("# Title\n\n## The `pgnn batch` command (beyond)\n\n## Twice\n\n## Twice\n")
    (tmp_path / "a.md").write_text(
        "# A\n\n"
        "[ok](b.md) [ok](b.md#title) [ok](b.md#the-pgnn-batch-command-beyond) [ok](b.md#twice-1)\n"
        "[ok](#a) [ext](https://example.org/x.md#nowhere) `[code](nowhere.md)`\n"
        "```\n[fenced](nowhere.md)\n```\n"
        "[gone](c.md) [bad anchor](b.md#nowhere) [self](#nowhere) ![img](missing.png)\n")
    assert broken([tmp_path / "a.md"], root=tmp_path) == [
        "a.md:8: c.md (no such file)",
        "a.md:8: b.md#nowhere (no heading with this id in b.md)",
        "a.md:8: #nowhere (no heading with this id in a.md)",
        "a.md:8: missing.png (no such file)",
    ]


def _mdbook():
    """An mdbook binary, if one is installed (on PATH or in .venv); the tests do not install it."""
    venv = ROOT / ".venv" / "bin" / "mdbook"
    return str(venv) if venv.exists() else shutil.which("mdbook")


@pytest.mark.skipif(_mdbook() is None, reason="no mdbook installed (cargo install mdbook --locked)")
def test_the_book_builds_without_a_warning(tmp_path):
    run = subprocess.run([_mdbook(), "build", str(DOCS), "--dest-dir", str(tmp_path / "book")],
                         capture_output=True, text=True)
    log = run.stdout + run.stderr
    assert run.returncode == 0, log
    assert not re.search(r"\b(WARN|ERROR)\b", log), log
    built = {p.stem for p in (tmp_path / "book").glob("*.html")}
    assert {p.stem for p in DOCS.glob("*.md")} - {"SUMMARY"} <= built


def test_heading_ids_are_those_of_github_and_mdbook():
    assert slug("Robustness over seeds (`--seeds K`)") == "robustness-over-seeds---seeds-k"
    assert slug("§4 Feedforward controllers") == "4-feedforward-controllers"
    assert slug("The plant's integrator") == "the-plants-integrator"
    assert slug("Crash containment (`--isolate`)") == "crash-containment---isolate"
