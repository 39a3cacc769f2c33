"""What a sizing method returns and what is made of it: the solution, the result re-verified
by re-analysis, the tables and the text a designer reads.

Package map:

- :mod:`~isodesign.sizing.outcome.solution`: one solve's outcome, before re-verification.
- :mod:`~isodesign.sizing.outcome.result`: the re-verified :class:`SizingResult` with its
  tables and run.json entries.
- :mod:`~isodesign.sizing.outcome.verify`: independent re-verification of a sized design.
- :mod:`~isodesign.sizing.outcome.bound_checks`: bounds no analysis can use, and bounds above
  any drive made.
- :mod:`~isodesign.sizing.outcome.drivers`: the configuration that drives each joint's bound,
  and whether near-singular ones dominate.
- :mod:`~isodesign.sizing.outcome.comparison`: side-by-side isotropy of designs.
- :mod:`~isodesign.sizing.outcome.shortfall`: what a shortfall message says of its
  configuration: the joint values, and the term (acceleration, speed, gravity) driving it.
- :mod:`~isodesign.sizing.outcome.singular`: which actuator a kinematic singularity
  overloads first.
- :mod:`~isodesign.sizing.outcome.sizing_table`: ``sizing.csv`` and its companions.
- :mod:`~isodesign.sizing.outcome.rated_need`: the rated torque a design needs (holding, the
  cycles' RMS), beside its peak bounds.
- :mod:`~isodesign.sizing.outcome.summary_text`: the text of a sizing for the terminal and
  report.md.
"""
