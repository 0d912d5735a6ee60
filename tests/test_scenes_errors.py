"""Bad scene files give errors naming the line and the key."""

from __future__ import annotations

import pytest

from granmix_sym.scenes import SceneError, parse, run
from granmix_sym.scenes.cli import main

GOOD = """\
name = "t"
outputs = ["gamma[maxwellian]"]

[mixture]
d = 3
masses = [5.0, 1.0]
diameters = [1.0, 1.0]
fractions = [0.5, 0.5]
alpha = 0.9

[[sweep]]
name = "alpha"
parameter = "alpha"
range = { start = 0.6, stop = 1.0, num = 5 }
"""


def edit(old: str, new: str) -> str:
    assert old in GOOD
    return GOOD.replace(old, new)


CASES = {
    "syntax": (edit("d = 3", "d = = 3"), 5, "d", "TOML syntax error"),
    "unknown top-level key": (edit('name = "t"', 'nmae = "t"'), 1, "nmae", "did you mean 'name'"),
    "unknown output": (edit('"gamma[maxwellian]"', '"gama"'), 2, "outputs[1]", "'gamma'"),
    "unknown approximation": (edit("gamma[maxwellian]", "gamma[sonine-9]"), 2, "outputs[1]",
                              "no approximation 'sonine-9'"),
    "dilute only": (edit("alpha = 0.9", "alpha = 0.9\nphi = 0.1").replace(
        '"gamma[maxwellian]"', '"gamma", "D"'), 2, "outputs[2]", "dilute mixtures only"),
    "fractions": (edit("fractions = [0.5, 0.5]", "fractions = [0.5, 0.6]"), 8,
                  "mixture.fractions", "sum to 1"),
    "alpha per mixture": (edit("alpha = 0.9", "alpha = [0.9, 0.8]"), 9, "mixture.alpha",
                          "alpha must have one value per pair"),
    "masses of a batch": (edit("masses = [5.0, 1.0]", "masses = [[5.0, 1.0], [4.0, 1.0]]"), 6,
                          "mixture.masses", "[mixture] is one mixture"),
    "mixture type": (edit("masses = [5.0, 1.0]", 'masses = "heavy"'), 6, "mixture.masses",
                     "must be list"),
    "range num": (edit("num = 5", "num = 0"), 14, "sweep[1].range", "num must be an integer"),
    "two value kinds": (edit("range =", "values = [1.0]\nrange ="), 11, "sweep[1]",
                        "exactly one of values, range, logrange"),
    "bad parameter": (edit('parameter = "alpha"', 'parameter = "mass[1]"'), 13,
                      "sweep[1].parameter", "unknown parameter"),
    "species from 1": (edit('parameter = "alpha"', 'parameter = "masses[0]"'), 13,
                       "sweep[1].parameter", "numbered 1..2"),
    "unknown axis key": (edit('parameter = "alpha"', 'parameter = "alpha"\nstep = 2'), 14,
                         "sweep[1].step", "unknown key"),
    "expression name": (GOOD + 'set = { "masses[1]" = "5 * beta" }\n', 15,
                        "sweep[1].set.masses[1]", "unknown name 'beta'"),
    "expression call": (GOOD + 'set = { "masses[1]" = "__import__(1)" }\n', 15,
                        "sweep[1].set.masses[1]", "may be called"),
    "format": (GOOD + '[output]\nformats = ["csv", "xlsx"]\n', 16, "output.formats[2]",
               "unknown format"),
    "kernels": (GOOD + '[run]\nkernels = "fast"\n', 16, "run.kernels", "must be one of"),
    "figure axis": (GOOD + '[figure]\nx = "beta"\n', 16, "figure.x", "axis name"),
    "dsmc points axis": (GOOD + '[dsmc]\npoints = { beta = [0.5] }\n', 16,
                         "dsmc.points.beta", "unknown axis 'beta'"),
    "dsmc points values": (GOOD + '[dsmc]\npoints = { alpha = [] }\n', 16,
                           "dsmc.points.alpha", "non-empty list"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_error_names_line_and_key(case):
    text, line, key, message = CASES[case]
    with pytest.raises(SceneError) as info:
        parse(text, source="t.toml")
    error = info.value
    assert error.line == line, str(error)
    assert str(error).startswith(f"t.toml:{line}:"), str(error)
    if key is not None:
        assert f"key {key}:" in str(error)
    assert message in str(error)


def test_invalid_mixture_inside_the_sweep_names_the_axis():
    text = GOOD + 'set = { "fractions[1]" = "alpha" }\n'
    scene = parse(text, source="t.toml")
    with pytest.raises(SceneError) as info:
        run(scene)
    assert str(info.value).startswith("t.toml:11: key sweep[1]:")
    assert "fractions must sum to 1" in str(info.value)


def test_cli_exits_2_with_the_error_on_stderr(tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(edit("num = 5", "num = -1"))
    assert main([str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:14: key sweep[1].range:" in err
    assert main([str(tmp_path / "missing.toml")]) == 2
    assert "cannot read scene file" in capsys.readouterr().err
