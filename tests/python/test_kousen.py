"""The Python module: every format loads and renders, the image is the CLI's bit for bit, errors
carry the CLI's messages, bad arrays are ValueErrors, Ctrl-C stops a render, renders neither leak
nor interfere across threads, and the tracer answers rays."""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import kousen

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SCENES = os.path.join(ROOT, "scenes")
BINARY = os.environ.get("KOUSEN_BINARY", os.path.join(ROOT, "build", "kousen"))
SMALL = {"image.width": 32, "image.height": 24}


def scene(*parts):
    return os.path.join(SCENES, *parts)


@pytest.mark.parametrize("path", ["lecture/08-ray-tree.json", "cornell-box-path.json",
                                  "pbrt/spheres.pbrt", "mitsuba/spheres.xml"])
def test_every_format_loads_and_renders(path):
    s = kousen.load(scene(path), **SMALL)
    assert (s.width, s.height) == (32, 24)
    image = s.render(spp=2)
    assert image.shape == (24, 32, 3) and image.dtype == np.float32
    assert np.isfinite(image).all() and (image >= 0).all() and image.max() > 0


def cli_image(tmp_path, path, *args):
    out = tmp_path / "cli.pfm"
    subprocess.run([BINARY, "render", scene(path), "-q", "-o", str(out), *args], check=True)
    return kousen.read_image(str(out))


@pytest.mark.parametrize("path", ["lecture/08-ray-tree.json", "cornell-box-path.json",
                                  "mitsuba/spheres.xml"])
def test_the_image_is_the_clis_bit_for_bit(tmp_path, path):
    cli = cli_image(tmp_path, path, "-D", "image.width=32", "-D", "image.height=24", "--spp", "3",
                    "--seed", "7")
    mine = kousen.load(scene(path), **SMALL).render(spp=3, seed=7, threads=2)
    assert np.array_equal(mine, cli)
    albedo = cli_image(tmp_path, path, "-D", "image.width=32", "-D", "image.height=24", "--spp",
                       "2", "--aov", "albedo")
    assert np.array_equal(kousen.load(scene(path), **SMALL).render(spp=2, aov="albedo"), albedo)


def test_layers_adaptive_sampling_and_the_denoiser_are_the_clis(tmp_path):
    s = kousen.load(scene("cornell-box-path.json"), **SMALL)
    out = s.render(spp=16, threads=2, layers=["albedo", "normal", "depth", "variance", "samples"])
    assert set(out) == {"colour", "albedo", "normal", "depth", "variance", "samples"}
    assert out["colour"].shape == out["normal"].shape == (24, 32, 3)
    assert out["depth"].shape == out["samples"].shape == (24, 32)
    assert (out["samples"] == 16).all() and (out["depth"] > 0).any()
    np.testing.assert_array_equal(out["albedo"], s.render(spp=16, aov="albedo"))
    np.testing.assert_array_equal(out["colour"], s.render(spp=16))
    args = ["--width", "32", "--height", "24", "--spp", "16"]
    denoised = s.render(spp=16, denoise=True)
    np.testing.assert_array_equal(denoised, cli_image(tmp_path, "cornell-box-path.json", *args,
                                                      "--denoise"))
    path = tmp_path / "layers.exr"
    subprocess.run([BINARY, "render", scene("cornell-box-path.json"), "-q", "-o", str(path), *args,
                    "--layers", "depth,samples"], check=True)
    layers = kousen.read_layers(str(path))
    assert set(layers) == {"R", "G", "B", "depth.Z", "samples"}
    np.testing.assert_array_equal(layers["depth.Z"], out["depth"])
    adaptive = s.render(spp=64, noise_threshold=0.05, min_spp=8, layers=["samples"])
    assert adaptive["samples"].min() == 8 and adaptive["samples"].max() == 64
    np.testing.assert_array_equal(adaptive["colour"], cli_image(
        tmp_path, "cornell-box-path.json", "--width", "32", "--height", "24", "--spp", "64",
        "--noise-threshold", "0.05", "--min-spp", "8"))
    with pytest.raises(ValueError, match="did you mean 'albedo'"):
        s.render(spp=2, layers=["albedoo"])
    with pytest.raises(ValueError, match="noise_threshold"):
        s.render(spp=2, noise_threshold=2)


def test_params_set_values_and_mitsuba_parameters():
    narrow = kousen.load(scene("lecture/08-ray-tree.json"), **SMALL, **{"camera.fov": 20})
    wide = kousen.load(scene("lecture/08-ray-tree.json"), **SMALL, **{"camera.fov": 70})
    assert not np.array_equal(narrow.render(spp=1), wide.render(spp=1))
    assert kousen.load(scene("mitsuba/spheres.xml"), spp=5).spp == 5
    assert kousen.load(scene("mitsuba/spheres.xml"), spp="6").spp == 6
    with pytest.raises(kousen.SceneError, match="expected"):  # a string stays a string
        kousen.load(scene("lecture/08-ray-tree.json"), **{"image.spp": "4"})
    with pytest.raises(kousen.SceneError, match="an empty path"):
        kousen.load(scene("lecture/08-ray-tree.json"), **{"": 1})


