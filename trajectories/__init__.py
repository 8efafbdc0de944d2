"""The trajectories stage: smooth jaw motions for a plan, their Drake simulation from every start
(final state and slip judged), and meshcat recordings for offline review."""
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.run_plan import simulate_plan, PlanSimulation
from squeezeroll.trajectories.recording import record_html

__all__ = ["TrajectoryConfig", "build_trajectory", "simulate_plan", "PlanSimulation", "record_html"]
