"""forceasm — reference reimplementation of four classic works on force-guided assembly.

Modules (numpy/scipy only; none imports Drake):

- :mod:`forceasm.conventions` — twist/wrench orderings, rotation parameterisations,
  Drake and Pinocchio boundary converters (read this first).
- :mod:`forceasm.fixtures` — Schimmels & Peshkin (1992), admittance design for
  deterministic frictionless fixtures.
- :mod:`forceasm.quasistatic` — quasi-static LCP insertion of a workpiece into a
  frictionless fixture under a damper law (extension of Schimmels & Peshkin 1992).
- :mod:`forceasm.friction` — Schimmels & Peshkin (1994), force assembly with friction.
- :mod:`forceasm.kinematics` — Simunovic (1979) App. A rigid-body kinematics in the
  thesis' own semantics (pose vectors, B matrices, incremental Jacobians, compliance centre).
- :mod:`forceasm.bias` — Simunovic (1979), bias estimation from contact and its Cramér–Rao bound.
- :mod:`forceasm.pegs` — quasi-static peg-in-hole mechanics (Simunovic App. B, Pham §6.4).
- :mod:`forceasm.bilateral`, :mod:`forceasm.worktable`, :mod:`forceasm.wrist` — Pham (1979).
- :mod:`forceasm.solvers` — Brown's Newton-like method and Brown–Gearhart deflation
  (Pham's NLNEQ), shared by the work table and bilateral sensing.
- :mod:`forceasm.unimate` — the Unimate 5000 kinematics of Simunovic App. E.

The reproduction machinery (claim ledger, figure registry, report) lives in
:mod:`forceasm.ledger`, :mod:`forceasm.registry` and :mod:`forceasm.report`;
``python -m forceasm --help`` is its command line.
"""

from pathlib import Path

__version__ = "0.1.0"

#: Repository root of a checkout (the package is installed in editable mode from it); for a
#: wheel installed elsewhere, the folder that holds the package.
ROOT = Path(__file__).resolve().parents[1]
#: Where every generated artefact goes: ``build/`` of the checkout, else of the working directory.
BUILD = ROOT / "build" if (ROOT / "pyproject.toml").is_file() else Path.cwd() / "build"
