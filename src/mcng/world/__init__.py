"""The simulated world: arena, Khepera robot (pymunk), omnidirectional camera (OpenCV), reward,
Gymnasium environment, random-walk collection."""
