"""Sections of a Markdown report that separate benchmarks write: each owns the section under its
heading (``## ...``) up to the next ``## `` heading, and replaces only that one."""
from pathlib import Path

from squeezeroll.models.files import write_atomic


def split_sections(text):
    """[(heading or '', body)] of ``text``: the preamble first, then each ``## `` section."""
    out, heading, body = [], "", []
    for line in text.splitlines(keepends=True):
        if line.startswith("## "):
            out.append((heading, "".join(body)))
            heading, body = line.rstrip("\n"), []
        else:
            body.append(line)
    out.append((heading, "".join(body)))
    return out


def replace_section(path, heading, body):
    """Write ``heading`` + ``body`` into the report at ``path`` in place of the section of that
    heading's first words (``## Plans`` matches ``## Plans: ...``), or append it; atomic."""
    key = heading.split(":")[0].split("(")[0].strip()
    text = Path(path).read_text() if Path(path).exists() else ""
    sections = split_sections(text)
    new = f"{heading}\n{body.rstrip()}\n\n"
    parts, done = [], False
    for h, b in sections:
        if h and h.split(":")[0].split("(")[0].strip() == key:
            parts.append(new)
            done = True
        else:
            parts.append((h + "\n" if h else "") + b)
    if not done:
        parts.append(("\n" if parts and not parts[-1].endswith("\n\n") else "") + new)
    write_atomic(path, "".join(parts))


def kept_sections(path, headings):
    """The text of the sections of the report at ``path`` whose headings start with one of
    ``headings`` (the ones other benchmarks own), to keep when a report is written again."""
    if not Path(path).exists():
        return ""
    keep = [(h, b) for h, b in split_sections(Path(path).read_text()) if any(h.startswith(k) for k in headings)]
    return "".join(f"{h}\n{b}" for h, b in keep)
