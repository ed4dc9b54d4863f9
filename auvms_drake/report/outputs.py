"""Writing outputs whole or not at all, and never over what the tool did not write.

Every folder auvms writes holds a marker, `.auvms-output`: JSON naming the tool, the kind
of output (run, table2, diagram, sweep, montecarlo), the version and, for the folders
written whole, the files written. One rule decides what `--out` may touch (`OutputError`,
a one-line message, otherwise):

- a folder that does not exist, or an empty one: written;
- an existing plain file: refused;
- `run`, `table2` (`atomic_directory`): everything goes into a fresh temporary folder
  beside the target, renamed into place only when every file is written. An earlier
  output of this tool is replaced whole, if every file in it is one the marker lists (a
  file the user added, or a batch folder, is not the tool's to delete): the old folder is
  renamed aside, checked again, then removed. A folder holding anything else is refused
  and left as it is. An error half-way leaves the target as it was.
- `diagram` (`output_files`), whose default folder `diagrams/` is part of the repository
  and may hold other files: the files are rendered into a temporary folder inside the
  target, then each is renamed into place. A file of the same name is replaced only if the
  marker lists it (the tool wrote it); nothing is deleted, and nothing else is touched
  (a file written earlier and not rendered this time, e.g. controller.svg by a run
  without a controller sub-diagram, stays, and stays listed). A folder marked as another
  kind of output is refused.
- `sweep`, `montecarlo` (`open_batch_folder`): appended to run by run and resumed, never
  replaced; a non-empty folder must be a batch of the same kind (the marker, or the
  manifest `batch.json` of a batch written before markers existed).
"""

from __future__ import annotations

import contextlib
import json
import os
import pathlib
import shutil
import tempfile

import numpy as np

MARKER = ".auvms-output"
TOOL = "auvms-drake"
BATCH_KINDS = ("sweep", "montecarlo")


class OutputError(ValueError):
    """An --out that cannot be written without destroying something; one-line message."""


def read_marker(folder) -> dict | None:
    """The marker of an earlier output in `folder`, or None if it holds none (or a
    marker that is not this tool's)."""
    try:
        data = json.loads((pathlib.Path(folder) / MARKER).read_text())
    except (OSError, ValueError):  # absent, unreadable, not UTF-8, not JSON
        return None
    return data if isinstance(data, dict) and data.get("tool") == TOOL else None


def _marker_text(kind: str, files=None) -> str:
    from auvms_drake import __version__

    data = {"tool": TOOL, "kind": kind, "version": __version__}
    if files is not None:
        data["files"] = sorted(files)
    return json.dumps(data, indent=1, sort_keys=True) + "\n"


def _listing(folder: pathlib.Path) -> list[str]:
    """Relative paths of every file, link and empty folder under `folder`, marker excluded."""
    found = []
    for root, dirs, files in os.walk(folder):
        rel = pathlib.Path(root).relative_to(folder)
        for name in sorted(files) + [d for d in sorted(dirs) if os.path.islink(os.path.join(root, d))]:
            path = (rel / name).as_posix()
            if path != MARKER:
                found.append(path)
        if not files and not dirs and rel != pathlib.Path("."):
            found.append(rel.as_posix() + "/")
    return sorted(found)


def _refuse(shown, why: str):
    raise OutputError(f"--out {shown}: {why}; nothing was written and it is left as it is (choose another --out)")


def check_replaceable(target, shown=None) -> None:
    """Raises OutputError unless `target` may be replaced whole by a new output: it does
    not exist, is an empty folder, or is an earlier output folder of this tool holding
    only files its marker lists."""
    target = pathlib.Path(target)
    shown = target if shown is None else shown
    if not target.exists() and not target.is_symlink():
        return
    if not target.is_dir():
        _refuse(shown, "is a file, not a folder")
    contents = _listing(target)
    marker = read_marker(target)
    if marker is None:
        if contents or (target / MARKER).exists():
            first = contents[0] if contents else MARKER
            _refuse(shown, f"the folder is not empty and is not an auvms output (it holds {first})")
        return
    kind = marker.get("kind", "?")
    if kind in BATCH_KINDS or not isinstance(marker.get("files"), list):
        _refuse(shown, f"holds an auvms {kind} batch, which is appended to, never replaced (its runs would be lost)")
    listed = {str(f) for f in marker["files"]}
    for path in contents:
        if path not in listed and not path.endswith("/"):
            _refuse(shown, f"an earlier auvms {kind} output, but {path} in it was not written by auvms")


@contextlib.contextmanager
def atomic_directory(target, kind: str = "run"):
    """Yields a temporary directory that becomes `target` when the block succeeds.

    `target` must pass `check_replaceable` (checked before and again at the end, on the
    old folder once it is renamed aside, so nothing added meanwhile is lost)."""
    shown = target
    target = pathlib.Path(target).resolve()
    check_replaceable(target, shown)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    tmp.chmod(0o777 & ~_umask())  # mkdtemp makes it private; a results folder is not
    try:
        yield tmp
        (tmp / MARKER).write_text(_marker_text(kind, _listing(tmp)))
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    try:
        if target.exists() or target.is_symlink():
            check_replaceable(target, shown)
            old = pathlib.Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
            os.replace(target, old / "previous")
            # The authoritative check: renamed aside, nothing can be added to it by name.
            check_replaceable(old / "previous", shown)
        os.replace(tmp, target)
    except BaseException:
        if old is not None:
            if (old / "previous").exists() and not os.path.lexists(target):
                os.replace(old / "previous", target)  # put it back as it was
            with contextlib.suppress(OSError):
                old.rmdir()  # only if empty: never delete what could not be put back
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def _plain_name(name) -> bool:
    return isinstance(name, str) and name not in ("", ".", "..") and "/" not in name and "\\" not in name


