"""The MJCF models, as package data (mjlander.resources.models_dir)."""
