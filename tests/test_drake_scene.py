"""models/drake/scene.py: the gripper + part scene, its units, configs and grasp pose."""
import math

import numpy as np
import pytest
from pydrake.geometry import Box, SceneGraph
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder

from squeezeroll.models.drake.scene import (DEFAULT_GRIPPER_SDF, ContactConfig, GripperConfig, build_scene,
                                            default_gripper_sdf_text, pose_scene, scene_scale)
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from shapes import RECT, TRAPEZOID

#: "Touching": SceneGraph's signed distance, relative to the part's size.
TOL_TOUCH = 1e-9


@pytest.fixture(scope="module")
def trapezoid_scene():
    return build_scene(part=make_part(TRAPEZOID, units="um"), time_step=0.0)


def test_scene_has_two_actuated_jaws_and_a_planar_part(trapezoid_scene):
    dut = trapezoid_scene
    plant = dut.plant
    assert plant.num_positions() == 5 and plant.num_velocities() == 5  # two prismatic + planar (x, y, theta)
    assert dut.part_joint.type_name() == "planar" and dut.part_joint.num_positions() == 3
    assert dut.lower_jaw_joint.type_name() == "prismatic" and np.allclose(dut.lower_jaw_joint.translation_axis(), [0, 1, 0])
    assert dut.upper_jaw_joint.type_name() == "prismatic" and np.allclose(dut.upper_jaw_joint.translation_axis(), [1, 0, 0])
    actuated = sorted(plant.get_joint_actuator(i).joint().name() for i in plant.GetJointActuatorIndices())
    assert actuated == ["lower_jaw_y", "upper_jaw_x"]
    assert dut.part_body.default_mass() == pytest.approx(dut.inertia.mass_kg)


def test_scene_units_put_the_part_at_unit_size():
    # The trapezoid's diagonal is sqrt(5^2 + 2.5^2) = 5.59: in um the scene unit is 1 um (force unit 1 uN).
    s = scene_scale(make_part(TRAPEZOID, units="um"))
    assert s.scene_per_part == 1.0 and s.length_unit_m == pytest.approx(1e-6) and s.force_unit_N == pytest.approx(1e-6)
    big = scene_scale(make_part(np.array(TRAPEZOID) * 1000.0, units="um"))  # 5590 um: scene unit 1 mm
    assert big.scene_per_part == pytest.approx(1e-3) and big.length_unit_m == pytest.approx(1e-3)
    small = scene_scale(make_part(np.array(TRAPEZOID) * 0.01, units="m"))  # 5.6 cm: scene unit 1 cm
    assert small.length_unit_m == pytest.approx(1e-2)
    assert 1.0 <= small.length_to_scene(math.hypot(0.05, 0.025)) < 10.0
    assert s.force_to_N(s.force_from_N(3e-6)) == pytest.approx(3e-6)


@pytest.mark.parametrize("theta", [0.0, 0.141897054604164, 0.7, 1.768191886644777, 2.9, 4.0, -1.3])
def test_posed_scene_touches_both_jaws(trapezoid_scene, theta):
    dut = trapezoid_scene
    context = dut.create_context()
    pose = pose_scene(dut, context, theta)
    pc = dut.plant_context(context)
    query = dut.plant.get_geometry_query_input_port().Eval(pc)
    size = math.hypot(5, 2.5)
    for jaw in (dut.lower_jaw_geometry, dut.upper_jaw_geometry):
        d = query.ComputeSignedDistancePairClosestPoints(dut.part_geometry, jaw).distance
        assert abs(d) <= TOL_TOUCH * size
    # The jaws' faces are d(theta) apart, d from the exact mechanics (independent of the scene).
    d_theta = float(Mechanics(dut.part.hull).jaw_distance(theta))
    assert pose.jaw_distance == pytest.approx(d_theta, rel=1e-12)
    y_lower = dut.plant.EvalBodyPoseInWorld(pc, dut.lower_jaw_body).translation()[1]
    y_upper = dut.plant.EvalBodyPoseInWorld(pc, dut.upper_jaw_body).translation()[1]
    assert y_upper == 0.0 and y_lower == pytest.approx(-d_theta * dut.scale.scene_per_part, rel=1e-12)
    assert dut.part_joint.get_rotation(pc) == pytest.approx(theta)


