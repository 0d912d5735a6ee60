"""DSMC input and output (issue 14, classes 2 and 4): outputs checked before the run, every
checkpoint field validated before the kernels see it, stale temporaries removed, runs out of
reach refused with their estimate, results independent of the units, no traceback."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from granmix_sym import Mixture
from granmix_sym.dsmc import DsmcResult, accel, resources, simulate
from granmix_sym.dsmc import cli as dsmc_cli
from granmix_sym.dsmc.cli import checkpoint_path, main
from granmix_sym.dsmc.storage import load_npz, temporary_path

MIX = Mixture([2.0, 1.0], [1.0, 1.2], [0.4, 0.6], 0.7)
SMALL = dict(particles=2000, collisions_per_particle=10, replicas=2, seed=7, substep=0.02)
BACKENDS = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not accel.AVAILABLE, reason="numba not installed"))]
ARGS = ["--masses", "2", "1", "--diameters", "1", "1.2", "--fractions", "0.4", "0.6",
        "--alpha", "0.7", "--particles", "2000", "--collisions-per-particle", "10",
        "--replicas", "2", "--seed", "7"]
CLI_RUN = dict(particles=2000, collisions_per_particle=10, replicas=2, seed=7)  # = ARGS


def _cli(*args, timeout=120):
    """The CLI in a fresh process: (exit code, stdout, stderr); a hang fails the test."""
    proc = subprocess.run([sys.executable, "-m", "granmix_sym.dsmc.cli", *args], text=True,
                          capture_output=True, timeout=timeout)
    return proc.returncode, proc.stdout, proc.stderr


def _one_error_line(err: str, *needles: str) -> None:
    lines = [line for line in err.splitlines() if not line.startswith(("usage:", " "))]
    assert "Traceback" not in err and len(lines) == 1, err
    for needle in needles:
        assert needle in lines[0], err


def _interrupted_checkpoint(path, backend="auto", **run):
    """A checkpoint of a run stopped once half of it is done (one replica running)."""
    def stop(fraction):
        if fraction > 0.5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        simulate(MIX, **run, checkpoint=path, progress=stop, backend=backend, threads=1)
    data = load_npz(path)
    assert data["status"].tolist() == [2, 1]
    return data


# --- --output is checked before the run -----------------------------------------------------

@pytest.mark.parametrize("where,needle", [
    ("missing/run.npz", "does not exist"),
    ("a_file/run.npz", "is not a directory"),
    ("a_dir", "is a directory"),
    ("/proc/run.npz", "cannot write in /proc"),
])
def test_unwritable_output_exits_2_before_the_run(tmp_path, monkeypatch, capsys, where, needle):
    if where.startswith("/proc") and not os.path.isdir("/proc"):
        pytest.skip("no /proc")
    (tmp_path / "a_file").write_text("x")
    (tmp_path / "a_dir").mkdir()
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(dsmc_cli, "simulate", lambda *a, **k: pytest.fail("the run started"))
    with pytest.raises(SystemExit) as exc:
        main([*ARGS, "--output", where])
    assert exc.value.code == 2
    _one_error_line(capsys.readouterr().err, "--output", needle)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_dir", "a_file"]  # nothing written


def test_simulate_checks_the_checkpoint_folder_before_the_run(tmp_path):
    with pytest.raises(ValueError, match="checkpoint .* does not exist"):
        simulate(MIX, **SMALL, checkpoint=tmp_path / "missing" / "c.npz",
                 progress=lambda f: pytest.fail("the run started"))


# --- --resume validates every field of the checkpoint ---------------------------------------

def _edit(data: dict, **changes) -> dict:
    out = dict(data)
    for key, value in changes.items():
        if value is None:
            out.pop(key)
        else:
            out[key] = value
    return out


def _bad_checkpoints(data: dict) -> dict[str, object]:
    u = data["r1_u"]
    scalars = json.loads(str(data["r1_scalars"]))
    rng = json.loads(str(data["r1_rng"]))
    return {
        "empty": b"",
        "truncated file": "half",
        "foreign npz": {"a": np.arange(3), "b": np.ones(2)},
        "npy, not npz": "npy",
        "config missing": _edit(data, config=None),
        "status missing": _edit(data, status=None),
        "velocities missing": _edit(data, r1_u=None),
        "finished series missing": _edit(data, r0_gamma=None),
        "particle array truncated": _edit(data, r1_u=u[: u.shape[0] // 2]),
        "particle array float32": _edit(data, r1_u=u.astype(np.float32)),
        "particle array 2-d swapped": _edit(data, r1_u=np.ascontiguousarray(u.T)),
        "non-finite velocity": _edit(data, r1_u=np.where(np.arange(u.size).reshape(u.shape) == 7,
                                                         np.nan, u)),
        "velocities scaled by 1e150": _edit(data, r1_u=u * 1e150),  # the kernel looped
        "velocities scaled by 1e-150": _edit(data, r1_u=u * 1e-150),
        "velocities all zero": _edit(data, r1_u=np.zeros_like(u)),
        "omega_max huge": _edit(data, r1_omega_max=data["r1_omega_max"] * 1e150),
        "omega_max zero": _edit(data, r1_omega_max=np.zeros_like(data["r1_omega_max"])),
        "omega_max wrong length": _edit(data, r1_omega_max=data["r1_omega_max"][:1]),
        "status out of range": _edit(data, status=np.array([2, 5])),
        "status of three replicas": _edit(data, status=np.array([2, 1, 0])),
        "sample index past the end": _edit(data, r1_scalars=np.array(json.dumps(
            scalars | {"k": 10**6}))),
        "negative temperature": _edit(data, r1_scalars=np.array(json.dumps(
            scalars | {"temp": -1.0}))),
        "sub-step too long": _edit(data, r1_scalars=np.array(json.dumps(
            scalars | {"dtau": 1e9}))),
        "scalars not JSON": _edit(data, r1_scalars=np.array("{oops")),
        "rng state foreign": _edit(data, r1_rng=np.array(json.dumps(rng | {"bit_generator":
                                                                          "MT19937"}))),
        "collisions not a count": _edit(data, r0_collisions=np.array(-3)),
        "config of another run": _edit(data, config=np.array(json.dumps(
            json.loads(str(data["config"])) | {"seed": 99}))),
    } | ({"xoshiro all zero": _edit(data, r1_xoshiro=np.zeros(4, np.uint64)),
          "xoshiro missing": _edit(data, r1_xoshiro=None)} if "r1_xoshiro" in data else {})


def _write(path, content, good: bytes) -> None:
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif content == "half":
        path.write_bytes(good[: len(good) // 2])
    elif content == "npy":
        with open(path, "wb") as fh:
            np.save(fh, np.arange(5))
    else:
        with open(path, "wb") as fh:
            np.savez(fh, **content)


@pytest.mark.parametrize("backend", BACKENDS)
def test_resume_refuses_every_bad_checkpoint_naming_it(tmp_path, backend):
    good_path = tmp_path / "good.checkpoint"
    data = _interrupted_checkpoint(good_path, backend=backend, **SMALL)
    good = good_path.read_bytes()
    ckpt = tmp_path / "run.checkpoint"
    for case, content in _bad_checkpoints(data).items():
        _write(ckpt, content, good)
        with pytest.raises(ValueError) as info:
            simulate(MIX, **SMALL, backend=backend, checkpoint=ckpt, resume=True, threads=1,
                     progress=lambda f, case=case: pytest.fail(f"{case}: the run started"))
        assert str(ckpt) in str(info.value), case
    # the good one still resumes
    ckpt.write_bytes(good)
    assert simulate(MIX, **SMALL, backend=backend, checkpoint=ckpt, resume=True).collisions > 0


@pytest.mark.parametrize("threads", ["1", "2"])
@pytest.mark.parametrize("case", ["particle array truncated", "empty", "truncated file",
                                  "foreign npz", "velocities missing",
                                  "velocities scaled by 1e150"])
def test_cli_resume_of_a_bad_checkpoint_exits_2_never_crashes_or_hangs(tmp_path, case,
                                                                       threads):
    """The truncated particle array crashed the numba kernel (SIGSEGV, 2 threads) or made it
    loop for ever (1 thread); the others gave EOFError, BadZipFile, KeyError tracebacks."""
    out = tmp_path / "run.npz"
    ckpt = checkpoint_path(out)
    good_path = tmp_path / "good.checkpoint"
    data = _interrupted_checkpoint(good_path, **CLI_RUN)
    _write(ckpt, _bad_checkpoints(data)[case], good_path.read_bytes())
    code, _, err = _cli(*ARGS, "--threads", threads, "--output", str(out), "--resume",
                        timeout=60)
    assert code == 2, err
    _one_error_line(err, str(ckpt))
    assert not out.exists()


# --- temporaries of killed runs -------------------------------------------------------------

def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_temporaries_of_killed_runs_are_removed_live_ones_kept(tmp_path):
    out = tmp_path / "run.npz"
    dead = [temporary_path(out, _dead_pid()), temporary_path(checkpoint_path(out), _dead_pid())]
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        live = temporary_path(out, sleeper.pid)
        for path in (*dead, live):
            path.write_bytes(b"half a file")
        other = tmp_path / ".other.npz.tmp-1"  # not a temporary of this output
        other.write_bytes(b"x")
        code, _, err = _cli(*ARGS, "--output", str(out))
        assert code == 0, err
        assert out.exists() and live.exists() and other.exists()
        assert not any(p.exists() for p in dead)
    finally:
        sleeper.kill()
        sleeper.wait()


def test_a_result_save_removes_stale_temporaries_load_names_bad_files(tmp_path):
    res = simulate(MIX, **SMALL, backend="numpy")
    stale = temporary_path(tmp_path / "r.npz", _dead_pid())
    stale.write_bytes(b"")
    res.save(tmp_path / "r.npz")
    assert not stale.exists() and DsmcResult.load(tmp_path / "r.npz").collisions == res.collisions
    for content, needle in ((b"", "not a readable .npz file"),
                            ({"gamma": np.ones(3)}, r"not a DSMC result \(collisions_per_")):
        _write(tmp_path / "bad.npz", content, b"")
        with pytest.raises(ValueError, match=needle):
            DsmcResult.load(tmp_path / "bad.npz")


# --- runs out of reach are refused up front, with their estimate ---------------------------

@pytest.mark.parametrize("extra,needle", [
    (["--particles", "1e11"], "of memory available"),
    (["--replicas", "1000000000"], "of memory available"),
    (["--particles", "1e7", "--collisions-per-particle", "1e5"], "limit of 24 hours"),
])
def test_cli_refuses_runs_out_of_reach_with_the_estimate(extra, needle):
    code, out, err = _cli(*ARGS, *extra, timeout=60)
    assert code == 2 and out == ""
    _one_error_line(err, "needs about", needle)


def test_force_overrides_the_limits(monkeypatch):
    kw = dict(SMALL, backend="numpy")
    monkeypatch.setattr(resources, "MAX_HOURS", 1e-9)
    with pytest.raises(ValueError, match="limit of 1e-09 hours"):
        simulate(MIX, **kw)
    assert simulate(MIX, **kw, force=True).collisions > 0
    monkeypatch.setattr(resources, "MAX_HOURS", 24.0)
    monkeypatch.setattr(resources, "available_memory", lambda: 1000.0)
    with pytest.raises(ValueError, match=r"needs about .* more than the 1 kB of memory"):
        simulate(MIX, **kw)
    assert simulate(MIX, **kw, force=True).collisions > 0


def test_estimate_grows_with_the_run_and_is_announced(monkeypatch, capsys):
    from granmix_sym.dsmc.simulate import estimate

    small = estimate(MIX, 1000, 10, 2, backend="numpy")
    big = estimate(MIX, 100000, 10, 2, backend="numpy")
    assert 50 < big.bytes / small.bytes < 101 and big.seconds > 2 * small.seconds
    assert estimate(MIX, 1000, 20, 2, backend="numpy").seconds == pytest.approx(
        2 * small.seconds)  # one thread: time ~ replicas x length
    assert estimate(MIX, 1000, 10, 4, backend="numpy").seconds == pytest.approx(
        2 * small.seconds)
    monkeypatch.setattr(dsmc_cli, "ANNOUNCE_SECONDS", 0.0)
    assert main(ARGS) == 0
    assert "dsmc: estimated" in capsys.readouterr().err


# --- units do not matter; absent species; closed stdout ------------------------------------

@pytest.mark.parametrize("backend", BACKENDS)
def test_units_of_mass_and_length_do_not_change_the_numbers(backend):
    ref = simulate(MIX, **SMALL, backend=backend)
    for mass, length in ((4.0**-498, 2.0**-900), (4.0**490, 2.0**500), (4.0**3, 2.0**-5)):
        mix = Mixture(MIX.masses * mass, MIX.diameters * length, MIX.fractions, MIX.alpha)
        res = simulate(mix, **SMALL, backend=backend)
        assert res.collisions == ref.collisions
        for key in ("gamma", "a2", "zeta", "t_over_t0", "log_temperature"):
            np.testing.assert_array_equal(getattr(res, key), getattr(ref, key), err_msg=key)
        assert res.config["masses"] == mix.masses.tolist()  # recorded as given


def test_tiny_masses_give_finite_numbers_of_the_unit_masses(capsys):
    """masses 1e-300 gave a2 = NaN and zeta = 0 +- 0 with exit 0."""
    kw = dict(particles=4000, collisions_per_particle=30, replicas=4, seed=3)
    unit = simulate(Mixture([1.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.8), **kw)
    tiny = simulate(Mixture([1e-300, 1e-300], [1.0, 1.0], [0.5, 0.5], 0.8), **kw)
    for key in ("a2", "gamma"):
        value, err = getattr(tiny, f"{key}_mean"), getattr(tiny, f"{key}_stderr")
        assert np.all(np.isfinite(value)) and np.all(err > 0), key
        ref_err = getattr(unit, f"{key}_stderr")
        assert np.all(np.abs(value - getattr(unit, f"{key}_mean")) < 4 * np.hypot(err, ref_err))
    assert tiny.zeta_stderr > 0
    assert abs(tiny.zeta_mean - unit.zeta_mean) < 4 * np.hypot(tiny.zeta_stderr,
                                                               unit.zeta_stderr)
    code = main(["--masses", "1e-300", "1e-300", "--alpha", "0.8", "--particles", "1000",
                 "--collisions-per-particle", "4", "--replicas", "2", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and all(np.isfinite(data["a2_mean"])) and data["zeta_mean"] > 0


@pytest.mark.parametrize("argv,needle", [
    (["--masses", "1", "1", "--fractions", "0", "1"], "--fractions: x_1 = 0"),
    (["--masses", "1", "1", "1", "--fractions", "0.5", "0.5", "0"], "--fractions: x_3 = 0"),
    (["--masses", "1e300", "1"], "masses: the DSMC needs max/min <= 1e+08"),
    (["--masses", "1", "1", "--diameters", "1e-200", "1"], "diameters: the DSMC needs max/min"),
])
def test_absent_species_and_extreme_ratios_exit_2(argv, needle):
    """--fractions 0 1 and masses 1e300 1 raised ZeroDivisionError."""
    code, _, err = _cli(*argv, "--alpha", "0.8", "--particles", "1000",
                        "--collisions-per-particle", "2", "--replicas", "1", timeout=60)
    assert code == 2
    _one_error_line(err, needle)


@pytest.mark.parametrize("extra,needle", [
    (["--collisions-per-particle", "1e308"], "must be <= 1e+07 samples"),  # OverflowError
    (["--collisions-per-particle", "1e12"], "must be <= 1e+07 samples"),  # MemoryError
    (["--collisions-per-particle", "0.5"], "must give at least 2 samples"),  # NumPy's reshape
    (["--collisions-per-particle", "0.75"], None),  # 2 samples: the smallest run allowed
    (["--output", "x" * 300], "File name too long"),  # OSError after the run
    (["--output", "x" * 300 + "/run.npz"], "File name too long"),
])
def test_more_bad_arguments_exit_2_before_the_run(extra, needle):
    code, out, err = _cli(*ARGS, *extra, timeout=60)
    if needle is None:  # the control: the smallest run that is allowed
        assert code == 0 and "Traceback" not in err
        return
    assert code == 2 and out == ""
    _one_error_line(err, needle)


def test_simulate_refuses_an_absent_species():
    with pytest.raises(ValueError, match="fractions: x_1 = 0"):
        simulate(Mixture([1.0, 1.0], [1.0, 1.0], [0.0, 1.0], 0.8), particles=100)


def test_closed_stdout_is_no_traceback(tmp_path):
    """dsmc --json | head -c 50 gave a BrokenPipeError traceback; the result file is kept."""
    out = tmp_path / "run.npz"
    proc = subprocess.Popen([sys.executable, "-m", "granmix_sym.dsmc.cli", *ARGS,
                             "--collisions-per-particle", "400", "--json", "--output", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    proc.stdout.read(50)
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 1
    assert "Traceback" not in err and "Error" not in err, err
    assert DsmcResult.load(out).collisions > 0


_HUGE_MAJORANT = """
import numpy as np
from granmix_sym import Mixture
from granmix_sym.dsmc import accel
from granmix_sym.dsmc.collide import PairTypes, substep
mix = Mixture([2.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.8)
counts, offsets = np.array([500, 500]), np.array([0, 500])
types = PairTypes.build(mix, counts)
rng = np.random.default_rng(1)
for omega in (np.full(types.i.size, 1e150), np.full(types.i.size, np.nan)):
    u = rng.normal(size=(1000, 3))
    carry = np.zeros(types.i.size)
    try:
        if "{backend}" == "numpy":
            mark = np.full(1000, np.iinfo(np.int64).max, np.int64)
            substep(u, offsets, counts, types, omega, carry, 0.01, rng, mark)
        else:
            accel.advance(u, offsets, counts, types.i, types.j, types.weight, types.rate,
                          types.alpha, types.mu_ij, types.m_red, omega, carry, 0.01, 10.0, 0,
                          accel.seed_state(rng), 1.0, np.zeros(1000, np.uint8), 1.0)
    except ValueError as error:
        assert "dtau too long" in str(error)
    else:
        raise SystemExit("no error")
"""


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_majorant_past_int64_raises_instead_of_looping(backend):
    """rate omega_max dtau past 2^63 (or NaN) turned into a negative candidate count: no
    candidates, no collisions, a loop for ever (the kernel ignores SIGTERM)."""
    proc = subprocess.run([sys.executable, "-c", _HUGE_MAJORANT.replace("{backend}", backend)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr + proc.stdout
