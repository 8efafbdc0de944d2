"""Every relative link in the README and docs/ resolves inside the repository (to a file, and to
a heading of it when the link names one, by GitHub's anchor rule), and every file a docstring or
comment names by its repository path (``docs/conventions.md``, ``verify/landing.py``) exists.

Pages written on other branches (PENDING) may be linked before they arrive: while one is missing,
links to it are let through and its own test skips."""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: Documentation pages other branches write; linked from docs/index.md before they are merged.
PENDING = ("docs/checker.md", "docs/band-replay.md", "docs/design.md", "docs/etch-bias.md")
#: Markdown links [text](target), not images' external sources nor autolinks.
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
#: A file named by its repository path in Python source.
SOURCE_PATH = re.compile(r"(?<![\w/.-])((?:models|planner|verify|trajectories|reports|tools|tests|examples|docs)/"
                         r"[\w/.-]*\w\.(?:py|md|json|jsonl|sdf|csv))")
STAGES = ("models", "planner", "verify", "trajectories", "design", "reports", "tools", "tests", "examples")


def pages():
    return [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))


def slug(heading):
    """GitHub's anchor of a Markdown heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors(path):
    out = set()
    in_code = False
    for line in path.read_text().splitlines():
        if line.startswith("```"):
            in_code = not in_code
        elif not in_code and line.startswith("#"):
            out.add(slug(line.lstrip("#")))
    return out


def links(path):
    """The relative link targets of the Markdown page ``path`` outside code blocks."""
    text = re.sub(r"```.*?```", "", path.read_text(), flags=re.S)
    return [t for t in LINK.findall(text) if not re.match(r"[a-z][a-z0-9+.-]*:", t)]


def broken(path, target):
    """Why ``target`` (a link on page ``path``) does not resolve, or None."""
    file_part, _, anchor = target.partition("#")
    dest = (path.parent / file_part).resolve() if file_part else path
    if not dest.is_relative_to(ROOT):
        return "leads outside the repository"
    rel = dest.relative_to(ROOT).as_posix()
    if not dest.exists():
        return None if rel in PENDING else "no such file"
    if anchor and dest.suffix == ".md" and anchor not in anchors(dest):
        return f"no heading #{anchor} in {rel}"
    return None


def test_slug_follows_githubs_rule():
    assert slug("Fabrication and gripper errors (tolerance classes)") == \
        "fabrication-and-gripper-errors-tolerance-classes"
    assert slug("The yield, seen in simulation") == "the-yield-seen-in-simulation"
    assert slug("`squeezeroll check`: the checker") == "squeezeroll-check-the-checker"


def test_the_checker_of_links_finds_a_broken_one(tmp_path):
    page = ROOT / "docs" / "index.md"
    assert broken(page, "conventions.md#worked-examples") is None
    assert broken(page, "conventions.md#no-such-heading") == "no heading #no-such-heading in docs/conventions.md"
    assert broken(page, "no-such-page.md") == "no such file"
    assert broken(page, "../../elsewhere.md") == "leads outside the repository"


@pytest.mark.parametrize("page", pages(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_relative_link_of_a_page_resolves(page):
    bad = [(t, why) for t in links(page) for why in [broken(page, t)] if why]
    assert not bad, bad


def test_every_repository_path_in_the_source_exists():
    bad = []
    for stage in STAGES:
        for path in (ROOT / stage).rglob("*.py"):
            for m in SOURCE_PATH.finditer(path.read_text()):
                if not (ROOT / m.group(1)).exists() and m.group(1) not in PENDING:
                    bad.append(f"{path.relative_to(ROOT)}: {m.group(1)}")
    assert not bad, bad


def test_no_page_or_source_cites_a_file_outside_the_repository():
    outside = re.compile(r"\.\./shared|CONVENTIONS\.md|STYLE\.md")
    files = pages() + [p for stage in STAGES for p in (ROOT / stage).rglob("*.py")]
    assert not [p.relative_to(ROOT).as_posix() for p in files if outside.search(p.read_text())]


@pytest.mark.parametrize("name", PENDING)
def test_a_page_written_elsewhere_is_linked_from_the_index(name):
    assert Path(name).name in links(ROOT / "docs" / "index.md")
    if not (ROOT / name).exists():
        pytest.skip(f"{name} is written on another branch")
    assert (ROOT / name).read_text().startswith("# ")
