"""camforge: design, analyse, optimise and export spring-loaded face cams driving
phase-shifted sliders (the OSCAR capsule robot and kin).

>>> import camforge
>>> spec = camforge.load("examples/oscar-k1.toml")   # or camforge.loads(toml_text)
>>> spec.analyze()["duty"]["asymmetry"]              # doctest: +SKIP
0.8243...

Each method of a :class:`Spec` runs one command of the ``camforge`` command line and returns
its ``--json`` report as a dict (equal to ``json.loads`` of the command's output):
``analyze()``, ``torque(rpm=None, samples=3600, trace=None)``, ``simulate(model="paper",
rpm=None, steps_per_rev=3600, target_sign="slider-velocity", trace=None)``,
``optimize(emit_spec=None)``, ``pareto(limit, points=8)`` (CSV text), and
``design(out, force=False)`` / ``export(out, force=False)``, which write the output
directory and return its summary. The GIL is released while they run.

Errors: :class:`SpecError` (a ``ValueError`` with ``path``, ``line``, ``column``, ``key``
and ``rule``) for a wrong spec, ``ValueError`` for a bad keyword argument,
:class:`InfeasibleError` when no design meets the limits, ``OSError`` when a file cannot be
read or written, ``RuntimeError`` for a failure of camforge itself.
"""

from ._camforge import InfeasibleError, Spec, SpecError, __version__, load, loads

__all__ = ["InfeasibleError", "Spec", "SpecError", "__version__", "load", "loads"]
