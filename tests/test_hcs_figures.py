"""The HCS theory figures (granmix_sym.figures.hcs_*): their data and PNGs, DSMC overlay."""

from __future__ import annotations

import json

import numpy as np
import pytest

from granmix_sym.dsmc.figdata import figure_points
from granmix_sym.figures import dsmc_points, hcs_fig2, hcs_fig3, hcs_fig4, hcs_fig6, hcs_ternary
from granmix_sym.figures import modules as figure_modules
from granmix_sym.figures.__main__ import main as figures_main
from granmix_sym.hcs import hcs


def test_figure_data_are_converged_and_physical():
    alpha = np.array([0.2, 0.6, 1.0])
    for ratio, curves in hcs_fig2.data(alpha).items():
        assert all(curves[f"converged_{a}"].all() for a in hcs_fig2.APPROXIMATIONS)
        assert np.all(curves["a2_sonine-3.24"][-1] == 0.0)  # alpha = 1
        heavy = 0 if ratio > 1 else 1  # the heavier species has the larger a2 (Sec. 4.2)
        assert np.all(curves["a2_sonine-3.24"][0, heavy] > curves["a2_sonine-3.24"][0, 1 - heavy])
    fig3 = hcs_fig3.data(alpha)
    assert fig3[5.0]["ratio"][0] > fig3[3.0]["ratio"][0] > 1 > fig3[0.5]["ratio"][0]
    np.testing.assert_allclose([c["ratio"][-1] for c in fig3.values()], 1.0, rtol=0, atol=1e-15)
    fig4 = hcs_fig4.data()
    assert all(c["converged"].all() for c in fig4.values())
    assert np.all(fig4["maxwellian"]["ratio"] > 1)  # species 1 (alpha_11 = 0.9) is hotter
    for name in hcs_ternary.FIGURES:
        curves = hcs_ternary.data(name, alpha)["maxwellian"]
        mix = hcs_ternary.mixture(name, alpha)
        np.testing.assert_allclose(np.sum(mix.fractions * curves["gamma"], axis=-1), 1.0)
        assert np.all(curves["gamma"][:2, 0] > 1) and np.all(curves["gamma"][:2, 1] < 1)
    fig6 = hcs_fig6.data()
    for alpha_ in hcs_fig6.ALPHAS:  # chi_ij all equal in panel (a): no phi dependence
        np.testing.assert_allclose(fig6["mass"][alpha_, 0.1]["ratio"],
                                   fig6["mass"][alpha_, 0.2]["ratio"], rtol=1e-13)


@pytest.fixture(scope="module")
def fake_cache() -> str:
    """dsmc_points cache text with the theory values at every DSMC point of figdata."""
    pts = {}
    for p in figure_points():
        r = hcs(p.mixture(), "maxwellian")
        pts[p.key] = p.to_dict() | {
            "gamma": r.gamma.tolist(), "gamma_stderr": [0.01] * len(p.masses),
            "a2": [0.01] * len(p.masses), "a2_stderr": [0.002] * len(p.masses),
            "ratio": float(r.temperature_ratio(0, 1)), "ratio_stderr": 0.01}
    return json.dumps({"points": pts})


@pytest.mark.parametrize("module, names", [
    (hcs_fig2, ["fig2"]), (hcs_fig3, ["fig3"]), (hcs_fig4, ["fig4"]),
    (hcs_ternary, ["ternary_dilute", "ternary_dense"]), (hcs_fig6, ["fig6"]),
])
def test_pngs_with_and_without_dsmc_symbols(tmp_path, fake_cache, module, names):
    plain = module.main(tmp_path)
    assert [p.name for p in plain] == [f"{n}.png" for n in names]
    sizes = [p.stat().st_size for p in plain]
    dsmc_points.cache_path(tmp_path).write_text(fake_cache)
    overlaid = module.main(tmp_path)
    for path, size in zip(overlaid, sizes, strict=True):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert path.stat().st_size != size  # the symbols changed the picture


def test_runner_lists_modules_and_rejects_unknown_names(tmp_path):
    names = figure_modules()
    assert {"hcs_fig2", "hcs_fig3", "hcs_fig4", "hcs_fig6", "hcs_ternary"} <= set(names)
    assert names[0] == "dsmc_points"
    assert figures_main(["--outdir", str(tmp_path), "hcs_fig3"]) == 0
    assert (tmp_path / "fig3.png").exists()
    with pytest.raises(SystemExit) as exc:
        figures_main(["--outdir", str(tmp_path), "nonexistent"])
    assert exc.value.code == 2
