#!/usr/bin/env python3
"""Developer entry point for geogait (standard library only).

Commands::

    python3 dev.py book            # nox session `book`: execute the stale notebooks, build
                                   # the book strictly, print where index.html is
    python3 dev.py test            # nox session `ci`, everything CI runs (see noxfile.py)
    python3 dev.py nox -- ARGS     # any nox invocation, e.g. `python3 dev.py nox -- -s lint`
    python3 dev.py venv            # only create/refresh the venv and print its path

All commands share ONE virtual environment per machine, at ``~/.cache/geogait/venv-<first
12 hex digits of sha256(requirements.txt)>`` (or ``$GEOGAIT_VENV``), filled once with the
pinned ``requirements.txt``, ``pip install -e . --no-deps`` and an ipykernel inside the
venv; a stamp written atomically at the end marks it complete (an interrupted install is
resumed). What each job does lives in ``noxfile.py`` only; this script runs the venv's
``nox`` with its ``bin`` first on ``PATH`` and this checkout on ``PYTHONPATH``.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent
REQUIREMENTS = ROOT / "requirements.txt"
STAMP_NAME = ".geogait-installed"
MIN_PYTHON = (3, 11)

#: dev.py command -> nox session
COMMANDS = {"book": "book", "test": "ci"}


def log(message: str) -> None:
    """Print a progress line of dev.py."""
    print(f"dev.py: {message}", flush=True)


def requirements_sha256() -> str:
    """Hex sha256 of requirements.txt (names the venv and fills its stamp)."""
    return hashlib.sha256(REQUIREMENTS.read_bytes()).hexdigest()


def venv_path() -> Path:
    """Where the shared venv lives: ``$GEOGAIT_VENV`` or ``~/.cache/geogait/venv-<hash12>``."""
    override = os.environ.get("GEOGAIT_VENV")
    if override:
        return Path(override).expanduser().resolve()
    return Path.home() / ".cache" / "geogait" / f"venv-{requirements_sha256()[:12]}"


def _stamp_ok(venv: Path, digest: str) -> bool:
    stamp = venv / STAMP_NAME
    try:
        return stamp.read_text().strip() == digest and (venv / "bin" / "python").exists()
    except OSError:
        return False


def _run(cmd: list[str]) -> None:
    subprocess.run(cmd, check=True, stdin=subprocess.DEVNULL)


def ensure_venv(quiet: bool = False) -> Path:
    """Create and fill the shared venv unless its stamp says it is complete; return its path.

    Safe to call from several processes at once (an exclusive lock file next to the venv
    serialises the installs). Nothing is ever deleted: an incomplete venv is completed.
    """
    if sys.version_info < MIN_PYTHON:
        raise SystemExit(f"dev.py: Python >= {'.'.join(map(str, MIN_PYTHON))} is needed, "
                         f"this is {sys.version.split()[0]} ({sys.executable})")
    venv = venv_path()
    digest = requirements_sha256()
    if _stamp_ok(venv, digest):
        if not quiet:
            log(f"using venv {venv}")
        return venv
    venv.parent.mkdir(parents=True, exist_ok=True)
    with open(venv.parent / f".{venv.name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if _stamp_ok(venv, digest):  # another process finished it meanwhile
            return venv
        python = venv / "bin" / "python"
        if not python.exists():
            log(f"creating venv {venv}")
            _run([sys.executable, "-m", "venv", str(venv)])
        log(f"installing requirements into {venv} (once per machine)")
        pip = [str(python), "-m", "pip", "--disable-pip-version-check", "install",
               "--progress-bar", "off"]
        _run(pip + ["-r", str(REQUIREMENTS)])
        log("installing geogait in editable mode (pip install -e . --no-deps)")
        _run(pip + ["--no-deps", "-e", str(ROOT)])
        log("registering the Jupyter kernel 'python3' inside the venv")
        _run([str(python), "-m", "ipykernel", "install", "--sys-prefix", "--name", "python3"])
        tmp = venv / f"{STAMP_NAME}.tmp{os.getpid()}"
        tmp.write_text(digest + "\n")
        os.replace(tmp, venv / STAMP_NAME)
        log(f"venv ready: {venv}")
    return venv


def run_nox(venv: Path, nox_args: list[str]) -> int:
    """Run the venv's nox on this checkout's noxfile, the venv first on PATH; return its status."""
    env = dict(os.environ, VIRTUAL_ENV=str(venv), PYTHONNOUSERSITE="1",
               PATH=os.pathsep.join([str(venv / "bin"), os.environ.get("PATH", "")]),
               PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    env.pop("PYTHONHOME", None)
    log("$ nox " + " ".join(nox_args))
    try:
        return subprocess.call([str(venv / "bin" / "nox"), "-f", str(ROOT / "noxfile.py"),
                                *nox_args], env=env, cwd=ROOT)
    except KeyboardInterrupt:
        return 130


def main(argv: list[str]) -> int:
    """Parse the dev.py command line (see the module docstring)."""
    command, rest = (argv[0], argv[1:]) if argv else ("help", [])
    if command == "venv":
        print(ensure_venv(quiet=True))
        return 0
    if command == "nox":
        return run_nox(ensure_venv(), rest[1:] if rest[:1] == ["--"] else rest)
    if command in COMMANDS and not rest:
        status = run_nox(ensure_venv(), ["-s", COMMANDS[command]])
        if status:
            log(f"`{command}` FAILED (exit {status})")
        return status
    asked = argv[:1] in (["-h"], ["--help"])
    print(__doc__, file=sys.stdout if asked else sys.stderr)
    return 0 if asked else 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
