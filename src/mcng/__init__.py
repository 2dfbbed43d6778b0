"""mcng: a simulated replication of Villmann & Heinze's magnification-controlled Neural Gas
in a sensorimotor architecture for Khepera robot navigation.

The simulator is also a Gymnasium environment, ``mcng/Khepera-v0``::

    import gymnasium as gym
    import mcng

    env = gym.make("mcng/Khepera-v0")

or, without importing mcng, Gymnasium's ``module:id`` form ``gym.make("mcng:mcng/Khepera-v0")``.

Gymnasium 1.0 removed its plugin discovery (the ``gymnasium.envs`` entry points), so a package
registers its environments when it is imported, as ``ale_py`` and ``minigrid`` do.  Registering
names the environment by a string, so it imports neither the simulator nor numba.
"""

__version__ = "0.1.0"

ENV_ID = "mcng/Khepera-v0"
# A string, so that registering imports neither the simulator nor numba: gymnasium.make does.
ENTRY_POINT = "mcng.world.env:KheperaEnv"


def register_envs() -> None:
    """Register ``mcng/Khepera-v0`` with Gymnasium (again: nothing, and no warning)."""
    import gymnasium

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point=ENTRY_POINT)


register_envs()
