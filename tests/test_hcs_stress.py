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
