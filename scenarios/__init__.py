"""The shipped scenarios, as package data (mjlander.resources.scenarios_dir)."""
