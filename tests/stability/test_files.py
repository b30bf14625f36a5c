"""stability.files: atomic files and folders, with the mode the user's umask asks for (issue 19, F18, F19)."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from stability import files
from stability.files import atomic_folder, atomic_write, current_umask


@pytest.fixture
def umask():
    """Set the process umask for one test, and put the old one back."""
    old = os.umask(0o022)
    os.umask(old)

    def set_to(mask: int) -> None:
        os.umask(mask)

    yield set_to
    os.umask(old)


def mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


@pytest.mark.parametrize(("mask", "expected"), [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664), (0o000, 0o666)])
def test_atomic_write_gives_the_mode_of_the_umask(tmp_path, umask, mask: int, expected: int) -> None:
    # mkstemp makes 0600 files and a rename keeps the mode: before the fix every file was 0600.
    umask(mask)
    target = atomic_write(tmp_path / "c.json", lambda p: p.write_text("{}"))
    assert mode(target) == expected


def test_atomic_write_mode_also_for_a_writer_that_replaces_the_file(tmp_path, umask) -> None:
    umask(0o022)

    def replace_it(path: Path) -> None:
        path.unlink()
        path.write_bytes(b"new")
        path.chmod(0o600)

    assert mode(atomic_write(tmp_path / "x.bin", replace_it)) == 0o644


def test_current_umask_reads_without_changing_it(umask) -> None:
    umask(0o027)
    assert current_umask() == 0o027
    assert current_umask() == 0o027
    umask(0o002)
    assert current_umask() == 0o002


def test_current_umask_without_proc(monkeypatch, umask) -> None:
    # Where /proc/self/status is missing (macOS, some sandboxes) the fallback sets and restores the umask.
    def no_proc(*args, **kwargs):
        raise FileNotFoundError("/proc/self/status")

    umask(0o037)
    monkeypatch.setattr(files, "open", no_proc, raising=False)
    assert current_umask() == 0o037
    monkeypatch.undo()
    assert current_umask() == 0o037


@pytest.mark.parametrize("error", [RuntimeError("disk full"), KeyboardInterrupt()])
def test_atomic_write_failure_leaves_nothing(tmp_path, error: BaseException) -> None:
    (tmp_path / "c.json").write_text("old")

    def half_then_fail(path: Path) -> None:
        path.write_text("half")
        raise error

    with pytest.raises(type(error)):
        atomic_write(tmp_path / "c.json", half_then_fail)
    assert (tmp_path / "c.json").read_text() == "old"
    assert leftovers(tmp_path) == []


def test_atomic_folder_appears_only_at_the_end(tmp_path, umask) -> None:
    umask(0o022)
    target = tmp_path / "compare"
    with atomic_folder(target) as building:
        assert building.parent == tmp_path and building.name.startswith(".compare.")
        atomic_write(building / "a.json", lambda p: p.write_text("a"))
        assert not target.exists()
        atomic_write(building / "b.json", lambda p: p.write_text("b"))
    assert sorted(p.name for p in target.iterdir()) == ["a.json", "b.json"]
    assert mode(target) == 0o755 and mode(target / "a.json") == 0o644
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("error", [RuntimeError("second file failed"), KeyboardInterrupt()])
def test_atomic_folder_failure_leaves_no_folder(tmp_path, error: BaseException) -> None:
    target = tmp_path / "compare"
    with pytest.raises(type(error)):
        with atomic_folder(target) as building:
            (building / "a.json").write_text("a")
            raise error
    assert list(tmp_path.iterdir()) == []


def test_atomic_folder_into_an_existing_folder_keeps_its_other_files(tmp_path) -> None:
    target = tmp_path / "compare"
    target.mkdir()
    (target / "notes.txt").write_text("mine")
    (target / "a.json").write_text("old a")
    with pytest.raises(RuntimeError):
        with atomic_folder(target) as building:
            (building / "a.json").write_text("new a")
            raise RuntimeError("failed before the end")
    assert (target / "a.json").read_text() == "old a"
    with atomic_folder(target) as building:
        (building / "a.json").write_text("new a")
        (building / "b.json").write_text("new b")
    assert {p.name: p.read_text() for p in target.iterdir()} == {"notes.txt": "mine", "a.json": "new a",
                                                                "b.json": "new b"}
    assert leftovers(tmp_path) == []


def test_atomic_folder_refuses_a_file(tmp_path) -> None:
    (tmp_path / "compare").write_text("a file")
    with pytest.raises(NotADirectoryError, match="not a folder"):
        with atomic_folder(tmp_path / "compare"):
            pass
    assert sorted(p.name for p in tmp_path.iterdir()) == ["compare"]


@pytest.mark.parametrize("blocker", ["folder-for-a-file", "file-for-a-folder", "full-folder-for-a-folder"])
def test_atomic_folder_into_an_existing_folder_changes_nothing_when_blocked(tmp_path, blocker: str) -> None:
    # The renames into an existing folder are checked before the first one: a blocked third entry
    # must not leave the first two replaced (half of a --compare folder new, half old).
    target = tmp_path / "compare"
    target.mkdir()
    (target / "a.json").write_text("old a")
    if blocker == "folder-for-a-file":
        (target / "c.json").mkdir()
    elif blocker == "file-for-a-folder":
        (target / "c.json").write_text("a file")
    else:
        (target / "c.json").mkdir()
        (target / "c.json" / "x").write_text("x")
    with pytest.raises(OSError) as caught:
        with atomic_folder(target) as building:
            (building / "a.json").write_text("new a")
            (building / "b.json").write_text("new b")
            if blocker == "folder-for-a-file":
                (building / "c.json").write_text("new c")
            else:
                (building / "c.json").mkdir()
    assert caught.value.filename == str(target / "c.json")
    assert (target / "a.json").read_text() == "old a" and not (target / "b.json").exists()
    assert leftovers(tmp_path) == []
