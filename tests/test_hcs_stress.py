"""Numerical stability of granmix_sym.hcs: float64 against a 50-digit solution (issue 3).

The grid (tests/hcs_reference.py) covers alpha in {0, 1e-12, 0.1, ..., 0.99, 1 - 1e-9,
1 - 1e-15, 1}, mass ratios 1e-6 ... 1e6, diameter ratios 1e-3 ... 1e3, x_1 from 1e-12 to
1 - 1e-12, phi up to 0.45 (d = 3) and 0.6 (d = 2), d = 2, 3, 4, 5 and s up to 10; `make bench`
runs all of it, this module a subset (CI budget). Asserted: the accuracy docs/hcs.md claims for
the whole grid (gamma within 1.4e-13 relative wherever the solver converged, gamma - 1 within
7.5e-15 relative for alpha >= 1 - 1e-9, a2 within 2e-12 normwise), with a small margin; the
Maxwellian and Eq. 3.24 solvers converge everywhere on the grid.
"""

from __future__ import annotations

import hcs_reference as ref
import numpy as np
import pytest

from granmix_sym import Mixture, hcs


@pytest.fixture(scope="module")
def reference():
    return ref.Reference()


GAMMA_TOL, GAMMA_MINUS_ONE_TOL, A2_TOL = 2e-13, 1e-14, 3e-12
"""docs/hcs.md: 1.4e-13, 7.5e-15 and 2e-12 on the whole grid (bench/REPORT.md)."""


def _check(rows, approximation):
    assert rows
    assert max(e["gamma"] for _, e in rows) < GAMMA_TOL
    near_elastic = [e["gamma-1"] for c, e in rows if c.alpha >= ref.NEAR_ELASTIC]
    assert near_elastic, "the subset has no near-elastic case"
    assert max(near_elastic) < GAMMA_MINUS_ONE_TOL
    a2 = max(e["a2"] for _, e in rows)
    assert a2 == 0.0 if approximation == "maxwellian" else a2 < A2_TOL


SUBSETS = {
    "maxwellian": [ref.binary_cases(d) for d in (3, 2, 4, 5)]
    + [ref.multicomponent_cases(3, 6), ref.multicomponent_cases(5, 4),
       ref.multicomponent_cases(10, 2), ref.multicomponent_cases(4, 3, d=2)],
    "sonine-3.24": [ref.binary_cases(3)[::3], ref.binary_cases(2)[1::5],
                    ref.binary_cases(4)[2::9], ref.multicomponent_cases(3, 4),
                    ref.multicomponent_cases(5, 2)],
}


@pytest.mark.slow
@pytest.mark.parametrize("approximation", SUBSETS)
def test_float64_matches_50_digits(reference, approximation):
    cases = [c for subset in SUBSETS[approximation] for c in subset]
    rows, failures = ref.run_cases(reference, cases, approximation)
    assert not failures
    _check(rows, approximation)


@pytest.mark.slow
def test_sonine_3_21_matches_50_digits_where_it_has_a_solution(reference):
    """Eq. 3.21 has no HCS solution for a heavy, dilute species (x = 1e-12, m1/m2 >= 1e3) deep
    in the divergent region (Maxwellian T_1/T_2 > 1e7): its a2 grows without bound with its
    temperature (Eq. 3.24 stays bounded). Those cases are flagged; everywhere else the solution
    is accurate."""
    cases = ref.binary_cases(3)[::4] + ref.binary_cases(2)[2::9]
    rows, failures = ref.run_cases(reference, cases, "sonine-3.21")
    assert failures
    for case, _ in failures:
        assert case.masses[0] >= 1e3 and case.fractions[0] == 1e-12
        maxwellian = hcs(Mixture(case.masses, case.diameters, case.fractions, case.alpha,
                                 case.phi, case.d), "maxwellian")
        assert maxwellian.temperature_ratio(0, 1) > 1e7
    _check(rows, "sonine-3.21")


