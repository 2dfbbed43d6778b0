"""mcng: a simulated replication of Villmann & Heinze's magnification-controlled Neural Gas
in a sensorimotor architecture for Khepera robot navigation."""

__version__ = "0.1.0"
