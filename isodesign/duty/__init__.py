"""duty layer: duty cycles, the joint torques along them and the drive ratings they load.

Names are re-exported lazily, so that reading a cycle does not import CasADi or Ruckig.
"""
