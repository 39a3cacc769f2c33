"""Duty cycles in a study: the ``duty_cycles`` block read, evaluated on every variant, gated
and written out.

Package map:

- ``reading``: the ``duty_cycles`` block as trajectories (generated or logged), and the
  checks of the requirements and sizing keys that name them.
- ``evaluation``: each cycle on each variant (the variant's drives and ratings), and the
  holding torques over the study's configurations.
- ``gate``: the duty verdicts of the requirements gate and their violation lines.
- ``tables``: ``duty_cycle.csv`` and ``trajectories/<cycle>.csv``.
- ``figures``: ``plots/duty_<cycle>_<variant>.png``.
- ``report_section``: the duty-cycle section of ``report.md`` and the duty rows of its
  requirements table.
"""
