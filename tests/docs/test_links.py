"""Every relative link and image in the project's Markdown documents resolves.

Checked documents: README.md, studies/README.md and every docs/*.md. For each inline link or
image (`[text](target)`, `![alt](target)`), reference definition (`[id]: target`) and HTML
`href`/`src` attribute outside code:

- a relative target must name an existing file or folder, relative to the document's folder
  (a leading `/` means the repository root, as on GitHub);
- a `#anchor` (alone, or after a Markdown file) must name a heading of that file, with GitHub's
  anchor rules: the heading's text, lowercased, with punctuation other than `-` and `_`
  removed and each space turned into `-`; a repeated heading gets `-1`, `-2`, ... in order.
  Explicit `<a name="...">` / `id="..."` anchors count too;
- external links (http, https, mailto, other schemes) are not fetched.

Standard library only; run from anywhere (paths are taken from this file's location).
"""

import re
import unicodedata
from pathlib import Path
from urllib.parse import unquote

import pytest

ROOT = Path(__file__).resolve().parents[2]


def documents() -> list[Path]:
    docs = [ROOT / "README.md", ROOT / "studies" / "README.md"]
    docs += sorted((ROOT / "docs").glob("*.md"))
    return [d for d in docs if d.is_file()]


FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")


def strip_code(text: str) -> str:
    """The text with fenced code blocks and inline code spans blanked (line count kept)."""
    out, fence = [], None
    for line in text.split("\n"):
        m = FENCE.match(line)
        if fence is None and m:
            fence = m.group(1)[0] * len(m.group(1))
            out.append("")
            continue
        if fence is not None:
            if line.strip().startswith(fence) and set(line.strip()) <= {fence[0]}:
                fence = None
            out.append("")
            continue
        out.append(line)
    body = "\n".join(out)
    # Inline code: a run of N backticks up to the next run of exactly N backticks.
    return re.sub(r"(?<!`)(`+)(?!`)(.+?)(?<!`)\1(?!`)",
                  lambda m: " " * len(m.group(0)), body, flags=re.S)


