"""Errors: SpecError with the command line's location and message, ValueError for bad
arguments, InfeasibleError for limits no design meets, OSError for files."""

import re

import pytest

import camforge
from conftest import EXAMPLES

K1 = EXAMPLES / "oscar-k1.toml"


def k1_with(tmp_path, old, new, name="bad.toml"):
    text = K1.read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1), encoding="utf-8")
    return path


def line_of(path, needle):
    for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if line.startswith(needle):
            return i
    raise AssertionError(needle)


def test_the_classes():
    assert issubclass(camforge.SpecError, ValueError)
    assert issubclass(camforge.InfeasibleError, Exception)
    assert not issubclass(camforge.InfeasibleError, ValueError)
    assert camforge.SpecError.__module__ == "camforge"
    assert camforge.InfeasibleError.__module__ == "camforge"


def test_a_value_out_of_range(cli, tmp_path):
    path = k1_with(tmp_path, "sliders = 12", "sliders = 0")
    with pytest.raises(camforge.SpecError) as info:
        camforge.load(path)
    e = info.value
    assert str(e) == cli.error("analyze", path)
    assert e.path == str(path)
    assert e.key == "capsule.sliders"
    assert e.line == line_of(path, "sliders = 0")
    assert e.column == 1
    assert e.rule and e.rule in str(e)
    assert str(e) == f"{path}:{e.line}:{e.column}: key `{e.key}`: {e.rule}"


def test_invalid_toml(cli, tmp_path):
    path = k1_with(tmp_path, "stroke_mm = 10.0", "stroke_mm = = 10.0")
    with pytest.raises(camforge.SpecError) as info:
        camforge.load(path)
    e = info.value
    assert str(e) == cli.error("analyze", path)
    assert e.line == line_of(path, "stroke_mm = = 10.0")
    assert e.column is not None and e.column > 1


def test_loads_locates_in_the_text():
    text = K1.read_text(encoding="utf-8")
    text = text.replace("friction_limit_n = 0.14", "friction_limit_n = -1.0")
    with pytest.raises(camforge.SpecError) as info:
        camforge.loads(text, "mine.toml")
    e = info.value
    assert e.path == "mine.toml"
    assert e.key == "wall.friction_limit_n"
    assert text.splitlines()[e.line - 1].startswith("friction_limit_n = -1.0")


def test_a_command_refuses_a_spec(cli):
    path = str(EXAMPLES / "oscar-k2.toml")
    spec = camforge.load(path)
    with pytest.raises(camforge.SpecError) as info:
        spec.torque()
    e = info.value
    assert str(e) == cli.error("torque", path)
    assert e.key == "spring"
    assert e.line is not None and e.column is not None
    with pytest.raises(camforge.SpecError, match="optimize"):
        spec.optimize()


def test_a_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError) as info:
        camforge.load(tmp_path / "none.toml")
    assert info.value.filename == str(tmp_path / "none.toml")
    assert info.value.errno == 2


@pytest.mark.parametrize(
    "method, kwargs, message",
    [
        ("torque", {"samples": 11}, "samples=11"),
        ("torque", {"samples": -5}, "samples=-5"),
        ("torque", {"rpm": -3.0}, "rpm=-3: must lie in (0, 100000]"),
        ("torque", {"rpm": float("nan")}, "rpm=NaN"),
        ("simulate", {"rpm": -1}, "rpm=-1: must lie in (0, 100000]"),
        ("simulate", {"rpm": 0.0}, "rpm=0: must lie in (0, 100000]"),
        ("simulate", {"model": "Paper"}, "model='Paper'"),
        ("simulate", {"target_sign": "wall"}, "target_sign='wall'"),
        ("simulate", {"steps_per_rev": 1_000_001}, "steps_per_rev=1000001"),
        ("simulate", {"steps_per_rev": 400_000}, "steps_per_rev=400000: 12 sliders × 400000 steps"),
        ("pareto", {"limit": "cv"}, "limit='cv': must be 'ripple', 'torque' or 'rocking'"),
        ("pareto", {"limit": "ripple", "points": 1}, "points=1"),
    ],
)
def test_bad_arguments_are_value_errors(method, kwargs, message):
    spec = camforge.load(K1)
    with pytest.raises(ValueError, match=re.escape(message)) as info:
        getattr(spec, method)(**kwargs)
    assert not isinstance(info.value, camforge.SpecError)
    # the message names the Python argument, never the command line's flag
    assert "--" not in str(info.value)


def test_infeasible_limits(cli, tmp_path):
    path = k1_with(tmp_path, "max_rise_angle_deg = 45.0", "max_rise_angle_deg = 5.0")
    spec = camforge.load(path)
    # optimize() returns the report, as the command line prints it before it exits 3
    report = spec.optimize()
    assert report == cli.json("optimize", path, expect_rc=3)
    assert report["status"] == "infeasible"
    message = cli.error("optimize", path, expect_rc=3)
    with pytest.raises(camforge.InfeasibleError) as info:
        spec.optimize(emit_spec=tmp_path / "best.toml")
    assert str(info.value) == message
    assert not (tmp_path / "best.toml").exists()
    with pytest.raises(camforge.InfeasibleError) as info:
        spec.design(tmp_path / "out")
    cli_out = tmp_path / "cli"
    assert str(info.value) == cli.error("design", path, "--out", cli_out, expect_rc=3)
    assert not (tmp_path / "out").exists()


def test_output_errors_are_os_errors(tmp_path):
    spec = camforge.load(EXAMPLES / "oscar-optimize.toml")
    (tmp_path / "file").write_text("not a directory")
    with pytest.raises(OSError, match="not a directory"):
        spec.design(tmp_path / "file" / "out")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    with pytest.raises(OSError, match="not written by camforge"):
        spec.design(mine, force=True)
    assert (mine / "notes.txt").read_text() == "keep"
    with pytest.raises(OSError):
        spec.torque(trace=tmp_path / "file" / "trace.csv")


def test_a_spec_that_is_not_text(cli, tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes(K1.read_bytes().replace(b"# The paper", b"# \xe9 The paper", 1))
    with pytest.raises(camforge.SpecError) as info:
        camforge.load(path)
    assert (info.value.line, info.value.column, info.value.key) == (1, 3, None)
    assert str(info.value) == cli.error("analyze", path)
