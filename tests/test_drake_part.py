"""models/drake/prism.py: closed-form mass and inertia of the extruded hull, OBJ and SDF files."""
import numpy as np
import pytest
from pydrake.geometry import Convex, ReadObjToTriangleSurfaceMesh, SceneGraph
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import CalcSpatialInertia, SpatialInertia

from squeezeroll.models.drake.prism import part_convex, prism_inertia, prism_obj_text, write_part_model
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mass import polygon_moments
from squeezeroll.models.part import make_part
from shapes import RECT, TRAPEZOID

#: Closed forms against closed forms: round-off only.
TOL_EXACT = 1e-12
#: Against Drake's mesh integration (sums over the hull's triangles).
TOL_DRAKE = 1e-9


def test_polygon_moments_of_rectangle_and_right_triangle():
    # w x h rectangle at the origin: A = w h, int x^2 = w^3 h / 3, int y^2 = w h^3 / 3, int xy = w^2 h^2 / 4.
    m = polygon_moments(np.array(RECT, dtype=float))
    assert np.allclose([m.area, m.Sxx, m.Syy, m.Sxy], [3.0, 9.0, 1.0, 9.0 / 4.0], rtol=TOL_EXACT)
    assert np.allclose(m.centroid, [1.5, 0.5], rtol=TOL_EXACT)
    # Right triangle legs a, b: A = ab/2, centroid (a/3, b/3), int x^2 = a^3 b / 12, int xy = a^2 b^2 / 24.
    a, b = 2.0, 5.0
    t = polygon_moments(np.array([[0, 0], [a, 0], [0, b]]))
    assert np.allclose([t.area, t.Sxx, t.Syy, t.Sxy], [a * b / 2, a ** 3 * b / 12, a * b ** 3 / 12, a * a * b * b / 24],
                       rtol=TOL_EXACT)
    assert np.allclose(t.centroid, [a / 3, b / 3], rtol=TOL_EXACT)


def test_extruded_rectangle_matches_the_box_closed_form():
    # A 3 x 1 x 0.5 um box of density 2000 kg/m^3: m = rho V, I_cm = m/12 diag(b^2 + c^2, a^2 + c^2, a^2 + b^2).
    part = make_part(RECT, units="um", thickness=0.5, density=2000.0)
    dut = prism_inertia(part, length_unit_m=1e-6)  # um: inertia in kg um^2
    m = 2000.0 * 3 * 1 * 0.5 * 1e-18
    assert dut.mass_kg == pytest.approx(m, rel=TOL_EXACT)
    assert np.allclose(dut.p_PoPcm_P, [1.5, 0.5, 0.0], rtol=TOL_EXACT)
    I_cm = m / 12 * np.diag([1 + 0.25, 9 + 0.25, 9 + 1])
    assert np.allclose(dut.I_PPcm_P, I_cm, rtol=TOL_EXACT, atol=TOL_EXACT * I_cm.max())
    # ... and Drake's own box (about its centre, density in kg per cubic um).
    box = SpatialInertia.SolidBoxWithDensity(2000.0 * 1e-18, 3.0, 1.0, 0.5)
    assert box.get_mass() == pytest.approx(m, rel=TOL_EXACT)
    assert np.allclose(box.CalcRotationalInertia().CopyToFullMatrix3(), dut.I_PPcm_P, rtol=TOL_EXACT,
                       atol=TOL_EXACT * I_cm.max())


@pytest.mark.parametrize("vertices", [TRAPEZOID, [[-1.3, 0.2], [0.7, -0.9], [1.9, 0.4], [0.1, 1.7], [-0.8, 1.1]]])
def test_inertia_matches_drake_mesh_integration(vertices):
    # Drake integrates the Convex hull of the same OBJ; products of inertia are non-zero here.
    part = make_part(vertices, units="mm", thickness=0.3, density=2329.0)
    L = 1e-3
    dut = prism_inertia(part, length_unit_m=L)
    M = CalcSpatialInertia(part_convex(part, length_unit_m=L), part.density_kg_m3 * L ** 3)
    assert M.get_mass() == pytest.approx(dut.mass_kg, rel=TOL_DRAKE)
    assert np.allclose(M.get_com(), dut.p_PoPcm_P, rtol=TOL_DRAKE, atol=TOL_DRAKE)
    I_o = M.CalcRotationalInertia().CopyToFullMatrix3()
    assert np.allclose(I_o, dut.I_PPo_P, rtol=TOL_DRAKE, atol=TOL_DRAKE * np.abs(dut.I_PPo_P).max())
    assert abs(dut.I_PPo_P[0, 1]) > 1e-3 * np.abs(dut.I_PPo_P).max()  # the test would miss a sign error otherwise


def test_obj_is_a_closed_outward_mesh(tmp_path):
    # Mesh integration of the triangles (not their hull) gives +rho V only if every face points outward.
    part = make_part(TRAPEZOID, units="um", thickness=0.4)
    path = tmp_path / "t.obj"
    path.write_text(prism_obj_text(part, length_unit_m=1e-6))
    mesh = ReadObjToTriangleSurfaceMesh(str(path))
    volume = polygon_moments(part.hull).area * 0.4
    assert mesh.num_triangles() == 2 * (part.n - 2) + 2 * part.n
    assert CalcSpatialInertia(mesh, 1.0).get_mass() == pytest.approx(volume, rel=TOL_DRAKE)


