"""Result files: written atomically, with the permissions of any file the user writes."""
import os
import stat

import pytest

from dexplore.io import write_atomic


def test_result_files_keep_the_users_umask(tmp_path):
    old = os.umask(0o022)
    try:
        write_atomic(tmp_path / "m.json", "{}\n")
        assert stat.S_IMODE(os.stat(tmp_path / "m.json").st_mode) == 0o644
        os.umask(0o077)
        write_atomic(tmp_path / "p.json", "{}\n")
        assert stat.S_IMODE(os.stat(tmp_path / "p.json").st_mode) == 0o600
    finally:
        os.umask(old)


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "m.json"
    write_atomic(path, "old\n")
    with pytest.raises(TypeError):
        write_atomic(path, None)  # type: ignore[arg-type]
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["m.json"]
