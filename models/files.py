"""Atomic file writing: a reader never sees a half-written file, and a failed write leaves
what was there before (write to a temporary file ``.NAME.*.tmp`` beside the target, then rename;
a folder: build it under a temporary name, then rename it into place).  Missing parent folders
are created; a read-only file is never replaced (an error)."""
import hashlib
import json
import math
import os
import shutil
import tempfile
from pathlib import Path

from squeezeroll.models.errors import SqueezeRollError


def write_atomic(path, data):
    """Write ``data`` (str or bytes) to ``path`` atomically; create parent folders."""
    write_all_atomic({path: data})


def write_all_atomic(files):
    """Write several files ({path: str or bytes}) so that either all of them land or none does:
    every one goes to a temporary file beside its target first, and only when all are
    complete are they renamed into place."""
    temps = []
    try:
        for path, data in files.items():
            path = Path(path)
            if path.is_dir():
                raise SqueezeRollError(f"{path}: is a folder; give a file name to write.")
            refuse_read_only(path)
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
            except OSError as exc:
                raise SqueezeRollError(f"{path}: cannot write here ({exc.strerror or exc.__class__.__name__}).") \
                    from None
            temps.append((tmp, path))
            with os.fdopen(fd, "wb" if isinstance(data, bytes) else "w") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
            # mkstemp makes 0600: give the file the mode of the one it replaces, or the usual one
            os.chmod(tmp, path.stat().st_mode & 0o7777 if path.exists() else 0o666 & ~_umask())
        for tmp, path in temps:
            os.replace(tmp, path)
    except BaseException:
        for tmp, _ in temps:
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise


def is_read_only(path):
    """Whether the existing file ``path`` is read-only: no write permission bit set, or this
    process may not write it (root may write any file; the bits still say what its owner wants)."""
    return not (os.stat(path).st_mode & 0o222) or not os.access(path, os.W_OK)


def refuse_read_only(path):
    """A SqueezeRollError when the file ``path`` exists and is read-only: it is never replaced."""
    if Path(path).is_file() and is_read_only(path):
        raise SqueezeRollError(f"{path}: is read-only; not replaced (make it writable, or write elsewhere).")


def replace_folder(new, dest):
    """Put the complete folder ``new`` in the place of ``dest`` (which may not exist) by renames:
    ``dest`` moves aside to a hidden ``.NAME.old.tmp`` first and is removed after, so that ``dest``
    is at every moment the old folder whole, absent, or the new one whole.  A read-only file in
    ``dest`` is an error and nothing moves."""
    old = _set_aside(dest)
    os.rename(new, dest)
    remove_path(old)


def remove_folder(dest):
    """Remove the folder ``dest`` (if there) as replace_folder would replace it: aside first, then away."""
    remove_path(_set_aside(dest))


def _set_aside(dest):
    """Rename the folder ``dest`` (if there, with no read-only file) to ``.NAME.old.tmp`` beside it; that path."""
    dest = Path(dest)
    if dest.is_dir():
        for p in sorted(dest.rglob("*")):
            refuse_read_only(p)
    old = dest.parent / f".{dest.name}.old.tmp"
    remove_path(old)
    if dest.exists():
        os.rename(dest, old)
    return old


def remove_path(path):
    """Remove the file or folder ``path`` if it is there."""
    path = Path(path)
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    elif path.exists() or path.is_symlink():
        path.unlink()


