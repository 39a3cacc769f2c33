"""Independent numeric reference implementations built on pinocchio (for checks and benchmarks)."""
