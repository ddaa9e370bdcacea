"""Atomic writes (geogait._io): nothing half-written under a final name, ever.

Each test here fails on one planted bug of the audit of issue 11: writing in place, leaking
the temporary file on failure, leaving a killed write's partial file forever, writing with
permissions other than the user's umask, or naming a hidden temporary file in an error.
The kill -9 test kills a real writer process, which cannot clean up after itself.
"""

from __future__ import annotations

import errno
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import geogait as gg
from geogait._json import plain
from geogait._io import (
    PARTIAL_SUFFIX,
    atomic_paths,
    atomic_write,
    check_out_path,
    partial_name,
    remove_stale_partials,
)

REPO = Path(__file__).resolve().parents[1]
PARTIAL = re.compile(r"\.(?P<name>.+)\.(?P<pid>\d+)\.[0-9a-f]{8}\.geogait-partial")


def dead_pid() -> int:
    """The pid of a process that has exited (and been reaped)."""
    p = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                       capture_output=True, text=True, check=True)
    return int(p.stdout)


# ---------------------------------------------------------------------- atomic replacement
def test_the_target_keeps_its_old_content_until_the_write_completes(tmp_path):
    target = tmp_path / "out.csv"
    target.write_bytes(b"old")
    seen = {}

    def write(f):
        f.write(b"new content, first half")
        f.flush()
        seen["during"] = target.read_bytes()  # an in-place write would show the new bytes
        seen["file"] = Path(f.name)
        f.write(b", second half")

    atomic_write(target, write)
    assert seen["during"] == b"old"
    assert seen["file"] != target and seen["file"].parent == target.parent
    assert target.read_bytes() == b"new content, first half, second half"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]


def test_a_failed_write_leaves_the_old_file_and_no_temporary_file(tmp_path):
    target = tmp_path / "out.csv"
    target.write_bytes(b"old")

    def write(f):
        f.write(b"half")
        raise RuntimeError("disk on fire")

    with pytest.raises(RuntimeError, match="disk on fire"):
        atomic_write(target, write)
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]


def test_an_interrupted_first_write_leaves_nothing(tmp_path):
    def write(f):
        f.write(b"half")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(tmp_path / "new.npz", write)
    assert list(tmp_path.iterdir()) == []


def test_the_temporary_file_is_hidden_and_says_what_it_is(tmp_path):
    names = []
    atomic_write(tmp_path / "field.npz", lambda f: names.append(Path(f.name).name))
    (name,) = names
    m = PARTIAL.fullmatch(name)
    assert m and m["name"] == "field.npz" and int(m["pid"]) == os.getpid()
    assert name.startswith(".") and name.endswith(PARTIAL_SUFFIX)


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o077])
def test_files_get_the_permissions_of_the_users_umask(tmp_path, umask):
    old = os.umask(umask)
    try:
        plain = tmp_path / "plain.txt"
        with open(plain, "w") as f:  # what any program makes: 0o666 masked by the umask
            f.write("x")
        atomic_write(tmp_path / "ours.txt", lambda f: f.write(b"x"))
        with atomic_paths(tmp_path / "a.rrd", tmp_path / "a.json") as (t1, t2):
            t1.write_bytes(b"1")
            t2.write_text("2")
    finally:
        os.umask(old)
    want = 0o666 & ~umask
    assert plain.stat().st_mode & 0o777 == want
    for name in ("ours.txt", "a.rrd", "a.json"):
        assert (tmp_path / name).stat().st_mode & 0o777 == want, name


def test_an_os_error_names_the_target_not_the_temporary_file(tmp_path):
    target = tmp_path / "missing" / "f.csv"
    with pytest.raises(OSError) as e:
        atomic_write(target, lambda f: f.write(b"x"))
    assert e.value.errno == errno.ENOENT
    assert str(target) in str(e.value) and PARTIAL_SUFFIX not in str(e.value)

    def full(f):
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OSError) as e:
        atomic_write(tmp_path / "g.csv", full)
    assert e.value.errno == errno.ENOSPC and str(tmp_path / "g.csv") in str(e.value)
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------- stale partial files
def test_a_write_removes_its_targets_partial_files_of_dead_processes_only(tmp_path):
    target = tmp_path / "f.csv"
    stale = partial_name(target, dead_pid(), "0a1b2c3d")
    stale.write_bytes(b"left by a killed run")
    live = partial_name(target, os.getppid(), "0a1b2c3d")  # a running process (our parent)
    live.write_bytes(b"being written right now")
    other = partial_name(tmp_path / "f.csv.bak", dead_pid(), "0a1b2c3d")  # another target's
    other.write_bytes(b"not ours")
    atomic_write(target, lambda f: f.write(b"done"))
    assert not stale.exists()
    assert live.exists() and other.exists()
    assert target.read_bytes() == b"done"
    assert remove_stale_partials(tmp_path / "f.csv.bak") == [other]


