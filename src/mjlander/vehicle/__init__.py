"""The aircraft."""
