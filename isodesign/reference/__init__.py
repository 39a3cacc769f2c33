"""Independent reference implementations, for checks and benchmarks only (production code
never imports them).

- :mod:`~isodesign.reference.pinocchio_model`: the robot built as a pinocchio model.
- :mod:`~isodesign.reference.pinocchio_terms`: operational-space terms from pinocchio, one
  configuration at a time.
- :mod:`~isodesign.reference.christoffel`: Christoffel symbols by differentiating the mass
  matrix (the oracle of the closed form).
"""
