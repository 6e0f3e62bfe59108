"""The documentation's links hold: every relative link and picture in README.md and docs/*.md names a
file of the repository (or a heading of the page it points into), so that moving a file or renaming a
section cannot leave a reader at a dead end."""

import re

import pytest

from conftest import SOURCE

PAGES = [SOURCE / "README.md", *sorted((SOURCE / "docs").glob("*.md"))]
LINK = re.compile(r"\]\(([^)\s]+)\)|<img src=\"([^\"]+)\"")


def anchors(page):
    """GitHub's anchors of a page's headings: lower case, punctuation dropped, spaces to dashes."""
    out = set()
    for line in page.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            text = line.lstrip("#").strip().lower()
            out.add(re.sub(r"[^\w\- ]", "", text).replace(" ", "-"))
    return out


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_every_relative_link_names_a_file_and_a_heading(page):
    text = page.read_text(encoding="utf-8")
    broken = []
    for match in LINK.finditer(text):
        target = match.group(1) or match.group(2)
        if re.match(r"[a-z]+:", target):
            continue  # http:, https:, mailto:
        path, _, anchor = target.partition("#")
        resolved = (page.parent / path).resolve() if path else page
        if not resolved.exists():
            broken.append(target)
        elif anchor and resolved.suffix == ".md" and anchor not in anchors(resolved):
            broken.append(target)
    assert not broken, f"{page.name}: links to nothing: {broken}"


TOP_FOLDERS = {p.name for p in SOURCE.iterdir() if p.is_dir() and not p.name.startswith(".")} - {"build", "out"}
CODE_SPAN = re.compile(r"`([^`\s]+)`")
DATA_PAGES = sorted(SOURCE.glob("data/**/README.md"))


@pytest.mark.parametrize("page", PAGES + DATA_PAGES, ids=lambda p: str(p.relative_to(SOURCE)))
def test_every_repository_path_in_a_code_span_exists(page):
    # `intent/irl/soft_bellman.hpp` or `scripts/gallery.sh:12` in prose (not in a fenced block, which shows
    # commands and their outputs): a path from the repository root, whose first folder is one of the
    # repository's, must name a file or folder there. Patterns (*, <name>, {a,b}, $VAR) are not paths.
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.S)
    missing = []
    for match in CODE_SPAN.finditer(text):
        path = re.sub(r":\d+(-\d+)?$", "", match.group(1)).rstrip(",.;")
        if "/" not in path or path.split("/")[0] not in TOP_FOLDERS or any(c in path for c in "*<>{}$"):
            continue
        if not (SOURCE / path).exists():
            missing.append(match.group(1))
    assert not missing, f"{page.name}: code spans naming no file of the repository: {missing}"
