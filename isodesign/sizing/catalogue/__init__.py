"""The catalogue sizing method: exact selection of catalogue drives (integrated actuators, or
motors with gearheads) that meet isotropic-acceleration requirements at every configuration,
hold the payload and carry duty cycles within every rating, with a bill of materials.

Package map:

- :mod:`~isodesign.sizing.catalogue.selection`: the method's entry (:func:`size_catalogue`)
  and its objective forms.
- :mod:`~isodesign.sizing.catalogue.catalogue_keys`: the catalogue keys of the ``sizing:``
  block and loading the catalogue they name.
- :mod:`~isodesign.sizing.catalogue.parts`: catalogue files read into parts.
- :mod:`~isodesign.sizing.catalogue.ratings`: which rating each requirement is met with, over
  its service factor.
- :mod:`~isodesign.sizing.catalogue.joint_requirements`: one joint's requirement as an exact
  function of its drive and the drives beyond it.
- :mod:`~isodesign.sizing.catalogue.cycle_rows`: one joint's torque along each duty cycle,
  exact and affine in the same parameters.
- :mod:`~isodesign.sizing.catalogue.feasibility`: exact feasibility of a joint's parts.
- :mod:`~isodesign.sizing.catalogue.search`: the exact branch and bound, tip to base.
- :mod:`~isodesign.sizing.catalogue.coupled_selection`: the method when faces couple joints
  (a redundant arm, a reduced task).
- :mod:`~isodesign.sizing.catalogue.coupled_rows`: the faces as functions of the drives, exact
  checks of combinations and proven refutations of boxes of drives.
- :mod:`~isodesign.sizing.catalogue.coupled_search`: the exact branch and bound over boxes of
  drives, base to tip.
- :mod:`~isodesign.sizing.catalogue.selected`: a selection's result: run.json entries, the
  selected robot re-analysed, the bill of materials.
- :mod:`~isodesign.sizing.catalogue.bom`: the bill of materials, every check with its margin.
- :mod:`~isodesign.sizing.catalogue.duty_checks`: the duty-cycle columns of the BOM.
- :mod:`~isodesign.sizing.catalogue.diagnosis`: why a catalogue is infeasible.
"""
