"""The Python module: loading from files, text and dicts; rendering to NumPy arrays
(deterministic on any thread count, with AOVs and progress); errors with their
file:line:column; reading and writing images; the GIL released while rendering.
Run by CTest (python/CMakeLists.txt) with the built module on PYTHONPATH."""
import os
import threading

import numpy as np
import pytest

import snell

SOURCE = os.environ.get("SNELL_SOURCE_DIR", os.path.join(os.path.dirname(__file__), ".."))

BALL = """version: 1
image: {width: 40, height: 30}
camera: {position: [0, 0, 5], look_at: [0, 0, 0], fov: 40}
render: {integrator: path, samples: 8}
lights: [{type: point, position: [2, 3, 5], intensity: 30}]
objects:
  - {type: sphere, radius: 1, material: {type: diffuse, reflectance: [0.8, 0.4, 0.2]}}
"""


def test_a_file_renders_to_an_array():
    scene = snell.load(os.path.join(SOURCE, "scenes", "whitted.yaml"))
    assert (scene.width, scene.height) == (640, 480)
    img = scene.render(width=64, height=48)
    assert img.shape == (48, 64, 3)
    assert img.dtype == np.float32
    assert np.isfinite(img).all()
    assert img.mean() > 0.05  # the Whitted scene is lit and has a sky


def test_the_same_seed_gives_the_same_array_on_any_thread_count():
    one = snell.load_string(BALL).render(threads=1)
    two = snell.load_string(BALL).render(threads=2)
    assert np.array_equal(one, two)
    other = snell.load_string(BALL).render(seed=5)
    assert not np.array_equal(one, other)


def test_a_dict_is_the_yaml_it_spells():
    d = {
        "version": 1,
        "image": {"width": 40, "height": 30},
        "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov": 40},
        "render": {"integrator": "path", "samples": 8},
        "lights": [{"type": "point", "position": [2, 3, 5], "intensity": 30}],
        "objects": [{"type": "sphere", "radius": 1,
                     "material": {"type": "diffuse", "reflectance": [0.8, 0.4, 0.2]}}],
    }
    assert np.array_equal(snell.load_dict(d).render(), snell.load_string(BALL).render())


def test_aovs_come_as_arrays_by_name():
    img, aovs = snell.load_string(BALL).render(aovs=["depth", "albedo"])
    assert img.shape == (30, 40, 3)
    assert aovs["depth"].shape == (30, 40)
    # The camera ray through the centre meets the unit ball 4 units away.
    assert aovs["depth"][15, 20] == pytest.approx(4.0, abs=0.01)
    assert aovs["albedo"][15, 20] == pytest.approx([0.8, 0.4, 0.2], abs=1e-6)
    assert aovs["depth"][0, 0] == 0  # the background
    with pytest.raises(ValueError, match="unknown AOV 'shine'"):
        snell.load_string(BALL).render(aovs=["shine"])


def test_arguments_hold_for_one_render():
    scene = snell.load_string(BALL)
    small = scene.render(width=20, height=15, spp=2)
    assert small.shape == (15, 20, 3)
    assert (scene.width, scene.height, scene.samples) == (40, 30, 8)
    # A second render of the same scene reuses its accelerators and is the first's image.
    assert np.array_equal(scene.render(), snell.load_string(BALL).render())


def test_progress_reaches_the_end():
    seen = []
    snell.load_string(BALL).render(spp=64, progress=seen.append)
    assert seen and seen[-1] == pytest.approx(1.0)
    assert all(0 <= f <= 1 for f in seen)


def test_an_exception_in_the_progress_callback_is_raised_after_the_render():
    def stop(fraction):
        raise KeyError("from the callback")
    with pytest.raises(KeyError, match="from the callback"):
        snell.load_string(BALL).render(spp=256, progress=stop)


def test_bad_arguments_and_dicts_are_value_errors():
    scene = snell.load_string(BALL)
    with pytest.raises(ValueError, match="image size"):
        scene.render(width=100000, height=100000)
    with pytest.raises(ValueError, match="threads"):
        scene.render(threads=-1)
    d = {"version": 1}
    d["camera"] = d  # a dict that holds itself
    with pytest.raises(ValueError, match="nests deeper"):
        snell.load_dict(d)


def test_scene_errors_carry_their_location():
    with pytest.raises(snell.SceneError, match=r"bad\.yaml:2:9: error: "):
        snell.load_string("version: 1\ncamera: {position: [0, 0, 5], look_at: [0, 0, 5]}\n",
                          name="bad.yaml")
    with pytest.raises(snell.SceneError, match="unknown object type 'sphear'"):
        snell.load_dict({"version": 1,
                         "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
                         "objects": [{"type": "sphear"}]})
    with pytest.raises(snell.SceneError):
        snell.load("/no/such/scene.yaml")


def test_write_and_read_keep_the_radiance(tmp_path):
    img = snell.load_string(BALL).render()
    path = str(tmp_path / "ball.exr")
    snell.write(path, img)
    assert np.array_equal(snell.read(path), img)
    png = str(tmp_path / "ball.png")
    snell.write(png, img)
    assert np.abs(snell.read(png) - np.clip(img, 0, 1)).max() < 0.01
    with pytest.raises(ValueError):
        snell.write(path, np.zeros((4, 4)))


def test_rendering_releases_the_gil():
    scene = snell.load_string(BALL)
    done = []
    t = threading.Thread(target=lambda: done.append(scene.render(spp=512, threads=1)))
    t.start()
    ticks = 0
    while t.is_alive():
        ticks += 1
    t.join()
    assert done and done[0].shape == (30, 40, 3)
    assert ticks > 10000, "the main thread did not run while the scene rendered"


def test_a_gltf_file_loads_as_a_scene_with_its_cameras():
    path = os.path.join(SOURCE, "tests", "data", "gltf", "Cameras.gltf")
    image = snell.load(path).render(spp=2, width=16, height=16)
    assert image.shape == (16, 16, 3)
    assert image.mean() > 0
    with pytest.raises(ValueError, match="no camera named 'nope'"):
        snell.load(path, camera="nope")



def test_pbrt_and_mitsuba_files_load_as_their_yaml_twins():
    # scenes/cornell.pbrt and scenes/cornell.xml are scenes/cornell.yaml in pbrt-v4's
    # and Mitsuba 3's formats: the same image (the pbrt file spectral, as pbrt-v4
    # renders, like the YAML made spectral).
    scenes = os.path.join(SOURCE, "scenes")
    with open(os.path.join(scenes, "cornell.yaml")) as f:
        text = f.read()
    assert "render: {" in text
    spectral = text.replace("render: {", "render: {spectral: true, ", 1)

    def render(scene):
        return scene.render(spp=2, width=16, height=16)

    rgb = render(snell.load(os.path.join(scenes, "cornell.yaml")))
    assert rgb.mean() > 0
    xml = render(snell.load(os.path.join(scenes, "cornell.xml")))
    assert np.abs(xml - rgb).max() < 1e-5
    pbrt = render(snell.load(os.path.join(scenes, "cornell.pbrt")))
    twin = render(snell.load_string(spectral, name="cornell.yaml", dir=scenes))
    assert np.abs(pbrt - twin).max() < 1e-5