def test_signed_distance_sees_a_gap(trapezoid_scene):
    # Lowering the lower jaw by 0.01 scene units opens a 0.01 gap (the query measures, it does not assume).
    dut = trapezoid_scene
    context = dut.create_context()
    pose = pose_scene(dut, context, 0.7)
    pc = dut.plant_context(context)
    dut.lower_jaw_joint.set_translation(pc, pose.lower_jaw_y - 0.01)
    query = dut.plant.get_geometry_query_input_port().Eval(pc)
    d = query.ComputeSignedDistancePairClosestPoints(dut.part_geometry, dut.lower_jaw_geometry).distance
    assert d == pytest.approx(0.01, rel=1e-9)


def test_jaw_boxes_have_the_configured_size_in_scene_units():
    part = make_part([[0, 0], [3000, 0], [3000, 1000], [0, 1000]], units="um", thickness=200)
    dut = build_scene(part=part, gripper=GripperConfig(jaw_length=40000, jaw_thickness=500, jaw_width=800))
    box = dut.scene_graph.model_inspector().GetShape(dut.lower_jaw_geometry)
    assert isinstance(box, Box)
    assert np.allclose([box.width(), box.depth(), box.height()], [40.0, 0.5, 0.8])  # scene unit = 1 mm
    assert dut.thickness_S == pytest.approx(0.2)


def test_default_jaws_are_sized_from_the_part(trapezoid_scene):
    dims = trapezoid_scene.dims  # part units
    diag = math.hypot(5, 2.5)
    assert dims.jaw_length == pytest.approx(10 * diag) and dims.jaw_thickness == pytest.approx(0.5 * diag)
    assert dims.jaw_width == pytest.approx(2 * trapezoid_scene.part.thickness)


def test_effort_limit_is_converted_to_scene_force_units():
    # 2 mN on a um part: the scene force unit is 1 uN, so the actuators' limit is 2000.
    dut = build_scene(part=make_part(RECT, units="um"), gripper=GripperConfig(effort_limit_N=2e-3))
    limits = [dut.plant.get_joint_actuator(i).effort_limit() for i in dut.plant.GetJointActuatorIndices()]
    assert limits == pytest.approx([2000.0, 2000.0])


def test_jaws_must_be_wider_than_the_part():
    part = make_part(RECT, units="um", thickness=0.5)
    with pytest.raises(SqueezeRollError, match=r"'jaw_width' must exceed the part's thickness 0.5 um; given 0.4"):
        build_scene(part=part, gripper=GripperConfig(jaw_width=0.4))


@pytest.mark.parametrize("make, message", [
    (lambda: GripperConfig(jaw_length=-1.0), r"GripperConfig: 'jaw_length' must be a positive number or null; given -1.0"),
    (lambda: GripperConfig(jaw_density_kg_m3=float("nan")), r"'jaw_density_kg_m3' must be a positive number; given nan"),
    (lambda: ContactConfig(mu_static=0.5, mu_dynamic=0.8), r"'mu_dynamic' must not exceed 'mu_static' 0.5; given 0.8"),
    (lambda: ContactConfig(contact_model="soft"), r"'contact_model' must be one of point, hydroelastic, .*given 'soft'"),
    (lambda: ContactConfig(penetration_allowance=0), r"'penetration_allowance' must be a positive number or null"),
])
def test_configs_validate_at_construction(make, message):
    with pytest.raises(SqueezeRollError, match=message):
        make()


def test_configs_round_trip_through_dicts():
    g = GripperConfig(jaw_length=12.0, effort_limit_N=1e-3)
    c = ContactConfig(mu_static=0.8, mu_dynamic=0.6, contact_model="hydroelastic_with_fallback")
    assert GripperConfig.from_dict(g.to_dict()) == g
    assert ContactConfig.from_dict(c.to_dict()) == c
    with pytest.raises(SqueezeRollError, match=r"unknown ContactConfig field\(s\) \['mu'\]"):
        ContactConfig.from_dict({"mu": 1.0})


