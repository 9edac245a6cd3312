"""Gymnasium environments on mjlander's loop, kernels and tasks (``pip install mjlander[rl]``).

Importing this module registers:

  mjlander/ShipLanding-v0   the Table 5 ship landing (scenario ``ship_landing``; any landing
                            scenario by name, path or Scenario)
  mjlander/Hover-v0         the hover of Table 4 (scenario ``hover``; any path scenario)

    import gymnasium, mjlander.envs
    env = gymnasium.make("mjlander/ShipLanding-v0", scenario="ship_landing_ss5",
                         action="thrust_attitude")
    envs = gymnasium.make_vec("mjlander/ShipLanding-v0", num_envs=64,
                              vectorization_mode="vector_entry_point")

Spaces, units and the reward: mjlander.envs.spaces. One environment: MjlanderEnv
(mjlander.envs.single); many on one batch: MjlanderVectorEnv (mjlander.envs.vector).
"""

from __future__ import annotations

import gymnasium

from mjlander.viz.render import choose_backend

choose_backend()   # MUJOCO_GL before mujoco's first import: render_mode "rgb_array" offscreen

from mjlander.envs.single import MjlanderEnv
from mjlander.envs.vector import MjlanderVectorEnv

__all__ = ["MjlanderEnv", "MjlanderVectorEnv"]

for _id, _scenario in (("mjlander/ShipLanding-v0", "ship_landing"), ("mjlander/Hover-v0", "hover")):
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point="mjlander.envs.single:MjlanderEnv",
                           vector_entry_point="mjlander.envs.vector:MjlanderVectorEnv",
                           kwargs={"scenario": _scenario})
