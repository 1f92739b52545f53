"""Outputs as transactions (vsu.output, vsu.lock): the previous output whole or the new one whole, whatever
stops the run; the user's own files kept; no temporary entry left; two runs never mixed; --out checked
before any work.

The kill points here use a small build in a subprocess (a tenth of a second each), so that every step of
a transaction is hit; tests/test_fault_injection.py kills real ``vsu report`` runs.
"""

from __future__ import annotations

import dis
import errno
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
from pathlib import Path

import pytest

from vsu.errors import InputError, OutputError
from vsu.lock import lock_path, locked
from vsu.output import FileOutput, FolderOutput, remove_stale, temporary_entries

NAMES = ("a.csv", "b.csv", "c.pdf")


@pytest.fixture(autouse=True)
def sigint_raises():
    """Ctrl-C raises KeyboardInterrupt in these tests as in a terminal, also when the suite itself was started
    as a background job (a shell starts those with SIGINT ignored, and Python then keeps it ignored)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def _write(folder: Path, tag: str) -> None:
    for name in NAMES:
        (folder / name).write_text(f"{name} {tag}\n" * 200)


def _content(folder: Path) -> dict[str, str]:
    return {p.name: p.read_text() for p in sorted(folder.iterdir())}


def _old_report(out: Path) -> None:
    out.mkdir(parents=True)
    _write(out, "old")
    (out / "notes.txt").write_text("mine\n")


def _leftovers(out: Path) -> list[str]:
    """Entries vsu put beside the output (temporary folders and files, the lock file)."""
    return sorted(p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}."))


def test_folder_swap_keeps_foreign_files_and_leaves_nothing(tmp_path):
    out = tmp_path / "rep"
    _old_report(out)
    (out / "sub").mkdir()
    (out / "sub" / "x").write_text("deep\n")
    (out / ".vsu-report-abc123.tmp").mkdir()  # an older vsu's leftover inside the folder: dropped
    os.chmod(out, 0o750)
    o = FolderOutput(out, NAMES)
    o.check()
    with o.transaction() as tmp:
        assert tmp.parent == out.parent and tmp.name.startswith(".rep.vsu-tmp-")
        _write(tmp, "new")
    names = sorted(p.name for p in out.iterdir())
    assert names == ["a.csv", "b.csv", "c.pdf", "notes.txt", "sub"]
    assert (out / "a.csv").read_text().startswith("a.csv new")
    assert (out / "notes.txt").read_text() == "mine\n" and (out / "sub" / "x").read_text() == "deep\n"
    assert (out.stat().st_mode & 0o777) == 0o750
    assert _leftovers(out) == []


def test_folder_output_created_with_its_parents(tmp_path):
    out = tmp_path / "a" / "b" / "rep"
    with FolderOutput(out, NAMES).transaction() as tmp:
        _write(tmp, "new")
    assert sorted(p.name for p in out.iterdir()) == list(NAMES)
    assert _leftovers(out) == []


@pytest.mark.parametrize("fault", [RuntimeError("boom"), KeyboardInterrupt(), OSError(errno.ENOSPC, "full")])
def test_a_failed_build_replaces_nothing_and_removes_what_it_made(tmp_path, fault):
    out = tmp_path / "rep"
    _old_report(out)
    before = _content(out)
    expected = OutputError if isinstance(fault, OSError) else type(fault)
    with pytest.raises(expected), FolderOutput(out, NAMES).transaction() as tmp:
        _write(tmp, "new")
        raise fault
    assert _content(out) == before and _leftovers(out) == []
    fresh = tmp_path / "x" / "y" / "rep"  # folders made for an output that failed are removed again
    with pytest.raises(expected), FolderOutput(fresh, NAMES).transaction():
        raise fault
    assert not (tmp_path / "x").exists()


def test_disk_full_names_the_output_not_a_temporary_path(tmp_path):
    out = tmp_path / "rep"
    _old_report(out)
    with pytest.raises(OutputError) as info, FolderOutput(out, NAMES).transaction() as tmp:
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp / "a.csv"))
    msg = str(info.value)
    assert str(out) in msg and "No space left" in msg and "previous output is intact" in msg
    assert "vsu-tmp" not in msg


def test_a_missing_file_is_a_bug_and_replaces_nothing(tmp_path):
    out = tmp_path / "rep"
    _old_report(out)
    before = _content(out)
    with pytest.raises(RuntimeError, match="c.pdf"), FolderOutput(out, NAMES).transaction() as tmp:
        (tmp / "a.csv").write_text("x")
        (tmp / "b.csv").write_text("x")
    assert _content(out) == before and _leftovers(out) == []


def test_stale_temporaries_of_killed_runs_are_removed_live_ones_kept(tmp_path):
    out = tmp_path / "rep"
    _old_report(out)
    dead = tmp_path / ".rep.vsu-tmp-dead0001"  # a killed run's half-built report
    dead.mkdir()
    (dead / "a.csv").write_text("half")
    old = tmp_path / ".rep.vsu-tmp-old00001"  # a killed run's previous folder, after the swap
    old.mkdir()
    (old / "a.csv").write_text("previous")
    (old / "mine.txt").write_text("the user's, moved back")
    live = tmp_path / ".rep.vsu-tmp-live0001"  # another run's, still being written: locked
    live.mkdir()
    fd = os.open(live, os.O_RDONLY)
    import fcntl

    fcntl.flock(fd, fcntl.LOCK_EX)
    lock_path(out).write_text("12345\n")  # a killed run's lock file
    try:
        with FolderOutput(out, NAMES).transaction() as tmp:
            _write(tmp, "new")
        assert [p.name for p in temporary_entries(out)] == [live.name]
        assert (out / "mine.txt").read_text() == "the user's, moved back"
        assert not lock_path(out).exists()
    finally:
        os.close(fd)
    assert remove_stale(out, NAMES) == [live]
    assert _leftovers(out) == []


def test_interrupted_two_rename_swap_is_put_back(tmp_path):
    """Where RENAME_EXCHANGE is missing the swap is two renames; a kill between them leaves no output and
    the previous folder as .vsu-old-: the next run puts it back."""
    out = tmp_path / "rep"
    _old_report(out)
    before = _content(out)
    os.rename(out, tmp_path / ".rep.vsu-old-abcd1234")
    assert remove_stale(out, NAMES) == []
    assert _content(out) == before and _leftovers(out) == []


def test_two_rename_fallback(tmp_path, monkeypatch):
    import vsu.output

    monkeypatch.setattr(vsu.output, "exchange", lambda a, b: False)
    out = tmp_path / "rep"
    _old_report(out)
    with FolderOutput(out, NAMES).transaction() as tmp:
        _write(tmp, "new")
    assert (out / "b.csv").read_text().startswith("b.csv new") and (out / "notes.txt").is_file()
    assert _leftovers(out) == []


def test_a_second_run_waits_for_the_lock_then_gives_up_naming_the_holder(tmp_path):
    out = tmp_path / "rep"
    _old_report(out)
    before = _content(out)
    told: list[str] = []
    held, release = threading.Event(), threading.Event()

    def holder():
        with locked(out):
            held.set()
            release.wait(10)

    t = threading.Thread(target=holder)
    t.start()
    held.wait(5)
    try:
        with pytest.raises(OutputError) as info, \
                FolderOutput(out, NAMES, timeout_s=0.8, notify=told.append).transaction() as tmp:
            _write(tmp, "new")
    finally:
        release.set()
        t.join()
    assert f"pid {os.getpid()}" in str(info.value) and "nothing was written" in str(info.value)
    assert told and "waiting for another vsu run" in told[0]
    assert _content(out) == before and _leftovers(out) == []
    # once it is released, the next run goes through
    with FolderOutput(out, NAMES).transaction() as tmp:
        _write(tmp, "new")
    assert _leftovers(out) == []


def test_a_signal_during_the_swap_is_delivered_after_it(tmp_path, monkeypatch):
    out = tmp_path / "rep"
    _old_report(out)
    real_chmod = os.chmod

    def chmod_and_interrupt(path, mode, *a, **k):  # the first step of the swap
        real_chmod(path, mode, *a, **k)
        if Path(path).name.startswith(".rep.vsu-tmp-"):
            signal.raise_signal(signal.SIGINT)

    monkeypatch.setattr(os, "chmod", chmod_and_interrupt)
    with pytest.raises(KeyboardInterrupt), FolderOutput(out, NAMES).transaction() as tmp:
        _write(tmp, "new")
    assert (out / "a.csv").read_text().startswith("a.csv new")  # the swap completed first
    assert (out / "notes.txt").is_file() and _leftovers(out) == []


def test_file_output(tmp_path):
    target = tmp_path / "x.stl"
    target.write_text("old")
    (tmp_path / ".x.stl.vsu-tmp-dead0001").write_text("a killed run's")
    (tmp_path / ".x.stl.ab12cd34.tmp").write_text("an older vsu's temporary file")
    out = FileOutput(target)
    out.check()
    with out.transaction() as tmp:
        tmp.write_text("new")
    assert target.read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.stl"]


# ------------------------------------------------------------------------------------------ preflight

def test_check_before_work(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("x")
    cases = [
        (lambda: FolderOutput(tmp_path / "file", NAMES, field="--out"), "a folder (it is a file)"),
        (lambda: FolderOutput(tmp_path / "file" / "sub", NAMES, field="--out"), "file is a file"),
        (lambda: FolderOutput(tmp_path / ("n" * 300), NAMES, field="--out"), "File name too long"),
        (lambda: FileOutput(tmp_path, field="--out"), "a file path (it is a folder)"),
        (lambda: FolderOutput(tmp_path / "ok", ("n" * 300 + ".csv",), field="--out"), "too long"),
        (lambda: FolderOutput("", NAMES, field="--out"), "empty"),
    ]
    for output, part in cases:
        with pytest.raises(InputError) as info:
            output().check()
        assert part in str(info.value) and str(info.value).startswith("--out = ")
    monkeypatch.chdir(tmp_path)
    for text in (".", str(tmp_path.parent)):
        with pytest.raises(InputError, match="other than the current one"):
            FolderOutput(text, NAMES, field="--out").check()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]  # checking created nothing


def test_check_unwritable_names_the_users_path(tmp_path, monkeypatch):
    """A read-only --out is found before any work and named as given (as root, chmod does not stop
    writes; the refusal is injected where the check creates its probe)."""
    import tempfile

    def refuse(*args, dir=None, **kwargs):
        raise PermissionError(errno.EACCES, "Permission denied", os.path.join(dir, ".vsu-probe-xyz"))

    monkeypatch.setattr(tempfile, "mkdtemp", refuse)
    with pytest.raises(InputError) as info:
        FolderOutput(tmp_path / "out", NAMES, field="--out").check()
    msg = str(info.value)
    assert msg.startswith(f"--out = '{tmp_path / 'out'}'") and "Permission denied" in msg
    assert "probe" not in msg and "vsu-tmp" not in msg


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_check_read_only_folder(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        with pytest.raises(InputError, match="Permission denied"):
            FolderOutput(ro / "out", NAMES, field="--out").check()
    finally:
        ro.chmod(0o755)


# ------------------------------------------------------------------ kill at every step of a transaction

_KILLER = textwrap.dedent("""
    import os, shutil, signal, sys, json
    import vsu.output as out_mod
    from vsu.output import FolderOutput
    target, names, n_kill, log_path = sys.argv[1], json.loads(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
    calls = []

    def counted(name, fn):
        def wrapper(*args, **kwargs):
            calls.append(name)
            if len(calls) == n_kill:
                os.kill(os.getpid(), signal.SIGKILL)
            return fn(*args, **kwargs)
        return wrapper

    for name in ("rename", "replace", "mkdir", "rmdir", "unlink", "chmod", "open", "close", "listdir"):
        setattr(os, name, counted(name, getattr(os, name)))
    shutil.rmtree = counted("rmtree", shutil.rmtree)
    out_mod.exchange = counted("exchange", out_mod.exchange)
    with FolderOutput(target, names).transaction() as tmp:
        for n in names:
            with open(tmp / n, "w") as f:
                f.write(n + " new\\n" * 500)
    with open(log_path, "w") as f:
        json.dump(calls, f)
""")


def test_killed_at_every_step_the_folder_is_old_or_new_and_the_next_run_cleans_up(tmp_path):
    script = tmp_path / "killer.py"
    script.write_text(_KILLER)
    names = json.dumps(list(NAMES))
    ref_new = tmp_path / "ref_new"
    ref_new.mkdir()
    for n in NAMES:
        (ref_new / n).write_text(n + " new\n" * 500)
    work = tmp_path / "work"
    work.mkdir()
    out = work / "rep"
    _old_report(out)
    old = _content(out)
    new = {**_content(ref_new), "notes.txt": "mine\n"}
    log = tmp_path / "calls.json"
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[1])}
    dry = subprocess.run([sys.executable, str(script), str(out), names, "0", str(log)], env=env,
                         capture_output=True, text=True)
    assert dry.returncode == 0, dry.stderr
    total = len(json.loads(log.read_text()))
    assert _content(out) == new
    seen = set()
    for k in range(1, total + 1):
        import shutil

        shutil.rmtree(out)
        _old_report(out)
        r = subprocess.run([sys.executable, str(script), str(out), names, str(k), str(log)], env=env,
                           capture_output=True, text=True)
        assert r.returncode == -signal.SIGKILL, (k, r.stderr)
        if not out.exists():  # only between the two renames of the fallback, which Linux does not use
            pytest.fail(f"kill {k}/{total}: no output folder")
        # vsu's files: the old ones or the new ones, never a mix (the user's may be in the temporary
        # folder for the instant between the swap and their move back)
        got = {n: c for n, c in _content(out).items() if n in NAMES}
        state = [s for s, ref in (("old", old), ("new", new)) if got == {n: ref[n] for n in NAMES}]
        assert state, f"kill {k}/{total}: a mix: {sorted(got)}"
        seen.add(state[0])
        with locked(out):  # what the next run does first
            remove_stale(out, NAMES)
        assert _leftovers(out) == [], f"kill {k}/{total}"
        assert _content(out) == (old if state == ["old"] else new), f"kill {k}/{total}"
    assert seen == {"old", "new"}


def test_a_symlinked_output_folder_stays_linked(tmp_path):
    real = tmp_path / "real"
    _old_report(real)
    link = tmp_path / "link"
    link.symlink_to(real)
    with FolderOutput(link, NAMES).transaction() as tmp:
        _write(tmp, "new")
    assert link.is_symlink() and link.resolve() == real
    assert (link / "a.csv").read_text().startswith("a.csv new") and (link / "notes.txt").is_file()


def test_two_outputs_share_a_folder(tmp_path):
    """``characterise a --out d`` then ``characterise b --out d``: each replaces its own files only."""
    out = tmp_path / "d"
    with FolderOutput(out, ("a_points.csv", "a.stl")).transaction() as tmp:
        (tmp / "a_points.csv").write_text("a")
        (tmp / "a.stl").write_text("a")
    with FolderOutput(out, ("b_points.csv", "b.stl")).transaction() as tmp:
        (tmp / "b_points.csv").write_text("b")
        (tmp / "b.stl").write_text("b")
    with FolderOutput(out, ("a_points.csv", "a.stl")).transaction() as tmp:
        (tmp / "a_points.csv").write_text("a2")
        (tmp / "a.stl").write_text("a2")
    assert _content(out) == {"a.stl": "a2", "a_points.csv": "a2", "b.stl": "b", "b_points.csv": "b"}
    assert _leftovers(out) == []


def test_vsu_entries_in_a_stale_folder_are_not_moved_into_the_output(tmp_path):
    """A run killed while a file of its build was itself being written (a nested transaction) leaves that
    file's temporary and lock inside its folder: garbage, not the user's files."""
    out = tmp_path / "rep"
    _old_report(out)
    dead = tmp_path / ".rep.vsu-tmp-dead0001"
    dead.mkdir()
    for name in (".x.stl.vsu-tmp-abcd1234", ".x.stl.vsu-lock", ".vsu-probe-xyz", "a.csv"):
        (dead / name).write_text("garbage")
    (dead / ".vsu-pdf-abcd1234").mkdir()  # the PDF's working folder, from a kill while it was drawn
    (dead / ".vsu-pdf-abcd1234" / "first.pdf").write_text("garbage")
    assert remove_stale(out, NAMES) == [dead]
    assert sorted(p.name for p in out.iterdir()) == ["a.csv", "b.csv", "c.pdf", "notes.txt"]


_NOP = dis.opmap["NOP"]


def _interrupt_at_line(k: int, files: tuple[str, ...]):
    """A trace function that raises SIGINT in this thread at the ``k``-th line executed in ``files``
    (1-based), as a Ctrl-C landing there would; its ``count`` says how many lines it saw.

    Lines that begin with a no-op are skipped: the interpreter takes a signal at a call or a jump, never at
    the no-op a ``try:`` compiles to (which CPython 3.11 leaves outside an enclosing ``try``'s handler)."""
    def tracer(frame, event, arg):
        if not frame.f_code.co_filename.endswith(files):
            return None

        def local(frame, event, arg):
            if event == "line" and frame.f_code.co_code[frame.f_lasti] != _NOP:
                tracer.count += 1
                if tracer.count == k:
                    signal.raise_signal(signal.SIGINT)  # held back where vsu holds signals back
            return local
        return local

    tracer.count = 0
    return tracer


@pytest.mark.parametrize("kind", ["folder", "file"])
def test_interrupted_at_every_line_of_a_transaction_nothing_is_left(tmp_path, kind):
    """A Ctrl-C (or SIGTERM, which the CLI turns into the same exception) at any line of vsu.output during
    a transaction into a new parent folder: the previous output whole or the new one whole, the user's
    file kept, no temporary entry and no created folder left, without any clean-up by a next run."""
    files = ("vsu/output.py", "vsu/lock.py", "vsu/interrupts.py")

    def run(out: Path, k: int) -> tuple[bool, int]:
        tracer = _interrupt_at_line(k, files)
        interrupted = False
        sys.settrace(tracer)
        try:
            if kind == "folder":
                with FolderOutput(out, NAMES).transaction() as tmp:
                    _write(tmp, "new")
            else:
                with FileOutput(out).transaction() as tmp:
                    tmp.write_text("new\n")
        except KeyboardInterrupt:
            interrupted = True
        finally:
            sys.settrace(None)
        return interrupted, tracer.count

    def fresh(k: int) -> Path:
        base = tmp_path / str(k)
        base.mkdir()
        (base / "old").mkdir()
        if kind == "folder":
            _old_report(base / "old" / "rep")
            return base / "old" / "rep"
        (base / "old" / "x.stl").write_text("old\n")
        return base / "new" / "x.stl"  # a missing parent folder too

    _, total = run(fresh(0), 0)
    assert total > 50
    outcomes = set()
    for k in range(1, total + 1):
        out = fresh(k)
        interrupted, _ = run(out, k)
        base = out.parents[1]
        if kind == "folder":
            got = {n: c for n, c in _content(out).items() if n in NAMES}
            state = next(s for s in ("old", "new") if all(c.startswith(f"{n} {s}") for n, c in got.items()))
            assert sorted(got) == sorted(NAMES) and (out / "notes.txt").read_text() == "mine\n", k
        else:
            state = "new" if out.exists() else "old"
            assert (base / "old" / "x.stl").read_text() == "old\n", k
            assert not (base / "new").exists() or state == "new", f"line {k}: a created folder left"
        left = _leftovers(out) if out.parent.exists() else []
        assert left == [] and not list(base.rglob(".*vsu-*")), f"line {k}/{total}"
        outcomes.add((state, interrupted))
    assert ("old", True) in outcomes and ("new", True) in outcomes  # interrupted before and after the swap
