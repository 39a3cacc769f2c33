"""The nonlinear sizing method: motor torques, gear ratios and carried motor masses under
IPOPT (CasADi), for any arm and task.

Package map:

- :mod:`~isodesign.sizing.nlp.method`: the method's entry (:func:`size_nlp`): warm start from
  the convex optimum, the solve, the proof behind an ``infeasible`` verdict.
- :mod:`~isodesign.sizing.nlp.program`: :class:`NlpSizing`, the NLP over an active set of rows
  with eigenvector cuts, its outer loop and feasibility restoration, and its objective forms.
- :mod:`~isodesign.sizing.nlp.coupled`: :class:`CoupledNlpSizing`, the same NLP over the
  zonotope's faces for a redundant arm or a reduced task.
- :mod:`~isodesign.sizing.nlp.face_rows`: :class:`FaceRows`, each face's coupling, normal,
  load and velocity form in closed form in the drive parameters (no ``A^-1``).
- :mod:`~isodesign.sizing.nlp.proof`: per-joint convex bounds, cell by cell, that prove no
  motor and gear can satisfy a joint.
- :mod:`~isodesign.sizing.nlp.motors`: motor families (rotor inertia and mass as power laws of
  the rated torque), also read by the ``sizing.nlp`` keys of the block.

Nothing is imported here, so validating ``sizing.nlp.motors`` does not import CasADi.
"""
