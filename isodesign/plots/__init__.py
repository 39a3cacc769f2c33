"""Plots: every figure isodesign draws, and the process that draws a study's during its run.

Package map:

- :mod:`~isodesign.plots.base`: what every figure shares: a figure on its own Agg canvas with
  a fixed layout, PNG writing, the colour of each limiting actuator or set of actuators
  (``joint_colour``, ``limit_colours``) and their legend.
- :mod:`~isodesign.plots.curve_figure`: the a-b, a-e and b-e curves of a configuration
  (``CurveFigure``, ``plot_ab_curves``, ``plot_isotropy_curves``).
- :mod:`~isodesign.plots.map_figure`: a grid study's worst-case maps (``MapFigure``).
- :mod:`~isodesign.plots.distribution_figure`: a random study's distributions
  (``DistributionFigure``).
- :mod:`~isodesign.plots.duty_figure`: one duty cycle on its drives: torque over time, the
  torque-speed plane with the drive's envelope, the winding temperature over repeated cycles.
- :mod:`~isodesign.plots.worst_case`: a grid's worst case over the joints a map does not show.
- :mod:`~isodesign.plots.plans`: what a study's figures need of it, as plain data
  (``PlotPlan``, ``CurvePlan``), built by :mod:`isodesign.study.outputs.plot_plans`.
- :mod:`~isodesign.plots.draw_results`: maps or distributions from a plan and the summaries.
- :mod:`~isodesign.plots.draw_curves`: curve figures from a curve plan.
- :mod:`~isodesign.plots.plot_set`: a study's whole plot set, and the order of its files.
- :mod:`~isodesign.plots.process`: the forked process that draws a study's plots during the
  run (``PlotWorker``, ``prestart``, ``discard``).

Nothing is imported here: the plot process imports the modules it draws with and never the
study schema; ``isodesign run`` imports :mod:`~isodesign.plots.process` before matplotlib.
"""
