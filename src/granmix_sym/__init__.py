"""granmix_sym: kinetic theory of polydisperse granular mixtures (runtime; no SymPy)."""

from granmix_sym.mixture import Mixture

__all__ = ["Mixture"]
__version__ = "0.1.0"
