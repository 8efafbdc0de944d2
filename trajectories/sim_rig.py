"""The Drake diagram that plays a jaw trajectory on one or many grippers at once.

Each gripper is a scene from ``models.drake_scene.build_scene`` (its own MultibodyPlant +
SceneGraph: grippers do not touch each other) in one DiagramBuilder.  All grippers are driven
by the same command: one TrajectorySource gives the relative desired state of both jaws
(displacements and velocities) for the running phase, one ConstantVectorSource the
feed-forward forces; each gripper adds its own offsets (where each of its axes was commanded
to be, or was measured, when the phase started) and feeds its plant's desired-state input.

The jaw axes are SAP's implicit PD-controlled actuators, so that a stiff position loop (an error
of 1e-4 of the part's diagonal at mu x the grip force; Kp dt^2 / m is about 7 mu, beyond what an
explicit PD controller tolerates) stays stable at a millisecond step:
- position mode: gains (Kp, Kd);
- compliant mode: gains (0, c) with the command's own damping c, feed-forward = its force: a
  constant force with implicit viscous damping (a squeeze's push: the preload, and a damping
  that stops a free jaw at the squeeze speed).
Gains live in the (finalised) model, not the context, so the driver sets them
between phases (``apply_phase``) and then touches the state so that nothing cached survives.

Units: scene units inside (``SimulationSetup.scale``); the logs are converted back.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.drake.scene import build_scene, pose_scene
from squeezeroll.trajectories.jaw_trajectory import AXES

_JOINT = {"lower": "lower_jaw_y", "upper": "upper_jaw_x"}


@dataclass
class Gripper:
    """One gripper of a rig: its Scene, the order of its actuators (axis names), its offset
    source and its loggers (plant state; generalized contact forces on the jaws and on the part)."""
    scene: object
    axes: tuple
    offset: object
    state_log: object
    force_log: object
    part_force_log: object


class Rig:
    """K grippers and the shared command sources, built into one diagram."""

    def __init__(self, setup, count):
        from pydrake.systems.framework import DiagramBuilder
        from pydrake.systems.primitives import Adder, ConstantVectorSource, LogVectorOutput, TrajectorySource
        from pydrake.trajectories import PiecewisePolynomial

        self.setup = setup
        dt = setup.time_step
        builder = DiagramBuilder()
        self.command = builder.AddSystem(TrajectorySource(PiecewisePolynomial(np.zeros((4, 1)))))
        self.command.set_name("jaw_command")
        self.feedforward = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
        self.feedforward.set_name("jaw_feedforward")
        self.grippers = []
        for k in range(count):
            scene = build_scene(part=setup.part, gripper=setup.gripper, contact=setup.contact, time_step=dt,
                                builder=builder)
            plant = scene.plant
            plant.set_name(f"plant_{k}")
            scene.scene_graph.set_name(f"scene_graph_{k}")
            names = [plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices(
                scene.gripper_instance)]
            axes = tuple(next(a for a in AXES if _JOINT[a] == n) for n in names)
            offset = builder.AddSystem(ConstantVectorSource(np.zeros(4)))
            offset.set_name(f"jaw_offset_{k}")
            adder = builder.AddSystem(Adder(2, 4))
            adder.set_name(f"desired_state_{k}")
            builder.Connect(self.command.get_output_port(), adder.get_input_port(0))
            builder.Connect(offset.get_output_port(), adder.get_input_port(1))
            builder.Connect(adder.get_output_port(), plant.get_desired_state_input_port(scene.gripper_instance))
            builder.Connect(self.feedforward.get_output_port(), plant.get_actuation_input_port(scene.gripper_instance))
            state_log = LogVectorOutput(plant.get_state_output_port(), builder, dt)
            force_log = LogVectorOutput(plant.get_generalized_contact_forces_output_port(scene.gripper_instance),
                                        builder, dt)
            part_force_log = LogVectorOutput(plant.get_generalized_contact_forces_output_port(scene.part_instance),
                                             builder, dt)
            for axis in AXES:  # PD controlled from the start (apply_phase sets each phase's gains)
                self._actuator(scene, axis).set_controller_gains(_gains(setup.position_gain, setup.position_damping))
            self.grippers.append(Gripper(scene=scene, axes=axes, offset=offset, state_log=state_log,
                                         force_log=force_log, part_force_log=part_force_log))
        self.diagram = builder.Build()
        self._pp = PiecewisePolynomial

    # ------------------------------------------------------------------ helpers
    @staticmethod
    def _actuator(scene, axis):
        plant = scene.plant
        joint = scene.lower_jaw_joint if axis == "lower" else scene.upper_jaw_joint
        for i in plant.GetJointActuatorIndices(scene.gripper_instance):
            if plant.get_joint_actuator(i).joint().index() == joint.index():
                return plant.get_mutable_joint_actuator(i)
        raise AssertionError(f"no actuator on {joint.name()}")

    def axis_positions(self, context, k):
        """{axis: position} of gripper k (scene units)."""
        g = self.grippers[k]
        pc = g.scene.plant.GetMyContextFromRoot(context)
        return {"lower": g.scene.lower_jaw_joint.get_translation(pc),
                "upper": g.scene.upper_jaw_joint.get_translation(pc)}

    # ------------------------------------------------------------------ initial state
    def set_initial_state(self, context, k, theta0, y_open):
        """Gripper k open (lower jaw face at ``y_open``, part units), the part at ``theta0`` (rad)
        touching the upper jaw, everything at rest."""
        g = self.grippers[k]
        pc = g.scene.plant.GetMyMutableContextFromRoot(context)
        pose_scene(g.scene, pc, theta0)
        g.scene.lower_jaw_joint.set_translation(pc, y_open * self.setup.scale.scene_per_part)
        set_relaxation_time(g.scene, context, self.setup.relaxation_time)

    # ------------------------------------------------------------------ phases
    def apply_phase(self, context, phase, bases):
        """Configure every gripper for ``phase`` (jaw_trajectory.Phase) starting now.

        bases: per gripper {axis: command base} (scene units), the absolute position the
        phase's relative position commands start from.  Sets gains and the feed-forward, loads
        the phase's command into the shared source.
        """
        s = self.setup.scale.scene_per_part
        dt = self.setup.time_step
        t0 = context.get_time()
        n = max(int(np.ceil(phase.duration / dt)), 1)
        tau = np.arange(n + 2) * dt
        rows = {}
        for axis in AXES:
            q, v, _ = phase.axis(axis).position(tau + dt)  # the desired state of the step that starts at tau
            rows[axis] = (q * s, v * s)
        g0 = self.grippers[0]
        values = np.vstack([rows[a][0] for a in g0.axes] + [rows[a][1] for a in g0.axes])
        self.command.UpdateTrajectory(self._pp.FirstOrderHold(t0 + tau, values))
        ff = np.array([self.setup.force_to_scene(phase.axis(a).force_N) for a in g0.axes])
        self.feedforward.get_mutable_source_value(self.feedforward.GetMyMutableContextFromRoot(context)).set_value(ff)
        for k, g in enumerate(self.grippers):
            for axis in AXES:
                cmd = phase.axis(axis)
                act = self._actuator(g.scene, axis)
                if cmd.mode == "position":
                    act.set_controller_gains(_gains(self.setup.position_gain, self.setup.position_damping))
                else:
                    act.set_controller_gains(_gains(0.0, self.setup.damping_to_scene(cmd.damping_N_s)))
            off = np.array([bases[k][a] for a in g.axes] + [0.0, 0.0])
            g.offset.get_mutable_source_value(g.offset.GetMyMutableContextFromRoot(context)).set_value(off)
            plant = g.scene.plant
            pc = plant.GetMyMutableContextFromRoot(context)
            plant.SetPositionsAndVelocities(pc, plant.GetPositionsAndVelocities(pc))  # drop cached results


def set_relaxation_time(scene, context, tau):
    """Set the SAP contact relaxation time (s) of the part and both jaws in ``context``.

    The builder leaves Drake's default (0.1 s, 100 steps at 1 ms), which makes near-rigid
    contact Kelvin-Voigt-soft: measured on the trapezoid, 0.1 deg orientation error and
    grip-losing force spikes at vertex contacts; at one step it is 0.01 deg and none.
    ContactConfig has no field for it (yet), so it is set here, as a context parameter.
    """
    from pydrake.geometry import ProximityProperties, RoleAssign
    sg = scene.scene_graph
    sg_context = sg.GetMyMutableContextFromRoot(context)
    inspector = sg.model_inspector()
    for gid in (*scene.part_geometries, scene.lower_jaw_geometry, scene.upper_jaw_geometry):
        props = ProximityProperties(inspector.GetProximityProperties(gid))
        if props.HasProperty("material", "relaxation_time"):
            props.UpdateProperty("material", "relaxation_time", float(tau))
        else:
            props.AddProperty("material", "relaxation_time", float(tau))
        sg.AssignRole(sg_context, scene.plant.get_source_id(), gid, props, RoleAssign.kReplace)


def _gains(p, d):
    from pydrake.multibody.tree import PdControllerGains
    # Both gains zero would remove the controller (and change the solver's problem structure).
    return PdControllerGains(p=float(p), d=float(max(d, 1e-300)))