def test_dicts_and_strings_load_with_their_base_dir():
    with open(scene("cornell-box-path.json")) as f:
        d = json.load(f)
    d["image"].update(width=16, height=16)
    from_dict = kousen.load_dict(d, base_dir=SCENES)
    from_string = kousen.load_string(json.dumps(d), base_dir=SCENES)
    assert np.array_equal(from_dict.render(spp=2), from_string.render(spp=2))
    with pytest.raises(kousen.SceneError, match="cannot read mesh"):
        kousen.load_dict(d)  # the mesh's path is relative to the scenes folder
    with pytest.raises(ValueError, match="expected json, pbrt or mitsuba"):
        kousen.load_string("{}", format="yaml")


@pytest.mark.parametrize("path,fmt", [("pbrt/spheres.pbrt", "pbrt"), ("mitsuba/spheres.xml", "mitsuba")])
def test_imported_text_loads_like_its_file(path, fmt):
    with open(scene(path)) as f:
        text = f.read()
    from_text = kousen.load_string(text, format=fmt, base_dir=os.path.dirname(scene(path)))
    from_file = kousen.load(scene(path))
    assert (from_text.width, from_text.height) == (from_file.width, from_file.height)
    assert np.array_equal(from_text.render(spp=1, threads=1)[::8, ::8],
                          from_file.render(spp=1, threads=1)[::8, ::8])
    with pytest.raises(kousen.SceneError, match="<string>"):
        kousen.load_string(text[: len(text) // 2] + " [[[", format=fmt)


def test_scene_errors_carry_the_clis_message(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"camera": {"eye": [0,0,5], "look_at": [0,0,0]}, "objects": ['
                   '{"type": "sphere", "center": [0,0,0], "radius": -2, "material": {}}]}')
    with pytest.raises(kousen.SceneError, match=r"bad.json: objects\[0\].radius: must be > 0"):
        kousen.load(str(bad))
    with pytest.raises(kousen.SceneError, match="did you mean 'fov'"):
        kousen.load(scene("lecture/08-ray-tree.json"), **{"camera.fvo": 30})
    with pytest.raises(kousen.SceneError, match="unknown parameter 'spq'"):
        kousen.load(scene("mitsuba/spheres.xml"), spq=2)
    with pytest.raises(kousen.SceneError):
        kousen.load("/no/such/scene.json")
    with pytest.raises(ValueError, match="unknown AOV 'albdo' \\(did you mean 'albedo'"):
        kousen.load(scene("lecture/08-ray-tree.json"), **SMALL).render(aov="albdo")
    assert issubclass(kousen.SceneError, ValueError)


def test_bad_arrays_are_value_errors(tmp_path):
    out = str(tmp_path / "x.pfm")
    for bad in [np.zeros((4, 4), np.float32), np.zeros((4, 4, 4), np.float32),
                np.zeros((4, 4, 3), np.int32), np.zeros((0, 4, 3), np.float32),
                np.full((4, 4, 3), np.nan, np.float32)]:
        with pytest.raises(ValueError):
            kousen.write_image(bad, out)
    with pytest.raises(ValueError):
        kousen.compare(np.zeros((4, 4, 3)), np.zeros((4, 5, 3)))
    image = np.random.default_rng(1).random((5, 6, 3))
    kousen.write_image(image, out)
    assert kousen.compare(kousen.read_image(out), image)["max_difference"] < 1e-6
    with pytest.raises(ValueError):
        kousen.load(scene("lecture/08-ray-tree.json")).render(spp=0)
    # time=0 is no budget, not "as many samples as fit"
    assert kousen.load(scene("lecture/08-ray-tree.json"), **SMALL).render(time=0).shape == (24, 32, 3)


def test_keyboard_interrupt_stops_a_render_within_a_second():
    s = kousen.load(scene("cornell-box-path.json"), **{"image.width": 128, "image.height": 128})
    sent = []

    def interrupt():
        time.sleep(0.5)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    threading.Thread(target=interrupt).start()
    with pytest.raises(KeyboardInterrupt):
        s.render(spp=100000, threads=2)
    assert time.monotonic() - sent[0] < 1.0
    assert s.render(spp=1).shape == (128, 128, 3)  # the interpreter, and the scene, still work


def rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024


def test_renders_in_a_loop_do_not_leak():
    for _ in range(5):
        kousen.load(scene("cornell-box-path.json"), **SMALL).render(spp=1)
    before = rss_mib()
    for _ in range(40):
        kousen.load(scene("cornell-box-path.json"), **SMALL).render(spp=1)
    assert rss_mib() - before < 20


def test_two_threads_render_two_scenes():
    a = kousen.load(scene("cornell-box-path.json"), **SMALL)
    b = kousen.load(scene("lecture/08-ray-tree.json"), **SMALL)
    alone = [a.render(spp=4), b.render(spp=4)]
    results = [None, None]

    def run(i, s):
        results[i] = s.render(spp=4, threads=1)

    threads = [threading.Thread(target=run, args=(i, s)) for i, s in enumerate([a, b])]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results[0], alone[0]) and np.array_equal(results[1], alone[1])


def test_progress_reports_to_a_callable():
    seen = []
    kousen.load(scene("cornell-box-path.json"), **SMALL).render(
        spp=2, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (32 * 24 * 2, 32 * 24 * 2)


def test_trace_answers_rays():
    mesh = kousen.load_mesh(scene("models", "lowpoly-sphere-smooth.obj"))
    origins = np.array([[0, 0, 10], [0, 0, 10], [0, 0, 0]], np.float32)
    directions = np.array([[0, 0, -1], [0, 0, 1], [1, 0, 0]], np.float32)
    hits = kousen.trace(mesh, origins, directions)
    assert hits["primitive"][0] >= 0 and 8 < hits["t"][0] < 10
    assert hits["primitive"][1] == -1 and np.isinf(hits["t"][1])
    assert hits["primitive"][2] >= 0  # from inside, out through the surface
    blocked = kousen.trace(mesh, origins, directions, occluded=True)
    assert list(blocked["primitive"] >= 0) == [True, False, True]
    assert not kousen.trace(mesh, origins, directions, tmax=1)["primitive"][0] >= 0
    for o, d in [(origins[:, :2], directions), (origins, directions[:2]),
                 (origins.astype(np.int64), directions)]:
        with pytest.raises(ValueError):
            kousen.trace(mesh, o, d)
    with pytest.raises(ValueError):
        kousen.trace(mesh, np.full((1, 3), np.nan), directions[:1])


def test_trace_through_a_whole_scene():
    # A unit sphere at the origin in a scene of its own, and a ray from z = 5 at it.
    s = kousen.load_dict({"camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0]},
                          "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1,
                                       "material": {}},
                                      {"type": "sphere", "center": [3, 0, 0], "radius": 0.5,
                                       "material": {}}]})
    assert s.primitive_count == 2
    origins = np.array([[0, 0, 5], [3, 0, 5], [0, 5, 5]], np.float64)
    directions = np.array([[0, 0, -1], [0, 0, -1], [0, 0, -1]], np.float64)
    hits = kousen.trace(s, origins, directions)
    assert hits["t"][0] == pytest.approx(4, abs=1e-5) and hits["t"][1] == pytest.approx(4.5, abs=1e-5)
    assert hits["primitive"][0] != hits["primitive"][1] and hits["primitive"][2] == -1
    assert list(kousen.trace(s, origins, directions, occluded=True)["primitive"] >= 0) == [True, True, False]
    assert kousen.trace(s, origins, directions, tmin=4.2)["t"][0] == pytest.approx(6, abs=1e-4)
    assert kousen.trace(s, origins, directions, tmax=3.9)["primitive"][0] == -1


EXAMPLES = os.path.join(ROOT, "examples", "python")


def run_example(name, *args):
    subprocess.run([sys.executable, os.path.join(EXAMPLES, name), *args], check=True,
                   stdout=subprocess.DEVNULL)


def test_example_sweep_writes_an_image_per_value(tmp_path):
    run_example("sweep.py", "--size", "16", "--spp", "1", "--out", str(tmp_path))
    images = sorted(p.name for p in tmp_path.iterdir())
    assert images == ["sweep-0.02.png", "sweep-0.1.png", "sweep-0.25.png", "sweep-0.5.png"]
    a, b = (kousen.read_image(str(tmp_path / n)) for n in (images[0], images[-1]))
    assert a.shape == (9, 16, 3) and not np.array_equal(a, b)


def test_example_turntable_writes_a_frame_per_angle(tmp_path):
    run_example("turntable.py", "--frames", "3", "--size", "16", "--spp", "1", "--out",
                str(tmp_path))
    frames = [kousen.read_image(str(tmp_path / f"frame-{i:03d}.png")) for i in range(3)]
    assert frames[0].shape == (12, 16, 3)
    assert not np.array_equal(frames[0], frames[1])


def test_example_figure_saves_a_figure(tmp_path):
    pytest.importorskip("matplotlib", reason="python3-matplotlib is not installed")
    out = tmp_path / "figure.png"
    run_example("figure.py", "--size", "16", "--reference-spp", "4", "--out", str(out))
    assert out.stat().st_size > 1000