RESCUED = [
    (("maxwellian",), 3, [1.0743624104274496, 768.5590691982899, 37.53409824740697],
     [1.6428028820255793, 0.0755852167953171, 0.04850702373730152], [0.290392288205052,
     0.08252468860763919, 0.6270830231873088], 0.9, 0.2491644829623152),
    (("maxwellian", "sonine-3.24"), 3, [351.9092727472134, 0.00213005105532993,
     0.046133553094778436], [0.8903424540228659, 10.468027382521713, 0.05319047605892837],
     [2.492424698754112e-07, 0.287256509963809, 0.7127432407937212], [0.18602813155656683,
     0.9664180870692578, 0.9694561295474271, 0.3011407319306014, 0.793458706635278,
     0.358136182922579], 0.08099955573964787),
    (("maxwellian",), 2, [238.52481798587482, 0.24285464250557448, 0.008859756665692596,
     1.6274226746616725], [0.03800631112005172, 1.647192560452123, 11.488732879721837,
     0.35163871270510344], [0.14869657378603074, 0.4887621241036716, 0.26037505330644056,
     0.10216624880385707], [0.2946838751020099, 0.9684979723715488, 0.7958228650105649,
     0.25245484469532165, 0.4605170028506035, 0.7624136053820654, 0.22341149651053294,
     0.9213209667943637, 0.7428132312071625, 0.19611304365895388], 0.022485317611710288),
    (("maxwellian", "sonine-3.24"), 3, [0.3702824513536223, 369.00050672682994,
     21.31408244978824, 0.302082785542191], [2.6437247065202967, 0.09669376951716424,
     0.045059023765952035, 0.03386091158046635], [0.07024394483742541, 0.35455146209367566,
     0.409937481448166, 0.165267111620733], [0.012216807618460668, 0.7801185948609848,
     0.783320966720524, 0.6009652062822813, 0.915399330578875, 0.9813494591436713,
     0.9435407642926277, 0.8907318682798016, 0.6175383630909946, 0.07219161967038612],
     0.008311467760975794),
    (("sonine-3.21",), 3, [15.744489033444811, 97.3417297576197, 0.055987291648714084],
     [0.04020914733069122, 2.9361115296170475, 6.07523480011969], [0.020803452900597555,
     0.30095785915722995, 0.6782386879421726], 0.11583667704432365, 0.3864078980972462),
    (("sonine-3.21",), 2, [421.2197602871552, 0.02249622606626127, 0.00858874914745378,
     0.008190607499159635], [17.80410735372608, 0.08197309875244557, 8.094040723073382,
     3.99353174390863], [0.00032336985928476276, 0.042470186640561215, 0.5028527125433037,
     0.45435373095685033], [0.3070207992564472, 0.034485708377870905, 0.5000553887762492,
     0.2461824323122157, 0.002080822880603961, 0.9463076596056752, 0.40835908499637885,
     0.11591371653680071, 0.353359261745828, 0.44831463732039534], 0.29060257496417297),
    (("sonine-3.21",), 3, [0.9096178469362787, 960.9365935089197], [7.780061625516844,
     0.09152177137191557], [0.9914685316953245, 0.008531468304675514], [0.21274410814788347,
     0.2312440848090892, 0.9452713894769861], 0.004726403529604867),
    (("sonine-3.21",), 3, [603.7528471166352, 0.0014483218030023795, 0.01400643352703625,
     8.054681143173045], [17.43630867098577, 0.09291881312933242, 1.6912326358994694,
     0.11592274783965106], [0.1948000619775457, 0.1633936166221376, 0.4938850405786025,
     0.14792128082171407], [0.3609571672536426, 0.8859983948438438, 0.5323904947204808,
     0.9484943152328366, 0.3963022312600051, 0.8949477988312243, 0.9214233935951335,
     0.3723409748844536, 0.20293470515906498, 0.7642745871064994], 0.07717260108673206),
    (("sonine-3.24",), 2, [596.6534025293764, 1.890261067527031, 0.08074335963520214,
     0.001968560663372179], [0.13742612138097945, 0.09123727119393105, 0.5540011462501656,
     1.2406482177313105], [0.19949913680469591, 0.1758693160367441, 0.3571611965874298,
     0.2674703505711302], 0.9152409973272901, 0.5127665108282777),
]
"""Mixtures of the documented domain that the backends' Newton iteration alone leaves
unconverged (NO_PROGRESS; issue 14's ternary first, the others from the random search of
tests/test_hcs_globalise.py), solved by the rescue of hcs/globalise.py: (approximations, d,
masses, diameters, fractions, alpha (one value, or the upper triangle row by row), phi)."""


def _alpha_matrix(alpha, s: int) -> np.ndarray:
    if isinstance(alpha, float):
        return np.full((s, s), alpha)
    out = np.zeros((s, s))
    out[np.triu_indices(s)] = alpha
    return out + np.triu(out, 1).T


@pytest.mark.parametrize(("approximation", "case"),
                         [(a, c[1:]) for c in RESCUED for a in c[0]],
                         ids=lambda v: v if isinstance(v, str) else f"s{len(v[1])}-d{v[0]}")
def test_mixtures_the_newton_iteration_alone_misses(reference, approximation, case):
    """Converged, alone and in a batch (bit for bit the same), to the 50-digit solution with
    the accuracy of the stress grid."""
    d, masses, diameters, fractions, alpha, phi = case
    a = _alpha_matrix(alpha, len(masses))
    alone = hcs(Mixture(masses, diameters, fractions, a, phi, d), approximation)
    assert alone.converged, alone.reason
    batch = hcs(Mixture([masses, [1.0] * len(masses), masses], diameters, fractions,
                        a, phi, d), approximation)
    assert batch.converged.all()
    for k in (0, 2):
        assert batch.gamma[k].tolist() == alone.gamma.tolist()
    solution = reference.solve(masses, diameters, fractions, a.tolist(), phi, d,
                               approximation, alone.gamma.tolist())
    assert solution.residual < 1e-40
    errors = ref.errors(alone, solution)
    assert errors["gamma"] < GAMMA_TOL and errors["a2"] < A2_TOL, errors
