"""Foundations with no physics of their own."""