@pytest.mark.parametrize("unit, L", [("m", 1.0), ("um", 1e-6)])
def test_written_model_parses_with_the_closed_form_inertia(tmp_path, unit, L):
    part = make_part(TRAPEZOID, units="um", name="trap ezoid", thickness=0.4)
    paths = write_part_model(part, tmp_path / "out", length_unit=unit)
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["trap_ezoid.obj", "trap_ezoid.sdf"]  # no temp files
    plant = MultibodyPlant(0.0)
    scene_graph = SceneGraph()  # keep a reference: a temporary SceneGraph here crashes Drake
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    (instance,) = Parser(plant).AddModels(str(paths.sdf))
    plant.Finalize()
    body = plant.GetBodyByName("part", instance)
    expect = prism_inertia(part, length_unit_m=L)
    M = body.default_spatial_inertia()
    assert M.get_mass() == pytest.approx(expect.mass_kg, rel=TOL_EXACT)
    assert np.allclose(M.get_com(), expect.p_PoPcm_P, rtol=TOL_EXACT)
    assert np.allclose(M.CalcRotationalInertia().CopyToFullMatrix3(), expect.I_PPo_P, rtol=1e-10,
                       atol=1e-10 * np.abs(expect.I_PPo_P).max())
    # The mesh is in the file's unit: its hull spans the part's bounding box times metres_per(um) / L.
    V = np.array([v.split()[1:] for v in paths.obj.read_text().splitlines() if v.startswith("v ")], dtype=float)
    assert np.allclose(V.max(axis=0), [5 * 1e-6 / L, 2.5 * 1e-6 / L, 0.2 * 1e-6 / L], rtol=TOL_EXACT)
    (gid,) = plant.GetCollisionGeometriesForBody(body)
    assert isinstance(scene_graph.model_inspector().GetShape(gid), Convex)  # <drake:declare_convex/>


def test_mass_does_not_depend_on_the_file_unit():
    part = make_part(RECT, units="mm")
    assert prism_inertia(part, length_unit_m=1.0).mass_kg == pytest.approx(
        prism_inertia(part, length_unit_m=1e-3).mass_kg, rel=TOL_EXACT)


def test_output_that_is_a_file_is_refused_and_nothing_is_written(tmp_path):
    blocker = tmp_path / "model"
    blocker.write_text("x")
    with pytest.raises(SqueezeRollError, match=r"model: the output must be a directory; a file is there\."):
        write_part_model(make_part(RECT, units="um"), blocker)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model"]
    assert blocker.read_text() == "x"


def test_unknown_length_unit_is_refused(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"'units' must be one of .*; given 'furlong'"):
        write_part_model(make_part(RECT, units="um"), tmp_path, length_unit="furlong")
    assert list(tmp_path.iterdir()) == []


def test_rewrite_replaces_the_files(tmp_path):
    part = make_part(RECT, units="um", name="r")
    first = write_part_model(part, tmp_path, length_unit="um")
    second = write_part_model(part.with_vertices([[0, 0], [4, 0], [4, 1], [0, 1]]), tmp_path, length_unit="um")
    assert first == second
    assert "v 4.0 " in second.obj.read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.obj", "r.sdf"]


def test_a_non_convex_part_has_its_own_mass_and_centre_in_the_drake_scene():
    # The L-bracket 120 x 80 um with 20 um arms, 10 um thick, 2000 kg/m^3: its area is 3600 um^2
    # (the hull's 6600), its centroid (130/3, 70/3) um; I_zz about the centroid is rho h x the polar
    # moment 6640000 um^4 (tests/test_part.py derives both); the hull stays the contact geometry.
    from squeezeroll.models.drake.scene import build_scene
    part = make_part([[0, 0], [120, 0], [120, 20], [20, 20], [20, 80], [0, 80]], units="um", thickness=10.0,
                     density=2000.0)
    dut = prism_inertia(part, length_unit_m=1e-6)
    m = 2000.0 * 1e-18 * 10.0 * 3600  # kg (density per cubic um)
    assert dut.mass_kg == pytest.approx(m, rel=TOL_EXACT)
    np.testing.assert_allclose(dut.p_PoPcm_P, [130 / 3, 70 / 3, 0.0], rtol=TOL_EXACT)
    assert dut.I_PPcm_P[2, 2] == pytest.approx(2000.0 * 1e-18 * 10.0 * 6_640_000, rel=TOL_EXACT)
    scene = build_scene(part=part, time_step=0.0)
    body = scene.part_body
    assert body.default_mass() == pytest.approx(m, rel=TOL_EXACT)  # kg in the scene too
    com_S = body.CalcCenterOfMassInBodyFrame(scene.plant_context(scene.create_context()))
    np.testing.assert_allclose(com_S[:2] / scene.scale.scene_per_part, [130 / 3, 70 / 3], rtol=TOL_EXACT)
