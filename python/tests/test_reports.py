"""Each method's dict equals `json.loads` of the command line's `--json` for the same spec."""

import threading

import pytest

import camforge
from conftest import EXAMPLES

# oscar-k1: the paper's cam with a cam body (DXF, STL, machining table); oscar-optimize: three
# jump counts, no cam body
SPECS = ["oscar-k1.toml", "oscar-optimize.toml"]


@pytest.fixture(params=SPECS)
def spec_path(request):
    return str(EXAMPLES / request.param)


def test_version_is_the_command_lines(cli):
    done = cli.run("--version")
    assert done.returncode == 0
    assert done.stdout.split() == ["camforge", camforge.__version__]


def test_analyze(cli, spec_path):
    assert camforge.load(spec_path).analyze() == cli.json("analyze", spec_path)


def test_loads_is_load(spec_path):
    text = open(spec_path, encoding="utf-8").read()
    from_text = camforge.loads(text, spec_path)
    assert from_text.path == spec_path
    assert from_text.source == text
    assert from_text.analyze() == camforge.load(spec_path).analyze()


def test_repr(spec_path):
    spec = camforge.load(spec_path)
    assert repr(spec) == f"<camforge.Spec {spec.name!r} from {spec_path!r}>"


def test_loads_names_a_string(spec_path):
    spec = camforge.loads(open(spec_path, encoding="utf-8").read())
    assert spec.path == "<string>"
    assert spec.analyze()["spec"] == "<string>"


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        ({}, []),
        ({"samples": 720}, ["--samples", 720]),
        ({"rpm": 25.5, "samples": 12}, ["--rpm", 25.5, "--samples", 12]),
    ],
)
def test_torque(cli, spec_path, kwargs, flags):
    got = camforge.load(spec_path).torque(**kwargs)
    assert got == cli.json("torque", spec_path, *flags)
    assert got["samples"] == kwargs.get("samples", 3600)


def test_torque_trace(cli, spec_path, tmp_path):
    camforge.load(spec_path).torque(samples=36, trace=tmp_path / "py.csv")
    cli.json("torque", spec_path, "--samples", 36, "--trace", tmp_path / "cli.csv")
    py = (tmp_path / "py.csv").read_bytes()
    assert py == (tmp_path / "cli.csv").read_bytes()
    assert len(py.splitlines()) == 1 + 36


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        ({"model": "paper"}, []),
        (
            {"model": "kv-coulomb", "steps_per_rev": 720},
            ["--model", "kv-coulomb", "--steps-per-rev", 720],
        ),
        (
            {"rpm": 30, "target_sign": "relative-velocity"},
            ["--rpm", 30, "--target-sign", "relative-velocity"],
        ),
        (
            {"steps_per_rev": 1800, "refine": False},
            ["--steps-per-rev", 1800, "--no-refine"],
        ),
    ],
)
def test_simulate(cli, spec_path, kwargs, flags):
    got = camforge.load(spec_path).simulate(**kwargs)
    assert got == cli.json("simulate", spec_path, *flags)
    assert got["model"] == kwargs.get("model", "paper")


def test_simulate_without_refinement_runs_the_steps_asked(cli):
    path = str(EXAMPLES / "oscar-k1.toml")
    got = camforge.load(path).simulate(steps_per_rev=3600, refine=False)
    assert got == cli.json("simulate", path, "--no-refine")
    assert got["steps_per_rev"] == 3600
    assert got["step_change_n"] is None


def test_simulate_trace(cli, tmp_path):
    path = str(EXAMPLES / "oscar-k1.toml")
    spec = camforge.load(path)
    spec.simulate(model="kv-coulomb", steps_per_rev=120, trace=tmp_path / "py.csv")
    flags = ["--model", "kv-coulomb", "--steps-per-rev", 120]
    cli.json("simulate", path, *flags, "--trace", tmp_path / "cli.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()


def test_optimize(cli, spec_path, tmp_path):
    got = camforge.load(spec_path).optimize(emit_spec=tmp_path / "py.toml")
    assert got == cli.json("optimize", spec_path, "--emit-spec", tmp_path / "cli.toml")
    assert got["status"] == "optimal"
    assert (tmp_path / "py.toml").read_text() == (tmp_path / "cli.toml").read_text()
    # the emitted spec is a spec whose law is the optimum
    emitted = camforge.load(tmp_path / "py.toml").analyze()
    assert emitted["duty"]["asymmetry"] == pytest.approx(got["asymmetry"], abs=1e-6)


def test_pareto(cli):
    path = str(EXAMPLES / "oscar-k1.toml")
    csv = camforge.load(path).pareto("ripple", points=3)
    done = cli.run("optimize", path, "--pareto", "ripple", "--points", 3)
    assert done.returncode == 0, done.stderr
    assert csv == done.stdout
    assert len(csv.splitlines()) == 1 + 3


def test_pareto_rocking(cli):
    path = str(EXAMPLES / "oscar-cycloidal.toml")
    csv = camforge.load(path).pareto("rocking", points=2)
    done = cli.run("optimize", path, "--pareto", "rocking", "--points", 2)
    assert done.returncode == 0, done.stderr
    assert csv == done.stdout
    assert csv.splitlines()[0].startswith("max_rocking_moment_mnm,")
    assert len(csv.splitlines()) == 1 + 2


def files_of(directory):
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir()) if p.is_file()}


@pytest.mark.parametrize("command", ["design", "export"])
def test_design_writes_what_the_command_line_writes(cli, spec_path, tmp_path, command):
    spec = camforge.load(spec_path)
    out = tmp_path / "py"
    summary = getattr(spec, command)(out)
    done = cli.run(command, spec_path, "--out", tmp_path / "cli")
    assert done.returncode == 0, done.stderr
    py_files, cli_files = files_of(out), files_of(tmp_path / "cli")
    assert py_files == cli_files
    assert summary["command"] == command
    assert summary["out"] == str(out)
    # the summary lists every file but the marker, with its size, in the order made
    assert {f["name"] for f in summary["files"]} == set(py_files) - {".camforge-output"}
    for f in summary["files"]:
        assert f["bytes"] == len(py_files[f["name"]])
        assert f["name"] in done.stdout
    assert summary["verdict"] in done.stdout
    for caveat in summary["caveats"]:
        assert caveat in done.stdout
    for note in summary["file_notes"]:
        assert note in done.stdout
    # a second design into the same place needs force=True, then replaces it
    with pytest.raises(OSError, match="exists"):
        getattr(spec, command)(out)
    assert getattr(spec, command)(out, force=True) == summary


def test_runs_release_the_gil():
    spec = camforge.load(EXAMPLES / "oscar-optimize.toml")
    result = {}
    worker = threading.Thread(target=lambda: result.setdefault("r", spec.optimize()))
    ticks = 0
    worker.start()
    # with the GIL held by the optimiser this loop could not run until it returned
    while worker.is_alive():
        ticks += 1
        worker.join(0.001)
    assert result["r"]["status"] == "optimal"
    assert ticks > 10, ticks
