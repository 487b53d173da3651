"""The on-disk build cache that kindsl.compile and `eval --backend c|cpp` share.

Where it lives: $KINDSL_CACHE, else $XDG_CACHE_HOME/kindsl (an empty or relative
$XDG_CACHE_HOME counts as unset, as the XDG spec says), else ~/.cache/kindsl.

A build is made in a private folder `<name>.<thread>.tmp<pid>` beside its place,
sealed by a record of every file's size and SHA-256 written last (`done`), then
renamed into place. A folder is used only once its record matches what lies in
it, so a truncated or empty library is rebuilt, never loaded (loading one can
kill the process with SIGBUS). Private folders whose process has died (a failed
build, a lost race, a kill) are removed before each build; a live process's
folder is never touched.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import shutil
import threading
from collections.abc import Iterator
from pathlib import Path

RECORD = "done"
_TMP = re.compile(r"\.tmp(\d+)$")


class CacheError(OSError):
    """The cache folder cannot be used (not writable, not a folder, disk full): the message
    names the folder, the cause and how to choose another ($KINDSL_CACHE)."""


def cache_dir() -> Path:
    base = os.environ.get("KINDSL_CACHE")
    if base:
        return Path(base)
    xdg = os.environ.get("XDG_CACHE_HOME", "")
    home = Path(xdg) if os.path.isabs(xdg) else Path.home() / ".cache"
    return home / "kindsl"


@contextlib.contextmanager
def using(root: Path) -> Iterator[None]:
    """Turn a failure to read or write the cache into a CacheError naming it."""
    try:
        yield
    except CacheError:
        raise
    except OSError as e:
        where = e.filename or root
        raise CacheError(f"cannot use the kindsl cache {root}: {where}: {e.strerror or e} "
                         "(set $KINDSL_CACHE to a writable folder)") from None


def private(out: Path) -> Path:
    """This thread's empty build folder for `out`, dead processes' leftovers removed."""
    sweep(out.parent)
    tmp = own_name(out)
    _remove(tmp)  # this process's earlier failed build, or whatever lies there
    tmp.mkdir(parents=True)
    return tmp


def own_name(path: Path) -> Path:
    """This thread's temporary name for `path` (two threads of one process may build the
    same thing at once); sweep knows it by the pid at its end."""
    return path.with_name(f"{path.name}.{threading.get_ident()}.tmp{os.getpid()}")


def sweep(folder: Path) -> None:
    """Remove the `*.tmp<pid>` files and folders of processes no longer alive."""
    with contextlib.suppress(OSError):
        for p in folder.iterdir():
            m = _TMP.search(p.name)
            if m and not _alive(int(m.group(1))):
                _remove(p)


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True  # ours: perhaps another thread's build in progress
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return True  # another user's process, or not a pid: leave it
    return True


def _remove(p: Path) -> None:
    if p.is_dir() and not p.is_symlink():
        shutil.rmtree(p, ignore_errors=True)
    else:
        with contextlib.suppress(OSError):
            p.unlink()


def _digest(p: Path) -> str:
    h = hashlib.sha256()
    with p.open("rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def seal(folder: Path) -> None:
    """Write the record of every file in `folder` (last, so that it proves the rest)."""
    lines = [f"{p.stat().st_size} {_digest(p)} {p.name}\n"
             for p in sorted(folder.iterdir()) if p.is_file() and p.name != RECORD]
    tmp = folder / f"{RECORD}.part"
    tmp.write_text("".join(lines))
    tmp.replace(folder / RECORD)


def verified(folder: Path) -> bool:
    """Whether `folder` holds a sealed build whose files all match their record."""
    try:
        lines = (folder / RECORD).read_text().splitlines()
        for line in lines:
            size, digest, name = line.split(" ", 2)
            p = folder / name
            if p.is_symlink() or p.stat().st_size != int(size) or _digest(p) != digest:
                return False
    except (OSError, ValueError):
        return False
    return bool(lines)


def publish(tmp: Path, out: Path) -> Path:
    """Seal `tmp` and move it to `out`; a broken `out` is replaced, a good one kept (another
    process built it first)."""
    seal(tmp)
    for _ in range(2):
        try:
            tmp.rename(out)
            return out
        except OSError:
            if verified(out):
                shutil.rmtree(tmp, ignore_errors=True)
                return out
            discard(out)
    raise CacheError(f"cannot put the build {tmp} in place of {out}")


def discard(out: Path) -> None:
    """Remove a broken build: renamed aside first, so no process sees it half removed."""
    if not out.exists() and not out.is_symlink():
        return
    aside = own_name(out.with_name(f"{out.name}.old"))
    _remove(aside)
    try:
        out.rename(aside)
    except OSError:
        return
    _remove(aside)
