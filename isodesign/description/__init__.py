"""description layer."""
