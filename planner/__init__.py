"""The planner stage: shortest sensorless squeeze-roll plans over sets of states (paper Sec. IV),
their replay with the kinematics, and plan files."""
from squeezeroll.planner.plan import Plan, make_plan
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import search, shortest_length
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.planner.plan_file import read_plan, write_plan
from squeezeroll.planner.operations import Squeeze, Roll
from squeezeroll.planner.objectives import DEFAULT_OBJECTIVE, TOLERANCE_OBJECTIVE

__all__ = ["Plan", "make_plan", "Problem", "search", "shortest_length", "replay", "start_orientations",
           "read_plan", "write_plan", "Squeeze", "Roll", "DEFAULT_OBJECTIVE", "TOLERANCE_OBJECTIVE"]
