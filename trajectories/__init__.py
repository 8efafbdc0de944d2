"""The trajectories stage: smooth jaw motions for a plan, their Drake simulation from every start
(final state and slip judged), the yield of fabricated parts of a tolerance class, and meshcat
recordings for offline review.  Names load on first use."""
from squeezeroll.models.lazy import lazy_exports

__all__ = lazy_exports(__name__, {
    "TrajectoryConfig": "squeezeroll.trajectories.config",
    "build_trajectory": "squeezeroll.trajectories.jaw_trajectory",
    "simulate_plan": "squeezeroll.trajectories.run_plan",
    "PlanSimulation": "squeezeroll.trajectories.run_plan",
    "record_html": "squeezeroll.trajectories.recording",
    "simulate_fabricated": "squeezeroll.trajectories.fabricated",
    "FabricatedYield": "squeezeroll.trajectories.fabricated",
    "dynamic_need": "squeezeroll.trajectories.dynamic_need", "DynamicNeed": "squeezeroll.trajectories.dynamic_need",
    "run_pipeline": "squeezeroll.trajectories.pipeline", "PipelineConfig": "squeezeroll.trajectories.pipeline",
    "PipelineResult": "squeezeroll.trajectories.pipeline",
    "write_trajectory": "squeezeroll.trajectories.traj_file", "read_trajectory": "squeezeroll.trajectories.traj_file",
})