WRITER = """
import sys, time
from geogait._io import atomic_write
def write(f):
    f.write(b"x" * 1_000_000)
    f.flush()
    print("writing", flush=True)
    time.sleep(600)
atomic_write(sys.argv[1], write)
"""


@pytest.mark.timeout(120)
def test_a_partial_file_of_a_killed_writer_is_removed_by_the_next_write(tmp_path):
    target = tmp_path / "big.npz"
    target.write_bytes(b"previous complete file")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.Popen([sys.executable, "-c", WRITER, str(target)], stdout=subprocess.PIPE,
                            text=True, env=env)
    try:
        assert proc.stdout.readline().strip() == "writing"
        (partial,) = [p for p in tmp_path.iterdir() if p != target]
        assert PARTIAL.fullmatch(partial.name)["pid"] == str(proc.pid)
        # a write while the writer is alive leaves its partial file alone
        atomic_write(tmp_path / "other.csv", lambda f: f.write(b"x"))
        proc.kill()  # SIGKILL: no clean-up is possible
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert partial.exists() and partial.stat().st_size == 1_000_000
    assert target.read_bytes() == b"previous complete file"  # never half-written
    atomic_write(target, lambda f: f.write(b"new"))
    assert not partial.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["big.npz", "other.csv"]


# ---------------------------------------------------------------------- destination checks
def test_check_out_path_accepts_a_writable_destination_and_leaves_nothing(tmp_path):
    assert check_out_path(tmp_path / "f.csv", suffixes=(".csv",)) == tmp_path / "f.csv"
    assert check_out_path(tmp_path / "a" / "b" / "f.rrd", make_parents=True)
    assert list(tmp_path.iterdir()) == []  # no probe file, no folder made


def test_check_out_path_refuses_a_missing_folder_naming_the_users_path(tmp_path):
    p = tmp_path / "no" / "f.csv"
    with pytest.raises(gg.OutputPathError) as e:
        check_out_path(p)
    assert str(p) in str(e.value) and "does not exist" in str(e.value)
    assert isinstance(e.value, gg.GeogaitError)


def test_check_out_path_refuses_a_read_only_folder(read_only_dir):
    for p, kw in ((read_only_dir / "f.csv", {}), (read_only_dir / "sub" / "f.rrd",
                                                  {"make_parents": True})):
        with pytest.raises(gg.OutputPathError, match="not writable") as e:
            check_out_path(p, **kw)
        assert str(p) in str(e.value)


@pytest.mark.parametrize("bad", ["folder", "suffix", "file parent", None, "", "nul"])
def test_check_out_path_refuses_paths_that_are_not_files_to_write(tmp_path, bad):
    (tmp_path / "a_file").write_text("x")
    path = {"folder": tmp_path, "suffix": tmp_path / "f.txt",
            "file parent": tmp_path / "a_file" / "f.csv", None: None, "": "",
            "nul": "a\0b.csv"}[bad]
    says = {"folder": rf"^output must end in \.csv or \.npz; got '{re.escape(str(tmp_path))}'$",
            "suffix": r"^output must end in \.csv or \.npz; got '.*/f\.txt'$",
            "file parent": r"^cannot write .*/a_file/f\.csv: .*/a_file is not a folder; "
                           r"choose another output$",
            None: r"^output must be a file path; got None$",
            "": r"^output must be a file path; got ''$",
            "nul": r"^output must be a file path; got 'a\\x00b\.csv'$"}[bad]
    with pytest.raises(gg.OutputPathError, match=says):
        check_out_path(path, suffixes=(".csv", ".npz"))


def test_check_out_path_refuses_a_folder_without_suffixes_saying_so(tmp_path):
    with pytest.raises(gg.OutputPathError,
                       match=r"^cannot write .*: it is a folder; give a file name inside it$"):
        check_out_path(tmp_path)


def test_every_stale_partial_among_other_files_is_removed(tmp_path):
    """Whatever order the folder lists them in: unrelated files and a live writer's partial
    are skipped, and every dead writer's partial goes."""
    target = tmp_path / "f.csv"
    dead = [partial_name(target, dead_pid(), f"{k:08x}") for k in range(5)]
    for k, p in enumerate(dead):
        p.write_text("stale")
        (tmp_path / f"unrelated_{k}.txt").write_text("keep")
    live = partial_name(target, os.getppid(), "0000aaaa")
    live.write_text("being written")
    assert sorted(remove_stale_partials(target)) == sorted(dead)
    assert live.exists() and len(list(tmp_path.iterdir())) == 6


