"""DSMC runs: determinism, checkpoint/resume, CLI contract, input validation, backends."""

import json
import math
import os
import select
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from granmix_sym import Mixture
from granmix_sym.dsmc import DsmcResult, accel, simulate
from granmix_sym.dsmc.cli import checkpoint_path, main
from granmix_sym.dsmc.figdata import scene_points, stationary_point, time_series

MIX = Mixture([2.0, 1.0], [1.0, 1.2], [0.4, 0.6], 0.7)
SMALL = dict(particles=2000, collisions_per_particle=10, replicas=2, seed=7, substep=0.02)
BACKENDS = ["numpy", pytest.param("numba", marks=pytest.mark.skipif(
    not accel.AVAILABLE, reason="numba not installed"))]
SERIES = ("gamma", "a2", "zeta", "t_over_t0", "log_temperature", "collisions_per_particle")


def _same(a: DsmcResult, b: DsmcResult) -> bool:
    return a.collisions == b.collisions and all(
        np.array_equal(getattr(a, k), getattr(b, k)) for k in SERIES)


@pytest.mark.parametrize("backend", BACKENDS)
def test_same_seed_same_numbers_other_seed_other_numbers(backend):
    a = simulate(MIX, **SMALL, backend=backend)
    b = simulate(MIX, **SMALL, backend=backend)
    c = simulate(MIX, **(SMALL | {"seed": 8}), backend=backend)
    assert _same(a, b)
    assert not np.array_equal(a.gamma, c.gamma)
    assert a.config["backend"] == backend


@pytest.mark.parametrize("backend,threads", [("numpy", 1), *[
    pytest.param("numba", t, marks=pytest.mark.skipif(not accel.AVAILABLE,
                                                       reason="numba not installed"))
    for t in (1, 2)]])
def test_interrupted_run_resumes_to_the_uninterrupted_result(tmp_path, backend, threads):
    ref = simulate(MIX, **SMALL, backend=backend, threads=threads)
    ckpt = tmp_path / "run.checkpoint"
    calls = []

    def interrupt(fraction):
        calls.append(fraction)
        if fraction > 0.6:  # second replica (threads=1) or both replicas (threads=2) running
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        simulate(MIX, **SMALL, backend=backend, threads=threads, checkpoint=ckpt,
                 progress=interrupt)
    assert ckpt.exists() and 0.6 < calls[-1] < 1.0
    # the thread count is not part of the run: resuming with another one gives the same numbers
    res = simulate(MIX, **SMALL, backend=backend, threads=3 - threads, checkpoint=ckpt,
                   resume=True)
    assert _same(ref, res)
    assert not ckpt.exists()


def test_resume_refuses_a_checkpoint_of_another_run(tmp_path):
    ckpt = tmp_path / "run.checkpoint"
    with pytest.raises(KeyboardInterrupt):
        simulate(MIX, **SMALL, backend="numpy", checkpoint=ckpt,
                 progress=lambda f: (_ for _ in ()).throw(KeyboardInterrupt))
    with pytest.raises(ValueError, match="seed"):
        simulate(MIX, **(SMALL | {"seed": 9}), backend="numpy", checkpoint=ckpt, resume=True)


def test_result_round_trips_through_npz(tmp_path):
    res = simulate(MIX, **SMALL, backend="numpy")
    res.save(tmp_path / "r.npz")
    back = DsmcResult.load(tmp_path / "r.npz")
    assert _same(res, back)
    np.testing.assert_array_equal(back.gamma_mean, res.gamma_mean)
    assert back.config == res.config


def _cli(*args, **kwargs):
    env = os.environ | {"PYTHONUNBUFFERED": "1"}
    kwargs = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE, **kwargs}
    return subprocess.Popen([sys.executable, "-m", "granmix_sym.dsmc.cli", *args], text=True,
                            env=env, **kwargs)


def _wait_for_progress(proc, timeout: float) -> str:
    """stderr of proc up to its first progress-bar percentage; fails (never hangs) when the
    process ends first or nothing comes within ``timeout`` seconds."""
    seen, deadline = "", time.time() + timeout
    fd = proc.stderr.fileno()
    while "%" not in seen:
        left = deadline - time.time()
        assert left > 0, f"no progress bar within {timeout} s: {seen!r}"
        if select.select([fd], [], [], left)[0]:
            chunk = os.read(fd, 4096).decode()
            assert chunk, f"the run ended before its progress bar appeared: {seen!r}"
            seen += chunk
    return seen


BASE = ["--masses", "2", "1", "--diameters", "1", "1.2", "--fractions", "0.4", "0.6",
        "--alpha", "0.7"]


