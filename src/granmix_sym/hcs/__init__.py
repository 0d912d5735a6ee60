"""Homogeneous cooling state of polydisperse granular mixtures (review Sec. 3)."""

from granmix_sym.hcs.approximation import APPROXIMATIONS, check_approximation
from granmix_sym.hcs.newton import Status
from granmix_sym.hcs.result import HCSResult
from granmix_sym.hcs.solve import hcs

__all__ = ["APPROXIMATIONS", "HCSResult", "Status", "check_approximation", "hcs"]
