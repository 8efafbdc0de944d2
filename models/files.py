"""Atomic file writing: a reader never sees a half-written file, and a failed write leaves
what was there before (write to a temporary file beside the target, then rename)."""
import hashlib
import json
import os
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
            os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file the usual mode
        for tmp, path in temps:
            os.replace(tmp, path)
    except BaseException:
        for tmp, _ in temps:
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise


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


def read_json(path, *, what="JSON file"):
    """The data of a JSON file; a missing, unreadable or invalid file is a SqueezeRollError naming
    it (``what`` says what the file should have been)."""
    where = str(path)
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise SqueezeRollError(f"{where}: no such file.") from None
    except json.JSONDecodeError as exc:
        raise SqueezeRollError(f"{where}: not valid JSON ({exc.msg} at line {exc.lineno}); is it a {what}?") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SqueezeRollError(f"{where}: cannot read the file ({exc.__class__.__name__}).") from None


def write_json(path, obj):
    """Write ``obj`` as indented JSON, atomically."""
    write_atomic(path, json.dumps(obj, indent=2, allow_nan=False) + "\n")
