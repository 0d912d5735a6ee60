"""`granmix transport` (granmix_sym.transport.cli): JSON output and exit code 2 on bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from granmix_sym import Mixture, bulk_viscosity, diffusion
from granmix_sym.transport.cli import main

BASE = ["--masses", "2", "1", "--diameters", "1", "1", "--fractions", "0.5", "0.5",
        "--alpha", "0.8"]


def test_json_output_matches_the_api(capsys):
    assert main(BASE + ["--quantities", "D,DT,eta,varpi", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert list(out) == ["D", "DT", "eta", "varpi"]
    mix = Mixture([2, 1], [1, 1], [0.5, 0.5], 0.8)
    assert np.array(out["D"]) == pytest.approx(diffusion(mix).D, rel=1e-14)
    assert out["varpi"] == [0.0, 0.0]


def test_dense_table_output(capsys):
    assert main(BASE + ["--phi", "0.2", "--quantities", "eta_b,zeta_U"]) == 0
    text = capsys.readouterr().out
    b = bulk_viscosity(Mixture([2, 1], [1, 1], [0.5, 0.5], 0.8, phi=0.2))
    assert text.startswith("eta_b*") and f"{float(b.eta_b): .10g}" in text


@pytest.mark.parametrize("extra, message", [
    (["--quantities", "D,nope"], "--quantities"),
    (["--phi", "0.2", "--quantities", "D"], "--phi 0"),
    (["--equipartition", "--quantities", "varpi"], "--equipartition"),
    (["--phi", "0.9"], "--phi"),
    (["--dim", "4"], "--dim"),
])
def test_bad_input_exits_2(capsys, extra, message):
    with pytest.raises(SystemExit) as exc:
        main(BASE + extra)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err
