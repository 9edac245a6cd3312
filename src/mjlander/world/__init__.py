"""What the aircraft flies in."""
