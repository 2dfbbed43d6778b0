"""The learners: Neural Gas and its magnification control, correlation dimension, sensorimotor
architecture."""
