"""The symbolic engine (SymPy only; never imported by the runtime)."""
