"""The `granmix` command line: `granmix hcs` (issue 3) and the registered `dsmc` subcommand."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from granmix_sym import Mixture, hcs
from granmix_sym.cli import main

EXAMPLE = ["hcs", "--masses", "5", "1", "--diameters", "1", "1", "--fractions", "0.5", "0.5",
           "--alpha", "0.8", "--phi", "0.1", "--dim", "3", "--approximation", "sonine-3.24"]


def run(capsys, argv):
    """(exit status, stdout, stderr) of `granmix argv` run in-process."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_table_for_the_issue_example(capsys):
    code, out, err = run(capsys, EXAMPLE)
    assert code == 0 and err == ""
    r = hcs(Mixture([5, 1], [1, 1], [0.5, 0.5], 0.8, 0.1, 3), "sonine-3.24")
    assert "converged" in out.splitlines()[0]
    for value in (*r.gamma, *r.a2, r.zeta, r.temperature_ratio(0, 1)):
        assert f"{float(value):.9f}".lstrip("-") in out


def test_json_has_exactly_the_issue_keys(capsys):
    code, out, _ = run(capsys, [*EXAMPLE, "--json"])
    assert code == 0
    data = json.loads(out)
    assert set(data) == {"gamma", "a2", "zeta", "converged"}
    r = hcs(Mixture([5, 1], [1, 1], [0.5, 0.5], 0.8, 0.1, 3), "sonine-3.24")
    assert data["gamma"] == r.gamma.tolist() and data["a2"] == r.a2.tolist()
    assert data["zeta"] == float(r.zeta) and data["converged"] is True


def test_alpha_matrix_defaults_and_other_approximations(capsys):
    code, out, _ = run(capsys, ["hcs", "--masses", "1", "1", "--alpha-matrix", "0.9", "0.7",
                                "0.7", "0.5", "--approximation", "maxwellian", "--json"])
    assert code == 0
    data = json.loads(out)
    r = hcs(Mixture([1, 1], [1, 1], [0.5, 0.5], [[0.9, 0.7], [0.7, 0.5]]), "maxwellian")
    np.testing.assert_array_equal(data["gamma"], r.gamma)
    assert data["a2"] == [0.0, 0.0]
    code, out, _ = run(capsys, ["hcs", "--masses", "2", "--alpha", "0.6", "--dim", "2",
                                "--approximation", "sonine-3.21", "--json"])
    assert code == 0 and json.loads(out)["gamma"] == [1.0]


def test_help_documents_every_option_and_its_range(capsys):
    code, out, _ = run(capsys, ["hcs", "--help"])
    assert code == 0
    for option in ("--masses", "--diameters", "--fractions", "--alpha", "--alpha-matrix",
                   "--phi", "--dim", "--approximation", "--json"):
        assert option in out
    for text in ("> 0", "[0, 1]", "0.7405", "0.9069", ">= 1", "maxwellian", "sonine-3.21",
                 "sonine-3.24", "Exit status"):
        assert text in out


@pytest.mark.parametrize("args, option", [
    (["--masses", "5", "-1", "--alpha", "0.8"], "--masses"),
    (["--masses", "5", "inf", "--alpha", "0.8"], "--masses"),
    (["--masses", "5", "1", "--diameters", "0", "1", "--alpha", "0.8"], "--diameters"),
    (["--masses", "5", "1", "--diameters", "1", "--alpha", "0.8"], "--diameters"),
    (["--masses", "5", "1", "--fractions", "0.5", "0.6", "--alpha", "0.8"], "--fractions"),
    (["--masses", "5", "1", "--fractions", "-0.5", "1.5", "--alpha", "0.8"], "--fractions"),
    (["--masses", "5", "1", "--alpha", "1.2"], "--alpha"),
    (["--masses", "5", "1", "--alpha", "nan"], "--alpha"),
    (["--masses", "5", "1", "--alpha-matrix", "0.9", "0.8", "0.7", "0.9"], "--alpha-matrix"),
    (["--masses", "5", "1", "--alpha-matrix", "0.9", "0.8", "0.8"], "--alpha-matrix"),
    (["--masses", "5", "1"], "--alpha"),
    (["--masses", "5", "1", "--alpha", "0.8", "--alpha-matrix", "1", "1", "1", "1"], "--alpha"),
    (["--masses", "5", "1", "--alpha", "0.8", "--phi", "0.75"], "--phi"),
    (["--masses", "5", "1", "--alpha", "0.8", "--phi", "-0.1"], "--phi"),
    (["--masses", "5", "1", "--alpha", "0.8", "--phi", "0.1", "--dim", "4"], "--phi"),
    (["--masses", "5", "1", "--alpha", "0.8", "--dim", "0"], "--dim"),
    (["--masses", "5", "1", "--alpha", "0.8", "--dim", "2.5"], "--dim"),
    (["--masses", "5", "1", "--alpha", "0.8", "--approximation", "sonine"], "--approximation"),
    (["--masses", "5", "1", "--alpha", "0.8", "--approximation", "Maxwellian"],
     "--approximation"),
])
def test_bad_input_exits_2_naming_the_option(capsys, args, option):
    code, out, err = run(capsys, ["hcs", *args])
    assert code == 2 and out == ""
    assert option in err.splitlines()[-1]


def test_no_convergence_exits_1_with_the_flagged_result(capsys):
    argv = ["hcs", "--masses", "1000", "1", "--fractions", "1e-12", "0.999999999999",
            "--alpha", "0.1", "--approximation", "sonine-3.21", "--json"]
    code, out, err = run(capsys, argv)
    assert code == 1 and json.loads(out)["converged"] is False
    assert "not converged" in err


def test_dsmc_subcommand_is_registered(capsys):
    code, out, _ = run(capsys, ["dsmc", "--help"])
    assert code == 0 and "--particles" in out


def test_console_entry_point_exit_codes():
    base = [sys.executable, "-m", "granmix_sym.cli"]
    ok = subprocess.run([*base, *EXAMPLE, "--json"], capture_output=True, text=True)
    assert ok.returncode == 0 and json.loads(ok.stdout)["converged"] is True
    bad = subprocess.run([*base, "hcs", "--masses", "1", "1", "--alpha", "2"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stdout == "" and "--alpha" in bad.stderr
