"""The PDF of the derived formulas (``make latex``): generated/latex/granmix.tex through
pdflatex."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


def build_pdf(latex_dir: Path) -> int:
    """Compile latex_dir/granmix.tex with pdflatex in a temporary directory and copy the PDF
    back; returns the exit status (0 with a message when pdflatex is not installed)."""
    pdflatex = shutil.which("pdflatex")
    if pdflatex is None:
        print(
            "pdflatex not found on PATH: the PDF is not built "
            "(Debian/Ubuntu: apt-get install texlive-latex-base)",
            file=sys.stderr,
        )
        return 0
    with tempfile.TemporaryDirectory(prefix="granmix-latex-") as tmp:
        for tex in latex_dir.glob("*.tex"):
            shutil.copy2(tex, tmp)
        for _ in range(2):
            run = subprocess.run(
                [pdflatex, "-interaction=nonstopmode", "-halt-on-error", "granmix.tex"],
                cwd=tmp,
                capture_output=True,
            )
            if run.returncode != 0:
                print(run.stdout.decode(errors="replace")[-4000:], file=sys.stderr)
                print(f"pdflatex failed on {latex_dir / 'granmix.tex'}", file=sys.stderr)
                return 1
        shutil.copy2(Path(tmp) / "granmix.pdf", latex_dir / "granmix.pdf")
    print(f"wrote {latex_dir / 'granmix.pdf'}")
    return 0
