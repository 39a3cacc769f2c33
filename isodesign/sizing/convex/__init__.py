"""The convex sizing method: fixed rotor inertias and gear ratios, so every requirement is
linear in the symmetric torque bounds and the sizing is an LP (cvxpy + Clarabel).

Package map:

- :mod:`~isodesign.sizing.convex.method`: the method's entry (:func:`size_convex`) and its
  objective forms ``min_cost`` and ``max_scale``.
- :mod:`~isodesign.sizing.convex.linear_sizing`: :class:`LinearSizing`, the contract every
  convex sizing keeps (``min_cost``, ``max_scale``, ``diagnose``) and what their LPs share;
  :class:`ClosedForm`, the capability only the per-joint sizing has.
- :mod:`~isodesign.sizing.convex.per_joint`: :class:`ConvexSizing`, the LPs when each
  requirement row involves one joint (candidate rows, closed form, diagnosis).
- :mod:`~isodesign.sizing.convex.facets`: :class:`FacetSizing`, the LPs when faces couple
  joints (a redundant arm, or a task with fewer components).
- :mod:`~isodesign.sizing.convex.closed_form`: the least bounds and infeasibility proofs known
  without a solver.
- :mod:`~isodesign.sizing.convex.clarabel`: Clarabel's settings, a timed solve, a solved
  problem's solution.

Nothing is imported here, so importing a submodule does not import cvxpy unless it needs it.
"""