def sha256_file(path):
    """Hex SHA-256 of the file at ``path``, read in 1 MiB blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: Limits of read_json: a file larger, a value nested deeper or a number longer than these is refused
#: before it can exhaust memory or recursion (a certificate of a 10^4-vertex part is a few MB).
MAX_JSON_BYTES = 64 << 20
MAX_JSON_DEPTH = 64
MAX_JSON_NUMBER_CHARS = 100


def read_json(path, *, what="JSON file"):
    """The data of a JSON file; a missing, unreadable or invalid file, or one beyond the limits
    MAX_JSON_BYTES, MAX_JSON_DEPTH and MAX_JSON_NUMBER_CHARS, is a SqueezeRollError naming it
    (``what`` says what the file should have been)."""
    where = str(path)
    try:
        size = Path(path).stat().st_size
        if size > MAX_JSON_BYTES:
            raise SqueezeRollError(f"{where}: a {what} must be at most {MAX_JSON_BYTES >> 20} MiB; given "
                                   f"{size / (1 << 20):.1f} MiB.")
        data = json.loads(Path(path).read_text(), parse_int=_number(where, int), parse_float=_number(where, float),
                          parse_constant=_no_constant(where))
    except FileNotFoundError:
        raise SqueezeRollError(f"{where}: no such file.") from None
    except json.JSONDecodeError as exc:
        raise SqueezeRollError(f"{where}: not valid JSON ({exc.msg} at line {exc.lineno}); is it a {what}?") from None
    except RecursionError:
        raise _too_deep(where) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SqueezeRollError(f"{where}: cannot read the file ({exc.__class__.__name__}).") from None
    if _depth(data) > MAX_JSON_DEPTH:
        raise _too_deep(where)
    return data


def _number(where, kind):
    """json.loads hook: the number ``text`` as ``kind``, refused when longer than MAX_JSON_NUMBER_CHARS
    or beyond the floating-point range (``1e999``)."""
    def parse(text):
        if len(text) > MAX_JSON_NUMBER_CHARS:
            raise SqueezeRollError(f"{where}: a number must have at most {MAX_JSON_NUMBER_CHARS} characters; given "
                                   f"one of {len(text)} ({text[:12]}...).")
        value = kind(text)
        if not math.isfinite(value):
            raise SqueezeRollError(f"{where}: a number must be finite (at most about 1.8e308 in magnitude); given "
                                   f"{text}.")
        return value
    return parse


def _no_constant(where):
    """json.loads hook: NaN and Infinity are not JSON numbers (and no file squeezeroll writes has them)."""
    def parse(text):
        raise SqueezeRollError(f"{where}: {text} is not a JSON number; give a finite number.")
    return parse


def _too_deep(where):
    return SqueezeRollError(f"{where}: values may be nested at most {MAX_JSON_DEPTH} levels deep; given a deeper one.")


def _depth(data):
    """How deep lists and objects nest in ``data`` (a scalar: 0), without recursion."""
    deepest, stack = 0, [(data, 1)]
    while stack:
        value, level = stack.pop()
        children = value.values() if isinstance(value, dict) else value if isinstance(value, list) else None
        if children is None:
            continue
        deepest = max(deepest, level)
        if level <= MAX_JSON_DEPTH:
            stack.extend((child, level + 1) for child in children if isinstance(child, (dict, list)))
    return deepest


def write_json(path, obj):
    """Write ``obj`` as indented JSON, atomically."""
    write_atomic(path, json.dumps(obj, indent=2, allow_nan=False) + "\n")


#: What json_field's kinds are called in messages.
_KIND_WORDS = {dict: "an object", list: "a list", str: "a text", float: "a finite number", int: "an integer"}


def json_field(where, data, path, kind):
    """The value at ``path`` ("part/hull", "phases/3/t0_s") in JSON ``data`` if it is of ``kind``
    (dict, list, str, float: a finite number, int), else a SqueezeRollError naming the file
    ``where`` and the field."""
    value, keys = data, path.split("/")
    for depth, key in enumerate(keys):
        at, parent = "/".join(keys[:depth + 1]), "/".join(keys[:depth]) or "(the top level)"
        if key.isdigit() and not isinstance(value, list):
            raise SqueezeRollError(f"{where}: '{parent}' must be a list; given {_short(value)}.")
        if not key.isdigit() and not isinstance(value, dict):
            raise SqueezeRollError(f"{where}: '{parent}' must be an object; given {_short(value)}.")
        if (int(key) >= len(value)) if key.isdigit() else key not in value:
            raise SqueezeRollError(f"{where}: '{at}' is required; not given.")
        value = value[int(key)] if key.isdigit() else value[key]
    numeric = kind in (float, int) and isinstance(value, (int, float)) and not isinstance(value, bool)
    ok = (numeric and math.isfinite(value) and (kind is float or isinstance(value, int))) if kind in (float, int) \
        else isinstance(value, kind)
    if not ok:
        raise SqueezeRollError(f"{where}: '{path}' must be {_KIND_WORDS[kind]}; given {_short(value)}.")
    return float(value) if kind is float else value


def _short(value):
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