@contextlib.contextmanager
def output_files(target, kind: str = "diagram"):
    """Yields a temporary folder inside `target`; its top-level entries then replace
    their namesakes in `target` one by one (see the module docstring for the rule)."""
    shown = target
    target = pathlib.Path(target).resolve()
    created = not target.exists()
    if target.exists() and not target.is_dir():
        _refuse(shown, "is a file, not a folder")
    marker = read_marker(target) if not created else None
    if marker is not None and marker.get("kind") != kind:
        _refuse(shown, f"holds an auvms {marker.get('kind')} output; auvms {kind} writes into a folder of its own {kind} files or a new one")
    previous = {f for f in (marker or {}).get("files", []) if _plain_name(f)}
    if marker is None and os.path.lexists(target / MARKER):
        _refuse(shown, f"{MARKER} in it is not an auvms marker")
    target.mkdir(parents=True, exist_ok=True)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix=".auvms-tmp.", dir=target))
    try:
        yield tmp
        names = sorted(os.listdir(tmp))
        for name in names:
            if (os.path.lexists(target / name)) and name not in previous:
                _refuse(shown, f"{name} exists and auvms did not write it (the marker {MARKER} does not list it)")
        for name in names:
            _replace_entry(tmp / name, target / name, target)
        ours = set(names) | {f for f in previous if os.path.lexists(target / f)}
        write_atomically(target / MARKER, lambda f: f.write(_marker_text(kind, ours)))
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        if created:
            with contextlib.suppress(OSError):
                target.rmdir()  # only if still empty
        raise
    tmp.rmdir()


def _replace_entry(new: pathlib.Path, path: pathlib.Path, folder: pathlib.Path):
    """Renames `new` over `path` (a folder of ours is renamed aside first: a rename
    cannot replace a non-empty folder)."""
    if path.is_dir() and not path.is_symlink():
        aside = pathlib.Path(tempfile.mkdtemp(prefix=".auvms-old.", dir=folder))
        os.replace(path, aside / path.name)
        os.replace(new, path)
        shutil.rmtree(aside, ignore_errors=True)
    else:
        os.replace(new, path)


def check_batch_folder(target, kind: str, legacy_manifest: str | None = None) -> bool:
    """Raises OutputError unless `target` is absent, empty, or a `kind` batch of this tool;
    returns whether it already is one."""
    target = pathlib.Path(target)
    if not target.exists() and not target.is_symlink():
        return False
    if not target.is_dir():
        _refuse(target, "is a file, not a folder")
    marker = read_marker(target)
    if marker is None and legacy_manifest is not None:
        with contextlib.suppress(OSError, ValueError):
            manifest = json.loads((target / legacy_manifest).read_text())
            if isinstance(manifest, dict) and manifest.get("kind") in BATCH_KINDS:
                marker = {"kind": manifest["kind"]}
    if marker is None:
        contents = _listing(target)
        if contents or (target / MARKER).exists():
            _refuse(target, f"the folder is not empty and is not an auvms batch (it holds {contents[0] if contents else MARKER})")
        return False
    if marker.get("kind") != kind:
        _refuse(target, f"holds an auvms {marker.get('kind')} output, not a {kind} batch")
    return True


def open_batch_folder(target, kind: str, legacy_manifest: str | None = None) -> pathlib.Path:
    """Checks `target` (check_batch_folder), creates it if needed and marks it."""
    target = pathlib.Path(target)
    check_batch_folder(target, kind, legacy_manifest)
    target.mkdir(parents=True, exist_ok=True)
    if read_marker(target) is None:
        write_atomically(target / MARKER, lambda f: f.write(_marker_text(kind)))
    return target


def write_atomically(path, write, binary=False) -> pathlib.Path:
    """Calls write(file) on a temporary file beside `path`, then renames it into place:
    a reader sees the old file or the whole new one, never half of it."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"newline": ""})) as f:
            write(f)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    return path


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def write_json(path, data):
    """Pretty, key-sorted JSON, written atomically."""
    text = json.dumps(data, indent=2, sort_keys=True) + "\n"
    write_atomically(path, lambda f: f.write(text))


def write_timeseries(directory, series: dict, columns: dict | None = None):
    """timeseries.npz (every array of `series`, name arrays included) and timeseries.csv (the
    time series that `columns` names, {channel: [column names]}, default
    simulation/series.series_columns: one column per component, unit last, in that order),
    9 significant digits."""
    from auvms_drake.simulation.series import CSV_FORMAT, series_columns

    directory = pathlib.Path(directory)
    columns = series_columns(series) if columns is None else columns
    header, blocks = [], []
    for name, names in columns.items():
        arr = np.asarray(series[name], dtype=float)
        arr = arr.reshape(len(arr), -1)
        if arr.shape[1] != len(names):
            raise ValueError(f"timeseries channel '{name}' has {arr.shape[1]} columns, {len(names)} names given")
        header += names
        blocks.append(arr)
    write_atomically(directory / "timeseries.npz", lambda f: np.savez(f, **series), binary=True)
    write_atomically(directory / "timeseries.csv", lambda f: np.savetxt(f, np.hstack(blocks), fmt=CSV_FORMAT, delimiter=",",
                                                                         header=",".join(header), comments=""))