def test_cli_json_output_and_atomic_result_file(tmp_path, capsys):
    out = tmp_path / "run.npz"
    code = main([*BASE, "--particles", "1000", "--collisions-per-particle", "5", "--replicas", "2",
                 "--seed", "3", "--json", "--output", str(out)])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("gamma_mean", "gamma_stderr", "a2_mean", "a2_stderr", "collisions", "wall_time_s",
                "series"):
        assert key in data
    assert set(data["series"]) >= {"t_over_t0", "collisions_per_particle", "gamma", "a2", "zeta"}
    assert len(data["gamma_mean"]) == 2 and data["collisions"] > 0
    assert DsmcResult.load(out).collisions == data["collisions"]
    assert not checkpoint_path(out).exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp files left


def test_cli_killed_run_resumes_to_the_same_numbers(tmp_path):
    # a run of several seconds with either backend (the CLI picks numba when it is
    # installed; ~1.8 s per 250 collisions per particle here): Ctrl-C (SIGINT) once the progress
    # bar has appeared (after 1 s), then --resume. stdout goes to a file: the JSON of a run
    # that ended anyway must not block on a full pipe while stderr is read.
    n, cpp = ("40000", "500") if accel.AVAILABLE else ("4000", "120")
    args = [*BASE, "--particles", n, "--collisions-per-particle", cpp, "--replicas", "2",
            "--seed", "5", "--json"]
    ref = simulate(MIX, int(n), float(cpp), 2, 5).to_dict()
    out = tmp_path / "run.npz"
    with open(tmp_path / "stdout.txt", "w") as stdout:
        proc = _cli(*args, "--output", str(out), stdout=stdout)
        try:
            _wait_for_progress(proc, timeout=120)
        finally:
            proc.send_signal(signal.SIGINT)
            _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert checkpoint_path(out).exists() and not out.exists()
    resumed = _cli(*args, "--output", str(out), "--resume")
    res_out, err = resumed.communicate(timeout=300)
    assert resumed.returncode == 0, err
    got = json.loads(res_out)
    ref = json.loads(json.dumps(ref))
    for d in (ref, got):
        d.pop("wall_time_s")
    assert got == ref
    assert DsmcResult.load(out).collisions == ref["collisions"]


def test_sigterm_writes_a_checkpoint_and_the_run_resumes(tmp_path):
    """kill (SIGTERM) is handled like Ctrl-C: checkpoint at the next sample, then stop."""
    ref = simulate(MIX, **SMALL)
    ckpt = tmp_path / "run.checkpoint"
    calls = []

    def kill_self(fraction):
        calls.append(fraction)
        if len(calls) == 3:
            os.kill(os.getpid(), signal.SIGTERM)

    with pytest.raises(KeyboardInterrupt):
        simulate(MIX, **SMALL, checkpoint=ckpt, progress=kill_self)
    assert ckpt.exists() and len(calls) == 3
    assert _same(ref, simulate(MIX, **SMALL, checkpoint=ckpt, resume=True))


@pytest.mark.parametrize("args,needle", [
    (["--particles", "3"], "--particles"),
    (["--particles", "40", "--fractions", "0.99", "0.01"], "needs >= 2"),
    (["--alpha", "1.5"], "--alpha must lie in [0, 1]"),
    (["--alpha", "-0.1"], "--alpha must lie in [0, 1]"),
    (["--alpha-matrix", "1", "0.5", "0.5", "2"], "--alpha-matrix must lie in [0, 1]"),
    (["--alpha-matrix", "1", "0.5", "0.5"], "s*s = 4"),
    (["--collisions-per-particle", "-5"], "--collisions-per-particle must be > 0"),
    (["--replicas", "0"], "--replicas must be >= 1"),
    (["--seed", "-1"], "--seed must be >= 0"),
    (["--threads", "0"], "--threads must be >= 1"),
    (["--phi", "0.8"], "--phi must lie in [0, 0.7405)"),
    (["--phi", "-0.1"], "--phi must lie in [0,"),
    (["--dim", "4"], "--dim must be 2 or 3"),
    (["--resume"], "--resume needs --output"),
    (["--masses", "1", "-2"], "masses must be finite and > 0"),
])
def test_cli_bad_input_names_the_parameter_and_exits_2(args, needle, capsys):
    base = {"--masses": ["2", "1"], "--diameters": ["1", "1"], "--fractions": ["0.5", "0.5"],
            "--alpha": ["0.8"]}
    given = {a for a in args if a.startswith("--")}
    if "--alpha-matrix" in given:
        base.pop("--alpha")
    argv = [tok for k, v in base.items() if k not in given for tok in (k, *v)] + args
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert needle in capsys.readouterr().err


