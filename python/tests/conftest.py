import os
import pathlib
import shutil
import subprocess
import uuid

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHARED = pathlib.Path(os.environ.get("GECCO_SHARED_DIR", ROOT.parent / "shared"))
CHECKPOINT = SHARED / "checkpoints" / "isaaclab_anymal_c_flat" / "physx_anymal.onnx"
ISAAC_FILE = "policies/isaaclab_anymal_c_flat.yaml"


# Without the shared folder (the IsaacLab checkpoint every policy file here names) every test skips
# with the reason, and the session exits 77, which ctest reports as skipped (docs/testing.md).
SKIP_NO_SHARED = 77


def pytest_collection_modifyitems(config, items):
    if CHECKPOINT.exists():
        return
    mark = pytest.mark.skip(reason=f"needs the shared reference data, absent at {SHARED}")
    for item in items:
        item.add_marker(mark)


def pytest_sessionfinish(session, exitstatus):
    if not CHECKPOINT.exists() and exitstatus == 0:
        session.exitstatus = SKIP_NO_SHARED


def exe() -> str:
    e = os.environ.get("GECCO_BENCH_EXE", str(ROOT / "build" / "gecco-bench"))
    if not os.path.exists(e):
        pytest.fail(f"the gecco-bench binary is not built: {e}")
    return e


def cli(*args, check=True):
    """The CLI, for the values the module must agree with."""
    p = subprocess.run([exe(), *map(str, args)], capture_output=True, text=True, cwd=ROOT)
    if check and p.returncode != 0:
        raise AssertionError(f"gecco-bench {' '.join(map(str, args))} exited {p.returncode}:\n{p.stderr}")
    return p


def cli_error(*args) -> str:
    """The message the CLI prints for bad input (exit code 2), without its prefix."""
    p = cli(*args, check=False)
    assert p.returncode == 2, (p.returncode, p.stdout, p.stderr)
    line = p.stderr.strip().splitlines()[-1]
    prefix = "gecco-bench: error: "
    assert line.startswith(prefix), line
    return line[len(prefix):]


@pytest.fixture
def tmp_out():
    """A fresh folder under the build tree's test output (a run's out= must not exist yet)."""
    base = pathlib.Path(os.environ.get("GECCO_TEST_OUTPUT_DIR", ROOT / "build" / "test_output" / "python"))
    d = base / uuid.uuid4().hex
    d.mkdir(parents=True)
    yield d
    shutil.rmtree(d, ignore_errors=True)


@pytest.fixture
def shared():
    return SHARED


def trial_lines(run_dir):
    """trials.jsonl without its header (whose 'created' time and identities differ by design)."""
    with open(pathlib.Path(run_dir) / "trials.jsonl") as f:
        return f.read().splitlines()[1:]
