"""Exact selection of catalogue drives (integrated actuators, or motors with gearheads) that
meet isotropic-acceleration requirements at every configuration, with a bill of materials."""
