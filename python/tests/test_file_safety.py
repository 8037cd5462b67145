"""flexmb.run's output= never writes over a device node, a FIFO, a symbolic link or an input."""
import os
import stat

import pytest

import flexmb
from conftest import ROOT

V1 = ROOT / "models" / "scenarios" / "V1.yaml"


def _node(path, minor):
    """A character device made here (1, 7 is full; 1, 3 null), or skip without the right."""
    try:
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, minor))
    except PermissionError:
        pytest.skip("mknod needs CAP_MKNOD")


@pytest.mark.parametrize("minor", [7, 3])
def test_output_onto_a_device_is_refused(tmp_path, minor):
    node = tmp_path / "dev"
    _node(node, minor)
    with pytest.raises(flexmb.InputError, match="is a character device, not a regular file"):
        flexmb.run(str(V1), output=str(node))
    assert stat.S_ISCHR(os.lstat(node).st_mode) and os.major(os.lstat(node).st_rdev) == 1
    assert not (tmp_path / "dev.partial").exists()


def test_output_onto_a_fifo_is_refused(tmp_path):
    fifo = tmp_path / "f"
    os.mkfifo(fifo)
    with pytest.raises(flexmb.InputError, match="is a FIFO"):  # never blocks: O_NONBLOCK
        flexmb.run(str(V1), output=str(fifo))
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_output_through_a_link_is_refused(tmp_path):
    victim = tmp_path / "keep.txt"
    victim.write_text("keep\n")
    link = tmp_path / "out.csv"
    link.symlink_to(victim)
    with pytest.raises(flexmb.InputError, match="is a symbolic link"):
        flexmb.run(str(V1), output=str(link))
    assert link.is_symlink() and victim.read_text() == "keep\n"


def test_output_onto_the_scenario_is_refused(tmp_path):
    scen = tmp_path / "s.yaml"
    text = V1.read_text().replace("model: ../", "model: " + str(V1.parent.parent) + "/")
    scen.write_text(text)
    with pytest.raises(flexmb.InputError, match="is the scenario itself"):
        flexmb.run(str(scen), output=str(scen))
    assert scen.read_text() == text


def test_scenario_that_is_a_fifo_is_refused_unread(tmp_path):
    """The format peek of flexmb.run opens the scenario as the loaders do: a FIFO without a
    writer is refused at once, never waited on (in a child process, so that a regression
    fails by its timeout instead of hanging the suite)."""
    import subprocess
    import sys

    fifo = tmp_path / "scenario.yaml"
    os.mkfifo(fifo)
    code = ("import flexmb, sys\n"
            "try:\n"
            "    flexmb.run(sys.argv[1])\n"
            "except flexmb.InputError as e:\n"
            "    print(e)\n")
    r = subprocess.run([sys.executable, "-c", code, str(fifo)], capture_output=True, text=True,
                       timeout=30)
    assert r.returncode == 0 and "FIFO" in r.stdout, (r.stdout, r.stderr)