@pytest.mark.parametrize("kwargs,needle", [
    (dict(particles=1), "particles"),
    (dict(collisions_per_particle=-1), "collisions_per_particle"),
    (dict(replicas=0), "replicas"),
    (dict(T0=[1.0, -1.0]), "T0"),
    (dict(substep=0.9), "substep"),
    (dict(backend="gpu"), "backend"),
])
def test_simulate_rejects_bad_arguments(kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        simulate(MIX, **(dict(particles=100, collisions_per_particle=1, replicas=1) | kwargs))


def test_simulate_rejects_batched_mixtures_and_other_dimensions():
    batched = Mixture([[1.0, 2.0], [1.0, 3.0]], [1.0, 1.0], [0.5, 0.5], 0.8)
    with pytest.raises(ValueError, match="batched"):
        simulate(batched, particles=100, collisions_per_particle=1, replicas=1)
    with pytest.raises(ValueError, match="d must be one of"):
        simulate(Mixture([1.0], [1.0], [1.0], 0.8, d=4), particles=100)


@pytest.mark.skipif(not accel.AVAILABLE, reason="numba not installed")
def test_numpy_and_numba_backends_agree_statistically():
    mix = Mixture([3.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.6)
    kw = dict(particles=4000, collisions_per_particle=40, replicas=4, seed=3, substep=0.02)
    a, b = simulate(mix, **kw, backend="numpy"), simulate(mix, **kw, backend="numba")
    for key in ("gamma", "a2"):
        diff = getattr(a, f"{key}_mean") - getattr(b, f"{key}_mean")
        err = np.hypot(getattr(a, f"{key}_stderr"), getattr(b, f"{key}_stderr"))
        assert np.all(np.abs(diff) < 3 * err), key
    assert abs(a.zeta_mean - b.zeta_mean) < 3 * math.hypot(a.zeta_stderr, b.zeta_stderr)


TINY = dict(particles=600, replicas=2, collisions_per_particle=3, seed=1, backend="numpy",
            substep=0.05)


def test_figure_hooks_return_series_and_points():
    s = time_series(Mixture([10.0, 1.0], [1.0, 1.0], [0.5, 0.5], 0.5),
                    TINY | {"sample_every": 0.25})
    assert s["t_over_t0"].shape == s["ratio"].shape == s["ratio_stderr"].shape
    assert s["ratio"][0] == pytest.approx(1.0) and s["ratio"][-1] > 1.5
    pt = stationary_point(MIX, TINY)
    assert pt["ratio"] > 1.0 and len(pt["gamma"]) == len(pt["a2_stderr"]) == 2


def test_figure_points_cover_the_captions():
    from granmix_sym.figures._scene import load_scene

    pts = {n: scene_points(load_scene(n)) for n in ("fig1", "fig2", "fig3", "fig4", "fig6a",
                                                    "fig6b", "ternary_dilute", "ternary_dense")}
    assert {n: len(p) for n, p in pts.items()} == {
        "fig1": 4, "fig2": 27, "fig3": 27, "fig4": 6, "fig6a": 28, "fig6b": 20,
        "ternary_dilute": 9, "ternary_dense": 9}
    assert all(len({p.key for p in points}) == len(points) for points in pts.values())
    for p in pts["fig6b"]:  # equal species volume fractions x_1 sigma_1^3 = x_2 sigma_2^3
        x, sig = p.mixture.fractions, p.mixture.diameters
        assert x[0] * sig[0] ** 3 == pytest.approx(x[1] * sig[1] ** 3)
    assert [p.coordinates["alpha12"] for p in pts["fig4"]] == [0.5, 0.6, 0.7, 0.8, 0.9, 1.0]


def test_dsmc_points_cache_is_filled_once_and_resumable(tmp_path, monkeypatch):
    import dataclasses

    from granmix_sym.figures import _scene, dsmc_points

    fig4 = dataclasses.replace(_scene.load_scene("fig4"), dsmc=TINY,
                               dsmc_points={"alpha12": np.array([0.5, 0.6])})
    fig1 = dataclasses.replace(_scene.load_scene("fig1"), dsmc=TINY | {"sample_every": 0.25})
    monkeypatch.setattr(_scene, "scene_names", lambda: ["fig4", "fig1"])
    monkeypatch.setattr(_scene, "load_scene", {"fig4": fig4, "fig1": fig1}.get)
    calls = []
    real = dsmc_points.stationary_point

    def counted(mixture, options):
        calls.append(mixture)
        return real(mixture, options)

    monkeypatch.setattr(dsmc_points, "stationary_point", counted)
    quiet = open(os.devnull, "w")
    (path,) = dsmc_points.main(tmp_path, log=quiet)
    assert len(calls) == 2 and path.exists()
    got = dsmc_points.points(tmp_path, fig4)
    assert [p.coordinates["alpha12"] for p, _ in got] == [0.5, 0.6] and got[0][1]["ratio"] > 0
    assert len(dsmc_points.series(tmp_path, fig1)) == 4
    dsmc_points.main(tmp_path, log=quiet)  # everything cached
    assert len(calls) == 2
    data = json.loads(path.read_text())
    del data["points"][got[1][0].key]
    path.write_text(json.dumps(data))
    dsmc_points.main(tmp_path, log=quiet)  # the missing point only
    assert len(calls) == 3
    dsmc_points.update(tmp_path, dataclasses.replace(fig4, dsmc=TINY | {"seed": 2}), "points",
                       log=quiet)  # other options: both recomputed
    assert len(calls) == 5