def test_a_stale_partial_is_recognised_only_by_its_exact_name(tmp_path):
    pid = dead_pid()
    for name in (f".f.csv.{pid}.0a1b2c3d.tmp", f"f.csv.{pid}.0a1b2c3d{PARTIAL_SUFFIX}",
                 f".f.csv.{pid}.xyz{PARTIAL_SUFFIX}", f".g.f.csv.{pid}.0a1b2c3d{PARTIAL_SUFFIX}"):
        (tmp_path / name).write_text("keep")
    assert remove_stale_partials(tmp_path / "f.csv") == []
    assert len(list(tmp_path.iterdir())) == 4


def test_a_stale_partial_that_cannot_be_removed_does_not_stop_the_others(tmp_path,
                                                                         monkeypatch):
    target = tmp_path / "f.csv"
    dead = [partial_name(target, dead_pid(), f"{k:08x}") for k in range(4)]
    for p in dead:
        p.write_text("stale")
    stuck = []          # the first one the folder lists, whichever that is
    real_unlink = Path.unlink

    def unlink(self, *a, **k):
        if not stuck or self == stuck[0]:
            stuck[:1] = [self]
            raise PermissionError(errno.EACCES, "not ours")
        return real_unlink(self, *a, **k)

    monkeypatch.setattr(Path, "unlink", unlink)
    removed = remove_stale_partials(target)
    assert sorted(removed) == sorted(set(dead) - set(stuck)) and len(removed) == 3
    assert [p.name for p in tmp_path.iterdir()] == [stuck[0].name]


@pytest.mark.parametrize("err, why", [(errno.EACCES, "is not writable"),
                                      (errno.EROFS, "is not writable"),
                                      (errno.ENOSPC, "takes no new file")])
def test_check_out_path_says_why_the_folder_takes_no_file(tmp_path, monkeypatch, err, why):
    """The probe's error decides the message (root cannot make a folder read-only here)."""
    def refuse(path, *a, **k):
        raise OSError(err, os.strerror(err), str(path))

    monkeypatch.setattr(os, "open", refuse)
    with pytest.raises(gg.OutputPathError,
                       match=rf"cannot write .*f\.csv: the folder .* {why} \("):
        check_out_path(tmp_path / "f.csv")


# ---------------------------------------------------------------- strict JSON (geogait._json)
_leaf = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.text(max_size=4),
                  st.floats(allow_nan=True, allow_infinity=True),
                  st.floats(allow_nan=True, allow_infinity=True).map(np.float64),
                  st.integers(-100, 100).map(np.int64), st.booleans().map(np.bool_))
_tree = st.recursive(
    _leaf,
    lambda kids: st.one_of(
        st.lists(kids, max_size=4), st.lists(kids, max_size=3).map(tuple),
        st.dictionaries(st.one_of(st.text(max_size=3), st.integers(0, 9)), kids, max_size=3),
        st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4).map(np.array)),
    max_leaves=12)


def _finite_floats(v):
    if isinstance(v, dict):
        return all(isinstance(k, str) and _finite_floats(x) for k, x in v.items())
    if isinstance(v, list):
        return all(_finite_floats(x) for x in v)
    if isinstance(v, float):
        return math.isfinite(v)
    return v is None or type(v) in (bool, int, str)


@given(_tree)
def test_plain_gives_strict_json_of_plain_python_values(v):
    out = plain(v)
    assert _finite_floats(out)
    json.dumps(out, allow_nan=False)
    assert plain(out) == out                     # idempotent: plain values pass unchanged


@given(_tree)
def test_a_chapters_numbers_file_is_strict_json_of_plain(v):
    """write_numbers stores plain(v): strict JSON, whatever numpy values a chapter records."""
    import tempfile

    from geogait.book.chapter import write_numbers

    with tempfile.TemporaryDirectory() as folder:
        path = write_numbers(folder, "00_x", {"v": v}, smoke=True)
        text = path.read_text()
    def refuse(token):
        raise AssertionError(f"non-standard JSON token {token} in a numbers file")

    assert json.loads(text, parse_constant=refuse)["numbers"] == json.loads(
        json.dumps({"v": plain(v)}))


def test_plain_float_rule():
    assert plain([math.nan, math.inf, -math.inf, np.float64(-math.inf), 1.0]) == [
        None, "inf", "-inf", "-inf", 1.0]
    assert plain({1: np.array([[1, 2]])}) == {"1": [[1, 2]]}
    assert type(plain(np.float32(0.25))) is float and type(plain(np.int64(3))) is int
