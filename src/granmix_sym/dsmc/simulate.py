"""Run loop of the homogeneous single-cell DSMC (review Sec. 4.1): time axes, replicas,
checkpoint and resume.

Time scheme (scaled form). Velocities are stored in units that keep the total temperature at
T = 1: they are rescaled to T = 1 at every sample (every ``sample_every`` collisions per
particle), and the factor is carried in Lambda(t), physical velocity = Lambda x stored velocity.
Since the hard-sphere collision rate is proportional to |g|, a stored-time step dtau is the
physical step dt = dtau / Lambda, so the physical time t (and t/t0, t0 = l_11/v_th,1(0)) is
accumulated exactly, and T(t) = Lambda^2 T_stored. The sub-step dtau is chosen at every sample
so that the expected number of collisions per particle per sub-step is ``substep``
(Maxwellian collision frequencies at the current T_i); with T fixed this makes the sub-step a
fixed fraction of the mean free time, as the review's Delta t = 3e-3 l_11/v_th,1(t) does, without
the underflow of T(t) and with omega_max staying meaningful throughout.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from granmix_sym.dsmc import accel
from granmix_sym.dsmc.collide import SUPPORTED_DIMS, PairTypes, substep, unit_ball_volume
from granmix_sym.dsmc.observables import flow_velocity, species_moments
from granmix_sym.dsmc.result import DsmcResult
from granmix_sym.dsmc.storage import atomic_savez, from_json_array, load_npz, to_json_array
from granmix_sym.mixture import Mixture

MAX_CANDIDATE_FRACTION = 0.5  # at most this fraction of a species is a candidate per sub-step
OMEGA_MAX_START = 5.0  # initial omega_max: 5 x rms relative-velocity component (then updated)
CHECKPOINT_VERSION = 1
BACKENDS = ("auto", "numpy", "numba")


def species_counts(fractions: np.ndarray, particles: int) -> np.ndarray:
    """N_i = x_i N rounded by largest remainders so that sum_i N_i = N."""
    exact = np.asarray(fractions, dtype=float) * particles
    counts = np.floor(exact).astype(np.int64)
    order = np.argsort(-(exact - counts), kind="stable")
    counts[order[: particles - counts.sum()]] += 1
    return counts


def _check_int(name: str, value, low: int) -> int:
    if isinstance(value, bool) or not float(value).is_integer() or int(value) < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def _check_positive(name: str, value, high: float = math.inf) -> float:
    v = float(value)
    if not (math.isfinite(v) and 0.0 < v <= high):
        bound = "inf)" if high == math.inf else f"{high:g}]"
        raise ValueError(f"{name} must lie in (0, {bound}, got {value!r}")
    return v


@dataclass(frozen=True)
class _Setup:
    """Run constants shared by all replicas."""

    mixture: Mixture
    counts: np.ndarray
    offsets: np.ndarray
    types: PairTypes
    temps0: np.ndarray
    targets: np.ndarray
    substep: float
    t0: float
    nu_factor: float
    backend: str

    @property
    def n(self) -> int:
        return int(self.counts.sum())


def _resolve_backend(backend: str) -> str:
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
    if backend == "auto":
        return "numba" if accel.AVAILABLE else "numpy"
    if backend == "numba" and not accel.AVAILABLE:
        raise ValueError("backend='numba' needs the optional dependency numba (pip install numba)")
    return backend


def _make_setup(mixture, particles, collisions_per_particle, T0, substep_, sample_every,
                backend) -> _Setup:
    if mixture.batch_shape != ():
        raise ValueError(
            "the DSMC takes a single mixture, got a batched one "
            f"(batch_shape {mixture.batch_shape})"
        )
    d, s = mixture.d, mixture.s
    if d not in SUPPORTED_DIMS:
        raise ValueError(f"d must be one of {SUPPORTED_DIMS} for the DSMC, got {d}")
    particles = _check_int("particles", particles, 2 * s)
    cpp = _check_positive("collisions_per_particle", collisions_per_particle)
    substep_ = _check_positive("substep", substep_, 0.5)
    sample_every = _check_positive("sample_every", sample_every)
    counts = species_counts(mixture.fractions, particles)
    if counts.min() < 2:
        i = int(np.argmin(counts))
        raise ValueError(
            f"particles: species {i + 1} gets {counts[i]} particles (x_{i + 1} N); every species "
            "needs >= 2 (allowed range: particles >= 2 / min_i x_i)"
        )
    temps0 = np.ones(s) if T0 is None else np.asarray(T0, dtype=float)
    if temps0.shape != (s,) or not np.all(np.isfinite(temps0)) or np.any(temps0 <= 0):
        raise ValueError(f"T0 must hold {s} finite values > 0 (one per species), got {T0!r}")
    x = counts / particles
    temps0 = temps0 / np.dot(x, temps0)  # T(0) = 1
    k = max(1, round(cpp / sample_every))
    ball = unit_ball_volume(d - 1)
    l11 = 1.0 / (math.sqrt(2.0) * ball * x[0] * mixture.chi[0, 0] * mixture.diameters[0] ** (d - 1))
    return _Setup(
        mixture=mixture,
        counts=counts,
        offsets=np.concatenate(([0], np.cumsum(counts)[:-1])),
        types=PairTypes.build(mixture, counts),
        temps0=temps0,
        targets=cpp * np.arange(k + 1) / k,
        substep=substep_,
        t0=l11 / math.sqrt(2.0 * temps0[0] / mixture.masses[0]),
        nu_factor=float(mixture.sigma_bar ** (d - 1) * math.sqrt(2.0 / mixture.m_bar)),
        backend=_resolve_backend(backend),
    )


def _config(setup: _Setup, replicas: int, seed: int) -> dict:
    m = setup.mixture
    return {
        "version": CHECKPOINT_VERSION,
        "masses": m.masses.tolist(),
        "diameters": m.diameters.tolist(),
        "fractions": m.fractions.tolist(),
        "alpha": m.alpha.tolist(),
        "phi": float(m.phi),
        "d": m.d,
        "particles": setup.n,
        "collisions_per_particle": float(setup.targets[-1]),
        "samples": int(setup.targets.size),
        "replicas": replicas,
        "seed": seed,
        "T0": setup.temps0.tolist(),
        "substep": setup.substep,
        "backend": setup.backend,
    }


class _Replica:
    """One independent DSMC cell: velocities, majorants, RNG, clocks and its time series."""

    def __init__(self, setup: _Setup, rng: np.random.Generator, state: dict | None = None):
        self.setup = setup
        self.rng = rng
        ns, s = setup.targets.size, setup.counts.size
        m = setup.mixture.masses
        numba_backend = setup.backend == "numba"
        self.mark = np.full(setup.n, 0 if numba_backend else np.iinfo(np.int64).max, np.int64)
        self.xoshiro = None
        if state is not None:
            self._restore(state)
            return
        self.cpp, self.t, self.logt = np.zeros(ns), np.zeros(ns), np.zeros(ns)
        self.gamma, self.a2, self.zeta = np.zeros((ns, s)), np.zeros((ns, s)), np.zeros(ns - 1)
        d = setup.mixture.d
        self.u = rng.standard_normal((setup.n, d))
        for i in range(s):
            blk = self.u[setup.offsets[i]:setup.offsets[i] + setup.counts[i]]
            blk -= blk.mean(axis=0)
            blk *= np.sqrt(setup.temps0[i] * d * setup.counts[i] / (m[i] * np.sum(blk * blk)))
        t = setup.types
        spread = np.sqrt(setup.temps0[t.i] / m[t.i] + setup.temps0[t.j] / m[t.j])
        self.omega_max = OMEGA_MAX_START * t.weight * spread
        self.carry = np.zeros(t.i.size)
        self.collisions = 0
        self.k = 0
        self.time = 0.0
        self.log_lambda = 0.0
        if numba_backend:
            self.xoshiro = accel.seed_state(rng)
        self._record(0, *species_moments(self.u, setup.offsets, setup.counts, m), zeta=None)

    # --- state -----------------------------------------------------------------------------
    _ARRAYS = ("cpp", "t", "logt", "gamma", "a2", "zeta", "u", "omega_max", "carry")
    _SCALARS = ("collisions", "k", "time", "log_lambda", "dtau")

    def state(self) -> dict:
        out = {name: getattr(self, name) for name in self._ARRAYS}
        out["scalars"] = to_json_array({name: getattr(self, name) for name in self._SCALARS})
        out["rng"] = to_json_array(self.rng.bit_generator.state)
        if self.xoshiro is not None:
            out["xoshiro"] = self.xoshiro
        return out

    def _restore(self, state: dict) -> None:
        for name in self._ARRAYS:
            setattr(self, name, np.array(state[name]))
        for name, value in from_json_array(state["scalars"]).items():
            setattr(self, name, value)
        self.rng.bit_generator.state = from_json_array(state["rng"])
        if "xoshiro" in state:
            self.xoshiro = np.array(state["xoshiro"])

    @property
    def done(self) -> bool:
        return self.k == self.setup.targets.size - 1

    # --- dynamics ----------------------------------------------------------------------------
    def _record(self, k: int, temps: np.ndarray, a2: np.ndarray, zeta: float | None) -> None:
        """Sample k from the moments T_i, a2_i; then rescale to T = 1 and set the sub-step."""
        st = self.setup
        temp = float(np.dot(st.counts, temps) / st.n)
        self.cpp[k] = 2.0 * self.collisions / st.n
        self.t[k] = self.time / st.t0
        self.logt[k] = math.log(temp) + 2.0 * self.log_lambda
        self.gamma[k], self.a2[k] = temps / temp, a2
        if zeta is not None:
            self.zeta[k - 1] = zeta
        self.u -= flow_velocity(self.u, st.counts, st.mixture.masses)
        self.u *= 1.0 / math.sqrt(temp)
        self.log_lambda += 0.5 * math.log(temp)
        self.dtau = self._substep_length(temps / temp)

    def _substep_length(self, temps: np.ndarray) -> float:
        """dtau giving `substep` expected collisions per particle (Maxwellian rates at T_i),
        capped so that no species has more than MAX_CANDIDATE_FRACTION of its particles drawn."""
        st, t = self.setup, self.setup.types
        d = st.mixture.d
        m = st.mixture.masses
        mean_g = math.sqrt(2.0) * math.gamma((d + 1) / 2) / math.gamma(d / 2)
        mean_g *= np.sqrt(temps[t.i] / m[t.i] + temps[t.j] / m[t.j])
        freq = 2.0 * np.sum(t.rate * t.weight * mean_g) / st.n
        dtau = st.substep / freq
        per_species = np.zeros(st.counts.size)
        np.add.at(per_species, t.i, t.rate * self.omega_max)
        np.add.at(per_species, t.j, t.rate * self.omega_max)
        return min(dtau, MAX_CANDIDATE_FRACTION * float(np.min(st.counts / per_species)))

    def advance(self) -> None:
        """Collide until the next sample target (collisions per particle), then sample."""
        st = self.setup
        target = st.targets[self.k + 1] * st.n / 2.0
        lam = math.exp(self.log_lambda)
        if self.xoshiro is not None:
            t = st.types
            self.collisions, elapsed, nu_dt = accel.advance(
                self.u, st.offsets, st.counts, t.i, t.j, t.weight, t.rate, t.alpha, t.mu_ij,
                t.m_red, self.omega_max, self.carry, self.dtau, target, self.collisions,
                self.mark, self.xoshiro, st.nu_factor, lam)
        else:
            elapsed, nu_dt = self._advance_numpy(target, lam)
        self.time += elapsed
        temps, a2 = species_moments(self.u, st.offsets, st.counts, st.mixture.masses)
        t_end = float(np.dot(st.counts, temps) / st.n)
        self.k += 1
        self._record(self.k, temps, a2, zeta=-math.log(t_end) / nu_dt)


    def _advance_numpy(self, target: float, lam: float) -> tuple[float, float]:
        st = self.setup
        temp, nu_dt, elapsed = 1.0, 0.0, 0.0
        scale = 2.0 / (st.n * st.mixture.d)
        while self.collisions < target:
            nc, de = substep(self.u, st.offsets, st.counts, st.types, self.omega_max,
                             self.carry, self.dtau, self.rng, self.mark)
            self.collisions += nc
            new = temp + scale * de
            nu_dt += self.dtau * st.nu_factor * 0.5 * (math.sqrt(temp) + math.sqrt(max(new, 0.0)))
            temp = new
            elapsed += self.dtau / lam
        return elapsed, nu_dt


class _StopFlag:
    """SIGINT/SIGTERM -> checkpoint at the next sample, then KeyboardInterrupt (main thread)."""

    def __init__(self, active: bool):
        self.requested = False
        self._old: dict = {}
        self.active = active and threading.current_thread() is threading.main_thread()

    def _handler(self, signum, frame):
        if self.requested:  # second signal: stop now
            raise KeyboardInterrupt
        self.requested = True

    def __enter__(self):
        if self.active:
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.signal(sig, self._handler)
        return self

    def __exit__(self, *exc):
        for sig, old in self._old.items():
            signal.signal(sig, old)


def _write_checkpoint(path: Path, config: dict, finished: list[dict], current: _Replica) -> None:
    arrays = {"config": to_json_array(config), "finished": np.asarray(len(finished))}
    for r, rep in enumerate(finished):
        arrays.update({f"r{r}_{k}": v for k, v in rep.items()})
    arrays.update({f"cur_{k}": v for k, v in current.state().items()})
    atomic_savez(path, arrays)


def _read_checkpoint(path: Path, config: dict) -> tuple[list[dict], dict | None]:
    data = load_npz(path)
    saved = from_json_array(data["config"])
    diff = sorted(k for k in set(saved) | set(config) if saved.get(k) != config.get(k))
    if diff:
        raise ValueError(f"checkpoint {path} belongs to a different run ({', '.join(diff)} differ)")
    finished = [
        {k[len(f"r{r}_"):]: v for k, v in data.items() if k.startswith(f"r{r}_")}
        for r in range(int(data["finished"]))
    ]
    current = {k[4:]: v for k, v in data.items() if k.startswith("cur_")}
    return finished, current or None


_SERIES_KEYS = ("cpp", "t", "logt", "gamma", "a2", "zeta")


def simulate(
    mixture: Mixture,
    particles: int = 100000,
    collisions_per_particle: float = 200,
    replicas: int = 5,
    seed: int = 1,
    T0=None,
    *,
    substep: float = 0.003,
    sample_every: float = 0.5,
    checkpoint: str | Path | None = None,
    resume: bool = False,
    checkpoint_interval: float = 30.0,
    progress: Callable[[float], None] | None = None,
    backend: str = "auto",
) -> DsmcResult:
    """Homogeneous DSMC of the Enskog-Boltzmann equation (3.1) for a mixture (review Sec. 4.1).

    mixture: a non-batched Mixture, d = 2 or 3; phi > 0 puts chi_ij (Eq. 3.25 / 7.25) into the
    collision frequencies (Enskog), phi = 0 is the Boltzmann limit. Each of ``replicas``
    independent cells holds ``particles`` particles (N_i = x_i N by largest remainders), starts
    from Maxwellians at temperatures proportional to T0 (default equal) and runs for
    ``collisions_per_particle`` (2 x collisions / N). ``substep`` is the expected number of
    collisions per particle per sub-step (disjoint pairs within a sub-step; see docs/dsmc.md for
    its measured bias), ``sample_every`` the sampling and rescaling interval in collisions per
    particle. With ``checkpoint`` the state is saved there atomically every
    ``checkpoint_interval`` seconds and on SIGINT/SIGTERM (or a KeyboardInterrupt raised by
    ``progress``), after which KeyboardInterrupt propagates; ``resume=True`` continues from that
    file and ends with the same numbers as an uninterrupted run. ``progress(fraction)`` is called
    after every sample. Same seed, same numbers.
    """
    setup = _make_setup(mixture, particles, collisions_per_particle, T0, substep, sample_every,
                        backend)
    replicas = _check_int("replicas", replicas, 1)
    seed = _check_int("seed", seed, 0)
    config = _config(setup, replicas, seed)
    ckpt = Path(checkpoint) if checkpoint is not None else None
    finished: list[dict] = []
    current = None
    if resume and ckpt is not None and ckpt.exists():
        finished, current = _read_checkpoint(ckpt, config)
    children = np.random.SeedSequence(seed).spawn(replicas)
    steps = setup.targets.size - 1
    start = time.perf_counter()
    last_save = start
    with _StopFlag(ckpt is not None) as stop:
        for r in range(len(finished), replicas):
            rng = np.random.Generator(np.random.PCG64(children[r]))
            rep = _Replica(setup, rng, current)
            current = None
            while not rep.done:
                rep.advance()
                try:
                    if progress is not None:
                        progress((r * steps + rep.k) / (replicas * steps))
                    if stop.requested:
                        raise KeyboardInterrupt
                except KeyboardInterrupt:
                    if ckpt is not None:
                        _write_checkpoint(ckpt, config, finished, rep)
                    raise
                now = time.perf_counter()
                if ckpt is not None and now - last_save > checkpoint_interval and not rep.done:
                    _write_checkpoint(ckpt, config, finished, rep)
                    last_save = now
            finished.append({k: getattr(rep, k) for k in _SERIES_KEYS} | {
                "collisions": np.asarray(rep.collisions)})
    if ckpt is not None and ckpt.exists():
        ckpt.unlink()  # the run is complete: a checkpoint now exists only for unfinished runs
    series = {k: np.stack([f[k] for f in finished]) for k in _SERIES_KEYS}
    return DsmcResult(
        config=config,
        counts=setup.counts,
        collisions=int(sum(int(f["collisions"]) for f in finished)),
        wall_time_s=time.perf_counter() - start,
        collisions_per_particle=series["cpp"],
        t_over_t0=series["t"],
        log_temperature=series["logt"],
        gamma=series["gamma"],
        a2=series["a2"],
        zeta=series["zeta"],
    )