def test_committed_gripper_sdf_is_the_template_default_and_parses():
    assert DEFAULT_GRIPPER_SDF.read_text() == default_gripper_sdf_text()
    plant = MultibodyPlant(0.0)
    scene_graph = SceneGraph()
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    Parser(plant).AddModels(str(DEFAULT_GRIPPER_SDF))
    plant.Finalize()
    assert plant.num_actuators() == 2 and plant.num_positions() == 2
    assert all(math.isinf(plant.get_joint_actuator(i).effort_limit()) for i in plant.GetJointActuatorIndices())


def test_scene_in_a_callers_builder_with_hydroelastic_contact():
    builder = DiagramBuilder()
    dut = build_scene(part=make_part(RECT, units="mm"), contact=ContactConfig(contact_model="hydroelastic_with_fallback"),
                      time_step=1e-3, builder=builder)
    assert dut.diagram is None
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    pose_scene(dut, dut.plant.GetMyMutableContextFromRoot(context), 0.4)
    pc = dut.plant.GetMyContextFromRoot(context)
    assert dut.part_joint.get_rotation(pc) == pytest.approx(0.4)
    assert dut.plant.time_step() == 1e-3  # a discrete plant


@pytest.fixture(scope="module")
def tilted_trapezoid_scene():
    return build_scene(part=make_part(TRAPEZOID, units="um"), gripper=GripperConfig(upper_jaw_tilt_rad=0.05),
                       time_step=0.0)


@pytest.mark.parametrize("theta", [0.0, 0.7, 1.768191886644777, 4.0])
def test_a_tilted_upper_jaw_is_touched_at_the_tilted_mechanics_jaw_distance(tilted_trapezoid_scene, theta):
    # Posed against the upper face turned by 0.05 rad, the part touches both jaws (SceneGraph's
    # distances), and the height of its upper contact over the lower face is d(theta) of the tilted
    # mechanics (Mechanics(hull, upper_tilt_rad), independent of the scene).
    dut = tilted_trapezoid_scene
    context = dut.create_context()
    pose = pose_scene(dut, context, theta)
    pc = dut.plant_context(context)
    query = dut.plant.get_geometry_query_input_port().Eval(pc)
    for jaw in (dut.lower_jaw_geometry, dut.upper_jaw_geometry):
        d = query.ComputeSignedDistancePairClosestPoints(dut.part_geometry, jaw).distance
        assert abs(d) <= TOL_TOUCH * math.hypot(5, 2.5)
    assert pose.jaw_distance == pytest.approx(float(Mechanics(dut.part.hull, upper_tilt_rad=0.05).jaw_distance(theta)),
                                              rel=1e-12)


def test_the_tilted_upper_face_turns_about_its_centre():
    # The upper jaw's collision box turned by the tilt: its bottom face's normal is R(0.05) (0, -1), and
    # the face still passes through the jaw's body origin (the box centre is R(0.05) (0, T/2)).
    dut = build_scene(part=make_part(TRAPEZOID, units="um"), gripper=GripperConfig(upper_jaw_tilt_rad=0.05),
                      time_step=0.0)
    X_BG = dut.scene_graph.model_inspector().GetPoseInFrame(dut.upper_jaw_geometry)
    T = dut.dims.jaw_thickness * dut.scale.scene_per_part
    assert np.allclose(X_BG.translation()[:2], [-math.sin(0.05) * T / 2, math.cos(0.05) * T / 2], rtol=1e-12)
    assert X_BG.rotation().ToRollPitchYaw().yaw_angle() == pytest.approx(0.05, rel=1e-12)


def test_a_jaw_tilt_beyond_half_a_radian_is_refused():
    with pytest.raises(SqueezeRollError, match="'upper_jaw_tilt_rad' must be a number of rad below 0.5"):
        GripperConfig(upper_jaw_tilt_rad=0.7)
