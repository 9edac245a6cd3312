"""The tuner's committed gains, as package data (mjlander.resources.gains_dir)."""
