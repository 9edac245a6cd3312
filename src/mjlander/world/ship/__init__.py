"""The ship."""
