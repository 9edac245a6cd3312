"""The simulation loop and its parts."""