def slug(heading: str) -> str:
    """GitHub's anchor of a heading's text."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)   # links and images: their text
    text = re.sub(r"<[^>]+>", "", text)                          # inline HTML tags
    text = text.strip().lower()
    kept = []
    for ch in text:
        if ch in "-_ " or ch.isalnum():
            kept.append(ch)
        elif unicodedata.category(ch).startswith(("L", "N", "M")):
            kept.append(ch)
    return "".join(kept).replace(" ", "-")


HEADING = re.compile(r"^ {0,3}(#{1,6})[ \t]+(.*?)(?:[ \t]+#+)?[ \t]*$")
SETEXT = re.compile(r"^ {0,3}(=+|-+)[ \t]*$")


def anchors(path: Path) -> set[str]:
    """Every anchor GitHub makes for the headings of a Markdown file, plus explicit ones."""
    text = path.read_text(encoding="utf-8")
    lines, fence = [], None
    for line in text.split("\n"):               # headings outside fenced code only
        m = FENCE.match(line)
        if fence is None and m:
            fence = m.group(1)[0]
            lines.append("")
            continue
        if fence is not None:
            if line.strip().startswith(fence * 3) and set(line.strip()) <= {fence}:
                fence = None
            lines.append("")
            continue
        lines.append(line)
    seen: dict[str, int] = {}
    found: set[str] = set()

    def add(title: str) -> None:
        base = slug(title)
        n = seen.get(base, 0)
        seen[base] = n + 1
        found.add(base if n == 0 else f"{base}-{n}")

    for i, line in enumerate(lines):
        m = HEADING.match(line)
        if m:
            add(m.group(2))
        elif (i > 0 and SETEXT.match(line) and lines[i - 1].strip()
              and not HEADING.match(lines[i - 1]) and not lines[i - 1].lstrip().startswith(("|", "-", "*", ">"))):
            add(lines[i - 1])
    for m in re.finditer(r"""<a\s[^>]*?(?:name|id)\s*=\s*["']([^"']+)["']""", text, re.I):
        found.add(m.group(1))
    return found


INLINE = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*(<[^>]*>|[^\s()]*(?:\([^\s()]*\)[^\s()]*)*)(?:\s+[\"'(][^)]*)?\s*\)")
REFDEF = re.compile(r"^ {0,3}\[[^\]]+\]:\s*(<[^>]*>|\S+)", re.M)
HTML = re.compile(r"""<(?:a|img|source)\s[^>]*?(?:href|src)\s*=\s*["']([^"']+)["']""", re.I)


def links(path: Path) -> list[tuple[int, str]]:
    """(line, target) of every link and image of a Markdown file, outside code."""
    body = strip_code(path.read_text(encoding="utf-8"))
    found = []
    for pattern in (INLINE, REFDEF, HTML):
        for m in pattern.finditer(body):
            target = m.group(1).strip()
            if target.startswith("<") and target.endswith(">"):
                target = target[1:-1]
            found.append((body.count("\n", 0, m.start()) + 1, target))
    return sorted(found)


def problem(doc: Path, target: str) -> str | None:
    """Why `target` (a link in `doc`) does not resolve, or None."""
    if not target:
        return "empty link"
    if re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", target) or target.startswith("//"):
        return None                              # external: not fetched
    file_part, _, anchor = target.partition("#")
    file_part = unquote(file_part.split("?", 1)[0])
    if file_part:
        base = ROOT if file_part.startswith("/") else doc.parent
        dest = (base / file_part.lstrip("/")).resolve()
        try:
            dest.relative_to(ROOT)
        except ValueError:
            return f"{file_part} leaves the repository"
        if not dest.exists():
            return f"{file_part} does not exist"
    else:
        dest = doc
    if anchor:
        if dest.is_dir() or dest.suffix.lower() not in (".md", ".markdown"):
            return None                          # anchors into code files: line numbers etc.
        if unquote(anchor) not in anchors(dest):
            return f"no heading with anchor #{anchor} in {dest.relative_to(ROOT)}"
    return None


@pytest.mark.parametrize("doc", documents(), ids=lambda d: str(d.relative_to(ROOT)))
def test_every_relative_link_resolves(doc):
    broken = [f"{doc.relative_to(ROOT)}:{line}: ({target}) {why}"
              for line, target in links(doc) if (why := problem(doc, target))]
    assert not broken, "broken links:\n" + "\n".join(broken)


def test_the_documents_are_found():
    names = [str(d.relative_to(ROOT)) for d in documents()]
    assert "README.md" in names and "studies/README.md" in names


def test_github_anchor_rules():
    assert slug("The paper's Sobol' split") == "the-papers-sobol-split"
    assert slug("Campaigns on a Slurm cluster") == "campaigns-on-a-slurm-cluster"
    assert slug("`srths run --realtime`: pacing") == "srths-run---realtime-pacing"
    assert slug("out/run/series.csv") == "outrunseriescsv"
    assert slug("snake_case and a-b") == "snake_case-and-a-b"
    assert slug("[A link](x.md) here") == "a-link-here"


def test_the_checker_finds_broken_links(tmp_path, monkeypatch):
    """The checker is not vacuous: a missing file, a missing anchor and a duplicate heading."""
    monkeypatch.setattr(__import__(__name__), "ROOT", tmp_path)
    (tmp_path / "a.md").write_text("# Title\n\n## Part\n\n## Part\n\n```\n# not a heading\n[x](nowhere.md)\n```\n")
    doc = tmp_path / "b.md"
    doc.write_text("[ok](a.md#part-1) [bad](a.md#not-a-heading) [gone](missing.md) "
                   "`[code](ignored.md)` ![img](a.md) [web](https://example.invalid/x)\n")
    found = {t: problem(doc, t) for _, t in links(doc)}
    assert found["a.md#part-1"] is None
    assert found["a.md"] is None
    assert found["https://example.invalid/x"] is None
    assert "anchor" in found["a.md#not-a-heading"]
    assert "does not exist" in found["missing.md"]
    assert "ignored.md" not in found
